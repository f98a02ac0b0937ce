/**
 * The Points tool (N): click empty canvas to place a control point (the point window opens),
 * right-click to group the ungrouped points into a stroke, drag a point to move it, drag one of
 * its circles to change that side's radius, double-click a point to reopen its window, click a
 * point to select its stroke (Shift adds), Alt-click a skeleton to insert a control point
 * there, Shift-drag a point to move it along a multiple of 45°, Space+drag or middle-drag to pan.
 *
 * In lock mode (deformation constraints) a click on a circle locks or unlocks that radius and a
 * click on a point fixes or frees it.
 *
 * States: idle → pointingCanvas → (up) idle + window open
 *         idle → pointingHandle → draggingPoint | draggingRadius | draggingCap → idle   (handles.ts)
 *         idle → panning → idle
 */
import type { Editor } from "../editor";
import { hitTest } from "../hit";
import { additive, cancelHandle, handleCursor, insertOnSkeleton, isPan, moveHandle, upHandle, type HandleState } from "./handles";
import { movedBeyondSlop, type PointerInput, type Tool, type ToolSpec } from "./tool";

type State = { name: "idle" } | { name: "pointingCanvas"; sx: number; sy: number; x: number; y: number } | HandleState;

export class PointsTool implements Tool {
  private current: State = { name: "idle" };

  constructor(private readonly editor: Editor) {}

  get state(): string {
    return this.current.name;
  }

  down(e: PointerInput): void {
    const editor = this.editor;
    if (isPan(e)) {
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
    if (insertOnSkeleton(editor, e)) return;
    const hit = hitTest(editor, e.x, e.y);
    this.current = hit
      ? { name: "pointingHandle", sx: e.sx, sy: e.sy, hit, additive: additive(e) }
      : { name: "pointingCanvas", sx: e.sx, sy: e.sy, x: e.x, y: e.y };
  }

  move(e: PointerInput): void {
    const s = this.current;
    if (s.name === "idle" || s.name === "pointingCanvas") return;
    const next = moveHandle(this.editor, s, e);
    this.current = next === "idle" ? { name: "idle" } : next;
  }

  up(e: PointerInput): void {
    const editor = this.editor;
    const s = this.current;
    this.current = { name: "idle" };
    if (s.name === "idle") return;
    if (s.name !== "pointingCanvas") {
      upHandle(editor, s);
      return;
    }
    if (movedBeyondSlop(e, s.sx, s.sy) || editor.lockMode) return;
    if (!additive(e)) editor.select([]);
    editor.openPlacement(s.x, s.y);
  }

  doubleClick(e: PointerInput): void {
    const hit = hitTest(this.editor, e.x, e.y);
    if (hit?.kind === "point" && !this.editor.lockMode) this.editor.openPointWindow(hit.ref);
  }

  contextMenu(_e: PointerInput): void {
    this.cancel();
    this.editor.group();
  }

  cancel(): void {
    const s = this.current;
    this.current = { name: "idle" };
    if (s.name !== "idle" && s.name !== "pointingCanvas") cancelHandle(this.editor, s);
  }

  cursor(x: number, y: number): string {
    return handleCursor(hitTest(this.editor, x, y));
  }
}

export const pointsTool: ToolSpec = {
  id: "points",
  label: "Points",
  shortcut: "n",
  hint: "click to place control points, right-click to make them a stroke",
  create: (editor) => new PointsTool(editor),
};
