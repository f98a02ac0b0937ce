/**
 * Squash & stretch from a rest shape, as an animator uses it: every slider value deforms the
 * rest shape afresh (the scene when the selection was made, after the last Apply, or after any
 * other edit), so going to 0.6 and then to 1.67 gives what going straight to 1.67 gives, and
 * 1.00 gives the rest shape back exactly, markings included. Each slider drag is one undo step;
 * Apply makes the result the new rest shape; Reset returns to the rest shape (one undo step).
 */
import type { Editor } from "./editor";
import type { Core, DeformRequest, DeformResult } from "../core/types";
import type { SceneDoc } from "../doc/scene";
import { messageOf } from "../util/errors";

/** The panel's settings besides the factor. */
export type DeformSettings = Omit<DeformRequest, "strokeIds" | "factor" | "lockedRadii" | "fixedPoints" | "seed">;

/** Annealing starts from this seed for every slider value, so equal requests agree. */
const SEED = 1;

export class SquashSession {
  /** The shape the slider deforms, and the selection it belongs to. */
  private restScene: SceneDoc | null = null;
  private restSelection: ReadonlySet<string> | null = null;
  /** The last scene this session produced: any other scene means someone else edited. */
  private produced: SceneDoc | null = null;
  /** Set while this session changes the scene, so that its own change is not an outside edit. */
  private producing = false;
  factor = 1;
  /**
   * Asked first with each slider value: true when it keyed the factor on a deformation track
   * (the timeline), so the rest shape is left as it is.
   */
  keyed: ((factor: number) => boolean) | null = null;
  /** The areas of the last deformation, px², summed over the strokes (NaN before any). */
  areas = { before: Number.NaN, after: Number.NaN };

  constructor(
    private readonly editor: Editor,
    private readonly core: Pick<Core, "deform">,
  ) {}

  /** The rest shape, brought up to date: a new selection or an outside edit makes a new one. */
  get rest(): SceneDoc {
    const editor = this.editor;
    const scene = editor.scene;
    if (this.producing && this.restScene !== null) return this.restScene;
    if (this.restScene === null || this.restSelection !== editor.selection || (scene !== this.produced && scene !== this.restScene)) {
      this.restScene = scene;
      this.restSelection = editor.selection;
      this.produced = null;
      this.factor = 1;
      this.areas = { before: Number.NaN, after: Number.NaN };
    }
    return this.restScene;
  }

  request(factor: number, settings: DeformSettings): DeformRequest {
    const editor = this.editor;
    return {
      ...settings,
      strokeIds: [...editor.selection],
      factor,
      lockedRadii: editor.lockedRadii.filter((k) => editor.selection.has(k.stroke)).map((k) => [k.stroke, k.index, k.side]),
      fixedPoints: editor.fixedPoints.filter((k) => editor.selection.has(k.stroke)).map((k) => [k.stroke, k.index]),
      seed: SEED,
    };
  }

  /**
   * Show the rest shape deformed by `factor` (inside the slider's gesture when one is open).
   * Exactly 1 is the rest shape itself. False, with the core's message, when refused.
   */
  setFactor(factor: number, settings: DeformSettings): boolean {
    const editor = this.editor;
    if (editor.selection.size === 0) return false;
    if (this.keyed?.(factor)) {
      this.factor = factor;
      this.restScene = editor.scene;
      this.restSelection = editor.selection;
      this.produced = editor.scene;
      return true;
    }
    const rest = this.rest;
    let scene: SceneDoc;
    if (factor === 1) {
      scene = rest;
    } else {
      let result: DeformResult;
      try {
        result = this.core.deform(rest, this.request(factor, settings));
      } catch (e) {
        editor.say(messageOf(e), true);
        return false;
      }
      scene = result.scene;
      this.areas = {
        before: result.areas.reduce((a, r) => a + r.before, 0),
        after: result.areas.reduce((a, r) => a + r.after, 0),
      };
    }
    this.factor = factor;
    this.show(scene);
    return true;
  }

  /** Make the shown result the rest shape; the slider reads 1.00 again. */
  apply(): void {
    const editor = this.editor;
    this.restScene = editor.scene;
    this.restSelection = editor.selection;
    this.produced = null;
    this.factor = 1;
    editor.say("Squash & stretch applied: this is the new rest shape");
  }

  /** Back to the rest shape (one undo step); the slider reads 1.00. */
  reset(): void {
    const rest = this.rest;
    this.factor = 1;
    this.show(rest);
  }

  private show(scene: SceneDoc): void {
    this.producing = true;
    try {
      this.editor.replaceScene(scene);
    } finally {
      this.producing = false;
    }
    this.produced = this.editor.scene;
  }
}
