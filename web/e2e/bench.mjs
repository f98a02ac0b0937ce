// The editor's scale measurement (issue 15), run by scripts/e2e-bench.sh: the generated scenes of
// 1,000 and 10,000 random strokes (scripts/random-scene.sh N 1) in Chromium. It prints figures;
// it asserts only that it could measure them (speed is never a pass/fail test here).
//   frame time: from the input that changed the view to the frame drawn (stage.frameTimes)
//   view switch: from the click to the first picture on screen, and to the full-resolution one,
//   and the longest main-thread task meanwhile
//   Open / Save: from the file's handover (the input's change event) to the drawn scene / from
//   the click to the download
//   autosave: the longest main-thread task (PerformanceObserver "longtask") around an edit
//   pen stroke: from the pointerup that finishes a Pen stroke in the flat view to the frame
//   that puts the picture with it on the canvas (stage.pictureLog)
import { join } from "node:path";
import { readFile } from "node:fs/promises";
import { test, assert } from "./harness.mjs";
import { flatPictureCurrent, openScene, penStroke, screenOf, shot, waitFrames } from "./page.mjs";

const scenes = process.env.BENCH_SCENES;

function stats(values) {
  const v = [...values].sort((a, b) => a - b);
  const q = (f) => v[Math.min(v.length - 1, Math.floor(f * v.length))];
  return { n: v.length, median: q(0.5), p95: q(0.95), max: v.at(-1) };
}

const fmtMs = (s) => `median ${s.median.toFixed(0)} ms, max ${s.max.toFixed(0)} ms (${s.n})`;
const fmt = (s) => `median ${s.median.toFixed(1)} ms, p95 ${s.p95.toFixed(1)} ms, max ${s.max.toFixed(1)} ms (${s.n} frames)`;
const report = (what, text) => console.log(`       ${what.padEnd(44)} ${text}`);

async function resetFrames(page) {
  await page.evaluate(() => {
    window.xbsc.stage.frameTimes.length = 0;
    window.xbsc.stage.pictureLog.length = 0;
  });
}

const frameTimes = (page) => page.evaluate(() => [...window.xbsc.stage.frameTimes]);

const openFile = (page, file, n) => openScene(page, join(scenes, file), n);

/** The longest task, as PerformanceObserver sees them: only tasks over 50 ms are reported. */
const taskText = (ms) => (ms > 0 ? `longest task ${ms.toFixed(0)} ms` : "no main-thread task over 50 ms");

const opened = (t) => `first frame ${t.first.toFixed(0)} ms, all lines ${t.all.toFixed(0)} ms (after playwright's handover of ${t.handover.toFixed(0)} ms)`;

/**
 * Ms from the click on `label` to the first picture of `mode`, and to the full-resolution one;
 * `pressed`: from the click's pointerdown in the page (playwright's own checks before it take
 * tens of ms, more on a busy machine).
 */
async function switchView(page, label, mode) {
  await resetFrames(page);
  const t0 = await page.evaluate(() => {
    window.__pressed = null;
    window.__atPress = null;
    document.addEventListener(
      "pointerdown",
      () => {
        window.__pressed = performance.now();
        // What the flat picture's worker had of the scene at the press (the stage's own fields).
        const { stage, editor } = window.xbsc;
        const scene = editor.visibleScene;
        window.__atPress = stage.flatReady?.scene === scene || stage.flatShown?.scene === scene ? "made" : stage.flatJob?.scene === scene ? "being made" : "not asked";
      },
      { capture: true, once: true },
    );
    return performance.now();
  });
  await page.getByLabel(label).check();
  await page.waitForFunction(
    (mode) => window.xbsc.stage.pictureLog.some((p) => p.mode === mode && p.scale === 1 && p.scene === window.xbsc.editor.visibleScene) && (mode !== "diffused" || window.xbsc.stage.diffusionSettled),
    mode,
    { timeout: 120_000 },
  );
  // Only the pictures of the scene on screen count (not one of the scene before an Open).
  const log = await page.evaluate(() => window.xbsc.stage.pictureLog.filter((p) => p.scene === window.xbsc.editor.visibleScene).map(({ scene: _scene, ...p }) => p));
  const others = await page.evaluate((mode) => window.xbsc.stage.pictureLog.filter((p) => p.mode === mode && p.scene !== window.xbsc.editor.visibleScene).length, mode);
  const first = log.find((p) => p.mode === mode);
  const full = log.find((p) => p.mode === mode && p.scale === 1);
  const settled = (await page.evaluate(() => performance.now())) - t0;
  const pressed = (await page.evaluate(() => window.__pressed)) - t0;
  const flatAtPress = await page.evaluate(() => window.__atPress);
  await waitFrames(page, 2);
  return { first: first.at - t0, full: full.at - t0, firstScale: first.scale, settled, longestTask: await longest(page, t0), firstSolveMs: first.solveMs, fullSolveMs: full.solveMs, pressed, others, flatAtPress };
}

