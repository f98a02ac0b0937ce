/**
 * The tool buttons, one per registered tool, the active one pressed (`aria-pressed`).
 */
import type { Editor } from "../editor/editor";
import type { ToolBox } from "../editor/toolbox";

export function mountToolButtons(group: HTMLElement, editor: Editor, tools: ToolBox): void {
  const buttons = tools.specs.map((spec) => {
    const button = document.createElement("button");
    button.type = "button";
    button.className = "tool";
    button.dataset.tool = spec.id;
    button.textContent = spec.label;
    button.setAttribute("aria-label", spec.label);
    button.title = `${spec.label} (${spec.shortcut.toUpperCase()}): ${spec.hint}`;
    button.addEventListener("click", () => tools.use(spec.id));
    return button;
  });
  group.replaceChildren(...buttons);
  const sync = () => {
    for (const b of buttons) b.setAttribute("aria-pressed", String(b.dataset.tool === editor.tool));
  };
  editor.subscribe(sync);
  sync();
}
