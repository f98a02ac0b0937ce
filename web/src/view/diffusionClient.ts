/**
 * The page's side of the diffused view's solver (`core/diffusionWorker.ts`): one request in the
 * worker at a time, and while it runs only the newest next one waits (a drag's intermediate
 * scenes are skipped, never queued). Each picture comes back with the scene it shows and the
 * caller's note of the request.
 */
import type { SceneDoc } from "../doc/scene";
import type { DiffusionPicture } from "../core/diffusionSolver";
import type { DiffusionReply, DiffusionRequest } from "../core/diffusionWorker";

interface Asked<T> {
  scene: SceneDoc;
  scale: number;
  note: T;
}

export class DiffusionClient<T> {
  private readonly worker: Worker;
  private nextId = 1;
  /** The request the worker is solving (by id), and the one waiting for it. */
  private running: (Asked<T> & { id: number }) | null = null;
  private waiting: Asked<T> | null = null;
  /** Whether the worker may hold sessions (`release` frees them). */
  private holding = false;
  onPicture: (picture: DiffusionPicture, scene: SceneDoc, note: T) => void = () => {};
  onError: (message: string) => void = () => {};

  constructor() {
    this.worker = new Worker(new URL("../core/diffusionWorker.ts", import.meta.url), { type: "module" });
    this.worker.onmessage = (event: MessageEvent<DiffusionReply>) => this.received(event.data);
    this.worker.onerror = (event) => this.onError(`The diffusion solver's worker failed: ${event.message}`);
  }

  /** Ask for the picture of `scene` at `scale`; it replaces a request still waiting. */
  request(scene: SceneDoc, scale: number, note: T): void {
    this.waiting = { scene, scale, note };
    this.holding = true;
    this.send();
  }

  /** Forget the waiting request and the running one's answer, and free the worker's sessions. */
  release(): void {
    if (!this.holding) return;
    this.holding = false;
    this.waiting = null;
    // A reply to the running request is dropped (its id no longer matches).
    if (this.running) this.running.id = 0;
    this.post({ type: "free" });
  }

  private send(): void {
    if (this.running || !this.waiting) return;
    const asked = this.waiting;
    this.waiting = null;
    const id = this.nextId++;
    this.running = { ...asked, id };
    this.post({ type: "solve", id, scene: asked.scene, scale: asked.scale });
  }

  private received(reply: DiffusionReply): void {
    const running = this.running;
    this.running = null;
    if (running && running.id === reply.id) {
      if (reply.type === "picture") this.onPicture(reply, running.scene, running.note);
      else this.onError(reply.message);
    }
    this.send();
  }

  private post(message: DiffusionRequest): void {
    this.worker.postMessage(message);
  }
}
