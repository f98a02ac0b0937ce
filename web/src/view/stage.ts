/**
 * Draws the editor onto a <canvas>: the workspace, the scene's canvas with its background colour
 * and tracing image, the picture of the current view, and the construction overlay (paper
 * Fig. 8: white skeleton, envelopes in green and purple, caps in red, control points with their
 * two radius circles). All curves come from the core through the geometry cache.
 */
import type { Editor, PointAttributes } from "../editor/editor";
import { sceneJson, type PointDoc, type SceneDoc, type StrokeDoc } from "../doc/scene";
import type { Core, FlatEditView } from "../core/types";
import { DiffusionClient, type DiffusionPictureReply } from "./diffusionClient";
import type { FullPreparation } from "../core/diffusionWorker";
import { GeometryCache } from "./geometryCache";
import { flatRegion, pixelRect, rectContains, regionStrokes, replacedStrokes, type Box, type PixelRect } from "./regions";
import { messageOf } from "../util/errors";
import { polylineBox } from "../util/box";
import { CAP_HANDLE_PX, handlesShown } from "../editor/hit";
import { CORNER_HANDLE_PX, handlePositions } from "../editor/transformHandles";
import type { FlatDone, FlatJob } from "./flatWorker";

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

/** A stroke's construction lines as paths, built once per stroke record. */
interface StrokePaths {
  envelopes: [Path2D, Path2D];
  caps: Path2D;
  skeleton: Path2D;
}

/** Many strokes' lines merged, one path per colour. */
interface MergedPaths {
  strokes: readonly StrokeDoc[];
  /** The paths of `strokes[0..done]`, built a slice per frame (see `mergedPaths`). */
  slices: StrokePaths[];
  done: number;
}

/**
 * Time a frame spends building the merged paths of strokes it has no geometry for yet, ms: a
 * scene of ten thousand strokes opens and draws its lines over some frames, never in one long
 * task.
 */
const SLICE_BUDGET_MS = 12;
const SLICE_STROKES = 100;

function polylinePath(points: Float64Array, into = new Path2D()): Path2D {
  if (points.length < 4) return into;
  into.moveTo(points[0]!, points[1]!);
  for (let i = 2; i + 1 < points.length; i += 2) into.lineTo(points[i]!, points[i + 1]!);
  return into;
}

/**
 * While the user edits (a drag, or within `SETTLE_MS` of the last change) the flat and
 * diffused pictures are computed at a reduced scale of about this many output pixels, so they
 * keep up with the pointer; then again at full resolution. The cost of both is about
 * proportional to the pixel count.
 */
const PREVIEW_PIXELS = 240 * 240;
const SETTLE_MS = 250;
/** How long the drawing rests before the worker makes its flat preview (see `prepareFlat`), ms. */
const PREPARE_REST_MS = 1000;
/**
 * The most strokes the workers prepare ahead once an edited drawing rests, and the diffusion
 * worker at all: a preview of 2,500 takes a core about a second; of ten thousand, several,
 * which on a busy two-core machine slowed the Save and the autosave that followed by half (they
 * run on the main thread while a worker holds a core). A drawing just opened has its first flat
 * picture prepared whatever its size (see `mayPrepare`), coarser for a large one
 * (`firstFlatScale`).
 */
const PREPARE_MAX_STROKES = 2500;
/**
 * How far, in canvas pixels, the window of a flat edit session reaches beyond the rectangle of
 * the edit that made it: a drag moves within it without a new session.
 */
const FLAT_EDIT_MARGIN = 64;

/** The scale of the flat and diffused previews of `scene`: about `PREVIEW_PIXELS` output pixels. */
function previewScale(scene: SceneDoc): number {
  return scaleFor(scene, PREVIEW_PIXELS);
}

function scaleFor(scene: SceneDoc, pixels: number): number {
  const { width, height } = scene.canvas;
  return Math.min(1, Math.sqrt(pixels / (width * height)));
}

/** The fewest output pixels of a first flat picture (see `firstFlatScale`): 100². */
const FIRST_PIXELS_MIN = 100 * 100;
/** The most strokes whose first flat picture has the preview's pixels (see `firstFlatScale`). */
const FIRST_PICTURE_STROKES = 500;

/**
 * The scale of the first flat picture after a switch, and of the one prepared ahead of it: the
 * preview's up to `FIRST_PICTURE_STROKES` strokes, and for more a coarser one, its pixels fewer
 * in proportion (at least `FIRST_PIXELS_MIN`). It is what a switch right after an Open waits
 * for: the core's render of a thousand strokes takes some 85 ms at the preview's scale (0.34 on
 * a 700² canvas) and 56 ms at 0.2, of ten thousand 720, 530 and 380 ms at 0.34, 0.2 and 0.1 (in
 * Node.js on an idle core; most of it per stroke at any scale).
 */
function firstFlatScale(scene: SceneDoc): number {
  const share = Math.min(1, FIRST_PICTURE_STROKES / Math.max(1, scene.strokes.length));
  return scaleFor(scene, Math.max(FIRST_PIXELS_MIN, PREVIEW_PIXELS * share));
}

