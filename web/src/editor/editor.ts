/**
 * The editor's state, headless: the drawing (scene + ungrouped points) under undo/redo, and the
 * session around it (selection, the point window, camera, view, deformation locks). No DOM here:
 * the UI reads this state and calls these methods; tests drive it the same way.
 */
import {
  type CapDoc,
  type ColorMode,
  type OutlineMode,
  type Pair,
  type PointDoc,
  type SceneDoc,
  type StrokeDoc,
  DEFAULT_DEGREE,
  emptyScene,
  freshStrokeId,
  minimumPoints,
} from "../doc/scene";
import { History } from "../doc/history";
import { copyStrokes, insertCopies, moveStrokeTo, reorderStrokes, translateStrokes, type Reorder } from "../doc/edit";
import type { Core } from "../core/types";
import { messageOf } from "../util/errors";

/** What undo/redo steps through. */
export interface Drawing {
  scene: SceneDoc;
  /** Control points placed but not yet grouped into a stroke, in the order drawn. */
  pending: PointDoc[];
}

/** A control point: of a stroke, or (stroke = null) one of the ungrouped points. */
export interface PointRef {
  stroke: string | null;
  index: number;
}

/** The attributes the point window edits; a new point starts from the last confirmed one. */
export interface PointAttributes {
  r: Pair<number>;
  color: Pair<string>;
  outer: Pair<string | null>;
}

/** The open point window: for a new point at (x, y), or for an existing point. */
export interface Placement {
  x: number;
  y: number;
  attrs: PointAttributes;
  /** The point being edited; null while placing a new one. */
  editing: PointRef | null;
  /** Distinguishes one opening of the window from the next. */
  serial: number;
}

export type ViewMode = "construction" | "flat" | "diffused";

export interface Camera {
  /** Screen pixels per canvas pixel. */
  zoom: number;
  /** Screen position of the canvas origin. */
  x: number;
  y: number;
}

/** A radius of a stroke's control point, as kept by a deformation lock. */
export interface RadiusRef {
  stroke: string;
  index: number;
  side: 0 | 1;
}

/** A control point of a stroke (a fixed point of a deformation). */
export interface StrokePointRef {
  stroke: string;
  index: number;
}

/** An axis-aligned box in canvas pixels. */
export interface Rect {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

/** What the editor itself asks of the core: which stroke is where. */
export type EditorCore = Pick<Core, "strokeAt" | "strokeBounds">;

export type GroupResult = { ok: true; id: string; parent: string | null } | { ok: false; message: string };

/** Largest radius the editor will set by dragging (the format's bound is the core's). */
export const MAX_DRAG_RADIUS = 1000;
export const MIN_ZOOM = 0.05;
/** How far a duplicate lands from its original, canvas pixels down and right. */
export const DUPLICATE_OFFSET = 10;
export const MAX_ZOOM = 40;

export const DEFAULT_ATTRIBUTES: PointAttributes = {
  r: [20, 20],
  color: ["#e53935", "#1e88e5"],
  outer: [null, null],
};

type Listener = () => void;

export class Editor {
  private readonly history: History<Drawing>;
  private readonly listeners = new Set<Listener>();
  private placements = 0;

  selection: ReadonlySet<string> = new Set();
  /** The rubber band being drawn by the Select tool, or null. */
  brush: Rect | null = null;
  /** The active tool's id (see tools/index.ts). */
  tool = "points";
  /** Lock mode: a click on a circle locks that radius, on a point fixes it. */
  lockMode = false;
  placement: Placement | null = null;
  lastAttributes: PointAttributes = DEFAULT_ATTRIBUTES;
  view: ViewMode = "construction";
  camera: Camera = { zoom: 1, x: 0, y: 0 };
  /** Radii kept during deformation. */
  lockedRadii: readonly RadiusRef[] = [];
  /** Control points kept in place during deformation. */
  fixedPoints: readonly StrokePointRef[] = [];
  /** The last message for the status line (an error or a hint), or null. */
  message: { text: string; error: boolean } | null = null;
  /** Counts every change of the drawing; views cache on it. */
  revision = 0;

