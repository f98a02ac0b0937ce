/**
 * The diffused view's solver (`DiffusionSolver`, which the page runs in a Web Worker) against the
 * real core: its warm, incremental solves after drags give the picture a cold render gives.
 */
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { beforeAll, describe, expect, it } from "vitest";
import { loadCore } from "../src/core/wasm";
import type { Core } from "../src/core/types";
import type { SceneDoc } from "../src/doc/scene";
import { DiffusionSolver, PARTNER_CHANNELS, PartnerFailed, SHARED_MAX_PIXELS, type DiffusionPartner, type DiffusionPicture } from "../src/core/diffusionSolver";
import type { DiffusionView } from "../src/core/types";

const wasmFile = fileURLToPath(new URL("../pkg/xbsc_wasm_bg.wasm", import.meta.url));
const examplesDir = fileURLToPath(new URL("../../examples/", import.meta.url));
let core: Core;

beforeAll(async () => {
  core = await loadCore(readFileSync(wasmFile));
});

const example = (name: string): SceneDoc => core.normalizeScene(readFileSync(`${examplesDir}${name}.json`, "utf8"));

/** The scene with the middle point of stroke `index` moved by (dx, dy), as a drag leaves it. */
function dragged(scene: SceneDoc, index: number, dx: number, dy: number): SceneDoc {
  const next = structuredClone(scene);
  const stroke = next.strokes[index]!;
  const point = stroke.points[Math.floor(stroke.points.length / 2)]!;
  point.x += dx;
  point.y += dy;
  return next;
}

/**
 * The largest difference of a channel between two RGBA8 pictures. The solver holds every pixel
 * within 0.5/255 of the exact solution, cold or warm, so two solves of one scene round to values
 * at most 1 apart.
 */
function largestDifference(a: Uint8ClampedArray, b: Uint8ClampedArray): number {
  expect(a.length).toBe(b.length);
  let most = 0;
  for (let i = 0; i < a.length; i++) most = Math.max(most, Math.abs(a[i]! - b[i]!));
  return most;
}

const cold = (scene: SceneDoc): Uint8ClampedArray => core.render(scene, "diffuse", 1).pixels;

describe("the diffused view's solver", () => {
  for (const name of ["eye", "apple"]) {
    it(`${name}: two drags at the preview scale, each then at full resolution, then an undo, match cold renders`, async () => {
      const solver = new DiffusionSolver(core);
      try {
        const scene = example(name);
        const preview = Math.sqrt((240 * 240) / (scene.canvas.width * scene.canvas.height));
        // Cold: the picture after the first iteration is shown while the solve goes on: full
        // size, not converged, and already close to the converged one.
        const early: DiffusionPicture[] = [];
        const first = await solver.solve(scene, 1, (p) => early.push(p));
        expect(first.converged).toBe(true);
        expect([first.width, first.height]).toEqual([scene.canvas.width, scene.canvas.height]);
        expect(early.length).toBe(1);
        expect([early[0]!.width, early[0]!.height, early[0]!.converged]).toEqual([first.width, first.height, false]);
        // (2/255 at most on the eye, 1/255 on the apple.)
        expect(largestDifference(early[0]!.pixels, first.pixels)).toBeLessThanOrEqual(8);
        // The first drag: previews while it moves, the full resolution once it ends.
        const steps = [dragged(scene, 0, 6, -4), dragged(scene, 0, 12, -8), dragged(scene, 0, 20, -12)];
        for (const step of steps) {
          const p = await solver.solve(step, preview);
          expect(p.converged).toBe(true);
          expect([p.width, p.height]).toEqual([Math.round(scene.canvas.width * preview), Math.round(scene.canvas.height * preview)]);
        }
        const once = steps[2]!;
        // Warm: the converged picture alone.
        const warmEarly: DiffusionPicture[] = [];
        const afterFirst = await solver.solve(once, 1, (p) => warmEarly.push(p));
        expect(afterFirst.converged).toBe(true);
        expect(warmEarly.length).toBe(0);
        const reference = cold(once);
        expect(largestDifference(afterFirst.pixels, reference)).toBeLessThanOrEqual(1);
        // The picture did change where the drag went.
        expect(largestDifference(afterFirst.pixels, first.pixels)).toBeGreaterThan(16);
        // A second drag, of another stroke, from there.
        const twice = dragged(once, scene.strokes.length - 1, -15, 10);
        await solver.solve(twice, preview);
        const afterSecond = await solver.solve(twice, 1);
        expect(afterSecond.converged).toBe(true);
        expect(largestDifference(afterSecond.pixels, cold(twice))).toBeLessThanOrEqual(1);
        // Undo both: back to the first picture, and to the cold render of the scene.
        const undone = await solver.solve(scene, 1);
        expect(largestDifference(undone.pixels, cold(scene))).toBeLessThanOrEqual(1);
        expect(largestDifference(undone.pixels, first.pixels)).toBeLessThanOrEqual(1);
      } finally {
        solver.free();
      }
    });
  }

  it("a scene solved ahead (the worker's preparation) is solved when it is asked for, at both scales", async () => {
    const solver = new DiffusionSolver(core);
    try {
      const scene = example("apple");
      const preview = Math.sqrt((240 * 240) / (scene.canvas.width * scene.canvas.height));
      for (const scale of [preview, 1]) {
        const run = solver.start(scene, scale);
        expect(run.warm).toBe(false);
        expect((await run.advance()) || (await run.settle())).toBe(true);
      }
      // The switch: each scale's first picture is the converged one, of a session already warm.
      for (const scale of [preview, 1]) {
        const run = solver.start(structuredClone(scene), scale);
        expect(run.warm).toBe(true);
        const picture = await run.first();
        expect(picture.converged).toBe(true);
        expect(largestDifference(picture.pixels, core.render(scene, "diffuse", scale).pixels)).toBeLessThanOrEqual(1);
      }
      // An edit after the preparation is solved from there.
      const edited = dragged(scene, 0, 10, -6);
      const after = await solver.solve(edited, 1);
      expect(after.converged).toBe(true);
      expect(largestDifference(after.pixels, cold(edited))).toBeLessThanOrEqual(1);
      // Another drawing of the same size (other strokes) is no edit: its first picture shows.
      const other = structuredClone(edited);
      other.strokes = other.strokes.map((s) => ({ ...s, id: `${s.id}-other` }));
      other.strokes.reverse();
      const early: DiffusionPicture[] = [];
      const otherPicture = await solver.solve(other, 1, (p) => early.push(p));
      expect(early.length).toBe(1);
      expect(otherPicture.converged).toBe(true);
      expect(largestDifference(otherPicture.pixels, cold(other))).toBeLessThanOrEqual(1);
    } finally {
      solver.free();
    }
  });

  it("a new canvas size starts a session of that size; a scene that cannot be solved throws and the next one solves", async () => {
    const solver = new DiffusionSolver(core);
    try {
      const scene = example("eye");
      await solver.solve(scene, 0.25);
      const wider = structuredClone(scene);
      wider.canvas.width = 800;
      const p = await solver.solve(wider, 0.25);
      expect([p.width, p.height]).toEqual([200, Math.round(scene.canvas.height * 0.25)]);
      expect(p.pixels.length).toBe(p.width * p.height * 4);
      await expect(solver.solve(scene, Number.NaN)).rejects.toThrow(/scale/);
      expect((await solver.solve(scene, 1)).converged).toBe(true);
    } finally {
      solver.free();
    }
  });
});

