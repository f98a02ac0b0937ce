// The end-to-end scenarios, in order; they share one page, so later ones build on earlier ones.
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { test, assert } from "./harness.mjs";
import { diffusedDiffer, flatDiffer, flatPictureCurrent, openScene, penStroke, screenOf, shot, waitFrames } from "./page.mjs";

const scene = (page) => page.evaluate(() => window.xbsc.editor.scene);
const status = (page) => page.locator("#status").textContent();

/** A small PNG made by the browser itself: a radial gradient, an eye-ish thing to trace. */
async function makePng(page) {
  const b64 = await page.evaluate(() => {
    const c = document.createElement("canvas");
    c.width = 320;
    c.height = 200;
    const g = c.getContext("2d");
    const grad = g.createRadialGradient(160, 100, 10, 160, 100, 150);
    grad.addColorStop(0, "#3a6ea5");
    grad.addColorStop(0.3, "#f4e3c1");
    grad.addColorStop(1, "#8a5a3b");
    g.fillStyle = grad;
    g.fillRect(0, 0, 320, 200);
    return c.toDataURL("image/png").split(",")[1];
  });
  return Buffer.from(b64, "base64");
}

// Within a 700 × 400 canvas (the smallest among the examples), in canvas pixels.
const POINTS = [
  [120, 290, 18, 30],
  [260, 110, 26, 14],
  [420, 300, 20, 34],
  [580, 140, 12, 22],
];

test("the editor starts with the wasm core and the eye example", async (ctx) => {
  const { page, url } = ctx;
  // A fresh browser profile: no autosave yet, so the editor opens on the eye example.
  await page.goto(url);
  await page.waitForSelector("body[data-ready=true]", { timeout: 20_000 });
  const s = await scene(page);
  assert.ok(s.strokes.length > 0, "the start scene has strokes");
  await waitFrames(page);
  await shot(ctx, "01-start-eye-construction");
  assert.deepEqual(ctx.errors, []);
});

test("draw a stroke: four clicks through the point window and a right-click", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("New drawing").click();
  await page.getByLabel("Canvas OK").click();
  assert.equal((await scene(page)).strokes.length, 0);
  for (const [x, y, r0, r1] of POINTS) {
    const at = await screenOf(page, x, y);
    await page.mouse.click(at.x, at.y);
    const win = page.getByRole("dialog", { name: "Control point" });
    await win.waitFor({ state: "visible" });
    await page.getByLabel("Side 1 radius").fill(String(r0));
    await page.getByLabel("Side 2 radius").fill(String(r1));
    if (x === POINTS[0][0]) {
      await page.getByLabel("Side 1 colour", { exact: true }).fill("#ff4000");
      await page.getByLabel("Side 2 colour", { exact: true }).fill("#2040ff");
    }
    await waitFrames(page, 2);
    if (x === POINTS[2][0]) await shot(ctx, "02-point-window");
    await page.getByRole("button", { name: "OK", exact: true }).click();
    await win.waitFor({ state: "hidden" });
  }
  // The window remembers the last confirmed point.
  const last = await screenOf(page, 620, 350);
  await page.mouse.click(last.x, last.y);
  assert.equal(await page.getByLabel("Side 1 radius").inputValue(), "12");
  await page.getByRole("button", { name: "Cancel", exact: true }).click();

  const mid = await screenOf(page, 350, 370);
  await page.mouse.click(mid.x, mid.y, { button: "right" });
  const s = await scene(page);
  assert.equal(s.strokes.length, 1);
  assert.equal(s.strokes[0].degree, 3);
  // Clicks land on whole screen pixels: positions within a pixel at the fitted zoom.
  s.strokes[0].points.forEach((p, i) => {
    const [x, y, r0, r1] = POINTS[i];
    assert.ok(Math.abs(p.x - x) < 1 && Math.abs(p.y - y) < 1, `point ${i} at ${p.x}, ${p.y}`);
    assert.deepEqual(p.r, [r0, r1]);
  });
  assert.deepEqual(s.strokes[0].points[0].color, ["#ff4000", "#2040ff"]);
  await waitFrames(page);
  await shot(ctx, "03-stroke-drawn");
});

test("a right-click with too few points says how many more are needed", async (ctx) => {
  const { page } = ctx;
  const at = await screenOf(page, 650, 360);
  await page.mouse.click(at.x, at.y);
  await page.getByRole("button", { name: "OK", exact: true }).click();
  await page.mouse.click(at.x - 40, at.y - 40, { button: "right" });
  assert.match(await status(page), /needs 4 points: place 3 more/);
  await page.keyboard.press("Backspace"); // nothing selected: drops the ungrouped point
  assert.equal(await page.evaluate(() => window.xbsc.editor.pending.length), 0);
});

test("drag a radius circle; the outline follows while dragging; undo and redo", async (ctx) => {
  const { page } = ctx;
  const [x, y, r0] = POINTS[1];
  // Side 1's circle of point 1, on its right-hand side (side 2's circle is smaller there).
  const from = await screenOf(page, x + r0, y);
  const to = await screenOf(page, x + 50, y);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move((from.x + to.x) / 2, from.y, { steps: 4 });
  const during = await page.evaluate(() => window.xbsc.editor.scene.strokes[0].points[1].r[0]);
  assert.ok(during > r0 + 5 && during < 50, `radius changes while dragging (${during})`);
  await page.mouse.move(to.x, to.y, { steps: 4 });
  await waitFrames(page);
  await shot(ctx, "04-dragging-radius");
  await page.mouse.up();
  const after = (await scene(page)).strokes[0].points[1].r;
  assert.ok(Math.abs(after[0] - 50) < 0.5, `side 1 radius is now 50 (${after[0]})`);
  assert.equal(after[1], POINTS[1][3]);

  await page.keyboard.press("Control+z");
  assert.equal((await scene(page)).strokes[0].points[1].r[0], r0, "one undo undoes the whole drag");
  await page.keyboard.press("Control+Shift+z");
  assert.ok(Math.abs((await scene(page)).strokes[0].points[1].r[0] - 50) < 0.5, "redo");
  await page.getByLabel("Undo").click();
  assert.equal((await scene(page)).strokes[0].points[1].r[0], r0);
  await page.getByLabel("Redo").click();
  assert.ok(Math.abs((await scene(page)).strokes[0].points[1].r[0] - 50) < 0.5);
});

test("drag a control point to move it", async (ctx) => {
  const { page } = ctx;
  const [x, y] = POINTS[2];
  const from = await screenOf(page, x, y);
  const to = await screenOf(page, x + 30, y - 40);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(to.x, to.y, { steps: 6 });
  await page.mouse.up();
  const p = (await scene(page)).strokes[0].points[2];
  assert.ok(Math.abs(p.x - (x + 30)) < 1 && Math.abs(p.y - (y - 40)) < 1, `moved to ${p.x}, ${p.y}`);
});

test("side panel: caps, degree, colour and outline modes", async (ctx) => {
  const { page } = ctx;
  await page.evaluate(() => window.xbsc.editor.select(["s1"]));
  await page.getByLabel("Start cap", { exact: true }).selectOption("flat");
  await page.getByLabel("End cap", { exact: true }).selectOption("point");
  await page.getByLabel("End cap length").fill("2.5");
  await page.getByLabel("End cap length").press("Enter");
  await page.getByLabel("Colour mode").selectOption("radial");
  await page.getByLabel("Outline mode").selectOption("offset");
  await page.getByLabel("Degree").selectOption("2");
  let s = (await scene(page)).strokes[0];
  assert.equal(s.caps.start.shape, "flat");
  assert.deepEqual(s.caps.end, { shape: "point", length: 2.5 });
  assert.equal(s.colorMode, "radial");
  assert.equal(s.outlineMode, "offset");
  assert.equal(s.degree, 2);
  await page.getByLabel("Degree").selectOption("5");
  assert.match(await status(page), /Degree 5 needs 6 control points/);
  await page.getByLabel("Degree").selectOption("3");
  await page.getByLabel("Outline mode").selectOption("exact");
  await page.getByLabel("Start cap", { exact: true }).selectOption("round");
  s = (await scene(page)).strokes[0];
  assert.equal(s.degree, 3);
  await waitFrames(page);
  await shot(ctx, "05-caps");
});

test("load a background image (file picker), and a failed load says so", async (ctx) => {
  const { page } = ctx;
  const png = await makePng(page);
  await page.getByLabel("Background image file").setInputFiles({ name: "eye.png", mimeType: "image/png", buffer: png });
  await page.waitForFunction(() => window.xbsc.stage.background !== null);
  assert.match(await status(page), /Background image eye\.png \(320×200\)/);
  await page.getByLabel("Background opacity").fill("0.8");
  assert.equal(await page.evaluate(() => window.xbsc.stage.background.opacity), 0.8);
  await waitFrames(page);
  await shot(ctx, "06-background-image");
  await page
    .getByLabel("Background image file")
    .setInputFiles({ name: "broken.png", mimeType: "image/png", buffer: Buffer.from("not a png at all") });
  await page.waitForFunction(() => document.getElementById("status").textContent.includes("broken.png"));
  assert.match(await status(page), /broken\.png could not be loaded/);
  assert.equal(await page.evaluate(() => window.xbsc.stage.background.name), "eye.png", "the old image stays");
});

test("save, reload: the drawing is still there (autosave), and the saved file reopens", async (ctx) => {
  const { page } = ctx;
  const before = await scene(page);
  const [download] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Save scene file").click()]);
  const text = await readFile(await download.path(), "utf8");
  const saved = JSON.parse(text);
  assert.equal(saved.format, "xbsc");
  assert.equal(saved.strokes.length, 1);
  assert.equal(saved.strokes[0].points.length, 4);

  await page.reload();
  await page.waitForSelector("body[data-ready=true]");
  const canonical = (s) => page.evaluate((s) => window.xbsc.core.normalizeScene(JSON.stringify(s)), s);
  assert.deepEqual(await canonical(await scene(page)), await canonical(before), "autosave brought the drawing back");
  assert.match(await status(page), /restored/);
  await page.waitForFunction(() => window.xbsc.stage.background?.name === "eye.png", null, { timeout: 5000 });

  await page.getByLabel("New drawing").click();
  await page.getByLabel("Canvas OK").click();
  assert.equal((await scene(page)).strokes.length, 0);
  await page.getByLabel("Scene file", { exact: true }).setInputFiles({ name: "mine.json", mimeType: "application/json", buffer: Buffer.from(text) });
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.length === 1);
  assert.deepEqual(await canonical(await scene(page)), await canonical(before), "the saved file holds the drawing");
});

