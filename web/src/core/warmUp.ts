/**
 * The small scenes the workers render and solve before their first job (see
 * `flatWorker.ts` and `diffusionWorker.ts`): the browser runs WebAssembly first in its baseline
 * tier and compiles the hot functions with its optimising one only once they have run a while,
 * so a worker's first picture of a scene opened at once cost about twice the next (a thousand
 * strokes' flat preview: some 460 against 230 ms in Node.js on a loaded machine; their
 * diffused one 209 against 80 ms). Strokes of every kind of work a scene's picture takes
 * (opaque and translucent colours, bends, overlaps), each scene with its own ids.
 */
import type { SceneDoc, StrokeDoc } from "../doc/scene";

/** `count` five-point strokes on a `width` × `height` canvas; `seed` varies them and their ids. */
export function warmUpScene(count: number, seed: number, width: number, height: number): SceneDoc {
  const strokes: StrokeDoc[] = Array.from({ length: count }, (_, k) => ({
    id: `warm-up-${seed}-${k}`,
    degree: 3,
    points: [0, 1, 2, 3, 4].map((i) => ({
      x: (width * (0.1 + (0.6 * k) / count + 0.06 * i)) % width,
      y: height * (0.2 + 0.6 * ((k * 7 + seed * 3) % count) / count) + 0.08 * height * Math.sin(i + k + seed),
      r: [2 + ((i + k + seed) % 6), 3 + ((2 * i + k) % 5)],
      color: ["#c04020", (k + seed) % 3 === 0 ? "#2060c0b0" : "#20a060"],
    })),
  }));
  return { format: "xbsc", version: 1, canvas: { width, height, background: "#ffffff" }, strokes };
}
