/**
 * A fluent driver for headless tests, after tldraw's TestEditor:
 * `t.click(100, 100).confirm().rightClick().expectState("idle")`.
 * Screen and canvas coincide (zoom 1, no pan) unless a test changes the camera.
 */
import { expect } from "vitest";
import { Editor, type PointAttributes } from "../src/editor/editor";
import { DrawTool } from "../src/editor/tools/draw";
import type { PointerInput } from "../src/editor/tools/tool";
import type { Core } from "../src/core/types";
import type { SceneDoc } from "../src/doc/scene";

export class TestEditor {
  readonly editor: Editor;
  readonly tool: DrawTool;

  constructor(core: Pick<Core, "strokeAt"> | null = null, scene?: SceneDoc) {
    this.editor = new Editor(core, scene);
    this.tool = new DrawTool(this.editor);
  }

  private input(sx: number, sy: number, opts: Partial<PointerInput> = {}): PointerInput {
    const p = this.editor.toCanvas(sx, sy);
    return { sx, sy, x: p.x, y: p.y, button: 0, shift: false, space: false, ...opts };
  }

  pointerDown(x: number, y: number, opts: Partial<PointerInput> = {}): this {
    this.tool.down(this.input(x, y, opts));
    return this;
  }

  pointerMove(x: number, y: number, opts: Partial<PointerInput> = {}): this {
    this.tool.move(this.input(x, y, opts));
    return this;
  }

  pointerUp(x: number, y: number, opts: Partial<PointerInput> = {}): this {
    this.tool.up(this.input(x, y, opts));
    return this;
  }

  click(x: number, y: number, opts: Partial<PointerInput> = {}): this {
    return this.pointerDown(x, y, opts).pointerUp(x, y, opts);
  }

  drag(from: [number, number], to: [number, number], steps = 4): this {
    this.pointerDown(from[0], from[1]);
    for (let i = 1; i <= steps; i++) {
      this.pointerMove(from[0] + ((to[0] - from[0]) * i) / steps, from[1] + ((to[1] - from[1]) * i) / steps);
    }
    return this.pointerUp(to[0], to[1]);
  }

  doubleClick(x: number, y: number): this {
    this.click(x, y).click(x, y);
    this.tool.doubleClick(this.input(x, y));
    return this;
  }

  rightClick(x = 0, y = 0): this {
    this.tool.contextMenu(this.input(x, y, { button: 2 }));
    return this;
  }

  /** Set the open point window's values. */
  set(change: Partial<PointAttributes>): this {
    this.editor.updatePlacement(change);
    return this;
  }

  confirm(): this {
    this.editor.confirmPlacement();
    return this;
  }

  /** Click at (x, y) and confirm the window: one control point. */
  place(x: number, y: number, change: Partial<PointAttributes> = {}): this {
    return this.click(x, y).set(change).confirm();
  }

  expectState(state: string): this {
    expect(this.tool.state).toBe(state);
    return this;
  }
}

/** The four control points of the paper's Fig. 8, drawn left to right. */
export const FIG8_POINTS: Array<[number, number]> = [
  [100, 300],
  [250, 150],
  [400, 350],
  [550, 200],
];
