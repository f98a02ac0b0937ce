/**
 * eXpressiveDrawing: boot the core, restore the autosaved drawing (or open the eye example),
 * and wire the page to the editor. Wiring only: the parts live in their modules.
 */
import { loadCore } from "./core/wasm";
import { Editor } from "./editor/editor";
import { ToolBox } from "./editor/toolbox";
import { TOOLS } from "./editor/tools";
import * as autosave from "./editor/autosave";
import { indexedDbStore } from "./ui/bigStore";
import { emptyScene, type SceneDoc } from "./doc/scene";
import { Stage } from "./view/stage";
import { PointWindow } from "./ui/pointWindow";
import { Panel } from "./ui/panel";
import { Timeline } from "./ui/timeline";
import { attachInput } from "./ui/input";
import { startExample } from "./ui/examples";
import { mountChrome } from "./ui/chrome";
import { mountToolButtons } from "./ui/toolbar";
import { mountPenSettings } from "./ui/penSettings";
import { Files } from "./ui/files";
import { CanvasDialog } from "./ui/canvasDialog";
import { Background } from "./ui/background";
import { byId } from "./ui/dom";
import { messageOf } from "./util/errors";

async function main(): Promise<void> {
  let core;
  try {
    core = await loadCore();
  } catch (e) {
    const status = byId("status");
    status.className = "error";
    status.textContent = `The WebAssembly core failed to load: ${messageOf(e)}`;
    return;
  }
  const editor = new Editor(core);
  const tools = new ToolBox(editor, TOOLS);
  const canvas = byId<HTMLCanvasElement>("stage");
  const stage = new Stage(canvas, editor, core);
  stage.onError = (m) => editor.say(m, true);
  new PointWindow(editor);
  const panel = new Panel(editor, core, stage);
  const timeline = new Timeline(editor, core, stage, panel);
  mountPenSettings(editor);
  const fit = () => editor.zoomToFit(canvas.clientWidth, canvas.clientHeight);
  const background = new Background(editor, stage, localStorage, {
    opacity: byId<HTMLInputElement>("background-opacity"),
    choose: byId("background"),
    file: byId<HTMLInputElement>("background-file"),
    clear: byId("background-clear"),
  });
  const files = new Files(editor, core, fit, (file) => void background.load(file), new CanvasDialog((t) => core.normalizeScene(t)));

  // ---- start: the autosave, else the eye example ----
  const big = indexedDbStore();
  const restored = await autosave.loadAnywhere(localStorage, big, (text) => core.normalizeScene(text));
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
        files.fileName = `${first.name}.json`;
      } catch (e) {
        editor.say(`examples/${first.name}.json: ${messageOf(e)}`, true);
      }
    }
    editor.restore({ scene, pending: [] });
    if (restored && "error" in restored) editor.say(`Started afresh: ${restored.error}`, true);
    else editor.say("Click to place control points; right-click to make them a stroke. ? lists the shortcuts.");
  }
  fit();
  // A new window size fits the canvas into it again.
  new ResizeObserver(() => fit()).observe(canvas);
  autosave.keep(localStorage, editor, window, big);
  background.restore();

  mountChrome(editor, stage, fit);
  mountToolButtons(byId("tools"), editor, tools);
  files.mount(byId("stage-wrap"), byId("drop-hint"));
  attachInput(canvas, editor, tools, { save: () => files.save(), open: () => files.open(), fit, validate: (t) => core.normalizeScene(t), play: () => timeline.togglePlay(), key: () => timeline.addKey() }, byId("coords"));
  // For the end-to-end tests and for poking around in the console.
  Object.assign(window, { xbsc: { editor, stage, core, tools, tool: tools, timeline } });
  document.body.dataset.ready = "true";
}

void main();
