/**
 * Re-rendering only the part of a picture an edit touched. A flat picture is the strokes painted
 * in order over the background; the pixels of a rectangle depend only on the strokes whose painted
 * region meets it. So the rectangle's pixels are the core's render of that window
 * (`Core.renderFlatWindow`, the same pixels to the bit) of a scene holding just those strokes, in
 * the same order.
 */
import type { SceneDoc, StrokeDoc } from "../doc/scene";
import type { PixelRect } from "../core/types";

export { replacedStrokes } from "../doc/edit";
export type { PixelRect };

export interface Box {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

/** The whole pixels covering `boxes` grown by `margin` px, within the canvas; null if empty. */
export function pixelRect(boxes: readonly Box[], margin: number, width: number, height: number): PixelRect | null {
  if (boxes.length === 0) return null;
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const b of boxes) {
    minX = Math.min(minX, b.minX);
    minY = Math.min(minY, b.minY);
    maxX = Math.max(maxX, b.maxX);
    maxY = Math.max(maxY, b.maxY);
  }
  const x0 = Math.max(0, Math.floor(minX - margin));
  const y0 = Math.max(0, Math.floor(minY - margin));
  const x1 = Math.min(width, Math.ceil(maxX + margin));
  const y1 = Math.min(height, Math.ceil(maxY + margin));
  if (!(x1 > x0 && y1 > y0)) return null;
  return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
}

/**
 * The strokes of `scene` whose box (`boxOf`, null for a stroke that paints nothing) meets the
 * rectangle, each with its whole family of markings and parents (the core paints a marking
 * right after its parent, so a family is kept whole to keep the order), in scene order.
 */
export function regionStrokes(scene: SceneDoc, rect: PixelRect, boxOf: (s: StrokeDoc) => Box | null): StrokeDoc[] {
  const meets = (b: Box) => b.maxX >= rect.x && b.minX <= rect.x + rect.width && b.maxY >= rect.y && b.minY <= rect.y + rect.height;
  const byId = new Map(scene.strokes.map((s) => [s.id, s]));
  const rootOf = (s: StrokeDoc): string => {
    const seen = new Set<string>();
    let r = s;
    while (r.parent !== undefined && !seen.has(r.id)) {
      seen.add(r.id);
      const p = byId.get(r.parent);
      if (!p) break;
      r = p;
    }
    return r.id;
  };
  const roots = new Set<string>();
  for (const s of scene.strokes) {
    const b = boxOf(s);
    if (b !== null && meets(b)) roots.add(rootOf(s));
  }
  return scene.strokes.filter((s) => roots.has(rootOf(s)));
}

/** Whether every pixel of `inner` is one of `outer`'s. */
export function rectContains(outer: PixelRect, inner: PixelRect): boolean {
  return inner.x >= outer.x && inner.y >= outer.y && inner.x + inner.width <= outer.x + outer.width && inner.y + inner.height <= outer.y + outer.height;
}
