/**
 * The Pen tool, headless, against the real core (the WebAssembly module): a pen stroke with
 * pressure and tilt becomes one fitted, selected stroke in one undo step; a mouse gets its
 * width from its speed; a tap is a dot; touches are ignored while a pen is in use.
 */
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { beforeAll, describe, expect, it } from "vitest";
import { loadCore } from "../src/core/wasm";
import type { Core } from "../src/core/types";
import { TOOLS } from "../src/editor/tools";
import { PALM_REJECTION_MS } from "../src/editor/tools/pen";
import type { PenSample, PointerInput } from "../src/editor/tools/tool";
import { TestEditor } from "./helpers";

const wasmFile = fileURLToPath(new URL("../pkg/xbsc_wasm_bg.wasm", import.meta.url));
let core: Core;

beforeAll(async () => {
  core = await loadCore(readFileSync(wasmFile));
});

/** A pen stroke left to right along a gentle wave, pressure rising to the middle and falling. */
function penPath(n: number, t0 = 0): PenSample[] {
  return Array.from({ length: n }, (_, i) => {
    const f = i / (n - 1);
    return { x: 100 + 400 * f, y: 200 + 30 * Math.sin(Math.PI * 2 * f), pressure: 0.1 + 0.9 * Math.sin(Math.PI * f), tiltX: 0, tiltY: 0, time: t0 + 4 * i };
  });
}

const pen = (s: PenSample, pointerId = 1): Partial<PointerInput> => ({ pointerType: "pen", pointerId, pressure: s.pressure, tiltX: s.tiltX, tiltY: s.tiltY, time: s.time });

/** Draw `path` with the pen, its moves in batches of four coalesced samples. */
function draw(t: TestEditor, path: PenSample[], opts: (s: PenSample) => Partial<PointerInput> = (s) => pen(s)): TestEditor {
  const [first, ...rest] = path;
  t.pointerDown(first!.x, first!.y, opts(first!));
  for (let i = 0; i < rest.length; i += 4) {
    const batch = rest.slice(i, i + 4);
    const last = batch[batch.length - 1]!;
    t.pointerMove(last.x, last.y, { ...opts(last), coalesced: batch });
  }
  const end = path[path.length - 1]!;
  return t.pointerUp(end.x, end.y, opts(end));
}

