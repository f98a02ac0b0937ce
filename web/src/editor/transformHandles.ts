/**
 * The handles on the selection's bounding box in the Select tool: four corners that scale
 * the selection about the opposite corner (radii scale with it) and one above the top edge
 * that rotates it about the box's centre. Sizes are in screen pixels.
 */
import type { Rect } from "./editor";

export type TransformHandle = "nw" | "ne" | "se" | "sw" | "rotate";

export const CORNER_HANDLE_PX = 5;
/** How far above the box the rotation handle sits. */
export const ROTATE_OFFSET_PX = 24;
export const HANDLE_HIT_PX = 7;
/**
 * The corner handles sit this far outside the box, along both axes, so that they do not fall on
 * the circles of a small stroke's end points (a round cap's corner is only r(√2 − 1) off).
 */
export const CORNER_OUTSET_PX = 8;

export function handlePositions(box: Rect, zoom: number): Record<TransformHandle, { x: number; y: number }> {
  const o = CORNER_OUTSET_PX / zoom;
  return {
    nw: { x: box.minX - o, y: box.minY - o },
    ne: { x: box.maxX + o, y: box.minY - o },
    se: { x: box.maxX + o, y: box.maxY + o },
    sw: { x: box.minX - o, y: box.maxY + o },
    rotate: { x: (box.minX + box.maxX) / 2, y: box.minY - ROTATE_OFFSET_PX / zoom },
  };
}

/** The box corner a corner handle scales about: the opposite one. */
export function oppositeCorner(box: Rect, handle: Exclude<TransformHandle, "rotate">): { x: number; y: number } {
  switch (handle) {
    case "nw":
      return { x: box.maxX, y: box.maxY };
    case "ne":
      return { x: box.minX, y: box.maxY };
    case "se":
      return { x: box.minX, y: box.minY };
    case "sw":
      return { x: box.maxX, y: box.minY };
  }
}

export function transformHandleAt(box: Rect, zoom: number, x: number, y: number): TransformHandle | null {
  const tol = HANDLE_HIT_PX / zoom;
  for (const [name, p] of Object.entries(handlePositions(box, zoom)) as Array<[TransformHandle, { x: number; y: number }]>) {
    if (Math.abs(x - p.x) <= tol && Math.abs(y - p.y) <= tol) return name;
  }
  return null;
}
