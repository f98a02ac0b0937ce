/**
 * Undo/redo of the document (the rest shape and its animation), seen through the timeline: the
 * editor reads the pose at the current time, and every edit it makes to that pose is carried
 * back into the document by `absorbEdit` (a keyed value gets a key, an unkeyed one edits the
 * rest shape). A scene without tracks is its own pose, so an editor without an animation works
 * on the document itself, exactly as before.
 *
 * Poses are cached per document state, so reading the same state twice gives the same object
 * (the views and the history compare by reference).
 */
import { History } from "../doc/history";
import { absorbEdit, isAnimated } from "../doc/animation";
import type { SceneDoc } from "../doc/scene";
import { messageOf } from "../util/errors";
import type { Drawing } from "./editor";

export type Pose = (scene: SceneDoc, time: number) => SceneDoc;

/** The most poses kept per document state. */
const MAX_CACHED_POSES = 4096;

export class PosedHistory {
  private readonly inner: History<Drawing>;
  /** Poses of each document state by time: a looping playback computes each frame once. */
  private readonly poses = new WeakMap<Drawing, Map<number, Drawing>>();
  /** Seconds: the time whose pose the editor shows and edits. */
  private at = 0;

  constructor(
    initial: Drawing,
    private readonly pose: Pose | null,
    /** Told why an edit of the pose could not be carried back (nothing changes then). */
    private readonly refuse: (message: string) => void,
  ) {
    this.inner = new History<Drawing>(initial);
  }

  get time(): number {
    return this.at;
  }

  set time(t: number) {
    this.at = t;
  }

  /** The document itself: what is saved. */
  get rest(): Drawing {
    return this.inner.current;
  }

  /** The pose at the current time (the document itself when it has no tracks). */
  get current(): Drawing {
    return this.posed(this.inner.current);
  }

  get gestureBase(): Drawing | null {
    const base = this.inner.gestureBase;
    return base && this.posed(base);
  }

  get canUndo(): boolean {
    return this.inner.canUndo;
  }

  get canRedo(): boolean {
    return this.inner.canRedo;
  }

  get inGesture(): boolean {
    return this.inner.inGesture;
  }

  /** One edit of the pose: one undo step (or part of the gesture in progress). */
  commit(next: Drawing): void {
    const carried = this.carry(next);
    if (carried) this.inner.commit(carried);
  }

  replace(next: Drawing): void {
    const carried = this.carry(next);
    if (carried) this.inner.replace(carried);
  }

  /** One edit of the document itself (a key, an opened file): one undo step. */
  commitRest(next: Drawing): void {
    this.inner.commit(next);
  }

  begin(): void {
    this.inner.begin();
  }

  end(): void {
    this.inner.end();
  }

  cancel(): void {
    this.inner.cancel();
  }

  undo(): boolean {
    return this.inner.undo();
  }

  redo(): boolean {
    return this.inner.redo();
  }

  reset(state: Drawing): void {
    this.inner.reset(state);
  }

  private posed(rest: Drawing): Drawing {
    if (!this.pose || !isAnimated(rest.scene)) return rest;
    let byTime = this.poses.get(rest);
    const known = byTime?.get(this.at);
    if (known) return known;
    let drawing: Drawing;
    try {
      drawing = { scene: this.pose(rest.scene, this.at), pending: rest.pending };
    } catch (e) {
      // The rest shape is shown instead (its tracks left out), and edits go to it.
      this.refuse(messageOf(e));
      const { animation: _tracks, ...still } = rest.scene;
      drawing = { scene: still, pending: rest.pending };
    }
    if (!byTime) {
      byTime = new Map();
      this.poses.set(rest, byTime);
    }
    // An hour at 240 fps has 864 000 frames: keep the last few thousand poses of a state.
    if (byTime.size >= MAX_CACHED_POSES) byTime.clear();
    byTime.set(this.at, drawing);
    return drawing;
  }

  /** The document that `next` (an edit of the current pose) makes, or null when refused. */
  private carry(next: Drawing): Drawing | null {
    const rest = this.inner.current;
    const shown = this.current;
    if (next === shown) return rest;
    if (shown === rest) return next;
    if (next.scene === shown.scene) return { scene: rest.scene, pending: next.pending };
    const out = absorbEdit(rest.scene, shown.scene, next.scene, this.at);
    if (!out.ok) {
      this.refuse(out.message);
      return null;
    }
    return { scene: out.scene, pending: next.pending };
  }
}
