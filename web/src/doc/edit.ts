/**
 * Whole-stroke edits of a scene, as pure functions from a scene to a new one (records that do
 * not change keep their object, so cached geometry stays valid). Markings (strokes with a
 * `parent`) go with their parent: moved, copied and duplicated with it.
 */
import type { SceneDoc, StrokeDoc } from "./scene";

/** `ids` and every marking inside them, at any depth. */
export function withMarkings(scene: SceneDoc, ids: Iterable<string>): Set<string> {
  const out = new Set(ids);
  let grew = true;
  while (grew) {
    grew = false;
    for (const s of scene.strokes) {
      if (s.parent !== undefined && out.has(s.parent) && !out.has(s.id)) {
        out.add(s.id);
        grew = true;
      }
    }
  }
  return out;
}

/** Move the strokes `ids` and their markings by (dx, dy). */
export function translateStrokes(scene: SceneDoc, ids: Iterable<string>, dx: number, dy: number): SceneDoc {
  if (!Number.isFinite(dx) || !Number.isFinite(dy) || (dx === 0 && dy === 0)) return scene;
  const moving = withMarkings(scene, ids);
  if (moving.size === 0) return scene;
  return {
    ...scene,
    strokes: scene.strokes.map((s) => (moving.has(s.id) ? { ...s, points: s.points.map((p) => ({ ...p, x: p.x + dx, y: p.y + dy })) } : s)),
  };
}

export type Reorder = "forward" | "backward" | "front" | "back";

/**
 * Raise or lower the strokes `ids` in the drawing order (later strokes paint on top), keeping
 * their order among themselves: one step past the next unselected stroke, or to the very end.
 */
export function reorderStrokes(scene: SceneDoc, ids: ReadonlySet<string>, how: Reorder): SceneDoc {
  const picked = scene.strokes.filter((s) => ids.has(s.id));
  const others = scene.strokes.filter((s) => !ids.has(s.id));
  if (picked.length === 0 || others.length === 0) return scene;
  let strokes: StrokeDoc[];
  if (how === "front") strokes = [...others, ...picked];
  else if (how === "back") strokes = [...picked, ...others];
  else {
    strokes = [...scene.strokes];
    // Walk against the direction of travel so that a block of selected strokes moves together.
    const order = how === "forward" ? [...strokes.keys()].reverse() : [...strokes.keys()];
    const step = how === "forward" ? 1 : -1;
    for (const i of order) {
      const s = strokes[i]!;
      const j = i + step;
      const neighbour = strokes[j];
      if (!ids.has(s.id) || !neighbour || ids.has(neighbour.id)) continue;
      strokes[i] = neighbour;
      strokes[j] = s;
    }
  }
  return strokes.every((s, i) => s === scene.strokes[i]) ? scene : { ...scene, strokes };
}

/** Move stroke `id` to position `to` of the list (the stroke list's drag). */
export function moveStrokeTo(scene: SceneDoc, id: string, to: number): SceneDoc {
  const from = scene.strokes.findIndex((s) => s.id === id);
  if (from < 0 || !Number.isInteger(to)) return scene;
  const target = Math.max(0, Math.min(scene.strokes.length - 1, to));
  if (target === from) return scene;
  const strokes = [...scene.strokes];
  const [s] = strokes.splice(from, 1);
  strokes.splice(target, 0, s!);
  return { ...scene, strokes };
}

/** The strokes `ids` and their markings, in drawing order, as deep copies. */
export function copyStrokes(scene: SceneDoc, ids: Iterable<string>): StrokeDoc[] {
  const picked = withMarkings(scene, ids);
  return scene.strokes.filter((s) => picked.has(s.id)).map((s) => JSON.parse(JSON.stringify(s)) as StrokeDoc);
}

/**
 * Add copies of `strokes` on top of the scene, moved by (dx, dy), each under a fresh id (its
 * own if the scene does not use it yet, else `<id>-2`, `<id>-3`, ...). A marking keeps its
 * parent when the parent comes along (under the parent's new id); otherwise it has none, as
 * the stroke it named may not be the one in this scene.
 */
