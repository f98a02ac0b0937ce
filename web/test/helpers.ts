/**
 * A fluent driver for headless tests, after tldraw's TestEditor:
 * `t.click(100, 100).confirm().rightClick().expectState("idle")`.
 * Screen and canvas coincide (zoom 1, no pan) unless a test changes the camera.
 */
import { expect } from "vitest";
import { Editor, type EditorCore, type PointAttributes } from "../src/editor/editor";
import { ToolBox } from "../src/editor/toolbox";
import { TOOLS } from "../src/editor/tools";
import type { PointerInput } from "../src/editor/tools/tool";
import type { SceneDoc } from "../src/doc/scene";
import type { StrokeIndexView } from "../src/core/types";

/**
 * A stand-in core's spatial index: its `strokeAt` and `strokeBounds` over the whole scene, the
 * linear scan the core's R-tree replaces (the core's own tests hold the two to the same hits).
 */
export function scanIndex(core: Pick<EditorCore, "strokeAt" | "strokeBounds">): StrokeIndexView {
  let scene: SceneDoc | null = null;
  return {
    update: (next) => void (scene = next),
    // Reading a scene costs the scan nothing: `update` does it.
    prepare: () => true,
    strokeAt: (x, y) => (scene && scene.strokes.length > 0 ? core.strokeAt(scene, x, y) : null),
    strokesWithin: (band) =>
      (scene && scene.strokes.length > 0 ? core.strokeBounds(scene) : [])
        .filter((b) => b.minX >= band.minX && b.maxX <= band.maxX && b.minY >= band.minY && b.maxY <= band.maxY)
        .map((b) => b.id),
    bounds: () => (scene && scene.strokes.length > 0 ? core.strokeBounds(scene) : []),
    free: () => {},
  };
}

export class TestEditor {
  readonly editor: Editor;
  /** Every registered tool; input goes to the active one (Points unless a test picks another). */
  readonly tool: ToolBox;

  /** A stand-in core may give only the calls a test uses; the others find nothing. */
  constructor(core: Partial<EditorCore> | null = null, scene?: SceneDoc) {
    const full: EditorCore | null = core && {
      strokeAt: () => null,
      // Replaced below by a scan over this stand-in's strokeAt and strokeBounds.
      strokeIndex: () => scanIndex({ strokeAt: () => null, strokeBounds: () => [] }),
      strokeBounds: () => [],
      geometry: () => [],
      capFramePoint: () => {
        throw new Error("this stand-in core has no cap frames");
      },
      capFrameCoordinates: () => null,
      followParents: (_before, after) => after,
      insertPoint: () => null,
      fitStroke: () => {
        throw new Error("this stand-in core does not fit strokes");
      },
      previewStroke: () => {
        throw new Error("this stand-in core does not preview strokes");
      },
      ...core,
    };
    if (full && !core?.strokeIndex) {
      const scanned = full;
      full.strokeIndex = () => scanIndex(scanned);
    }
    this.editor = new Editor(full, scene);
    this.tool = new ToolBox(this.editor, TOOLS);
  }

  /** Pick a tool by its id, as its toolbar button or shortcut does. */
  use(id: string): this {
    expect(this.tool.use(id)).toBe(true);
    return this;
  }

  private input(sx: number, sy: number, opts: Partial<PointerInput> = {}): PointerInput {
    const p = this.editor.toCanvas(sx, sy);
    return { sx, sy, x: p.x, y: p.y, button: 0, shift: false, alt: false, mod: false, space: false, ...opts };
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

  drag(from: [number, number], to: [number, number], steps = 4, opts: Partial<PointerInput> = {}): this {
    this.pointerDown(from[0], from[1], opts);
    for (let i = 1; i <= steps; i++) {
      this.pointerMove(from[0] + ((to[0] - from[0]) * i) / steps, from[1] + ((to[1] - from[1]) * i) / steps, opts);
    }
    return this.pointerUp(to[0], to[1], opts);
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
