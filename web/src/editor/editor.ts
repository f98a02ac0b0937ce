/**
 * The editor's state, headless: the drawing (scene + ungrouped points) under undo/redo, and the
 * session around it (selection, the point window, camera, view, deformation locks). No DOM here:
 * the UI reads this state and calls these methods; tests drive it the same way.
 */
import {
  type CanvasDoc,
  type CapDoc,
  type ColorMode,
  type OutlineMode,
  type Pair,
  type PointDoc,
  type SceneDoc,
  type StrokeDoc,
  emptyScene,
  freshStrokeId,
  minimumPoints,
  formatRules,
  defaultCaps,
} from "../doc/scene";
import { PosedHistory } from "./posed";
import type { AnimationDoc } from "../doc/animation";
import {
  copyStrokes,
  insertCopies,
  moveStrokeTo,
  renameProblem,
  renameStroke,
  reorderStrokes,
  subScene,
  transformStrokes,
  translateStrokes,
  type Reorder,
  type BoxTransform,
} from "../doc/edit";
import type { Core, StrokeIndexView } from "../core/types";
import { messageOf } from "../util/errors";
import { GeometryCache } from "../view/geometryCache";
import { hitTest } from "./hit";
import { DEFAULT_PEN_SETTINGS, checkPenSettings, type PenSettings } from "./freehand";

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
export type EditorCore = Pick<
  Core,
  "strokeAt" | "strokeIndex" | "strokeBounds" | "geometry" | "capFramePoint" | "capFrameCoordinates" | "followParents" | "insertPoint" | "fitStroke" | "previewStroke"
> &
  Partial<Pick<Core, "sceneAt">>;

export type GroupResult = { ok: true; id: string; parent: string | null } | { ok: false; message: string };

/** Largest radius the editor will set by dragging (the format's bound is the core's). */
export const MAX_DRAG_RADIUS = 1000;
export const MIN_ZOOM = 0.05;
/** How many recent colours the point window offers. */
export const RECENT_COLORS = 10;
/** How far a duplicate lands from its original, canvas pixels down and right. */
export const DUPLICATE_OFFSET = 10;
export const MAX_ZOOM = 40;

export const DEFAULT_ATTRIBUTES: PointAttributes = {
  r: [20, 20],
  color: ["#e53935", "#1e88e5"],
  outer: [null, null],
};

type Listener = () => void;

/** A handle on a custom cap's control point: which cap, which point, and where it is drawn. */
export interface CapHandle {
  stroke: string;
  end: 0 | 1;
  index: number;
  x: number;
  y: number;
}

export class Editor {
  private readonly history: PosedHistory;
  /** Each stroke's geometry from the core, kept while its record is unchanged (null: no core). */
  readonly geometry: GeometryCache | null;
  private readonly listeners = new Set<Listener>();
  private placements = 0;

