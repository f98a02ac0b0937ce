/**
 * The timeline's document edits (keys added, moved, deleted, re-eased) and the pose lens:
 * edits made on the pose at a time land in the document as the rules of `absorbEdit` say. The
 * last part drives the editor on the real core, in the order a user works.
 */
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { beforeAll, describe, expect, it } from "vitest";
import { loadCore } from "../src/core/wasm";
import type { Core } from "../src/core/types";
import type { SceneDoc } from "../src/doc/scene";
import {
  type AnimationDoc,
  type PropertyTrackDoc,
  absorbEdit,
  deleteRowKey,
  easeRowKey,
  keyDeformation,
  keyPoints,
  moveRowKey,
  rowKeyEasing,
  timelineRows,
  withKey,
} from "../src/doc/animation";
import { Editor } from "../src/editor/editor";

const wasmFile = fileURLToPath(new URL("../pkg/xbsc_wasm_bg.wasm", import.meta.url));
let core: Core;

beforeAll(async () => {
  core = await loadCore(readFileSync(wasmFile));
});

const XS = [100, 233.25, 366.75, 500];

/** A bar along y = 200 whose point 1 goes up to y = 150 at 1 s; a second, still stroke. */
function scene(extra: AnimationDoc["tracks"] = []): SceneDoc {
  const bar = (id: string, y: number) => ({
    id,
    degree: 3,
    points: XS.map((x) => ({ x, y, r: [10, 10] as [number, number], color: ["#ff0000", "#0000ff"] as [string, string] })),
  });
  return {
    format: "xbsc",
    version: 2,
    canvas: { width: 700, height: 400, background: "#ffffff" },
    strokes: [bar("bar", 200), bar("still", 320)],
    animation: {
      fps: 10,
      duration: 2,
      loop: false,
      tracks: [
        {
          stroke: "bar",
          point: 1,
          property: "y",
          keys: [
            { time: 0, value: 200 },
            { time: 1, value: 150, easing: "ease-in-out" },
          ],
        },
        ...extra,
      ],
    },
  };
}

const yTrack = (s: SceneDoc) => s.animation!.tracks[0] as PropertyTrackDoc;

describe("key edits", () => {
  it("withKey changes the key at a time (keeping its easing) or adds one in order", () => {
    const keys = yTrack(scene()).keys;
    expect(withKey(keys, 1, 140)).toEqual([
      { time: 0, value: 200 },
      { time: 1, value: 140, easing: "ease-in-out" },
    ]);
    expect(withKey(keys, 0.5, 170).map((k) => k.time)).toEqual([0, 0.5, 1]);
  });

  it("a stroke's property tracks share a row; a deformation track has its own", () => {
    const s = scene([{ strokes: ["still"], deform: "squash-stretch", keys: [{ time: 0.5, value: 0.7 }] }]);
    const animation = keyPoints(s.animation!, s, [{ stroke: "bar", index: 2 }], 1.5);
    const rows = timelineRows(animation);
    expect(rows.map((r) => r.label)).toEqual(["bar", "squash still"]);
    expect(rows[0]!.times).toEqual([0, 1, 1.5]);
    expect(rows[0]!.tracks).toHaveLength(1 + 4); // y of point 1, and x, y, r1, r2 of point 2
  });

  it("moving a row's key moves every key of the row at that time, and refuses a collision", () => {
    const s = scene();
    const row = timelineRows(s.animation!)[0]!;
    const moved = moveRowKey(s.animation!, row, 1, 1.5);
    expect(moved.ok && yTrack({ ...s, animation: moved.animation }).keys.map((k) => k.time)).toEqual([0, 1.5]);
    const clash = moveRowKey(s.animation!, row, 1, 0);
    expect(clash.ok).toBe(false);
    if (!clash.ok) expect(clash.message).toMatch(/already has a key at 0.00 s/);
    const clamped = moveRowKey(s.animation!, row, 1, 9);
    expect(clamped.ok && clamped.time).toBe(2);
  });

  it("easing and deleting act on the picked key; a track without keys goes", () => {
    const s = scene();
    const row = timelineRows(s.animation!)[0]!;
    const eased = easeRowKey(s.animation!, row, 0, "hold");
    expect(rowKeyEasing(eased, row, 0)).toBe("hold");
    expect(rowKeyEasing(easeRowKey(eased, row, 0, "linear"), row, 0)).toBe("linear");
    expect("easing" in easeRowKey(eased, row, 0, "linear").tracks[0]!.keys[0]!).toBe(false);
    const once = deleteRowKey(s.animation!, row, 0);
    expect((once.tracks[0] as PropertyTrackDoc).keys).toHaveLength(1);
    expect(deleteRowKey(once, row, 1).tracks).toHaveLength(0);
  });

  it("keying a squash reuses the track of exactly those strokes", () => {
    let a = keyDeformation(scene().animation!, ["still", "bar"], 90, 0.6, 0.5);
    a = keyDeformation(a, ["bar", "still"], 90, 1.2, 1);
    const squash = a.tracks.filter((t) => "deform" in t);
    expect(squash).toHaveLength(1);
    expect(squash[0]!.keys).toEqual([
      { time: 0.5, value: 0.6 },
      { time: 1, value: 1.2 },
    ]);
    expect(keyDeformation(a, ["bar"], 0, 0.8, 0).tracks.at(-1)).toMatchObject({ strokes: ["bar"], axis: "x" });
  });
});

