/**
 * The diffused view's solver off the page's thread: a Web Worker with its own instance of the
 * core, answering `solve` requests with pictures (`DiffusionSolver`). A cold solve sends the
 * picture after its first iteration, then, unless a newer request has come in meanwhile, the
 * converged one; a warm one (an edit re-solved from the last solution) sends the converged
 * picture alone; a preview gets its first picture alone (the full resolution follows it once
 * the pointer rests). A request with a `preview` scale (the switch to the view) sends that
 * preview's first picture before the full resolution. Only the newest request waiting is
 * solved; the ones it replaced get no answer. So while the user drags, each new scene shows
 * after one iteration, and once the pointer rests the solve of the last one runs to its end.
 *
 * While the page shows another view it sends `prepare` once the drawing rests: the worker then
 * solves the scene at the preview scale and at full resolution, without pictures, whenever no
 * request waits (between its parts, a request comes first and the rest of the preparation is
 * left; the problems are built in slices of strokes, each a part), so that a switch to the
 * view finds both solved: its pictures need only be composed.
 *
 * The page may hand it a port to a partner worker (`diffusionPartner.ts`, see
 * `DiffusionPartner`): the full-resolution solves are then shared with it, a channel or two on
 * each core, and its part comes back over the port; the picture is the same to the bit.
 */
import { loadCore } from "./wasm";
import { DiffusionSolver, PartnerFailed, portPartner, warmUp, type DiffusionPicture } from "./diffusionSolver";
import type { SceneDoc } from "../doc/scene";
import { SceneReceiver, type SceneMessage } from "./sceneMessage";

export type DiffusionRequest =
  /** The port to the partner worker that shares the full-resolution solves (see `DiffusionPartner`). */
  | { type: "partner"; port: MessagePort }
  /** The partner worker failed (its error event): solve alone. */
  | { type: "partner-lost"; message: string }
  /** `preview`: a scale below `scale` whose first picture is sent first. */
  | { type: "solve"; id: number; scene: SceneMessage; scale: number; preview?: number }
  /** Solve `scene` at `preview`, and at full resolution as far as `full` says, ahead of a switch to the view. */
  | { type: "prepare"; scene: SceneMessage; preview: number; full: FullPreparation };

/**
 * How far a preparation takes the full resolution: not at all, its problem built (in slices,
 * so that the worker stays ready for a request), or solved too (its iterations, tens of ms
 * each, are parts a request waits for).
 */
export type FullPreparation = "none" | "built" | "solved";

export type DiffusionReply =
  /** `final`: the last picture of request `id` (converged, or given up). */
  | { type: "picture"; id: number; pixels: Uint8ClampedArray; width: number; height: number; scale: number; converged: boolean; final: boolean; solveMs: number }
  /** Request `id` was left after its first picture for a newer one. */
  | { type: "dropped"; id: number }
  | { type: "error"; id: number; message: string };

/**
 * The strokes of a slice of a preparation's problem build (see `prepare`): some 8 ms of the
 * core's at full resolution on a 700² canvas of small strokes, in Chromium here.
 */
const PREPARE_SLICE_STROKES = 100;

/** A request with its scene made whole (see `SceneReceiver`). */
type Solve = Omit<Extract<DiffusionRequest, { type: "solve" }>, "scene"> & { scene: SceneDoc };
type Prepare = Omit<Extract<DiffusionRequest, { type: "prepare" }>, "scene"> & { scene: SceneDoc };

/** The scenes of the page's messages, sent as edits of the last where they are (see `SceneMessage`). */
const scenes = new SceneReceiver();

/** The port to the partner (`diffusionPartner.ts`), when the page made one: before any request. */
let partnerPort: MessagePort | null = null;
const loaded = loadCore().then(async (core) => {
  await warmUp(core);
  return core;
});
let solver: Promise<DiffusionSolver> | null = null;
/** Fails the partner's pending and later steps (see `portPartner`). */
let lost: ((message: string) => void) | null = null;
/** The newest request not yet started. */
let waiting: Solve | null = null;
/** The newest preparation not yet started (done when no request waits). */
let ahead: Prepare | null = null;
let pumping = false;

self.onmessage = (event: MessageEvent<DiffusionRequest>) => {
  const request = event.data;
  if (request.type === "partner") partnerPort = request.port;
  else if (request.type === "partner-lost") {
    partnerPort = null;
    lost?.(request.message);
  } else if (request.type === "prepare") ahead = { ...request, scene: scenes.received(request.scene) };
  else waiting = { ...request, scene: scenes.received(request.scene) };
  void pump();
};