  constructor(
    readonly core: EditorCore | null = null,
    scene: SceneDoc = emptyScene(),
  ) {
    this.history = new History<Drawing>({ scene, pending: [] });
  }

  // ---- reading ----

  get drawing(): Drawing {
    return this.history.current;
  }

  get scene(): SceneDoc {
    return this.history.current.scene;
  }

  get pending(): readonly PointDoc[] {
    return this.history.current.pending;
  }

  get canUndo(): boolean {
    return this.history.canUndo;
  }

  get canRedo(): boolean {
    return this.history.canRedo;
  }

  get inGesture(): boolean {
    return this.history.inGesture;
  }

  stroke(id: string): StrokeDoc | undefined {
    return this.scene.strokes.find((s) => s.id === id);
  }

  point(ref: PointRef): PointDoc | undefined {
    if (ref.stroke === null) return this.pending[ref.index];
    return this.stroke(ref.stroke)?.points[ref.index];
  }

  subscribe(listener: Listener): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  // ---- the point window ----

  /** Open the window for a new point at (x, y), starting from the last confirmed attributes. */
  openPlacement(x: number, y: number): void {
    this.closeWindowEdit();
    this.placement = { x, y, attrs: copyAttributes(this.lastAttributes), editing: null, serial: ++this.placements };
    this.emit();
  }

  /** Reopen the window of an existing point; its edits show live and are one undo step. */
  openPointWindow(ref: PointRef): void {
    const point = this.point(ref);
    if (!point) return;
    this.closeWindowEdit();
    this.history.begin();
    this.placement = { x: point.x, y: point.y, attrs: attributesOf(point), editing: { ...ref }, serial: ++this.placements };
    this.emit();
  }

  /** Change the window's values; the circles (and, for an existing point, the stroke) follow. */
  updatePlacement(change: Partial<PointAttributes>): void {
    const placement = this.placement;
    if (!placement) return;
    const attrs: PointAttributes = {
      r: sanitizeRadii(change.r ?? placement.attrs.r),
      color: [...(change.color ?? placement.attrs.color)] as Pair<string>,
      outer: [...(change.outer ?? placement.attrs.outer)] as Pair<string | null>,
    };
    this.placement = { ...placement, attrs };
    if (placement.editing) {
      const ref = placement.editing;
      this.history.replace(this.withPoint(this.drawing, ref, (p) => withAttributes(p, attrs)));
      this.changed();
    } else {
      this.emit();
    }
  }

  confirmPlacement(): void {
    const placement = this.placement;
    if (!placement) return;
    this.placement = null;
    this.lastAttributes = copyAttributes(placement.attrs);
    if (placement.editing) {
      this.history.end();
      this.changed();
      return;
    }
    const point = withAttributes({ x: placement.x, y: placement.y, r: [0, 0], color: ["#000000", "#000000"] }, placement.attrs);
    const drawing = this.drawing;
    this.history.commit({ scene: drawing.scene, pending: [...drawing.pending, point] });
    const needed = minimumPoints(DEFAULT_DEGREE) - this.pending.length;
    this.say(
      needed > 0
        ? `${this.pending.length} point${this.pending.length === 1 ? "" : "s"} placed; ${needed} more for a stroke`
        : `${this.pending.length} points placed; right-click to make them a stroke`,
    );
    this.changed();
  }

  cancelPlacement(): void {
    if (!this.placement) return;
    const editing = this.placement.editing;
    this.placement = null;
    if (editing) {
      this.history.cancel();
      this.changed();
    } else {
      this.emit();
    }
  }

  private closeWindowEdit(): void {
    if (this.placement?.editing) this.confirmPlacement();
    this.placement = null;
  }

  // ---- grouping ----

