/**
 * The Select tool (V): a click on a stroke's painted body selects it (the core says which body
 * is under the pointer), Shift/Ctrl/Cmd-click adds or removes it, a drag on a stroke moves the
 * selection (one undo step; markings move with their parent), a drag on empty canvas draws a
 * rubber band that selects the strokes lying wholly inside it. The handles of selected strokes
 * work as in the Points tool: drag a point or a circle (Shift: along a multiple of 45°),
 * double-click a point for its window; a click on a point picks it for Delete (Shift adds).
 * Alt-click on a skeleton inserts a control point there.
 * The selection's bounding box has handles: a side scales the selection along one axis about
 * the opposite side, a corner along both about the opposite corner (Shift: in proportion),
 * radii by the geometric mean of the two factors; the knob above rotates it about the centre
 * (Shift: 15° steps).
 *
 * States: idle → pointingStroke → (move) translating → (up) idle
 *         idle → scaling | rotating → (up) idle
 *         idle → pointingCanvas → (move) brushing → (up) idle
 *         idle → pointingHandle → draggingPoint | draggingRadius | draggingCap → idle   (handles.ts)
 *         idle → panning → idle
 */
import type { Editor, Rect } from "../editor";
import type { SceneDoc } from "../../doc/scene";
import { scaleAnchor, scaleCursor, transformHandleAt } from "../transformHandles";

type Pt = { x: number; y: number };

/** Shift while rotating snaps the angle to steps of this many degrees. */
const ROTATE_SNAP_DEG = 15;
import { hitTest } from "../hit";
import { additive, cancelHandle, handleCursor, insertOnSkeleton, isPan, moveHandle, upHandle, type HandleState } from "./handles";
import { movedBeyondSlop, type PointerInput, type Tool, type ToolSpec } from "./tool";

type State =
  | { name: "idle" }
  | { name: "pointingStroke"; sx: number; sy: number; x: number; y: number; id: string; additive: boolean }
  | { name: "translating"; x: number; y: number }
  | { name: "scaling"; base: SceneDoc; anchor: Pt; start: Pt; alongX: boolean; alongY: boolean }
  | { name: "rotating"; base: SceneDoc; centre: Pt; startAngle: number }
  | { name: "pointingCanvas"; sx: number; sy: number; x: number; y: number; additive: boolean }
  | { name: "brushing"; x: number; y: number; additive: boolean; before: ReadonlySet<string> }
  | HandleState;

export class SelectTool implements Tool {
  private current: State = { name: "idle" };

  constructor(private readonly editor: Editor) {}

  get state(): string {
    return this.current.name;
  }

  private handleAt(x: number, y: number) {
    return hitTest(this.editor, x, y, (id) => this.editor.selection.has(id));
  }

  down(e: PointerInput): void {
    const editor = this.editor;
    if (isPan(e)) {
      this.current = { name: "panning", sx: e.sx, sy: e.sy };
      return;
    }
    if (e.button !== 0) return;
    if (editor.placement) editor.confirmPlacement();
    if (insertOnSkeleton(editor, e)) return;
    // Point handles first, then the box's handles, then a stroke's body, then the canvas.
    const hit = this.handleAt(e.x, e.y);
    if (hit) {
      this.current = { name: "pointingHandle", sx: e.sx, sy: e.sy, hit, additive: additive(e) };
      return;
    }
    const box = editor.selection.size > 0 ? editor.selectionBounds() : null;
    const handle = box && !editor.lockMode ? transformHandleAt(box, editor.camera.zoom, e.x, e.y) : null;
    if (box && handle) {
      editor.beginGesture();
      const base = editor.scene;
      if (handle === "rotate") {
        const centre = { x: (box.minX + box.maxX) / 2, y: (box.minY + box.maxY) / 2 };
        this.current = { name: "rotating", base, centre, startAngle: Math.atan2(e.y - centre.y, e.x - centre.x) };
      } else {
        const { x, y, alongX, alongY } = scaleAnchor(box, handle);
        this.current = { name: "scaling", base, anchor: { x, y }, start: { x: e.x, y: e.y }, alongX, alongY };
      }
      return;
    }
    const id = editor.strokeAt(e.x, e.y);
    this.current =
      id !== null
        ? { name: "pointingStroke", sx: e.sx, sy: e.sy, x: e.x, y: e.y, id, additive: additive(e) }
        : { name: "pointingCanvas", sx: e.sx, sy: e.sy, x: e.x, y: e.y, additive: additive(e) };
  }