  selection: ReadonlySet<string> = new Set();
  /** Control points picked for Delete (of selected strokes), in the order picked. */
  selectedPoints: readonly StrokePointRef[] = [];
  /** The rubber band being drawn by the Select tool, or null. */
  brush: Rect | null = null;
  /** The active tool's id (see tools/index.ts). */
  tool = "points";
  /** Lock mode: a click on a circle locks that radius, on a point fixes it. */
  lockMode = false;
  placement: Placement | null = null;
  lastAttributes: PointAttributes = DEFAULT_ATTRIBUTES;
  /** The Pen tool's settings (the side panel's Pen section). */
  pen: PenSettings = DEFAULT_PEN_SETTINGS;
  /** Colours of confirmed points, the latest first, each once (the point window's row). */
  recentColors: readonly string[] = [];
  view: ViewMode = "construction";
  /** The stroke under the pointer (its handles show in the construction view), or null. */
  hovered: string | null = null;
  /** "All handles": every stroke's control points and radius circles, not only the selection's. */
  allHandles = false;
  camera: Camera = { zoom: 1, x: 0, y: 0 };
  private boundsMemo: { scene: SceneDoc; selection: ReadonlySet<string>; out: Rect | null } | null = null;
  private flagsMemo: { scene: SceneDoc; hidden: ReadonlySet<string>; locked: ReadonlySet<string> } | null = null;
  private visibleMemo: { scene: SceneDoc; out: SceneDoc } | null = null;
  private hitMemo: { scene: SceneDoc; out: SceneDoc } | null = null;
  /** The core's spatial index over `reachableScene`, and the scene it was last updated to. */
  private index: { view: StrokeIndexView; scene: SceneDoc | null } | null = null;
  /** Whether an idle callback of `prepareIndexSoon` is waiting. */
  private indexIdle = false;
  /**
   * Whether the page is drawing something a slice a frame (the stage's construction lines of a
   * scene just opened): the index's reading in idle time and the autosave wait until it is
   * done, so that they take none of those frames' time.
   */
  framesBusy: () => boolean = () => false;
  /** Radii kept during deformation. */
  lockedRadii: readonly RadiusRef[] = [];
  /** Control points kept in place during deformation. */
  fixedPoints: readonly StrokePointRef[] = [];
  /** The last message for the status line (an error or a hint), or null. */
  message: { text: string; error: boolean } | null = null;
  /** Counts every change of the drawing; views cache on it. */
  revision = 0;
  /** Counts the changes of what is saved (not a new time on the timeline); autosave keys on it. */
  documentRevision = 0;
  /**
   * Counts the drawings opened (a file, a new drawing, the start-up's restore): the views drop
   * the pictures they made of the drawing before.
   */
  openings = 0;
  /** The `documentRevision` the last opening left (see `justOpened`). */
  private openedRevision = -1;

  constructor(
    readonly core: EditorCore | null = null,
    scene: SceneDoc = emptyScene(),
  ) {
    const pose = core?.sceneAt;
    this.history = new PosedHistory({ scene, pending: [] }, pose ? (s, t) => pose.call(core, s, t) : null, (m) => this.say(m, true));
    this.geometry = core ? new GeometryCache(core) : null;
  }

  // ---- reading ----

  /** What the editor shows and edits: the drawing, posed at the timeline's time when animated. */
  get drawing(): Drawing {
    return this.history.current;
  }

  /** The drawing itself, rest shape and animation: what is saved. */
  get document(): Drawing {
    return this.history.rest;
  }

  /** Seconds: the timeline's time, whose pose the editor shows. */
  get time(): number {
    return this.history.time;
  }

  setTime(time: number): void {
    if (!Number.isFinite(time) || time === this.history.time) return;
    this.history.time = time;
    // The pose changed, the document did not: views redraw, autosave has nothing new.
    this.revision++;
    this.emit();
  }

