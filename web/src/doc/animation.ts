/**
 * A scene's keyframed animation (docs/FORMAT.md, "Animation"), as plain JSON records, and the
 * pure edits the timeline makes to it: keys added, moved, deleted and re-eased. The core
 * evaluates the animation (`sceneAt`); nothing here interpolates.
 *
 * The timeline shows a track as a row of diamonds; the property tracks of one stroke share a
 * row (a key of the row is every key of those tracks at that time), the way Spine and After
 * Effects summarise a layer, so that keying a point's pose (x, y, r1, r2) makes one diamond.
 */
import type { PointDoc, SceneDoc } from "./scene";

/** The shape of the segment from a key to the next (CSS names, or `cubic-bezier`'s four numbers). */
export type EasingDoc = "linear" | "hold" | "ease" | "ease-in" | "ease-out" | "ease-in-out" | [number, number, number, number];

export interface KeyDoc<T> {
  time: number;
  value: T;
  easing?: EasingDoc;
}

export interface DeformTrackDoc {
  strokes: string[];
  deform: "squash-stretch";
  axis?: "x" | "y" | number;
  pivot?: [number, number];
  mode?: "classic" | "skeleton";
  method?: "exact" | "anneal";
  iterations?: number;
  rate?: number;
  seed?: number;
  area?: "region" | "mesh";
  lock?: Array<{ stroke: string; point: number; side: 1 | 2 }>;
  fix?: Array<{ stroke: string; point: number }>;
  keys: Array<KeyDoc<number>>;
}

export type PointProperty = "x" | "y" | "r1" | "r2" | "color1" | "color2";
export type CapProperty = "capStartLength" | "capEndLength";

export interface PropertyTrackDoc {
  stroke: string;
  /** The control point's index (point properties only). */
  point?: number;
  property: PointProperty | CapProperty;
  keys: Array<KeyDoc<number | string>>;
}

export type TrackDoc = DeformTrackDoc | PropertyTrackDoc;

export interface AnimationDoc {
  fps: number;
  duration: number;
  loop?: boolean;
  tracks: TrackDoc[];
}

/** The easings the key menu offers by name. */
export const EASING_NAMES = ["linear", "hold", "ease", "ease-in", "ease-out", "ease-in-out"] as const;

/** Two key times closer than this (seconds) are the same time: well under a frame at 240 fps. */
export const SAME_TIME = 1e-6;

/** Properties a pose key records for each control point. */
export const POSE_PROPERTIES: readonly PointProperty[] = ["x", "y", "r1", "r2"];

export function isDeformTrack(track: TrackDoc): track is DeformTrackDoc {
  return "deform" in track;
}

/** Whether the scene has tracks to play: then the editor shows and edits the pose at a time. */
export function isAnimated(scene: SceneDoc): boolean {
  return (scene.animation?.tracks.length ?? 0) > 0;
}

/** A new animation: 2 s at 24 fps, looping, no tracks. */
export function newAnimation(): AnimationDoc {
  return { fps: 24, duration: 2, loop: true, tracks: [] };
}

/** A row of the timeline: one deformation track, or the property tracks of one stroke. */
export interface TimelineRow {
  label: string;
  /** Indices into `animation.tracks`. */
  tracks: number[];
  /** The distinct key times, in order. */
  times: number[];
}

export function timelineRows(animation: AnimationDoc): TimelineRow[] {
  const rows: TimelineRow[] = [];
  const byStroke = new Map<string, TimelineRow>();
  animation.tracks.forEach((track, index) => {
    if (isDeformTrack(track)) {
      rows.push({ label: `squash ${track.strokes.join(", ")}`, tracks: [index], times: [] });
      return;
    }
    let row = byStroke.get(track.stroke);
    if (!row) {
      row = { label: track.stroke, tracks: [], times: [] };
      byStroke.set(track.stroke, row);
      rows.push(row);
    }
    row.tracks.push(index);
  });
  // Two deformation tracks of the same strokes: number them, in file order.
  const seen = new Map<string, number>();
  for (const row of rows) {
    const n = (seen.get(row.label) ?? 0) + 1;
    seen.set(row.label, n);
    if (n > 1) row.label = `${row.label} (${n})`;
  }
  for (const row of rows) {
    const times: number[] = [];
    for (const i of row.tracks) for (const key of animation.tracks[i]!.keys) times.push(key.time);
    times.sort((a, b) => a - b);
    row.times = times.filter((t, k) => k === 0 || t - times[k - 1]! > SAME_TIME);
  }
  return rows;
}

/** A key of a row: the keys of the row's tracks at `time`. */
export interface RowKey {
  row: number;
  time: number;
}