/** The same from the click's pointerdown in the page. */
const fromPress = (t) => `; from the pointerdown ${t.pressed.toFixed(0)} ms in: first ${(t.first - t.pressed).toFixed(0)} ms, full ${(t.full - t.pressed).toFixed(0)} ms`;

/** The worker's own time on a picture (from its request's arrival), where it reports one. */
const worker = (ms) => (ms === undefined ? "" : ` (the worker's ${ms.toFixed(0)} ms)`);

/** 30 wheel steps in and out about the canvas centre: the frame times. */
async function zoom(page) {
  const c = await page.evaluate(() => window.xbsc.editor.scene.canvas);
  const at = await screenOf(page, c.width / 2, c.height / 2);
  await page.mouse.move(at.x, at.y);
  await waitFrames(page, 2);
  await resetFrames(page);
  for (let i = 0; i < 30; i++) {
    await page.mouse.wheel(0, i < 15 ? -100 : 100);
    await waitFrames(page, 1);
  }
  await waitFrames(page, 2);
  return stats(await frameTimes(page));
}

/** A middle-button drag of 30 steps: the frame times. */
async function pan(page) {
  const c = await page.evaluate(() => window.xbsc.editor.scene.canvas);
  const at = await screenOf(page, c.width / 2, c.height / 2);
  await page.mouse.move(at.x, at.y);
  await waitFrames(page, 2);
  await resetFrames(page);
  await page.mouse.down({ button: "middle" });
  for (let i = 1; i <= 30; i++) {
    await page.mouse.move(at.x + 4 * i, at.y + 2 * i);
    await waitFrames(page, 1);
  }
  await page.mouse.up({ button: "middle" });
  await waitFrames(page, 2);
  return stats(await frameTimes(page));
}

/** Select the stroke nearest the canvas centre and drag its middle control point 30 steps. */
async function dragPoint(page) {
  const p = await page.evaluate(() => {
    const { editor } = window.xbsc;
    const { width, height } = editor.scene.canvas;
    let best = null;
    for (const s of editor.scene.strokes) {
      const q = s.points[2];
      const d = Math.hypot(q.x - width / 2, q.y - height / 2);
      if (!best || d < best.d) best = { d, id: s.id, x: q.x, y: q.y };
    }
    editor.select([best.id]);
    return best;
  });
  const at = await screenOf(page, p.x, p.y);
  await page.mouse.move(at.x, at.y);
  await waitFrames(page, 2);
  await resetFrames(page);
  await page.mouse.down();
  for (let i = 1; i <= 30; i++) {
    await page.mouse.move(at.x + 20 * Math.sin(i / 5), at.y + 12 * Math.cos(i / 4) - 12);
    await waitFrames(page, 1);
  }
  await page.mouse.up();
  await waitFrames(page, 2);
  const times = stats(await frameTimes(page));
  await page.keyboard.press("Control+z");
  await page.evaluate(() => window.xbsc.editor.select([]));
  return times;
}

async function observeLongTasks(page) {
  await page.evaluate(() => {
    window.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: "longtask" });
  });
}

/** The longest main-thread task since the last call (of those that started at `since` or later). */
const longest = async (page, since = -Infinity) =>
  page.evaluate((since) => Math.max(0, ...window.__longTasks.splice(0).filter((t) => t.start >= since).map((t) => t.duration)), since);

/**
 * A cold switch: a fresh page (its own browser context: no autosave, no worker that has seen the
 * scene) opens `file` and switches to `label`'s view as soon as the drawing is on screen, before
 * it has rested once (so nothing was prepared ahead), or `delay` ms after (a person's reaction
 * and move to the button). From the click, and from its pointerdown, to the first picture and
 * the full one, with the longest main-thread task from the click on.
 */
