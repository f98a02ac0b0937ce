/**
 * The document: plain JSON records in the scene file format (docs/FORMAT.md), the same files the
 * CLI reads and writes. The editor never validates geometry itself; a file from outside goes
 * through the core (`normalizeScene`) before it becomes a document.
 *
 * Coordinates are canvas pixels, y pointing down. Index 0 of every pair is side 1: on the left
 * when walking from the first control point to the last, as seen on screen.
 */

import type { AnimationDoc } from "./animation";

/** A colour as `#rrggbb` or `#rrggbbaa`. */
export type Hex = string;

export type Pair<T> = [T, T];

export interface PointDoc {
  x: number;
  y: number;
  /** Radii of side 1 and side 2, in pixels. */
  r: Pair<number>;
  /** Inner colours of side 1 and side 2. */
  color: Pair<Hex>;
  /** Outer colours (for diffusion); `null` = none, the default. */
  outer?: Pair<Hex | null>;
}

export type CapShape = "round" | "flat" | "point" | "custom";

export type CapDoc =
  | { shape: "round" }
  | { shape: "flat" }
  | { shape: "point"; length?: number }
  | { shape: "custom"; points: Array<Pair<number>> };

export type ColorMode = "linear" | "radial";
export type OutlineMode = "exact" | "offset";

export interface StrokeDoc {
  id: string;
  degree: number;
  colorMode?: ColorMode;
  outlineMode?: OutlineMode;
  caps?: { start: CapDoc; end: CapDoc };
  points: PointDoc[];
  /** The id of the stroke this one is a marking inside of. */
  parent?: string;
  /** Not drawn (kept in the file); written only when true. */
  hidden?: boolean;
  /** Canvas clicks, bands and moves leave it alone; written only when true. */
  locked?: boolean;
}

export interface CanvasDoc {
  width: number;
  height: number;
  background?: Hex;
  diffusion?: "strokes" | "canvas";
}

export interface SceneDoc {
  format: "xbsc";
  /** 1, or 2 with an animation (the core writes 2). */
  version: 1 | 2;
  canvas: CanvasDoc;
  strokes: StrokeDoc[];
  /** Keys on a timeline (version 2; docs/FORMAT.md, "Animation"). */
  animation?: AnimationDoc;
}

/**
 * The format's rules, as the core states them (`formatRules` of the wasm facade, from the
 * constants of crates/xbsc/src/scene.rs); set once at start-up, never restated here.
 */
export interface FormatRules {
  minDegree: number;
  maxDegree: number;
  defaultDegree: number;
  /** `minimumPoints[d]`: the fewest control points of a stroke of degree d. */
  minimumPoints: number[];
  maxCoordinate: number;
  maxRadius: number;
  maxCanvasSize: number;
  maxCapLength: number;
  /** The largest |u| and |v| of a custom cap's point (end radii). */
  maxCapCoordinate: number;
  /** A pointed cap's `length` when the file gives none. */
  pointCapLength: number;
  defaultCaps: { start: "round" | "flat"; end: "round" | "flat" };
  defaultColorMode: ColorMode;
  defaultOutlineMode: OutlineMode;
}

let rules: FormatRules | null = null;

export function setFormatRules(next: FormatRules): void {
  rules = next;
}

/** The format's rules; the core must have been loaded (`setFormatRules`). */
export function formatRules(): FormatRules {
  if (!rules) throw new Error("the format's rules are read from the core at start-up, and the core is not loaded yet");
  return rules;
}

/** The fewest control points a stroke of `degree` may have (Infinity outside the range). */
export function minimumPoints(degree: number): number {
  return formatRules().minimumPoints[degree] ?? Number.POSITIVE_INFINITY;
}

/** The caps of a stroke that gives none. */
export function defaultCaps(): { start: CapDoc; end: CapDoc } {
  const { start, end } = formatRules().defaultCaps;
  return { start: { shape: start }, end: { shape: end } };
}

export function emptyScene(width = 700, height = 700): SceneDoc {
  return { format: "xbsc", version: 1, canvas: { width, height, background: "#ffffff" }, strokes: [] };
}