function keyAt<T>(keys: ReadonlyArray<KeyDoc<T>>, time: number): number {
  return keys.findIndex((k) => Math.abs(k.time - time) <= SAME_TIME);
}

/** `keys` with the value at `time` set: the key there changed (its easing kept), or a new one. */
export function withKey<T>(keys: ReadonlyArray<KeyDoc<T>>, time: number, value: T): Array<KeyDoc<T>> {
  const at = keyAt(keys, time);
  if (at >= 0) return keys.map((k, i) => (i === at ? { ...k, value } : k));
  return [...keys, { time, value }].sort((a, b) => a.time - b.time);
}

function mapRowTracks(animation: AnimationDoc, row: TimelineRow, f: (track: TrackDoc) => TrackDoc | null): AnimationDoc {
  const tracks: TrackDoc[] = [];
  animation.tracks.forEach((track, i) => {
    if (!row.tracks.includes(i)) tracks.push(track);
    else {
      const next = f(track);
      if (next) tracks.push(next);
    }
  });
  return { ...animation, tracks };
}

/**
 * Move the row's keys at `from` to `to` (clamped to the animation's span). Refused, with why,
 * when another key of those tracks is already at `to`.
 */
export function moveRowKey(animation: AnimationDoc, row: TimelineRow, from: number, to: number): { ok: true; animation: AnimationDoc; time: number } | { ok: false; message: string } {
  const time = Math.min(animation.duration, Math.max(0, to));
  if (Math.abs(time - from) <= SAME_TIME) return { ok: true, animation, time: from };
  for (const i of row.tracks) {
    const keys = animation.tracks[i]!.keys;
    if (keyAt(keys, from) >= 0 && keyAt(keys, time) >= 0) {
      return { ok: false, message: `${row.label} already has a key at ${formatTime(time)}: move or delete that one first` };
    }
  }
  const next = mapRowTracks(animation, row, (track) => {
    const at = keyAt(track.keys, from);
    if (at < 0) return track;
    const keys = track.keys.map((k, i) => (i === at ? { ...k, time } : k)).sort((a, b) => a.time - b.time);
    return { ...track, keys } as TrackDoc;
  });
  return { ok: true, animation: next, time };
}

/** Delete the row's keys at `time`; a track left without keys goes too. */
export function deleteRowKey(animation: AnimationDoc, row: TimelineRow, time: number): AnimationDoc {
  return mapRowTracks(animation, row, (track) => {
    const keys = track.keys.filter((k) => Math.abs(k.time - time) > SAME_TIME);
    return keys.length === 0 ? null : ({ ...track, keys } as TrackDoc);
  });
}

/** Set the easing of the row's keys at `time` (the segment from them to their next keys). */
export function easeRowKey(animation: AnimationDoc, row: TimelineRow, time: number, easing: EasingDoc): AnimationDoc {
  return mapRowTracks(animation, row, (track) => {
    const at = keyAt(track.keys, time);
    if (at < 0) return track;
    const keys = track.keys.map((k, i) => {
      if (i !== at) return k;
      const { easing: _old, ...rest } = k;
      return easing === "linear" ? rest : { ...rest, easing };
    });
    return { ...track, keys } as TrackDoc;
  });
}

/** The easing of the row's first key at `time` ("linear" when it gives none). */
export function rowKeyEasing(animation: AnimationDoc, row: TimelineRow, time: number): EasingDoc {
  for (const i of row.tracks) {
    const key = animation.tracks[i]!.keys.find((k) => Math.abs(k.time - time) <= SAME_TIME);
    if (key) return key.easing ?? "linear";
  }
  return "linear";
}

function pointValue(point: PointDoc, property: PointProperty): number | string {
  switch (property) {
    case "x":
      return point.x;
    case "y":
      return point.y;
    case "r1":
      return point.r[0];
    case "r2":
      return point.r[1];
    case "color1":
      return point.color[0];
    case "color2":
      return point.color[1];
  }
}

function setPointValue(point: PointDoc, property: PointProperty, value: number | string): PointDoc {
  switch (property) {
    case "x":
      return { ...point, x: value as number };
    case "y":
      return { ...point, y: value as number };
    case "r1":
      return { ...point, r: [value as number, point.r[1]] };
    case "r2":
      return { ...point, r: [point.r[0], value as number] };
    case "color1":
      return { ...point, color: [value as string, point.color[1]] };
    case "color2":
      return { ...point, color: [point.color[0], value as string] };
  }
}

