/**
 * The page's side of the diffused view's solver (`core/diffusionWorker.ts`): each request goes to
 * the worker at once, which solves only the newest one waiting (a drag's intermediate scenes
 * are skipped). Each picture comes back with the scene it shows and the caller's note of the
 * request.
 */
import type { SceneDoc } from "../doc/scene";
import type { DiffusionReply, DiffusionRequest, FullPreparation } from "../core/diffusionWorker";
import { SceneSender } from "../core/sceneMessage";

export type DiffusionPictureReply = Extract<DiffusionReply, { type: "picture" }>;

export class DiffusionClient<T> {
  private readonly worker: Worker;
  private nextId = 1;
  /** The requests that may still be answered, by id. */
  private readonly asked = new Map<number, { scene: SceneDoc; note: T }>();
  /** The scenes sent to the worker, as edits of the last where they are (see `SceneMessage`). */
  private readonly scenes = new SceneSender();
  onPicture: (picture: DiffusionPictureReply, scene: SceneDoc, note: T) => void = () => {};
  onError: (message: string) => void = () => {};

  constructor() {
    this.worker = new Worker(new URL("../core/diffusionWorker.ts", import.meta.url), { type: "module" });
    this.worker.onmessage = (event: MessageEvent<DiffusionReply>) => this.received(event.data);
    this.worker.onerror = (event) => this.onError(`The diffusion solver's worker failed: ${event.message}`);
    // With a second core, a partner worker solves a share of the full-resolution channels at
    // the same time (see `DiffusionPartner`), through a port of its own with the worker.
    if ((navigator.hardwareConcurrency ?? 1) >= 2) {
      const partner = new Worker(new URL("../core/diffusionPartner.ts", import.meta.url), { type: "module" });
      const channel = new MessageChannel();
      partner.postMessage({ type: "port", port: channel.port2 }, [channel.port2]);
      this.post({ type: "partner", port: channel.port1 }, [channel.port1]);
      partner.onerror = (event) => this.post({ type: "partner-lost", message: event.message });
    }
  }

  /**
   * Ask for the picture of `scene` at `scale`, after a first picture at `preview` when given; it
   * replaces every earlier request not yet started.
   */
  request(scene: SceneDoc, scale: number, note: T, preview?: number): void {
    const id = this.nextId++;
    this.asked.set(id, { scene, note });
    this.post({ type: "solve", id, scene: this.scenes.message(scene), scale, ...(preview === undefined ? {} : { preview }) });
  }

  /**
   * Have the worker solve `scene` at `preview`, and at full resolution as far as `full` says,
   * while no request waits, so that a later request for it is answered at once (no picture
   * comes back for this).
   */
  prepare(scene: SceneDoc, preview: number, full: FullPreparation): void {
    this.post({ type: "prepare", scene: this.scenes.message(scene), preview, full });
  }

  /** How many requests sent their scene whole (the e2e test of a drag counts them). */
  get wholeScenes(): number {
    return this.scenes.wholeScenes;
  }

  /** Forget every request: their answers are dropped (the worker keeps its sessions, warm). */
  forget(): void {
    this.asked.clear();
  }

  private received(reply: DiffusionReply): void {
    const asked = this.asked.get(reply.id);
    if (!asked) return;
    // The worker answers in the order of the requests: the earlier ones will not be.
    for (const id of this.asked.keys()) if (id < reply.id) this.asked.delete(id);
    if (reply.type === "picture") this.onPicture(reply, asked.scene, asked.note);
    if (reply.type === "error") this.onError(reply.message);
    if (reply.type !== "picture" || reply.final) this.asked.delete(reply.id);
  }

  private post(message: DiffusionRequest, transfer: Transferable[] = []): void {
    this.worker.postMessage(message, transfer);
  }
}