  /**
   * Group every ungrouped point, in the order drawn, into a new stroke of the default degree.
   * When every point lies inside one stroke's painted region, the new stroke is a marking of
   * the innermost such stroke (its `parent`), and follows it when it deforms.
   */
  group(): GroupResult {
    this.closeWindowEdit();
    const { scene, pending } = this.drawing;
    const needed = minimumPoints(DEFAULT_DEGREE) - pending.length;
    if (needed > 0) {
      const message =
        pending.length === 0
          ? `No points to group: click to place at least ${minimumPoints(DEFAULT_DEGREE)} control points first`
          : `A stroke of degree ${DEFAULT_DEGREE} needs ${minimumPoints(DEFAULT_DEGREE)} points: place ${needed} more`;
      this.say(message, true);
      return { ok: false, message };
    }
    const parent = this.commonParent(scene, pending);
    const id = freshStrokeId(scene);
    const stroke: StrokeDoc = {
      id,
      degree: DEFAULT_DEGREE,
      colorMode: "linear",
      outlineMode: "exact",
      caps: { start: { shape: "round" }, end: { shape: "round" } },
      points: pending.map(copyPoint),
    };
    if (parent !== null) stroke.parent = parent;
    this.history.commit({ scene: { ...scene, strokes: [...scene.strokes, stroke] }, pending: [] });
    this.selection = new Set([id]);
    this.say(parent ? `Stroke ${id} made, a marking of ${parent}` : `Stroke ${id} made`);
    this.changed();
    return { ok: true, id, parent };
  }

  private commonParent(scene: SceneDoc, points: readonly PointDoc[]): string | null {
    if (!this.core || scene.strokes.length === 0) return null;
    let parent: string | null | undefined;
    for (const p of points) {
      const inside = this.core.strokeAt(scene, p.x, p.y);
      if (inside === null) return null;
      if (parent === undefined) parent = inside;
      else if (parent !== inside) return null;
    }
    return parent ?? null;
  }

  // ---- edits ----

  /** Start a gesture: everything until `endGesture` is one undo step. */
  beginGesture(): void {
    this.history.begin();
  }

  endGesture(): void {
    this.history.end();
    this.changed();
  }

  cancelGesture(): void {
    this.history.cancel();
    this.changed();
  }

  movePoint(ref: PointRef, x: number, y: number): void {
    if (!Number.isFinite(x) || !Number.isFinite(y)) return;
    this.apply(this.withPoint(this.drawing, ref, (p) => ({ ...p, x, y })));
  }

  setRadius(ref: PointRef, side: 0 | 1, radius: number): void {
    if (!Number.isFinite(radius)) return;
    const r = clampRadius(radius);
    this.apply(
      this.withPoint(this.drawing, ref, (p) => {
        const radii: Pair<number> = [...p.r];
        radii[side] = r;
        return { ...p, r: radii };
      }),
    );
  }

  setPointAttributes(ref: PointRef, attrs: PointAttributes): void {
    this.apply(this.withPoint(this.drawing, ref, (p) => withAttributes(p, attrs)));
  }

  /** Change a stroke's settings from the side panel. A degree needing more points is refused. */
  setStroke(
    id: string,
    patch: Partial<{ degree: number; colorMode: ColorMode; outlineMode: OutlineMode; start: CapDoc; end: CapDoc }>,
  ): boolean {
    const stroke = this.stroke(id);
    if (!stroke) return false;
    if (patch.degree !== undefined) {
      if (!Number.isInteger(patch.degree) || patch.degree < 1 || patch.degree > 5) {
        this.say(`Degree must be a whole number from 1 to 5, not ${patch.degree}`, true);
        return false;
      }
      if (stroke.points.length < minimumPoints(patch.degree)) {
        this.say(
          `Degree ${patch.degree} needs ${minimumPoints(patch.degree)} control points; stroke ${id} has ${stroke.points.length}`,
          true,
        );
        return false;
      }
    }
    const caps = stroke.caps ?? { start: { shape: "round" }, end: { shape: "round" } };
    const next: StrokeDoc = {
      ...stroke,
      degree: patch.degree ?? stroke.degree,
      colorMode: patch.colorMode ?? stroke.colorMode ?? "linear",
      outlineMode: patch.outlineMode ?? stroke.outlineMode ?? "exact",
      caps: { start: patch.start ?? caps.start, end: patch.end ?? caps.end },
    };
    this.apply(this.withStroke(this.drawing, id, () => next));
    return true;
  }