export function insertCopies(scene: SceneDoc, strokes: readonly StrokeDoc[], dx: number, dy: number): { scene: SceneDoc; ids: string[] } {
  const used = new Set(scene.strokes.map((s) => s.id));
  const renamed = new Map<string, string>();
  for (const s of strokes) {
    const id = uniqueId(s.id, used);
    used.add(id);
    renamed.set(s.id, id);
  }
  const added = strokes.map((s) => {
    const { parent, ...rest } = s;
    const copy: StrokeDoc = { ...rest, id: renamed.get(s.id)!, points: s.points.map((p) => ({ ...p, x: p.x + dx, y: p.y + dy })) };
    const newParent = parent === undefined ? undefined : renamed.get(parent);
    if (newParent !== undefined) copy.parent = newParent;
    return copy;
  });
  return { scene: { ...scene, strokes: [...scene.strokes, ...added] }, ids: added.map((s) => s.id) };
}

/** `id` if unused, else the first of `<id>-2`, `<id>-3`, ... that is. */
export function uniqueId(id: string, used: ReadonlySet<string>): string {
  if (!used.has(id)) return id;
  const base = id.replace(/-\d+$/, "");
  for (let n = 2; ; n++) {
    const candidate = `${base}-${n}`;
    if (!used.has(candidate)) return candidate;
  }
}

/**
 * The scene with only the strokes `keep` accepts; a kept marking whose parent is left out
 * loses its `parent`, so the result is still a valid scene.
 */
export function subScene(scene: SceneDoc, keep: (id: string) => boolean): SceneDoc {
  const kept = scene.strokes.filter((s) => keep(s.id));
  if (kept.length === scene.strokes.length) return scene;
  const ids = new Set(kept.map((s) => s.id));
  const strokes = kept.map((s) => {
    if (s.parent === undefined || ids.has(s.parent)) return s;
    const { parent: _gone, ...rest } = s;
    return rest;
  });
  return { ...scene, strokes };
}

/**
 * Stroke `from` renamed `to`, with every marking's `parent` following. The caller checks
 * that `to` is free (`renameProblem`).
 */
export function renameStroke(scene: SceneDoc, from: string, to: string): SceneDoc {
  return {
    ...scene,
    strokes: scene.strokes.map((s) => {
      if (s.id !== from && s.parent !== from) return s;
      const next = { ...s };
      if (s.id === from) next.id = to;
      if (s.parent === from) next.parent = to;
      return next;
    }),
  };
}

/** Why `to` cannot be the new id of stroke `from`, or null when it can. */
export function renameProblem(scene: SceneDoc, from: string, to: string): string | null {
  if (!scene.strokes.some((s) => s.id === from)) return `there is no stroke ${from}`;
  if (to.trim() === "") return "a stroke's id cannot be empty";
  if (to !== from && scene.strokes.some((s) => s.id === to)) return `another stroke is already called ${to}`;
  return null;
}

/**
 * A transform of the canvas about the point (cx, cy): scale by `sx` > 0 along x and `sy` > 0
 * along y, then rotate by `angle` (radians, clockwise on the y-down screen):
 * `p' = c + R(angle) · diag(sx, sy) · (p − c)`. The selection box's handles give either a
 * scale (angle 0) or a rotation (sx = sy = 1).
 */
export interface BoxTransform {
  cx: number;
  cy: number;
  sx: number;
  sy: number;
  angle: number;
}

/**
 * The factor radii are multiplied by under a scale of `sx` by `sy`: the geometric mean
 * `√(sx·sy)`. A disk of radius r becomes an ellipse of area `π r² sx sy`; the disk of the
 * same area has radius `r √(sx·sy)`. So a stroke keeps its share of the painted area, and a
 * uniform scale `s` gives `s` exactly.
 */
export function radiusScale(sx: number, sy: number): number {
  return Math.sqrt(sx * sy);
}

/**
 * The strokes `ids` and their markings transformed by `t`: every control point mapped, every
 * radius multiplied by `radiusScale(sx, sy)` (for a uniform scale or a rotation the outline is
 * exactly the transformed outline). Null when a radius would exceed `maxRadius` or a scale is
 * not a positive finite number.
 */