/**
 * The partner worker's part in this thread: a second session of the core that solves the
 * channels `PARTNER_CHANNELS`, its planes copied as the worker's messages copy them; `steps`
 * counts its iteration calls and the channels it sent.
 */
function localPartner(fail = false): DiffusionPartner & { steps: number; sent: Set<number> } {
  let view: DiffusionView | null = null;
  const partner = {
    steps: 0,
    sent: new Set<number>(),
    open(scene: SceneDoc, scale: number) {
      view?.free();
      view = core.diffusion(structuredClone(scene), scale);
      view.share(PARTNER_CHANNELS);
    },
    update: (scene: SceneDoc) => view!.update(structuredClone(scene)),
    build: () => view!.build(),
    async step(iterations: number) {
      if (fail) throw new PartnerFailed("the partner failed (a test)");
      partner.steps++;
      const converged = view!.iterate(iterations);
      const planes: Array<[number, Float32Array]> = [];
      for (let c = 0; c < view!.channelCount(); c++) {
        if (PARTNER_CHANNELS & (1 << c)) {
          planes.push([c, view!.channel(c).slice()]);
          partner.sent.add(c);
        }
      }
      return { converged, planes };
    },
    adopt(planes: Array<[number, Float32Array]>, converged: boolean) {
      for (const [c, plane] of planes) view!.adopt(c, plane.slice(), converged);
    },
    free() {
      view?.free();
      view = null;
    },
  };
  return partner;
}

/** The apple with one colour translucent: four channels, two solved by each side. */
function translucent(scene: SceneDoc): SceneDoc {
  const next = structuredClone(scene);
  next.strokes[1]!.points[0]!.color = ["#ff000080", next.strokes[1]!.points[0]!.color[1]!];
  return next;
}