async function coldSwitch(ctx, file, n, label, mode, delay = 0) {
  const context = await ctx.page.context().browser().newContext({ viewport: { width: 1280, height: 860 }, acceptDownloads: true });
  try {
    const page = await context.newPage();
    await page.goto(ctx.url);
    await page.waitForSelector("body[data-ready=true]", { timeout: 20_000 });
    // The page at rest after its start (as a user's, before the file is picked).
    await page.waitForTimeout(1500);
    await observeLongTasks(page);
    const open = await openFile(page, file, n);
    if (delay > 0) await page.waitForTimeout(delay);
    const t = await switchView(page, label, mode);
    const sinceOpen = (await page.evaluate(() => window.__pressed)) - open.handedOver;
    await shot({ ...ctx, page }, `${n}-cold-${mode}`);
    return { ...t, sinceOpen, open };
  } finally {
    await context.close();
  }
}

const coldText = (t) => `open: ${opened(t.open)}; then first picture ${t.first.toFixed(0)} ms${worker(t.firstSolveMs)} (scale ${t.firstScale.toFixed(2)}), full ${t.full.toFixed(0)} ms${fromPress(t)}; clicked ${t.sinceOpen.toFixed(0)} ms after the file's handover${t.flatAtPress ? ` (the flat preview ${t.flatAtPress} then)` : ""}; ${taskText(t.longestTask)}${t.others ? `; ${t.others} picture(s) of another scene shown meanwhile` : ""}`;

/**
 * Press `key` (an edit of the stroke nearest the canvas centre, selected), wait 1.5 s, then ask
 * what is under a point: the time the core's stroke index spends following the edit (its
 * `update` and idle `prepare` calls, summed, until that query has its answer) and the longest
 * main-thread task meanwhile.
 */
async function indexFollows(page, key) {
  await page.evaluate((key) => {
    const { editor } = window.xbsc;
    const { width, height } = editor.scene.canvas;
    let best = null;
    for (const s of editor.scene.strokes) {
      const d = Math.hypot(s.points[2].x - width / 2, s.points[2].y - height / 2);
      if (!best || d < best.d) best = { d, id: s.id };
    }
    if (key === "Delete") editor.select([best.id]);
    // The stroke index's calls timed (the editor's own field, as the editor keeps it).
    window.__indexMs = 0;
    const view = editor.index.view;
    for (const name of ["update", "prepare"]) {
      const f = view[name];
      if (f.__timed) continue;
      view[name] = function (...args) {
        const t = performance.now();
        try {
          return f.apply(this, args);
        } finally {
          window.__indexMs += performance.now() - t;
        }
      };
      view[name].__timed = true;
    }
  }, key);
  await waitFrames(page, 2);
  await longest(page);
  const t0 = await page.evaluate(() => performance.now());
  await page.locator("#stage").focus();
  await page.keyboard.press(key);
  // Idle time passes (the index's reading in slices runs then), then a query (a hover's).
  await page.waitForTimeout(1500);
  await page.evaluate(() => window.xbsc.editor.strokeAt(300, 300));
  await waitFrames(page, 2);
  return { ms: await page.evaluate(() => window.__indexMs), task: await longest(page, t0), strokes: await page.evaluate(() => window.xbsc.editor.scene.strokes.length) };
}

const indexText = (t) => `${t.ms.toFixed(1)} ms of the index's calls (${t.strokes} strokes now); ${taskText(t.task)}`;

test("the editor loads", async (ctx) => {
  const { page, url } = ctx;
  assert.ok(scenes, "BENCH_SCENES names the folder of the generated scenes");
  await page.goto(url);
  await page.waitForSelector("body[data-ready=true]", { timeout: 20_000 });
  await page.getByRole("button", { name: "Select", exact: true }).click();
  await observeLongTasks(page);
});

