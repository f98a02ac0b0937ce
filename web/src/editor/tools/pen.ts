/**
 * The Pen tool (P): draw a stroke freehand. Every sample the browser has (coalesced events
 * included) goes to the core: while the pointer moves, a cheap preview stroke (the core's
 * `previewStroke`); on pen-up, the fitted stroke (`fitStroke`: as few control points as the
 * tolerance allows, the pen's pressure to the width and its tilt to the two radii, a mouse's
 * speed to the width), selected, its points editable as any stroke's. The whole stroke is one
 * undo step. The colours are the point window's last values; the settings are the side panel's.
 *
 * Palm rejection: while a pen is down, and for a moment after it was last seen, touches are
 * ignored (a hand resting on the screen is not a finger drawing).
 *
 * States: idle → drawing → (up) idle, one stroke more
 *         idle → panning → idle   (Space+drag, middle button)
 */
import type { Editor } from "../editor";
import { freshStrokeId, type SceneDoc } from "../../doc/scene";
import { messageOf } from "../../util/errors";
import { SampleBuffer, fitRequest } from "../freehand";
import { isPan, moveHandle } from "./handles";
import type { PenSample, PointerInput, Tool, ToolSpec } from "./tool";

/** How long after a pen was last seen touches stay ignored, ms. */
export const PALM_REJECTION_MS = 1000;

type State =
  | { name: "idle" }
  | { name: "panning"; sx: number; sy: number }
  | { name: "drawing"; pointerId: number | undefined; pointerType: string; id: string; base: SceneDoc; samples: SampleBuffer };

export class PenTool implements Tool {
  private current: State = { name: "idle" };
  private penDown = false;
  private lastPenTime = -Infinity;

  constructor(private readonly editor: Editor) {}

  get state(): string {
    return this.current.name;
  }

  rejectsTouch(time: number): boolean {
    return this.penDown || time - this.lastPenTime < PALM_REJECTION_MS;
  }

  down(e: PointerInput): void {
    const editor = this.editor;
    const type = e.pointerType ?? "mouse";
    this.notePen(e);
    if (this.current.name !== "idle") return; // a second pointer while drawing
    if (type === "touch" && this.rejectsTouch(e.time ?? 0)) return;
    if (isPan(e)) {
      this.current = { name: "panning", sx: e.sx, sy: e.sy };
      return;
    }
    if (e.button !== 0) return;
    if (!editor.core) {
      editor.say("The core is not loaded: the Pen tool cannot draw", true);
      return;
    }
    if (editor.placement) editor.cancelPlacement();
    if (type === "pen") this.penDown = true;
    const base = editor.scene;
    const samples = new SampleBuffer(type === "pen");
    this.current = { name: "drawing", pointerId: e.pointerId, pointerType: type, id: freshStrokeId(base), base, samples };
    editor.beginGesture();
    samples.push(sampleOf(e));
    this.preview();
  }

  move(e: PointerInput): void {
    this.notePen(e);
    const s = this.current;
    if (s.name === "panning") {
      const next = moveHandle(this.editor, s, e);
      this.current = next === "idle" ? { name: "idle" } : { name: "panning", sx: e.sx, sy: e.sy };
      return;
    }
    if (s.name !== "drawing" || !this.samePointer(s, e)) return;
    const batch = e.coalesced && e.coalesced.length > 0 ? e.coalesced : [sampleOf(e)];
    for (const sample of batch) s.samples.push(sample);
    this.preview();
  }

  up(e: PointerInput): void {
    this.notePen(e);
    const s = this.current;
    if (s.name === "panning") {
      this.current = { name: "idle" };
      return;
    }
    if (s.name !== "drawing" || !this.samePointer(s, e)) return;
    this.current = { name: "idle" };
    if (s.pointerType === "pen") this.penDown = false;
    // The lift is a sample too (its zero pressure counts as the last non-zero one, in the core).
    s.samples.push(sampleOf(e));
    const editor = this.editor;
    const core = editor.core;
    if (!core) return;
    try {
      const request = fitRequest(editor.pen, s.pointerType, editor.lastAttributes.color, s.id);
      const { stroke, stats } = core.fitStroke(s.samples.samples(), request);
      editor.replaceScene({ ...s.base, strokes: [...s.base.strokes, stroke] });
      editor.endGesture();
      editor.select([s.id]);
      const what = stats.dot ? "a dot" : `${stats.controlPoints} control points`;
      editor.say(`Stroke ${s.id} drawn: ${stats.samples} samples, ${what}, within ${stats.maxErrorPx.toFixed(2)} px`);
    } catch (err) {
      editor.cancelGesture();
      editor.say(`The stroke could not be fitted: ${messageOf(err)}`, true);
    }
  }

  doubleClick(_e: PointerInput): void {}

  contextMenu(_e: PointerInput): void {
    this.cancel();
  }

  cancel(): void {
    const s = this.current;
    this.current = { name: "idle" };
    if (s.name === "drawing") {
      if (s.pointerType === "pen") this.penDown = false;
      this.editor.cancelGesture();
    }
  }

  cursor(): string {
    return "crosshair";
  }

  private samePointer(s: { pointerId: number | undefined }, e: PointerInput): boolean {
    return s.pointerId === undefined || e.pointerId === undefined || s.pointerId === e.pointerId;
  }

  private notePen(e: PointerInput): void {
    if (e.pointerType === "pen" && e.time !== undefined) this.lastPenTime = Math.max(this.lastPenTime, e.time);
  }

  /** The stroke so far as the core previews it, in place of the one being drawn. */
  private preview(): void {
    const s = this.current;
    const editor = this.editor;
    if (s.name !== "drawing" || !editor.core) return;
    try {
      const request = fitRequest(editor.pen, s.pointerType, editor.lastAttributes.color, s.id);
      const stroke = editor.core.previewStroke(s.samples.samples(), request);
      editor.replaceScene({ ...s.base, strokes: [...s.base.strokes, stroke] });
    } catch (err) {
      editor.say(`No preview: ${messageOf(err)}`, true);
    }
  }
}

function sampleOf(e: PointerInput): PenSample {
  return { x: e.x, y: e.y, pressure: e.pressure, tiltX: e.tiltX, tiltY: e.tiltY, time: e.time };
}

export const penTool: ToolSpec = {
  id: "pen",
  label: "Pen",
  shortcut: "p",
  hint: "draw a stroke freehand: pressure sets the width, tilt the two sides",
  create: (editor) => new PenTool(editor),
};