describe("the Pen tool", () => {
  it("is a toolbar tool beside Points, shortcut P", () => {
    const labels = TOOLS.map((s) => s.label);
    expect(labels.indexOf("Pen")).toBe(labels.indexOf("Points") + 1);
    expect(TOOLS.find((s) => s.label === "Pen")?.shortcut).toBe("p");
    const t = new TestEditor(core);
    expect(t.tool.use(t.tool.byShortcut("P")!.id)).toBe(true);
    expect(t.editor.tool).toBe("pen");
  });

  it("turns a pen stroke into one fitted, selected stroke, one undo step", () => {
    const t = new TestEditor(core).use("pen");
    t.editor.lastAttributes = { ...t.editor.lastAttributes, color: ["#112233", "#445566"] };
    const path = penPath(200);
    const [first, ...rest] = path;
    t.pointerDown(first!.x, first!.y, pen(first!)).expectState("drawing");
    for (let i = 0; i < 100; i += 4) t.pointerMove(rest[i + 3]!.x, rest[i + 3]!.y, { ...pen(rest[i + 3]!), coalesced: rest.slice(i, i + 4) });
    // The preview, while drawing: a polyline stroke through the samples so far.
    const preview = t.editor.scene.strokes;
    expect(preview).toHaveLength(1);
    expect(preview[0]!.degree).toBe(1);
    for (let i = 100; i < rest.length; i += 4) t.pointerMove(rest[i]!.x, rest[i]!.y, { ...pen(rest[i]!), coalesced: rest.slice(i, i + 4) });
    const end = path[path.length - 1]!;
    t.pointerUp(end.x, end.y, pen(end)).expectState("idle");

    const strokes = t.editor.scene.strokes;
    expect(strokes).toHaveLength(1);
    const stroke = strokes[0]!;
    expect(stroke.degree).toBe(3);
    expect(stroke.points.length).toBeGreaterThanOrEqual(4);
    expect(stroke.points.length).toBeLessThan(30);
    expect(t.editor.selection).toEqual(new Set([stroke.id]));
    expect(stroke.points[0]!.x).toBeCloseTo(100, 9);
    expect(stroke.points[0]!.y).toBeCloseTo(200, 9);
    expect(stroke.points[0]!.color).toEqual(["#112233", "#445566"]);
    // Pressure 0.1 at the ends and 1 in the middle, width 2 to 16: about 3.4 px and 16 px across.
    const width = (p: { r: [number, number] }) => p.r[0] + p.r[1];
    expect(width(stroke.points[0]!)).toBeCloseTo(2 + 14 * 0.1, 0);
    const middle = stroke.points[Math.floor(stroke.points.length / 2)]!;
    expect(width(middle)).toBeGreaterThan(12);
    expect(t.editor.message?.error).toBe(false);

    expect(t.editor.undo()).toBe(true);
    expect(t.editor.scene.strokes).toHaveLength(0);
    expect(t.editor.redo()).toBe(true);
    expect(t.editor.scene.strokes[0]).toEqual(stroke);
  });

  it("makes the side the pen leans toward wider", () => {
    const t = new TestEditor(core).use("pen");
    // Left to right: side 1 is up on screen; leaning up is tiltY < 0.
    draw(t, penPath(80).map((s) => ({ ...s, pressure: 0.8, tiltY: -40 })));
    const points = t.editor.scene.strokes[0]!.points;
    const middle = points[Math.floor(points.length / 2)]!;
    expect(middle.r[0]).toBeGreaterThan(1.5 * middle.r[1]);
  });

  it("gives a mouse its width from its speed, and a tap a dot", () => {
    const t = new TestEditor(core).use("pen");
    const mouse = (s: PenSample): Partial<PointerInput> => ({ pointerType: "mouse", pointerId: 1, pressure: 0.5, time: s.time });
    // Slow for 100 px, fast for 300 px.
    const path: PenSample[] = [];
    for (let i = 0, x = 100; i < 150; i++) {
      path.push({ x, y: 300, time: 8 * i });
      x += i < 100 ? 1 : 6;
    }
    draw(t, path, mouse);
    const stroke = t.editor.scene.strokes[0]!;
    const width = (p: { r: [number, number] }) => p.r[0] + p.r[1];
    const slow = stroke.points.filter((p) => p.x > 130 && p.x < 180).map(width);
    const fast = stroke.points.filter((p) => p.x > 300 && p.x < 500).map(width);
    expect(Math.min(...slow)).toBeGreaterThan(Math.max(...fast));

    t.pointerDown(50, 50, mouse({ x: 50, y: 50, time: 5000 })).pointerUp(50, 50, mouse({ x: 50, y: 50, time: 5050 }));
    const dot = t.editor.scene.strokes[1]!;
    expect(dot.points.every((p) => Math.hypot(p.x - 50, p.y - 50) < 1)).toBe(true);
    expect(t.editor.message?.text).toContain("a dot");
  });

  it("ignores touches while a pen is in use (palm rejection)", () => {
    const t = new TestEditor(core).use("pen");
    const path = penPath(40, 1000);
    const touch = (time: number): Partial<PointerInput> => ({ pointerType: "touch", pointerId: 7, pressure: 1, time });
    t.pointerDown(path[0]!.x, path[0]!.y, pen(path[0]!));
    // A palm lands and drags while the pen draws: ignored.
    t.pointerDown(300, 380, touch(1010)).pointerMove(320, 390, touch(1020));
    for (const s of path.slice(1)) t.pointerMove(s.x, s.y, pen(s));
    t.pointerUp(path[39]!.x, path[39]!.y, pen(path[39]!));
    expect(t.editor.scene.strokes).toHaveLength(1);
    expect(t.editor.scene.strokes[0]!.points.every((p) => p.y < 300)).toBe(true);
    // Just after the pen lifts, a touch still draws nothing; a while later it draws.
    const lifted = path[39]!.time!;
    t.pointerDown(300, 380, touch(lifted + 100)).pointerMove(350, 390, touch(lifted + 110)).pointerUp(350, 390, touch(lifted + 120));
    expect(t.editor.scene.strokes).toHaveLength(1);
    const later = lifted + PALM_REJECTION_MS + 10;
    t.pointerDown(300, 380, touch(later)).pointerMove(350, 390, touch(later + 10)).pointerUp(350, 390, touch(later + 20));
    expect(t.editor.scene.strokes).toHaveLength(2);
  });

  it("drops a cancelled stroke without an undo step, and refuses unusable settings", () => {
    const t = new TestEditor(core).use("pen");
    const path = penPath(30);
    t.pointerDown(path[0]!.x, path[0]!.y, pen(path[0]!)).pointerMove(path[5]!.x, path[5]!.y, pen(path[5]!));
    expect(t.editor.scene.strokes).toHaveLength(1);
    t.tool.cancel();
    t.expectState("idle");
    expect(t.editor.scene.strokes).toHaveLength(0);
    expect(t.editor.canUndo).toBe(false);

    expect(t.editor.setPenSettings({ tolerance: 0 })).toBe(false);
    expect(t.editor.message?.error).toBe(true);
    expect(t.editor.setPenSettings({ width: [10, 4] })).toBe(false);
    expect(t.editor.setPenSettings({ width: [1, 40], tolerance: 0.5, pressure: "none", taper: 0 })).toBe(true);
    draw(t, penPath(60));
    for (const p of t.editor.scene.strokes[0]!.points) {
      expect(p.r[0]).toBeCloseTo(20, 6);
      expect(p.r[1]).toBeCloseTo(20, 6);
    }
  });
});