  // ---- whole strokes ----

  /** The selected strokes that a move takes along. */
  selectionMovable(): string[] {
    return this.scene.strokes.filter((s) => this.selection.has(s.id)).map((s) => s.id);
  }

  /** Move the selection (and its markings) by (dx, dy); inside a gesture, part of it. */
  translateSelection(dx: number, dy: number): void {
    this.apply({ scene: translateStrokes(this.scene, this.selectionMovable(), dx, dy), pending: this.drawing.pending });
  }

  /** Arrow keys: move the selection by (dx, dy), one undo step per press. */
  nudge(dx: number, dy: number): boolean {
    if (this.selection.size === 0) return false;
    this.translateSelection(dx, dy);
    return true;
  }

  /** Ctrl/Cmd+D: copies of the selection (with its markings) 10 px down and right, selected. */
  duplicate(): boolean {
    if (this.selection.size === 0) {
      this.say("Select strokes to duplicate", true);
      return false;
    }
    this.insertStrokes(copyStrokes(this.scene, this.selectionMovable()), DUPLICATE_OFFSET, DUPLICATE_OFFSET);
    return true;
  }

  /** Add `strokes` on top under fresh ids, moved by (dx, dy), and select them; one undo step. */
  insertStrokes(strokes: readonly StrokeDoc[], dx = 0, dy = 0): string[] {
    if (strokes.length === 0) return [];
    const { scene, ids } = insertCopies(this.scene, strokes, dx, dy);
    this.apply({ scene, pending: this.drawing.pending });
    this.selection = new Set(ids);
    this.say(`${ids.length} stroke${ids.length === 1 ? "" : "s"} added: ${ids.join(", ")}`);
    return ids;
  }

  /** Ctrl/Cmd+] and [ (Shift: to the front, to the back). */
  reorder(how: Reorder): boolean {
    const next = reorderStrokes(this.scene, this.selection, how);
    if (next === this.scene) return false;
    this.apply({ scene: next, pending: this.drawing.pending });
    return true;
  }

  /** The stroke list's drag: stroke `id` to place `index` in the drawing order. */
  moveStrokeTo(id: string, index: number): void {
    this.apply({ scene: moveStrokeTo(this.scene, id, index), pending: this.drawing.pending });
  }

  /** Replace the whole scene (deformation result, opened file): one undo step. */
  replaceScene(scene: SceneDoc): void {
    this.apply({ scene, pending: this.drawing.pending });
  }

  /** Open a scene: undoable, selection and window cleared. */
  loadScene(scene: SceneDoc, pending: PointDoc[] = []): void {
    this.placement = null;
    this.history.cancel();
    this.history.commit({ scene, pending });
    this.selection = new Set();
    this.lockedRadii = [];
    this.fixedPoints = [];
    this.changed();
  }

  /** Start afresh from a saved drawing, with nothing to undo (used on start-up). */
  restore(drawing: Drawing): void {
    this.history.reset(drawing);
    this.selection = new Set();
    this.changed();
  }

  /**
   * Delete the selected strokes (their markings lose their parent), or, with no stroke
   * selected, the last ungrouped point.
   */
  deleteSelection(): boolean {
    const { scene, pending } = this.drawing;
    if (this.selection.size === 0) {
      if (pending.length === 0) return false;
      this.history.commit({ scene, pending: pending.slice(0, -1) });
      this.changed();
      return true;
    }
    const gone = this.selection;
    const strokes = scene.strokes
      .filter((s) => !gone.has(s.id))
      .map((s) => {
        if (s.parent === undefined || !gone.has(s.parent)) return s;
        const { parent: _dropped, ...rest } = s;
        return rest;
      });
    this.history.commit({ scene: { ...scene, strokes }, pending });
    this.lockedRadii = this.lockedRadii.filter((k) => !gone.has(k.stroke));
    this.fixedPoints = this.fixedPoints.filter((k) => !gone.has(k.stroke));
    this.selection = new Set();
    this.changed();
    return true;
  }