test("opening an invalid file shows the core's field-named error and keeps the drawing", async (ctx) => {
  const { page } = ctx;
  const before = await scene(page);
  const bad = JSON.parse(JSON.stringify(before));
  bad.strokes[0].points[1].r[0] = -3;
  await page.getByLabel("Scene file", { exact: true }).setInputFiles({ name: "bad.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(bad)) });
  await page.waitForFunction(() => document.getElementById("status").textContent.includes("bad.json"));
  const message = await status(page);
  assert.match(message, /bad\.json was not opened/);
  assert.match(message, /^bad\.json: strokes\[0\]\.points\[1\]\.r\[0\]: radius must be/m);
  assert.deepEqual(await scene(page), before);
  await shot(ctx, "07-invalid-file");
});

test("export SVG and PNG", async (ctx) => {
  const { page } = ctx;
  const [svg] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Export SVG").click()]);
  const svgText = await readFile(await svg.path(), "utf8");
  assert.match(svgText, /<svg[\s>]/);
  assert.match(svg.suggestedFilename(), /\.svg$/);
  const [png] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Export PNG").click()]);
  const bytes = await readFile(await png.path());
  assert.deepEqual([...bytes.subarray(0, 8)], [137, 80, 78, 71, 13, 10, 26, 10], "a PNG signature");
  assert.match(png.suggestedFilename(), /-outline\.png$/, "the construction view exports the core's outline picture");
  assert.ok(bytes.length > 1000);
});

test("flat and diffused views; the diffused view updates while editing", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Flat colours view").check();
  await waitFrames(page);
  await shot(ctx, "08-flat");
  await page.getByLabel("Diffused view").check();
  await page.waitForFunction(() => window.xbsc.stage.diffusionSettled, null, { timeout: 20_000 });
  await shot(ctx, "09-diffused");
  // Move a point: the picture follows within about a tenth of a second (progressive is fine).
  const [x, y] = POINTS[3];
  const from = await screenOf(page, x, y);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x - 40, from.y + 30, { steps: 5 });
  await page.mouse.up();
  const t0 = Date.now();
  await page.waitForFunction(() => window.xbsc.stage.diffusionCurrent, null, { timeout: 20_000, polling: "raf" });
  const first = Date.now() - t0;
  await page.waitForFunction(() => window.xbsc.stage.diffusionSettled, null, { timeout: 20_000, polling: "raf" });
  console.log(`       diffused view after the drag: first picture of the new scene ${first} ms, converged ${Date.now() - t0} ms`);
  await shot(ctx, "10-diffused-after-edit");
  assert.deepEqual(ctx.errors, []);
  await page.getByLabel("Construction view").check();
});

test("drags in the flat view: after two drags and an undo the picture is the core's full render, pixel for pixel", async (ctx) => {
  const { page } = ctx;
  // Whole flat pictures come from the worker: the page's core renders none of them.
  await page.evaluate(() => {
    const { core } = window.xbsc;
    window.__wholeRenders = 0;
    window.__render = core.render;
    core.render = (...args) => (window.__wholeRenders++, window.__render.apply(core, args));
  });
  await page.getByLabel("Construction view").check();
  await page.evaluate(() => window.xbsc.editor.select([]));
  await waitFrames(page, 2);
  await page.getByLabel("Flat colours view").check();
  await page.waitForFunction(() => window.xbsc.stage.flatShown?.scene === window.xbsc.editor.visibleScene && window.xbsc.stage.flatShown.scale === 1, null, { timeout: 20_000 });
  await waitFrames(page, 2);
  await page.evaluate(() => window.xbsc.editor.select([window.xbsc.editor.scene.strokes[0].id]));
  await waitFrames(page, 2);
  const before = (await scene(page)).strokes[0].points[1];
  for (const [dx, dy] of [[25, -18], [-40, 30]]) {
    const at = (await scene(page)).strokes[0].points[1];
    const from = await screenOf(page, at.x, at.y);
    await page.mouse.move(from.x, from.y);
    await page.mouse.down();
    for (let i = 1; i <= 6; i++) {
      await page.mouse.move(from.x + (dx * i) / 6, from.y + (dy * i) / 6);
      await waitFrames(page, 1);
    }
    await page.mouse.up();
    await waitFrames(page, 2);
    const to = (await scene(page)).strokes[0].points[1];
    assert.ok(Math.hypot(to.x - at.x, to.y - at.y) > 5, `the drag moved the point: ${JSON.stringify(at)} -> ${JSON.stringify(to)}`);
    // Its frames after the first went through the core's flat edit session.
    assert.ok(await page.evaluate(() => window.xbsc.stage.flatEdit !== null), "a flat edit session was made");
  }
  await page.keyboard.press("Control+z");
  await page.waitForFunction(() => window.xbsc.stage.flatShown?.scene === window.xbsc.editor.visibleScene && window.xbsc.stage.flatShown.scale === 1, null, { timeout: 20_000 });
  assert.equal(await page.evaluate(() => window.__wholeRenders), 0, "whole flat renders on the page's thread");
  await page.evaluate(() => (window.xbsc.core.render = window.__render));
  const compare = () =>
    page.evaluate(() => {
      const { stage, core, editor } = window.xbsc;
      const canvas = stage.flatPicture;
      const shown = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
      const full = core.render(editor.visibleScene, "flat", 1);
      let differ = 0;
      for (let i = 0; i < shown.length; i++) if (shown[i] !== full.pixels[i]) differ++;
      return { differ, size: [canvas.width, canvas.height, full.width, full.height], current: stage.flatShown?.scene === editor.visibleScene && stage.flatShown.scale === 1 };
    });
  await page.waitForFunction(() => window.xbsc.stage.flatShown?.scene === window.xbsc.editor.visibleScene && window.xbsc.stage.flatShown.scale === 1, null, { timeout: 20_000 });
  await waitFrames(page, 2);
  await shot(ctx, "08b-flat-after-drags-and-undo");
  const after = await compare();
  assert.ok(after.current, "the flat picture shown is of the current scene at full resolution");
  assert.deepEqual(after.size.slice(0, 2), after.size.slice(2), "the picture has the canvas size");
  assert.equal(after.differ, 0, "channels that differ from the core's full render");
  assert.deepEqual(ctx.errors, []);
  // The first drag undone too: the later scenarios find the drawing as it was.
  await page.keyboard.press("Control+z");
  const restored = (await scene(page)).strokes[0].points[1];
  assert.ok(Math.hypot(restored.x - before.x, restored.y - before.y) < 1e-9, "two undos restore the point");
  await page.evaluate(() => window.xbsc.editor.select([]));
  await page.getByLabel("Construction view").check();
});

test("squash a stroke: its area is kept", async (ctx) => {
  const { page } = ctx;
  await page.evaluate(() => window.xbsc.editor.select(["s1"]));
  const areaOf = () => page.evaluate(() => window.xbsc.stage.geometry.get(window.xbsc.editor.scene, window.xbsc.editor.scene.strokes[0]).meshArea);
  const before = await areaOf();
  const width = () => page.evaluate(() => {
    const xs = window.xbsc.editor.scene.strokes[0].points.map((p) => p.x);
    return Math.max(...xs) - Math.min(...xs);
  });
  const w0 = await width();
  await page.getByLabel("Deformation axis").selectOption("0");
  await page.getByLabel("Deformation method").selectOption("exact");
  await page.getByLabel("Squash or stretch factor").fill("0.7");
  const after = await areaOf();
  const w1 = await width();
  assert.ok(Math.abs(w1 / w0 - 0.7) < 0.02, `squashed to 0.7 of its width (${(w1 / w0).toFixed(3)})`);
  assert.ok(Math.abs(after - before) / before < 0.01, `area kept: ${before.toFixed(1)} -> ${after.toFixed(1)}`);
  // The panel shows the painted area the core kept: equal to its solver's tolerance.
  const shown = [await page.getByLabel("Area before").textContent(), await page.getByLabel("Area after").textContent()].map(Number);
  assert.ok(shown[0] > 0 && Math.abs(shown[1] - shown[0]) <= 0.1, `panel shows ${shown}`);
  assert.ok(Math.abs(shown[0] - before) / before < 0.02, `painted ${shown[0]} vs mesh ${before.toFixed(1)} area`);
  await waitFrames(page);
  await shot(ctx, "11-squashed");
  await page.keyboard.press("Control+z");
  assert.ok(Math.abs((await width()) - w0) < 1e-9, "one undo restores the shape");

  await page.getByLabel("Deformation method").selectOption("annealing");
  await page.getByLabel("Annealing iterations").fill("300");
  await page.getByLabel("Squash or stretch factor").fill("1.3");
  const annealed = await areaOf();
  assert.ok(Math.abs(annealed - before) / before < 0.05, `annealing keeps the area: ${before.toFixed(1)} -> ${annealed.toFixed(1)}`);
  await page.keyboard.press("Control+z");
});

test("double-click a point reopens its window; OK applies, as one undo step", async (ctx) => {
  const { page } = ctx;
  const [x, y] = POINTS[0];
  const at = await screenOf(page, x, y);
  await page.mouse.dblclick(at.x, at.y);
  await page.getByRole("dialog", { name: "Control point" }).waitFor({ state: "visible" });
  assert.equal(await page.getByLabel("Side 1 radius").inputValue(), String(POINTS[0][2]));
  await page.getByLabel("Side 2 radius").fill("44");
  // The stroke follows while the window is open.
  assert.equal((await scene(page)).strokes[0].points[0].r[1], 44);
  await page.getByRole("button", { name: "OK", exact: true }).click();
  assert.equal((await scene(page)).strokes[0].points[0].r[1], 44);
  await page.keyboard.press("Control+z");
  assert.equal((await scene(page)).strokes[0].points[0].r[1], POINTS[0][3]);
});

