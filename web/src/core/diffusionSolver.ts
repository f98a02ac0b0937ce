/**
 * The diffused view's solves, one request at a time: the picture of a scene at a scale, solved
 * to convergence. It keeps two warm solver sessions, one at full resolution and one at the
 * preview scale the stage uses while the user drags, so that each scale's next solve starts
 * from its own last solution: after a drag at the preview scale, the full-resolution solve
 * re-solves only what the drag changed since the last full-resolution picture (see
 * `Resolver` in crates/xbsc-diffuse), never from a cold start.
 *
 * The page runs this in a Web Worker (`diffusionWorker.ts`), so that no solve blocks it. With a
 * `DiffusionPartner` (a second worker, `diffusionPartner.ts`), the full-resolution session
 * shares its channels with the partner's copy of it: this one solves the first two (red and
 * green), the partner the rest, at the same time on the other core, and each adopts the other's
 * after every iteration call; the picture is the one a session solving all three gives, to the
 * bit. The preview session is small and solves alone.
 */
import type { SceneDoc } from "../doc/scene";
import type { Core, DiffusionView } from "./types";
import type { PartnerReply, PartnerRequest } from "./diffusionPartner";
import { warmUpScene } from "./warmUp";
import { SceneSender } from "./sceneMessage";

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
/** The channels a shared session solves here (bits, as the core's `solveChannels`); the partner solves the others. */
export const OWN_CHANNELS = 0b0011;
export const PARTNER_CHANNELS = 0b1100;
/**
 * The largest full-resolution session shared with the partner, in pixels (2²¹, about 1448² or a
 * little more than 1920 × 1080): its copy there costs as much memory again as the session (the
 * core's wasm memory grows by about 130 bytes a pixel for one), 270 MB at this size; beyond
 * it the worker solves alone.
 */
export const SHARED_MAX_PIXELS = 1 << 21;

/**
 * A copy of the full-resolution session elsewhere (another worker), which solves the channels
 * `PARTNER_CHANNELS` of the same scene: it is opened, updated and freed with this one, and each
 * `step` runs as this session's iteration call does.
 */
export interface DiffusionPartner {
  open(scene: SceneDoc, scale: number): void;
  update(scene: SceneDoc): void;
  /** `view.build()` there. */
  build(): void;
  /** `view.iterate(iterations)` there: whether it converged, and its channels of the solution. */
  step(iterations: number): Promise<PartnerStep>;
  /** This session's channels of the same step, for the partner to adopt. */
  adopt(planes: Array<[number, Float32Array]>, converged: boolean): void;
  free(): void;
}

export interface PartnerStep {
  converged: boolean;
  planes: Array<[number, Float32Array]>;
}

/** The partner failed: the solve cannot be finished with it (the solver then goes on alone). */
export class PartnerFailed extends Error {}

/**
 * The partner at the other end of `port` (the worker `diffusionPartner.ts`); `lost` fails its
 * pending and later steps (the page saw the partner's worker fail).
 */
export function portPartner(port: MessagePort): DiffusionPartner & { lost: (message: string) => void } {
  const pending: Array<{ done: (step: PartnerStep) => void; fail: (e: Error) => void }> = [];
  let failure: string | null = null;
  const fail = (message: string) => {
    failure ??= message;
    for (const p of pending.splice(0)) p.fail(new PartnerFailed(`The diffusion solver's partner failed: ${message}`));
  };
  port.onmessage = (event: MessageEvent<PartnerReply>) => {
    const reply = event.data;
    if (reply.type === "failed") return fail(reply.message);
    pending.shift()?.done(reply);
  };
  const post = (request: PartnerRequest, transfer: Transferable[] = []) => port.postMessage(request, transfer);
  // A drag's scenes go as the strokes it changed (see `SceneMessage`).
  const scenes = new SceneSender();
  return {
    open: (scene, scale) => post({ type: "open", scene: scenes.message(scene), scale }),
    update: (scene) => post({ type: "update", scene: scenes.message(scene) }),
    build: () => post({ type: "build" }),
    step(iterations) {
      if (failure !== null) return Promise.reject(new PartnerFailed(`The diffusion solver's partner failed: ${failure}`));
      return new Promise((done, fail) => {
        pending.push({ done, fail });
        post({ type: "step", iterations });
      });
    },
    adopt: (planes, converged) =>
      post(
        { type: "adopt", planes, converged },
        planes.map(([, plane]) => plane.buffer as ArrayBuffer),
      ),
    free: () => post({ type: "free" }),
    lost: fail,
  };
}