export class Stage {
  readonly geometry: GeometryCache;
  background: BackgroundImage | null = null;
  /** Frame times (ms, from input to painted) of the last frames, for the e2e measurement. */
  readonly frameTimes: number[] = [];
  /** For each edit the diffused view showed: ms from the edit to its first diffused picture. */
  readonly diffusionLatencies: number[] = [];
  /**
   * When each flat or diffused picture went on screen, of which scene and at what scale (the e2e
   * measurement).
   */
  readonly pictureLog: Array<{ mode: "flat" | "diffused"; scene: SceneDoc; scale: number; at: number; solveMs?: number }> = [];

  private readonly ctx: CanvasRenderingContext2D;
  private readonly paths = new WeakMap<StrokeDoc, StrokePaths | null>();
  /** The construction lines of the strokes no one is editing, merged (see `draw`). */
  private merged: MergedPaths | null = null;
  /** Those lines drawn into a bitmap, with what they were drawn for (see `drawLayer`). */
  private layer: { canvas: HTMLCanvasElement; merged: MergedPaths; slices: number; zoom: number; x: number; y: number; dpr: number; margin: number } | null = null;
  /** When the camera last changed: a scaled or uncovered layer is redrawn once it rests. */
  private lastCamera = { zoom: NaN, x: NaN, y: NaN, at: 0 };
  private layerTimer: ReturnType<typeof setTimeout> | null = null;
  private readonly picture: HTMLCanvasElement;
  /** The flat picture, and the scene and scale it shows (kept across view switches). */
  private readonly flatPicture: HTMLCanvasElement;
  private flatShown: { scene: SceneDoc; scale: number } | null = null;
  /**
   * Whole flat pictures come from the worker (`flatWorker.ts`), so that no render of the whole
   * scene blocks the page: the job in flight, the jobs to send after it (the latest scene's
   * only), and the last picture it made, until it goes on screen.
   */
  private flatJob: { id: number; scene: SceneDoc; scale: number; opening: number } | null = null;
  private flatQueue: Array<{ scene: SceneDoc; scale: number }> = [];
  private flatReady: { scene: SceneDoc; scale: number; pixels: Uint8ClampedArray; width: number; height: number } | null = null;
  /**
   * The editor's `openings` the pictures kept are of: a picture of the drawing before an Open is
   * never shown, not even while the new one's is made.
   */
  private opening = -1;
  /** The scene whose whole render failed (reported once; not asked again). */
  private flatFailed: SceneDoc | null = null;
  private flatJobs = 0;
  /** The text of the scene last sent to the worker. */
  private flatText: { scene: SceneDoc; text: string } | null = null;
  /** undefined: not started yet; null: no worker (none in this browser, or it failed). */
  private flatWorker: Worker | null | undefined = undefined;
  private prepareTimer: ReturnType<typeof setTimeout> | null = null;
  private readonly boxes = new WeakMap<StrokeDoc, Box | null>();
  /**
   * While the same strokes change again and again (a drag in the flat view), the core's session
   * that keeps what the other strokes lay around them: `base` the scene it was made for, `ids`
   * the strokes it lets change (see `renderFlatRegion`).
   */
  private flatEdit: { view: FlatEditView; base: SceneDoc; ids: Set<string> } | null = null;
  /** The strokes the last flat region render changed (a second edit of the same ones starts a session). */
  private lastFlatEdit: string[] | null = null;
  private pictureMode: string | null = null;
  private lastRevision = -1;
  private reportedError: Error | null = null;
  /** The revision whose diffused picture is on screen. */
  private shownRevision = -1;
  private lastChange = 0;
  private settleTimer: ReturnType<typeof setTimeout> | null = null;
  /**
   * The diffused view's solver, in a Web Worker (so no solve blocks the page), made with the
   * stage so that its core has loaded by the first switch to the view.
   */
  private readonly diffusion = new DiffusionClient<{ revision: number; changedAt: number }>();
  /** The last diffused picture asked for, and the one on screen (with whether it converged). */
  private diffusionAsked: { scene: SceneDoc; scale: number } | null = null;
  private diffusionShown: { scene: SceneDoc; scale: number; converged: boolean } | null = null;
  /**
   * The scene last sent to the worker to solve ahead of a switch, and how far its full
   * resolution was to go (see `prepareDiffusion`).
   */
  private diffusionPrepared: { scene: SceneDoc; full: FullPreparation } | null = null;
  /** The view last drawn, and the view whose first picture is still a preview (see `pictureScale`). */
  private lastView: string | null = null;
  private previewing: string | null = null;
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
    this.flatPicture = document.createElement("canvas");
    this.geometry = editor.geometry ?? new GeometryCache(core);
    // Made now, so that its core has loaded and warmed up by the first picture asked of it.
    this.flatWorkerOf();
    // The construction lines of a scene just opened take frames of their own first.
    editor.framesBusy = () => !this.linesComplete;
    this.diffusion.onPicture = (picture, scene, note) => this.showDiffusion(picture, scene, note);
    this.diffusion.onError = (message) => this.onError(message);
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
      // The end of a drag in the diffused view asks for the full resolution now, not a frame
      // later (the view's own switch waits for its frame, which shows a preview first).
      if (editor.view === "diffused" && this.lastView === "diffused" && !editor.inGesture) this.requestDiffusion();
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
    const shown = this.diffusionShown;
    return this.editor.view !== "diffused" || (shown !== null && shown.converged && shown.scene === this.editor.visibleScene && shown.scale === 1);
  }

  /**
   * The scale the pictures are made at now: reduced while the user edits, and for the first
   * picture after a switch to the flat or diffused view (so that one shows at once; the
   * full-resolution one follows on the next frames).
   */
  private pictureScale(): number {
    // Only a gesture in progress (a drag whose pointer moved within SETTLE_MS) keeps the
    // preview scale: once it ends, or the pointer rests, the full-resolution picture follows.
    const editing = this.editor.inGesture && performance.now() - this.lastChange < SETTLE_MS;
    if (!editing && this.previewing !== this.editor.view) return 1;
    return previewScale(this.editor.visibleScene);
  }

  /**
   * While the construction view rests, the worker makes the flat preview of the scene, so that a
   * switch to the flat view shows a picture in its first frames (the core's render of a thousand
   * strokes takes a few hundred ms). Once per scene, one render at a time (the latest scene
   * next), and only once the drawing has rested `PREPARE_REST_MS` with all its lines drawn, so
   * that it does not compete with opening a file or with the edits that follow one another; not
   * for more than `PREPARE_MAX_STROKES` strokes.
   */
  private prepareFlat(scene: SceneDoc): void {
    if (this.flatShown?.scene === scene || this.flatReady?.scene === scene || this.flatJob?.scene === scene) return;
    if (this.flatJob) return; // the worker is busy: asked again when done
    if (!this.mayPrepare(scene)) return;
    this.requestFlat(scene, [firstFlatScale(scene)]);
  }

  /**
   * Whether the workers may prepare `scene`'s pictures now: once its construction lines are
   * drawn (the Open's own work: workers started with its first frame slowed that frame of a
   * thousand strokes by a half to a whole on a busy two-core machine, and the lines of ten
   * thousand by half), at once for a drawing just opened, whatever its size (a switch that
   * follows the Open finds the preview made, or being made), else once the drawing has rested,
   * up to `PREPARE_MAX_STROKES` strokes.
   */
  private mayPrepare(scene: SceneDoc): boolean {
    // Drawn again until the lines are.
    if (!this.linesComplete) return false;
    if (this.editor.justOpened && !this.editor.inGesture) return true;
    return scene.strokes.length <= PREPARE_MAX_STROKES && this.rested();
  }

  /**
   * Ask the worker for `scene`'s whole flat picture at each of `scales` in turn (a preview
   * first, then the full resolution): one job at a time, and only the latest scene's wait. False
   * when there is no worker (then the caller renders on this thread).
   */
  private requestFlat(scene: SceneDoc, scales: number[]): boolean {
    const worker = this.flatWorkerOf();
    if (!worker) return false;
    if (this.flatFailed === scene) return true;
    const job = this.flatJob;
    const asked = (scale: number) => (job?.scene === scene && job.scale === scale) || this.flatQueue.some((q) => q.scene === scene && q.scale === scale);
    const fresh = scales.filter((scale) => !asked(scale));
    if (fresh.length === 0) return true;
    this.flatQueue = [...this.flatQueue.filter((q) => q.scene === scene), ...fresh.map((scale) => ({ scene, scale }))];
    this.sendFlat();
    return true;
  }

  private sendFlat(): void {
    const worker = this.flatWorker;
    if (this.flatJob || !worker) return;
    const next = this.flatQueue.shift();
    if (!next) return;
    // The preview and the full resolution of one scene share its text (ten thousand strokes
    // take some 50 ms to write).
    const text = this.flatText?.scene === next.scene ? this.flatText.text : sceneJson(next.scene);
    this.flatText = { scene: next.scene, text };
    const job: FlatJob = { id: ++this.flatJobs, sceneJson: text, height: next.scene.canvas.height, scale: next.scale };
    this.flatJob = { id: job.id, scene: next.scene, scale: next.scale, opening: this.opening };
    worker.postMessage(job);
  }

  /**
   * Whether the drawing has rested `PREPARE_REST_MS` (no gesture, no change); if not, the stage
   * is drawn again once it may have.
   */
  private rested(): boolean {
    const rest = PREPARE_REST_MS - (performance.now() - this.lastChange);
    if (!this.editor.inGesture && rest <= 0) return true;
    if (!this.prepareTimer) {
      this.prepareTimer = setTimeout(() => {
        this.prepareTimer = null;
        this.invalidate();
      }, Math.max(rest, SETTLE_MS) + 10);
    }
    return false;
  }

  /**
   * While the construction or the flat view rests, the diffusion worker solves the scene at the
   * preview scale and at full resolution (see `diffusionWorker.ts`), so that a switch to the
   * diffused view shows a picture in its first frames: a cold solve of a thousand strokes
   * rasterises every stroke first, a few hundred ms. The same conditions as `prepareFlat`
   * (`mayPrepare`: at once for a drawing just opened), up to `PREPARE_MAX_STROKES` strokes: the
   * preview at once, beside the flat worker's first picture; the full resolution's problem once
   * the flat worker has no job; its solve once the drawing has rested too.
   */
  private prepareDiffusion(scene: SceneDoc): void {
    const sent = this.diffusionPrepared;
    if (sent?.scene === scene && sent.full === "solved") return;
    // Not for a large scene, even just opened: its solve at both scales takes a core some
    // seconds, and on a busy two-core machine it slowed the Save and the autosave that followed
    // by half (the flat worker's first picture of it is much shorter).
    if (scene.strokes.length > PREPARE_MAX_STROKES || !this.mayPrepare(scene)) return;
    // The preview's solve is about as long as the flat worker's first picture: the two run
    // side by side, a core each, so that a switch to either soon after an Open finds its
    // picture made. The full resolution (and the partner's copy of it, a third thread) waits
    // for the flat worker, whose full-resolution render a switch to Flat would slow. Its
    // problem is built in slices, between which the worker answers a request; its iterations
    // are not (tens of ms each), so right after an Open, when a switch is likely, they wait
    // until the drawing rests.
    const full: FullPreparation = this.flatJob || this.flatQueue.length > 0 ? "none" : this.rested() ? "solved" : "built";
    const order: FullPreparation[] = ["none", "built", "solved"];
    if (sent?.scene === scene && order.indexOf(sent.full) >= order.indexOf(full)) return;
    this.diffusionPrepared = { scene, full };
    this.diffusion.prepare(scene, previewScale(scene), full);
  }

  private flatWorkerOf(): Worker | null {
    if (this.flatWorker !== undefined) return this.flatWorker;
    try {
      const worker = new Worker(new URL("./flatWorker.ts", import.meta.url), { type: "module" });
      worker.onmessage = (e: MessageEvent<FlatDone>) => {
        const job = this.flatJob;
        if (!job || job.id !== e.data.id) return;
        this.flatJob = null;
        if ("error" in e.data) {
          this.flatFailed = job.scene;
          this.flatQueue = this.flatQueue.filter((q) => q.scene !== job.scene);
          this.onError(e.data.error);
        } else if (job.opening === this.opening) {
          this.flatReady = { scene: job.scene, scale: job.scale, pixels: e.data.pixels, width: e.data.width, height: e.data.height };
        }
        this.sendFlat();
        // The flat view shows it; the construction view may have a newer scene to send.
        this.invalidate();
      };
      worker.onerror = () => {
        // Without the worker the flat view renders on the main thread, as it always can.
        this.flatWorker?.terminate();
        this.flatWorker = null;
        this.flatJob = null;
        this.flatQueue = [];
        this.invalidate();
      };
      this.flatWorker = worker;
    } catch {
      this.flatWorker = null;
    }
    return this.flatWorker;
  }

  /** Whether the diffused picture on screen was solved for the current scene (maybe not converged). */
  get diffusionCurrent(): boolean {
    return this.editor.view === "diffused" && this.pictureMode === "diffused" && this.diffusionShown?.scene === this.editor.visibleScene;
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
    if (this.editor.openings !== this.opening) this.dropPictures();
    if (this.editor.view !== this.lastView) {
      this.lastView = this.editor.view;
      this.previewing = this.editor.view === "construction" ? null : this.editor.view;
    }
    if (this.editor.view === "diffused") this.requestDiffusion();
    if (this.dirty) {
      const started = this.dirtySince;
      this.dirty = false;
      this.draw();
      if (started) {
        // Measured by a message posted now: it runs after this frame's task, once the browser
        // has painted (the canvas's drawing is rasterised then, on this thread).
        const channel = new MessageChannel();
        channel.port1.onmessage = () => {
          this.frameTimes.push(performance.now() - started);
          if (this.frameTimes.length > 600) this.frameTimes.shift();
          channel.port1.close();
        };
        channel.port2.postMessage(null);
      }
      this.dirtySince = 0;
    }
  }

  /**
   * A drawing was opened: the flat and diffused pictures of the one before go (the new one's
   * first picture is a preview, as after a switch to the view).
   */
  private dropPictures(): void {
    this.opening = this.editor.openings;
    this.flatShown = null;
    this.flatReady = null;
    this.flatQueue = [];
    this.flatEdit?.view.free();
    this.flatEdit = null;
    this.lastFlatEdit = null;
    this.leaveDiffusion();
    this.pictureMode = null;
    this.lastView = null;
  }

  /** Ask the solver for the picture the diffused view needs now, unless it was asked for already. */
  private requestDiffusion(): void {
    const scene = this.editor.visibleScene;
    let scale = this.pictureScale();
    const note = { revision: this.editor.revision, changedAt: this.lastChange };
    let preview: number | undefined;
    if (this.previewing === "diffused") {
      // The switch to the view: the preview's first picture, then the full resolution, in one
      // request (prepared ahead, both are solved already: see `prepareDiffusion`).
      this.previewing = null;
      if (scale < 1) preview = scale;
      scale = 1;
    }
    const asked = this.diffusionAsked;
    if (asked && asked.scene === scene && asked.scale === scale) return;
    const shown = this.diffusionShown;
    // A converged full-resolution picture of this scene needs no preview.
    if (shown && shown.scene === scene && shown.scale === 1 && shown.converged) return;
    this.diffusionAsked = { scene, scale };
    this.diffusion.request(scene, scale, note, preview);
  }

  /** A picture from the solver: on screen it goes, and the full resolution follows a preview. */
  private showDiffusion(picture: DiffusionPictureReply, scene: SceneDoc, note: { revision: number; changedAt: number }): void {
    if (this.editor.view !== "diffused") return;
    this.putPicture(picture.pixels, picture.width, picture.height);
    this.diffusionShown = { scene, scale: picture.scale, converged: picture.converged };
    this.pictureMode = "diffused";
    this.logPicture("diffused", scene, picture.scale, picture.solveMs);
    if (note.revision !== this.shownRevision) {
      this.shownRevision = note.revision;
      this.diffusionLatencies.push(performance.now() - note.changedAt);
      if (this.diffusionLatencies.length > 600) this.diffusionLatencies.shift();
    }
    this.invalidate();
  }

  /**
   * The diffused view is left: its pictures still to come are dropped. The worker keeps its
   * sessions (a few floats a pixel, and each stroke's rasters), warm for the preparation of the
   * next switch and for the switch itself.
   */
  leaveDiffusion(): void {
    this.diffusion.forget();
    this.diffusionAsked = null;
    this.diffusionShown = null;
  }

  private logPicture(mode: "flat" | "diffused", scene: SceneDoc, scale: number, solveMs?: number): void {
    this.pictureLog.push({ mode, scene, scale, at: performance.now(), ...(solveMs === undefined ? {} : { solveMs }) });
    if (this.pictureLog.length > 600) this.pictureLog.shift();
  }

  private putPicture(pixels: Uint8ClampedArray, width: number, height: number, into = this.picture): void {
    if (into.width !== width || into.height !== height) {
      into.width = width;
      into.height = height;
    }
    const ctx = into.getContext("2d");
    if (!ctx) return;
    ctx.putImageData(new ImageData(new Uint8ClampedArray(pixels), width, height), 0, 0);
  }

  /** The canvas box of a stroke's outline (the core's polylines), null if it paints nothing or fails. */
  private boxOf(scene: SceneDoc, stroke: StrokeDoc): Box | null {
    const known = this.boxes.get(stroke);
    if (known !== undefined) return known;
    const g = this.geometry.get(scene, stroke);
    let box: Box | null = null;
    if (!(g instanceof Error)) box = polylineBox([...g.envelopes, ...g.caps]);
    this.boxes.set(stroke, box);
    return box;
  }

  /**
   * After an edit that added, removed or replaced some strokes of the full-resolution flat
   * picture's scene, render only the rectangle they touch (before and after; `flatRegion`) and
   * put it in place. False when that does not apply (the kept strokes reordered, a geometry
   * error, or a rectangle of more than half the canvas): then the whole picture is rendered.
   */
  private renderFlatRegion(before: SceneDoc, after: SceneDoc): boolean {
    const region = flatRegion(before, after, (scene, s) => {
      const g = this.geometry.get(scene, s);
      return g instanceof Error ? g : this.boxOf(scene, s);
    });
    if (!region) return false;
    const { diff, rect } = region;
    if (rect) {
      const ctx = this.flatPicture.getContext("2d");
      if (!ctx) return false;
      this.geometry.prefetch(after, after.strokes);
      const ids = [...diff.replaced.map(([, b]) => b.id), ...diff.added.map((s) => s.id)];
      const edit = diff.added.length === 0 && diff.removed.length === 0 ? this.flatEditFor(after, ids, rect) : this.noFlatEdit(ids);
      if (edit) {
        // The core keeps what the other strokes lay: only the changed ones are painted.
        const picture = edit.view.render(after.strokes.filter((s) => edit.ids.has(s.id)), rect);
        const r = picture.rect;
        ctx.putImageData(new ImageData(new Uint8ClampedArray(picture.pixels), r.width, r.height), r.x, r.y);
      } else {
        const strokes = regionStrokes(after, rect, (s) => this.boxOf(after, s));
        const picture = this.core.renderFlatWindow({ ...after, strokes }, rect);
        ctx.putImageData(new ImageData(new Uint8ClampedArray(picture.pixels), rect.width, rect.height), rect.x, rect.y);
      }
    }
    this.flatShown = { scene: after, scale: 1 };
    this.logPicture("flat", after, 1);
    return true;
  }

  /**
   * An edit that added or removed strokes renders its rectangle alone: the session kept (made
   * for the strokes before) goes, and the strokes it changed are remembered, so that the next
   * edit of the same ones (the Pen's next sample of the stroke it added) starts a session.
   */
  private noFlatEdit(ids: readonly string[]): null {
    this.flatEdit?.view.free();
    this.flatEdit = null;
    this.lastFlatEdit = [...ids];
    return null;
  }

  /**
   * The flat edit session for an edit of the strokes `ids` into `after` that touches `rect`:
   * the one kept while the strokes that change are among its own and the rectangle lies in its
   * window; else, when the same strokes changed in the edit before (a drag's second frame), a
   * new one over the rectangle and a margin around it; else none (a one-off edit renders its
   * rectangle alone, which costs less).
   */
  private flatEditFor(after: SceneDoc, ids: readonly string[], rect: PixelRect): { view: FlatEditView; base: SceneDoc; ids: Set<string> } | null {
    const kept = this.flatEdit;
    if (kept) {
      const since = replacedStrokes(kept.base, after);
      if (since && since.every(([a, b]) => kept.ids.has(b.id) && a.parent === b.parent) && rectContains(kept.view.window, rect)) return kept;
      kept.view.free();
      this.flatEdit = null;
    }
    const last = this.lastFlatEdit;
    const again = last !== null && last.length === ids.length && last.every((id, i) => id === ids[i]);
    this.lastFlatEdit = [...ids];
    if (!again) return null;
    const { width, height } = after.canvas;
    const box = { minX: rect.x, minY: rect.y, maxX: rect.x + rect.width, maxY: rect.y + rect.height };
    const window = pixelRect([box], FLAT_EDIT_MARGIN, width, height);
    if (!window) return null;
    const boxOf = (s: StrokeDoc) => this.boxOf(after, s);
    const strokes = regionStrokes(after, window, boxOf);
    const present = new Set(strokes.map((s) => s.id));
    // A changed stroke that reaches none of the window's pixels is not the session's.
    const own = ids.filter((id) => present.has(id));
    if (own.length === 0) return null;
    this.flatEdit = { view: this.core.flatEdit({ ...after, strokes }, own, window), base: after, ids: new Set(own) };
    return this.flatEdit;
  }

  /**
   * The flat picture of the current scene, or the nearest one there is: a picture the worker
   * finished goes on screen, an edit of some strokes re-renders only the pixels they touch, and
   * anything else asks the worker for the whole picture (a preview first on a switch to the
   * view), showing the last picture meanwhile. Only without a worker does this thread render the
   * whole scene. False while there is no picture at all yet.
   */
  private ensureFlatPicture(): boolean {
    const editor = this.editor;
    const scene = editor.visibleScene;
    let shown = this.flatShown;
    const ready = this.flatReady;
    if (ready) {
      this.flatReady = null;
      // Unless the picture on screen is the current scene's at that resolution or finer, or a
      // full-resolution one that a preview of another scene than the current would replace.
      const finer = shown !== null && shown.scene === scene && shown.scale >= ready.scale;
      const staler = shown !== null && shown.scale === 1 && ready.scale < 1 && ready.scene !== scene;
      if (!finer && !staler) {
        this.putPicture(ready.pixels, ready.width, ready.height, this.flatPicture);
        shown = this.flatShown = { scene: ready.scene, scale: ready.scale };
        this.logPicture("flat", ready.scene, ready.scale);
      }
    }
    try {
      if (shown && shown.scene === scene && (shown.scale === 1 || shown.scale === this.pictureScale() || shown.scale === firstFlatScale(scene))) {
        if (shown.scale === 1 && this.previewing === "flat") this.previewing = null;
        else if (shown.scale < 1) this.requestFlat(scene, [1]);
        this.pictureMode = "flat";
        return true;
      }
      if (shown && shown.scale === 1 && this.renderFlatRegion(shown.scene, scene)) {
        this.pictureMode = "flat";
        if (this.previewing === "flat") this.previewing = null;
        return true;
      }
      // A switch shows a preview first, unless some picture of this scene is on screen already.
      const preview = this.previewing === "flat" && shown?.scene !== scene ? [firstFlatScale(scene)] : [];
      if (this.requestFlat(scene, [...preview.filter((p) => p < 1), 1])) {
        if (shown) this.pictureMode = "flat";
        return shown !== null;
      }
      const scale = this.pictureScale();
      const picture = this.core.render(scene, "flat", scale);
      this.putPicture(picture.pixels, picture.width, picture.height, this.flatPicture);
      this.flatShown = { scene, scale };
      this.logPicture("flat", scene, scale);
      this.pictureMode = "flat";
      if (this.previewing === "flat") {
        // The first picture after the switch is on screen: the full-resolution one next frame.
        this.previewing = null;
        if (scale < 1) this.invalidate();
      }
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
    if (view === "flat" && this.ensureFlatPicture()) ctx.drawImage(this.flatPicture, 0, 0, width, height);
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

    // The lines: in the construction view every stroke's. The strokes that may change from one
    // frame to the next (the selected ones and their markings) are drawn one by one on top;
    // the others are one merged path per colour, drawn into a bitmap layer that is redrawn
    // only when one of them changes, or once the camera rests after a zoom or a pan beyond the
    // layer's margin. Each stroke's paths are built once per record (records are immutable).
    if (view === "construction") {
      const active = this.activeStrokes();
      this.drawLayer(scene, scene.strokes.filter((s) => !active.has(s.id)), dpr);
      ctx.setTransform(dpr * zoom, 0, 0, dpr * zoom, dpr * x, dpr * y);
      for (const stroke of scene.strokes) if (active.has(stroke.id)) this.drawStrokeLines(scene, stroke, px, true);
    } else {
      for (const stroke of scene.strokes) if (editor.selection.has(stroke.id)) this.drawStrokeLines(scene, stroke, px, true);
    }
    // After the lines (whether this scene's are all drawn decides), the flat preview first.
    if (view === "construction") this.prepareFlat(scene);
    if (view !== "diffused") this.prepareDiffusion(scene);
    for (const stroke of scene.strokes) {
      if (!handlesShown(editor, stroke.id)) continue;
      const selected = editor.selection.has(stroke.id);
      stroke.points.forEach((p, i) => this.drawHandle(p, px, selected, stroke.id, i));
    }
    for (const id of editor.selection) this.drawCapHandles(id, px);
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

  /** The selected strokes and their markings (they follow every edit of a parent). */
  private activeStrokes(): Set<string> {
    const editor = this.editor;
    const active = new Set(editor.selection);
    if (editor.selection.size > 0) {
      // Markings of markings too: repeat until nothing is added (chains are short).
      for (let grew = true; grew; ) {
        grew = false;
        for (const s of editor.scene.strokes) {
          if (s.parent !== undefined && active.has(s.parent) && !active.has(s.id)) {
            active.add(s.id);
            grew = true;
          }
        }
      }
    }
    return active;
  }

  /** The stroke's paths from the core's geometry, once per record; null (reported) on failure. */
  private pathsOf(scene: SceneDoc, stroke: StrokeDoc): StrokePaths | null {
    const known = this.paths.get(stroke);
    if (known !== undefined) return known;
    const g = this.geometry.get(scene, stroke);
    let out: StrokePaths | null = null;
    if (g instanceof Error) {
      // Once per failure (the cache keeps the error object), not once per frame.
      if (g !== this.reportedError) {
        this.reportedError = g;
        queueMicrotask(() => this.onError(g.message));
      }
    } else {
      const caps = polylinePath(g.caps[1], polylinePath(g.caps[0]));
      out = { envelopes: [polylinePath(g.envelopes[0]), polylinePath(g.envelopes[1])], caps, skeleton: polylinePath(g.skeleton) };
    }
    this.paths.set(stroke, out);
    return out;
  }

  /**
   * The lines of `strokes` through the layer: a bitmap of the viewport and a margin of half of
   * it on every side, drawn at one camera. A pan within the margin moves the bitmap, a zoom
   * scales it; once the camera has rested `SETTLE_MS` it is drawn afresh at the new camera.
   * Leaves the context's transform at the identity.
   */
  private drawLayer(scene: SceneDoc, strokes: readonly StrokeDoc[], dpr: number): void {
    const ctx = this.ctx;
    const { zoom, x, y } = this.editor.camera;
    const now = performance.now();
    const c = this.lastCamera;
    if (c.zoom !== zoom || c.x !== x || c.y !== y) this.lastCamera = { zoom, x, y, at: now };
    const merged = this.mergedPaths(scene, strokes);
    const w = this.canvas.width;
    const h = this.canvas.height;
    let layer = this.layer;
    const k = layer ? zoom / layer.zoom : 1;
    // Where the layer's origin lands on the canvas (device pixels), and whether it covers it.
    const ox = layer ? dpr * (x - k * layer.x) - k * layer.margin : 0;
    const oy = layer ? dpr * (y - k * layer.y) - k * layer.margin : 0;
    const covers = layer !== null && ox <= 0 && oy <= 0 && ox + k * layer.canvas.width >= w && oy + k * layer.canvas.height >= h;
    const exact = layer !== null && layer.merged === merged && layer.dpr === dpr && k === 1 && covers;
    const resting = now - this.lastCamera.at >= SETTLE_MS;
    const usable = layer !== null && layer.merged === merged && layer.dpr === dpr && (exact || !resting);
    if (!usable) {
      layer = this.renderLayer(merged, zoom, x, y, dpr, w, h);
    } else if (!exact) {
      // Scaled or uncovered: good enough while the camera moves; drawn afresh once it rests.
      if (this.layerTimer) clearTimeout(this.layerTimer);
      this.layerTimer = setTimeout(() => {
        this.layerTimer = null;
        this.invalidate();
      }, SETTLE_MS + 10);
    }
    const l = layer!;
    if (l.slices < merged.slices.length) this.drawSlices(l);
    const kk = zoom / l.zoom;
    ctx.setTransform(kk, 0, 0, kk, dpr * (x - kk * l.x) - kk * l.margin, dpr * (y - kk * l.y) - kk * l.margin);
    ctx.drawImage(l.canvas, 0, 0);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
  }

  private renderLayer(merged: MergedPaths, zoom: number, x: number, y: number, dpr: number, w: number, h: number) {
    const margin = Math.round(Math.max(w, h) / 2);
    const canvas = this.layer?.canvas ?? document.createElement("canvas");
    if (canvas.width !== w + 2 * margin || canvas.height !== h + 2 * margin) {
      canvas.width = w + 2 * margin;
      canvas.height = h + 2 * margin;
    }
    const ctx = canvas.getContext("2d");
    if (ctx) {
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.clearRect(0, 0, canvas.width, canvas.height);
    }
    this.layer = { canvas, merged, slices: 0, zoom, x, y, dpr, margin };
    this.drawSlices(this.layer);
    return this.layer;
  }

  /** Stroke onto the layer the slices of its merged paths it does not hold yet. */
  private drawSlices(layer: NonNullable<Stage["layer"]>): void {
    const ctx = layer.canvas.getContext("2d");
    if (!ctx) return;
    const { zoom, x, y, dpr, margin } = layer;
    ctx.setTransform(dpr * zoom, 0, 0, dpr * zoom, dpr * x + margin, dpr * y + margin);
    // One device pixel wide and without halos: the rasteriser's fast path for thin lines
    // (a 1.75 px line costs it some twenty times as much), and a calm picture of many strokes.
    ctx.lineWidth = 1 / (dpr * zoom);
    ctx.lineJoin = "miter";
    ctx.lineCap = "butt";
    for (const slice of layer.merged.slices.slice(layer.slices)) {
      for (const [path, color] of [
        [slice.envelopes[0], ENVELOPE_COLORS[0]],
        [slice.envelopes[1], ENVELOPE_COLORS[1]],
        [slice.caps, CAP_COLOR],
        [slice.skeleton, SKELETON_COLOR],
      ] as const) {
        ctx.strokeStyle = color;
        ctx.stroke(path);
      }
    }
    layer.slices = layer.merged.slices.length;
  }

  /** Whether the construction lines of every stroke are drawn (none waits for a later frame). */
  get linesComplete(): boolean {
    const m = this.merged;
    return this.editor.view !== "construction" || (m !== null && m.done === m.strokes.length && this.layer?.slices === m.slices.length);
  }

  /** Lines of `strokes` in one path per colour, kept while the same records come back. */
  private mergedPaths(scene: SceneDoc, strokes: readonly StrokeDoc[]): MergedPaths {
    const m = this.merged;
    const same = m !== null && m.strokes.length === strokes.length && m.strokes.every((s, i) => s === strokes[i]);
    const merged = same ? m : { strokes, slices: [], done: 0 };
    this.merged = merged;
    // Slices of strokes, each one merged path per colour, until the frame's budget is spent:
    // the geometry of strokes not seen before comes from the core a slice at a time.
    const started = performance.now();
    while (merged.done < strokes.length && performance.now() - started < SLICE_BUDGET_MS) {
      const part = strokes.slice(merged.done, merged.done + SLICE_STROKES);
      this.geometry.prefetch(scene, part);
      const slice: StrokePaths = { envelopes: [new Path2D(), new Path2D()], caps: new Path2D(), skeleton: new Path2D() };
      for (const stroke of part) {
        // Straight into the merged paths: a stroke's own paths are made only once it is drawn
        // by itself (selected), not for each of the ten thousand strokes of a scene opened.
        const g = this.geometry.get(scene, stroke);
        if (g instanceof Error) {
          this.pathsOf(scene, stroke); // reports the error, once
          continue;
        }
        polylinePath(g.envelopes[0], slice.envelopes[0]);
        polylinePath(g.envelopes[1], slice.envelopes[1]);
        polylinePath(g.caps[0], slice.caps);
        polylinePath(g.caps[1], slice.caps);
        polylinePath(g.skeleton, slice.skeleton);
      }
      merged.slices.push(slice);
      merged.done += part.length;
    }
    if (merged.done < strokes.length) this.invalidate();
    return merged;
  }

  private drawStrokeLines(scene: SceneDoc, stroke: StrokeDoc, px: number, selected: boolean): void {
    const p = this.pathsOf(scene, stroke);
    if (!p) return;
    this.strokePaths(p, selected ? 2.5 : 1.75, px);
  }

  /** Each path under a dark halo, in the paper's colours: envelopes green and purple, caps red, skeleton white. */
  private strokePaths(p: StrokePaths, widthPx: number, px: number): void {
    const ctx = this.ctx;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    const lines: Array<[Path2D, string]> = [
      [p.envelopes[0], ENVELOPE_COLORS[0]],
      [p.envelopes[1], ENVELOPE_COLORS[1]],
      [p.caps, CAP_COLOR],
      [p.skeleton, SKELETON_COLOR],
    ];
    ctx.strokeStyle = "rgba(0,0,0,0.6)";
    ctx.lineWidth = (widthPx + 2) * px;
    for (const [path] of lines) ctx.stroke(path);
    ctx.lineWidth = widthPx * px;
    for (const [path, color] of lines) {
      ctx.strokeStyle = color;
      ctx.stroke(path);
    }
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

  /** A selected stroke's custom cap points: diamonds joined by the cap's control polygon. */
  private drawCapHandles(id: string, px: number): void {
    const handles = this.editor.capHandles(id);
    if (handles.length === 0) return;
    const ctx = this.ctx;
    const g = this.geometry.get(this.editor.scene, this.editor.stroke(id)!);
    for (const end of [0, 1] as const) {
      const mine = handles.filter((h) => h.end === end);
      if (mine.length === 0 || g instanceof Error) continue;
      // From side 1's envelope end through the points to side 2's, as the cap's B-spline.
      const cap = g.caps[end];
      ctx.beginPath();
      ctx.moveTo(cap[0]!, cap[1]!);
      for (const h of mine) ctx.lineTo(h.x, h.y);
      ctx.lineTo(cap[cap.length - 2]!, cap[cap.length - 1]!);
      ctx.setLineDash([3 * px, 3 * px]);
      ctx.strokeStyle = "rgba(255, 120, 120, 0.9)";
      ctx.lineWidth = px;
      ctx.stroke();
      ctx.setLineDash([]);
    }
    const size = CAP_HANDLE_PX * 0.75 * px;
    for (const h of handles) {
      ctx.beginPath();
      ctx.moveTo(h.x, h.y - size);
      ctx.lineTo(h.x + size, h.y);
      ctx.lineTo(h.x, h.y + size);
      ctx.lineTo(h.x - size, h.y);
      ctx.closePath();
      ctx.fillStyle = CAP_COLOR;
      ctx.fill();
      ctx.strokeStyle = "#ffffff";
      ctx.lineWidth = px;
      ctx.stroke();
    }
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