test("lock mode: a locked radius and a fixed point stay through a squash", async (ctx) => {
  const { page } = ctx;
  await page.evaluate(() => window.xbsc.editor.select(["s1"]));
  await page.getByLabel("Lock mode").check();
  const before = (await scene(page)).strokes[0].points;
  const fixed = await screenOf(page, before[0].x, before[0].y);
  await page.mouse.click(fixed.x, fixed.y);
  const p2 = before[2];
  const ring = await screenOf(page, p2.x, p2.y - p2.r[1]); // side 2's circle, at its top
  await page.mouse.click(ring.x, ring.y);
  assert.deepEqual(await page.evaluate(() => [[...window.xbsc.editor.fixedPoints], [...window.xbsc.editor.lockedRadii]]), [[{ stroke: "s1", index: 0 }], [{ stroke: "s1", index: 2, side: 1 }]]);
  await waitFrames(page);
  await shot(ctx, "13-lock-mode");
  await page.getByLabel("Deformation method").selectOption("exact");
  await page.getByLabel("Squash or stretch factor").fill("0.8");
  const after = (await scene(page)).strokes[0].points;
  assert.deepEqual([after[0].x, after[0].y], [before[0].x, before[0].y], "the fixed point stays");
  assert.equal(after[2].r[1], before[2].r[1], "the locked radius stays");
  assert.notEqual(after[1].r[0], before[1].r[0], "a free radius changes");
  await page.keyboard.press("Control+z");
  await page.getByLabel("Lock mode").uncheck();
  await page.evaluate(() => {
    for (const k of [...window.xbsc.editor.fixedPoints]) window.xbsc.editor.toggleFixedPoint(k);
    for (const k of [...window.xbsc.editor.lockedRadii]) window.xbsc.editor.toggleLockedRadius(k);
  });
});

test("a stroke drawn inside another is its marking and follows it when it deforms", async (ctx) => {
  const { page } = ctx;
  // Four points along the parent's skeleton, at a quarter of the way between its samples.
  const inside = await page.evaluate(() => {
    const { editor, stage } = window.xbsc;
    const g = stage.geometry.get(editor.scene, editor.scene.strokes[0]);
    const n = g.skeleton.length / 2;
    return [0.3, 0.45, 0.6, 0.72].map((f) => {
      const i = Math.round(f * (n - 1));
      return [g.skeleton[2 * i], g.skeleton[2 * i + 1] + 4];
    });
  });
  await page.evaluate(() => window.xbsc.editor.select([]));
  for (const [x, y] of inside) {
    const at = await screenOf(page, x, y);
    await page.mouse.click(at.x, at.y);
    await page.getByLabel("Side 1 radius").fill("3");
    await page.getByLabel("Side 2 radius").fill("3");
    await page.getByRole("button", { name: "OK", exact: true }).click();
  }
  const mid = await screenOf(page, 350, 370);
  await page.mouse.click(mid.x, mid.y, { button: "right" });
  let s = await scene(page);
  assert.equal(s.strokes.length, 2);
  assert.equal(s.strokes[1].parent, "s1");
  assert.match(await status(page), /a marking of s1/);
  await page.evaluate(() => window.xbsc.editor.select(["s1"]));
  await page.getByLabel("Deformation axis").selectOption("90");
  await page.getByLabel("Squash or stretch factor").fill("0.6");
  s = await scene(page);
  const moved = s.strokes[1].points.some((p, i) => Math.hypot(p.x - inside[i][0], p.y - inside[i][1]) > 1);
  assert.ok(moved, "the marking moved with its parent");
  const stillInside = await page.evaluate((s) => {
    const parentOnly = { ...s, strokes: [s.strokes[0]] };
    return s.strokes[1].points.every((p) => window.xbsc.core.strokeAt(parentOnly, p.x, p.y) === "s1");
  }, s);
  assert.ok(stillInside, "every marking point is still inside its parent");
  await waitFrames(page);
  await shot(ctx, "14-marking-follows-squash");
  await page.keyboard.press("Control+z");
});

test("zoom with the wheel, pan with Space+drag, zoom to fit with Shift+1", async (ctx) => {
  const { page } = ctx;
  const camera = () => page.evaluate(() => window.xbsc.editor.camera);
  const fitted = await camera();
  const box = await page.locator("#stage").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.wheel(0, -400);
  await page.waitForFunction((z) => window.xbsc.editor.camera.zoom > z * 1.3, fitted.zoom);
  const zoomed = await camera();
  await page.locator("#stage").focus();
  await page.keyboard.down("Space");
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2 + 50, { steps: 4 });
  await page.mouse.up();
  await page.keyboard.up("Space");
  const panned = await camera();
  assert.ok(Math.abs(panned.x - zoomed.x - 80) < 1 && Math.abs(panned.y - zoomed.y - 50) < 1, "panned by the drag");
  assert.equal((await scene(page)).strokes.length, 2, "panning placed no point");
  await page.keyboard.press("Shift+Digit1");
  const back = await camera();
  assert.ok(Math.abs(back.zoom - fitted.zoom) < 1e-9 && Math.abs(back.x - fitted.x) < 1e-6);
});

test("drop an image on the canvas to trace over it", async (ctx) => {
  const { page } = ctx;
  const png = await makePng(page);
  const dataTransfer = await page.evaluateHandle((b64) => {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], "dropped.png", { type: "image/png" }));
    return dt;
  }, png.toString("base64"));
  await page.dispatchEvent("#stage-wrap", "dragover", { dataTransfer });
  await page.dispatchEvent("#stage-wrap", "drop", { dataTransfer });
  await page.waitForFunction(() => window.xbsc.stage.background?.name === "dropped.png");
});

test("select with a click, Delete removes the stroke, undo brings it back; help lists shortcuts", async (ctx) => {
  const { page } = ctx;
  await page.evaluate(() => window.xbsc.editor.select([]));
  const p = (await scene(page)).strokes[0].points[3];
  const at = await screenOf(page, p.x, p.y);
  await page.mouse.click(at.x, at.y);
  assert.deepEqual(await page.evaluate(() => [...window.xbsc.editor.selection]), ["s1"]);
  await page.keyboard.press("Delete");
  let s = await scene(page);
  assert.deepEqual(s.strokes.map((x) => x.id), ["s2"]);
  assert.equal(s.strokes[0].parent, undefined, "the marking lost its deleted parent");
  await page.keyboard.press("Control+z");
  s = await scene(page);
  assert.deepEqual(s.strokes.map((x) => x.id), ["s1", "s2"]);
  await page.getByRole("button", { name: "Help", exact: true }).click();
  const help = page.getByRole("dialog", { name: "Help" });
  await help.waitFor({ state: "visible" });
  assert.match(await help.textContent(), /Ctrl\/Cmd\+Shift\+Z/);
  await shot(ctx, "15-help");
  await page.getByLabel("Close help").click();
  await help.waitFor({ state: "hidden" });
});

test("draw with the Pen tool: pen events with pressure and tilt make a stroke; undo, redo, reload", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("New drawing").click();
  await page.getByLabel("Canvas OK").click();
  assert.equal((await scene(page)).strokes.length, 0);
  await page.getByRole("button", { name: "Pen", exact: true }).click();
  assert.equal(await page.evaluate(() => window.xbsc.editor.tool), "pen");
  assert.equal(await page.getByRole("button", { name: "Pen", exact: true }).getAttribute("aria-pressed"), "true");
  // page.mouse cannot send pressure: pointer events of a pen, moves carrying coalesced samples.
  const origin = await screenOf(page, 0, 0);
  const drawn = await page.evaluate((origin) => {
    const canvas = document.getElementById("stage");
    const zoom = window.xbsc.editor.camera.zoom;
    const n = 120;
    const at = (i) => {
      const f = i / (n - 1);
      const x = 120 + 460 * f;
      const y = 200 + 70 * Math.sin(2 * Math.PI * f);
      return {
        clientX: origin.x + x * zoom,
        clientY: origin.y + y * zoom,
        pressure: 0.15 + 0.85 * Math.sin(Math.PI * f),
        tiltX: 0,
        tiltY: -35,
      };
    };
    const event = (type, i, extra = {}) =>
      new PointerEvent(type, { pointerId: 9, pointerType: "pen", isPrimary: true, bubbles: true, cancelable: true, button: type === "pointermove" ? -1 : 0, buttons: type === "pointerup" ? 0 : 1, ...at(i), ...extra });
    canvas.dispatchEvent(event("pointerdown", 0));
    for (let i = 3; i < n; i += 3) {
      const coalescedEvents = [i - 2, i - 1, i].map((k) => event("pointermove", k));
      canvas.dispatchEvent(event("pointermove", i, { coalescedEvents }));
    }
    canvas.dispatchEvent(event("pointerup", n - 1, { pressure: 0 }));
    return window.xbsc.editor.scene;
  }, origin);
  assert.equal(drawn.strokes.length, 1, "one stroke drawn");
  const stroke = drawn.strokes[0];
  assert.equal(stroke.degree, 3);
  assert.ok(stroke.points.length >= 4 && stroke.points.length < 40, `${stroke.points.length} control points`);
  const middle = stroke.points[Math.floor(stroke.points.length / 2)];
  assert.ok(middle.r[0] > middle.r[1], "the pen leaning up widens side 1 (the upper side)");
  assert.deepEqual(await page.evaluate(() => [...window.xbsc.editor.selection]), [stroke.id]);
  assert.match(await status(page), /drawn/);
  await waitFrames(page);
  await shot(ctx, "19-pen-stroke");
  await page.getByLabel("Flat colours view").check();
  await waitFrames(page);
  await shot(ctx, "20-pen-stroke-flat");
  await page.getByLabel("Construction view").check();

  await page.keyboard.press("Control+z");
  assert.equal((await scene(page)).strokes.length, 0, "one undo removes the whole stroke");
  await page.keyboard.press("Control+Shift+z");
  assert.equal((await scene(page)).strokes.length, 1, "redo brings it back");

  const canonical = (s) => page.evaluate((s) => window.xbsc.core.normalizeScene(JSON.stringify(s)), s);
  const before = await scene(page);
  await page.reload();
  await page.waitForSelector("body[data-ready=true]");
  assert.deepEqual(await canonical(await scene(page)), await canonical(before), "the pen stroke survives a reload");
  await page.keyboard.press("n");
  assert.equal(await page.evaluate(() => window.xbsc.editor.tool), "points");
  assert.deepEqual(ctx.errors, []);
});