/**
 * A few small solves, for a worker (and its partner) before its first request (see
 * `warmUpScene`): scenes of their own, whose problems are built afresh, and edits of the last,
 * re-solved warm.
 */
export async function warmUp(core: Core): Promise<void> {
  const s = new DiffusionSolver(core);
  try {
    for (let seed = 0; seed < 3; seed++) await s.solve(warmUpScene(12, seed, 160, 120), 1);
    const scene = warmUpScene(12, 3, 160, 120);
    for (let edit = 0; edit < 3; edit++) {
      scene.strokes[0]!.points[1]!.y += 3;
      await s.solve(structuredClone(scene), 1);
    }
  } finally {
    s.free();
  }
}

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
  private readonly debts = new Debts();
  /** Whether the full-resolution session has a copy at the partner. */
  private shared = false;

  /** `partner`: see `DiffusionPartner`; without one every session solves all channels. */
  constructor(
    private readonly core: Core,
    private partner: DiffusionPartner | null = null,
  ) {}

  /**
   * The solve of `scene` at `scale`, from the last solution at that scale: its `first` picture
   * after the first iteration, then (unless that one converged) the `rest`.
   */
  start(scene: SceneDoc, scale: number): DiffusionRun {
    this.pay();
    const role = scale === 1 ? "full" : "preview";
    const { width, height } = scene.canvas;
    let view = this.views.get(role);
    if (view && (view.scale !== scale || view.width !== Math.round(width * scale) || view.height !== Math.round(height * scale))) {
      // Another size starts cold.
      this.drop(role);
      view = undefined;
    }
    // An edit of the scene the session has: the same strokes, some of them changed. (Another
    // drawing is solved warm too, but its problem is built afresh: a first picture helps.)
    const ids = JSON.stringify(scene.strokes.map((s) => s.id));
    const warm = view !== undefined && this.strokes.get(role) === ids;
    let partner: DiffusionPartner | null = null;
    if (view) {
      if (role === "full" && this.shared) partner = this.partner;
      view.update(scene);
      partner?.update(scene);
    } else {
      view = this.core.diffusion(scene, scale);
      this.views.set(role, view);
      if (role === "full") {
        if (view.width * view.height <= SHARED_MAX_PIXELS) partner = this.partner;
        this.shared = partner !== null;
      }
      if (partner) {
        view.share(OWN_CHANNELS);
        partner.open(scene, scale);
      }
    }
    this.strokes.set(role, ids);
    return new DiffusionRun(view, scale, warm, partner, this.debts);
  }

  /**
   * The whole solve of `scene` at `scale` (see `start`); `progress` gets the first picture when
   * the solve is cold and that picture has not converged. A warm solve (an edit of the scene
   * the session solved last at this size: the same strokes) goes to its end at once: it
   * re-solves only what changed, from the last solution, and a picture after its first
   * iteration would cost it a restart (the solver's hierarchy built again) and a picture more.
   */
  async solve(scene: SceneDoc, scale: number, progress: (picture: DiffusionPicture) => void = () => {}): Promise<DiffusionPicture> {
    const run = this.start(scene, scale);
    if (run.warm) return run.rest();
    const first = await run.first();
    if (first.converged) return first;
    progress(first);
    return run.rest();
  }

  /**
   * Drop both sessions (their memory is the canvas size times a few floats each), and the
   * partner's; `alone`: solve without the partner from now on (it failed).
   */
  free(alone = false): void {
    this.debts.forgive();
    for (const role of [...this.views.keys()]) this.drop(role);
    this.strokes.clear();
    if (alone) this.partner = null;
  }

  /**
   * Send the partner this side's channels of the last shared step (what it needs before its
   * next step): the worker calls it once a picture is posted, so that the copy does not hold
   * the picture up; the next start or step calls it otherwise.
   */
  pay(): void {
    this.debts.pay();
  }

  private drop(role: "full" | "preview"): void {
    this.views.get(role)?.free();
    this.views.delete(role);
    this.strokes.delete(role);
    if (role === "full" && this.shared) {
      this.partner?.free();
      this.shared = false;
    }
  }
}