  /** Set (or, with undefined, remove) the document's animation: one undo step. */
  setAnimation(animation: AnimationDoc | undefined, message?: string): void {
    const { scene, pending } = this.history.rest;
    const { animation: _old, ...rest } = scene;
    this.history.commitRest({ scene: animation ? { ...rest, version: 2, animation } : rest, pending });
    if (message) this.say(message);
    this.changed();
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

  private get flags(): { hidden: ReadonlySet<string>; locked: ReadonlySet<string> } {
    const m = this.flagsMemo;
    if (m && m.scene === this.scene) return m;
    const strokes = this.scene.strokes;
    const next = {
      scene: this.scene,
      hidden: new Set(strokes.filter((s) => s.hidden).map((s) => s.id)),
      locked: new Set(strokes.filter((s) => s.locked).map((s) => s.id)),
    };
    this.flagsMemo = next;
    return next;
  }

  /** Strokes not drawn (and not hit): the strokes' `hidden` fields, kept in the file. */
  get hidden(): ReadonlySet<string> {
    return this.flags.hidden;
  }

  /** Strokes that canvas clicks, bands and moves leave alone: their `locked` fields. */
  get locked(): ReadonlySet<string> {
    return this.flags.locked;
  }

  /** The scene without its hidden strokes: what the views draw. */
  get visibleScene(): SceneDoc {
    const m = this.visibleMemo;
    if (m && m.scene === this.scene) return m.out;
    const hidden = this.hidden;
    const out = subScene(this.scene, (id) => !hidden.has(id));
    this.visibleMemo = { scene: this.scene, out };
    return out;
  }

  /** The scene without hidden and locked strokes: what canvas clicks and bands can reach. */
  get reachableScene(): SceneDoc {
    const m = this.hitMemo;
    if (m && m.scene === this.scene) return m.out;
    const { hidden, locked } = this;
    const out = subScene(this.scene, (id) => !hidden.has(id) && !locked.has(id));
    this.hitMemo = { scene: this.scene, out };
    return out;
  }

  /** Whether the canvas may grab stroke `id` (neither hidden nor locked). */
  reachable(id: string): boolean {
    return !this.hidden.has(id) && !this.locked.has(id);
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
      const next = this.withMarkingsFollowing(this.withPoint(this.drawing, ref, (p) => withAttributes(p, attrs)));
      if (next) this.history.replace(next);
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
    this.rememberColors(placement.attrs.color);
    if (placement.editing) {
      this.history.end();
      this.changed();
      return;
    }
    const point = withAttributes({ x: placement.x, y: placement.y, r: [0, 0], color: ["#000000", "#000000"] }, placement.attrs);
    const drawing = this.drawing;
    this.history.commit({ scene: drawing.scene, pending: [...drawing.pending, point] });
    const needed = minimumPoints(formatRules().defaultDegree) - this.pending.length;
    this.say(
      needed > 0
        ? `${this.pending.length} point${this.pending.length === 1 ? "" : "s"} placed; ${needed} more for a stroke`
        : `${this.pending.length} points placed; right-click to make them a stroke`,
    );
    this.changed();
  }

  /** Put `colors` first in the recent colours, each once, at most `RECENT_COLORS` kept. */
  private rememberColors(colors: readonly string[]): void {
    const next = [...new Set([...colors.map((c) => c.toLowerCase()), ...this.recentColors])];
    this.recentColors = next.slice(0, RECENT_COLORS);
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
    // A point whose window is still open is part of what the right-click groups, not lost.
    if (this.placement && !this.placement.editing) this.confirmPlacement();
    this.closeWindowEdit();
    const { scene, pending } = this.drawing;
    const degree = formatRules().defaultDegree;
    const needed = minimumPoints(degree) - pending.length;
    if (needed > 0) {
      const message =
        pending.length === 0
          ? `No points to group: click to place at least ${minimumPoints(degree)} control points first`
          : `A stroke of degree ${degree} needs ${minimumPoints(degree)} points: place ${needed} more`;
      this.say(message, true);
      return { ok: false, message };
    }
    const parent = this.commonParent(scene, pending);
    const id = freshStrokeId(scene);
    const stroke: StrokeDoc = {
      id,
      degree,
      colorMode: formatRules().defaultColorMode,
      outlineMode: formatRules().defaultOutlineMode,
      caps: defaultCaps(),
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
      const { minDegree, maxDegree } = formatRules();
      if (!Number.isInteger(patch.degree) || patch.degree < minDegree || patch.degree > maxDegree) {
        this.say(`Degree must be a whole number from ${minDegree} to ${maxDegree}, not ${patch.degree}`, true);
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
    const caps = stroke.caps ?? defaultCaps();
    const next: StrokeDoc = {
      ...stroke,
      degree: patch.degree ?? stroke.degree,
      colorMode: patch.colorMode ?? stroke.colorMode ?? formatRules().defaultColorMode,
      outlineMode: patch.outlineMode ?? stroke.outlineMode ?? formatRules().defaultOutlineMode,
      caps: { start: patch.start ?? caps.start, end: patch.end ?? caps.end },
    };
    this.apply(this.withStroke(this.drawing, id, () => next));
    return true;
  }

  // ---- custom caps ----

  /**
   * The control points of stroke `id`'s custom caps, placed on the canvas through each end's
   * local frame (the core's `CapFrame`). Empty for other caps or a stroke the core cannot draw.
   */
  capHandles(id: string): CapHandle[] {
    const stroke = this.stroke(id);
    if (!stroke || !this.core || !this.geometry) return [];
    const caps = stroke.caps ?? defaultCaps();
    const out: CapHandle[] = [];
    ([caps.start, caps.end] as const).forEach((cap, end) => {
      if (cap.shape !== "custom") return;
      const g = this.geometry!.get(this.scene, stroke);
      if (g instanceof Error) return;
      cap.points.forEach(([u, v], index) => {
        const p = this.core!.capFramePoint(g.capFrames[end]!, u, v);
        out.push({ stroke: id, end: end as 0 | 1, index, x: p.x, y: p.y });
      });
    });
    return out;
  }

  /**
   * Move point `index` of stroke `id`'s custom cap at `end` to the canvas point (x, y): its
   * (u, v) in the end's frame, kept within the format's bound. Inside a gesture, part of it.
   */
  moveCapPoint(id: string, end: 0 | 1, index: number, x: number, y: number): void {
    const stroke = this.stroke(id);
    if (!stroke || !this.core || !this.geometry || !Number.isFinite(x) || !Number.isFinite(y)) return;
    const caps = stroke.caps ?? defaultCaps();
    const cap = end === 0 ? caps.start : caps.end;
    if (cap.shape !== "custom" || !cap.points[index]) return;
    const g = this.geometry.get(this.scene, stroke);
    if (g instanceof Error) return;
    const uv = this.core.capFrameCoordinates(g.capFrames[end]!, x, y);
    if (!uv) {
      this.say(`The ${end === 0 ? "start" : "end"} cap of ${id} has an end radius of 0: its points cannot be placed by dragging`, true);
      return;
    }
    const bound = formatRules().maxCapCoordinate;
    const clamp = (v: number) => Math.min(bound, Math.max(-bound, v));
    const points = cap.points.map((p, i) => (i === index ? ([clamp(uv[0]), clamp(uv[1])] as Pair<number>) : p));
    const next: CapDoc = { shape: "custom", points };
    this.apply(this.withStroke(this.drawing, id, (s) => ({ ...s, caps: end === 0 ? { start: next, end: caps.end } : { start: caps.start, end: next } })));
  }

  // ---- whole strokes ----

  /** The selected strokes that a move takes along. */
  selectionMovable(): string[] {
    return this.scene.strokes.filter((s) => this.selection.has(s.id) && this.reachable(s.id)).map((s) => s.id);
  }

  /**
   * Give stroke `from` the id `to` (unique, not empty); markings' `parent`, the selection,
   * locks and the list's flags follow. One undo step; false (with the reason) when refused.
   */
  renameStroke(from: string, to: string): boolean {
    const problem = renameProblem(this.scene, from, to);
    if (problem) {
      this.say(`Not renamed: ${problem}`, true);
      return false;
    }
    if (to === from) return true;
    const swap = (id: string) => (id === from ? to : id);
    this.apply({ scene: renameStroke(this.scene, from, to), pending: this.drawing.pending });
    this.selection = new Set([...this.selection].map(swap));
    if (this.hovered !== null) this.hovered = swap(this.hovered);
    this.lockedRadii = this.lockedRadii.map((k) => ({ ...k, stroke: swap(k.stroke) }));
    this.fixedPoints = this.fixedPoints.map((k) => ({ ...k, stroke: swap(k.stroke) }));
    this.say(`Stroke ${from} is now ${to}`);
    this.emit();
    return true;
  }

  /**
   * Hide or show stroke `id` (the list's eye): its `hidden` field, saved with the drawing, one
   * undo step. A hidden stroke leaves the selection.
   */
  setHidden(id: string, hidden: boolean): void {
    if (hidden) this.selection = new Set([...this.selection].filter((s) => s !== id));
    this.setFlag(id, "hidden", hidden);
  }

  /** Lock or unlock stroke `id` against canvas edits (the list's lock): its `locked` field. */
  setLocked(id: string, locked: boolean): void {
    this.setFlag(id, "locked", locked);
  }

  /** A flag is no edit of the stroke's shape: its markings are not re-placed. */
  private setFlag(id: string, flag: "hidden" | "locked", on: boolean): void {
    const stroke = this.stroke(id);
    if (!stroke || (stroke[flag] ?? false) === on) return;
    const next = this.withStroke(this.drawing, id, (s) => {
      const { [flag]: _old, ...rest } = s;
      return on ? { ...rest, [flag]: true } : rest;
    });
    this.history.commit(next);
    this.changed();
  }

  /** Move the selection (and its markings) by (dx, dy); inside a gesture, part of it. */
  translateSelection(dx: number, dy: number): void {
    this.apply({ scene: translateStrokes(this.scene, this.selectionMovable(), dx, dy), pending: this.drawing.pending });
  }

  /** The bounding box of the selection's painted regions (the core's), or null. */
  selectionBounds(): Rect | null {
    const m = this.boundsMemo;
    if (m && m.scene === this.scene && m.selection === this.selection) return m.out;
    let out: Rect | null = null;
    const ids = new Set(this.selectionMovable());
    const scene = subScene(this.scene, (id) => ids.has(id));
    if (this.core && scene.strokes.length > 0) {
      try {
        for (const b of this.core.strokeBounds(scene)) {
          out = out
            ? { minX: Math.min(out.minX, b.minX), minY: Math.min(out.minY, b.minY), maxX: Math.max(out.maxX, b.maxX), maxY: Math.max(out.maxY, b.maxY) }
            : { minX: b.minX, minY: b.minY, maxX: b.maxX, maxY: b.maxY };
        }
      } catch (e) {
        this.say(messageOf(e), true);
      }
    }
    this.boundsMemo = { scene: this.scene, selection: this.selection, out };
    return out;
  }

  /**
   * Inside a gesture: the selection as it was at the gesture's start (`base`) transformed by
   * `t`, radii scaled by the geometric mean of the two factors (`radiusScale`). A scale that would push a radius past the format's bound is
   * refused with a message, the last good state staying.
   */
  transformSelection(base: SceneDoc, t: BoxTransform): void {
    const next = transformStrokes(base, this.selectionMovable(), t, MAX_DRAG_RADIUS);
    if (!next) {
      this.say(`A radius would exceed ${MAX_DRAG_RADIUS} px at this scale`, true);
      return;
    }
    this.apply({ scene: next, pending: this.drawing.pending });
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

  /** The canvas's size, background and diffusion mode (checked by the caller): one undo step. */
  setCanvas(canvas: CanvasDoc): void {
    this.apply({ scene: { ...this.scene, canvas: { ...canvas } }, pending: this.drawing.pending });
    this.say(`Canvas ${canvas.width} × ${canvas.height}`);
  }

  /** Replace the whole scene (deformation result, opened file): one undo step. */
  replaceScene(scene: SceneDoc): void {
    this.apply({ scene, pending: this.drawing.pending });
  }

  /** Open a scene: undoable, selection and window cleared. */
  loadScene(scene: SceneDoc, pending: PointDoc[] = []): void {
    this.placement = null;
    this.history.cancel();
    this.history.commitRest({ scene, pending });
    this.selection = new Set();
    this.lockedRadii = [];
    this.fixedPoints = [];
    this.opened();
  }

  /**
   * Whether the drawing is as the last opening left it (nothing edited since): the views then
   * prepare its pictures at once, without waiting for the drawing to rest.
   */
  get justOpened(): boolean {
    return this.documentRevision === this.openedRevision;
  }

  private opened(): void {
    this.openings++;
    this.openedRevision = this.documentRevision + 1;
    this.changed();
  }

  /** A new, empty drawing on `canvas`; the point window starts from the default values again. */
  newDrawing(canvas: CanvasDoc): void {
    this.loadScene({ ...emptyScene(canvas.width, canvas.height), canvas: { ...canvas } });
    this.lastAttributes = copyAttributes(DEFAULT_ATTRIBUTES);
  }

  /** Start afresh from a saved drawing, with nothing to undo (used on start-up). */
  restore(drawing: Drawing): void {
    this.history.reset(drawing);
    this.selection = new Set();
    this.opened();
  }

  /**
   * Delete the selected strokes (their markings lose their parent), or, with no stroke
   * selected, the last ungrouped point.
   */
  deleteSelection(): boolean {
    const { scene, pending } = this.drawing;
    if (this.selectedPoints.length > 0) return this.deletePoints(this.selectedPoints);
    if (this.selection.size === 0) {
      if (pending.length === 0) return false;
      this.history.commit({ scene, pending: pending.slice(0, -1) });
      this.say(`Ungrouped point removed; ${pending.length - 1} left`);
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
    this.selectedPoints = [];
    this.say(`Deleted ${[...gone].join(", ")}`);
    this.changed();
    return true;
  }

  /** Pick control point `ref` for Delete (its stroke gets selected); `additive` toggles it. */
  selectPoint(ref: StrokePointRef, additive = false): void {
    const has = this.selectedPoints.some((p) => p.stroke === ref.stroke && p.index === ref.index);
    const others = this.selectedPoints.filter((p) => !(p.stroke === ref.stroke && p.index === ref.index));
    const points = additive ? (has ? others : [...this.selectedPoints, ref]) : [ref];
    const strokes = new Set(additive ? this.selection : []);
    strokes.add(ref.stroke);
    this.selection = strokes;
    this.selectedPoints = points;
    this.emit();
  }

  isPointSelected(stroke: string, index: number): boolean {
    return this.selectedPoints.some((p) => p.stroke === stroke && p.index === index);
  }

  /**
   * Remove control points from their strokes, one undo step. Refused, with how many the
   * degree needs, when a stroke would keep fewer than that.
   */
  deletePoints(refs: readonly StrokePointRef[]): boolean {
    const byStroke = new Map<string, Set<number>>();
    for (const r of refs) byStroke.set(r.stroke, (byStroke.get(r.stroke) ?? new Set()).add(r.index));
    let scene = this.scene;
    for (const [id, indices] of byStroke) {
      const stroke = scene.strokes.find((s) => s.id === id);
      if (!stroke) continue;
      const left = stroke.points.length - indices.size;
      const needed = minimumPoints(stroke.degree);
      if (left < needed) {
        this.say(
          `Stroke ${id} is of degree ${stroke.degree} and needs at least ${needed} control points: deleting ${indices.size} of its ${stroke.points.length} would leave ${left}. Lower its degree or delete the stroke.`,
          true,
        );
        return false;
      }
      scene = { ...scene, strokes: scene.strokes.map((s) => (s === stroke ? { ...s, points: s.points.filter((_, i) => !indices.has(i)) } : s)) };
    }
    const remap = (stroke: string, index: number): number | null => {
      const gone = byStroke.get(stroke);
      if (!gone) return index;
      if (gone.has(index)) return null;
      return index - [...gone].filter((i) => i < index).length;
    };
    this.apply({ scene, pending: this.drawing.pending });
    this.lockedRadii = this.lockedRadii.flatMap((k) => {
      const index = remap(k.stroke, k.index);
      return index === null ? [] : [{ ...k, index }];
    });
    this.fixedPoints = this.fixedPoints.flatMap((k) => {
      const index = remap(k.stroke, k.index);
      return index === null ? [] : [{ ...k, index }];
    });
    this.selectedPoints = [];
    this.say(`Deleted ${refs.length} control point${refs.length === 1 ? "" : "s"}`);
    return true;
  }

  /**
   * Alt-click: insert a control point into the nearest skeleton (of a stroke the canvas can
   * reach) within `tolerance` canvas px, so the stroke changes as little as possible (the
   * core's rule). One undo step; the new point is selected. False when no skeleton is near.
   */
  insertPointAt(x: number, y: number, tolerance: number): boolean {
    if (!this.core) return false;
    const ids = this.scene.strokes.filter((s) => this.reachable(s.id)).map((s) => s.id);
    if (ids.length === 0) return false;
    let inserted;
    try {
      inserted = this.core.insertPoint(this.scene, ids, x, y, tolerance);
    } catch (e) {
      this.say(`No point inserted: ${messageOf(e)}`, true);
      return false;
    }
    if (!inserted) return false;
    const { id, index } = inserted;
    const stroke = inserted.scene.strokes.find((s) => s.id === id);
    if (!stroke) return false;
    this.apply(this.withStroke(this.drawing, id, () => stroke));
    const shift = (k: { stroke: string; index: number }) => (k.stroke === id && k.index >= index ? k.index + 1 : k.index);
    this.lockedRadii = this.lockedRadii.map((k) => ({ ...k, index: shift(k) }));
    this.fixedPoints = this.fixedPoints.map((k) => ({ ...k, index: shift(k) }));
    this.selectPoint({ stroke: id, index });
    this.say(`Control point ${index} inserted into ${id} (${stroke.points.length} points now)`);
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
    this.selectedPoints = this.selectedPoints.filter((p) => (this.stroke(p.stroke)?.points.length ?? 0) > p.index);
    // What the status line said belonged to the step just left.
    this.message = null;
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
    this.selectedPoints = this.selectedPoints.filter((p) => next.has(p.stroke));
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

  /** Change the Pen tool's settings; a value the fit could not use is refused with a message. */
  setPenSettings(patch: Partial<PenSettings>): boolean {
    const next: PenSettings = { ...this.pen, ...patch };
    const problem = checkPenSettings(next);
    if (problem) {
      this.say(problem, true);
      return false;
    }
    this.pen = next;
    this.emit();
    return true;
  }

  setLockMode(on: boolean): void {
    this.lockMode = on;
    this.emit();
  }

  /** "Clear locks": no radius locked, no point fixed. */
  clearLocks(): void {
    const n = this.lockedRadii.length + this.fixedPoints.length;
    this.lockedRadii = [];
    this.fixedPoints = [];
    this.say(n ? `Cleared ${n} lock${n === 1 ? "" : "s"}` : "No locks to clear");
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

  /** The core's index over the strokes the canvas can reach, brought up to date (null: no core). */
  private strokeIndex(): StrokeIndexView | null {
    if (!this.core) return null;
    const scene = this.reachableScene;
    this.index ??= { view: this.core.strokeIndex(), scene: null };
    if (this.index.scene !== scene) {
      this.index.view.update(scene);
      this.index.scene = scene;
    }
    return this.index.view;
  }

  /** The topmost stroke (in paint order) whose painted body holds (x, y), or null. */
  strokeAt(x: number, y: number): string | null {
    try {
      return this.strokeIndex()?.strokeAt(x, y) ?? null;
    } catch (e) {
      this.say(messageOf(e), true);
      return null;
    }
  }

  /** The strokes the canvas can reach whose painted bounding box lies wholly inside `band`. */
  strokesWithin(band: Rect): string[] {
    try {
      return this.strokeIndex()?.strokesWithin(band) ?? [];
    } catch (e) {
      this.say(messageOf(e), true);
      return [];
    }
  }

  /**
   * The pointer rests at (x, y): the stroke under it becomes the hovered one, by its painted
   * body (the core's index), else by one of its control points or radius circles. While the
   * pointer is on a handle of the hovered stroke (a circle reaches beyond the body), it stays.
   */
  hoverAt(x: number, y: number): void {
    const current = this.hovered;
    const keep = current !== null && this.stroke(current) !== undefined && hitTest(this, x, y, (id) => id === current) !== null;
    const next = keep ? current : (this.strokeAt(x, y) ?? hitTest(this, x, y, () => true, true)?.ref.stroke ?? null);
    if (next !== current) {
      this.hovered = next;
      this.emit();
    }
  }

  /** The pointer left the canvas. */
  clearHover(): void {
    if (this.hovered === null) return;
    this.hovered = null;
    this.emit();
  }

  setAllHandles(on: boolean): void {
    this.allHandles = on;
    this.emit();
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

  private apply(proposed: Drawing): void {
    if (proposed === this.drawing) return;
    const next = this.withMarkingsFollowing(proposed);
    if (next === null) return;
    this.history.commit(next);
    this.changed();
  }

  /**
   * Markings follow every edit of their parent: a marking this edit left as it was, whose
   * parent (or a parent's parent) changed since the gesture began, is placed afresh on the
   * parent by the core's binding, from where both were before the gesture. Null (with the
   * core's message) when the core refuses, e.g. a marking would leave the format's range.
   */
  private withMarkingsFollowing(next: Drawing): Drawing | null {
    if (!this.core) return next;
    const present = new Map(this.scene.strokes.map((s) => [s.id, s]));
    const base = (this.history.gestureBase ?? this.drawing).scene;
    const baseRecords = new Map(base.strokes.map((s) => [s.id, s]));
    const changed = new Set(next.scene.strokes.filter((s) => baseRecords.get(s.id) !== s).map((s) => s.id));
    const untouched = next.scene.strokes.filter((s) => s.parent !== undefined && present.get(s.id) === s && baseRecords.has(s.id));
    const byId = new Map(next.scene.strokes.map((s) => [s.id, s]));
    const ancestorChanged = (s: StrokeDoc): boolean => {
      const seen = new Set<string>();
      for (let p = s.parent; p !== undefined && !seen.has(p); p = byId.get(p)?.parent) {
        if (changed.has(p)) return true;
        seen.add(p);
      }
      return false;
    };
    const follow = untouched.filter(ancestorChanged).map((s) => s.id);
    if (follow.length === 0) return next;
    let followed: SceneDoc;
    try {
      followed = this.core.followParents(base, next.scene, follow);
    } catch (e) {
      this.say(`The markings cannot follow this edit: ${messageOf(e)}`, true);
      return null;
    }
    // Only the followed markings are new records; the rest keep theirs (and their geometry).
    const moved = new Map(followed.strokes.filter((s) => follow.includes(s.id)).map((s) => [s.id, s]));
    const strokes = next.scene.strokes.map((s) => moved.get(s.id) ?? s);
    return { scene: { ...next.scene, strokes }, pending: next.pending };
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
    this.documentRevision++;
    this.emit();
  }

  private emit(): void {
    for (const listener of this.listeners) listener();
    this.prepareIndexSoon();
  }

  /**
   * Bring the core's stroke index toward the scene in idle time, a slice of strokes at a time
   * (reading the ten thousand strokes of a scene just opened takes the core some hundred ms), so
   * that the first hover over it does not wait for that; `strokeIndex()` finishes what is left.
   */
  private prepareIndexSoon(): void {
    if (!this.core || this.indexIdle) return;
    if (this.index?.scene === this.reachableScene) return;
    const idle: (run: (deadline: { timeRemaining(): number }) => void) => unknown =
      typeof requestIdleCallback === "function" ? (run) => requestIdleCallback(run) : (run) => setTimeout(() => run({ timeRemaining: () => 8 }), 30);
    this.indexIdle = true;
    idle((deadline) => {
      this.indexIdle = false;
      const core = this.core;
      if (!core) return;
      if (this.framesBusy()) {
        this.prepareIndexSoon();
        return;
      }
      const scene = this.reachableScene;
      this.index ??= { view: core.strokeIndex(), scene: null };
      if (this.index.scene === scene) return;
      // The view may leave the scene it followed: the next query asks it (`update` knows).
      this.index.scene = null;
      let done: boolean;
      try {
        done = this.index.view.prepare(scene, () => deadline.timeRemaining());
      } catch (e) {
        this.say(messageOf(e), true);
        return;
      }
      if (!done) this.prepareIndexSoon();
    });
  }
}

export function clampRadius(r: number): number {
  return Math.min(MAX_DRAG_RADIUS, Math.max(0, r));
}

/** The point window's radii (checked by its fields) kept within the format's range. */
function sanitizeRadii(r: Pair<number>): Pair<number> {
  const max = formatRules().maxRadius;
  const one = (v: number) => (Number.isFinite(v) ? Math.min(max, Math.max(0, v)) : 0);
  return [one(r[0]), one(r[1])];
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