  move(e: PointerInput): void {
    const editor = this.editor;
    const s = this.current;
    switch (s.name) {
      case "idle":
        return;
      case "pointingStroke": {
        if (!movedBeyondSlop(e, s.sx, s.sy)) return;
        // Dragging an unselected stroke moves it alone (or with the selection, Shift held).
        if (!editor.selection.has(s.id)) editor.select([s.id], s.additive);
        if (editor.selectionMovable().length === 0) {
          this.current = { name: "idle" };
          return;
        }
        editor.beginGesture();
        this.current = { name: "translating", x: s.x, y: s.y };
        this.move(e);
        return;
      }
      case "translating":
        editor.translateSelection(e.x - s.x, e.y - s.y);
        this.current = { name: "translating", x: e.x, y: e.y };
        return;
      case "scaling": {
        const ux = s.start.x - s.anchor.x;
        const uy = s.start.y - s.anchor.y;
        let sx = s.alongX ? (e.x - s.anchor.x) / ux : 1;
        let sy = s.alongY ? (e.y - s.anchor.y) / uy : 1;
        if (e.shift && s.alongX && s.alongY) {
          // In proportion: the pointer's progress along the diagonal from the fixed corner.
          sx = sy = ((e.x - s.anchor.x) * ux + (e.y - s.anchor.y) * uy) / (ux * ux + uy * uy);
        }
        const clamp = (v: number) => (Number.isFinite(v) ? Math.max(MIN_SCALE, v) : 1);
        editor.transformSelection(s.base, { cx: s.anchor.x, cy: s.anchor.y, sx: clamp(sx), sy: clamp(sy), angle: 0 });
        return;
      }
      case "rotating": {
        let angle = Math.atan2(e.y - s.centre.y, e.x - s.centre.x) - s.startAngle;
        if (e.shift) {
          const step = (ROTATE_SNAP_DEG * Math.PI) / 180;
          angle = Math.round(angle / step) * step;
        }
        editor.transformSelection(s.base, { cx: s.centre.x, cy: s.centre.y, sx: 1, sy: 1, angle });
        return;
      }
      case "pointingCanvas": {
        if (!movedBeyondSlop(e, s.sx, s.sy)) return;
        this.current = { name: "brushing", x: s.x, y: s.y, additive: s.additive, before: editor.selection };
        this.move(e);
        return;
      }
      case "brushing": {
        const band: Rect = { minX: Math.min(s.x, e.x), minY: Math.min(s.y, e.y), maxX: Math.max(s.x, e.x), maxY: Math.max(s.y, e.y) };
        // The core's index answers; the scene does not change while the band is drawn.
        const inside = editor.strokesWithin(band);
        editor.setBrush(band, s.additive ? [...s.before, ...inside] : inside);
        return;
      }
      default: {
        const next = moveHandle(editor, s, e);
        this.current = next === "idle" ? { name: "idle" } : next;
      }
    }
  }

  up(_e: PointerInput): void {
    const editor = this.editor;
    const s = this.current;
    this.current = { name: "idle" };
    switch (s.name) {
      case "idle":
        return;
      case "pointingStroke":
        editor.select([s.id], s.additive);
        return;
      case "translating":
      case "scaling":
      case "rotating":
        editor.endGesture();
        return;
      case "pointingCanvas":
        if (!s.additive) editor.select([]);
        return;
      case "brushing":
        editor.setBrush(null);
        return;
      default:
        upHandle(editor, s, true);
    }
  }

  doubleClick(e: PointerInput): void {
    const hit = this.handleAt(e.x, e.y);
    if (hit?.kind === "point" && !this.editor.lockMode) this.editor.openPointWindow(hit.ref);
  }

  contextMenu(_e: PointerInput): void {
    this.cancel();
  }

  cancel(): void {
    const editor = this.editor;
    const s = this.current;
    this.current = { name: "idle" };
    if (s.name === "translating" || s.name === "scaling" || s.name === "rotating") editor.cancelGesture();
    else if (s.name === "brushing") {
      editor.setBrush(null);
      editor.select(s.before);
    } else if (s.name === "pointingHandle" || s.name === "draggingPoint" || s.name === "draggingRadius" || s.name === "draggingCap" || s.name === "panning") {
      cancelHandle(editor, s);
    }
  }

  cursor(x: number, y: number): string {
    const editor = this.editor;
    const hit = this.handleAt(x, y);
    if (hit) return handleCursor(hit);
    const box = editor.selection.size > 0 ? editor.selectionBounds() : null;
    const handle = box ? transformHandleAt(box, editor.camera.zoom, x, y) : null;
    if (handle === "rotate") return "grab";
    if (handle) return scaleCursor(handle);
    return "";
  }
}

/** The smallest scale a handle's drag gives (the selection never flips or vanishes). */
const MIN_SCALE = 0.01;

export const selectTool: ToolSpec = {
  id: "select",
  label: "Select",
  shortcut: "v",
  hint: "click a stroke to select it, drag to move, drag on empty canvas for a band",
  create: (editor) => new SelectTool(editor),
};