/** What a shared step still owes the partner (see `DiffusionSolver.pay`). */
class Debts {
  private owed: (() => void) | null = null;

  owe(payment: () => void): void {
    this.pay();
    this.owed = payment;
  }

  pay(): void {
    const payment = this.owed;
    this.owed = null;
    payment?.();
  }

  forgive(): void {
    this.owed = null;
  }
}

/** One solve, in two parts (see `DiffusionSolver.start`); valid until its solver's next `start` or `free`. */
export class DiffusionRun {
  /** Whether the partner was asked to build its copy (see `buildSome`). */
  private partnerBuilding = false;

  constructor(
    private readonly view: DiffusionView,
    private readonly scale: number,
    /** Whether this is an edit of the scene the session had (see `DiffusionSolver.solve`). */
    readonly warm: boolean,
    private readonly partner: DiffusionPartner | null = null,
    private readonly debts: Debts = new Debts(),
  ) {}

  async first(): Promise<DiffusionPicture> {
    return this.picture(await this.iterate(FIRST_ITERATIONS));
  }

  async rest(): Promise<DiffusionPicture> {
    return this.picture(await this.settle());
  }

  /**
   * `first` and `rest` without their pictures, for a solve made ahead of its showing (the
   * worker's `prepare`): the problem built and one iteration; whether it converged.
   */
  advance(): Promise<boolean> {
    return this.iterate(FIRST_ITERATIONS);
  }

  async settle(): Promise<boolean> {
    let converged = false;
    for (let calls = 0; calls < MAX_CALLS && !converged; calls++) converged = await this.iterate(ITERATIONS_PER_CALL);
    return converged;
  }

  /**
   * Build the problem now, here and at the partner (see `DiffusionView.build`), so that the
   * solve starts at once when it is asked for.
   */
  build(): void {
    this.debts.pay();
    this.view.build();
    this.partner?.build();
  }

  /**
   * `build` a part at a time (see `DiffusionView.buildSome`), so that the caller can answer
   * other requests between the parts; true once built. The partner builds its copy whole, in
   * its own worker, when asked on the first part.
   */
  buildSome(strokes: number): boolean {
    if (!this.partnerBuilding) {
      this.partnerBuilding = true;
      this.debts.pay();
      this.partner?.build();
    }
    return this.view.buildSome(strokes);
  }

  /** One iteration call, here and at the partner at the same time, and the channels exchanged. */
  private async iterate(iterations: number): Promise<boolean> {
    const { view, partner } = this;
    if (!partner) return view.iterate(iterations);
    this.debts.pay();
    const theirs = partner.step(iterations);
    const mine = view.iterate(iterations);
    const { converged, planes } = await theirs;
    const count = view.channelCount();
    if (count === 0) return mine && converged;
    for (const [channel, plane] of planes) view.adopt(channel, plane, converged);
    // This side's channels go to the partner once the picture is on its way (`DiffusionSolver.pay`).
    this.debts.owe(() => {
      const own: Array<[number, Float32Array]> = [];
      for (let channel = 0; channel < count; channel++) if (OWN_CHANNELS & (1 << channel)) own.push([channel, view.channel(channel)]);
      partner.adopt(own, mine);
    });
    return mine && converged;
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
