/**
 * Draws the editor onto a <canvas>: the workspace, the scene's canvas with its background colour
 * and tracing image, the picture of the current view, and the construction overlay (paper
 * Fig. 8: white skeleton, envelopes in green and purple, caps in red, control points with their
 * two radius circles). All curves come from the core through the geometry cache.
 */
import type { Editor, PointAttributes } from "../editor/editor";
import type { PointDoc, SceneDoc } from "../doc/scene";
import type { Core, DiffusionView } from "../core/types";
import { GeometryCache } from "./geometryCache";
import { messageOf } from "../util/errors";
import { handlesShown } from "../editor/hit";
import { CORNER_HANDLE_PX, handlePositions } from "../editor/transformHandles";

export const ENVELOPE_COLORS = ["#00e676", "#b040ff"] as const;
export const SKELETON_COLOR = "#ffffff";
export const CAP_COLOR = "#ff3030";
const WORKSPACE_COLOR = "#3a3d42";
/** The onion skin's previous and next frames. */
export const ONION_COLORS = ["#ff7043", "#4fc3f7"] as const;

export interface BackgroundImage {
  image: CanvasImageSource & { width: number; height: number };
  name: string;
  opacity: number;
}

/** Time budget of the diffusion solver per animation frame, ms. */
const DIFFUSION_BUDGET_MS = 12;
/**
 * While the user edits (a drag, or within `SETTLE_MS` of the last change) the flat and
 * diffused pictures are computed at a reduced scale of about this many output pixels, so they
 * keep up with the pointer; then again at full resolution. The cost of both is about
 * proportional to the pixel count.
 */
const PREVIEW_PIXELS = 240 * 240;
const SETTLE_MS = 250;

export class Stage {
  readonly geometry: GeometryCache;
  background: BackgroundImage | null = null;
  /** Frame times (ms, from input to drawn) of the last frames, for the e2e measurement. */
  readonly frameTimes: number[] = [];
  /** For each edit the diffused view showed: ms from the edit to its first diffused picture. */
  readonly diffusionLatencies: number[] = [];

  private readonly ctx: CanvasRenderingContext2D;
  private readonly picture: HTMLCanvasElement;
  /** What the picture canvas holds: mode, revision and scale it was made for. */
  private pictureKey = "";
  private pictureMode: string | null = null;
  private lastRevision = -1;
  private reportedError: Error | null = null;
  /** The revision whose diffused picture is on screen. */
  private shownRevision = -1;
  private lastChange = 0;
  private settleTimer: ReturnType<typeof setTimeout> | null = null;
  private diffusion: DiffusionView | null = null;
  private diffusionScene: SceneDoc | null = null;
  private diffusionConverged = false;
  private dirty = true;
  private dirtySince = 0;
  private frame = 0;
  /** Neighbouring frames of the animation, drawn faintly (the timeline's onion skin). */
  private onion: SceneDoc[] = [];
  onError: (message: string) => void = () => {};

