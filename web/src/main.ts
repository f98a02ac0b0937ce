/**
 * eXpressiveDrawing: boot the core, restore the autosaved drawing (or open the eye example),
 * and wire the page to the editor.
 */
import { loadCore } from "./core/wasm";
import { Editor, type ViewMode } from "./editor/editor";
import { DrawTool } from "./editor/tools/draw";
import * as autosave from "./editor/autosave";
import { emptyScene, type SceneDoc } from "./doc/scene";
import { Stage } from "./view/stage";
import { PointWindow } from "./ui/pointWindow";
import { Panel } from "./ui/panel";
import { attachInput } from "./ui/input";
import { examples, startExample } from "./ui/examples";
import { byId, download } from "./ui/dom";

async function main(): Promise<void> {
  const status = byId("status");
  let core;
  try {
    core = await loadCore();
  } catch (e) {
    status.className = "error";
    status.textContent = `The WebAssembly core failed to load: ${e instanceof Error ? e.message : String(e)}`;
    return;
  }
  const editor = new Editor(core);
  const tool = new DrawTool(editor);
  const canvas = byId<HTMLCanvasElement>("stage");
  const stage = new Stage(canvas, editor, core);
  stage.onError = (m) => editor.say(m, true);
  new PointWindow(editor);
  new Panel(editor, core, stage, tool);

  const fit = () => editor.zoomToFit(canvas.clientWidth, canvas.clientHeight);
  let fileName = "drawing.json";

  // ---- start: the autosave, else the eye example ----
  const restored = autosave.load(localStorage, (text) => core.normalizeScene(text));
  if (restored && "saved" in restored) {
    editor.restore(restored.saved.drawing);
    editor.lastAttributes = restored.saved.lastAttributes;
    editor.setView(restored.saved.view);
    editor.say("Your last drawing, restored from this browser");
  } else {
    const first = startExample();
    let scene: SceneDoc = emptyScene();
    if (first) {
      try {
        scene = core.normalizeScene(first.text);
        fileName = `${first.name}.json`;
      } catch (e) {
        editor.say(`examples/${first.name}.json: ${e instanceof Error ? e.message : String(e)}`, true);
      }
    }
    editor.restore({ scene, pending: [] });
    if (restored && "error" in restored) editor.say(`Started afresh: ${restored.error}`, true);
    else editor.say("Click to place control points; right-click to make them a stroke. ? lists the shortcuts.");
  }
  fit();

  // ---- autosave after every change ----
  let saveQueued = false;
  let savedRevision = -1;
  editor.subscribe(() => {
    if (saveQueued || editor.revision === savedRevision) return;
    saveQueued = true;
    queueMicrotask(() => {
      saveQueued = false;
      savedRevision = editor.revision;
      if (!autosave.save(localStorage, editor)) editor.say("Autosave failed: this browser's storage is full or off", true);
    });
  });
  window.addEventListener("pagehide", () => autosave.save(localStorage, editor));

  // ---- status line, undo/redo buttons, view radios ----
  const undo = byId<HTMLButtonElement>("undo");
  const redo = byId<HTMLButtonElement>("redo");
  const views = [...document.querySelectorAll<HTMLInputElement>('input[name="view"]')];
  const syncChrome = () => {
    undo.disabled = !editor.canUndo;
    redo.disabled = !editor.canRedo;
    for (const radio of views) radio.checked = radio.value === editor.view;
    const m = editor.message;
    status.textContent = m?.text ?? "";
    status.className = m?.error ? "error" : "";
  };
  editor.subscribe(syncChrome);
  syncChrome();
  undo.addEventListener("click", () => editor.undo());
  redo.addEventListener("click", () => editor.redo());
  for (const radio of views) radio.addEventListener("change", () => radio.checked && editor.setView(radio.value as ViewMode));
  editor.subscribe(() => {
    if (editor.view !== "diffused") stage.releaseDiffusion();
  });
  byId("fit").addEventListener("click", fit);
  const help = byId<HTMLDialogElement>("help-dialog");
  byId("help").addEventListener("click", () => help.showModal());

  // ---- files ----
  const openScene = (name: string, text: string) => {
    try {
      const scene = core.normalizeScene(text);
      editor.loadScene(scene);
      fileName = name.endsWith(".json") ? name : `${name}.json`;
      fit();
      editor.say(`Opened ${name}`);
    } catch (e) {
      // The drawing stays as it was; the lines are the core's, as `xbsc validate` prints them.
      const lines = (e instanceof Error ? e.message : String(e)).split("\n").map((line) => `${name}: ${line}`);
      editor.say(`${name} was not opened; the drawing is unchanged.\n${lines.join("\n")}`, true);
    }
  };
  const openInput = byId<HTMLInputElement>("open-file");
  const open = () => openInput.click();
  openInput.addEventListener("change", async () => {
    const file = openInput.files?.[0];
    openInput.value = "";
    if (file) openScene(file.name, await file.text());
  });
  const save = () => {
    try {
      const text = JSON.stringify(core.normalizeScene(JSON.stringify(editor.scene)), null, 2);
      download(fileName, `${text}\n`, "application/json");
      editor.say(`Saved ${fileName}${editor.pending.length ? ` (the ${editor.pending.length} ungrouped points are not in the file)` : ""}`);
    } catch (e) {
      editor.say(`Not saved: ${e instanceof Error ? e.message : String(e)}`, true);
    }
  };
  byId("open").addEventListener("click", open);
  byId("save").addEventListener("click", save);
  byId("new").addEventListener("click", () => {
    const { width, height, background } = editor.scene.canvas;
    const scene = emptyScene(width, height);
    if (background) scene.canvas.background = background;
    editor.loadScene(scene);
    fileName = "drawing.json";
    editor.say("New drawing (Ctrl+Z brings the last one back)");
  });
  const gallery = byId<HTMLSelectElement>("examples");
  for (const ex of examples) gallery.append(new Option(ex.name, ex.name));
  gallery.addEventListener("change", () => {
    const ex = examples.find((e) => e.name === gallery.value);
    gallery.value = "";
    if (ex) openScene(`${ex.name}.json`, ex.text);
  });
  const base = () => fileName.replace(/\.json$/, "");
  byId("export-svg").addEventListener("click", () => {
    try {
      download(`${base()}.svg`, core.svg(editor.scene), "image/svg+xml");
      editor.say(`Exported ${base()}.svg`);
    } catch (e) {
      editor.say(`SVG export failed: ${e instanceof Error ? e.message : String(e)}`, true);
    }
  });
  byId("export-png").addEventListener("click", () => {
    // The picture of the view on screen, at one pixel per canvas pixel.
    const mode = editor.view === "diffused" ? "diffuse" : editor.view === "flat" ? "flat" : "outline";
    try {
      download(`${base()}-${mode}.png`, core.png(editor.scene, mode) as Uint8Array<ArrayBuffer>, "image/png");
      editor.say(`Exported ${base()}-${mode}.png`);
    } catch (e) {
      editor.say(`PNG export failed: ${e instanceof Error ? e.message : String(e)}`, true);
    }
  });

  // ---- background image to trace over ----
  const opacity = byId<HTMLInputElement>("background-opacity");
  const BACKGROUND_KEY = "xbsc.editor.background";
  const showBackground = async (blob: Blob, name: string) => {
    const image = await createImageBitmap(blob);
    stage.background = { image, name, opacity: opacity.valueAsNumber };
    stage.invalidate();
    return image;
  };
  /** Keep the image for a reload too, as a data URL, when the browser's storage has room. */
  const keepBackground = (file: File) => {
    const reader = new FileReader();
    reader.onload = () => {
      try {
        localStorage.setItem(BACKGROUND_KEY, JSON.stringify({ name: file.name, url: reader.result }));
      } catch {
        localStorage.removeItem(BACKGROUND_KEY);
        editor.say(`Background image ${file.name} shown, but too large to keep in this browser for a reload`);
      }
    };
    reader.readAsDataURL(file);
  };
  const loadBackground = async (file: File) => {
    try {
      const image = await showBackground(file, file.name);
      editor.say(`Background image ${file.name} (${image.width}×${image.height})`);
      keepBackground(file);
    } catch {
      editor.say(`The background image ${file.name} could not be loaded: not an image this browser can decode`, true);
    }
  };
  try {
    const kept = JSON.parse(localStorage.getItem(BACKGROUND_KEY) ?? "null") as { name?: unknown; url?: unknown } | null;
    if (kept && typeof kept.name === "string" && typeof kept.url === "string" && kept.url.startsWith("data:image/")) {
      const name = kept.name;
      void fetch(kept.url)
        .then((r) => r.blob())
        .then((blob) => showBackground(blob, name))
        .catch(() => localStorage.removeItem(BACKGROUND_KEY));
    }
  } catch {
    localStorage.removeItem(BACKGROUND_KEY);
  }
  const bgInput = byId<HTMLInputElement>("background-file");
  byId("background").addEventListener("click", () => bgInput.click());
  bgInput.addEventListener("change", () => {
    const file = bgInput.files?.[0];
    bgInput.value = "";
    if (file) void loadBackground(file);
  });
  opacity.addEventListener("input", () => {
    if (stage.background) stage.background.opacity = opacity.valueAsNumber;
    stage.invalidate();
  });
  byId("background-clear").addEventListener("click", () => {
    localStorage.removeItem(BACKGROUND_KEY);
    stage.background = null;
    stage.invalidate();
  });
  const wrap = byId("stage-wrap");
  const hint = byId("drop-hint");
  wrap.addEventListener("dragover", (e) => {
    e.preventDefault();
    hint.hidden = false;
  });
  wrap.addEventListener("dragleave", () => (hint.hidden = true));
  wrap.addEventListener("drop", (e) => {
    e.preventDefault();
    hint.hidden = true;
    const file = e.dataTransfer?.files[0];
    if (!file) return;
    if (file.name.endsWith(".json")) void file.text().then((t) => openScene(file.name, t));
    else void loadBackground(file);
  });

  attachInput(canvas, editor, tool, { save, open, fit }, byId("coords"));
  // For the end-to-end tests and for poking around in the console.
  Object.assign(window, { xbsc: { editor, stage, core, tool } });
  document.body.dataset.ready = "true";
}

void main();