test("1,000 strokes: open, zoom, pan, drag a point, switch views", async (ctx) => {
  const { page } = ctx;
  report("open 1,000 strokes", opened(await openFile(page, "random-1000.json", 1000)));
  await waitFrames(page, 3);
  await shot(ctx, "1000-construction");
  report("zoom, construction view", fmt(await zoom(page)));
  await page.keyboard.press("Shift+!");
  report("pan, construction view", fmt(await pan(page)));
  await page.keyboard.press("Shift+!");
  report("drag a point, construction view", fmt(await dragPoint(page)));
  await page.mouse.move(5, 300);
  await waitFrames(page, 3);
  await shot(ctx, "1000-construction-after-drag");

  const flat = await switchView(page, "Flat colours view", "flat");
  report("switch to flat", `first picture ${flat.first.toFixed(0)} ms (scale ${flat.firstScale.toFixed(2)}), full ${flat.full.toFixed(0)} ms${fromPress(flat)}; ${taskText(flat.longestTask)}`);
  await shot(ctx, "1000-flat");
  report("zoom, flat view", fmt(await zoom(page)));
  await page.keyboard.press("Shift+!");
  report("pan, flat view", fmt(await pan(page)));
  await page.keyboard.press("Shift+!");
  report("drag a point, flat view", fmt(await dragPoint(page)));
  const diffused = await switchView(page, "Diffused view", "diffused");
  report(
    "switch to diffused",
    `first picture ${diffused.first.toFixed(0)} ms${worker(diffused.firstSolveMs)} (scale ${diffused.firstScale.toFixed(2)}), full resolution ${diffused.full.toFixed(0)} ms${worker(diffused.fullSolveMs)}, converged ${diffused.settled.toFixed(0)} ms${fromPress(diffused)}; ${taskText(diffused.longestTask)}`,
  );
  await shot(ctx, "1000-diffused");
  report("drag a point, diffused view", fmt(await dragPoint(page)));
  await page.getByLabel("Construction view").check();
  await waitFrames(page, 3);
  await longest(page);
});

test("1,000 strokes: Pen strokes in the flat view, from the pointerup to the stroke's picture", async (ctx) => {
  const { page } = ctx;
  await openFile(page, "random-1000.json", 1000);
  await page.getByLabel("Flat colours view").check();
  await flatPictureCurrent(page);
  await page.getByRole("button", { name: "Pen", exact: true }).click();
  const latencies = [];
  const jobs = () => page.evaluate(() => window.xbsc.stage.flatJobs);
  const asked = await jobs();
  for (let k = 0; k < 7; k++) {
    // A wave of 200 px, 60 samples over 20 frames, at another place each time; then undone.
    const x0 = 80 + 60 * k;
    const y0 = 120 + 70 * k;
    const up = await penStroke(page, Array.from({ length: 60 }, (_, i) => [x0 + (200 * i) / 59, y0 + 25 * Math.sin(i / 6)]));
    latencies.push((await flatPictureCurrent(page)) - up);
    assert.equal(await page.evaluate(() => window.xbsc.editor.scene.strokes.length), 1001);
    if (k === 0) {
      await waitFrames(page, 2);
      await shot(ctx, "1000-flat-pen-stroke");
    }
    await page.keyboard.press("Control+z");
    await flatPictureCurrent(page);
  }
  report("pen stroke, flat view (pointerup to picture)", `${fmtMs(stats(latencies))}: ${latencies.map((t) => t.toFixed(0)).join(", ")} ms; ${(await jobs()) - asked} whole pictures asked of the worker`);
  await page.getByRole("button", { name: "Select", exact: true }).click();
  await page.getByLabel("Construction view").check();
  await waitFrames(page, 3);
  await longest(page);
});