  constructor(
    readonly canvas: HTMLCanvasElement,
    private readonly editor: Editor,
    private readonly core: Core,
  ) {
    const ctx = canvas.getContext("2d");
    if (!ctx) throw new Error("This browser gives no 2D canvas context");
    this.ctx = ctx;
    this.picture = document.createElement("canvas");
    this.geometry = new GeometryCache(core);
    editor.subscribe(() => {
      if (editor.revision !== this.lastRevision) {
        this.lastRevision = editor.revision;
        this.lastChange = performance.now();
        // Once the edits stop, draw the pictures again at full resolution.
        if (this.settleTimer) clearTimeout(this.settleTimer);
        this.settleTimer = setTimeout(() => {
          this.settleTimer = null;
          this.invalidate();
        }, SETTLE_MS + 10);
      }
      this.invalidate();
    });
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  /** Show `frames` faintly under the construction lines (none: no onion skin). */
  setOnion(frames: SceneDoc[]): void {
    if (frames.length === 0 && this.onion.length === 0) return;
    this.onion = frames;
    this.invalidate();
  }

  /** Whether the diffused picture has converged, at full resolution, for the current scene. */
  get diffusionSettled(): boolean {
    return (
      this.editor.view !== "diffused" ||
      (this.diffusionConverged && this.diffusionScene === this.editor.visibleScene && this.diffusion?.scale === 1)
    );
  }

  /** The scale the pictures are made at now: reduced while the user edits. */
  private pictureScale(): number {
    // Only a gesture in progress (a drag whose pointer moved within SETTLE_MS) keeps the
    // preview scale: once it ends, or the pointer rests, the full-resolution picture follows.
    const editing = this.editor.inGesture && performance.now() - this.lastChange < SETTLE_MS;
    if (!editing) return 1;
    const { width, height } = this.editor.visibleScene.canvas;
    return Math.min(1, Math.sqrt(PREVIEW_PIXELS / (width * height)));
  }

  /** Whether the diffused picture on screen was solved for the current scene (maybe not converged). */
  get diffusionCurrent(): boolean {
    return this.editor.view === "diffused" && this.pictureMode === "diffused" && this.diffusionScene === this.editor.visibleScene;
  }

  invalidate(): void {
    if (!this.dirty) this.dirtySince = performance.now();
    this.dirty = true;
    if (!this.frame) this.frame = requestAnimationFrame(() => this.tick());
  }

  private resize(): void {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    this.invalidate();
  }

  private tick(): void {
    this.frame = 0;
    let again = false;
    if (this.editor.view === "diffused") again = this.stepDiffusion();
    if (this.dirty || again) {
      const started = this.dirtySince;
      this.dirty = false;
      this.draw();
      if (started) {
        this.frameTimes.push(performance.now() - started);
        if (this.frameTimes.length > 600) this.frameTimes.shift();
      }
      this.dirtySince = 0;
    }
    if (again) this.frame = requestAnimationFrame(() => this.tick());
  }

  /** Advance the warm-started solver; true while it has more to do. */
  private stepDiffusion(): boolean {
    const scene = this.editor.visibleScene;
    const scale = this.pictureScale();
    try {
      const { width, height } = scene.canvas;
      const fits =
        this.diffusion !== null &&
        this.diffusion.scale === scale &&
        this.diffusion.width === Math.round(width * scale) &&
        this.diffusion.height === Math.round(height * scale);
      if (!fits) {
        // A new size starts cold; the old picture stays on screen until the first step.
        this.diffusion?.free();
        this.diffusion = this.core.diffusion(scene, scale);
        this.diffusionScene = scene;
        this.diffusionConverged = false;
      } else if (this.diffusionScene !== scene) {
        this.diffusion?.update(scene);
        this.diffusionScene = scene;
        this.diffusionConverged = false;
      }
      const view = this.diffusion;
      if (!view || this.diffusionConverged) return false;
      const fresh = this.shownRevision !== this.editor.revision;
      this.diffusionConverged = view.step(DIFFUSION_BUDGET_MS);
      this.putPicture(view.pixels(), view.width, view.height);
      if (fresh) {
        this.shownRevision = this.editor.revision;
        this.diffusionLatencies.push(performance.now() - this.lastChange);
        if (this.diffusionLatencies.length > 600) this.diffusionLatencies.shift();
      }
      this.pictureMode = "diffused";
      this.pictureKey = "";
      return !this.diffusionConverged;
    } catch (e) {
      this.onError(messageOf(e));
      this.releaseDiffusion();
      return false;
    }
  }

  /** Drop the solver (its memory is the canvas size times a few floats). */
  releaseDiffusion(): void {
    this.diffusion?.free();
    this.diffusion = null;
    this.diffusionScene = null;
  }

  private putPicture(pixels: Uint8ClampedArray, width: number, height: number): void {
    if (this.picture.width !== width || this.picture.height !== height) {
      this.picture.width = width;
      this.picture.height = height;
    }
    const ctx = this.picture.getContext("2d");
    if (!ctx) return;
    ctx.putImageData(new ImageData(new Uint8ClampedArray(pixels), width, height), 0, 0);
  }

  private ensureFlatPicture(): boolean {
    const editor = this.editor;
    const scale = this.pictureScale();
    const key = `flat ${editor.revision} ${scale}`;
    if (this.pictureKey === key) return true;
    try {
      const picture = this.core.render(editor.visibleScene, "flat", scale);
      this.putPicture(picture.pixels, picture.width, picture.height);
      this.pictureMode = "flat";
      this.pictureKey = key;
      return true;
    } catch (e) {
      this.onError(messageOf(e));
      return false;
    }
  }

  draw(): void {
    const { ctx, editor } = this;
    const dpr = window.devicePixelRatio || 1;
    const scene = editor.visibleScene;
    const { zoom, x, y } = editor.camera;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = WORKSPACE_COLOR;
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.setTransform(dpr * zoom, 0, 0, dpr * zoom, dpr * x, dpr * y);
    const px = 1 / zoom; // one screen pixel in canvas units

    const { width, height } = scene.canvas;
    ctx.fillStyle = scene.canvas.background ?? "#ffffff";
    ctx.fillRect(0, 0, width, height);
    const view = editor.view;
    if (view === "flat" && this.ensureFlatPicture()) ctx.drawImage(this.picture, 0, 0, width, height);
    if (view === "diffused" && this.pictureMode === "diffused") ctx.drawImage(this.picture, 0, 0, width, height);

    ctx.save();
    ctx.beginPath();
    ctx.rect(0, 0, width, height);
    ctx.clip();
    if (view === "construction") {
      // The workspace outside the picture is dark, so the paper's white skeleton shows on the
      // canvas too: a dark veil under the construction lines.
      ctx.fillStyle = "rgba(0,0,0,0.55)";
      ctx.fillRect(0, 0, width, height);
    }
    ctx.restore();
    // The tracing image shows in every view, at its opacity: under the construction lines, over
    // the flat or diffused picture (so that one can trace the picture against it).
    if (this.background) this.drawBackground(this.background, width, height);
    this.onion.forEach((frame, i) => this.drawOnion(frame, i === 0 ? ONION_COLORS[0] : ONION_COLORS[1], px));

    for (const stroke of scene.strokes) {
      const selected = editor.selection.has(stroke.id);
      if (view === "construction" || selected) this.drawStrokeLines(scene, stroke, px, selected);
    }
    for (const stroke of scene.strokes) {
      const selected = editor.selection.has(stroke.id);
      if (handlesShown(editor, stroke.id)) stroke.points.forEach((p, i) => this.drawHandle(p, px, selected, stroke.id, i));
    }
    this.drawPending(editor.pending, px);
    const placement = editor.placement;
    if (placement && !placement.editing) this.drawPreview(placement.x, placement.y, placement.attrs, px);
    const box = editor.tool === "select" && editor.selection.size > 0 ? editor.selectionBounds() : null;
    if (box) {
      ctx.setLineDash([4 * px, 3 * px]);
      ctx.strokeStyle = "rgba(100, 170, 255, 0.9)";
      ctx.lineWidth = px;
      ctx.strokeRect(box.minX, box.minY, box.maxX - box.minX, box.maxY - box.minY);
      ctx.setLineDash([]);
      const handles = handlePositions(box, zoom);
      ctx.beginPath();
      ctx.moveTo((box.minX + box.maxX) / 2, box.minY);
      ctx.lineTo(handles.rotate.x, handles.rotate.y);
      ctx.stroke();
      for (const [name, p] of Object.entries(handles)) {
        const size = CORNER_HANDLE_PX * px;
        ctx.beginPath();
        if (name === "rotate") ctx.arc(p.x, p.y, size, 0, Math.PI * 2);
        else ctx.rect(p.x - size, p.y - size, 2 * size, 2 * size);
        ctx.fillStyle = "#ffffff";
        ctx.fill();
        ctx.strokeStyle = "#2f6fd0";
        ctx.stroke();
      }
    }
    if (editor.brush) {
      const b = editor.brush;
      ctx.fillStyle = "rgba(100, 170, 255, 0.12)";
      ctx.fillRect(b.minX, b.minY, b.maxX - b.minX, b.maxY - b.minY);
      ctx.strokeStyle = "rgba(100, 170, 255, 0.9)";
      ctx.lineWidth = px;
      ctx.strokeRect(b.minX, b.minY, b.maxX - b.minX, b.maxY - b.minY);
    }

    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.strokeStyle = "rgba(255,255,255,0.25)";
    ctx.lineWidth = 1;
    ctx.strokeRect(x - 0.5, y - 0.5, width * zoom + 1, height * zoom + 1);
  }

  /** A neighbouring frame's outlines, faint and in one colour (previous red, next blue). */
  private drawOnion(scene: SceneDoc, color: string, px: number): void {
    const ctx = this.ctx;
    ctx.save();
    ctx.globalAlpha = 0.45;
    ctx.strokeStyle = color;
    ctx.lineWidth = 1.5 * px;
    for (const stroke of scene.strokes) {
      const g = this.geometry.get(scene, stroke);
      if (g instanceof Error) continue;
      for (const points of [...g.envelopes, ...g.caps]) {
        if (points.length < 4) continue;
        ctx.beginPath();
        ctx.moveTo(points[0]!, points[1]!);
        for (let i = 2; i + 1 < points.length; i += 2) ctx.lineTo(points[i]!, points[i + 1]!);
        ctx.stroke();
      }
    }
    ctx.restore();
  }

  private drawBackground(bg: BackgroundImage, width: number, height: number): void {
    const ctx = this.ctx;
    // Fit the image inside the canvas, centred, keeping its aspect ratio.
    const scale = Math.min(width / bg.image.width, height / bg.image.height);
    const w = bg.image.width * scale;
    const h = bg.image.height * scale;
    ctx.globalAlpha = bg.opacity;
    ctx.drawImage(bg.image, (width - w) / 2, (height - h) / 2, w, h);
    ctx.globalAlpha = 1;
  }

  private drawStrokeLines(scene: SceneDoc, stroke: SceneDoc["strokes"][number], px: number, selected: boolean): void {
    const ctx = this.ctx;
    const g = this.geometry.get(scene, stroke);
    if (g instanceof Error) {
      // Once per failure (the cache keeps the error object), not once per frame.
      if (g !== this.reportedError) {
        this.reportedError = g;
        queueMicrotask(() => this.onError(g.message));
      }
      return;
    }
    const line = (points: Float64Array, color: string, widthPx: number, halo: boolean) => {
      if (points.length < 4) return;
      ctx.beginPath();
      ctx.moveTo(points[0]!, points[1]!);
      for (let i = 2; i + 1 < points.length; i += 2) ctx.lineTo(points[i]!, points[i + 1]!);
      if (halo) {
        ctx.strokeStyle = "rgba(0,0,0,0.6)";
        ctx.lineWidth = (widthPx + 2) * px;
        ctx.stroke();
      }
      ctx.strokeStyle = color;
      ctx.lineWidth = widthPx * px;
      ctx.stroke();
    };
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    const w = selected ? 2.5 : 1.75;
    line(g.envelopes[0], ENVELOPE_COLORS[0], w, true);
    line(g.envelopes[1], ENVELOPE_COLORS[1], w, true);
    line(g.caps[0], CAP_COLOR, w, true);
    line(g.caps[1], CAP_COLOR, w, true);
    line(g.skeleton, SKELETON_COLOR, w, true);
  }

  private drawHandle(p: PointDoc, px: number, selected: boolean, stroke: string | null, index: number): void {
    const ctx = this.ctx;
    const editor = this.editor;
    for (const side of [0, 1] as const) {
      const locked = stroke !== null && editor.isLocked(stroke, index, side);
      ctx.beginPath();
      ctx.arc(p.x, p.y, Math.max(p.r[side], 0), 0, Math.PI * 2);
      ctx.setLineDash(locked ? [6 * px, 4 * px] : []);
      ctx.strokeStyle = "rgba(0,0,0,0.55)";
      ctx.lineWidth = (locked ? 5 : 3.5) * px;
      ctx.stroke();
      ctx.strokeStyle = p.color[side];
      ctx.lineWidth = (locked ? 3 : 1.5) * px;
      ctx.stroke();
    }
    ctx.setLineDash([]);
    const fixed = stroke !== null && editor.isFixed(stroke, index);
    const size = (selected ? 5 : 4) * px;
    ctx.beginPath();
    if (fixed) ctx.rect(p.x - size, p.y - size, 2 * size, 2 * size);
    else ctx.arc(p.x, p.y, size, 0, Math.PI * 2);
    const picked = stroke !== null && editor.isPointSelected(stroke, index);
    ctx.fillStyle = picked ? "#ff6d00" : selected ? "#ffd600" : "#ffffff";
    ctx.fill();
    ctx.strokeStyle = "#000000";
    ctx.lineWidth = px;
    ctx.stroke();
  }

  private drawPending(points: readonly PointDoc[], px: number): void {
    const ctx = this.ctx;
    if (points.length > 1) {
      // The order the points will take in the stroke.
      ctx.beginPath();
      points.forEach((p, i) => (i === 0 ? ctx.moveTo(p.x, p.y) : ctx.lineTo(p.x, p.y)));
      ctx.setLineDash([5 * px, 5 * px]);
      ctx.strokeStyle = "rgba(255,255,255,0.8)";
      ctx.lineWidth = px;
      ctx.stroke();
      ctx.setLineDash([]);
    }
    points.forEach((p, i) => this.drawHandle(p, px, false, null, i));
  }

  private drawPreview(x: number, y: number, attrs: PointAttributes, px: number): void {
    this.drawHandle({ x, y, r: attrs.r, color: attrs.color }, px, true, null, -1);
  }
}
