/**
 * Re-rendering only the part of a picture an edit touched. A flat picture is the strokes painted
 * in order over the background; the pixels of a rectangle depend only on the strokes whose painted
 * region meets it. So the rectangle's pixels are the core's render of that window
 * (`Core.renderFlatWindow`, the same pixels to the bit) of a scene holding just those strokes, in
 * the same order.
 */
import type { SceneDoc, StrokeDoc } from "../doc/scene";
import type { PixelRect } from "../core/types";
import { strokeDiff, type StrokeDiff } from "../doc/edit";
import type { Box } from "../util/box";

export { replacedStrokes, strokeDiff } from "../doc/edit";
export type { PixelRect, StrokeDiff };

export type { Box };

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
 * Each stroke's family in `scene`, named by the id of its topmost parent (a missing parent or
 * a cycle ends the climb, as the core's drawing order does).
 */
function familyOf(scene: SceneDoc): (s: StrokeDoc) => string {
  const byId = new Map(scene.strokes.map((s) => [s.id, s]));
  return (s) => {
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
}

/** The strokes of `scene` in the families of `members`, in scene order. */
function families(scene: SceneDoc, members: readonly StrokeDoc[]): StrokeDoc[] {
  if (members.length === 0 || !scene.strokes.some((s) => s.parent !== undefined)) return [...members];
  const rootOf = familyOf(scene);
  const roots = new Set(members.map(rootOf));
  return scene.strokes.filter((s) => roots.has(rootOf(s)));
}

/**
 * The strokes of `scene` whose box (`boxOf`, null for a stroke that paints nothing) meets the
 * rectangle, each with its whole family of markings and parents (the core draws a parent
 * before its markings, moving it up to its first marking, so a family is kept whole to keep the
 * order), in scene order.
 */
export function regionStrokes(scene: SceneDoc, rect: PixelRect, boxOf: (s: StrokeDoc) => Box | null): StrokeDoc[] {
  const meets = (b: Box) => b.maxX >= rect.x && b.minX <= rect.x + rect.width && b.maxY >= rect.y && b.minY <= rect.y + rect.height;
  return families(
    scene,
    scene.strokes.filter((s) => {
      const b = boxOf(s);
      return b !== null && meets(b);
    }),
  );
}

/**
 * The rectangle of the flat picture that an edit from `before` to `after` changes, with what
 * the edit did (`strokeDiff`): the box of every stroke added, removed or replaced, before and
 * after, grown by the pixel anti-aliasing reaches (null when none paints). Where the edit changes
 * a family (a stroke added, removed or given another parent), the family's boxes in both scenes
 * count too: the core draws a parent before its first marking, so the family's place in the
 * drawing order may move. Outside the rectangle the two pictures are the same to the bit; inside
 * it the picture is `after`'s `regionStrokes` rendered in that window.
 *
 * Null when only a whole render will do: the canvas changed, the kept strokes were reordered,
 * a stroke's geometry failed (`boxOf` gives an Error), or the rectangle covers more than half
 * of the canvas (the worker renders the whole picture then, off the page's thread).
 */
export function flatRegion(
  before: SceneDoc,
  after: SceneDoc,
  boxOf: (scene: SceneDoc, s: StrokeDoc) => Box | null | Error,
): { diff: StrokeDiff; rect: PixelRect | null } | null {
  const diff = strokeDiff(before, after);
  if (!diff) return null;
  const reparented = diff.replaced.filter(([a, b]) => a.parent !== b.parent);
  const changed: Array<[SceneDoc, StrokeDoc[]]> = [
    [before, [...diff.replaced.map(([a]) => a), ...families(before, [...diff.removed, ...reparented.map(([a]) => a)])]],
    [after, [...diff.replaced.map(([, b]) => b), ...families(after, [...diff.added, ...reparented.map(([, b]) => b)])]],
  ];
  const boxes: Box[] = [];
  for (const [scene, strokes] of changed) {
    for (const s of strokes) {
      const box = boxOf(scene, s);
      if (box instanceof Error) return null;
      if (box) boxes.push(box);
    }
  }
  const { width, height } = after.canvas;
  // Anti-aliasing reaches a pixel beyond an outline.
  const rect = pixelRect(boxes, 2, width, height);
  if (rect && rect.width * rect.height > (width * height) / 2) return null;
  return { diff, rect };
}

/** Whether every pixel of `inner` is one of `outer`'s. */
export function rectContains(outer: PixelRect, inner: PixelRect): boolean {
  return inner.x >= outer.x && inner.y >= outer.y && inner.x + inner.width <= outer.x + outer.width && inner.y + inner.height <= outer.y + outer.height;
}