  undo(): boolean {
    if (this.placement) this.cancelPlacement();
    // An unfinished gesture (a slider still held) becomes a step of its own first.
    if (this.history.inGesture) this.history.end();
    const done = this.history.undo();
    if (done) this.afterTimeTravel();
    return done;
  }

  redo(): boolean {
    if (this.placement) this.cancelPlacement();
    const done = this.history.redo();
    if (done) this.afterTimeTravel();
    return done;
  }

  private afterTimeTravel(): void {
    const ids = new Set(this.scene.strokes.map((s) => s.id));
    this.selection = new Set([...this.selection].filter((id) => ids.has(id)));
    this.changed();
  }

  // ---- selection, locks, view ----

  select(ids: Iterable<string>, additive = false): void {
    const next = new Set(additive ? this.selection : []);
    for (const id of ids) {
      if (additive && next.has(id)) next.delete(id);
      else if (this.stroke(id)) next.add(id);
    }
    this.selection = next;
    this.emit();
  }

  /** Select every stroke (Ctrl/Cmd+A). */
  selectAll(): void {
    this.select(this.scene.strokes.map((s) => s.id));
  }

  /** Show the rubber band and select what it holds; `null` takes the band away. */
  setBrush(band: Rect | null, ids: Iterable<string> = this.selection): void {
    this.brush = band;
    this.select(ids);
  }

  setTool(id: string): void {
    this.tool = id;
    this.emit();
  }

  setLockMode(on: boolean): void {
    this.lockMode = on;
    this.emit();
  }

  isLocked(stroke: string, index: number, side: 0 | 1): boolean {
    return this.lockedRadii.some((k) => k.stroke === stroke && k.index === index && k.side === side);
  }

  isFixed(stroke: string, index: number): boolean {
    return this.fixedPoints.some((k) => k.stroke === stroke && k.index === index);
  }

  toggleLockedRadius(ref: RadiusRef): void {
    const { stroke, index, side } = ref;
    this.lockedRadii = this.isLocked(stroke, index, side)
      ? this.lockedRadii.filter((k) => !(k.stroke === stroke && k.index === index && k.side === side))
      : [...this.lockedRadii, { stroke, index, side }];
    this.emit();
  }

  toggleFixedPoint(ref: StrokePointRef): void {
    const { stroke, index } = ref;
    this.fixedPoints = this.isFixed(stroke, index)
      ? this.fixedPoints.filter((k) => !(k.stroke === stroke && k.index === index))
      : [...this.fixedPoints, { stroke, index }];
    this.emit();
  }

  // ---- asking the core where strokes are ----

  /** The innermost stroke whose painted body holds (x, y), or null. */
  strokeAt(x: number, y: number): string | null {
    if (!this.core || this.scene.strokes.length === 0) return null;
    try {
      return this.core.strokeAt(this.scene, x, y);
    } catch (e) {
      this.say(messageOf(e), true);
      return null;
    }
  }

  /** The painted bounding box of each stroke the core can draw. */
  strokeBounds(): Map<string, Rect> {
    const out = new Map<string, Rect>();
    if (!this.core) return out;
    try {
      for (const b of this.core.strokeBounds(this.scene)) out.set(b.id, b);
    } catch (e) {
      this.say(messageOf(e), true);
    }
    return out;
  }

  setView(view: ViewMode): void {
    this.view = view;
    this.emit();
  }

