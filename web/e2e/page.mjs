// Page helpers the end-to-end scenarios (tests.mjs) and the scale measurement (bench.mjs) share.
import { join } from "node:path";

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