test("10,000 strokes: open, save, autosave and the longest task of an edit", async (ctx) => {
  const { page } = ctx;
  const open = await openFile(page, "random-10000.json", 10000);
  const openTask = await longest(page, open.handedOver);
  report("open 10,000 strokes", `${opened(open)}; longest task after the handover ${openTask.toFixed(0)} ms`);
  await waitFrames(page, 3);
  await shot(ctx, "10000-construction");
  // The first pointer move over the drawing asks the core's stroke index what is under it.
  const h0 = await page.evaluate(() => performance.now());
  const mid = await screenOf(page, 350, 350);
  await page.mouse.move(mid.x, mid.y);
  await page.waitForFunction(() => window.xbsc.editor.hovered !== undefined, null, { timeout: 60_000 });
  await waitFrames(page, 2);
  report("first hover after the open", `longest task ${(await longest(page, h0)).toFixed(0)} ms`);
  report("delete a stroke: the stroke index follows", indexText(await indexFollows(page, "Delete")));
  report("undo the delete: the stroke index follows", indexText(await indexFollows(page, "Control+z")));
  const t0 = Date.now();
  const [download] = await Promise.all([page.waitForEvent("download"), page.getByLabel("Save scene file").click()]);
  const saveMs = Date.now() - t0;
  const saved = JSON.parse(await readFile(await download.path(), "utf8"));
  assert.equal(saved.strokes.length, 10000);
  report("save 10,000 strokes (click to download)", `${saveMs} ms; longest task ${(await longest(page)).toFixed(0)} ms`);
  // An edit: select one stroke and nudge it; the autosave follows it.
  await page.evaluate(() => window.xbsc.editor.select([window.xbsc.editor.scene.strokes[0].id]));
  await waitFrames(page, 3);
  await longest(page);
  const e0 = await page.evaluate(() => performance.now());
  await page.locator("#stage").focus();
  await page.keyboard.press("ArrowRight");
  // Saved: the stored drawing (localStorage, or IndexedDB where localStorage holds the marker)
  // has the nudged point; or refused: the status line says so.
  await page.evaluate(async () => {
    const want = `"x":${JSON.stringify(window.xbsc.editor.scene.strokes[0].points[0].x)}`;
    const fromIdb = () =>
      new Promise((resolve) => {
        const r = indexedDB.open("xbsc-editor", 1);
        r.onsuccess = () => {
          const get = r.result.transaction("autosave", "readonly").objectStore("autosave").get("xbsc.editor.autosave");
          get.onsuccess = () => resolve(get.result ?? null);
          get.onerror = () => resolve(null);
        };
        r.onerror = () => resolve(null);
      });
    const deadline = performance.now() + 60_000;
    while (performance.now() < deadline) {
      if (/Autosave failed/.test(document.getElementById("status").textContent)) return;
      let text = localStorage.getItem("xbsc.editor.autosave");
      if (text && text.length < 100) text = await fromIdb();
      if (text && text.includes(want)) return;
      await new Promise((r) => setTimeout(r, 50));
    }
    throw new Error("the autosave did not follow the edit within 60 s");
  });
  const autosaved = (await page.evaluate(() => performance.now())) - e0;
  await waitFrames(page, 3);
  const editTask = await longest(page);
  const status = await page.locator("#status").textContent();
  const stored = await page.evaluate(() => localStorage.getItem("xbsc.editor.autosave")?.slice(0, 40));
  report("nudge + autosave of 10,000 strokes", `saved ${autosaved.toFixed(0)} ms after the key (${400} ms of it the rest before saving); longest task ${editTask.toFixed(0)} ms; localStorage holds ${JSON.stringify(stored)}; status: ${status}`);
  const r0 = Date.now();
  await page.reload();
  await page.waitForFunction(() => window.xbsc?.editor.scene.strokes.length === 10000, null, { timeout: 60_000 });
  report("reload: the autosave restores 10,000 strokes", `${Date.now() - r0} ms to the restored scene`);
  await observeLongTasks(page);
  await waitFrames(page, 3);
  const flat = await switchView(page, "Flat colours view", "flat");
  report("switch to flat, 10,000 strokes", `first picture ${flat.first.toFixed(0)} ms (scale ${flat.firstScale.toFixed(2)}), full ${flat.full.toFixed(0)} ms; ${taskText(flat.longestTask)}`);
  await shot(ctx, "10000-flat");
  await page.getByLabel("Construction view").check();
});

test("cold switches: open a scene and switch at once, before it has rested", async (ctx) => {
  for (const [file, n] of [
    ["random-1000.json", 1000],
    ["random-10000.json", 10000],
  ]) {
    report(`cold switch to flat, ${n} strokes`, coldText(await coldSwitch(ctx, file, n, "Flat colours view", "flat")));
    report(`cold switch to diffused, ${n} strokes`, coldText(await coldSwitch(ctx, file, n, "Diffused view", "diffused")));
  }
  // At a person's speed: 300 ms from the drawing on screen to the click (a reaction and a move
  // to the button; faster than most people).
  for (const [label, mode] of [
    ["Flat colours view", "flat"],
    ["Diffused view", "diffused"],
  ]) {
    const t = await coldSwitch(ctx, "random-1000.json", 1000, label, mode, 300);
    report(`switch to ${mode} 300 ms after the Open, 1000 strokes`, coldText(t));
  }
});