test("measure frame times while dragging a control point of the eye example, and in the diffused view of the eye and the apple", async (ctx) => {
  const { page } = ctx;
  const names = await page.getByLabel("Example gallery").locator("option").allTextContents();
  const pick = names.find((n) => /eye/i.test(n)) ?? names.find((n) => /apple/i.test(n)) ?? names[1];
  assert.ok(pick && pick !== "—", "the gallery has examples");
  await page.getByLabel("Example gallery").selectOption(pick);
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.length > 0);
  await waitFrames(page);
  await shot(ctx, `12-example-${pick}`);
  // The picture for the README: the eye, one stroke selected, its panel open.
  await page.getByLabel("Remove background image").click();
  await page.evaluate(() => window.xbsc.editor.select([window.xbsc.editor.scene.strokes[0].id]));
  await waitFrames(page);
  await shot(ctx, "editor");
  const p = await page.evaluate(() => {
    const s = window.xbsc.editor.scene.strokes[0];
    return s.points[Math.floor(s.points.length / 2)];
  });
  const from = await screenOf(page, p.x, p.y);
  await page.evaluate(() => (window.xbsc.stage.frameTimes.length = 0));
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let i = 1; i <= 60; i++) {
    await page.mouse.move(from.x + 40 * Math.sin(i / 6), from.y + 25 * Math.cos(i / 5) - 25);
    await waitFrames(page, 1);
  }
  await page.mouse.up();
  const times = (await page.evaluate(() => [...window.xbsc.stage.frameTimes])).sort((a, b) => a - b);
  const q = (f) => times[Math.min(times.length - 1, Math.floor(f * times.length))].toFixed(1);
  console.log(`       frame times dragging a point of ${pick} (construction view, ${times.length} frames): median ${q(0.5)} ms, p95 ${q(0.95)} ms, max ${q(1)} ms`);
  assert.ok(times.length > 10);
  await page.keyboard.press("Control+z");

  await diffusedDrag(ctx, pick, from);

  // The same in the diffused view of the apple.
  const apple = names.find((n) => /apple/i.test(n));
  assert.ok(apple, "the gallery has the apple");
  await page.getByLabel("Example gallery").selectOption(apple);
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => /apple|body/i.test(s.id)));
  await waitFrames(page);
  const mid = await page.evaluate(() => {
    const s = window.xbsc.editor.scene.strokes[0];
    window.xbsc.editor.select([s.id]);
    return s.points[Math.floor(s.points.length / 2)];
  });
  await diffusedDrag(ctx, apple, await screenOf(page, mid.x, mid.y));
});

/** Watch the page's long tasks (PerformanceObserver "longtask": 50 ms or more) from now on. */
async function watchLongTasks(page) {
  await page.evaluate(() => {
    window.__longTaskObserver?.disconnect();
    window.__longTasks = [];
    window.__longTaskObserver = new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push(e.duration);
    });
    window.__longTaskObserver.observe({ type: "longtask" });
  });
}

/** The long tasks seen since `watchLongTasks`, as a phrase. */
async function longTasks(page) {
  const tasks = await page.evaluate(() => {
    window.__longTaskObserver.disconnect();
    return window.__longTasks;
  });
  return tasks.length ? `${Math.max(...tasks).toFixed(0)} ms (${tasks.length} tasks of 50 ms or more)` : "under 50 ms (no long task)";
}

/**
 * Switch to the diffused view (timing its first and its full-resolution picture), then drag the
 * point at `from` 30 steps: the frame times, the edit-to-picture latencies, the time from the
 * pointer's release to the converged full-resolution picture, and the longest main-thread task.
 */
async function diffusedDrag(ctx, name, from) {
  const { page } = ctx;
  await page.evaluate(() => (window.xbsc.stage.pictureLog.length = 0));
  const clicked = await page.evaluate(() => performance.now());
  await page.getByLabel("Diffused view").check();
  await page.waitForFunction(() => window.xbsc.stage.diffusionSettled, null, { timeout: 30_000, polling: "raf" });
  const switched = await page.evaluate((clicked) => {
    const log = window.xbsc.stage.pictureLog.filter((p) => p.mode === "diffused");
    const full = log.find((p) => p.scale === 1);
    const converged = log.at(-1);
    return { first: log[0].at - clicked, scale: log[0].scale, solveMs: log[0].solveMs, full: full.at - clicked, converged: converged.at - clicked };
  }, clicked);
  const worker = switched.solveMs === undefined ? "" : ` (the worker's solve ${switched.solveMs.toFixed(0)} ms)`;
  console.log(
    `       switch to the diffused view of ${name}: first picture ${switched.first.toFixed(0)} ms${worker} (scale ${switched.scale.toFixed(2)}), full resolution ${switched.full.toFixed(0)} ms, converged ${switched.converged.toFixed(0)} ms`,
  );
  await page.evaluate(() => {
    window.xbsc.stage.frameTimes.length = 0;
    window.xbsc.stage.diffusionLatencies.length = 0;
    window.xbsc.stage.pictureLog.length = 0;
    window.__released = 0;
    addEventListener("pointerup", () => (window.__released = performance.now()), { once: true, capture: true });
  });
  await watchLongTasks(page);
  const before = await scene(page);
  const started = Date.now();
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let i = 1; i <= 30; i++) {
    await page.mouse.move(from.x + 40 * Math.sin(i / 6), from.y + 25 * Math.cos(i / 5) - 25);
    await waitFrames(page, 1);
  }
  await page.mouse.up();
  const released = Date.now();
  const dragMs = released - started;
  await page.waitForFunction(() => window.xbsc.stage.diffusionSettled, null, { timeout: 30_000, polling: "raf" });
  const settledMs = Date.now() - released;
  const after = await scene(page);
  const moved = after.strokes.flatMap((s, i) => s.points.map((p, k) => Math.hypot(p.x - before.strokes[i].points[k].x, p.y - before.strokes[i].points[k].y)));
  console.log(`       the drag moved a control point by ${Math.max(...moved).toFixed(1)} px`);
  assert.ok(Math.max(...moved) > 5, "the drag moved a control point");
  const diffused = (await page.evaluate(() => [...window.xbsc.stage.frameTimes])).sort((a, b) => a - b);
  const d = (f) => diffused[Math.min(diffused.length - 1, Math.floor(f * diffused.length))].toFixed(1);
  console.log(`       frame times dragging a point of ${name} in the diffused view (${diffused.length} frames in ${dragMs} ms): median ${d(0.5)} ms, p95 ${d(0.95)} ms, max ${d(1)} ms`);
  const lat = (await page.evaluate(() => [...window.xbsc.stage.diffusionLatencies])).sort((a, b) => a - b);
  const l = (f) => lat[Math.min(lat.length - 1, Math.floor(f * lat.length))].toFixed(1);
  console.log(`       edit to its first diffused picture (${lat.length} edits, preview scale while dragging): median ${l(0.5)} ms, p95 ${l(0.95)} ms, max ${l(1)} ms`);
  // In the page: from the pointer's release to the first full-resolution picture on screen, and
  // to the converged one (the last), with the worker's time on each.
  const shown = await page.evaluate(() => {
    const full = window.xbsc.stage.pictureLog.filter((p) => p.mode === "diffused" && p.scale === 1 && p.at >= window.__released);
    const of = (p) => ({ at: p.at - window.__released, solveMs: p.solveMs ?? NaN });
    return { first: of(full[0]), last: of(full.at(-1)) };
  });
  const solving = (p) => (Number.isNaN(p.solveMs) ? "" : ` (the worker's solve ${p.solveMs.toFixed(0)} ms)`);
  console.log(
    `       release to the full-resolution diffused picture: first ${shown.first.at.toFixed(0)} ms${solving(shown.first)}, converged ${shown.last.at.toFixed(0)} ms${solving(shown.last)} in the page (${settledMs} ms seen by the test)`,
  );
  console.log(`       longest main-thread task during the diffused drag: ${await longTasks(page)}`);
  await shot(ctx, `16-diffused-${name}-after-drag`);
  await page.getByLabel("Construction view").check();
  await page.keyboard.press("Control+z");
}

const pressed = (page, name) => page.getByRole("button", { name, exact: true }).getAttribute("aria-pressed");
const selection = (page) => page.evaluate(() => [...window.xbsc.editor.selection].sort());

test("the tool buttons show the active tool; V and N pick Select and Points", async (ctx) => {
  const { page } = ctx;
  await page.locator("#stage").focus();
  await page.keyboard.press("v");
  assert.equal(await pressed(page, "Select"), "true");
  assert.equal(await pressed(page, "Points"), "false");
  await page.keyboard.press("n");
  assert.equal(await pressed(page, "Points"), "true");
  await page.getByRole("button", { name: "Select", exact: true }).click();
  assert.equal(await pressed(page, "Select"), "true");
});

