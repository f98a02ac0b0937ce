/**
 * Freehand drawing's settings and samples, for the Pen tool: the side panel's values, the
 * request the core's fit takes (`xbsc::fit`, docs/FORMAT.md "Samples files"), and the samples
 * as the flat array the core reads. The fitting itself is the core's.
 */
import { SAMPLE_STRIDE, type FitRequest } from "../core/types";
import { formatRules, type Pair } from "../doc/scene";
import type { PenSample } from "./tools/tool";

/** Where the width comes from: "auto" is the pen's pressure for a pen, speed for a mouse or a finger. */
export type PenPressure = "auto" | "pen" | "speed" | "none";

export interface PenSettings {
  /** Largest distance from a sample to the skeleton, px. */
  tolerance: number;
  /** [MIN, MAX] full width (both radii) at pressure 0 and 1, px. */
  width: Pair<number>;
  pressure: PenPressure;
  /** Taper length at each end, px; null for the default (0 with pen pressure, 20 otherwise). */
  taper: number | null;
}

export const DEFAULT_PEN_SETTINGS: PenSettings = { tolerance: 1, width: [2, 16], pressure: "auto", taper: null };

/** The widest a pen stroke may be, px (a radius of the format is at most 100 000). */
export const MAX_PEN_WIDTH = 2000;

/** Why `s` cannot be used, or null. */
export function checkPenSettings(s: PenSettings): string | null {
  if (!(Number.isFinite(s.tolerance) && s.tolerance >= 0.05 && s.tolerance <= 50)) {
    return `Pen tolerance must be from 0.05 to 50 px, not ${s.tolerance}`;
  }
  const [min, max] = s.width;
  if (!(Number.isFinite(min) && Number.isFinite(max) && min >= 0 && max > 0 && min <= max && max <= MAX_PEN_WIDTH)) {
    return `Pen width must be MIN to MAX with 0 <= MIN <= MAX <= ${MAX_PEN_WIDTH} px and MAX > 0, not ${min} to ${max}`;
  }
  if (s.taper !== null && !(Number.isFinite(s.taper) && s.taper >= 0)) {
    return `Pen taper must be a length of 0 px or more, not ${s.taper}`;
  }
  return null;
}

/** The core's request for samples from a pointer of `pointerType`. */
export function fitRequest(s: PenSettings, pointerType: string, colors: Pair<string>, id: string): FitRequest {
  const pressure = s.pressure === "auto" ? (pointerType === "pen" ? "pen" : "speed") : s.pressure;
  return {
    tolerance: s.tolerance,
    degree: formatRules().defaultDegree,
    width: [s.width[0], s.width[1]],
    gamma: 1,
    pressure,
    taper: s.taper,
    colors: [colors[0], colors[1]],
    id,
  };
}

/**
 * The samples of one stroke, growing as the pointer moves, in the core's flat layout
 * (x, y, pressure, tiltX, tiltY, time; NaN where not given). Pressure and tilt are kept from a
 * pen only: a mouse reports a constant 0.5 while pressed, and a finger's pressure is not a pen's.
 */
export class SampleBuffer {
  private data = new Float64Array(SAMPLE_STRIDE * 256);
  private count = 0;
  private lastTime = -Infinity;

  constructor(private readonly pen: boolean) {}

  get length(): number {
    return this.count;
  }

  push(s: PenSample): void {
    if (!Number.isFinite(s.x) || !Number.isFinite(s.y)) return;
    if (this.count * SAMPLE_STRIDE === this.data.length) {
      const grown = new Float64Array(this.data.length * 2);
      grown.set(this.data);
      this.data = grown;
    }
    const given = (v: number | undefined) => (this.pen && v !== undefined && Number.isFinite(v) ? v : NaN);
    // Event times never go backwards in a browser, but a coalesced list and its event may
    // round differently: hold the clock at the last time rather than have the core refuse it.
    let time = NaN;
    if (s.time !== undefined && Number.isFinite(s.time)) {
      time = Math.max(s.time, this.lastTime);
      this.lastTime = time;
    }
    this.data.set([s.x, s.y, given(s.pressure), given(s.tiltX), given(s.tiltY), time], this.count * SAMPLE_STRIDE);
    this.count++;
  }

  /** The samples so far (a view: copy before keeping it past the next push). */
  samples(): Float64Array {
    return this.data.subarray(0, this.count * SAMPLE_STRIDE);
  }
}
