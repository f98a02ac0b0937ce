/**
 * The core, compiled to WebAssembly (crates/xbsc-wasm, built into web/pkg/ by
 * scripts/build-wasm.sh), behind the `Core` interface.
 *
 * Freeing: the raw module's `SceneGeometry` and `DiffusionSession` live in wasm memory and must
 * be freed. `geometry()` copies what it needs out and frees at once; a `DiffusionView` holds its
 * session until its owner calls `free()`.
 */
import init, * as raw from "../../pkg/xbsc_wasm.js";
import { setFormatRules, type FormatRules, type SceneDoc, type StrokeDoc } from "../doc/scene";
import { strokeDiff, type StrokeDiff } from "../doc/edit";
import { polylineBox } from "../util/box";
import type { Core, FlatEditView, PixelRect, StrokeIndexView, FitRequest, FitResult, InsertedPoint, StrokeBounds, DeformRequest, DeformResult, DiffusionView, Picture, RenderMode, StrokeGeometry } from "./types";

/** Outline tolerance in canvas pixels: the largest distance between a polyline and its curve. */
export const OUTLINE_TOLERANCE_PX = 0.25;

/**
 * Strokes a slice of the stroke index's reading of a scene (see `StrokeIndexView.prepare`):
 * some 2 ms of the core's in Chromium here, so that the last slice runs little past the time
 * given.
 */
const INDEX_SLICE = 50;

/** Load the module: in the browser from its URL, in Node (tests) from the file's bytes. */
export async function loadCore(source?: BufferSource): Promise<Core> {
  if (source) raw.initSync({ module: source });
  else await init();
  // The document layer reads the format's rules from here, never restating them.
  setFormatRules(wasmCore.formatRules());
  return wasmCore;
}

function errorOf(e: unknown): Error {
  if (e instanceof Error) return e;
  return new Error(String(e));
}

function call<T>(f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw errorOf(e);
  }
}

const json = (scene: SceneDoc): string => JSON.stringify(scene);

