/**
 * Stroke geometry from the core, cached per stroke record. Records are immutable, so an
 * unchanged stroke keeps its object and its geometry: dragging one point recomputes one stroke.
 */
import type { SceneDoc, StrokeDoc } from "../doc/scene";
import type { Core, StrokeGeometry } from "../core/types";
import { messageOf } from "../util/errors";

export class GeometryCache {
  private readonly byStroke = new WeakMap<StrokeDoc, StrokeGeometry | Error>();

  constructor(private readonly core: Pick<Core, "geometry">) {}

  /**
   * Compute the geometry of those of `strokes` not cached yet in one call of the core (a scene
   * of a thousand strokes opens with one call, not a thousand). When the core refuses the batch,
   * nothing is cached here: `get` then asks stroke by stroke and keeps each one's own error.
   */
  prefetch(scene: SceneDoc, strokes: readonly StrokeDoc[]): void {
    const missing = strokes.filter((s) => !this.byStroke.has(s));
    if (missing.length < 2) return;
    let geometry: StrokeGeometry[];
    try {
      // Alone: a stroke's geometry does not depend on its parent (which may not be in the batch).
      // Without the animation too: its tracks may name strokes outside the batch.
      const { animation: _animation, ...still } = scene;
      geometry = this.core.geometry({ ...still, strokes: missing.map(({ parent: _parent, ...alone }) => alone) });
    } catch {
      return;
    }
    if (geometry.length !== missing.length) return;
    missing.forEach((s, i) => this.byStroke.set(s, geometry[i]!));
  }

  /** Geometry of the stroke, or the core's error for it. */
  get(scene: SceneDoc, stroke: StrokeDoc): StrokeGeometry | Error {
    const cached = this.byStroke.get(stroke);
    if (cached) return cached;
    let result: StrokeGeometry | Error;
    try {
      // Alone in a scene of its own: a stroke's geometry does not depend on its parent.
      // Its animation is left out too, as its tracks may name other strokes.
      const { parent: _parent, ...alone } = stroke;
      const { animation: _animation, ...still } = scene;
      const geometry = this.core.geometry({ ...still, strokes: [alone] })[0];
      result = geometry ?? new Error(`stroke ${stroke.id}: the core returned no geometry`);
    } catch (e) {
      // The core named the stroke as the only one of its scene: give its place in this one.
      const index = scene.strokes.indexOf(stroke);
      const message = messageOf(e).replace(/^strokes\[0\]/gm, `strokes[${index}]`);
      result = new Error(message);
    }
    this.byStroke.set(stroke, result);
    return result;
  }
}
