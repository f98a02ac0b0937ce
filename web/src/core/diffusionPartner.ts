/**
 * The diffusion worker's partner (see `DiffusionPartner` in `diffusionSolver.ts`): a second Web
 * Worker with its own instance of the core, holding a copy of the worker's full-resolution
 * session that solves the channels `PARTNER_CHANNELS` (blue, and alpha with translucent colours)
 * while the worker solves the others, on the other core. It talks to the worker alone, through
 * the port the page hands it, and does what the worker's session does, in the same order.
 */
import { loadCore } from "./wasm";
import { PARTNER_CHANNELS, warmUp, type PartnerStep } from "./diffusionSolver";
import type { DiffusionView } from "./types";
import type { SceneDoc } from "../doc/scene";
import { SceneReceiver, type SceneMessage } from "./sceneMessage";

/** From the worker (its scenes as edits of the last where they are: see `SceneMessage`). */
export type PartnerRequest =
  | { type: "open"; scene: SceneMessage; scale: number }
  | { type: "update"; scene: SceneMessage }
  | { type: "build" }
  | { type: "step"; iterations: number }
  | { type: "adopt"; planes: Array<[number, Float32Array]>; converged: boolean }
  | { type: "free" };

/** To the worker: each `step` is answered, in order. */
export type PartnerReply = ({ type: "stepped" } & PartnerStep) | { type: "failed"; message: string };

const core = loadCore().then(async (c) => {
  await warmUp(c);
  return c;
});
let view: DiffusionView | null = null;
/** Why the session cannot step (a failed open, update or adoption), until the next open. */
let broken: string | null = null;
/** The requests in order: each waits for the core, then runs. */
let queue: Promise<void> = Promise.resolve();

/** A request with its scene made whole. */
type Request =
  | Exclude<PartnerRequest, { scene: SceneMessage }>
  | (Omit<Extract<PartnerRequest, { type: "open" }>, "scene"> & { scene: SceneDoc })
  | (Omit<Extract<PartnerRequest, { type: "update" }>, "scene"> & { scene: SceneDoc });

/** The scenes of the worker's messages, taken as they arrive. */
const scenes = new SceneReceiver();

self.onmessage = (event: MessageEvent<{ type: "port"; port: MessagePort }>) => {
  const port = event.data.port;
  port.onmessage = (message: MessageEvent<PartnerRequest>) => {
    const sent = message.data;
    let request: Request | Error;
    try {
      request = "scene" in sent ? { ...sent, scene: scenes.received(sent.scene) } : sent;
    } catch (e) {
      request = e instanceof Error ? e : new Error(String(e));
    }
    queue = queue.then(() => (request instanceof Error ? void (broken = request.message) : handle(port, request)));
  };
};

async function handle(port: MessagePort, request: Request): Promise<void> {
  let c;
  try {
    c = await core;
  } catch (e) {
    if (request.type === "step") port.postMessage({ type: "failed", message: `The WebAssembly core failed to load in the solver's partner: ${String(e)}` } satisfies PartnerReply);
    return;
  }
  try {
    switch (request.type) {
      case "open":
        view?.free();
        broken = null;
        view = c.diffusion(request.scene, request.scale);
        view.share(PARTNER_CHANNELS);
        break;
      case "update":
        view?.update(request.scene);
        break;
      case "build":
        view?.build();
        break;
      case "adopt":
        for (const [channel, plane] of request.planes) view?.adopt(channel, plane, request.converged);
        break;
      case "free":
        view?.free();
        view = null;
        break;
      case "step": {
        if (!view || broken) throw new Error(broken ?? "no session to step: open one first");
        const converged = view.iterate(request.iterations);
        const planes: Array<[number, Float32Array]> = [];
        const count = view.channelCount();
        for (let channel = 0; channel < count; channel++) if (PARTNER_CHANNELS & (1 << channel)) planes.push([channel, view.channel(channel)]);
        port.postMessage({ type: "stepped", converged, planes } satisfies PartnerReply, planes.map(([, plane]) => plane.buffer as ArrayBuffer));
        break;
      }
    }
  } catch (e) {
    const message = e instanceof Error ? e.message : String(e);
    if (request.type === "step") port.postMessage({ type: "failed", message } satisfies PartnerReply);
    else broken = message;
  }
}
