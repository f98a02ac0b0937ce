import { describe, expect, it } from "vitest";
import { handlesShown, hitTest } from "../src/editor/hit";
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
const boxCore: Pick<EditorCore, "strokeAt" | "strokeBounds"> = {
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
  it("registers Select (V), Points (N) and Pen (P), each with a button name", () => {
    expect(TOOLS.map((s) => [s.id, s.label, s.shortcut])).toEqual([
      ["select", "Select", "v"],
      ["points", "Points", "n"],
      ["pen", "Pen", "p"],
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
    t.click(130, 296, { shift: true }); // b's body, off its handles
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

describe("the stroke list: rename, hide, lock", () => {
  it("rename keeps ids unique, and markings' parent, selection and locks follow", () => {
    const t = new TestEditor(boxCore, scene());
    t.editor.select(["a"]);
    t.editor.toggleLockedRadius({ stroke: "a", index: 1, side: 0 });
    expect(t.editor.renameStroke("a", "b")).toBe(false);
    expect(t.editor.message).toEqual({ text: "Not renamed: another stroke is already called b", error: true });
    expect(t.editor.renameStroke("a", "  ")).toBe(false);
    expect(t.editor.renameStroke("a", "body:1")).toBe(true);
    expect(t.editor.scene.strokes.map((s) => [s.id, s.parent ?? null])).toEqual([
      ["body:1", null],
      ["m", "body:1"],
      ["b", null],
    ]);
    expect(ids(t)).toEqual(["body:1"]);
    // An id with ':' keeps its locks (they are records, not "id:index:side" strings).
    expect(t.editor.lockedRadii).toEqual([{ stroke: "body:1", index: 1, side: 0 }]);
    expect(t.editor.isLocked("body:1", 1, 0)).toBe(true);
    t.editor.undo();
    expect(t.editor.scene.strokes[1]?.parent).toBe("a");
  });

  it("a hidden stroke is not drawn and not hit; a locked one is drawn but not hit, banded or moved", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.setHidden("a", true);
    expect(t.editor.visibleScene.strokes.map((s) => [s.id, s.parent ?? null])).toEqual([
      ["m", null],
      ["b", null],
    ]);
    t.click(100, 100);
    expect(ids(t)).toEqual([]);
    t.editor.setHidden("a", false);
    expect(t.editor.visibleScene).toBe(t.editor.scene);
    t.editor.setLocked("b", true);
    t.click(100, 300);
    expect(ids(t)).toEqual([]);
    t.drag([50, 250], [400, 350]);
    expect(ids(t)).toEqual([]);
    t.editor.select(["b"]);
    expect(t.editor.nudge(5, 0)).toBe(true);
    expect(xs(t, "b")).toEqual([100, 120, 140, 160]);
  });
});

describe("handles: the selection's and the hovered stroke's only", () => {
  it("the stroke under the pointer gets its handles, the others not, unless All handles is on", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    const shown = () => t.editor.scene.strokes.filter((s) => handlesShown(t.editor, s.id)).map((s) => s.id);
    expect(shown()).toEqual([]);
    t.pointerMove(130, 300);
    expect(t.editor.hovered).toBe("b");
    expect(shown()).toEqual(["b"]);
    // The hovered stroke's point catches a press; an unshown stroke's would not.
    expect(hitTest(t.editor, 120, 300)).toEqual({ kind: "point", ref: { stroke: "b", index: 1 } });
    expect(hitTest(t.editor, 120, 100)).toBeNull();
    // Off every body, but on b's radius circle: b stays hovered.
    expect(boxCore.strokeAt(t.editor.scene, 100, 306.5)).toBeNull();
    t.pointerMove(100, 306.5);
    expect(t.editor.hovered).toBe("b");
    t.pointerMove(400, 200);
    expect(shown()).toEqual([]);
    t.editor.select(["a"]);
    expect(shown()).toEqual(["a"]);
    t.editor.setAllHandles(true);
    expect(shown()).toEqual(["a", "m", "b"]);
    t.editor.setAllHandles(false);
    t.pointerMove(130, 300);
    t.editor.setView("flat");
    expect(shown()).toEqual(["a"]);
    // A press drags a hovered, unselected stroke's point (and selects the stroke).
    t.editor.setView("construction");
    t.editor.select([]);
    t.drag([120, 300], [120, 330], 3);
    expect(t.editor.stroke("b")!.points[1]).toMatchObject({ x: 120, y: 330 });
    expect([...t.editor.selection]).toEqual(["b"]);
  });
});

describe("hidden and locked are the strokes' own fields", () => {
  it("they are saved in the scene, one undo step each, follow a rename and survive a reload", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    const marking = t.editor.stroke("m");
    t.editor.setHidden("a", true);
    t.editor.setLocked("b", true);
    expect(t.editor.stroke("a")?.hidden).toBe(true);
    expect(t.editor.stroke("b")?.locked).toBe(true);
    // Only the flag changed: the marking was not re-placed.
    expect(t.editor.stroke("m")).toBe(marking);
    t.editor.renameStroke("b", "bee");
    expect([...t.editor.locked]).toEqual(["bee"]);
    const saved = JSON.parse(JSON.stringify(t.editor.scene)) as SceneDoc;
    const reopened = new TestEditor(boxCore, scene()).use("select");
    reopened.editor.loadScene(saved);
    expect([...reopened.editor.hidden]).toEqual(["a"]);
    expect([...reopened.editor.locked]).toEqual(["bee"]);
    t.editor.undo();
    t.editor.undo();
    expect([...t.editor.locked]).toEqual([]);
    t.editor.undo();
    expect([...t.editor.hidden]).toEqual([]);
    expect("hidden" in t.editor.stroke("a")!).toBe(false);
  });
});

describe("markings follow every edit of their parent", () => {
  it("a drag of the parent's point asks the core to re-place the untouched markings, from the gesture's start", () => {
    const calls: Array<{ before: SceneDoc; ids: readonly string[] }> = [];
    const core = {
      ...boxCore,
      followParents: (before: SceneDoc, after: SceneDoc, ids: readonly string[]) => {
        calls.push({ before, ids });
        // A stand-in rule: the marking moves by the parent's first point's displacement.
        const p0 = before.strokes.find((s) => s.id === "a")!.points[0]!;
        const q0 = after.strokes.find((s) => s.id === "a")!.points[0]!;
        return {
          ...after,
          strokes: after.strokes.map((s) =>
            ids.includes(s.id) ? { ...s, points: before.strokes.find((b) => b.id === s.id)!.points.map((p) => ({ ...p, x: p.x + q0.x - p0.x, y: p.y + q0.y - p0.y })) } : s,
          ),
        };
      },
    };
    const t = new TestEditor(core, scene()).use("select");
    const start = t.editor.scene;
    t.editor.select(["a"]);
    t.drag([100, 100], [100, 150], 5);
    expect(calls.length).toBe(5);
    expect(calls.every((c) => c.before === start && c.ids.join() === "m")).toBe(true);
    expect(t.editor.stroke("m")!.points.map((p) => p.y)).toEqual([150, 150, 150, 150]);
    // Dragging the marking itself moves it alone; the core is not asked.
    t.drag([130, 104], [130, 114]);
    expect(calls.length).toBe(5);
    expect(t.editor.stroke("m")!.points[0]!.y).toBe(160);
    t.editor.undo();
    t.editor.undo();
    expect(t.editor.stroke("m")!.points[0]!.y).toBe(100);
  });
});

describe("transform handles on the selection box", () => {
  it("a corner scales the selection about the opposite corner, radii with it, one undo step", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["b"]);
    expect(t.editor.selectionBounds()).toEqual({ minX: 95, minY: 295, maxX: 165, maxY: 305 });
    // The se handle sits 8 px out from the corner (165, 305); the scale is the pointer's
    // progress along the line from the fixed corner (95, 295).
    t.drag([173, 313], [173 + 78, 313 + 18], 3).expectState("idle");
    const b = t.editor.stroke("b")!;
    expect(b.points.map((p) => p.x)).toEqual([105, 145, 185, 225]);
    expect(b.points.map((p) => p.r)).toEqual(Array(4).fill([10, 10]));
    expect(b.points.every((p) => Math.abs(p.y - 305) < 1e-9)).toBe(true);
    t.editor.undo();
    expect(xs(t, "b")).toEqual([100, 120, 140, 160]);
  });

  it("the knob above the box rotates about its centre; markings turn with their parent", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["a"]);
    const box = t.editor.selectionBounds()!;
    const cx = (box.minX + box.maxX) / 2;
    const cy = (box.minY + box.maxY) / 2;
    t.drag([cx, box.minY - 24], [cx + 50, cy], 4);
    const a = t.editor.stroke("a")!;
    const m = t.editor.stroke("m")!;
    // A quarter turn clockwise on screen: (x, y) → (cx − (y − cy), cy + (x − cx)).
    expect(a.points[0]!.x).toBeCloseTo(cx, 9);
    expect(a.points[0]!.y).toBeCloseTo(cy + (100 - cx), 9);
    expect(m.points[0]!.y).toBeCloseTo(cy + (110 - cx), 9);
    expect(a.points[0]!.r).toEqual([5, 5]);
  });

  it("a side handle scales one axis about the opposite side; radii by the geometric mean", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["b"]);
    // The e handle sits 8 px right of the box's right side (165), at its middle (300); the
    // fixed side is x = 95. Dragging it from 173 to 251 doubles the width.
    t.drag([173, 300], [251, 340], 3).expectState("idle");
    const b = t.editor.stroke("b")!;
    expect(b.points.map((p) => p.x)).toEqual([105, 145, 185, 225]);
    expect(b.points.every((p) => p.y === 300)).toBe(true);
    for (const p of b.points) for (const r of p.r) expect(r).toBeCloseTo(5 * Math.SQRT2, 12);
    t.editor.undo();
    // The n handle: only y, about the bottom side (305).
    t.drag([130, 287], [130, 287 - 18], 2);
    const n = t.editor.stroke("b")!;
    expect(n.points.map((p) => p.x)).toEqual([100, 120, 140, 160]);
    for (const p of n.points) expect(p.y).toBeCloseTo(305 - 5 * 2, 12);
  });

  it("a corner scales both axes freely; with Shift in proportion", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["b"]);
    // se handle at (173, 313), fixed corner (95, 295): x doubles, y halves; radii keep √(2·½) = 1.
    t.drag([173, 313], [251, 304], 3);
    let b = t.editor.stroke("b")!;
    expect(b.points.map((p) => p.x)).toEqual([105, 145, 185, 225]);
    for (const p of b.points) expect(p.y).toBeCloseTo(297.5, 12);
    for (const p of b.points) for (const r of p.r) expect(r).toBeCloseTo(5, 12);
    t.editor.undo();
    t.drag([173, 313], [251, 304], 3, { shift: true });
    b = t.editor.stroke("b")!;
    const k = (b.points[3]!.x - 95) / (160 - 95);
    expect(k).toBeGreaterThan(1.5);
    for (const p of b.points) {
      expect(p.y).toBeCloseTo(295 + 5 * k, 9);
      for (const r of p.r) expect(r).toBeCloseTo(5 * k, 9);
    }
  });

  it("a scale that would push a radius past the bound is refused with a message", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["b"]);
    t.drag([173, 313], [173 + 78 * 300, 313 + 18 * 300], 1);
    expect(t.editor.message?.error).toBe(true);
    expect(xs(t, "b")).toEqual([100, 120, 140, 160]);
  });
});

