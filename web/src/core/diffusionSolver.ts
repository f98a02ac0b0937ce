/**
 * The diffused view's solves, one request at a time: the picture of a scene at a scale, solved
 * to convergence. It keeps two warm solver sessions, one at full resolution and one at the
 * preview scale the stage uses while the user drags, so that each scale's next solve starts
 * from its own last solution: after a drag at the preview scale, the full-resolution solve
 * re-solves only what the drag changed since the last full-resolution picture (see
 * `Resolver` in crates/xbsc-diffuse), never from a cold start.
 *
 * The page runs this in a Web Worker (`diffusionWorker.ts`), so that no solve blocks it.
 */
import type { SceneDoc } from "../doc/scene";
import type { Core, DiffusionView } from "./types";

/** The solver's iterations per call (its own default limit, `SolveOptions::DEFAULT`). */
const ITERATIONS_PER_CALL = 200;
/**
 * Iterations before the first picture of a solve is shown: one gives a picture close to the
 * converged one (the solver starts from the last solution, or from its coarse levels' nested
 * start) at about a third of the cost; the converged one follows.
 */
const FIRST_ITERATIONS = 1;
/** Calls before a solve that has not converged is given up (its last picture stays). */
const MAX_CALLS = 5;

export interface DiffusionPicture {
  /** RGBA8, width × height × 4. */
  pixels: Uint8ClampedArray;
  width: number;
  height: number;
  scale: number;
  /** Whether the solver reached its tolerance (false: given up after `MAX_CALLS` calls). */
  converged: boolean;
}

export class DiffusionSolver {
  /** By role: the full-resolution session and the preview one (any scale below 1). */
  private readonly views = new Map<"full" | "preview", DiffusionView>();
  /** By role: the ids of the strokes of the scene the session has, in order (see `start`). */
  private readonly strokes = new Map<"full" | "preview", string>();

  constructor(private readonly core: Core) {}

  /**
   * The solve of `scene` at `scale`, from the last solution at that scale: its `first` picture
   * after the first iteration, then (unless that one converged) the `rest`.
   */
  start(scene: SceneDoc, scale: number): DiffusionRun {
    const role = scale === 1 ? "full" : "preview";
    const { width, height } = scene.canvas;
    let view = this.views.get(role);
    if (view && (view.scale !== scale || view.width !== Math.round(width * scale) || view.height !== Math.round(height * scale))) {
      // Another size starts cold.
      view.free();
      view = undefined;
      this.views.delete(role);
    }
    // An edit of the scene the session has: the same strokes, some of them changed. (Another
    // drawing is solved warm too, but its problem is built afresh: a first picture helps.)
    const ids = JSON.stringify(scene.strokes.map((s) => s.id));
    const warm = view !== undefined && this.strokes.get(role) === ids;
    if (view) {
      view.update(scene);
    } else {
      view = this.core.diffusion(scene, scale);
      this.views.set(role, view);
    }
    this.strokes.set(role, ids);
    return new DiffusionRun(view, scale, warm);
  }

  /**
   * The whole solve of `scene` at `scale` (see `start`); `progress` gets the first picture when
   * the solve is cold and that picture has not converged. A warm solve (an edit of the scene
   * the session solved last at this size: the same strokes) goes to its end at once: it
   * re-solves only what changed, from the last solution, and a picture after its first
   * iteration would cost it a restart (the solver's hierarchy built again) and a picture more.
   */
  solve(scene: SceneDoc, scale: number, progress: (picture: DiffusionPicture) => void = () => {}): DiffusionPicture {
    const run = this.start(scene, scale);
    if (run.warm) return run.rest();
    const first = run.first();
    if (first.converged) return first;
    progress(first);
    return run.rest();
  }

  /** Drop both sessions (their memory is the canvas size times a few floats each). */
  free(): void {
    for (const view of this.views.values()) view.free();
    this.views.clear();
    this.strokes.clear();
  }
}

/** One solve, in two parts (see `DiffusionSolver.start`); valid until its solver's next `start` or `free`. */
export class DiffusionRun {
  constructor(
    private readonly view: DiffusionView,
    private readonly scale: number,
    /** Whether this is an edit of the scene the session had (see `DiffusionSolver.solve`). */
    readonly warm: boolean,
  ) {}

  first(): DiffusionPicture {
    return this.picture(this.view.iterate(FIRST_ITERATIONS));
  }

  rest(): DiffusionPicture {
    return this.picture(this.settle());
  }

  /**
   * `first` and `rest` without their pictures, for a solve made ahead of its showing (the
   * worker's `prepare`): the problem built and one iteration; whether it converged.
   */
  advance(): boolean {
    return this.view.iterate(FIRST_ITERATIONS);
  }

  settle(): boolean {
    let converged = false;
    for (let calls = 0; calls < MAX_CALLS && !converged; calls++) converged = this.view.iterate(ITERATIONS_PER_CALL);
    return converged;
  }

  /** Compose the picture now (the core keeps it for the next `first` or `rest` of this scene). */
  compose(): void {
    this.view.pixels();
  }

  private picture(converged: boolean): DiffusionPicture {
    const { view } = this;
    return { pixels: view.pixels(), width: view.width, height: view.height, scale: this.scale, converged };
  }
}