export function transformStrokes(scene: SceneDoc, ids: Iterable<string>, t: BoxTransform, maxRadius: number): SceneDoc | null {
  const positive = (v: number) => Number.isFinite(v) && v > 0;
  if (!(positive(t.sx) && positive(t.sy) && Number.isFinite(t.angle))) return null;
  const moving = withMarkings(scene, ids);
  const cos = Math.cos(t.angle);
  const sin = Math.sin(t.angle);
  const k = radiusScale(t.sx, t.sy);
  let ok = true;
  const strokes = scene.strokes.map((s) => {
    if (!moving.has(s.id)) return s;
    const points = s.points.map((p) => {
      const dx = (p.x - t.cx) * t.sx;
      const dy = (p.y - t.cy) * t.sy;
      const r: [number, number] = [p.r[0] * k, p.r[1] * k];
      if (!(r[0] <= maxRadius && r[1] <= maxRadius)) ok = false;
      return { ...p, x: t.cx + cos * dx - sin * dy, y: t.cy + sin * dx + cos * dy, r };
    });
    return { ...s, points };
  });
  return ok ? { ...scene, strokes } : null;
}

/**
 * What an edit did to the strokes, from `before` to `after`: the strokes kept under their ids
 * whose records differ, as [before, after] pairs in order; the strokes added (`after`'s whose
 * ids `before` lacks) and removed (`before`'s whose ids `after` lacks), each in its scene's order.
 * Null when the canvas changed, the kept strokes are in another order, or a scene repeats an id:
 * then the whole picture changes.
 */
export interface StrokeDiff {
  replaced: Array<[StrokeDoc, StrokeDoc]>;
  added: StrokeDoc[];
  removed: StrokeDoc[];
}

export function strokeDiff(before: SceneDoc, after: SceneDoc): StrokeDiff | null {
  if (before.canvas !== after.canvas && JSON.stringify(before.canvas) !== JSON.stringify(after.canvas)) return null;
  const a = before.strokes;
  const b = after.strokes;
  const replaced: Array<[StrokeDoc, StrokeDoc]> = [];
  // The usual edit keeps every id in its place: no maps for ten thousand strokes.
  if (a.length === b.length && a.every((s, i) => s.id === b[i]!.id)) {
    for (let i = 0; i < b.length; i++) if (a[i] !== b[i]) replaced.push([a[i]!, b[i]!]);
    return { replaced, added: [], removed: [] };
  }
  const indexBefore = new Map(a.map((s, i) => [s.id, i]));
  if (indexBefore.size !== a.length) return null;
  const idsAfter = new Set<string>();
  const added: StrokeDoc[] = [];
  let lastKept = -1;
  for (const s of b) {
    if (idsAfter.has(s.id)) return null;
    idsAfter.add(s.id);
    const i = indexBefore.get(s.id);
    if (i === undefined) {
      added.push(s);
      continue;
    }
    if (i < lastKept) return null;
    lastKept = i;
    if (a[i] !== s) replaced.push([a[i]!, s]);
  }
  return { replaced, added, removed: a.filter((s) => !idsAfter.has(s.id)) };
}

/**
 * The strokes `after` holds in place of `before`'s (same ids in the same order, the canvas the
 * same), as [before, after] pairs; null when strokes were added, removed or reordered, or the
 * canvas changed (`strokeDiff` with nothing added or removed).
 */
export function replacedStrokes(before: SceneDoc, after: SceneDoc): Array<[StrokeDoc, StrokeDoc]> | null {
  const diff = strokeDiff(before, after);
  return diff && diff.added.length === 0 && diff.removed.length === 0 ? diff.replaced : null;
}

/**
 * `replacedStrokes` as the strokes of `after` that replace `before`'s, each with its index
 * (the two scenes hold the same ids in the same order, so the strokes that differ are those at
 * the same index); null where `replacedStrokes` is.
 */
export function replacedAt(before: SceneDoc, after: SceneDoc): Array<[number, StrokeDoc]> | null {
  if (!replacedStrokes(before, after)) return null;
  const replaced: Array<[number, StrokeDoc]> = [];
  after.strokes.forEach((stroke, i) => {
    if (stroke !== before.strokes[i]) replaced.push([i, stroke]);
  });
  return replaced;
}
