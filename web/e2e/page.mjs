// Page helpers the end-to-end scenarios (tests.mjs) and the scale measurement (bench.mjs) share.
import { join } from "node:path";
import { readFile } from "node:fs/promises";

/** Page position (CSS px) of a canvas point, from the editor's camera. */
export async function screenOf(page, x, y) {
  return page.evaluate(
    ([x, y]) => {
      const { editor } = window.xbsc;
      const rect = document.getElementById("stage").getBoundingClientRect();
      const { zoom, x: ox, y: oy } = editor.camera;
      return { x: rect.left + x * zoom + ox, y: rect.top + y * zoom + oy };
    },
    [x, y],
  );
}

/** A screenshot of the page, `name`.png in the run's screenshot folder. */
export const shot = (ctx, name) => ctx.page.screenshot({ path: join(ctx.shots, `${name}.png`) });

/** Resolves after `n` animation frames of the page. */
export async function waitFrames(page, n = 3) {
  await page.evaluate(
    (n) =>
      new Promise((done) => {
        let left = n;
        const tick = () => (--left <= 0 ? done() : requestAnimationFrame(tick));
        requestAnimationFrame(tick);
      }),
    n,
  );
}

/**
 * Open the scene file at `path` (of `n` strokes) through the file chooser: ms from the file's
 * handover (the input's change event) to its first frame drawn, and to the frame with every
 * stroke's construction lines. Playwright hands a file over by decoding it in the page from
 * base64, which takes a 10 MB file some seconds on this machine before the editor sees it:
 * `handover` is that time, not the editor's.
 */
export async function openScene(page, path, n) {
  const text = await readFile(path);
  const name = path.split("/").at(-1);
  const [chooser] = await Promise.all([page.waitForEvent("filechooser"), page.getByLabel("Open scene file").click()]);
  const started = await page.evaluate(() => {
    window.__handedOver = null;
    document.getElementById("open-file").addEventListener("change", () => (window.__handedOver = performance.now()), { capture: true, once: true });
    return performance.now();
  });
  await chooser.setFiles({ name, mimeType: "application/json", buffer: text });
  await page.waitForFunction((n) => window.xbsc.editor.scene.strokes.length === n, n, { timeout: 60_000, polling: 16 });
  await waitFrames(page, 1);
  const handedOver = await page.evaluate(() => window.__handedOver);
  const first = (await page.evaluate(() => performance.now())) - handedOver;
  await page.waitForFunction(() => window.xbsc.stage.linesComplete !== false, null, { timeout: 60_000, polling: 16 });
  await waitFrames(page, 1);
  const all = (await page.evaluate(() => performance.now())) - handedOver;
  return { first, all, handover: handedOver - started, handedOver };
}

/**
 * A stroke with the Pen tool through the canvas points `path` ([x, y] each): pointer events of
 * a pen (page.mouse sends no pressure), one move a frame carrying `perMove` coalesced samples,
 * the pressure rising to the middle and falling. Resolves to the page's time
 * (`performance.now()`) just before the pointerup that finishes the stroke.
 */
export async function penStroke(page, path, perMove = 3) {
  const origin = await screenOf(page, 0, 0);
  return page.evaluate(
    async ([origin, path, perMove]) => {
      const canvas = document.getElementById("stage");
      const zoom = window.xbsc.editor.camera.zoom;
      const n = path.length;
      const at = (i) => ({ clientX: origin.x + path[i][0] * zoom, clientY: origin.y + path[i][1] * zoom, pressure: 0.15 + 0.85 * Math.sin((Math.PI * i) / (n - 1)), tiltX: 0, tiltY: 0 });
      const event = (type, i, extra = {}) =>
        new PointerEvent(type, { pointerId: 9, pointerType: "pen", isPrimary: true, bubbles: true, cancelable: true, button: type === "pointermove" ? -1 : 0, buttons: type === "pointerup" ? 0 : 1, ...at(i), ...extra });
      const frame = () => new Promise((done) => requestAnimationFrame(done));
      canvas.dispatchEvent(event("pointerdown", 0));
      for (let i = perMove; i < n; i += perMove) {
        await frame();
        const coalescedEvents = Array.from({ length: perMove }, (_, k) => event("pointermove", i - perMove + 1 + k));
        canvas.dispatchEvent(event("pointermove", i, { coalescedEvents }));
      }
      await frame();
      const up = performance.now();
      canvas.dispatchEvent(event("pointerup", n - 1, { pressure: 0 }));
      return up;
    },
    [origin, path, perMove],
  );
}

/**
 * Waits until the flat picture on screen is the current scene's at full resolution, and
 * resolves to the page's time when that picture was put on the canvas (`stage.pictureLog`).
 */
export async function flatPictureCurrent(page) {
  await page.waitForFunction(() => window.xbsc.stage.flatShown?.scene === window.xbsc.editor.visibleScene && window.xbsc.stage.flatShown.scale === 1, null, { timeout: 30_000, polling: "raf" });
  return page.evaluate(() => window.xbsc.stage.pictureLog.filter((p) => p.mode === "flat").at(-1).at);
}

/**
 * The picture on screen in `canvas` (a field of the stage) against the core's whole render of
 * the scene in `mode`: how many channels differ, and by how much at most (Infinity: another
 * size).
 */
const againstRender = (page, canvas, mode) =>
  page.evaluate(
    ([canvas, mode]) => {
      const { stage, core, editor } = window.xbsc;
      const picture = stage[canvas];
      const shown = picture.getContext("2d").getImageData(0, 0, picture.width, picture.height).data;
      const full = core.render(editor.visibleScene, mode, 1);
      if (full.width !== picture.width || full.height !== picture.height) return { differ: Infinity, most: Infinity };
      let differ = 0;
      let most = 0;
      for (let i = 0; i < shown.length; i++) {
        const d = Math.abs(shown[i] - full.pixels[i]);
        if (d > 0) differ++;
        most = Math.max(most, d);
      }
      return { differ, most };
    },
    [canvas, mode],
  );

/**
 * The largest channel difference between the diffused picture on screen (converged) and the
 * core's own render of the scene: warm and cold solves round to values at most 1 apart.
 */
export const diffusedDiffer = async (page) => (await againstRender(page, "picture", "diffuse")).most;

/** Channels of the flat picture on screen that differ from the core's whole render of the scene. */
export const flatDiffer = async (page) => (await againstRender(page, "flatPicture", "flat")).differ;
