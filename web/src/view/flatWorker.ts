/**
 * Whole flat pictures, made off the main thread: the stage sends every render of the whole
 * scene here (a preview ahead of a switch while the construction view rests, `Stage.prepareFlat`;
 * on a switch the preview and then the full resolution; after an edit no region render can
 * follow), so that the page never waits on the core's render (a few hundred ms for a thousand
 * strokes). The same core, loaded a second time in this worker.
 */
import { loadCore } from "../core/wasm";
import type { SceneDoc } from "../doc/scene";
import { messageOf } from "../util/errors";

/** A render to make: the scene's JSON text, at `scale` output pixels per canvas pixel. */
export interface FlatJob {
  id: number;
  sceneJson: string;
  scale: number;
}

export type FlatDone = { id: number; pixels: Uint8ClampedArray; width: number; height: number } | { id: number; error: string };

const scope = self as unknown as {
  onmessage: ((e: MessageEvent<FlatJob>) => void) | null;
  postMessage(message: FlatDone, transfer?: Transferable[]): void;
};
const core = loadCore();

scope.onmessage = (e) => {
  const { id, sceneJson, scale } = e.data;
  void core
    .then((c) => {
      const picture = c.render(JSON.parse(sceneJson) as SceneDoc, "flat", scale);
      scope.postMessage({ id, pixels: picture.pixels, width: picture.width, height: picture.height }, [picture.pixels.buffer]);
    })
    .catch((error: unknown) => scope.postMessage({ id, error: messageOf(error) }));
};