/** Key `properties` of the control points `refs` of `shown` (the pose on screen) at `time`. */
export function keyPoints(
  animation: AnimationDoc,
  shown: SceneDoc,
  refs: ReadonlyArray<{ stroke: string; index: number }>,
  time: number,
  properties: readonly PointProperty[] = POSE_PROPERTIES,
): AnimationDoc {
  let tracks = [...animation.tracks];
  for (const ref of refs) {
    const point = shown.strokes.find((s) => s.id === ref.stroke)?.points[ref.index];
    if (!point) continue;
    for (const property of properties) {
      const value = pointValue(point, property);
      const at = tracks.findIndex((t) => !isDeformTrack(t) && t.stroke === ref.stroke && t.point === ref.index && t.property === property);
      if (at >= 0) tracks[at] = { ...tracks[at]!, keys: withKey(tracks[at]!.keys as Array<KeyDoc<number | string>>, time, value) } as TrackDoc;
      else tracks = [...tracks, { stroke: ref.stroke, point: ref.index, property, keys: [{ time, value }] }];
    }
  }
  return { ...animation, tracks };
}

/** The index of the deformation track of exactly `strokes` (in any order), or -1. */
export function deformTrackOf(animation: AnimationDoc, strokes: Iterable<string>): number {
  const wanted = [...strokes].sort().join("\n");
  return animation.tracks.findIndex((t) => isDeformTrack(t) && [...t.strokes].sort().join("\n") === wanted);
}

/**
 * Key a squash-and-stretch factor of `strokes` at `time`: on the deformation track of exactly
 * those strokes, or on a new one (axis in degrees from the panel, the other settings the
 * format's defaults: pivot at the centre of the control points, classic, exact).
 */
export function keyDeformation(animation: AnimationDoc, strokes: readonly string[], axisDegrees: number, factor: number, time: number): AnimationDoc {
  const at = deformTrackOf(animation, strokes);
  const tracks = [...animation.tracks];
  if (at >= 0) {
    const track = tracks[at] as DeformTrackDoc;
    tracks[at] = { ...track, keys: withKey(track.keys, time, factor) };
  } else {
    const axis = axisDegrees === 90 ? "y" : axisDegrees === 0 ? "x" : axisDegrees;
    tracks.push({ strokes: [...strokes], deform: "squash-stretch", axis, keys: [{ time, value: factor }] });
  }
  return { ...animation, tracks };
}

/** The animation with `strokeId`'s tracks gone (deformation tracks lose that stroke). */
export function withoutStroke(animation: AnimationDoc, strokeId: string): { animation: AnimationDoc; removed: number } {
  let removed = 0;
  const tracks: TrackDoc[] = [];
  for (const track of animation.tracks) {
    if (isDeformTrack(track)) {
      const strokes = track.strokes.filter((s) => s !== strokeId);
      if (strokes.length === track.strokes.length) tracks.push(track);
      else if (strokes.length > 0) tracks.push({ ...track, strokes, lock: track.lock?.filter((l) => l.stroke !== strokeId), fix: track.fix?.filter((f) => f.stroke !== strokeId) });
      else removed++;
    } else if (track.stroke === strokeId) removed++;
    else tracks.push(track);
  }
  return { animation: { ...animation, tracks }, removed };
}

function renamed(animation: AnimationDoc, from: string, to: string): AnimationDoc {
  const swap = (id: string) => (id === from ? to : id);
  return {
    ...animation,
    tracks: animation.tracks.map((track) =>
      isDeformTrack(track)
        ? { ...track, strokes: track.strokes.map(swap), lock: track.lock?.map((l) => ({ ...l, stroke: swap(l.stroke) })), fix: track.fix?.map((f) => ({ ...f, stroke: swap(f.stroke) })) }
        : { ...track, stroke: swap(track.stroke) },
    ),
  };
}

const sameJson = (a: unknown, b: unknown): boolean => a === b || JSON.stringify(a) === JSON.stringify(b);

export function formatTime(t: number): string {
  return `${t.toFixed(2)} s`;
}

/**
 * Carry an edit made on the pose on screen back into the document (the rest shape and its
 * animation): `rest` is the document, `shown` the scene at `time` the edit started from, and
 * `next` the edited scene. The rules, for each stroke:
 *
 * - a value with a property track gets a key at `time` (the key there changes, or a new one),
 *   so editing a point where its property has a key changes that key;
 * - a value without one is the rest shape's own, shown as it is unless a deformation track
 *   squashes the stroke at that time: then it edits the rest shape, and where the squash moves
 *   it away from the rest shape the edit is refused, since it could not land where it is drawn;
 * - the stroke's other settings (caps, degree, modes, parent) are the rest shape's;
 * - a new stroke joins the rest shape as drawn; a deleted stroke takes its tracks with it; a
 *   renamed one keeps them; inserting or deleting control points of a stroke whose points are
 *   keyed is refused, as it would shift the keys onto other points.
 */