describe("edits of the pose go back into the document", () => {
  /** The pose at 1 s without the core: point 1 of the bar at its key's y. */
  function shownAt1(s: SceneDoc): SceneDoc {
    const { animation: _a, ...rest } = s;
    const strokes = s.strokes.map((st) => (st.id === "bar" ? { ...st, points: st.points.map((p, i) => (i === 1 ? { ...p, y: 150 } : p)) } : st));
    return { ...rest, strokes };
  }

  it("a keyed value changes its key; an unkeyed one edits the rest shape", () => {
    const rest = scene();
    const shown = shownAt1(rest);
    const next = { ...shown, strokes: shown.strokes.map((st) => (st.id === "bar" ? { ...st, points: st.points.map((p, i) => (i === 1 ? { ...p, x: 240, y: 140 } : p)) } : st)) };
    const out = absorbEdit(rest, shown, next, 1);
    expect(out.ok).toBe(true);
    if (!out.ok) return;
    expect(yTrack(out.scene).keys[1]).toEqual({ time: 1, value: 140, easing: "ease-in-out" });
    const point = out.scene.strokes[0]!.points[1]!;
    expect(point.x).toBe(240); // unkeyed: the rest shape's
    expect(point.y).toBe(200); // keyed: the rest shape keeps its own value
    // Between keys the edit adds one.
    const between = absorbEdit(rest, shown, next, 0.5);
    expect(between.ok && yTrack(between.scene).keys.map((k) => k.time)).toEqual([0, 0.5, 1]);
  });

  it("refuses an unkeyed edit where a squash moves the stroke away from its rest shape", () => {
    const rest = scene([{ strokes: ["still"], deform: "squash-stretch", keys: [{ time: 0, value: 0.5 }] }]);
    const shown = { ...shownAt1(rest), strokes: shownAt1(rest).strokes.map((st) => (st.id === "still" ? { ...st, points: st.points.map((p) => ({ ...p, r: [14, 14] as [number, number] })) } : st)) };
    const next = { ...shown, strokes: shown.strokes.map((st) => (st.id === "still" ? { ...st, points: st.points.map((p, i) => (i === 0 ? { ...p, r: [20, 14] as [number, number] } : p)) } : st)) };
    const out = absorbEdit(rest, shown, next, 1);
    expect(out.ok).toBe(false);
    if (!out.ok) expect(out.message).toMatch(/^still is squashed at 1.00 s/);
  });

  it("a deleted stroke takes its tracks, a renamed one keeps them, and keyed points cannot be deleted", () => {
    const rest = scene();
    const shown = shownAt1(rest);
    const gone = absorbEdit(rest, shown, { ...shown, strokes: shown.strokes.filter((s) => s.id !== "bar") }, 1);
    expect(gone.ok && gone.scene.animation!.tracks).toEqual([]);
    expect(gone.ok && gone.note).toMatch(/1 animation track/);
    const renamed = absorbEdit(rest, shown, { ...shown, strokes: shown.strokes.map((s) => (s.id === "bar" ? { ...s, id: "beam" } : s)) }, 1);
    expect(renamed.ok && yTrack(renamed.scene).stroke).toBe("beam");
    expect(renamed.ok && renamed.scene.strokes[0]!.points[1]!.y).toBe(200);
    const fewer = absorbEdit(rest, shown, { ...shown, strokes: shown.strokes.map((s) => (s.id === "bar" ? { ...s, points: s.points.slice(0, 3).concat([s.points[3]!, s.points[3]!]) } : s)) }, 1);
    expect(fewer.ok).toBe(false);
  });
});