export const wasmCore: Core = {
  formatRules(): FormatRules {
    return JSON.parse(raw.formatRules()) as FormatRules;
  },

  normalizeScene(text: string): SceneDoc {
    return JSON.parse(call(() => raw.normalizeScene(text))) as SceneDoc;
  },

  sceneText(scene: SceneDoc): string {
    return call(() => raw.sceneText(json(scene)));
  },

  geometry(scene: SceneDoc): StrokeGeometry[] {
    const g = call(() => raw.sceneGeometry(json(scene), OUTLINE_TOLERANCE_PX));
    try {
      // All strokes' lines in three copies out of wasm, not nine calls a stroke: each line a
      // view into the packed arrays (see SceneGeometry.packed).
      const lines = g.packed();
      const at = g.packedOffsets();
      const frames = g.packedFrames();
      const line = (k: number) => lines.subarray(at[k]!, at[k + 1]!);
      const out: StrokeGeometry[] = [];
      for (let i = 0; i < g.count(); i++) {
        const k = 5 * i;
        const f = 17 * i;
        out.push({
          id: scene.strokes[i]!.id,
          skeleton: line(k),
          envelopes: [line(k + 1), line(k + 2)],
          caps: [line(k + 3), line(k + 4)],
          meshArea: frames[f + 16]!,
          capFrames: [frames.subarray(f, f + 8), frames.subarray(f + 8, f + 16)],
        });
      }
      return out;
    } finally {
      g.free();
    }
  },

  strokeAt(scene: SceneDoc, x: number, y: number): string | null {
    return call(() => raw.strokeAt(json(scene), x, y, OUTLINE_TOLERANCE_PX)) ?? null;
  },

  capFramePoint(frame: Float64Array, u: number, v: number): { x: number; y: number } {
    const [x, y] = call(() => raw.capFramePoint(frame, u, v));
    return { x: x!, y: y! };
  },

  capFrameCoordinates(frame: Float64Array, x: number, y: number): [number, number] | null {
    const uv = call(() => raw.capFrameCoordinates(frame, x, y));
    return uv ? [uv[0]!, uv[1]!] : null;
  },

  strokeIndex(): StrokeIndexView {
    let index: raw.StrokeIndex | null = null;
    let last: SceneDoc | null = null;
    let ids: string[] = [];
    /** A scene being read in slices (`prepare`): how many of its strokes the core has. */
    let building: { scene: SceneDoc; done: number } | null = null;
    // An edit of a few strokes (a quarter of the scene at most), the others kept in their
    // order, sends only those: `replace` when it replaced strokes in place and kept their
    // parents, else `edit` (strokes added, removed, or given another parent).
    const edited = (scene: SceneDoc): StrokeDiff | null => {
      const diff = index && last ? strokeDiff(last, scene) : null;
      const size = diff ? diff.added.length + diff.removed.length + diff.replaced.length : Infinity;
      return size <= Math.max(1, scene.strokes.length / 4) ? diff : null;
    };
    const applyEdit = (scene: SceneDoc, diff: StrokeDiff) => {
      if (diff.added.length === 0 && diff.removed.length === 0 && diff.replaced.every(([a, b]) => a.parent === b.parent)) {
        const changed = diff.replaced.map(([, s]) => {
          const { parent: _kept, ...alone } = s;
          return alone;
        });
        call(() => index!.replace(json({ ...scene, strokes: changed })));
        return;
      }
      const changed = new Set<StrokeDoc>([...diff.added, ...diff.replaced.map(([, b]) => b)]);
      const strokes: StrokeDoc[] = [];
      const places: number[] = [];
      scene.strokes.forEach((s, i) => {
        if (!changed.has(s)) return;
        const { parent: _parent, ...alone } = s;
        strokes.push(alone);
        places.push(i);
      });
      const { animation: _animation, ...still } = scene;
      const parents = scene.strokes.filter((s) => changed.has(s)).map((s) => s.parent ?? "");
      call(() =>
        index!.edit(
          diff.removed.map((s) => s.id),
          json({ ...still, strokes }),
          Uint32Array.from(places),
          parents,
        ),
      );
    };
    const follow = (scene: SceneDoc) => {
      last = scene;
      ids = scene.strokes.map((s) => s.id);
    };
    const appendSlice = (b: { scene: SceneDoc; done: number }) => {
      const { animation: _animation, ...still } = b.scene;
      const part = b.scene.strokes.slice(b.done, b.done + INDEX_SLICE).map(({ parent: _parent, ...alone }) => alone);
      call(() => index!.append(json({ ...still, strokes: part })));
      b.done += part.length;
    };
    const adopt = (b: { scene: SceneDoc; done: number }) => {
      call(() => index!.adopt(b.scene.strokes.map((s) => s.parent ?? "")));
      building = null;
      follow(b.scene);
    };
    return {
      update(scene: SceneDoc) {
        if (scene === last) return;
        if (building?.scene === scene) {
          while (building.done < scene.strokes.length) appendSlice(building);
          adopt(building);
          return;
        }
        if (building) {
          // Another scene was being read: what was appended is dropped by a full update.
          building = null;
          index?.free();
          index = null;
          last = null;
        }
        const diff = edited(scene);
        if (diff) {
          applyEdit(scene, diff);
        } else {
          const text = json(scene);
          if (index) call(() => index!.update(text));
          else index = call(() => new raw.StrokeIndex(text, OUTLINE_TOLERANCE_PX));
        }
        follow(scene);
      },
      prepare(scene: SceneDoc, timeLeft: () => number): boolean {
        // An edit the index can follow by itself costs little: the next query makes it.
        if (scene === last || (building === null && edited(scene))) return true;
        if (building?.scene !== scene) {
          const { animation: _animation, ...still } = scene;
          // A fresh index, empty until the slices are adopted (queries until then read
          // the scene followed before, through `update`).
          index?.free();
          index = call(() => new raw.StrokeIndex(json({ ...still, strokes: [] }), OUTLINE_TOLERANCE_PX));
          last = null;
          building = { scene, done: 0 };
        }
        const b = building;
        // Another slice only while the time left holds one as long as the last one took.
        let sliceMs = 0;
        while (b.done < scene.strokes.length && timeLeft() > sliceMs) {
          const started = performance.now();
          appendSlice(b);
          sliceMs = performance.now() - started;
        }
        if (b.done < scene.strokes.length || timeLeft() <= 0) return false;
        adopt(b);
        return true;
      },
      strokeAt: (x, y) => index?.strokeAt(x, y) ?? null,
      strokesWithin: (b) => index?.strokesWithin(b.minX, b.minY, b.maxX, b.maxY) ?? [],
      bounds() {
        const flat = index?.bounds() ?? new Float64Array();
        const out: StrokeBounds[] = [];
        for (let i = 0; i < ids.length; i++) {
          const [minX, minY, maxX, maxY] = flat.subarray(4 * i, 4 * i + 4);
          if (Number.isFinite(minX)) out.push({ id: ids[i]!, minX: minX!, minY: minY!, maxX: maxX!, maxY: maxY! });
        }
        return out;
      },
      free() {
        index?.free();
        index = null;
      },
    };
  },

  strokeBounds(scene: SceneDoc): StrokeBounds[] {
    // A stroke that paints nothing keeps the empty box (infinite bounds), as before.
    const empty = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
    return wasmCore.geometry(scene).map((g) => ({ id: g.id, ...(polylineBox([...g.envelopes, ...g.caps]) ?? empty) }));
  },

  deform(scene: SceneDoc, request: DeformRequest): DeformResult {
    return JSON.parse(call(() => raw.deform(json(scene), JSON.stringify(request)))) as DeformResult;
  },

  followParents(before: SceneDoc, after: SceneDoc, ids: readonly string[]): SceneDoc {
    return JSON.parse(call(() => raw.followParents(json(before), json(after), JSON.stringify(ids)))) as SceneDoc;
  },

  insertPoint(scene: SceneDoc, ids: readonly string[], x: number, y: number, maxDistance: number): InsertedPoint | null {
    const out = call(() => raw.insertPoint(json(scene), JSON.stringify(ids), x, y, maxDistance));
    return out === undefined ? null : (JSON.parse(out) as InsertedPoint);
  },

  fitStroke(samples: Float64Array, request: FitRequest): FitResult {
    return JSON.parse(call(() => raw.fitStroke(samples, JSON.stringify(request)))) as FitResult;
  },

  previewStroke(samples: Float64Array, request: FitRequest): StrokeDoc {
    return JSON.parse(call(() => raw.previewStroke(samples, JSON.stringify(request)))) as StrokeDoc;
  },

  render(scene: SceneDoc, mode: RenderMode, scale: number): Picture {
    return wasmCore.renderJson(json(scene), scene.canvas.height, mode, scale);
  },

  renderJson(sceneJson: string, canvasHeight: number, mode: RenderMode, scale: number): Picture {
    const pixels = call(() => raw.render(sceneJson, mode, scale));
    // The core rounds each scaled side to the nearest pixel.
    const height = Math.round(canvasHeight * scale);
    return { pixels, width: pixels.length / 4 / height, height };
  },

  renderFlatWindow(scene: SceneDoc, rect: PixelRect): Picture {
    const pixels = call(() => raw.renderFlatWindow(json(scene), 1, rect.x, rect.y, rect.width, rect.height));
    return { pixels, width: rect.width, height: rect.height };
  },

  flatEdit(scene: SceneDoc, changed: readonly string[], window: PixelRect): FlatEditView {
    // Without the animation: its tracks may name strokes left out.
    const { animation: _animation, ...still } = scene;
    const session = call(() => new raw.FlatEdit(json(still), [...changed], 1, window.x, window.y, window.width, window.height));
    return {
      window: { ...window },
      render(strokes, rect) {
        const pixels = call(() => session.render(json({ ...still, strokes: [...strokes] }), rect.x, rect.y, rect.width, rect.height));
        return { rect: { x: session.x, y: session.y, width: session.width, height: session.height }, pixels };
      },
      free: () => session.free(),
    };
  },

  diffusion(scene: SceneDoc, scale: number): DiffusionView {
    let text = json(scene);
    const session = call(() => new raw.DiffusionSession(text, scale));
    return {
      width: session.width(),
      height: session.height(),
      scale,
      update(next: SceneDoc) {
        // The scene it has (a switch to the view after its solve ahead) keeps its solve; the
        // text compared saves the core's parse of it, some ms for a thousand strokes.
        const nextText = json(next);
        if (nextText === text) return;
        call(() => session.update(nextText));
        text = nextText;
      },
      iterate(maxIterations: number): boolean {
        return call(() => session.step(maxIterations));
      },
      pixels(): Uint8ClampedArray {
        return call(() => session.pixels());
      },
      build() {
        call(() => session.build());
      },
      buildSome: (strokes: number) => call(() => session.buildSome(strokes)),
      share(channels: number) {
        session.solveChannels(channels);
      },
      channelCount: () => session.channelCount(),
      channel: (channel: number) => call(() => session.channel(channel)),
      adopt(channel: number, plane: Float32Array, converged: boolean) {
        call(() => session.adopt(channel, plane, converged));
      },
      free() {
        session.free();
      },
    };
  },

  sceneFromSvg(svg: string): SceneDoc {
    return JSON.parse(call(() => raw.sceneFromSvg(svg))) as SceneDoc;
  },

  svg(scene: SceneDoc): string {
    return call(() => raw.exportSvg(json(scene)));
  },

  png(scene: SceneDoc, mode: RenderMode): Uint8Array {
    return call(() => raw.exportPng(json(scene), mode));
  },

  sceneAt(scene: SceneDoc, time: number): SceneDoc {
    return JSON.parse(call(() => raw.sceneAt(json(scene), time))) as SceneDoc;
  },

  factorsAt(scene: SceneDoc, time: number): Float64Array {
    return call(() => raw.factorsAt(json(scene), time));
  },

  frameTimes(scene: SceneDoc): Float64Array {
    return call(() => raw.frameTimes(json(scene)));
  },

  exportAnimation(scene: SceneDoc, format: "gif" | "apng", mode: RenderMode): Uint8Array {
    return call(() => raw.exportAnimation(json(scene), format, mode));
  },
};
