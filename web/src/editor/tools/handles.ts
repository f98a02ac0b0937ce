/**
 * What every drawing tool shares: panning (Space+drag, middle button), and the handles of
 * control points, where a drag moves the point or sets a radius and, in lock mode, a click
 * locks a radius or fixes a point; a drag of a selected stroke's custom cap point moves it in
 * the end's frame (one undo step). A tool embeds these states in its own machine:
 *
 *   pointingHandle → draggingPoint | draggingRadius | draggingCap → (up) idle
 *   panning → (up) idle
 */
import type { Editor, PointRef } from "../editor";
import type { Hit } from "../hit";
import { movedBeyondSlop, type PointerInput } from "./tool";

export type HandleState =
  | { name: "pointingHandle"; sx: number; sy: number; hit: Hit; additive: boolean }
  | { name: "draggingPoint"; ref: PointRef; dx: number; dy: number; from: { x: number; y: number } }
  | { name: "draggingRadius"; ref: PointRef; side: 0 | 1 }
  | { name: "draggingCap"; stroke: string; end: 0 | 1; index: number }
  | { name: "panning"; sx: number; sy: number };

export function isPan(e: PointerInput): boolean {
  return e.button === 1 || (e.button === 0 && e.space);
}

/** Shift-click and Ctrl/Cmd-click add to (or take from) the selection. */
export function additive(e: PointerInput): boolean {
  return e.shift || e.mod;
}

/** The state after a move in one of the shared states. */
export function moveHandle(editor: Editor, s: HandleState, e: PointerInput): HandleState | "idle" {
  switch (s.name) {
    case "panning": {
      const { zoom, x, y } = editor.camera;
      editor.setCamera({ zoom, x: x + e.sx - s.sx, y: y + e.sy - s.sy });
      return { name: "panning", sx: e.sx, sy: e.sy };
    }
    case "pointingHandle": {
      if (editor.lockMode || !movedBeyondSlop(e, s.sx, s.sy)) return s;
      if (s.hit.kind === "cap" && s.hit.ref.stroke !== null) {
        editor.beginGesture();
        return moveHandle(editor, { name: "draggingCap", stroke: s.hit.ref.stroke, end: s.hit.end, index: s.hit.ref.index }, e);
      }
      const point = editor.point(s.hit.ref);
      if (!point) return "idle";
      editor.beginGesture();
      if (s.hit.ref.stroke !== null && !editor.selection.has(s.hit.ref.stroke)) editor.select([s.hit.ref.stroke], s.additive);
      const next: HandleState =
        s.hit.kind === "point"
          ? (() => {
              const start = editor.toCanvas(s.sx, s.sy);
              return { name: "draggingPoint", ref: s.hit.ref, dx: point.x - start.x, dy: point.y - start.y, from: { x: point.x, y: point.y } } as const;
            })()
          : { name: "draggingRadius", ref: s.hit.ref, side: s.hit.kind === "radius" ? s.hit.side : 0 };
      return moveHandle(editor, next, e);
    }
    case "draggingPoint": {
      const to = { x: e.x + s.dx, y: e.y + s.dy };
      const p = e.shift ? constrain(s.from, to) : to;
      editor.movePoint(s.ref, p.x, p.y);
      return s;
    }
    case "draggingRadius": {
      const point = editor.point(s.ref);
      if (point) editor.setRadius(s.ref, s.side, Math.hypot(e.x - point.x, e.y - point.y));
      return s;
    }
    case "draggingCap":
      editor.moveCapPoint(s.stroke, s.end, s.index, e.x, e.y);
      return s;
  }
}

/**
 * Shift-drag: the move from `from` to `to` snapped to the nearest of horizontal, vertical and
 * the two diagonals (the projection onto that direction).
 */
export function constrain(from: { x: number; y: number }, to: { x: number; y: number }): { x: number; y: number } {
  const dx = to.x - from.x;
  const dy = to.y - from.y;
  const step = Math.PI / 4;
  const angle = Math.round(Math.atan2(dy, dx) / step) * step;
  const ux = Math.round(Math.cos(angle) * 1e12) / 1e12;
  const uy = Math.round(Math.sin(angle) * 1e12) / 1e12;
  const along = (dx * ux + dy * uy) / (ux * ux + uy * uy);
  return { x: from.x + along * ux, y: from.y + along * uy };
}

/** Alt-click on a skeleton: insert a control point there (true when one went in). */
export function insertOnSkeleton(editor: Editor, e: PointerInput): boolean {
  return e.alt && e.button === 0 && !editor.lockMode && editor.insertPointAt(e.x, e.y, SKELETON_HIT_PX / editor.camera.zoom);
}

/** How near a skeleton, in screen pixels, an Alt-click inserts a point. */
export const SKELETON_HIT_PX = 6;

/**
 * Finish a shared state on release. `pickPoints`: a click on a point picks that point (for
 * Delete) rather than only selecting its stroke.
 */
export function upHandle(editor: Editor, s: HandleState, pickPoints = false): void {
  switch (s.name) {
    case "pointingHandle":
      clickHandle(editor, s.hit, s.additive, pickPoints);
      return;
    case "draggingPoint":
    case "draggingRadius":
    case "draggingCap":
      editor.endGesture();
      return;
    case "panning":
      return;
  }
}

export function cancelHandle(editor: Editor, s: HandleState): void {
  if (s.name === "draggingPoint" || s.name === "draggingRadius" || s.name === "draggingCap") editor.cancelGesture();
}

/** A click on a handle: in lock mode it toggles the lock, otherwise it selects the stroke. */
function clickHandle(editor: Editor, hit: Hit, additiveClick: boolean, pickPoints: boolean): void {
  const stroke = hit.ref.stroke;
  if (stroke === null) return;
  if (hit.kind === "cap") {
    editor.select([stroke], additiveClick);
    return;
  }
  if (editor.lockMode) {
    if (hit.kind === "radius") editor.toggleLockedRadius({ stroke, index: hit.ref.index, side: hit.side });
    else editor.toggleFixedPoint({ stroke, index: hit.ref.index });
    return;
  }
  if (pickPoints && hit.kind === "point") editor.selectPoint({ stroke, index: hit.ref.index }, additiveClick);
  else editor.select([stroke], additiveClick);
}

/** The cursor over a handle: a point moves, a circle sets a radius. */
export function handleCursor(hit: Hit | null): string {
  return hit?.kind === "point" || hit?.kind === "cap" ? "move" : hit ? "ew-resize" : "";
}