describe("the editor at a time, on the real core", () => {
  it("shows the pose, drags change the key at that time, and undo steps back one edit at a time", () => {
    const editor = new Editor(core, scene());
    const y1 = () => editor.scene.strokes[0]!.points[1]!.y;
    expect(y1()).toBe(200);
    editor.setTime(1);
    expect(y1()).toBeCloseTo(150, 9);
    const ref = { stroke: "bar", index: 1 };
    // Drag the point twice, one gesture each, then a third edit of an unkeyed value.
    for (const y of [145, 130]) {
      editor.beginGesture();
      editor.movePoint(ref, XS[1]!, y - 5);
      editor.movePoint(ref, XS[1]!, y);
      editor.endGesture();
    }
    expect(y1()).toBeCloseTo(130, 9);
    expect(yTrack(editor.document.scene).keys[1]!.value).toBe(130);
    expect(editor.document.scene.strokes[0]!.points[1]!.y).toBe(200);
    editor.setRadius({ stroke: "bar", index: 2 }, 0, 25);
    expect(editor.document.scene.strokes[0]!.points[2]!.r[0]).toBe(25);
    editor.undo();
    expect(editor.document.scene.strokes[0]!.points[2]!.r[0]).toBe(10);
    editor.undo();
    expect(yTrack(editor.document.scene).keys[1]!.value).toBe(145);
    expect(y1()).toBeCloseTo(145, 9);
    editor.undo();
    expect(yTrack(editor.document.scene).keys[1]!.value).toBe(150);
    // Back at 0 s the pose is the first key's.
    editor.setTime(0);
    expect(y1()).toBe(200);
    // The saved document is what the core reads back as it is.
    const saved = core.normalizeScene(JSON.stringify(editor.document.scene));
    expect(saved.animation!.tracks).toEqual(editor.document.scene.animation!.tracks);
  });

  it("a squash track deforms the pose with the area kept, and the frame times follow the format", () => {
    const s = scene([{ strokes: ["still"], deform: "squash-stretch", keys: [{ time: 0, value: 1 }, { time: 2, value: 0.5 }] }]);
    expect(Array.from(core.frameTimes(s))).toHaveLength(21);
    const at = core.sceneAt(s, 2);
    expect(at.animation).toBeUndefined();
    const still = at.strokes[1]!;
    // The classic squash of a horizontal bar along y stretches it along x: longer, so thinner
    // for the same area.
    expect(still.points[3]!.x - still.points[0]!.x).toBeGreaterThan(400);
    expect(still.points[0]!.r[0]).toBeLessThan(10);
    expect(() => core.sceneAt(s, Number.NaN)).toThrow(/finite/);
  });
});