/** Let the messages that came in meanwhile be handled. */
const yieldToMessages = (() => {
  const channel = new MessageChannel();
  let resume: (() => void) | null = null;
  channel.port1.onmessage = () => resume?.();
  return () =>
    new Promise<void>((done) => {
      resume = done;
      channel.port2.postMessage(null);
    });
})();

async function pump(): Promise<void> {
  if (pumping) return;
  pumping = true;
  try {
    let s: DiffusionSolver;
    try {
      if (!solver) {
        const partner = partnerPort ? portPartner(partnerPort) : null;
        lost = partner?.lost ?? null;
        solver = loaded.then((core) => new DiffusionSolver(core, partner));
      }
      s = await solver;
    } catch (e) {
      if (waiting) reply({ type: "error", id: waiting.id, message: `The WebAssembly core failed to load in the solver's worker: ${String(e)}` });
      waiting = null;
      return;
    }
    while (waiting || ahead) {
      if (waiting) {
        const request = waiting;
        waiting = null;
        await solve(s, request);
      } else if (ahead) {
        const request = ahead;
        ahead = null;
        await prepare(s, request);
      }
      await yieldToMessages();
    }
  } finally {
    pumping = false;
  }
}

async function solve(s: DiffusionSolver, request: Solve): Promise<void> {
  const started = performance.now();
  // With the time the worker spent on the request so far (for the e2e measurement).
  const send = (picture: DiffusionPicture, final: boolean) => {
    reply({ type: "picture", id: request.id, final, solveMs: performance.now() - started, ...picture }, [picture.pixels.buffer as ArrayBuffer]);
    s.pay();
  };
  /** After a picture: whether to leave the request (a newer one waits). */
  const superseded = async (): Promise<boolean> => {
    await yieldToMessages();
    if (!waiting) return false;
    reply({ type: "dropped", id: request.id });
    return true;
  };
  try {
    if (request.preview !== undefined && request.preview < request.scale) {
      send(await s.start(request.scene, request.preview).first(), false);
      if (await superseded()) return;
    }
    const run = s.start(request.scene, request.scale);
    if (run.warm) {
      // A warm solve re-solves only what changed: its converged picture comes about as soon
      // as a first one would (see `DiffusionSolver.solve`). A preview is asked for while the
      // user drags, and the full resolution follows once the pointer rests: its first picture
      // is all it needs, and the worker is free for the next.
      send(await (request.scale < 1 ? run.first() : run.rest()), true);
      if (request.scale < 1) await buildAhead(s, request.scene);
      return;
    }
    const first = await run.first();
    const done = first.converged || request.scale < 1;
    send(first, done);
    if (request.scale < 1) await buildAhead(s, request.scene);
    if (done) return;
    if (await superseded()) return;
    send(await run.rest(), true);
  } catch (e) {
    // A failed solve may leave a session half-updated: the next request starts afresh (alone
    // when the partner failed).
    s.free(e instanceof PartnerFailed);
    reply({ type: "error", id: request.id, message: e instanceof Error ? e.message : String(e) });
  }
}

/**
 * After a preview (a drag's), the full resolution's problem of its scene built while no request
 * waits: the drag's last scene is the one its release asks for, whose solve then starts at once
 * (the worker and its partner build it, a few ms each, between the previews).
 */
async function buildAhead(s: DiffusionSolver, scene: SceneDoc): Promise<void> {
  await yieldToMessages();
  if (waiting || ahead) return;
  s.start(scene, 1).build();
}

/**
 * Solve `request.scene` at the preview scale, then at full resolution as far as `full` says,
 * each to its end, with a yield to the messages between parts: a request that came in
 * meanwhile, or a newer preparation, leaves the rest (the sessions keep what was done, and the
 * next solve goes on from it). Errors are dropped: the request that shows the scene reports
 * them.
 */
async function prepare(s: DiffusionSolver, request: Prepare): Promise<void> {
  const left = async (): Promise<boolean> => {
    await yieldToMessages();
    return waiting !== null || ahead !== null;
  };
  try {
    for (const scale of new Set(request.full === "none" ? [request.preview] : [request.preview, 1])) {
      const run = s.start(request.scene, scale);
      // The problem a slice at a time (a thousand strokes take some 170 ms at full resolution):
      // a request that comes in meanwhile waits for one slice, not for the whole.
      while (!run.buildSome(PREPARE_SLICE_STROKES)) if (await left()) return;
      if (scale === 1 && request.full === "built") return;
      if (await left()) return;
      if (!(await run.advance())) {
        if (await left()) return;
        await run.settle();
      }
      run.compose();
      s.pay();
      if (await left()) return;
    }
  } catch (e) {
    s.free(e instanceof PartnerFailed);
  }
}

function reply(message: DiffusionReply, transfer: Transferable[] = []): void {
  (self as unknown as Worker).postMessage(message, transfer);
}