export function absorbEdit(rest: SceneDoc, shown: SceneDoc, next: SceneDoc, time: number): { ok: true; scene: SceneDoc; note?: string } | { ok: false; message: string } {
  if (!rest.animation) return { ok: true, scene: next };
  let animation: AnimationDoc = rest.animation;
  const restById = new Map(rest.strokes.map((s) => [s.id, s]));
  const shownById = new Map(shown.strokes.map((s) => [s.id, s]));
  const nextIds = new Set(next.strokes.map((s) => s.id));
  // A rename: the same place in the list, an id that is new, and the old one gone.
  if (next.strokes.length === shown.strokes.length) {
    next.strokes.forEach((s, i) => {
      const before = shown.strokes[i]!;
      if (s.id !== before.id && !shownById.has(s.id) && !nextIds.has(before.id)) {
        animation = renamed(animation, before.id, s.id);
        const r = restById.get(before.id);
        if (r) {
          restById.delete(before.id);
          restById.set(s.id, { ...r, id: s.id });
        }
        shownById.set(s.id, { ...before, id: s.id });
        shownById.delete(before.id);
      }
    });
  }
  let removedTracks = 0;
  for (const s of shown.strokes) {
    if (shownById.has(s.id) && !nextIds.has(s.id)) {
      const out = withoutStroke(animation, s.id);
      animation = out.animation;
      removedTracks += out.removed;
    }
  }
  const tracks = (): PropertyTrackDoc[] => animation.tracks.filter((t): t is PropertyTrackDoc => !isDeformTrack(t));
  const strokes = [];
  for (const after of next.strokes) {
    const before = shownById.get(after.id);
    const base = restById.get(after.id);
    if (!before || !base) {
      strokes.push(after);
      continue;
    }
    if (before === after || sameJson(before, after)) {
      strokes.push(base);
      continue;
    }
    const keyed = tracks().filter((t) => t.stroke === after.id);
    if (after.points.length !== before.points.length) {
      if (keyed.some((t) => t.point !== undefined)) {
        return { ok: false, message: `${after.id}'s control points are keyed: adding or deleting points would move the keys onto other points. Delete its keys first` };
      }
      if (!sameJson(base.points, before.points)) {
        return { ok: false, message: `${after.id} is squashed at ${formatTime(time)}: add or delete its points where it is at rest (a time where its factor is 1)` };
      }
      strokes.push(after);
      continue;
    }
    const points: PointDoc[] = [];
    for (let i = 0; i < after.points.length; i++) {
      let point = base.points[i]!;
      for (const property of ["x", "y", "r1", "r2", "color1", "color2"] as const) {
        const was = pointValue(before.points[i]!, property);
        const now = pointValue(after.points[i]!, property);
        if (was === now) continue;
        const track = keyed.find((t) => t.point === i && t.property === property);
        if (track) {
          const index = animation.tracks.indexOf(track);
          const tracksNext: TrackDoc[] = [...animation.tracks];
          tracksNext[index] = { ...track, keys: withKey(track.keys, time, now) };
          animation = { ...animation, tracks: tracksNext };
        } else if (pointValue(point, property) !== was) {
          return { ok: false, message: `${after.id} is squashed at ${formatTime(time)}: edit its points at a time where its factor is 1, or key them (K)` };
        } else {
          point = setPointValue(point, property, now);
        }
      }
      points.push(point);
    }
    const { points: _p, ...settings } = after;
    const stroke = { ...settings, points };
    for (const [property, end] of [
      ["capStartLength", "start"],
      ["capEndLength", "end"],
    ] as const) {
      const track = keyed.find((t) => t.property === property);
      const capBefore = before.caps?.[end];
      const capAfter = after.caps?.[end];
      if (!track || capBefore?.shape !== "point" || capAfter?.shape !== "point" || capBefore.length === capAfter.length) continue;
      const index = animation.tracks.indexOf(track);
      const tracksNext: TrackDoc[] = [...animation.tracks];
      tracksNext[index] = { ...track, keys: withKey(track.keys, time, capAfter.length ?? 0) };
      animation = { ...animation, tracks: tracksNext };
      const restCap = base.caps?.[end];
      if (stroke.caps && restCap) stroke.caps = { ...stroke.caps, [end]: restCap };
    }
    strokes.push(stroke);
  }
  const { animation: _a, ...nextScene } = next;
  const scene: SceneDoc = { ...nextScene, version: 2, strokes, animation };
  const note = removedTracks > 0 ? `and ${removedTracks} animation track${removedTracks === 1 ? "" : "s"} of the deleted stroke${removedTracks === 1 ? "" : "s"}` : undefined;
  return note ? { ok: true, scene, note } : { ok: true, scene };
}
