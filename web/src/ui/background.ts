/**
 * The image to trace over: loaded from a file (or dropped), shown under the drawing at the
 * chosen opacity, and kept in the browser's storage (injected, as the autosave's is) for a
 * reload when it has room.
 */
import type { Editor } from "../editor/editor";
import type { KeyValueStore } from "../editor/autosave";
import type { Stage } from "../view/stage";

export const BACKGROUND_KEY = "xbsc.editor.background";

export interface BackgroundControls {
  /** The opacity slider, 0 to 1. */
  opacity: HTMLInputElement;
  /** Button that opens the file chooser, and the hidden file input it clicks. */
  choose: HTMLElement;
  file: HTMLInputElement;
  clear: HTMLElement;
}

type Store = KeyValueStore & { removeItem(key: string): void };

export class Background {
  constructor(
    private readonly editor: Editor,
    private readonly stage: Stage,
    private readonly store: Store,
    private readonly controls: BackgroundControls,
  ) {
    controls.choose.addEventListener("click", () => controls.file.click());
    controls.file.addEventListener("change", () => {
      const file = controls.file.files?.[0];
      controls.file.value = "";
      if (file) void this.load(file);
    });
    controls.opacity.addEventListener("input", () => {
      if (stage.background) stage.background.opacity = controls.opacity.valueAsNumber;
      stage.invalidate();
    });
    controls.clear.addEventListener("click", () => this.clear());
  }

  /** Show the image kept from the last session, if any. */
  restore(): void {
    try {
      const kept = JSON.parse(this.store.getItem(BACKGROUND_KEY) ?? "null") as { name?: unknown; url?: unknown } | null;
      if (kept && typeof kept.name === "string" && typeof kept.url === "string" && kept.url.startsWith("data:image/")) {
        const name = kept.name;
        void fetch(kept.url)
          .then((r) => r.blob())
          .then((blob) => this.show(blob, name))
          .catch(() => this.store.removeItem(BACKGROUND_KEY));
      }
    } catch {
      this.store.removeItem(BACKGROUND_KEY);
    }
  }

  async load(file: File): Promise<void> {
    try {
      const image = await this.show(file, file.name);
      this.editor.say(`Background image ${file.name} (${image.width}×${image.height})`);
      this.keep(file);
    } catch {
      this.editor.say(`The background image ${file.name} could not be loaded: not an image this browser can decode`, true);
    }
  }

  clear(): void {
    this.store.removeItem(BACKGROUND_KEY);
    this.stage.background = null;
    this.stage.invalidate();
  }

  private async show(blob: Blob, name: string): Promise<ImageBitmap> {
    const image = await createImageBitmap(blob);
    this.stage.background = { image, name, opacity: this.controls.opacity.valueAsNumber };
    this.stage.invalidate();
    return image;
  }

  /** Keep the image for a reload too, as a data URL, when the storage has room. */
  private keep(file: File): void {
    const reader = new FileReader();
    reader.onload = () => {
      try {
        this.store.setItem(BACKGROUND_KEY, JSON.stringify({ name: file.name, url: reader.result }));
      } catch {
        this.store.removeItem(BACKGROUND_KEY);
        this.editor.say(`Background image ${file.name} shown, but too large to keep in this browser for a reload`);
      }
    };
    reader.readAsDataURL(file);
  }
}
