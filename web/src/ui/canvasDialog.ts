/**
 * The Canvas dialog: width, height, background colour and diffusion mode (inside the strokes,
 * or over the whole canvas so that outer colours show). What it returns has passed the core's
 * validation of a scene on that canvas; a refused value keeps the dialog open with the core's
 * message.
 */
import type { CanvasDoc, SceneDoc } from "../doc/scene";
import { byId } from "./dom";
import { messageOf } from "../util/errors";

export class CanvasDialog {
  private readonly dialog = byId<HTMLDialogElement>("canvas-dialog");
  private readonly form = byId<HTMLFormElement>("canvas-form");
  private readonly width = byId<HTMLInputElement>("canvas-width");
  private readonly height = byId<HTMLInputElement>("canvas-height");
  private readonly background = byId<HTMLInputElement>("canvas-background");
  private readonly diffusion = byId<HTMLSelectElement>("canvas-diffusion");
  private readonly error = byId("canvas-error");
  private pending: ((canvas: CanvasDoc | null) => void) | null = null;

  constructor(private readonly validate: (json: string) => SceneDoc) {
    this.form.addEventListener("submit", (e) => {
      e.preventDefault();
      const canvas = this.read();
      if (canvas) this.close(canvas);
    });
    byId("canvas-cancel").addEventListener("click", () => this.close(null));
    this.dialog.addEventListener("cancel", (e) => {
      e.preventDefault();
      this.close(null);
    });
    this.dialog.addEventListener("keydown", (e) => e.stopPropagation());
  }

  /** Show the dialog filled from `canvas`; resolves with the new canvas, or null on Cancel. */
  ask(canvas: CanvasDoc, title: string): Promise<CanvasDoc | null> {
    this.pending?.(null);
    byId("canvas-title").textContent = title;
    this.width.value = String(canvas.width);
    this.height.value = String(canvas.height);
    this.background.value = /^#[0-9a-fA-F]{6}/.test(canvas.background ?? "") ? canvas.background!.slice(0, 7) : "#ffffff";
    this.diffusion.value = canvas.diffusion ?? "strokes";
    this.error.textContent = "";
    this.dialog.showModal();
    this.width.focus();
    return new Promise((resolve) => (this.pending = resolve));
  }

  private close(canvas: CanvasDoc | null): void {
    this.dialog.close();
    const done = this.pending;
    this.pending = null;
    done?.(canvas);
  }

  /** The canvas the fields describe, checked by the core; null (and the reason shown) if refused. */
  private read(): CanvasDoc | null {
    const canvas: CanvasDoc = {
      width: this.width.value.trim() === "" ? Number.NaN : Number(this.width.value),
      height: this.height.value.trim() === "" ? Number.NaN : Number(this.height.value),
      background: this.background.value,
      diffusion: this.diffusion.value === "canvas" ? "canvas" : "strokes",
    };
    for (const [name, v] of [["width", canvas.width], ["height", canvas.height]] as const) {
      if (!Number.isFinite(v)) {
        this.error.textContent = `The canvas ${name} is empty or not a number`;
        return null;
      }
    }
    try {
      // The core's rules for a canvas (whole numbers, 1 to its largest size), as for a file.
      this.validate(JSON.stringify({ format: "xbsc", version: 1, canvas, strokes: [] }));
    } catch (e) {
      this.error.textContent = messageOf(e);
      return null;
    }
    return canvas;
  }
}
