/**
 * The toolbox: one instance of every registered tool, and the active one (the editor's `tool`),
 * to which canvas input goes. Switching tools drops whatever the previous one was doing.
 */
import type { Editor } from "./editor";
import type { PointerInput, Tool, ToolSpec } from "./tools/tool";

export class ToolBox implements Tool {
  private readonly tools = new Map<string, Tool>();
  /** Between a press and its release: the stroke under the pointer stays as it was. */
  private pressed = false;

  constructor(
    private readonly editor: Editor,
    readonly specs: readonly ToolSpec[],
  ) {
    for (const spec of specs) this.tools.set(spec.id, spec.create(editor));
    const first = specs[0];
    if (!first) throw new Error("the toolbox needs at least one tool");
    if (!this.tools.has(editor.tool)) editor.setTool(first.id);
  }

  /** The active tool. */
  get active(): Tool {
    const tool = this.tools.get(this.editor.tool) ?? this.tools.get(this.specs[0]!.id);
    return tool!;
  }

  get(id: string): Tool | undefined {
    return this.tools.get(id);
  }

  /** Make `id` the active tool; false for an unknown id. */
  use(id: string): boolean {
    if (!this.tools.has(id)) return false;
    if (id !== this.editor.tool) {
      this.active.cancel();
      this.editor.setTool(id);
    }
    return true;
  }

  /** The tool whose shortcut is `key` (a single key, no modifiers), if any. */
  byShortcut(key: string): ToolSpec | undefined {
    const k = key.toLowerCase();
    return this.specs.find((s) => s.shortcut === k);
  }

  get state(): string {
    return this.active.state;
  }
  // The stroke under the pointer gets its handles (`Editor.hoverAt`); a press lands where the
  // pointer rests, so it is brought up to date first.
  down(e: PointerInput): void {
    this.editor.hoverAt(e.x, e.y);
    this.pressed = true;
    this.active.down(e);
  }
  move(e: PointerInput): void {
    if (!this.pressed) this.editor.hoverAt(e.x, e.y);
    this.active.move(e);
  }
  up(e: PointerInput): void {
    this.pressed = false;
    this.active.up(e);
  }
  doubleClick(e: PointerInput): void {
    this.active.doubleClick(e);
  }
  contextMenu(e: PointerInput): void {
    this.active.contextMenu(e);
  }
  cancel(): void {
    this.pressed = false;
    this.active.cancel();
  }
  cursor(x: number, y: number): string {
    return this.active.cursor?.(x, y) ?? "";
  }
  rejectsTouch(time: number): boolean {
    return this.active.rejectsTouch?.(time) ?? false;
  }
}
