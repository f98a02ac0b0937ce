/**
 * The handles on the selection's bounding box in the Select tool: four corners and four sides
 * that scale the selection about the opposite corner or side (radii by the geometric mean of
 * the two factors, `radiusScale`), and one above the top edge that rotates it about the box's
 * centre. A side scales one axis; a corner scales both freely, or (Shift) in proportion.
 * Sizes are in screen pixels.
 */
import type { Rect } from "./editor";

export type Corner = "nw" | "ne" | "se" | "sw";
export type SideHandle = "n" | "e" | "s" | "w";
export type ScaleHandle = Corner | SideHandle;
export type TransformHandle = ScaleHandle | "rotate";

export const CORNER_HANDLE_PX = 5;
/** How far above the box the rotation handle sits. */
export const ROTATE_OFFSET_PX = 24;
export const HANDLE_HIT_PX = 7;
/**
 * The corner handles sit this far outside the box, along both axes, so that they do not fall on
 * the circles of a small stroke's end points (a round cap's corner is only r(√2 − 1) off).
 * The side handles sit as far out across their side.
 */
export const CORNER_OUTSET_PX = 8;

export function handlePositions(box: Rect, zoom: number): Record<TransformHandle, { x: number; y: number }> {
  const o = CORNER_OUTSET_PX / zoom;
  const mx = (box.minX + box.maxX) / 2;
  const my = (box.minY + box.maxY) / 2;
  return {
    nw: { x: box.minX - o, y: box.minY - o },
    ne: { x: box.maxX + o, y: box.minY - o },
    se: { x: box.maxX + o, y: box.maxY + o },
    sw: { x: box.minX - o, y: box.maxY + o },
    n: { x: mx, y: box.minY - o },
    e: { x: box.maxX + o, y: my },
    s: { x: mx, y: box.maxY + o },
    w: { x: box.minX - o, y: my },
    rotate: { x: mx, y: box.minY - ROTATE_OFFSET_PX / zoom },
  };
}

/**
 * What a scale handle scales about (the opposite corner, or the opposite side's line) and
 * along which axes it scales.
 */
export function scaleAnchor(box: Rect, handle: ScaleHandle): { x: number; y: number; alongX: boolean; alongY: boolean } {
  const x = handle.includes("w") ? box.maxX : box.minX;
  const y = handle.includes("n") ? box.maxY : box.minY;
  return { x, y, alongX: handle !== "n" && handle !== "s", alongY: handle !== "e" && handle !== "w" };
}

export function transformHandleAt(box: Rect, zoom: number, x: number, y: number): TransformHandle | null {
  const tol = HANDLE_HIT_PX / zoom;
  for (const [name, p] of Object.entries(handlePositions(box, zoom)) as Array<[TransformHandle, { x: number; y: number }]>) {
    if (Math.abs(x - p.x) <= tol && Math.abs(y - p.y) <= tol) return name;
  }
  return null;
}

/** The resize cursor of a scale handle. */
export function scaleCursor(handle: ScaleHandle): string {
  switch (handle) {
    case "nw":
    case "se":
      return "nwse-resize";
    case "ne":
    case "sw":
      return "nesw-resize";
    case "n":
    case "s":
      return "ns-resize";
    case "e":
    case "w":
      return "ew-resize";
  }
}
