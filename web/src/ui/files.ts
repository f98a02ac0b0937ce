/**
 * Files: open (the file chooser, the example gallery, a dropped file), save, New, and the PNG
 * and SVG exports. A file from outside goes through the core's validation; a refused file
 * leaves the drawing as it was and shows the core's lines, as `xbsc validate` prints them.
 */
import type { Core } from "../core/types";
import type { Editor } from "../editor/editor";
import type { CanvasDialog } from "./canvasDialog";
import { examples } from "./examples";
import { byId, download } from "./dom";
import { messageOf } from "../util/errors";

export class Files {
  /** The name Save uses, from the last opened file. */
  fileName = "drawing.json";

  constructor(
    private readonly editor: Editor,
    private readonly core: Core,
    private readonly fit: () => void,
    /** Where a dropped file that is not a scene goes: the tracing image. */
    private readonly dropImage: (file: File) => void,
    private readonly canvasDialog: CanvasDialog,
  ) {}

  /** Wire the toolbar's file buttons, the gallery and dropping onto `dropZone`. */
  mount(dropZone: HTMLElement, dropHint: HTMLElement): void {
    const openInput = byId<HTMLInputElement>("open-file");
    openInput.addEventListener("change", async () => {
      const file = openInput.files?.[0];
      openInput.value = "";
      if (file) this.openText(file.name, await file.text());
    });
    byId("open").addEventListener("click", () => this.open());
    byId("save").addEventListener("click", () => this.save());
    byId("new").addEventListener("click", () => this.askCanvas("new"));
    byId("canvas-settings").addEventListener("click", () => this.askCanvas("edit"));
    const gallery = byId<HTMLSelectElement>("examples");
    for (const ex of examples) gallery.append(new Option(ex.name, ex.name));
    gallery.addEventListener("change", () => {
      const ex = examples.find((e) => e.name === gallery.value);
      gallery.value = "";
      if (ex) this.openText(`${ex.name}.json`, ex.text);
    });
    byId("export-svg").addEventListener("click", () => this.exportSvg());
    byId("export-png").addEventListener("click", () => this.exportPng());
    dropZone.addEventListener("dragover", (e) => {
      e.preventDefault();
      dropHint.hidden = false;
    });
    dropZone.addEventListener("dragleave", () => (dropHint.hidden = true));
    dropZone.addEventListener("drop", (e) => {
      e.preventDefault();
      dropHint.hidden = true;
      const file = e.dataTransfer?.files[0];
      if (!file) return;
      if (/\.(json|svg)$/i.test(file.name)) void file.text().then((t) => this.openText(file.name, t));
      else this.dropImage(file);
    });
  }

  open(): void {
    byId<HTMLInputElement>("open-file").click();
  }

  /**
   * Open a scene file's text, or an SVG that Export wrote (the scene it carries); on refusal the
   * drawing is unchanged and the core's lines show.
   */
  openText(name: string, text: string): boolean {
    try {
      const svg = /\.svg$/i.test(name) || text.trimStart().startsWith("<");
      const scene = svg ? this.core.sceneFromSvg(text) : this.core.normalizeScene(text);
      this.editor.loadScene(scene);
      this.fileName = `${name.replace(/\.(json|svg)$/i, "")}.json`;
      this.fit();
      this.editor.say(`Opened ${name}`);
      return true;
    } catch (e) {
      const lines = messageOf(e)
        .split("\n")
        .map((line) => `${name}: ${line}`);
      this.editor.say(`${name} was not opened; the drawing is unchanged.\n${lines.join("\n")}`, true);
      return false;
    }
  }

  save(): void {
    const editor = this.editor;
    try {
      // The core's own text, checked on the way: the file the CLI would write.
      const text = this.core.sceneText(editor.document.scene);
      download(this.fileName, text.endsWith("\n") ? text : `${text}\n`, "application/json");
      const n = editor.pending.length;
      editor.say(`Saved ${this.fileName}${n ? ` (the ${n} ungrouped points are not in the file)` : ""}`);
    } catch (e) {
      editor.say(`Not saved: ${messageOf(e)}`, true);
    }
  }

  /** New asks for the canvas (the last one's settings to start from); Canvas… changes it. */
  askCanvas(purpose: "new" | "edit"): void {
    void this.canvasDialog
      .ask(this.editor.scene.canvas, purpose === "new" ? "New drawing: canvas" : "Canvas")
      .then((canvas) => {
        if (!canvas) return;
        if (purpose === "edit") {
          this.editor.setCanvas(canvas);
          return;
        }
        this.editor.newDrawing(canvas);
        this.fileName = "drawing.json";
        this.fit();
        this.editor.say("New drawing (Ctrl+Z brings the last one back)");
      });
  }

  private base(): string {
    return this.fileName.replace(/\.json$/, "");
  }

  exportSvg(): void {
    try {
      download(`${this.base()}.svg`, this.core.svg(this.editor.scene), "image/svg+xml");
      this.editor.say(`Exported ${this.base()}.svg`);
    } catch (e) {
      this.editor.say(`SVG export failed: ${messageOf(e)}`, true);
    }
  }

  /** The picture of the view on screen, at one pixel per canvas pixel. */
  exportPng(): void {
    const editor = this.editor;
    const mode = editor.view === "diffused" ? "diffuse" : editor.view === "flat" ? "flat" : "outline";
    try {
      download(`${this.base()}-${mode}.png`, this.core.png(editor.scene, mode) as Uint8Array<ArrayBuffer>, "image/png");
      editor.say(`Exported ${this.base()}-${mode}.png`);
    } catch (e) {
      editor.say(`PNG export failed: ${messageOf(e)}`, true);
    }
  }
}
