/**
 * What the editor asks of the core. The only implementation is the WebAssembly module
 * (`src/core/wasm.ts`); tests of the pure state layer may pass a small stand-in for the one or
 * two calls they exercise. The editor computes no geometry of its own.
 */
import type { FormatRules, SceneDoc, StrokeDoc } from "../doc/scene";

/** Polylines as flat `[x0, y0, x1, y1, ...]` arrays, canvas pixels. */
export interface StrokeGeometry {
  id: string;
  skeleton: Float64Array;
  /** Envelope of side 1 and of side 2, from the start of the skeleton to its end. */
  envelopes: [Float64Array, Float64Array];
  /** The start cap and the end cap, each from side 1's envelope end to side 2's. */
  caps: [Float64Array, Float64Array];
  /** Area of the stroke's triangle mesh, caps included (the paper's area), px². */
  meshArea: number;
  /** The start and end caps' local frames, `[cx, cy, Ux, Uy, Vx, Vy, r1, r2]` (xbsc::CapFrame). */
  capFrames: [Float64Array, Float64Array];
}

export interface StrokeBounds {
  id: string;
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

/**
 * The core's spatial index over the strokes' painted regions. `update` rebuilds only the
 * strokes that changed; free it when done.
 */
export interface StrokeIndexView {
  update(scene: SceneDoc): void;
  /**
   * Work toward following `scene` while `timeLeft()` (ms) is positive, a slice of strokes at a
   * time: true once no more such work is needed (the index follows the scene, or `update` will
   * bring it there cheaply); `update` finishes what is left.
   */
  prepare(scene: SceneDoc, timeLeft: () => number): boolean;
  /** The topmost stroke (in paint order) whose painted region holds (x, y), or null. */
  strokeAt(x: number, y: number): string | null;
  /** The strokes whose painted bounding box lies wholly inside the band, in scene order. */
  strokesWithin(band: { minX: number; minY: number; maxX: number; maxY: number }): string[];
  /** Each stroke's painted bounding box (strokes that paint nothing left out). */
  bounds(): StrokeBounds[];
  free(): void;
}

export interface InsertedPoint {
  /** The stroke that got the point, and the point's index in it. */
  id: string;
  index: number;
  /** The skeleton parameter where it went in. */
  t: number;
  scene: SceneDoc;
}

export interface DeformRequest {
  strokeIds: string[];
  /** Scale along the axis: < 1 squashes, > 1 stretches. */
  factor: number;
  /** Axis in degrees from +x toward +y (0 horizontal, 90 vertical; clockwise on screen). */
  axisDegrees: number;
  method: "exact" | "annealing";
  /** What the squash does to the shape first (the core's `SquashMode`; classic by default). */
  mode?: "classic" | "skeleton";
  /** Annealing: how many iterations. */
  iterations: number;
  /** Annealing: the largest change of a radius per iteration, as a fraction of the mean free radius. */
  rate: number;
  /** Radii kept as they are: `[strokeId, pointIndex, side]` (side 0 or 1). */
  lockedRadii: Array<[string, number, 0 | 1]>;
  /** Control points left where they are: `[strokeId, pointIndex]`. */
  fixedPoints: Array<[string, number]>;
  seed: number;
}

export interface DeformResult {
  scene: SceneDoc;
  /** Per deformed stroke, mesh area before and after, px². */
  areas: Array<{ id: string; before: number; after: number }>;
}

/** The core's names for its picture modes. */
export type RenderMode = "outline" | "flat" | "diffuse";

export interface Picture {
  /** RGBA8, straight alpha, row-major from the top-left. */
  pixels: Uint8ClampedArray;
  width: number;
  height: number;
}

export interface DiffusionView {
  /**
   * Replace the scene; the solver keeps its current image as the starting guess. The scene it
   * has already keeps its solve and picture.
   */
  update(scene: SceneDoc): void;
  /**
   * Run at most `maxIterations` solver iterations (each a conjugate-gradient step preconditioned
   * by one multigrid W-cycle); true once converged. The first call after an update re-solves
   * only the free regions the change touches, when the last solve converged.
   */
  iterate(maxIterations: number): boolean;
  /** Build the problem the next `iterate` solves (the strokes' rasters and constraints) now. */
  build(): void;
  /**
   * `build` a part at a time: at most `strokes` strokes rasterised or drawn (those unchanged
   * since the last problem do not count); true once the problem is built. The next
   * `buildSome`, `build` or `iterate` goes on from there.
   */
  buildSome(strokes: number): boolean;
  /** RGBA pixels of the last iteration's solution, width × height × 4 (composed on the first call after it). */
  pixels(): Uint8ClampedArray;
  /**
   * Solve only the channels `channels` (bit c for channel c) from the next iteration on:
   * another view of the same scene solves the rest, and each adopts the other's (`channel`,
   * `adopt`), which leaves both as one view solving every channel would be, to the bit.
   */
  share(channels: number): void;
  /** The channel count of the last iteration's solution (3, or 4 with translucent colours; 0: none). */
  channelCount(): number;
  /** Channel `channel` of the last iteration's solution, a value a pixel of the solved domain. */
  channel(channel: number): Float32Array;
  /** Put another view's `channel` of the same iteration into the solution, with whether that one converged. */
  adopt(channel: number, plane: Float32Array, converged: boolean): void;
  readonly width: number;
  readonly height: number;
  readonly scale: number;
  free(): void;
}

/** Numbers a pen sample takes in the flat `Float64Array` of `fitStroke`: x, y, pressure, tiltX, tiltY, time (NaN where not given). */
export const SAMPLE_STRIDE = 6;

/** How the Pen tool's samples become a stroke (`xbsc::fit`; docs/FORMAT.md, "Samples files"). */
export interface FitRequest {
  /** Largest distance from a sample to the skeleton (and of a radius from its target), px. */
  tolerance: number;
  degree: number;
  /** [MIN, MAX]: the full width r1 + r2 at pressure 0 and 1, px. */
  width: [number, number];
  /** G in MIN + (MAX − MIN) · pressure^G. */
  gamma: number;
  /** The pen's pressure, simulated from speed (a mouse), or a constant width. */
  pressure: "pen" | "speed" | "none";
  /** Taper length at each end, px; null for the mode's default (0 for pen, 20 otherwise). */
  taper: number | null;
  /** Inner colours of side 1 and side 2. */
  colors: [string, string];
  /** The new stroke's id. */
  id: string;
}

export interface FitStats {
  samples: number;
  controlPoints: number;
  maxErrorPx: number;
  rmsErrorPx: number;
  maxRadiusErrorPx: number;
  toleranceMet: boolean;
  /** The samples were a tap: the stroke is a dot. */
  dot: boolean;
}

export interface FitResult {
  stroke: StrokeDoc;
  stats: FitStats;
}

/** A rectangle of whole output pixels. */
export interface PixelRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/**
 * The flat picture while a few strokes change again and again (the core's `FlatEdit`: what the
 * strokes below and above them lay is kept tile by tile). Free it when the edit is over.
 */
export interface FlatEditView {
  /** The window it was made for (output pixels). */
  readonly window: PixelRect;
  /**
   * Put the new versions of changed strokes in place and give the picture of the whole tiles
   * that meet `rect` (which lies in the window): where it lies, and its RGBA pixels.
   */
  render(strokes: readonly StrokeDoc[], rect: PixelRect): { rect: PixelRect; pixels: Uint8ClampedArray };
  free(): void;
}

export interface Core {
  /** The format's rules (degree range, fewest points per degree, bounds, defaults). */
  formatRules(): FormatRules;
  /** Parse and validate a scene file; throws an Error with the core's field-named message. */
  normalizeScene(json: string): SceneDoc;
  /** The scene checked and written by the core as a scene file (pretty JSON, as the CLI writes). */
  sceneText(scene: SceneDoc): string;
  geometry(scene: SceneDoc): StrokeGeometry[];
  /** The topmost stroke (in paint order) whose painted region holds (x, y), or null. */
  strokeAt(scene: SceneDoc, x: number, y: number): string | null;
  /** A spatial index of a scene's strokes (the core's R-tree), kept up to date by `update`. */
  strokeIndex(): StrokeIndexView;
  /** The canvas point of a custom cap's point (u, v) in a cap frame (`StrokeGeometry.capFrames`). */
  capFramePoint(frame: Float64Array, u: number, v: number): { x: number; y: number };
  /** The (u, v) of canvas point (x, y) in a cap frame; null where an end radius is zero. */
  capFrameCoordinates(frame: Float64Array, x: number, y: number): [number, number] | null;
  /** The bounding box of each stroke's painted region (outline and caps), canvas pixels. */
  strokeBounds(scene: SceneDoc): StrokeBounds[];
  deform(scene: SceneDoc, request: DeformRequest): DeformResult;
  /**
   * The markings `ids` of `after`, bound to their parents as in `before` and placed on them as
   * in `after` (the core's marking binding, as a deformation uses it); the rest of `after` as
   * it is. A marking whose parent did not change gets its record in `before` back.
   */
  followParents(before: SceneDoc, after: SceneDoc, ids: readonly string[]): SceneDoc;
  /**
   * Insert a control point into the stroke among `ids` whose skeleton passes nearest (x, y),
   * within `maxDistance` px, changing the stroke as little as possible (the core's
   * least-squares rule, `xbsc::insert_point`); null when no skeleton is that near.
   */
  insertPoint(scene: SceneDoc, ids: readonly string[], x: number, y: number, maxDistance: number): InsertedPoint | null;
  /** Fit pen samples (SAMPLE_STRIDE numbers each) into one stroke: the pen-up fit. */
  fitStroke(samples: Float64Array, request: FitRequest): FitResult;
  /** The cheap stroke to draw while the pen moves (a polyline stroke through the samples). */
  previewStroke(samples: Float64Array, request: FitRequest): StrokeDoc;
  /** The scene's picture at `scale` output pixels per canvas pixel (sides rounded). */
  render(scene: SceneDoc, mode: RenderMode, scale: number): Picture;
  /**
   * `render` of a scene given as its JSON text (`sceneJson`), whose canvas is `height` px tall:
   * what the flat picture's worker is sent, handed to the core without being parsed and written
   * again on the way.
   */
  renderJson(sceneJson: string, height: number, mode: RenderMode, scale: number): Picture;
  /** The pixels `rect` of the scene's flat picture at one output pixel per canvas pixel, to the bit. */
  renderFlatWindow(scene: SceneDoc, rect: PixelRect): Picture;
  /**
   * A flat edit session at one output pixel per canvas pixel over `window`, for `scene`'s
   * strokes (those that reach the window; the others are taken to lay nothing there), the
   * strokes `changed` about to change.
   */
  flatEdit(scene: SceneDoc, changed: readonly string[], window: PixelRect): FlatEditView;
  /** A live diffused view at `scale` output pixels per canvas pixel; free it when done. */
  diffusion(scene: SceneDoc, scale: number): DiffusionView;
  svg(scene: SceneDoc): string;
  /** The scene an exported SVG carries (the core's SVG reader, as `xbsc render` uses it). */
  sceneFromSvg(svg: string): SceneDoc;
  png(scene: SceneDoc, mode: RenderMode): Uint8Array;
  /**
   * The scene at `time` seconds, without its animation (the core's `scene_at`, as
   * `xbsc animate` renders it); a scene without an animation comes back as it is.
   */
  sceneAt(scene: SceneDoc, time: number): SceneDoc;
  /** The factor of each deformation track at `time`, in their order in the file. */
  factorsAt(scene: SceneDoc, time: number): Float64Array;
  /** The times of the animation's frames, seconds (docs/FORMAT.md, "Frames"); empty without one. */
  frameTimes(scene: SceneDoc): Float64Array;
  /**
   * Every frame of the animation rendered in `mode` at one pixel per canvas pixel, as an animated
   * image file: `"gif"` or `"apng"` (the encoders `xbsc animate` writes with).
   */
  exportAnimation(scene: SceneDoc, format: "gif" | "apng", mode: RenderMode): Uint8Array;
}
