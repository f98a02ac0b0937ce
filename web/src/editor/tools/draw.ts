/**
 * The main tool of eXpressiveDrawing: click empty canvas to place a control point (the point
 * window opens), right-click to group the ungrouped points into a stroke, drag a point to move
 * it, drag one of its circles to change that side's radius, double-click a point to reopen its
 * window, click a point to select its stroke (Shift adds), Space+drag or middle-drag to pan.
 *
 * In lock mode (deformation constraints) a click on a circle locks or unlocks that radius and a
 * click on a point fixes or frees it.
 *
 * States: idle → pointingCanvas → (up) idle + window open
 *         idle → pointingHandle → draggingPoint | draggingRadius → idle
 *         idle → panning → idle
 */
import type { Editor, PointRef } from "../editor";
import { hitTest, type Hit } from "../hit";
import type { PointerInput, Tool } from "./tool";

/** Movement in screen pixels below which a press is a click. */
const CLICK_SLOP_PX = 3;

type State =
  | { name: "idle" }
  | { name: "pointingCanvas"; sx: number; sy: number; x: number; y: number }
  | { name: "pointingHandle"; sx: number; sy: number; hit: Hit; shift: boolean }
  | { name: "draggingPoint"; ref: PointRef; dx: number; dy: number }
  | { name: "draggingRadius"; ref: PointRef; side: 0 | 1 }
  | { name: "panning"; sx: number; sy: number };

export class DrawTool implements Tool {
  private current: State = { name: "idle" };
  lockMode = false;

  constructor(private readonly editor: Editor) {}

  get state(): string {
    return this.current.name;
  }

  down(e: PointerInput): void {
    const editor = this.editor;
    if (e.button === 1 || (e.button === 0 && e.space)) {
      this.current = { name: "panning", sx: e.sx, sy: e.sy };
      return;
    }
    if (e.button !== 0) return;
    if (editor.placement && !editor.placement.editing) {
      // A click away from an open window for a new point closes it, like Cancel.
      editor.cancelPlacement();
      this.current = { name: "idle" };
      return;
    }
    if (editor.placement) editor.confirmPlacement();
    const hit = hitTest(editor, e.x, e.y);
    this.current = hit
      ? { name: "pointingHandle", sx: e.sx, sy: e.sy, hit, shift: e.shift }
      : { name: "pointingCanvas", sx: e.sx, sy: e.sy, x: e.x, y: e.y };
  }

  move(e: PointerInput): void {
    const editor = this.editor;
    const s = this.current;
    switch (s.name) {
      case "panning": {
        const { zoom, x, y } = editor.camera;
        editor.setCamera({ zoom, x: x + e.sx - s.sx, y: y + e.sy - s.sy });
        this.current = { name: "panning", sx: e.sx, sy: e.sy };
        return;
      }
      case "pointingHandle": {
        if (this.lockMode || Math.hypot(e.sx - s.sx, e.sy - s.sy) < CLICK_SLOP_PX) return;
        const point = editor.point(s.hit.ref);
        if (!point) {
          this.current = { name: "idle" };
          return;
        }
        editor.beginGesture();
        if (s.hit.ref.stroke !== null && !editor.selection.has(s.hit.ref.stroke)) editor.select([s.hit.ref.stroke], s.shift);
        if (s.hit.kind === "point") {
          const start = editor.toCanvas(s.sx, s.sy);
          this.current = { name: "draggingPoint", ref: s.hit.ref, dx: point.x - start.x, dy: point.y - start.y };
        } else {
          this.current = { name: "draggingRadius", ref: s.hit.ref, side: s.hit.side };
        }
        this.move(e);
        return;
      }
      case "draggingPoint":
        editor.movePoint(s.ref, e.x + s.dx, e.y + s.dy);
        return;
      case "draggingRadius": {
        const point = editor.point(s.ref);
        if (point) editor.setRadius(s.ref, s.side, Math.hypot(e.x - point.x, e.y - point.y));
        return;
      }
      case "idle":
      case "pointingCanvas":
        return;
    }
  }

  up(e: PointerInput): void {
    const editor = this.editor;
    const s = this.current;
    this.current = { name: "idle" };
    switch (s.name) {
      case "pointingCanvas":
        if (Math.hypot(e.sx - s.sx, e.sy - s.sy) < CLICK_SLOP_PX) {
          if (this.lockMode) return;
          if (!e.shift) editor.select([]);
          editor.openPlacement(s.x, s.y);
        }
        return;
      case "pointingHandle":
        this.clickHandle(s.hit, s.shift);
        return;
      case "draggingPoint":
      case "draggingRadius":
        editor.endGesture();
        return;
      case "panning":
      case "idle":
        return;
    }
  }

  doubleClick(e: PointerInput): void {
    const hit = hitTest(this.editor, e.x, e.y);
    if (hit?.kind === "point" && !this.lockMode) this.editor.openPointWindow(hit.ref);
  }

  contextMenu(_e: PointerInput): void {
    this.cancel();
    this.editor.group();
  }

  cancel(): void {
    const s = this.current;
    this.current = { name: "idle" };
    if (s.name === "draggingPoint" || s.name === "draggingRadius") this.editor.cancelGesture();
  }

  private clickHandle(hit: Hit, shift: boolean): void {
    const editor = this.editor;
    const stroke = hit.ref.stroke;
    if (this.lockMode) {
      if (stroke === null) return;
      if (hit.kind === "radius") editor.toggleLockedRadius(stroke, hit.ref.index, hit.side);
      else editor.toggleFixedPoint(stroke, hit.ref.index);
      return;
    }
    if (stroke !== null) editor.select([stroke], shift);
  }
}
