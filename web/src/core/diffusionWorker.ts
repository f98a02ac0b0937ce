/**
 * The diffused view's solver off the page's thread: a Web Worker with its own instance of the
 * core, answering each `solve` request with its picture (`DiffusionSolver`). The page sends one
 * request at a time (`view/diffusionClient.ts`), so requests never queue up here.
 */
import { loadCore } from "./wasm";
import { DiffusionSolver } from "./diffusionSolver";
import type { SceneDoc } from "../doc/scene";

export type DiffusionRequest = { type: "solve"; id: number; scene: SceneDoc; scale: number } | { type: "free" };

export type DiffusionReply =
  | { type: "picture"; id: number; pixels: Uint8ClampedArray; width: number; height: number; scale: number; converged: boolean }
  | { type: "error"; id: number; message: string };

const solver = loadCore().then((core) => new DiffusionSolver(core));
// In order: each message waits for the one before (and the first for the core to load; a core
// that fails to load is reported to each request by `handle`).
let queue: Promise<unknown> = solver.catch(() => undefined);

self.onmessage = (event: MessageEvent<DiffusionRequest>) => {
  const request = event.data;
  queue = queue.then(() => handle(request));
};

async function handle(request: DiffusionRequest): Promise<void> {
  let s: DiffusionSolver;
  try {
    s = await solver;
  } catch (e) {
    if (request.type === "solve") reply({ type: "error", id: request.id, message: `The WebAssembly core failed to load in the solver's worker: ${String(e)}` });
    return;
  }
  if (request.type === "free") {
    s.free();
    return;
  }
  try {
    const picture = s.solve(request.scene, request.scale);
    reply({ type: "picture", id: request.id, ...picture }, [picture.pixels.buffer as ArrayBuffer]);
  } catch (e) {
    // A failed solve may leave a session half-updated: the next request starts afresh.
    s.free();
    reply({ type: "error", id: request.id, message: e instanceof Error ? e.message : String(e) });
  }
}

function reply(message: DiffusionReply, transfer: Transferable[] = []): void {
  (self as unknown as Worker).postMessage(message, transfer);
}