/** A canvas point inside the body of stroke `id`, off its markings and its handles. */
const bodyOf = (page, id) =>
  page.evaluate((id) => {
    const { editor, core } = window.xbsc;
    const s = editor.scene;
    const v = s.strokes.find((x) => x.id === id);
    for (const p of v.points)
      for (const f of [0.55, -0.55, 0.75, -0.75]) {
        const q = { x: p.x + f * Math.min(p.r[0], p.r[1]), y: p.y };
        if (core.strokeAt(s, q.x, q.y) === id) return q;
      }
    return null;
  }, id);

test("Select: drag the vase's body to move it; its markings move with it, in the saved file too", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Example gallery").selectOption("vase");
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "vase"));
  await page.getByRole("button", { name: "Select", exact: true }).click();
  const before = await scene(page);
  const body = await bodyOf(page, "vase");
  assert.ok(body, "a point inside the vase's body");
  const at = await screenOf(page, body.x, body.y);
  await page.mouse.click(at.x, at.y);
  assert.deepEqual(await selection(page), ["vase"]);
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  for (let i = 1; i <= 6; i++) await page.mouse.move(at.x + 10 * i, at.y + 5 * i);
  await page.mouse.up();
  const zoom = await page.evaluate(() => window.xbsc.editor.camera.zoom);
  const check = (s) => {
    for (const stroke of s.strokes) {
      const old = before.strokes.find((o) => o.id === stroke.id);
      stroke.points.forEach((p, i) => {
        assert.ok(Math.abs(p.x - old.points[i].x - 60 / zoom) < 1e-6, `${stroke.id}[${i}].x`);
        assert.ok(Math.abs(p.y - old.points[i].y - 30 / zoom) < 1e-6, `${stroke.id}[${i}].y`);
      });
    }
  };
  check(await scene(page));
  await waitFrames(page);
  await shot(ctx, "20-vase-moved-with-its-markings");
  const [download] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Save scene file").click()]);
  const saved = JSON.parse(await readFile(await download.path(), "utf8"));
  assert.equal(saved.strokes.length, before.strokes.length);
  check(saved);
  assert.ok(saved.strokes.filter((s) => s.parent === "vase").length >= 3, "the markings keep their parent");
  await page.keyboard.press("Control+z");
  assert.deepEqual((await scene(page)).strokes[0].points, before.strokes[0].points, "one undo step");
});

test("Ctrl+A selects every stroke, not the page's text; Escape clears; a rubber band selects", async (ctx) => {
  const { page } = ctx;
  const n = (await scene(page)).strokes.length;
  await page.locator("#stage").focus();
  await page.keyboard.press("Control+a");
  assert.equal((await selection(page)).length, n);
  assert.equal(await page.evaluate(() => window.getSelection()?.toString() ?? ""), "");
  await page.keyboard.press("Escape");
  assert.deepEqual(await selection(page), []);
  const a = await screenOf(page, 2, 2);
  const canvas = await page.evaluate(() => window.xbsc.editor.scene.canvas);
  const b = await screenOf(page, canvas.width - 2, canvas.height - 2);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move((a.x + b.x) / 2, (a.y + b.y) / 2);
  await page.mouse.move(b.x, b.y);
  await waitFrames(page);
  await shot(ctx, "21-rubber-band");
  await page.mouse.up();
  assert.equal((await selection(page)).length, n);
  await waitFrames(page);
  await shot(ctx, "22-all-selected-with-transform-handles");
  await page.keyboard.press("Escape");
});

test("arrows nudge, Ctrl+D duplicates, Ctrl+C / Ctrl+V copy and paste with fresh ids, Ctrl+] raises", async (ctx) => {
  const { page } = ctx;
  const body = await bodyOf(page, "vase");
  const at = await screenOf(page, body.x, body.y);
  await page.mouse.click(at.x, at.y);
  const x0 = (await scene(page)).strokes[0].points[0].x;
  const y0 = (await scene(page)).strokes[0].points[0].y;
  await page.keyboard.press("ArrowRight");
  await page.keyboard.press("Shift+ArrowDown");
  let p = (await scene(page)).strokes[0].points[0];
  assert.ok(Math.abs(p.x - x0 - 1) < 1e-9 && Math.abs(p.y - y0 - 10) < 1e-9, "1 px right, 10 px down");
  await page.keyboard.press("Control+z");
  await page.keyboard.press("Control+z");
  const n = (await scene(page)).strokes.length;
  await page.keyboard.press("Control+d");
  let s = await scene(page);
  assert.equal(s.strokes.length, 2 * n, "the vase and its markings duplicated");
  const copy = s.strokes.slice(n);
  assert.ok(copy.every((c) => !s.strokes.slice(0, n).some((o) => o.id === c.id)), "fresh ids");
  assert.ok(copy.slice(1).every((c) => c.parent === copy[0].id), "the copies' markings are in the copy");
  await page.keyboard.press("Control+z");
  await page.mouse.click(at.x, at.y);
  await page.keyboard.press("Control+c");
  await page.keyboard.press("Control+v");
  s = await scene(page);
  assert.equal(s.strokes.length, 2 * n, "pasted through the clipboard");
  assert.match(await status(page), /strokes added/);
  await page.keyboard.press("Control+z");
  // Order: a marking to the back and up again.
  await page.evaluate(() => window.xbsc.editor.select(["wave"]));
  await page.keyboard.press("Control+Shift+BracketLeft");
  assert.equal((await scene(page)).strokes[0].id, "wave");
  await page.keyboard.press("Control+BracketRight");
  assert.equal((await scene(page)).strokes[1].id, "wave");
  await page.keyboard.press("Control+z");
  await page.keyboard.press("Control+z");
});

test("Alt-click on the skeleton inserts a control point; Delete removes it again", async (ctx) => {
  const { page } = ctx;
  await page.evaluate(() => window.xbsc.editor.select(["vase"]));
  const v = (await scene(page)).strokes[0];
  const mid = { x: (v.points[4].x + v.points[5].x) / 2, y: (v.points[4].y + v.points[5].y) / 2 };
  const at = await screenOf(page, mid.x, mid.y);
  await page.keyboard.down("Alt");
  await page.mouse.click(at.x, at.y);
  await page.keyboard.up("Alt");
  assert.equal((await scene(page)).strokes[0].points.length, v.points.length + 1, await status(page));
  await waitFrames(page);
  await shot(ctx, "23-point-inserted");
  await page.keyboard.press("Delete");
  assert.equal((await scene(page)).strokes[0].points.length, v.points.length);
  assert.match(await status(page), /Deleted 1 control point/);
});

test("squash & stretch from the rest shape: 0.6, 1.67, back to 1.00 is the rest exactly; classic along x", async (ctx) => {
  const { page } = ctx;
  await page.evaluate(() => window.xbsc.editor.select(["vase"]));
  const rest = await scene(page);
  await page.getByLabel("Deformation axis").selectOption("0");
  await page.getByLabel("Deformation method").selectOption("exact");
  await page.getByLabel("Squash mode").selectOption("classic");
  const slider = page.getByLabel("Squash or stretch factor");
  await slider.fill("0.6");
  const squashed = await scene(page);
  const height = (s) => {
    const ys = s.strokes[0].points.map((p) => p.y);
    return Math.max(...ys) - Math.min(...ys);
  };
  assert.ok(height(squashed) > 1.5 * height(rest), "the vase squashed along x grows taller");
  await waitFrames(page);
  await shot(ctx, "24-vase-classic-squash-x-0.6");
  await slider.fill("1.67");
  await slider.fill("1");
  assert.deepEqual(await scene(page), rest, "back to the rest shape, markings included");
  assert.equal(await page.locator("#deform-factor-value").textContent(), "1.00");
  await page.getByLabel("Squash mode").selectOption("skeleton");
  await slider.fill("0.6");
  assert.ok(Math.abs(height(await scene(page)) - height(rest)) < 1e-9, "the skeleton-only squash along x leaves the vase's height");
  await page.getByLabel("Reset squash").click();
  assert.deepEqual(await scene(page), rest);
  await page.getByLabel("Squash mode").selectOption("classic");
  await page.getByLabel("Deformation axis").selectOption("90");
});

test("Canvas…: size, background and diffusion mode, checked by the core; New asks for the canvas and resets the point values", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Canvas settings").click();
  const dialog = page.getByRole("dialog", { name: "Canvas" });
  await dialog.waitFor({ state: "visible" });
  await page.getByLabel("Canvas width").fill("99999");
  await page.getByLabel("Canvas OK").click();
  assert.match(await page.locator("#canvas-error").textContent(), /canvas\.width/);
  assert.ok(await dialog.isVisible(), "a refused size keeps the dialog open");
  await page.getByLabel("Canvas width").fill("800");
  await page.getByLabel("Canvas height").fill("500");
  await page.getByLabel("Background colour").fill("#203040");
  await page.getByLabel("Diffusion mode").selectOption("canvas");
  await shot(ctx, "25-canvas-dialog");
  await page.getByLabel("Canvas OK").click();
  assert.deepEqual((await scene(page)).canvas, { width: 800, height: 500, background: "#203040", diffusion: "canvas" });
  await page.keyboard.press("Control+z");
  // New: the dialog starts from the last canvas; the point window from the defaults again.
  await page.evaluate(() => (window.xbsc.editor.lastAttributes = { r: [250, 250], color: ["#000000", "#000000"], outer: [null, null] }));
  await page.getByLabel("New drawing").click();
  assert.equal(await page.getByLabel("Canvas width").inputValue(), String((await scene(page)).canvas.width));
  await page.getByLabel("Canvas height").fill("400");
  await page.getByLabel("Canvas OK").click();
  const s = await scene(page);
  assert.equal(s.strokes.length, 0);
  assert.equal(s.canvas.height, 400);
  assert.deepEqual(await page.evaluate(() => window.xbsc.editor.lastAttributes.r), [20, 20]);
  await page.keyboard.press("Control+z");
});