  setCamera(camera: Camera): void {
    const zoom = Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, camera.zoom));
    if (!Number.isFinite(zoom) || !Number.isFinite(camera.x) || !Number.isFinite(camera.y)) return;
    this.camera = { zoom, x: camera.x, y: camera.y };
    this.emit();
  }

  /** Zoom by `factor` keeping the canvas point under screen (sx, sy) in place. */
  zoomAt(sx: number, sy: number, factor: number): void {
    const { zoom, x, y } = this.camera;
    const next = Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, zoom * factor));
    const cx = (sx - x) / zoom;
    const cy = (sy - y) / zoom;
    this.setCamera({ zoom: next, x: sx - cx * next, y: sy - cy * next });
  }

  /** Fit the canvas into a viewport of the given size with a margin. */
  zoomToFit(viewWidth: number, viewHeight: number, margin = 24): void {
    const { width, height } = this.scene.canvas;
    const zoom = Math.max(MIN_ZOOM, Math.min((viewWidth - 2 * margin) / width, (viewHeight - 2 * margin) / height));
    this.setCamera({ zoom, x: (viewWidth - width * zoom) / 2, y: (viewHeight - height * zoom) / 2 });
  }

  toCanvas(sx: number, sy: number): { x: number; y: number } {
    const { zoom, x, y } = this.camera;
    return { x: (sx - x) / zoom, y: (sy - y) / zoom };
  }

  say(text: string, error = false): void {
    this.message = { text, error };
    this.emit();
  }

  // ---- plumbing ----

  private apply(next: Drawing): void {
    if (next === this.drawing) return;
    this.history.commit(next);
    this.changed();
  }

  private withStroke(drawing: Drawing, id: string, f: (s: StrokeDoc) => StrokeDoc): Drawing {
    const index = drawing.scene.strokes.findIndex((s) => s.id === id);
    const stroke = drawing.scene.strokes[index];
    if (!stroke) return drawing;
    const strokes = [...drawing.scene.strokes];
    strokes[index] = f(stroke);
    return { scene: { ...drawing.scene, strokes }, pending: drawing.pending };
  }

  private withPoint(drawing: Drawing, ref: PointRef, f: (p: PointDoc) => PointDoc): Drawing {
    if (ref.stroke === null) {
      const point = drawing.pending[ref.index];
      if (!point) return drawing;
      const pending = [...drawing.pending];
      pending[ref.index] = f(point);
      return { scene: drawing.scene, pending };
    }
    return this.withStroke(drawing, ref.stroke, (s) => {
      const point = s.points[ref.index];
      if (!point) return s;
      const points = [...s.points];
      points[ref.index] = f(point);
      return { ...s, points };
    });
  }

  private changed(): void {
    this.revision++;
    this.emit();
  }

  private emit(): void {
    for (const listener of this.listeners) listener();
  }
}

export function clampRadius(r: number): number {
  return Math.min(MAX_DRAG_RADIUS, Math.max(0, r));
}

function sanitizeRadii(r: Pair<number>): Pair<number> {
  return [Number.isFinite(r[0]) ? clampRadius(r[0]) : 0, Number.isFinite(r[1]) ? clampRadius(r[1]) : 0];
}

export function attributesOf(p: PointDoc): PointAttributes {
  return { r: [...p.r], color: [...p.color], outer: p.outer ? [...p.outer] : [null, null] };
}

function copyAttributes(a: PointAttributes): PointAttributes {
  return { r: [...a.r], color: [...a.color], outer: [...a.outer] };
}

function withAttributes(p: PointDoc, a: PointAttributes): PointDoc {
  const point: PointDoc = { x: p.x, y: p.y, r: [...a.r], color: [...a.color] };
  if (a.outer[0] !== null || a.outer[1] !== null) point.outer = [...a.outer];
  return point;
}

function copyPoint(p: PointDoc): PointDoc {
  const point: PointDoc = { x: p.x, y: p.y, r: [...p.r], color: [...p.color] };
  if (p.outer) point.outer = [...p.outer];
  return point;
}
