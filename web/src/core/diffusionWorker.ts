/**
 * The diffused view's solver off the page's thread: a Web Worker with its own instance of the
 * core, answering `solve` requests with pictures (`DiffusionSolver`): the picture after the
 * first iteration, then, unless a newer request has come in meanwhile, the converged one (a
 * preview gets the first alone: the full resolution follows it once the pointer rests). Only
 * the newest request waiting is solved; the ones it replaced get no answer. So while the user
 * drags, each new scene shows after one iteration, and once the pointer rests the solve of the
 * last one runs to its end.
 */
import { loadCore } from "./wasm";
import { DiffusionSolver, type DiffusionPicture } from "./diffusionSolver";
import type { SceneDoc } from "../doc/scene";

export type DiffusionRequest = { type: "solve"; id: number; scene: SceneDoc; scale: number } | { type: "free" };

export type DiffusionReply =
  /** `final`: the last picture of request `id` (converged, or given up). */
  | { type: "picture"; id: number; pixels: Uint8ClampedArray; width: number; height: number; scale: number; converged: boolean; final: boolean; solveMs: number }
  /** Request `id` was left after its first picture for a newer one. */
  | { type: "dropped"; id: number }
  | { type: "error"; id: number; message: string };

type Solve = Extract<DiffusionRequest, { type: "solve" }>;

const solver = loadCore().then((core) => {
  const s = new DiffusionSolver(core);
  warmUp(s);
  return s;
});

/**
 * A few small solves before the first request: the browser compiles the solver's hot
 * WebAssembly functions with its optimising tier only once they have run a while, and the first
 * picture the user asks for should not wait for that.
 */
function warmUp(s: DiffusionSolver): void {
  const scene: SceneDoc = {
    format: "xbsc",
    version: 1,
    canvas: { width: 160, height: 120, background: "#ffffff" },
    strokes: [
      {
        id: "warm-up",
        degree: 3,
        points: [20, 60, 100, 140].map((x, i) => ({ x, y: 40 + 12 * i, r: [10, 14], color: ["#ff0000", "#0000ff"] })),
      },
    ],
  };
  try {
    for (let i = 0; i < 4; i++) {
      scene.strokes[0]!.points[1]!.y += 3;
      s.solve(structuredClone(scene), 1);
    }
  } finally {
    s.free();
  }
}
/** The newest request not yet started; a `free` bumps the generation, which ends a solve. */
let waiting: Solve | null = null;
let generation = 0;
let pumping = false;

self.onmessage = (event: MessageEvent<DiffusionRequest>) => {
  const request = event.data;
  if (request.type === "free") {
    waiting = null;
    generation++;
    // Between two parts of a solve at most (messages come in while this thread yields).
    void solver.then((s) => s.free(), () => {});
    return;
  }
  waiting = request;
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
      s = await solver;
    } catch (e) {
      if (waiting) reply({ type: "error", id: waiting.id, message: `The WebAssembly core failed to load in the solver's worker: ${String(e)}` });
      waiting = null;
      return;
    }
    while (waiting) {
      const request = waiting;
      waiting = null;
      await solve(s, request);
      await yieldToMessages();
    }
  } finally {
    pumping = false;
  }
}

async function solve(s: DiffusionSolver, request: Solve): Promise<void> {
  const started = performance.now();
  const at = generation;
  // With the time the worker spent on the request so far (for the e2e measurement).
  const send = (picture: DiffusionPicture, final: boolean) =>
    reply({ type: "picture", id: request.id, final, solveMs: performance.now() - started, ...picture }, [picture.pixels.buffer as ArrayBuffer]);
  try {
    const run = s.start(request.scene, request.scale);
    const first = run.first();
    // A preview is asked for while the user drags, and the full resolution follows once the
    // pointer rests: its first picture is all it needs, and the worker is free for the next.
    const done = first.converged || request.scale < 1;
    send(first, done);
    if (done) return;
    await yieldToMessages();
    if (generation !== at) return;
    if (waiting) {
      reply({ type: "dropped", id: request.id });
      return;
    }
    send(run.rest(), true);
  } catch (e) {
    // A failed solve may leave a session half-updated: the next request starts afresh.
    s.free();
    reply({ type: "error", id: request.id, message: e instanceof Error ? e.message : String(e) });
  }
}

function reply(message: DiffusionReply, transfer: Transferable[] = []): void {
  (self as unknown as Worker).postMessage(message, transfer);
}
