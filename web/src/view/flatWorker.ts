/**
 * Whole flat pictures, made off the main thread: the stage sends every render of the whole
 * scene here (a preview ahead of a switch, `Stage.prepareFlat`: at once for a drawing just
 * opened, else once it rests; on a switch the preview and then the full resolution; after an
 * edit no region render can follow), so that the page never waits on the core's render (a few
 * hundred ms for a thousand strokes). The same core, loaded a second time in this worker, and
 * warmed up as soon as it has loaded (see `warmUpScene`).
 */
import { loadCore } from "../core/wasm";
import type { Core } from "../core/types";
import { warmUpScene } from "../core/warmUp";
import { messageOf } from "../util/errors";

/**
 * A render to make: the scene's JSON text, whose canvas is `height` px tall, at `scale` output
 * pixels per canvas pixel.
 */
export interface FlatJob {
  id: number;
  sceneJson: string;
  height: number;
  scale: number;
}

export type FlatDone = { id: number; pixels: Uint8ClampedArray; width: number; height: number } | { id: number; error: string };

const scope = self as unknown as {
  onmessage: ((e: MessageEvent<FlatJob>) => void) | null;
  postMessage(message: FlatDone, transfer?: Transferable[]): void;
};

/** A few renders of small scenes before the first job (see `warmUpScene`). */
function warmUp(core: Core): void {
  for (const [seed, scale] of [
    [0, 1],
    [1, 0.5],
    [2, 1],
    [3, 0.5],
  ] as const) {
    const scene = warmUpScene(24, seed, 300, 200);
    core.renderJson(JSON.stringify(scene), scene.canvas.height, "flat", scale);
  }
}

const core = loadCore().then((c) => {
  try {
    warmUp(c);
  } catch {
    // Only a warm-up: a real job reports whatever fails.
  }
  return c;
});

scope.onmessage = (e) => {
  const { id, sceneJson, height, scale } = e.data;
  void core
    .then((c) => {
      const picture = c.renderJson(sceneJson, height, "flat", scale);
      scope.postMessage({ id, pixels: picture.pixels, width: picture.width, height: picture.height }, [picture.pixels.buffer]);
    })
    .catch((error: unknown) => scope.postMessage({ id, error: messageOf(error) }));
};