/** A cap as the side panel names it, with the format's default point length. */
export function capOfShape(shape: CapShape, previous?: CapDoc): CapDoc {
  if (previous && previous.shape === shape) return previous;
  switch (shape) {
    case "round":
      return { shape: "round" };
    case "flat":
      return { shape: "flat" };
    case "point":
      return { shape: "point", length: formatRules().pointCapLength };
    case "custom":
      // A bulge, in the end's local frame (docs/FORMAT.md): u along the outward tangent in mean
      // end radii, v toward side 1 in that side's end radius.
      return {
        shape: "custom",
        points: [
          [1.2, 1.4],
          [2.2, 0],
          [1.2, -1.4],
        ],
      };
  }
}

export function strokeCaps(stroke: StrokeDoc): { start: CapDoc; end: CapDoc } {
  return stroke.caps ?? defaultCaps();
}

/** The first id of the form `s<n>` that the scene does not use yet. */
export function freshStrokeId(scene: SceneDoc): string {
  const used = new Set(scene.strokes.map((s) => s.id));
  for (let n = scene.strokes.length + 1; ; n++) {
    const id = `s${n}`;
    if (!used.has(id)) return id;
  }
}

/** Deep copy through JSON: documents are plain data. */
export function cloneScene(scene: SceneDoc): SceneDoc {
  return JSON.parse(JSON.stringify(scene)) as SceneDoc;
}

/**
 * A radius typed into a field: the number, or why it is none (empty, not a number, negative,
 * above the format's largest radius). Nothing is clamped or kept silently.
 */
export function parseRadius(text: string): { ok: true; value: number } | { ok: false; message: string } {
  const t = text.trim();
  const max = formatRules().maxRadius;
  if (t === "") return { ok: false, message: `is empty: enter a radius from 0 to ${max} px` };
  const v = Number(t);
  if (!Number.isFinite(v)) return { ok: false, message: `"${t}" is not a number: enter a radius from 0 to ${max} px` };
  if (v < 0) return { ok: false, message: `${t} is negative: a radius is from 0 to ${max} px` };
  if (v > max) return { ok: false, message: `${t} is above the format's largest radius, ${max} px` };
  return { ok: true, value: v };
}

/** `#rrggbb` and an alpha in [0, 1] as the format's colour: `#rrggbb` when opaque, else `#rrggbbaa`. */
export function withAlpha(rgb: Hex, alpha: number): Hex {
  const base = /^#[0-9a-fA-F]{6}/.test(rgb) ? rgb.slice(0, 7).toLowerCase() : "#000000";
  const a = Math.round(Math.min(1, Math.max(0, Number.isFinite(alpha) ? alpha : 1)) * 255);
  return a === 255 ? base : `${base}${a.toString(16).padStart(2, "0")}`;
}

/** The alpha of a format colour, in [0, 1] (1 for `#rrggbb`). */
export function alphaOf(hex: Hex): number {
  const m = /^#[0-9a-fA-F]{6}([0-9a-fA-F]{2})$/.exec(hex);
  return m ? parseInt(m[1]!, 16) / 255 : 1;
}

/** Each stroke record's JSON text: records are immutable, so an unchanged stroke is not written again. */
const strokeText = new WeakMap<StrokeDoc, string>();
/**
 * `JSON.stringify(scene)`, with each stroke's text kept from the last time: after an edit of one
 * stroke of ten thousand, one stroke's JSON is written and the others' joined (the autosave, and
 * the scene sent to the flat picture's worker).
 */
export function sceneJson(scene: SceneDoc): string {
  const { strokes, ...rest } = scene;
  const texts = strokes.map((s) => {
    let t = strokeText.get(s);
    if (t === undefined) {
      t = JSON.stringify(s);
      strokeText.set(s, t);
    }
    return t;
  });
  const head = JSON.stringify(rest);
  return `${head.slice(0, -1)}${head.length > 2 ? "," : ""}"strokes":[${texts.join(",")}]}`;
}