test("Open accepts the SVG that Export wrote, through the core's SVG reader", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Example gallery").selectOption("vase");
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "vase"));
  const before = await scene(page);
  const [svg] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Export SVG").click()]);
  const text = await readFile(await svg.path(), "utf8");
  await page.getByLabel("Example gallery").selectOption("eye");
  await page.getByLabel("Scene file", { exact: true }).setInputFiles({ name: "vase.svg", mimeType: "image/svg+xml", buffer: Buffer.from(text) });
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "vase"));
  assert.deepEqual(await scene(page), before);
  assert.match(await status(page), /Opened vase\.svg/);
});

test("the point window's alpha gives #rrggbbaa; the recent colours row offers confirmed colours", async (ctx) => {
  const { page } = ctx;
  await page.getByRole("button", { name: "Points", exact: true }).click();
  const at = await screenOf(page, 40, 40);
  await page.mouse.click(at.x, at.y);
  const win = page.getByRole("dialog", { name: "Control point" });
  await win.waitFor({ state: "visible" });
  await page.getByLabel("Side 1 alpha").fill("0.5");
  await page.getByLabel("Side 1 radius").fill("");
  await win.getByRole("button", { name: "OK", exact: true }).click();
  assert.match(await status(page), /Side 1 radius is empty/);
  assert.ok(await win.isVisible(), "an empty radius keeps the window open");
  await page.getByLabel("Side 1 radius").fill("12");
  await shot(ctx, "26-point-window-alpha-recent");
  await win.getByRole("button", { name: "OK", exact: true }).click();
  const pending = await page.evaluate(() => window.xbsc.editor.pending.at(-1));
  assert.match(pending.color[0], /^#[0-9a-f]{6}80$/);
  await page.mouse.click(at.x + 30, at.y);
  await win.waitFor({ state: "visible" });
  assert.ok((await page.getByRole("group", { name: "Recent colours" }).getByRole("button").count()) >= 2);
  await win.getByRole("button", { name: "Cancel", exact: true }).click();
  await page.keyboard.press("Backspace");
});

const row = (page, id) => page.getByRole("listitem", { name: `Stroke ${id}`, exact: true });
const ids = async (page) => (await scene(page)).strokes.map((s) => s.id);

test("the stroke list renames, hides, locks and reorders by dragging; hidden and locked are saved, reopened and restored on reload", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Example gallery").selectOption("vase");
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "vase"));
  await page.getByRole("button", { name: "Select", exact: true }).click();
  const markings = (await scene(page)).strokes.filter((s) => s.parent === "vase").map((s) => s.id);
  assert.ok(markings.length >= 3);

  // Rename: the id field, Enter; the markings' parent follows.
  await page.getByLabel("Name of stroke vase", { exact: true }).fill("pot");
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "pot"));
  assert.deepEqual(
    (await scene(page)).strokes.filter((s) => s.parent === "pot").map((s) => s.id),
    markings,
  );

  // Hide a marking: not drawn, not hit; the button says so.
  const hiddenId = markings[0];
  await page.getByLabel(`Hide stroke ${hiddenId}`, { exact: true }).click();
  assert.equal(await page.getByLabel(`Hide stroke ${hiddenId}`, { exact: true }).getAttribute("aria-pressed"), "true");
  assert.equal((await scene(page)).strokes.find((s) => s.id === hiddenId).hidden, true);
  assert.ok(!(await page.evaluate(() => window.xbsc.editor.visibleScene.strokes.map((s) => s.id))).includes(hiddenId));

  // Lock the pot: a click on its body selects nothing, a drag moves nothing.
  await page.getByLabel("Lock stroke pot", { exact: true }).click();
  const body = await bodyOf(page, "pot");
  assert.ok(body);
  await page.keyboard.press("Escape");
  const before = (await scene(page)).strokes.find((s) => s.id === "pot").points;
  const at = await screenOf(page, body.x, body.y);
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  await page.mouse.move(at.x + 30, at.y + 20, { steps: 4 });
  await page.mouse.up();
  assert.deepEqual(await selection(page), []);
  assert.deepEqual((await scene(page)).strokes.find((s) => s.id === "pot").points, before);

  // Reorder: drag the last row onto the first.
  const order = await ids(page);
  const last = order.at(-1);
  await row(page, last).dragTo(row(page, order[0]));
  await page.waitForFunction((last) => window.xbsc.editor.scene.strokes[0].id === last, last);
  assert.deepEqual(await ids(page), [last, ...order.slice(0, -1)]);
  await waitFrames(page);
  await shot(ctx, "27-stroke-list-renamed-hidden-locked-reordered");

  // Saved with the file, and back from it.
  const [download] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Save scene file").click()]);
  const text = await readFile(await download.path(), "utf8");
  const saved = JSON.parse(text);
  assert.equal(saved.strokes.find((s) => s.id === hiddenId).hidden, true);
  assert.equal(saved.strokes.find((s) => s.id === "pot").locked, true);
  assert.ok(saved.strokes.filter((s) => s.hidden || s.locked).length === 2, "only the two flagged strokes carry a flag");
  // A reload restores them from the autosave.
  await page.reload();
  await page.waitForSelector("body[data-ready=true]", { timeout: 20_000 });
  assert.deepEqual(await page.evaluate(() => [[...window.xbsc.editor.hidden], [...window.xbsc.editor.locked]]), [[hiddenId], ["pot"]]);
  // Open the saved file after a New: the flags come back from it.
  await page.getByLabel("New drawing").click();
  await page.getByLabel("Canvas OK").click();
  const [chooser] = await Promise.all([page.waitForEvent("filechooser"), page.getByLabel("Open scene file").click()]);
  await chooser.setFiles({ name: "flagged.json", mimeType: "application/json", buffer: Buffer.from(text) });
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "pot"));
  assert.deepEqual(await page.evaluate(() => [[...window.xbsc.editor.hidden], [...window.xbsc.editor.locked]]), [[hiddenId], ["pot"]]);
  assert.equal(await page.getByLabel(`Hide stroke ${hiddenId}`, { exact: true }).getAttribute("aria-pressed"), "true");
  assert.equal(await page.getByLabel("Lock stroke pot", { exact: true }).getAttribute("aria-pressed"), "true");
  await page.getByLabel(`Hide stroke ${hiddenId}`, { exact: true }).click();
  await page.getByLabel("Lock stroke pot", { exact: true }).click();
  assert.deepEqual(await page.evaluate(() => [[...window.xbsc.editor.hidden], [...window.xbsc.editor.locked]]), [[], []]);
  assert.deepEqual(ctx.errors, []);
});

test("Enter on a colour swatch confirms the point window", async (ctx) => {
  const { page } = ctx;
  await page.getByRole("button", { name: "Points", exact: true }).click();
  const n = (await page.evaluate(() => window.xbsc.editor.pending.length));
  const at = await screenOf(page, 30, 30);
  await page.mouse.click(at.x, at.y);
  const win = page.getByRole("dialog", { name: "Control point" });
  await win.waitFor({ state: "visible" });
  await page.getByLabel("Side 2 colour", { exact: true }).focus();
  await page.keyboard.press("Enter");
  await win.waitFor({ state: "hidden" });
  assert.equal(await page.evaluate(() => window.xbsc.editor.pending.length), n + 1);
  await page.keyboard.press("Backspace");
  assert.equal(await page.evaluate(() => window.xbsc.editor.pending.length), n);
});

test("a window resize fits the canvas into the new view", async (ctx) => {
  const { page } = ctx;
  const fitted = () =>
    page.evaluate(() => {
      const { editor } = window.xbsc;
      const c = document.getElementById("stage");
      const { width, height } = editor.scene.canvas;
      const { zoom, x, y } = editor.camera;
      // Inside the view, centred, touching it on one axis less the 24 px margin.
      const inside = x >= 0 && y >= 0 && x + width * zoom <= c.clientWidth + 0.5 && y + height * zoom <= c.clientHeight + 0.5;
      const centred = Math.abs(2 * x + width * zoom - c.clientWidth) < 1 && Math.abs(2 * y + height * zoom - c.clientHeight) < 1;
      const snug = Math.abs(zoom - Math.min((c.clientWidth - 48) / width, (c.clientHeight - 48) / height)) < 1e-9;
      return { inside, centred, snug, zoom, w: c.clientWidth };
    });
  // Zoom in first, so a stale view would show.
  await page.locator("#stage").focus();
  const mid = await screenOf(page, 100, 100);
  await page.mouse.move(mid.x, mid.y);
  await page.mouse.wheel(0, -400);
  await waitFrames(page);
  const big = await fitted();
  await page.setViewportSize({ width: 900, height: 640 });
  await page.waitForFunction((w) => document.getElementById("stage").clientWidth !== w, big.w);
  await waitFrames(page, 3);
  const small = await fitted();
  assert.deepEqual([small.inside, small.centred, small.snug], [true, true, true], JSON.stringify(small));
  await shot(ctx, "28-window-resized-refit");
  await page.setViewportSize({ width: 1280, height: 860 });
  await waitFrames(page, 3);
  const back = await fitted();
  assert.deepEqual([back.inside, back.centred, back.snug], [true, true, true], JSON.stringify(back));
});