describe("the full-resolution channels shared with a partner worker", () => {
  for (const [name, load, channels] of [
    ["apple", () => example("apple"), [2]],
    ["translucent apple", () => translucent(example("apple")), [2, 3]],
  ] as const) {
    it(`${name}: a drag, a drag again and an undo give the pictures of one solver alone, to the bit (the full resolution built ahead after the previews)`, async () => {
      const partner = localPartner();
      const shared = new DiffusionSolver(core, partner);
      const alone = new DiffusionSolver(core);
      try {
        const scene = load();
        const preview = Math.sqrt((240 * 240) / (scene.canvas.width * scene.canvas.height));
        const once = dragged(scene, 0, 20, -12);
        const twice = dragged(once, scene.strokes.length - 1, -15, 10);
        // Cold (its first picture too), then each drag's previews and its full resolution, then
        // the undo.
        const firsts: Uint8ClampedArray[][] = [[], []];
        const sequence: Array<[SceneDoc, number]> = [
          [scene, 1],
          [dragged(scene, 0, 6, -4), preview],
          [once, preview],
          [once, 1],
          [twice, preview],
          [twice, 1],
          [scene, 1],
        ];
        for (const [step, scale] of sequence) {
          const a = await shared.solve(step, scale, (p) => firsts[0]!.push(p.pixels));
          const b = await alone.solve(step, scale, (p) => firsts[1]!.push(p.pixels));
          // After a preview the worker builds the full resolution's problem ahead (here and at
          // the partner); the one alone does not: the same pictures all the same.
          if (scale < 1) shared.start(step, 1).build();
          expect(a.converged).toBe(true);
          expect([a.width, a.height]).toEqual([b.width, b.height]);
          expect(largestDifference(a.pixels, b.pixels)).toBe(0);
        }
        // The cold solves' first pictures: at full resolution, and the first preview.
        expect(firsts[0]!.length).toBe(2);
        for (const [i, first] of firsts[0]!.entries()) expect(largestDifference(first, firsts[1]![i]!)).toBe(0);
        // The partner did solve its channels, at full resolution only.
        expect(partner.steps).toBeGreaterThanOrEqual(4);
        expect([...partner.sent].sort()).toEqual(channels);
      } finally {
        shared.free();
        alone.free();
      }
    });
  }

  it("a problem built in slices (the worker's preparation), left for a request and then for an edit, gives the pictures of one built at once, to the bit", async () => {
    const partner = localPartner();
    const sliced = new DiffusionSolver(core, partner);
    const alone = new DiffusionSolver(core);
    try {
      const scene = example("apple");
      const preview = Math.sqrt((240 * 240) / (scene.canvas.width * scene.canvas.height));
      const edited = dragged(scene, 1, 9, 5);
      // The preparation at full resolution, left after two slices of one stroke (the apple
      // has a few strokes: more slices would build it), for the switch's preview request.
      let run = sliced.start(scene, 1);
      expect(run.buildSome(1)).toBe(false);
      expect(run.buildSome(1)).toBe(false);
      const previewed = await sliced.solve(scene, preview);
      expect(largestDifference(previewed.pixels, (await alone.solve(scene, preview)).pixels)).toBe(0);
      // The request's full resolution goes on from the slices (its session has the scene: the
      // solve goes to its end at once, as does `rest` of one built whole); the partner built its
      // copy whole.
      const full = await sliced.solve(scene, 1);
      expect(full.converged).toBe(true);
      expect(largestDifference(full.pixels, (await alone.start(scene, 1).rest()).pixels)).toBe(0);
      // A preparation of an edit, left mid-way for another edit, which is solved.
      run = sliced.start(edited, 1);
      let slices = 0;
      while (!run.buildSome(1) && slices < 2) slices++;
      const again = dragged(edited, 0, -6, 3);
      const b = await sliced.solve(again, 1);
      expect(largestDifference(b.pixels, cold(again))).toBeLessThanOrEqual(1);
      // Sliced to the end, then solved: the edit's picture.
      run = sliced.start(edited, 1);
      while (!run.buildSome(1)) slices++;
      expect(slices).toBeGreaterThan(2);
      const c = await sliced.solve(edited, 1);
      expect(largestDifference(c.pixels, cold(edited))).toBeLessThanOrEqual(1);
    } finally {
      sliced.free();
      alone.free();
    }
  });

  it(`a canvas of more than ${SHARED_MAX_PIXELS} pixels is solved alone, without the partner's copy`, async () => {
    const partner = localPartner();
    const shared = new DiffusionSolver(core, partner);
    try {
      const scene = example("eye");
      scene.canvas.width = 1500;
      scene.canvas.height = Math.ceil(SHARED_MAX_PIXELS / 1500) + 1;
      const p = await shared.solve(scene, 1);
      expect(p.converged).toBe(true);
      expect(partner.steps).toBe(0);
      // Back to the eye's size: shared again.
      await shared.solve(example("eye"), 1);
      expect(partner.steps).toBeGreaterThan(0);
    } finally {
      shared.free();
    }
  });

  it("a failed partner fails the solve with its message; freed alone, the solver goes on by itself", async () => {
    const shared = new DiffusionSolver(core, localPartner(true));
    try {
      const scene = example("eye");
      await expect(shared.solve(scene, 1)).rejects.toThrow(/partner failed/);
      shared.free(true);
      const p = await shared.solve(scene, 1);
      expect(p.converged).toBe(true);
      expect(largestDifference(p.pixels, cold(scene))).toBeLessThanOrEqual(1);
    } finally {
      shared.free();
    }
  });
});
