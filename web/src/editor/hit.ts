/**
 * What is under the pointer: a control point's centre, or one of its two radius circles.
 * These are the editor's own handles (a disk of the point's radius about its position), not the
 * stroke's geometry, which only the core computes (`Core.strokeAt` for a stroke's body).
 */
import type { Editor, PointRef } from "./editor";
import type { PointDoc } from "../doc/scene";

/** `cap`: point `ref.index` of the custom cap at `end` of stroke `ref.stroke`. */
export type Hit = { kind: "point"; ref: PointRef } | { kind: "radius"; ref: PointRef; side: 0 | 1 } | { kind: "cap"; ref: PointRef; end: 0 | 1 };

/** Handle sizes in screen pixels. */
export const POINT_HANDLE_PX = 7;
export const CAP_HANDLE_PX = 6;
export const RING_HANDLE_PX = 5;

/**
 * Whose control points and radius circles the stage draws (the ungrouped points always): the
 * selected strokes, and in the construction view the stroke under the pointer, or every stroke
 * while "All handles" is on (as Illustrator and Inkscape do: a scene of a thousand strokes is
 * not a wall of circles). Hidden handles catch no clicks.
 */
export function handlesShown(editor: Editor, strokeId: string): boolean {
  if (editor.hidden.has(strokeId)) return false;
  if (editor.selection.has(strokeId)) return true;
  return editor.view === "construction" && (editor.allHandles || editor.hovered === strokeId);
}

/**
 * The handle nearest (x, y) in canvas pixels, within the tolerances scaled by the zoom. Points
 * drawn later lie on top, and a centre wins over a ring. Only handles on screen count (with
 * `everyStroke`, those of every stroke the canvas can reach, shown or not), and of those only
 * the strokes `include` accepts (all by default).
 */
export function hitTest(
  editor: Editor,
  x: number,
  y: number,
  include: (strokeId: string) => boolean = () => true,
  everyStroke = false,
): Hit | null {
  const zoom = editor.camera.zoom;
  // A selected stroke's custom cap points lie outside its body, on top of everything.
  const capTol = CAP_HANDLE_PX / zoom;
  for (const id of editor.selection) {
    if (!editor.reachable(id) || !include(id)) continue;
    for (const h of editor.capHandles(id)) {
      if (Math.abs(x - h.x) <= capTol && Math.abs(y - h.y) <= capTol) return { kind: "cap", ref: { stroke: id, index: h.index }, end: h.end };
    }
  }
  const pointTol = POINT_HANDLE_PX / zoom;
  const ringTol = RING_HANDLE_PX / zoom;
  const candidates: Array<{ ref: PointRef; p: PointDoc }> = [];
  for (const s of editor.scene.strokes) {
    if (!(everyStroke ? !editor.hidden.has(s.id) : handlesShown(editor, s.id)) || editor.locked.has(s.id) || !include(s.id)) continue;
    s.points.forEach((p, index) => candidates.push({ ref: { stroke: s.id, index }, p }));
  }
  editor.pending.forEach((p, index) => candidates.push({ ref: { stroke: null, index }, p }));

  let best: Hit | null = null;
  let bestDistance = Infinity;
  for (let i = candidates.length - 1; i >= 0; i--) {
    const { ref, p } = candidates[i]!;
    const d = Math.hypot(x - p.x, y - p.y);
    if (d <= pointTol) return { kind: "point", ref };
    for (const side of [0, 1] as const) {
      const off = Math.abs(d - p.r[side]);
      if (off <= ringTol && off < bestDistance) {
        bestDistance = off;
        best = { kind: "radius", ref, side };
      }
    }
  }
  return best;
}