test("a custom cap's points are handles: a drag reshapes the cap, one undo step; a side handle scales one axis", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Example gallery").selectOption("vase");
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "vase"));
  await page.getByRole("button", { name: "Select", exact: true }).click();
  await page.evaluate(() => window.xbsc.editor.select(["vase"]));
  await page.getByLabel("End cap", { exact: true }).selectOption("custom");
  await waitFrames(page);
  const handles = await page.evaluate(() => window.xbsc.editor.capHandles("vase"));
  assert.ok(handles.length >= 1, "the custom cap has handles");
  await shot(ctx, "29-custom-cap-handles");
  // The first point: the middle one of the default bulge lies below the view on the vase.
  const h = handles[0];
  const capBefore = (await scene(page)).strokes[0].caps.end;
  const from = await screenOf(page, h.x, h.y);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 25, from.y + 15, { steps: 5 });
  await page.mouse.up();
  const capAfter = (await scene(page)).strokes[0].caps.end;
  assert.equal(capAfter.shape, "custom");
  assert.notDeepEqual(capAfter.points[h.index], capBefore.points[h.index]);
  capAfter.points.forEach((p, i) => i !== h.index && assert.deepEqual(p, capBefore.points[i]));
  const moved = await page.evaluate((i) => window.xbsc.editor.capHandles("vase")[i], handles.indexOf(h));
  const zoom = await page.evaluate(() => window.xbsc.editor.camera.zoom);
  assert.ok(Math.abs(moved.x - h.x - 25 / zoom) < 1.5 / zoom && Math.abs(moved.y - h.y - 15 / zoom) < 1.5 / zoom, JSON.stringify([h, moved]));
  await waitFrames(page);
  await shot(ctx, "30-custom-cap-dragged");
  await page.keyboard.press("Control+z");
  assert.deepEqual((await scene(page)).strokes[0].caps.end, capBefore, "one undo step");

  // The box's right-side handle: x scales about the left side, y stays.
  const box = await page.evaluate(() => window.xbsc.editor.selectionBounds());
  const pointsBefore = (await scene(page)).strokes[0].points;
  const e = await screenOf(page, box.maxX + 8 / zoom, (box.minY + box.maxY) / 2);
  await page.mouse.move(e.x, e.y);
  await page.mouse.down();
  await page.mouse.move(e.x + 60, e.y + 40, { steps: 5 });
  await page.mouse.up();
  const pointsAfter = (await scene(page)).strokes[0].points;
  const sx = (pointsAfter[0].x - box.minX) / (pointsBefore[0].x - box.minX);
  assert.ok(sx > 1.05, `scaled along x by ${sx}`);
  pointsAfter.forEach((p, i) => {
    assert.ok(Math.abs(p.y - pointsBefore[i].y) < 1e-9, `y of point ${i} kept`);
    assert.ok(Math.abs(p.x - box.minX - sx * (pointsBefore[i].x - box.minX)) < 1e-6, `x of point ${i}`);
    assert.ok(Math.abs(p.r[0] - pointsBefore[i].r[0] * Math.sqrt(sx)) < 1e-6, `radius of point ${i}: geometric mean`);
  });
  await waitFrames(page);
  await shot(ctx, "31-side-handle-scaled-x");
  await page.keyboard.press("Control+z");
  await page.keyboard.press("Control+z");
  assert.deepEqual(ctx.errors, []);
});

test("the construction view shows handles of the stroke under the pointer only; All handles shows every stroke's", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Example gallery").selectOption("vase");
  await page.waitForFunction(() => window.xbsc.editor.scene.strokes.some((s) => s.id === "vase"));
  await page.getByRole("button", { name: "Select", exact: true }).click();
  await page.keyboard.press("Escape");
  const body = await bodyOf(page, "vase");
  const at = await screenOf(page, body.x, body.y);
  await page.mouse.move(at.x, at.y);
  await waitFrames(page);
  assert.equal(await page.evaluate(() => window.xbsc.editor.hovered), "vase");
  await shot(ctx, "32-hovered-stroke-handles");
  // Off the canvas: no stroke's handles.
  await page.mouse.move(5, 400);
  await page.mouse.move(3, 420);
  await waitFrames(page);
  assert.equal(await page.evaluate(() => window.xbsc.editor.hovered), null);
  await page.getByLabel("Show all handles").check();
  assert.equal(await page.evaluate(() => window.xbsc.editor.allHandles), true);
  await waitFrames(page);
  await shot(ctx, "33-all-handles");
  await page.getByLabel("Show all handles").uncheck();
  assert.deepEqual(ctx.errors, []);
});

const timeNow = (page) => page.evaluate(() => window.xbsc.editor.time);
const documentScene = (page) => page.evaluate(() => window.xbsc.editor.document.scene);

test("timeline: open the bouncing vase, play, scrub, add a key, change its easing, undo, export a GIF", async (ctx) => {
  const { page } = ctx;
  await page.getByLabel("Example gallery").selectOption("vase-bounce");
  await page.waitForFunction(() => (window.xbsc.editor.document.scene.animation?.tracks.length ?? 0) > 0);
  const tracksBefore = (await documentScene(page)).animation.tracks;
  const lanes = page.getByLabel("Tracks").locator(".tl-row");
  assert.ok((await lanes.count()) >= 1, "a lane per track");

  // Play for two seconds in the construction and the flat view, counting the frames shown (the
  // playback benchmark), then pause: the time moved, and stopped on a frame.
  for (const view of ["Construction view", "Flat colours view"]) {
    await page.getByLabel(view).check();
    await page.getByRole("button", { name: "Play", exact: true }).click();
    const shown = await page.evaluate(
      () =>
        new Promise((done) => {
          const { editor, stage } = window.xbsc;
          let frames = 0;
          let last = editor.time;
          const drawn = stage.frameTimes.length;
          const stop = editor.subscribe(() => {
            if (editor.time !== last) frames++;
            last = editor.time;
          });
          setTimeout(() => {
            stop();
            done({ frames, drawMs: stage.frameTimes.slice(drawn) });
          }, 2000);
        }),
    );
    await page.getByRole("button", { name: "Pause", exact: true }).click();
    const median = [...shown.drawMs].sort((a, b) => a - b)[Math.floor(shown.drawMs.length / 2)] ?? NaN;
    console.log(`       playback (${view}): ${shown.frames / 2} frames/s shown, median ${median.toFixed(1)} ms a frame`);
    assert.ok(shown.frames > 2, `playback showed ${shown.frames} frames in 2 s`);
  }
  await page.getByLabel("Construction view").check();
  const fps = (await documentScene(page)).animation.fps;
  const paused = await timeNow(page);
  assert.ok(Math.abs(paused * fps - Math.round(paused * fps)) < 1e-6, `paused on a frame (${paused} s)`);
  // Space taps play and pause too (the canvas has the focus, nothing is panned).
  await page.locator("#stage").focus();
  await page.keyboard.press("Space");
  assert.equal(await page.evaluate(() => window.xbsc.timeline.isPlaying), true);
  await page.keyboard.press("Space");
  assert.equal(await page.evaluate(() => window.xbsc.timeline.isPlaying), false);

  // Scrub to the squash: the shown vase differs from its rest shape, whose area the core keeps.
  await page.getByLabel("Onion skin").check();
  await page.getByLabel("Time", { exact: true }).fill("0.5");
  assert.equal(await timeNow(page), 0.5);
  const posed = await page.evaluate(() => {
    const { editor, core } = window.xbsc;
    const area = (scene, id) => core.geometry(scene).find((g) => g.id === id).meshArea;
    const id = editor.document.scene.animation.tracks.find((t) => "deform" in t).strokes[0];
    const shown = editor.scene.strokes.find((s) => s.id === id);
    const rest = editor.document.scene.strokes.find((s) => s.id === id);
    return { differs: JSON.stringify(shown) !== JSON.stringify(rest), shownArea: area(editor.scene, id), restArea: area(core.sceneAt(editor.document.scene, 0), id) };
  });
  assert.ok(posed.differs, "the pose at 0.5 s is not the rest shape");
  await waitFrames(page);
  await shot(ctx, "27-timeline-squash-onion");

  // Add a key (K) for the selected vase at 0.25 s: the squash factor of the slider.
  const track = (await documentScene(page)).animation.tracks.findIndex((t) => "deform" in t);
  const strokes = (await documentScene(page)).animation.tracks[track].strokes;
  await page.evaluate((ids) => window.xbsc.editor.select(ids), strokes);
  await page.getByLabel("Time", { exact: true }).fill("0.25");
  await page.locator("#stage").focus();
  await page.keyboard.press("k");
  const keyed = (await documentScene(page)).animation.tracks[track].keys;
  assert.equal(keyed.length, tracksBefore[track].keys.length + 1, "one more key");
  assert.ok(keyed.some((k) => Math.abs(k.time - 0.25) < 1e-9));

  // Pick the new diamond and ease it out.
  await page.getByRole("button", { name: /at 0\.25 s$/ }).first().click();
  await page.getByLabel("Key easing").selectOption("ease-out");
  const eased = (await documentScene(page)).animation.tracks[track].keys.find((k) => Math.abs(k.time - 0.25) < 1e-9);
  assert.equal(eased.easing, "ease-out");
  await waitFrames(page);
  await shot(ctx, "28-timeline-key-easing");

  // Drag the diamond two frames later in time; undo puts it back.
  const diamond = page.getByRole("button", { name: /at 0\.25 s$/ }).first();
  const box = await diamond.boundingBox();
  const lane = await diamond.locator("..").boundingBox();
  const step = (lane.width * 2) / 24; // two frames of the 1 s animation at 24 fps
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + step / 2, box.y + box.height / 2, { steps: 3 });
  await page.mouse.move(box.x + box.width / 2 + step, box.y + box.height / 2, { steps: 3 });
  await page.mouse.up();
  const movedTimes = (await documentScene(page)).animation.tracks[track].keys.map((k) => k.time);
  assert.ok(movedTimes.some((t) => Math.abs(t - 0.25 - 2 / 24) < 1e-6), `the key moved two frames: ${movedTimes}`);
  await page.locator("#stage").focus();
  await page.keyboard.press("Control+z");
  assert.ok((await documentScene(page)).animation.tracks[track].keys.some((k) => Math.abs(k.time - 0.25) < 1e-9));

  // Undo twice: first the easing, then the key.
  await page.locator("#stage").focus();
  await page.keyboard.press("Control+z");
  const undone = (await documentScene(page)).animation.tracks[track].keys.find((k) => Math.abs(k.time - 0.25) < 1e-9);
  assert.equal(undone.easing, undefined);
  await page.keyboard.press("Control+z");
  assert.deepEqual((await documentScene(page)).animation.tracks, tracksBefore);

  // A frame rate out of range is refused by the core, naming the field; a duration goes to a
  // whole number of frames, one undo step.
  await page.getByLabel("Frames per second").fill("500");
  await page.getByLabel("Frames per second").press("Enter");
  assert.match(await status(page), /animation\.fps/);
  assert.equal((await documentScene(page)).animation.fps, fps);
  assert.equal(await page.getByLabel("Frames per second").inputValue(), String(fps));
  await page.getByLabel("Duration").fill("1.01");
  await page.getByLabel("Duration").press("Enter");
  assert.equal((await documentScene(page)).animation.duration, 1);
  await page.getByLabel("Duration").fill("1.52");
  await page.getByLabel("Duration").press("Enter");
  assert.equal((await documentScene(page)).animation.duration, 1.5);
  assert.match(await status(page), /36 frames/);
  assert.equal(await page.getByLabel("Duration").inputValue(), "1.5");
  await page.locator("#stage").focus();
  await page.keyboard.press("Control+z");
  await page.keyboard.press("Control+z");
  assert.deepEqual((await documentScene(page)).animation.tracks, tracksBefore);
  assert.equal((await documentScene(page)).animation.duration, 1);

  // Export a GIF: the core renders every frame and encodes them.
  const [gif] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Export GIF").click()]);
  const bytes = await readFile(await gif.path());
  assert.equal(bytes.subarray(0, 6).toString("latin1"), "GIF89a");
  assert.match(gif.suggestedFilename(), /\.gif$/);
  assert.match(await status(page), /Exported GIF: \d+ frames/);
  // And a WebM, recorded by the browser at the animation's pace: a Matroska (EBML) file.
  const [webm] = await Promise.all([page.waitForEvent("download", { timeout: 30_000 }), page.getByLabel("Export WebM").click()]);
  const video = await readFile(await webm.path());
  assert.equal(video.subarray(0, 4).toString("hex"), "1a45dfa3");
  assert.ok(video.length > 1000, `a WebM of ${video.length} bytes`);
  assert.match(await status(page), /Exported WebM: \d+ frames/);
  assert.deepEqual(ctx.errors, []);
});

