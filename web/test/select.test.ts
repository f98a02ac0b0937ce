import { describe, expect, it } from "vitest";
import { TestEditor, FIG8_POINTS } from "./helpers";
import type { SceneDoc, StrokeDoc } from "../src/doc/scene";
import type { EditorCore } from "../src/editor/editor";
import type { StrokeBounds } from "../src/core/types";
import { copySelection, pasteScene, type TextClipboard } from "../src/editor/clipboard";
import { TOOLS } from "../src/editor/tools";

/**
 * A stand-in core for the tool logic: a stroke's painted region is the box around its
 * control-point disks (the real region comes from the wasm core, tested in core.test.ts).
 * Later strokes lie on top, as in the core.
 */
function boxOf(s: StrokeDoc): StrokeBounds {
  const r = (p: StrokeDoc["points"][number]) => Math.max(...p.r);
  return {
    id: s.id,
    minX: Math.min(...s.points.map((p) => p.x - r(p))),
    maxX: Math.max(...s.points.map((p) => p.x + r(p))),
    minY: Math.min(...s.points.map((p) => p.y - r(p))),
    maxY: Math.max(...s.points.map((p) => p.y + r(p))),
  };
}
const boxCore: EditorCore = {
  strokeBounds: (scene: SceneDoc) => scene.strokes.map(boxOf),
  strokeAt: (scene: SceneDoc, x: number, y: number) => {
    for (const s of [...scene.strokes].reverse()) {
      const b = boxOf(s);
      if (x >= b.minX && x <= b.maxX && y >= b.minY && y <= b.maxY) return s.id;
    }
    return null;
  },
};

function stroke(id: string, x: number, y: number, parent?: string): StrokeDoc {
  const s: StrokeDoc = {
    id,
    degree: 3,
    points: [0, 1, 2, 3].map((i) => ({ x: x + 20 * i, y, r: [5, 5] as [number, number], color: ["#000000", "#ffffff"] as [string, string] })),
  };
  if (parent) s.parent = parent;
  return s;
}

/** Three strokes: a at y=100 with marking m inside it, b at y=300. */
function scene(): SceneDoc {
  return {
    format: "xbsc",
    version: 1,
    canvas: { width: 700, height: 700, background: "#ffffff" },
    strokes: [stroke("a", 100, 100), stroke("m", 110, 100, "a"), stroke("b", 100, 300)],
  };
}

const ids = (t: TestEditor) => [...t.editor.selection].sort();
const xs = (t: TestEditor, id: string) => t.editor.stroke(id)!.points.map((p) => p.x);

describe("the toolbox", () => {
  it("registers Select (V) and Points (N), each with a button name", () => {
    expect(TOOLS.map((s) => [s.id, s.label, s.shortcut])).toEqual([
      ["select", "Select", "v"],
      ["points", "Points", "n"],
    ]);
    const t = new TestEditor();
    expect(t.tool.byShortcut("V")?.id).toBe("select");
    expect(t.tool.use("nope")).toBe(false);
  });

  it("switching tools drops a drag in progress", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.pointerDown(130, 100).pointerMove(160, 130).expectState("translating");
    t.use("points");
    expect(t.editor.scene.strokes[0]?.points[0]?.x).toBe(100);
    expect(t.editor.inGesture).toBe(false);
  });
});

describe("the Select tool", () => {
  it("a click on a stroke's body selects it; Shift-click adds and removes; empty canvas clears", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.click(100, 300).expectState("idle");
    expect(ids(t)).toEqual(["b"]);
    t.click(100, 103, { shift: true });
    expect(ids(t)).toEqual(["a", "b"]);
    t.click(100, 300, { shift: true });
    expect(ids(t)).toEqual(["a"]);
    t.click(600, 600);
    expect(ids(t)).toEqual([]);
  });

  it("a click on a marking selects the marking, the innermost stroke", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.click(130, 100);
    expect(ids(t)).toEqual(["m"]);
  });

  it("a rubber band selects the strokes wholly inside it; Shift adds to the selection", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.pointerDown(50, 50).pointerMove(300, 200).expectState("brushing");
    expect(t.editor.brush).toEqual({ minX: 50, minY: 50, maxX: 300, maxY: 200 });
    t.pointerUp(300, 200);
    expect(ids(t)).toEqual(["a", "m"]);
    expect(t.editor.brush).toBeNull();
    // A band that cuts through b selects nothing more.
    t.drag([50, 280], [120, 320], 4, { shift: true });
    expect(ids(t)).toEqual(["a", "m"]);
    t.drag([50, 280], [300, 320], 4, { shift: true });
    expect(ids(t)).toEqual(["a", "b", "m"]);
    // Escape during a band puts the selection back.
    t.pointerDown(600, 600).pointerMove(650, 650);
    t.tool.cancel();
    expect(ids(t)).toEqual(["a", "b", "m"]);
    expect(t.editor.brush).toBeNull();
  });

  it("dragging a stroke moves it and its markings, as one undo step", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.drag([100, 100], [130, 140], 5);
    expect(ids(t)).toEqual(["a"]);
    expect(xs(t, "a")).toEqual([130, 150, 170, 190]);
    expect(xs(t, "m")).toEqual([140, 160, 180, 200]);
    expect(t.editor.stroke("m")!.points[0]!.y).toBeCloseTo(140, 12);
    expect(xs(t, "b")).toEqual([100, 120, 140, 160]);
    t.editor.undo();
    expect(xs(t, "a")).toEqual([100, 120, 140, 160]);
    expect(xs(t, "m")).toEqual([110, 130, 150, 170]);
    expect(t.editor.canUndo).toBe(false);
  });

  it("dragging a selected stroke moves the whole selection", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["a", "b"]);
    t.drag([130, 296], [130, 306]);
    expect(t.editor.stroke("a")!.points[0]!.y).toBe(110);
    expect(t.editor.stroke("b")!.points[0]!.y).toBe(310);
  });

  it("the handles of unselected strokes catch no clicks in the Select tool", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    // (100, 300) is b's first point: with b unselected, a drag there moves the stroke.
    t.drag([100, 300], [110, 300]);
    expect(xs(t, "b")).toEqual([110, 130, 150, 170]);
    // Selected, its point's handle moves the point alone.
    t.drag([110, 300], [110, 350]);
    expect(t.editor.stroke("b")!.points.map((p) => p.y)).toEqual([350, 300, 300, 300]);
  });
});

