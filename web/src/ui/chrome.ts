/**
 * The page around the canvas that mirrors the editor's state: the status line, the undo and
 * redo buttons, the view radios, the "All handles" toggle, Fit and the help dialog.
 */
import type { Editor, ViewMode } from "../editor/editor";
import type { Stage } from "../view/stage";
import { byId } from "./dom";

export function mountChrome(editor: Editor, stage: Stage, fit: () => void): void {
  const status = byId("status");
  const undo = byId<HTMLButtonElement>("undo");
  const redo = byId<HTMLButtonElement>("redo");
  const views = [...document.querySelectorAll<HTMLInputElement>('input[name="view"]')];
  const allHandles = byId<HTMLInputElement>("all-handles");
  const sync = () => {
    undo.disabled = !editor.canUndo;
    redo.disabled = !editor.canRedo;
    for (const radio of views) radio.checked = radio.value === editor.view;
    allHandles.checked = editor.allHandles;
    const m = editor.message;
    status.textContent = m?.text ?? "";
    status.className = m?.error ? "error" : "";
  };
  editor.subscribe(sync);
  sync();
  undo.addEventListener("click", () => editor.undo());
  redo.addEventListener("click", () => editor.redo());
  for (const radio of views) radio.addEventListener("change", () => radio.checked && editor.setView(radio.value as ViewMode));
  editor.subscribe(() => {
    if (editor.view !== "diffused") stage.leaveDiffusion();
  });
  allHandles.addEventListener("change", () => editor.setAllHandles(allHandles.checked));
  byId("fit").addEventListener("click", fit);
  const help = byId<HTMLDialogElement>("help-dialog");
  byId("help").addEventListener("click", () => help.showModal());
}