test("the Pen in the flat view of the 1,000-stroke scene: the stroke, its undo and redo re-render only their region, the core's full render pixel for pixel", async (ctx) => {
  const { page } = ctx;
  const scenes = process.env.BENCH_SCENES;
  assert.ok(scenes, "BENCH_SCENES names the folder of the generated scenes (scripts/e2e.sh makes them)");
  await openScene(page, join(scenes, "random-1000.json"), 1000);
  await page.getByLabel("Flat colours view").check();
  await flatPictureCurrent(page);
  await page.waitForFunction(() => window.xbsc.stage.flatJob === null && window.xbsc.stage.flatQueue.length === 0);
  // Every whole flat picture is a job for the worker: none may be asked for from here on.
  const jobs = () => page.evaluate(() => window.xbsc.stage.flatJobs);
  const asked = await jobs();
  await page.getByRole("button", { name: "Pen", exact: true }).click();
  const path = Array.from({ length: 60 }, (_, i) => [250 + (200 * i) / 59, 320 + 25 * Math.sin(i / 6)]);
  const up = await penStroke(page, path);
  const shownAt = await flatPictureCurrent(page);
  assert.equal((await scene(page)).strokes.length, 1001, "the pen drew a stroke");
  console.log(`       the pen stroke's picture ${(shownAt - up).toFixed(0)} ms after its pointerup`);
  assert.equal(await jobs(), asked, "whole flat pictures asked of the worker while drawing");
  assert.equal(await flatDiffer(page), 0, "channels that differ from the core's full render after the stroke");
  await waitFrames(page, 2);
  await shot(ctx, "34-pen-stroke-flat-1000");
  for (const [key, n] of [["Control+z", 1000], ["Control+Shift+z", 1001]]) {
    await page.keyboard.press(key);
    await flatPictureCurrent(page);
    assert.equal((await scene(page)).strokes.length, n, key);
    assert.equal(await jobs(), asked, `whole flat pictures asked of the worker after ${key}`);
    assert.equal(await flatDiffer(page), 0, `channels that differ from the core's full render after ${key}`);
  }
  await page.evaluate(() => window.xbsc.editor.select([]));
  await waitFrames(page, 2);
  await shot(ctx, "35-pen-stroke-flat-1000-unselected");
  assert.deepEqual(ctx.errors, []);
  await page.getByLabel("Construction view").check();
});

test("drags in the diffused view of the 1,000-stroke scene: the worker is sent the dragged stroke alone, and after two drags and an undo the picture is the core's render", async (ctx) => {
  const { page } = ctx;
  await openScene(page, join(process.env.BENCH_SCENES, "random-1000.json"), 1000);
  // The Points tool: a drag on a selected stroke's point moves it.
  await page.getByRole("button", { name: "Points", exact: true }).click();
  await page.getByLabel("Diffused view").check();
  const settled = () => page.waitForFunction(() => window.xbsc.stage.diffusionSettled, null, { timeout: 60_000, polling: "raf" });
  await settled();
  const wholes = () => page.evaluate(() => window.xbsc.stage.diffusion.wholeScenes);
  const before = await wholes();
  // The stroke nearest the canvas centre, selected, its middle point dragged twice.
  const point = await page.evaluate(() => {
    const { editor } = window.xbsc;
    const { width, height } = editor.scene.canvas;
    const near = (s) => Math.hypot(s.points[2].x - width / 2, s.points[2].y - height / 2);
    const stroke = editor.scene.strokes.reduce((a, b) => (near(b) < near(a) ? b : a));
    editor.select([stroke.id]);
    return { id: stroke.id, x: stroke.points[2].x, y: stroke.points[2].y };
  });
  await waitFrames(page, 2);
  let at = await screenOf(page, point.x, point.y);
  for (const [dx, dy] of [[30, -20], [-15, 25]]) {
    await page.mouse.move(at.x, at.y);
    await page.mouse.down();
    await page.mouse.move(at.x + dx, at.y + dy, { steps: 6 });
    await page.mouse.up();
    at = { x: at.x + dx, y: at.y + dy };
    await settled();
    assert.ok((await diffusedDiffer(page)) <= 1, `the diffused picture after a drag by (${dx}, ${dy}) is the core's render`);
  }
  const moved = await page.evaluate((id) => window.xbsc.editor.scene.strokes.find((s) => s.id === id).points[2], point.id);
  assert.ok(Math.hypot(moved.x - point.x, moved.y - point.y) > 5, "the drags moved the point");
  await page.keyboard.press("Control+z");
  await settled();
  assert.ok((await diffusedDiffer(page)) <= 1, "the diffused picture after the undo is the core's render");
  assert.equal(await wholes(), before, "scenes sent whole to the worker during the drags and the undo");
  await page.evaluate(() => window.xbsc.editor.select([]));
  await page.getByLabel("Construction view").check();
  assert.deepEqual(ctx.errors, []);
});

test("an Open and at once a switch to Flat: the first picture is the opened scene's, the core's render at its scale pixel for pixel, then the full one", async (ctx) => {
  const { page } = ctx;
  const scenes = process.env.BENCH_SCENES;
  assert.ok(scenes, "BENCH_SCENES names the folder of the generated scenes (scripts/e2e.sh makes them)");
  // A flat picture of another drawing first: it must not stand in for the one opened next.
  const apple = fileURLToPath(new URL("../../examples/apple.json", import.meta.url));
  await openScene(page, apple, JSON.parse(await readFile(apple, "utf8")).strokes.length);
  await page.getByLabel("Flat colours view").check();
  await flatPictureCurrent(page);
  await page.getByLabel("Construction view").check();
  // Each flat picture as it goes on screen (the stage's log wrapped): its scale, whether it is
  // the current scene's, and its pixels.
  await page.evaluate(() => {
    const { stage, editor } = window.xbsc;
    window.__flatShown = [];
    const log = stage.logPicture;
    const draw = stage.draw;
    window.__staleFrames = 0;
    window.__unwrap = () => {
      stage.logPicture = log;
      stage.draw = draw;
    };
    // A frame of the flat view that drew a flat picture of another scene than the current one.
    stage.draw = function () {
      draw.call(this);
      if (editor.view === "flat" && stage.pictureMode === "flat" && stage.flatShown?.scene !== editor.visibleScene) window.__staleFrames++;
    };
    stage.logPicture = function (mode, shown, scale, ...rest) {
      if (mode === "flat") {
        const c = stage.flatPicture;
        const pixels = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
        window.__flatShown.push({ scale, current: shown === editor.visibleScene, width: c.width, height: c.height, pixels });
      }
      return log.call(this, mode, shown, scale, ...rest);
    };
  });
  await openScene(page, join(scenes, "random-1000.json"), 1000);
  await page.getByLabel("Flat colours view").check();
  await flatPictureCurrent(page);
  const stale = await page.evaluate(() => window.__staleFrames);
  const shown = await page.evaluate(() => {
    window.__unwrap();
    const { core, editor } = window.xbsc;
    return window.__flatShown.map(({ scale, current, width, height, pixels }) => {
      const made = core.render(editor.visibleScene, "flat", scale);
      let differ = made.width === width && made.height === height ? 0 : Infinity;
      for (let i = 0; differ !== Infinity && i < pixels.length; i++) if (pixels[i] !== made.pixels[i]) differ++;
      return { scale, current, width, height, differ };
    });
  });
  console.log(`       flat pictures after the Open: ${shown.map((p) => `${p.width}×${p.height} (scale ${p.scale.toFixed(2)})`).join(", ")}`);
  assert.equal(stale, 0, "frames that showed the flat picture of the drawing before the Open");
  assert.ok(shown.length >= 2, "a first picture, then the full one");
  assert.ok(shown[0].scale < 1, `the first picture is a preview (scale ${shown[0].scale})`);
  assert.equal(shown.at(-1).scale, 1, "the last picture is the full resolution");
  for (const p of shown) {
    assert.ok(p.current, "every picture shown is the opened scene's");
    assert.equal(p.differ, 0, `channels of the ${p.width}×${p.height} picture that differ from the core's render at scale ${p.scale}`);
  }
  assert.deepEqual(ctx.errors, []);
  await page.getByLabel("Construction view").check();
});