describe("the Points tool", () => {
  it("in the flat view, the hidden circles of unselected strokes do not catch a click meant for a new point", () => {
    const t = new TestEditor(boxCore, scene());
    t.editor.setView("flat");
    t.click(105, 100); // on the radius-5 ring of a's first point
    expect(t.editor.placement).toMatchObject({ x: 105, y: 100, editing: null });
  });
});

describe("whole-stroke commands", () => {
  it("arrow keys nudge the selection: each press one undo step", () => {
    const t = new TestEditor(boxCore, scene());
    expect(t.editor.nudge(1, 0)).toBe(false);
    t.editor.select(["b"]);
    t.editor.nudge(1, 0);
    t.editor.nudge(0, -10);
    expect(t.editor.stroke("b")!.points[0]).toMatchObject({ x: 101, y: 290 });
    t.editor.undo();
    expect(t.editor.stroke("b")!.points[0]).toMatchObject({ x: 101, y: 300 });
  });

  it("Select all selects every stroke", () => {
    const t = new TestEditor(boxCore, scene());
    t.editor.selectAll();
    expect(ids(t)).toEqual(["a", "b", "m"]);
  });

  it("duplicate copies the selection with its markings under fresh ids, parent remapped", () => {
    const t = new TestEditor(boxCore, scene());
    t.editor.select(["a"]);
    expect(t.editor.duplicate()).toBe(true);
    const strokes = t.editor.scene.strokes;
    expect(strokes.map((s) => s.id)).toEqual(["a", "m", "b", "a-2", "m-2"]);
    expect(strokes[4]?.parent).toBe("a-2");
    expect(strokes[3]?.points[0]).toMatchObject({ x: 110, y: 110 });
    expect(ids(t)).toEqual(["a-2", "m-2"]);
    t.editor.undo();
    expect(t.editor.scene.strokes).toHaveLength(3);
  });

  it("copy and paste through a clipboard: scene JSON, fresh ids, markings keep a parent pasted with them", async () => {
    let held = "";
    const clipboard: TextClipboard = {
      writeText: async (text) => void (held = text),
      readText: async () => held,
    };
    const t = new TestEditor(boxCore, scene());
    t.editor.select(["a"]);
    expect(await copySelection(t.editor, clipboard)).toBe(true);
    const copied = JSON.parse(held) as SceneDoc;
    expect(copied.format).toBe("xbsc");
    expect(copied.strokes.map((s) => s.id)).toEqual(["a", "m"]);
    expect(await pasteScene(t.editor, clipboard, (j) => JSON.parse(j) as SceneDoc)).toBe(true);
    expect(t.editor.scene.strokes.map((s) => [s.id, s.parent ?? null])).toEqual([
      ["a", null],
      ["m", "a"],
      ["b", null],
      ["a-2", null],
      ["m-2", "a-2"],
    ]);
    // A marking pasted without its parent has none.
    t.editor.select(["m"]);
    await copySelection(t.editor, clipboard);
    await pasteScene(t.editor, clipboard, (j) => JSON.parse(j) as SceneDoc);
    expect(t.editor.stroke("m-3")).not.toHaveProperty("parent");
    // Cut removes the selection, one undo step; pasting it back restores the ids.
    t.editor.select(["b"]);
    await copySelection(t.editor, clipboard, true);
    expect(t.editor.stroke("b")).toBeUndefined();
    await pasteScene(t.editor, clipboard, (j) => JSON.parse(j) as SceneDoc);
    expect(t.editor.stroke("b")).toBeDefined();
  });

  it("paste of text that is no scene says so and changes nothing", async () => {
    const t = new TestEditor(boxCore, scene());
    const before = t.editor.scene;
    const clipboard: TextClipboard = { writeText: async () => {}, readText: async () => "hello" };
    const validate = (j: string): SceneDoc => {
      JSON.parse(j);
      throw new Error("unreachable");
    };
    expect(await pasteScene(t.editor, clipboard, validate)).toBe(false);
    expect(t.editor.scene).toBe(before);
    expect(t.editor.message?.error).toBe(true);
    expect(t.editor.message?.text).toMatch(/^Nothing pasted: the clipboard holds no scene file/);
  });

  it("orders the selection: forward, backward, to the front, to the back", () => {
    const t = new TestEditor(boxCore, scene());
    const order = () => t.editor.scene.strokes.map((s) => s.id).join("");
    t.editor.select(["a"]);
    t.editor.reorder("forward");
    expect(order()).toBe("mab");
    t.editor.reorder("front");
    expect(order()).toBe("mba");
    expect(t.editor.reorder("front")).toBe(false);
    t.editor.reorder("backward");
    expect(order()).toBe("mab");
    t.editor.reorder("back");
    expect(order()).toBe("amb");
    t.editor.select(["a", "m"]);
    t.editor.reorder("forward");
    expect(order()).toBe("bam");
    t.editor.moveStrokeTo("m", 0);
    expect(order()).toBe("mba");
    t.editor.undo();
    expect(order()).toBe("bam");
  });
});