describe("point editing", () => {
  it("a click on a point of a selected stroke picks it; Delete removes the picked points, one undo step", () => {
    const t = new TestEditor(boxCore, { ...scene(), strokes: [{ ...stroke("b", 100, 300), points: [...stroke("b", 100, 300).points, { x: 180, y: 300, r: [5, 5], color: ["#000000", "#ffffff"] }] }] }).use("select");
    t.editor.select(["b"]);
    t.editor.toggleFixedPoint({ stroke: "b", index: 4 });
    t.click(120, 300);
    expect(t.editor.selectedPoints).toEqual([{ stroke: "b", index: 1 }]);
    expect(t.editor.deleteSelection()).toBe(true);
    expect(xs(t, "b")).toEqual([100, 140, 160, 180]);
    // The fixed point kept its place in the shorter list.
    expect(t.editor.fixedPoints).toEqual([{ stroke: "b", index: 3 }]);
    expect(t.editor.message?.text).toBe("Deleted 1 control point");
    t.editor.undo();
    expect(xs(t, "b")).toEqual([100, 120, 140, 160, 180]);
  });

  it("Delete refuses to leave fewer points than the degree needs, and says how many", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["b"]);
    t.click(120, 300);
    t.click(140, 300, { shift: true });
    expect(t.editor.selectedPoints).toHaveLength(2);
    expect(t.editor.deleteSelection()).toBe(false);
    expect(t.editor.message).toEqual({
      text: "Stroke b is of degree 3 and needs at least 4 control points: deleting 2 of its 4 would leave 2. Lower its degree or delete the stroke.",
      error: true,
    });
    expect(t.editor.stroke("b")!.points).toHaveLength(4);
    // With the stroke selected and no point picked, Delete removes the stroke.
    t.editor.select(["b"]);
    expect(t.editor.selectedPoints).toHaveLength(2);
    t.click(600, 600);
    t.editor.select(["b"]);
    expect(t.editor.selectedPoints).toHaveLength(0);
    t.editor.deleteSelection();
    expect(t.editor.stroke("b")).toBeUndefined();
  });

  it("Alt-click asks the core to insert a point into the nearest skeleton; locks after it shift", () => {
    const asked: Array<[number, number, number, readonly string[]]> = [];
    const core = {
      ...boxCore,
      insertPoint: (s: SceneDoc, ids: readonly string[], x: number, y: number, max: number) => {
        asked.push([x, y, max, ids]);
        const b = s.strokes.find((k) => k.id === "b")!;
        const points = [...b.points];
        points.splice(2, 0, { x, y, r: [5, 5], color: ["#000000", "#ffffff"] });
        return { id: "b", index: 2, t: 0.5, scene: { ...s, strokes: s.strokes.map((k) => (k.id === "b" ? { ...b, points } : k)) } };
      },
    };
    const t = new TestEditor(core, scene()).use("select");
    t.editor.setLocked("a", true);
    t.editor.toggleFixedPoint({ stroke: "b", index: 3 });
    t.editor.setCamera({ zoom: 2, x: 0, y: 0 });
    t.click(260, 600, { alt: true }); // canvas (130, 300)
    expect(asked).toEqual([[130, 300, 3, ["m", "b"]]]);
    expect(xs(t, "b")).toEqual([100, 120, 130, 140, 160]);
    expect(t.editor.selectedPoints).toEqual([{ stroke: "b", index: 2 }]);
    expect(t.editor.fixedPoints).toEqual([{ stroke: "b", index: 4 }]);
    t.editor.undo();
    expect(xs(t, "b")).toEqual([100, 120, 140, 160]);
  });

  it("Shift-drag of a point keeps it on a horizontal, vertical or 45° line", () => {
    const t = new TestEditor(boxCore, scene()).use("select");
    t.editor.select(["b"]);
    t.drag([120, 300], [160, 308], 2, { shift: true });
    expect(t.editor.stroke("b")!.points[1]).toMatchObject({ x: 160, y: 300 });
    t.editor.undo();
    t.drag([120, 300], [150, 333], 2, { shift: true });
    const p = t.editor.stroke("b")!.points[1]!;
    expect(p.x - 120).toBeCloseTo(p.y - 300, 9);
    expect(p.x).toBeCloseTo(120 + 31.5, 9);
  });
});
