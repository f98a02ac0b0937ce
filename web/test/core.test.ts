/**
 * The editor against the real core: the WebAssembly module built by scripts/build-wasm.sh,
 * loaded from its file. These check the facade's conversions and the editor's use of them;
 * the geometry itself is tested in the Rust crates.
 */
import { readFileSync, readdirSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { beforeAll, describe, expect, it } from "vitest";
import { loadCore } from "../src/core/wasm";
import type { Core } from "../src/core/types";
import { capOfShape, minimumPoints, parseRadius, type SceneDoc } from "../src/doc/scene";
import { TestEditor, FIG8_POINTS } from "./helpers";
import { SquashSession } from "../src/editor/squash";
import { GeometryCache } from "../src/view/geometryCache";
import { polylineBox } from "../src/util/box";
import { flatRegion, pixelRect, regionStrokes, replacedStrokes, type Box, type PixelRect } from "../src/view/regions";

const wasmFile = fileURLToPath(new URL("../pkg/xbsc_wasm_bg.wasm", import.meta.url));
const examplesDir = fileURLToPath(new URL("../../examples/", import.meta.url));
let core: Core;

beforeAll(async () => {
  core = await loadCore(readFileSync(wasmFile));
});

/** A straight stroke along y = 200 from x = 100 to 500, both radii `r`, round caps. */
function straight(r: number): SceneDoc {
  return {
    format: "xbsc",
    version: 1,
    canvas: { width: 700, height: 400, background: "#ffffff" },
    strokes: [
      {
        id: "bar",
        degree: 3,
        points: [100, 233.3333333333, 366.6666666667, 500].map((x) => ({ x, y: 200, r: [r, r], color: ["#ff0000", "#0000ff"] })),
      },
    ],
  };
}

describe("scene files through the core", () => {
  it("every example normalizes, and normalizing again changes nothing", () => {
    const files = readdirSync(examplesDir).filter((f) => f.endsWith(".json"));
    expect(files.length).toBeGreaterThan(0);
    for (const f of files) {
      const once = core.normalizeScene(readFileSync(examplesDir + f, "utf8"));
      expect(core.normalizeScene(JSON.stringify(once)), f).toEqual(once);
    }
  });

  it("an invalid scene throws the core's field-named message", () => {
    const bad = straight(10);
    bad.strokes[0]!.points[1]!.r[0] = -1;
    expect(() => core.normalizeScene(JSON.stringify(bad))).toThrow(/^strokes\[0\]\.points\[1\]\.r\[0\]: /);
    expect(() => core.normalizeScene("{")).toThrow();
  });

  it("a drawing made in the editor saves and loads back equal", () => {
    const t = new TestEditor(core);
    FIG8_POINTS.forEach(([x, y], i) => t.place(x, y, { r: [12 + i, 20 - i], color: ["#123456", "#abcdef"] }));
    t.rightClick();
    t.editor.setStroke("s1", { end: { shape: "point", length: 2 }, colorMode: "radial" });
    const saved = JSON.stringify(core.normalizeScene(JSON.stringify(t.editor.scene)));
    const fresh = new TestEditor(core);
    fresh.editor.loadScene(core.normalizeScene(saved));
    expect(core.normalizeScene(JSON.stringify(fresh.editor.scene))).toEqual(core.normalizeScene(saved));
    expect(fresh.editor.scene.strokes[0]?.points.map((p) => [p.x, p.y])).toEqual(FIG8_POINTS);
  });
});

describe("geometry for the construction view", () => {
  it("a straight stroke: envelopes at distance r on the right sides, area 2rL + πr²", () => {
    const r = 15;
    const [g] = core.geometry(straight(r));
    expect(g?.id).toBe("bar");
    if (!g) return;
    // Side 1 is on the left walking +x with y down: above the skeleton (smaller y).
    for (let i = 1; i < g.envelopes[0].length; i += 2) expect(g.envelopes[0][i]).toBeCloseTo(200 - r, 6);
    for (let i = 1; i < g.envelopes[1].length; i += 2) expect(g.envelopes[1][i]).toBeCloseTo(200 + r, 6);
    // Both envelopes run from the start to the end.
    expect(g.envelopes[0][0]).toBeCloseTo(100, 6);
    expect(g.envelopes[1].at(-2)).toBeCloseTo(500, 6);
    expect(g.skeleton[0]).toBeCloseTo(100, 9);
    expect(g.skeleton.at(-2)).toBeCloseTo(500, 9);
    const exact = 2 * r * 400 + Math.PI * r * r;
    expect(Math.abs(g.meshArea - exact) / exact).toBeLessThan(1e-3);
    // Caps join the envelope ends: the start cap from side 2's start to side 1's start.
    expect(g.caps[1][0]).toBeCloseTo(500, 6);
    expect(g.caps[1].at(-2)).toBeCloseTo(500, 6);
  });

  it("strokeAt finds the topmost stroke in paint order holding a point, and none outside", () => {
    const scene = straight(30);
    const inner = structuredClone(scene.strokes[0]!);
    inner.id = "inner";
    inner.points.forEach((p) => (p.r = [5, 5]));
    scene.strokes.push(inner);
    expect(core.strokeAt(scene, 300, 200)).toBe("inner");
    expect(core.strokeAt(scene, 300, 220)).toBe("bar");
    expect(core.strokeAt(scene, 300, 260)).toBeNull();
    // The wide stroke drawn last covers the thin one: a click there is on the wide one.
    scene.strokes.reverse();
    expect(core.strokeAt(scene, 300, 200)).toBe("bar");
  });

  it("the stroke index follows edits, finds bands and skips hidden strokes", () => {
    const scene = straight(30);
    const index = core.strokeIndex();
    try {
      index.update(scene);
      expect(index.strokeAt(300, 200)).toBe("bar");
      expect(index.strokesWithin({ minX: 0, minY: 0, maxX: 700, maxY: 400 })).toEqual(["bar"]);
      const [b] = index.bounds();
      expect(b!.minX).toBeCloseTo(70, 0);
      expect(b!.maxY).toBeCloseTo(230, 0);
      index.update({ ...scene, strokes: [{ ...scene.strokes[0]!, hidden: true }] });
      expect(index.strokeAt(300, 200)).toBeNull();
      expect(index.bounds()).toEqual([]);
    } finally {
      index.free();
    }
  });

  it("the editor reads a scene into its stroke index in idle time, not while the page's frames are busy", async () => {
    const base = straight(6);
    const strokes = Array.from({ length: 2000 }, (_, k) => ({
      ...structuredClone(base.strokes[0]!),
      id: `s${k}`,
      points: base.strokes[0]!.points.map((p, i) => ({ ...p, x: p.x + ((k * 7) % 90), y: 30 + ((k * 13) % 340) + 4 * i })),
    }));
    const calls: Array<{ done: boolean }> = [];
    const view = core.strokeIndex();
    const counted = {
      ...view,
      prepare(scene: SceneDoc, timeLeft: () => number) {
        const done = view.prepare(scene, timeLeft);
        calls.push({ done });
        return done;
      },
    };
    const t = new TestEditor({ ...core, strokeIndex: () => counted });
    let busy = true;
    t.editor.framesBusy = () => busy;
    t.editor.loadScene({ ...base, strokes });
    const rest = (ms: number) => new Promise((done) => setTimeout(done, ms));
    await rest(200);
    expect(calls).toEqual([]);
    busy = false;
    for (let waited = 0; !calls.at(-1)?.done && waited < 20_000; waited += 50) await rest(50);
    expect(calls.at(-1)?.done).toBe(true);
    // And the index answers as a whole read does.
    const whole = core.strokeIndex();
    whole.update(t.editor.scene);
    for (let x = 90; x < 700; x += 53) for (let y = 20; y < 400; y += 31) expect(t.editor.strokeAt(x, y)).toBe(whole.strokeAt(x, y));
    whole.free();
    view.free();
  });

  it("the stroke index read in slices (prepare) answers as one read at once, and update finishes a partial read", () => {
    const base = straight(6);
    // 600 overlapping strokes (slices of 50), a marking drawn over its parent.
    const strokes = Array.from({ length: 600 }, (_, k) => ({
      ...structuredClone(base.strokes[0]!),
      id: `s${k}`,
      points: base.strokes[0]!.points.map((p, i) => ({ ...p, x: p.x + ((k * 7) % 90), y: 30 + ((k * 13) % 340) + 4 * i })),
    }));
    strokes[10]!.parent = "s500";
    const scene = { ...base, strokes };
    const whole = core.strokeIndex();
    const sliced = core.strokeIndex();
    const partly = core.strokeIndex();
    try {
      whole.update(scene);
      // One slice a call: the time runs out after the first.
      const oneSlice = () => {
        let calls = 0;
        return () => (calls++ === 0 ? 1 : 0);
      };
      let calls = 0;
      while (!sliced.prepare(scene, oneSlice())) calls++;
      expect(calls).toBeGreaterThanOrEqual(2);
      sliced.update(scene); // nothing left to do
      expect(partly.prepare(scene, oneSlice())).toBe(false);
      partly.update(scene);
      for (let x = 90; x < 700; x += 37) {
        for (let y = 20; y < 400; y += 23) {
          const want = whole.strokeAt(x, y);
          expect(sliced.strokeAt(x, y)).toBe(want);
          expect(partly.strokeAt(x, y)).toBe(want);
        }
      }
      const on10 = scene.strokes[10]!.points[1]!;
      expect(sliced.strokeAt(on10.x, on10.y)).toBe(whole.strokeAt(on10.x, on10.y));
      const band = { minX: 0, minY: 100, maxX: 700, maxY: 300 };
      expect(sliced.strokesWithin(band)).toEqual(whole.strokesWithin(band));
      expect(sliced.bounds()).toEqual(whole.bounds());
      // An edit of one stroke after a sliced read is prepared at once (update replaces it).
      const next = { ...scene, strokes: scene.strokes.map((s, k) => (k === 7 ? { ...s, points: s.points.map((p) => ({ ...p, y: p.y + 9 })) } : s)) };
      expect(sliced.prepare(next, () => 0)).toBe(true);
      sliced.update(next);
      whole.update(next);
      expect(sliced.strokesWithin(band)).toEqual(whole.strokesWithin(band));
    } finally {
      whole.free();
      sliced.free();
      partly.free();
    }
  });

  it("sceneText is the core's scene file: what normalizeScene reads, and read back the same", () => {
    const scene = straight(30);
    const text = core.sceneText(scene);
    expect(JSON.parse(text)).toEqual(core.normalizeScene(JSON.stringify(scene)));
    expect(core.sceneText(core.normalizeScene(text))).toBe(text);
    expect(() => core.sceneText({ ...scene, strokes: [{ ...scene.strokes[0]!, degree: 9 }] })).toThrow(/strokes\[0\]\.degree/);
  });

  it("the stroke index follows an edit of one stroke of many by that stroke alone", () => {
    const base = straight(8);
    const strokes = Array.from({ length: 8 }, (_, k) => ({
      ...structuredClone(base.strokes[0]!),
      id: `s${k}`,
      points: base.strokes[0]!.points.map((p) => ({ ...p, y: 20 + 45 * k })),
    }));
    strokes[3]!.parent = "s2";
    const scene = { ...base, strokes };
    const index = core.strokeIndex();
    try {
      index.update(scene);
      expect(index.strokeAt(300, 20 + 45 * 5)).toBe("s5");
      // s5 moves down 20 px; s3 (a marking) is moved too and keeps its parent.
      const moved = strokes.map((s, k) => (k === 5 || k === 3 ? { ...s, points: s.points.map((p) => ({ ...p, y: p.y + 20 })) } : s));
      const next = { ...scene, strokes: moved };
      index.update(next);
      expect(index.strokeAt(300, 20 + 45 * 5)).toBeNull();
      expect(index.strokeAt(300, 20 + 45 * 5 + 20)).toBe("s5");
      expect(index.strokeAt(300, 20 + 45 * 3 + 20)).toBe("s3");
      const fresh = core.strokeIndex();
      fresh.update(next);
      expect(index.bounds()).toEqual(fresh.bounds());
      expect(index.strokesWithin({ minX: 0, minY: 100, maxX: 700, maxY: 300 })).toEqual(fresh.strokesWithin({ minX: 0, minY: 100, maxX: 700, maxY: 300 }));
      fresh.free();
    } finally {
      index.free();
    }
  });

  it("the stroke index follows strokes drawn, deleted, pasted and undone as a fresh index reads the scene", () => {
    const base = straight(8);
    const at = (k: number, id = `s${k}`) => ({
      ...structuredClone(base.strokes[0]!),
      id,
      points: base.strokes[0]!.points.map((p, i) => ({ ...p, x: p.x + ((k * 37) % 120), y: 20 + ((k * 53) % 360) + 3 * i })),
    });
    const first = { ...base, strokes: Array.from({ length: 40 }, (_, k) => at(k)) };
    first.strokes[12]!.parent = "s30";
    const drawn = { ...first, strokes: [...first.strokes, at(40, "pen")] };
    // s30 deleted: its marking s12 loses its parent (replaced); s3 deleted too.
    const deleted = {
      ...drawn,
      strokes: drawn.strokes.filter((s) => s.id !== "s30" && s.id !== "s3").map((s) => (s.id === "s12" ? { ...s, parent: undefined } : s)),
    };
    const pasted = { ...deleted, strokes: [...deleted.strokes.slice(0, 5), at(41, "paste1"), ...deleted.strokes.slice(5), at(42, "paste2")] };
    // And down to one stroke and none, and back: each an edit of one stroke.
    const one = { ...first, strokes: [first.strokes[0]!] };
    const none = { ...first, strokes: [] };
    const index = core.strokeIndex();
    try {
      for (const scene of [first, drawn, deleted, pasted, deleted, drawn, first, one, none, one]) {
        index.update(scene);
        const fresh = core.strokeIndex();
        fresh.update(scene);
        for (let x = 90; x < 700; x += 41) for (let y = 10; y < 400; y += 19) expect(index.strokeAt(x, y)).toBe(fresh.strokeAt(x, y));
        const on = (scene.strokes.find((s) => s.id === "s12") ?? scene.strokes[0])?.points[1];
        if (on) expect(index.strokeAt(on.x, on.y)).toBe(fresh.strokeAt(on.x, on.y));
        const band = { minX: 0, minY: 60, maxX: 700, maxY: 330 };
        expect(index.strokesWithin(band)).toEqual(fresh.strokesWithin(band));
        expect(index.bounds()).toEqual(fresh.bounds());
        fresh.free();
      }
    } finally {
      index.free();
    }
  });

  it("hidden and locked survive the core's reader and writer, written only when true", () => {
    const scene = straight(30);
    const flagged = { ...scene, strokes: [{ ...scene.strokes[0]!, hidden: true, locked: true }] };
    const back = core.normalizeScene(JSON.stringify(flagged));
    expect(back.strokes[0]).toMatchObject({ hidden: true, locked: true });
    const plain = core.normalizeScene(JSON.stringify({ ...scene, strokes: [{ ...scene.strokes[0]!, hidden: false }] }));
    expect("hidden" in plain.strokes[0]!).toBe(false);
    expect(() => core.normalizeScene(JSON.stringify({ ...scene, strokes: [{ ...scene.strokes[0]!, hidden: "yes" }] }))).toThrow(
      /strokes\[0\]\.hidden: expected true or false/,
    );
  });

  it("points placed inside a stroke group into a marking of it", () => {
    const t = new TestEditor(core, straight(40));
    [150, 250, 350, 450].forEach((x, i) => t.place(x, 195 + (i % 2) * 10, { r: [3, 3] }));
    t.rightClick();
    expect(t.editor.scene.strokes[1]?.parent).toBe("bar");
  });
});

describe("deformation and pictures", () => {
  it("an exact squash keeps the painted area and scales along the axis", () => {
    const scene = straight(20);
    const result = core.deform(scene, {
      strokeIds: ["bar"],
      factor: 0.6,
      axisDegrees: 0,
      method: "exact",
      iterations: 100,
      rate: 0.02,
      lockedRadii: [],
      fixedPoints: [],
      seed: 1,
    });
    const [area] = result.areas;
    expect(area?.id).toBe("bar");
    if (!area) return;
    expect(Math.abs(area.after - area.before) / area.before).toBeLessThan(1e-6);
    const xs = result.scene.strokes[0]!.points.map((p) => p.x);
    expect(Math.max(...xs) - Math.min(...xs)).toBeCloseTo(400 * 0.6, 6);
    // Thinner ends would lose area: the radii grew.
    expect(result.scene.strokes[0]!.points[0]!.r[0]).toBeGreaterThan(20);
  });

  it("a locked radius stays exactly as it was", () => {
    const result = core.deform(straight(20), {
      strokeIds: ["bar"],
      factor: 1.4,
      axisDegrees: 0,
      method: "annealing",
      iterations: 300,
      rate: 0.02,
      lockedRadii: [["bar", 1, 0]],
      fixedPoints: [["bar", 0]],
      seed: 7,
    });
    const p = result.scene.strokes[0]!.points;
    expect(p[1]!.r[0]).toBe(20);
    expect(p[0]).toMatchObject({ x: 100, y: 200 });
  });

  it("a bad request throws the core's message", () => {
    const request = { strokeIds: ["nope"], factor: 0.5, axisDegrees: 0, method: "exact" as const, iterations: 1, rate: 0.02, lockedRadii: [], fixedPoints: [], seed: 1 };
    expect(() => core.deform(straight(10), request)).toThrow(/nope/);
    expect(() => core.deform(straight(10), { ...request, strokeIds: ["bar"], factor: -1 })).toThrow();
  });

  it("the flat picture has the canvas size and the stroke's colours inside it", () => {
    const picture = core.render(straight(20), "flat", 1);
    expect([picture.width, picture.height]).toEqual([700, 400]);
    const px = picture.pixels;
    expect(px.length).toBe(700 * 400 * 4);
    const at = (x: number, y: number) => Array.from(px.slice((y * 700 + x) * 4, (y * 700 + x) * 4 + 4));
    expect(at(10, 10)).toEqual([255, 255, 255, 255]);
    const [r, , b] = at(300, 188); // near side 1's envelope: mostly red
    expect(r).toBeGreaterThan(b!);
    // A preview at a third of the size: sides rounded to the nearest pixel.
    const small = core.render(straight(20), "flat", 1 / 3);
    expect([small.width, small.height, small.pixels.length]).toEqual([233, 133, 233 * 133 * 4]);
    expect(() => core.render(straight(20), "flat", 0)).toThrow(/scale/);
  });

  it("the diffusion session converges step by step and follows an update", () => {
    const view = core.diffusion(straight(20), 1);
    try {
      expect([view.width, view.height, view.scale]).toEqual([700, 400, 1]);
      let steps = 0;
      while (!view.iterate(4) && steps < 200) steps++;
      expect(steps).toBeLessThan(200);
      const first = view.pixels().slice();
      const moved = straight(20);
      moved.strokes[0]!.points.forEach((p) => (p.y += 60));
      view.update(moved);
      steps = 0;
      while (!view.iterate(4) && steps < 200) steps++;
      expect(steps).toBeLessThan(200);
      const second = view.pixels();
      expect(second.length).toBe(first.length);
      const i = (200 * 700 + 300) * 4; // on the old skeleton: stroke colour before, background after
      expect(first.slice(i, i + 3)).not.toEqual(second.slice(i, i + 3));
      expect(Array.from(second.slice(i, i + 4))).toEqual([255, 255, 255, 255]);
    } finally {
      view.free();
    }
  });

  it("a diffusion session at a preview scale has the scaled size, before and after a step", () => {
    const view = core.diffusion(straight(20), 0.3);
    try {
      expect([view.width, view.height]).toEqual([210, 120]);
      expect(view.pixels().length).toBe(210 * 120 * 4);
      view.iterate(4);
      expect(view.pixels().length).toBe(210 * 120 * 4);
    } finally {
      view.free();
    }
    expect(() => core.diffusion(straight(20), Number.NaN)).toThrow(/scale/);
  });

  it("SVG and PNG export", () => {
    expect(core.svg(straight(10))).toMatch(/<svg[\s>]/);
    expect(Array.from(core.png(straight(10), "flat").slice(0, 4))).toEqual([137, 80, 78, 71]);
  });
});

describe("whole-stroke and point editing through the core", () => {
  const vase = () => core.normalizeScene(readFileSync(examplesDir + "vase.json", "utf8"));

  it("the Select tool picks the vase's body and bands through the core's painted bounds", () => {
    const t = new TestEditor(core, vase()).use("select");
    const v = t.editor.stroke("vase")!;
    const mid = v.points[Math.floor(v.points.length / 2)]!;
    const bounds = core.strokeBounds(t.editor.scene);
    expect(bounds.map((b) => b.id)).toEqual(t.editor.scene.strokes.map((s) => s.id));
    for (const b of bounds) expect(b.minX < b.maxX && b.minY < b.maxY).toBe(true);
    const box = bounds.find((b) => b.id === "vase")!;
    t.drag([box.minX - 5, box.minY - 5], [box.maxX + 5, box.maxY + 5]);
    expect([...t.editor.selection].sort()).toEqual(t.editor.scene.strokes.map((s) => s.id).sort());
    t.click(5, 5);
    expect(t.editor.selection.size).toBe(0);
    const at = core.strokeAt(t.editor.scene, mid.x, mid.y);
    t.click(mid.x, mid.y);
    expect([...t.editor.selection]).toEqual([at]);
  });

  it("a flat window render gives the full render's pixels in its rectangle, to the bit", () => {
    // Three strokes, one a marking of the first; the middle one moves down by 12 px.
    const base = straight(20);
    const bar = base.strokes[0]!;
    const at = (id: string, dy: number, r: number, parent?: string) => {
      const s = { ...structuredClone(bar), id, points: bar.points.map((p) => ({ ...p, y: p.y + dy, r: [r, r] as [number, number], color: [`#${id === "b" ? "00a0ff" : "ff8000"}`, "#20c040"] as [string, string] })) };
      if (parent) s.parent = parent;
      return s;
    };
    const before = { ...base, strokes: [at("m", -5, 4, "a"), at("a", 0, 20), at("b", 25, 12)] };
    const moved = { ...before.strokes[2]!, points: before.strokes[2]!.points.map((p) => ({ ...p, y: p.y + 12 })) };
    const after = { ...before, strokes: [before.strokes[0]!, before.strokes[1]!, moved] };
    const pairs = replacedStrokes(before, after)!;
    expect(pairs.map(([x, y]) => [x.id, y.id])).toEqual([["b", "b"]]);
    const geometry = new GeometryCache(core);
    const boxOf = (scene: SceneDoc) => (s: SceneDoc["strokes"][number]) => {
      const g = geometry.get(scene, s);
      if (g instanceof Error) return null;
      const xs: number[] = [];
      const ys: number[] = [];
      for (const line of [...g.envelopes, ...g.caps]) for (let i = 0; i < line.length; i += 2) (xs.push(line[i]!), ys.push(line[i + 1]!));
      return { minX: Math.min(...xs), minY: Math.min(...ys), maxX: Math.max(...xs), maxY: Math.max(...ys) };
    };
    const rect = pixelRect([boxOf(before)(before.strokes[2]!)!, boxOf(after)(moved)!], 2, 700, 400)!;
    expect(rect.y).toBeLessThan(225 - 12);
    const strokes = regionStrokes(after, rect, boxOf(after));
    // The wide stroke a meets the rectangle, so its marking m comes along (a family stays whole).
    expect(strokes.map((s) => s.id)).toEqual(["m", "a", "b"]);
    const full = core.render(after, "flat", 1);
    const part = core.renderFlatWindow({ ...after, strokes }, rect);
    expect([part.width, part.height]).toEqual([rect.width, rect.height]);
    expect(part.pixels.length).toBe(rect.width * rect.height * 4);
    let worst = 0;
    for (let y = 0; y < rect.height; y++) {
      for (let x = 0; x < rect.width; x++) {
        for (let c = 0; c < 4; c++) {
          const u = full.pixels[((rect.y + y) * full.width + rect.x + x) * 4 + c]!;
          const v = part.pixels[(y * rect.width + x) * 4 + c]!;
          worst = Math.max(worst, Math.abs(u - v));
        }
      }
    }
    expect(worst).toBe(0);
    // And outside the rectangle nothing changed between before and after.
    const old = core.render(before, "flat", 1);
    for (let y = 0; y < 400; y += 3) {
      for (let x = 0; x < 700; x += 3) {
        if (x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height) continue;
        const i = (y * 700 + x) * 4;
        expect([full.pixels[i], full.pixels[i + 1], full.pixels[i + 2]]).toEqual([old.pixels[i], old.pixels[i + 1], old.pixels[i + 2]]);
      }
    }
    // Anything but replaced strokes is not a region edit.
    expect(replacedStrokes(before, { ...after, strokes: [...after.strokes].reverse() })).toBeNull();
    expect(replacedStrokes(before, { ...after, strokes: after.strokes.slice(1) })).toBeNull();
    expect(replacedStrokes(before, { ...after, canvas: { ...after.canvas, width: 600 } })).toBeNull();
  });

  it("region updates of the flat picture through a pen stroke, a marking, a delete, two undos and a redo equal the full render", () => {
    // A marking m0 before its parent q in the file: the core draws q at m0's place, under the
    // strokes w0..w3 that cross it; deleting m0 moves q back above them, outside m0's box.
    const bar = straight(10).strokes[0]!;
    const make = (id: string, x0: number, y0: number, dx: number, dy: number, r: number, color: string, parent?: string) => {
      const s: SceneDoc["strokes"][number] = { ...structuredClone(bar), id, points: [0, 1, 2, 3].map((i) => ({ x: x0 + (dx * i) / 3, y: y0 + (dy * i) / 3, r: [r, r] as [number, number], color: [color, "#20c040"] as [string, string] })) };
      if (parent) s.parent = parent;
      return s;
    };
    const scene: SceneDoc = {
      ...straight(10),
      strokes: [
        make("m0", 420, 195, 60, 0, 4, "#ffff00", "q"),
        ...[0, 1, 2, 3].map((k) => make(`w${k}`, 200 + 70 * k, 120, 20, 160, 9, `#${(40 + 50 * k).toString(16)}30a0`)),
        make("q", 150, 200, 400, 10, 22, "#e04010"),
        make("far", 460, 330, 240, 0, 12, "#3050f0"),
        make("top", 60, 60, 200, 20, 12, "#10a0a0c0"),
      ],
    };
    const t = new TestEditor(core, scene).use("pen");
    const geometry = new GeometryCache(core);
    const boxOf = (doc: SceneDoc, s: SceneDoc["strokes"][number]): Box | null | Error => {
      const g = geometry.get(doc, s);
      return g instanceof Error ? g : polylineBox([...g.envelopes, ...g.caps]);
    };
    // The picture as the stage keeps it: a whole render once, then only the regions patched.
    let shown = t.editor.visibleScene;
    const picture = new Uint8ClampedArray(core.render(shown, "flat", 1).pixels);
    const rects: Record<string, PixelRect | null> = {};
    const update = (what: string) => {
      const next = t.editor.visibleScene;
      const region = flatRegion(shown, next, boxOf);
      expect(region, what).not.toBeNull();
      const rect = region!.rect;
      rects[what] = rect;
      if (rect) {
        const strokes = regionStrokes(next, rect, (s) => boxOf(next, s) as Box | null);
        const part = core.renderFlatWindow({ ...next, strokes }, rect);
        for (let y = 0; y < rect.height; y++) picture.set(part.pixels.subarray(y * rect.width * 4, (y + 1) * rect.width * 4), ((rect.y + y) * 700 + rect.x) * 4);
      }
      shown = next;
      const full = core.render(next, "flat", 1).pixels;
      let differ = 0;
      for (let i = 0; i < full.length; i++) if (full[i] !== picture[i]) differ++;
      expect(differ, `channels that differ from the full render after ${what}`).toBe(0);
    };
    // 1. A pen stroke across w0..w2 and q, the picture updated at every sample as the stage's frames do.
    const path = Array.from({ length: 40 }, (_, i) => ({ x: 180 + 6 * i, y: 150 + 40 * Math.sin(i / 6), pressure: 0.5, tiltX: 0, tiltY: 0, time: 8 * i }));
    const pen = (p: (typeof path)[number]) => ({ pointerType: "pen" as const, pointerId: 1, pressure: p.pressure, tiltX: 0, tiltY: 0, time: p.time });
    t.pointerDown(path[0]!.x, path[0]!.y, pen(path[0]!));
    update("the pen's first sample");
    for (const p of path.slice(1)) {
      t.pointerMove(p.x, p.y, { ...pen(p), coalesced: [p] });
      update(`the pen at ${p.x}`);
    }
    t.pointerUp(path[39]!.x, path[39]!.y, pen(path[39]!));
    update("the pen stroke");
    expect(t.editor.scene.strokes).toHaveLength(9);
    // 2. Four points inside "far": a marking of it.
    t.use("points");
    // (Clear of far's control points and radius circles: the click would grab them.)
    [490, 510, 580, 660].forEach((x, i) => t.place(x, 326 + (i % 2) * 8, { r: [3, 3] }));
    t.rightClick();
    expect(t.editor.scene.strokes.at(-1)?.parent).toBe("far");
    update("the marking");
    // 3. Delete m0: q's place in the drawing order moves, so its whole box is re-rendered.
    t.editor.select(["m0"]);
    expect(t.editor.deleteSelection()).toBe(true);
    update("the delete");
    const q = boxOf(scene, scene.strokes.find((s) => s.id === "q")!) as Box;
    const del = rects["the delete"]!;
    expect(del.x <= q.minX && del.x + del.width >= q.maxX && del.y <= q.minY && del.y + del.height >= q.maxY).toBe(true);
    // 4-6. Undo, undo, redo: each a region of the picture.
    expect(t.editor.undo()).toBe(true);
    update("the first undo");
    expect(t.editor.scene.strokes.map((s) => s.id)).toContain("m0");
    expect(t.editor.undo()).toBe(true);
    update("the second undo");
    expect(t.editor.scene.strokes).toHaveLength(9);
    expect(t.editor.redo()).toBe(true);
    update("the redo");
    expect(t.editor.scene.strokes).toHaveLength(10);
    for (const [what, rect] of Object.entries(rects)) expect(rect === null || rect.width * rect.height < 700 * 400, what).toBe(true);
    // A reorder of kept strokes is not a region edit; nor is a rectangle of more than half the canvas.
    const now = t.editor.visibleScene;
    expect(flatRegion(now, { ...now, strokes: [...now.strokes].reverse() }, boxOf)).toBeNull();
    const huge = { ...now, strokes: [...now.strokes, make("huge", 20, 200, 660, 0, 150, "#000000")] };
    expect(flatRegion(now, huge, boxOf)).toBeNull();
  });

  it("a flat edit session gives the full render's pixels through a drag, a second drag and an undo", () => {
    const bar = straight(10).strokes[0]!;
    // A fan of crossing strokes, one translucent and one a marking of the dragged one.
    const strokes = Array.from({ length: 12 }, (_, k) => ({
      ...structuredClone(bar),
      id: `f${k}`,
      points: bar.points.map((p, i) => ({
        ...p,
        x: 150 + 30 * k + 25 * i * Math.cos(k),
        y: 80 + 60 * i * Math.sin(1 + k / 3) + 10 * k,
        r: [6 + (k % 4) * 3, 4 + (i % 3) * 4] as [number, number],
        color: [`#${((k * 37 + 17) % 256).toString(16).padStart(2, "0")}60c0${k === 5 ? "80" : ""}`, "#f0a020"] as [string, string],
      })),
    }));
    strokes[8]!.parent = "f3";
    const start: SceneDoc = { ...straight(10), strokes };
    const window = { x: 100, y: 40, width: 420, height: 330 };
    const edit = core.flatEdit(start, ["f3"], window);
    const move = (scene: SceneDoc, dx: number, dy: number): SceneDoc => ({
      ...scene,
      strokes: scene.strokes.map((s) => (s.id === "f3" ? { ...s, points: s.points.map((p, i) => (i === 2 ? { ...p, x: p.x + dx, y: p.y + dy } : p)) } : s)),
    });
    let scene = start;
    const versions = [move(start, 14, -9), move(move(start, 14, -9), 30, 22), start];
    for (const [step, next] of versions.entries()) {
      scene = next;
      const rect = { x: 180, y: 90 + 10 * step, width: 150, height: 160 };
      const picture = edit.render(scene.strokes.filter((s) => s.id === "f3"), rect);
      const r = picture.rect;
      expect(r.x <= rect.x && r.y <= rect.y && r.x + r.width >= rect.x + rect.width && r.y + r.height >= rect.y + rect.height).toBe(true);
      const full = core.render(scene, "flat", 1);
      let differ = 0;
      let painted = 0;
      for (let y = 0; y < r.height; y++) {
        for (let x = 0; x < r.width; x++) {
          for (let c = 0; c < 4; c++) {
            const u = full.pixels[((r.y + y) * full.width + r.x + x) * 4 + c]!;
            if (u !== picture.pixels[(y * r.width + x) * 4 + c]) differ++;
            if (c === 0 && u !== 255) painted++;
          }
        }
      }
      expect(differ, `step ${step}`).toBe(0);
      expect(painted).toBeGreaterThan(1000);
    }
    // A stroke the session was not made to change is refused, by name.
    expect(() => edit.render([start.strokes[4]!], { x: 100, y: 40, width: 10, height: 10 })).toThrow(/f4/);
    edit.free();
  });

  it("the geometry cache fetches many strokes in one call of the core, the same geometry as one by one", () => {
    let calls = 0;
    const counting = { geometry: (s: SceneDoc) => (calls++, core.geometry(s)) };
    const scene = straight(20);
    const strokes = [0, 1, 2].map((k) => ({ ...structuredClone(scene.strokes[0]!), id: `s${k}`, points: scene.strokes[0]!.points.map((p) => ({ ...p, y: p.y + 40 * k })) }));
    strokes[2]!.parent = "s0";
    const many = { ...scene, strokes };
    const batch = new GeometryCache(counting);
    batch.prefetch(many, strokes);
    expect(calls).toBe(1);
    const single = new GeometryCache(core);
    for (const s of strokes) {
      const a = batch.get(many, s);
      const b = single.get(many, s);
      expect(a).not.toBeInstanceOf(Error);
      expect(a).toEqual(b);
    }
    expect(calls).toBe(1);
    // A batch the core refuses caches nothing; each stroke then gets its own error.
    const broken = { ...strokes[1]!, id: "bad", points: strokes[1]!.points.map((p) => ({ ...p, r: [-1, 5] as [number, number] })) };
    const mixed = { ...scene, strokes: [strokes[0]!, broken] };
    const again = new GeometryCache(counting);
    again.prefetch(mixed, mixed.strokes);
    expect(again.get(mixed, strokes[0]!)).not.toBeInstanceOf(Error);
    const error = again.get(mixed, broken);
    expect(error).toBeInstanceOf(Error);
    expect((error as Error).message).toMatch(/^strokes\[1\]\.points\[0\]\.r\[0\]/);
  });

  it("a selected stroke's custom cap points are handles: a drag moves one in the end's frame, one undo step", () => {
    // The straight bar (radius 30) with a custom end cap; the end's frame: c = (500, 200),
    // U = +x, V toward side 1 = -y (side 1 is on the left walking right, y down), r1 = r2 = 30.
    const scene = straight(30);
    scene.strokes[0]!.caps = { start: { shape: "round" }, end: { shape: "custom", points: [[1, 1], [2, 0], [1, -1]] } };
    const t = new TestEditor(core, scene).use("select");
    t.editor.select(["bar"]);
    const handles = t.editor.capHandles("bar");
    expect(handles.map((h) => [h.end, h.index])).toEqual([[1, 0], [1, 1], [1, 2]]);
    expect(handles[1]!.x).toBeCloseTo(560, 9);
    expect(handles[1]!.y).toBeCloseTo(200, 9);
    expect(handles[0]!.x).toBeCloseTo(530, 9);
    expect(handles[0]!.y).toBeCloseTo(170, 9);
    // Drag the tip (2, 0) to (590, 215): u = 90/30 = 3, v = -15/30 = -0.5.
    t.drag([560, 200], [590, 215], 3).expectState("idle");
    const cap = t.editor.stroke("bar")!.caps!.end;
    expect(cap.shape).toBe("custom");
    if (cap.shape !== "custom") return;
    expect(cap.points[1]![0]).toBeCloseTo(3, 9);
    expect(cap.points[1]![1]).toBeCloseTo(-0.5, 9);
    expect(cap.points[0]).toEqual([1, 1]);
    expect(t.editor.stroke("bar")!.points).toEqual(scene.strokes[0]!.points);
    t.editor.undo();
    const back = t.editor.stroke("bar")!.caps!.end;
    expect(back.shape === "custom" && back.points).toEqual([[1, 1], [2, 0], [1, -1]]);
    // Round caps have no such handles.
    expect(t.editor.capHandles("nope")).toEqual([]);
    t.editor.setStroke("bar", { end: { shape: "round" } });
    expect(t.editor.capHandles("bar")).toEqual([]);
  });

  it("moving the vase moves its markings with it; dragging one of its points makes them follow by the core's binding", () => {
    const t = new TestEditor(core, vase()).use("select");
    const before = t.editor.scene;
    t.editor.select(["vase"]);
    t.editor.nudge(10, -10);
    for (const s of t.editor.scene.strokes) {
      const old = before.strokes.find((o) => o.id === s.id)!;
      s.points.forEach((p, i) => {
        expect(p.x - old.points[i]!.x).toBeCloseTo(10, 9);
        expect(p.y - old.points[i]!.y).toBeCloseTo(-10, 9);
      });
    }
    // Widen the vase at every point by dragging radii: its markings move outward, and back.
    const start = t.editor.scene;
    t.editor.beginGesture();
    start.strokes[0]!.points.forEach((p, i) => t.editor.setRadius({ stroke: "vase", index: i }, 0, p.r[0] * 1.5));
    const wide = t.editor.scene;
    const moved = wide.strokes.filter((s) => s.parent === "vase").some((s) => s !== start.strokes.find((o) => o.id === s.id));
    expect(moved).toBe(true);
    start.strokes[0]!.points.forEach((p, i) => t.editor.setRadius({ stroke: "vase", index: i }, 0, p.r[0]));
    t.editor.endGesture();
    // Back where it started: the markings' own records come back exactly.
    expect(t.editor.scene.strokes.slice(1)).toEqual(start.strokes.slice(1));
  });

  it("Alt-click inserts a control point into the skeleton, the stroke nearly unchanged", () => {
    const t = new TestEditor(core, straight(15)).use("select");
    t.click(250, 200, { alt: true });
    const bar = t.editor.stroke("bar")!;
    expect(bar.points).toHaveLength(5);
    expect(t.editor.selectedPoints).toHaveLength(1);
    const index = t.editor.selectedPoints[0]!.index;
    expect(bar.points[index]!.y).toBeCloseTo(200, 9);
    expect(bar.points[0]).toEqual({ x: 100, y: 200, r: [15, 15], color: ["#ff0000", "#0000ff"] });
    // Far from any skeleton: nothing.
    t.click(250, 300, { alt: true });
    expect(t.editor.stroke("bar")!.points).toHaveLength(5);
  });
});

describe("squash & stretch from the rest shape", () => {
  const settings = { axisDegrees: 90, method: "exact" as const, iterations: 200, rate: 0.02 };
  const vase = () => core.normalizeScene(readFileSync(examplesDir + "vase.json", "utf8"));
  const maxDifference = (a: SceneDoc, b: SceneDoc) => {
    let worst = 0;
    a.strokes.forEach((s, i) =>
      s.points.forEach((p, j) => {
        const q = b.strokes[i]!.points[j]!;
        worst = Math.max(worst, Math.abs(p.x - q.x), Math.abs(p.y - q.y), Math.abs(p.r[0] - q.r[0]), Math.abs(p.r[1] - q.r[1]));
      }),
    );
    return worst;
  };

  it("0.6 then 1.67 gives what 1.67 gives; back to 1.00 gives the rest exactly, markings included", () => {
    const t = new TestEditor(core, vase());
    const rest = t.editor.scene;
    t.editor.select(["vase"]);
    const squash = new SquashSession(t.editor, core);
    expect(squash.setFactor(0.6, settings)).toBe(true);
    const squashed = t.editor.scene;
    expect(maxDifference(squashed, rest)).toBeGreaterThan(1);
    squash.setFactor(1.67, settings);
    const twoSteps = t.editor.scene;
    const direct = new TestEditor(core, vase());
    direct.editor.select(["vase"]);
    new SquashSession(direct.editor, core).setFactor(1.67, settings);
    expect(maxDifference(twoSteps, direct.editor.scene)).toBeLessThan(1e-9);
    // The markings came along in both.
    expect(maxDifference({ ...twoSteps, strokes: twoSteps.strokes.slice(1) }, { ...rest, strokes: rest.strokes.slice(1) })).toBeGreaterThan(1);
    squash.setFactor(1, settings);
    expect(maxDifference(t.editor.scene, rest)).toBeLessThan(1e-9);
    expect(t.editor.scene).toEqual(rest);
  });

  it("Apply makes the result the new rest shape; Reset goes back to it; another edit starts afresh", () => {
    const t = new TestEditor(core, vase());
    t.editor.select(["vase"]);
    const squash = new SquashSession(t.editor, core);
    squash.setFactor(0.8, settings);
    const applied = t.editor.scene;
    squash.apply();
    expect(squash.factor).toBe(1);
    squash.setFactor(1.25, settings);
    squash.reset();
    expect(t.editor.scene).toEqual(applied);
    // An outside edit (a nudge) is the new rest shape.
    t.editor.nudge(5, 0);
    const moved = t.editor.scene;
    expect(squash.rest).toBe(moved);
    expect(squash.factor).toBe(1);
  });
});

describe("the squash modes through the facade", () => {
  it("classic (the default) makes the vase squashed along x narrower and taller; skeleton leaves its skeleton", () => {
    const scene = core.normalizeScene(readFileSync(examplesDir + "vase.json", "utf8"));
    const request = { strokeIds: ["vase"], factor: 0.6, axisDegrees: 0, method: "exact" as const, iterations: 1, rate: 0.02, lockedRadii: [], fixedPoints: [], seed: 1 };
    const height = (s: SceneDoc) => {
      const ys = s.strokes[0]!.points.map((p) => p.y);
      return Math.max(...ys) - Math.min(...ys);
    };
    const classic = core.deform(scene, request);
    expect(height(classic.scene) / height(scene)).toBeCloseTo(1 / 0.6, 9);
    expect(Math.abs(classic.areas[0]!.after - classic.areas[0]!.before) / classic.areas[0]!.before).toBeLessThan(1e-9);
    const skeleton = core.deform(scene, { ...request, mode: "skeleton" });
    expect(height(skeleton.scene)).toBe(height(scene));
    expect(() => core.deform(scene, { ...request, mode: "sideways" as "classic" })).toThrow(/deformation request/);
  });
});

describe("the format's rules come from the core", () => {
  it("degree range, points per degree, defaults and the pointed cap's length (1, as the format says)", () => {
    const rules = core.formatRules();
    expect(rules).toMatchObject({ minDegree: 1, maxDegree: 5, defaultDegree: 3, pointCapLength: 1, defaultColorMode: "linear", defaultOutlineMode: "exact" });
    expect(rules.minimumPoints[3]).toBe(4);
    expect(capOfShape("point")).toEqual({ shape: "point", length: 1 });
    expect(minimumPoints(6)).toBe(Number.POSITIVE_INFINITY);
  });

  it("a typed radius that is empty, negative or past the format's bound is an error, never clamped", () => {
    expect(parseRadius(" 12.5 ")).toEqual({ ok: true, value: 12.5 });
    expect(parseRadius("")).toMatchObject({ ok: false, message: "is empty: enter a radius from 0 to 100000 px" });
    expect(parseRadius("-3")).toMatchObject({ ok: false });
    expect(parseRadius("1e9")).toEqual({ ok: false, message: "1e9 is above the format's largest radius, 100000 px" });
    expect(parseRadius("2000")).toEqual({ ok: true, value: 2000 });
  });
});

describe("exported SVG opens again", () => {
  it("the scene an exported SVG carries is the scene exported; an SVG without one is refused by name", () => {
    const scene = core.normalizeScene(readFileSync(examplesDir + "vase.json", "utf8"));
    expect(core.sceneFromSvg(core.svg(scene))).toEqual(scene);
    expect(() => core.sceneFromSvg('<svg xmlns="http://www.w3.org/2000/svg"/>')).toThrow();
  });
});
