import { describe, expect, it } from "vitest";
import { TestEditor, FIG8_POINTS } from "./helpers";
import { DEFAULT_ATTRIBUTES } from "../src/editor/editor";
import { alphaOf, withAlpha } from "../src/doc/scene";
import type { SceneDoc } from "../src/doc/scene";

function drawFig8(t: TestEditor): TestEditor {
  FIG8_POINTS.forEach(([x, y], i) => t.place(x, y, { r: [10 + i, 20 + i] }));
  return t.rightClick();
}

describe("placing control points", () => {
  it("a click opens the window at the cursor with the last confirmed values", () => {
    const t = new TestEditor();
    t.click(120, 80).expectState("idle");
    expect(t.editor.placement).toMatchObject({ x: 120, y: 80, editing: null, attrs: DEFAULT_ATTRIBUTES });
    t.set({ r: [7, 9], color: ["#112233", "#445566"] }).confirm();
    expect(t.editor.pending).toEqual([{ x: 120, y: 80, r: [7, 9], color: ["#112233", "#445566"] }]);
    t.click(200, 80);
    expect(t.editor.placement?.attrs).toEqual({ r: [7, 9], color: ["#112233", "#445566"], outer: [null, null] });
  });

  it("Cancel adds no point and keeps the last confirmed values", () => {
    const t = new TestEditor();
    t.place(10, 10, { r: [5, 6] });
    t.click(50, 50).set({ r: [40, 40] });
    t.editor.cancelPlacement();
    expect(t.editor.pending).toHaveLength(1);
    t.click(60, 60);
    expect(t.editor.placement?.attrs.r).toEqual([5, 6]);
  });

  it("outer colours are none by default and kept when set", () => {
    const t = new TestEditor();
    t.place(10, 10);
    expect(t.editor.pending[0]).not.toHaveProperty("outer");
    t.place(20, 20, { outer: [null, "#000000"] });
    expect(t.editor.pending[1]?.outer).toEqual([null, "#000000"]);
  });

  it("refuses radii that are negative or not numbers", () => {
    const t = new TestEditor();
    t.click(10, 10).set({ r: [-5, Number.NaN] }).confirm();
    expect(t.editor.pending[0]?.r).toEqual([0, 0]);
  });
});

describe("grouping with a right-click", () => {
  it("makes a degree-3 stroke of the ungrouped points in the order drawn", () => {
    const t = drawFig8(new TestEditor());
    const scene = t.editor.scene;
    expect(scene.strokes).toHaveLength(1);
    const stroke = scene.strokes[0]!;
    expect(stroke.degree).toBe(3);
    expect(stroke.points.map((p) => [p.x, p.y])).toEqual(FIG8_POINTS);
    expect(stroke.points.map((p) => p.r)).toEqual([
      [10, 20],
      [11, 21],
      [12, 22],
      [13, 23],
    ]);
    expect(t.editor.pending).toHaveLength(0);
    expect([...t.editor.selection]).toEqual([stroke.id]);
  });

  it("with too few points says how many more are needed and changes nothing", () => {
    const t = new TestEditor();
    t.place(10, 10).place(20, 20).rightClick();
    expect(t.editor.scene.strokes).toHaveLength(0);
    expect(t.editor.message).toEqual({ text: "A stroke of degree 3 needs 4 points: place 2 more", error: true });
    expect(t.editor.pending).toHaveLength(2);
  });

  it("gives each stroke a fresh id", () => {
    const t = drawFig8(new TestEditor());
    FIG8_POINTS.forEach(([x, y]) => t.place(x, y + 200));
    t.rightClick();
    const ids = t.editor.scene.strokes.map((s) => s.id);
    expect(new Set(ids).size).toBe(2);
  });

  it("makes a marking of the stroke that holds every point", () => {
    const core = { strokeAt: (_s: SceneDoc, x: number) => (x < 1000 ? "s1" : null) };
    const t = new TestEditor(core);
    drawFig8(t);
    FIG8_POINTS.forEach(([x, y]) => t.place(x + 40, y + 40));
    t.rightClick();
    expect(t.editor.scene.strokes[1]?.parent).toBe("s1");
    // A point outside: no parent.
    FIG8_POINTS.forEach(([x, y], i) => t.place(i === 3 ? 5000 : x + 80, y + 80));
    t.rightClick();
    expect(t.editor.scene.strokes[2]).not.toHaveProperty("parent");
  });
});

describe("editing by dragging", () => {
  it("dragging a point moves it, as one undo step", () => {
    const t = drawFig8(new TestEditor());
    t.pointerDown(250, 150).pointerMove(260, 160).expectState("draggingPoint");
    t.pointerMove(270, 170).pointerMove(280, 190).pointerUp(280, 190).expectState("idle");
    expect(t.editor.scene.strokes[0]?.points[1]).toMatchObject({ x: 280, y: 190 });
    t.editor.undo();
    expect(t.editor.scene.strokes[0]?.points[1]).toMatchObject({ x: 250, y: 150 });
    t.editor.redo();
    expect(t.editor.scene.strokes[0]?.points[1]).toMatchObject({ x: 280, y: 190 });
  });

  it("dragging a circle sets that side's radius to the distance from the point", () => {
    const t = drawFig8(new TestEditor());
    // Point 0 at (100, 300) has r = [10, 20]: grab the side-2 circle at (120, 300).
    t.drag([120, 300], [100, 345]);
    expect(t.editor.scene.strokes[0]?.points[0]?.r).toEqual([10, 45]);
    t.drag([110, 300], [103, 296]);
    expect(t.editor.scene.strokes[0]?.points[0]?.r).toEqual([5, 45]);
    t.editor.undo();
    expect(t.editor.scene.strokes[0]?.points[0]?.r).toEqual([10, 45]);
  });

  it("handle tolerances are in screen pixels, whatever the zoom", () => {
    const t = drawFig8(new TestEditor());
    t.editor.setCamera({ zoom: 4, x: 0, y: 0 });
    // Point 1 is at (250, 150) with radii 11 and 21. Three canvas pixels off it is 12 screen
    // pixels at zoom 4: past the point handle and far from both circles, so empty canvas.
    t.click(250 * 4, (150 + 3) * 4);
    expect(t.editor.placement?.editing).toBeNull();
    expect(t.editor.placement).toMatchObject({ x: 250, y: 153 });
    t.editor.cancelPlacement();
    // One canvas pixel off (4 screen pixels) grabs the point.
    t.pointerDown(100 * 4 + 4, 300 * 4).pointerMove(100 * 4 + 40, 300 * 4).pointerUp(100 * 4 + 40, 300 * 4);
    expect(t.editor.scene.strokes[0]?.points[0]).toMatchObject({ x: 109, y: 300 });
  });

  it("a click that does not move does not start a drag", () => {
    const t = drawFig8(new TestEditor());
    const before = t.editor.scene;
    t.pointerDown(250, 150).pointerMove(251, 150).pointerUp(251, 150);
    expect(t.editor.scene).toBe(before);
    expect(t.editor.canUndo).toBe(true); // the grouping, not the click
  });

  it("double-click reopens a point's window; edits show at once and Cancel reverts them", () => {
    const t = drawFig8(new TestEditor());
    t.doubleClick(400, 350);
    expect(t.editor.placement?.editing).toEqual({ stroke: "s1", index: 2 });
    t.set({ r: [30, 31] });
    expect(t.editor.scene.strokes[0]?.points[2]?.r).toEqual([30, 31]);
    t.editor.cancelPlacement();
    expect(t.editor.scene.strokes[0]?.points[2]?.r).toEqual([12, 22]);
    t.doubleClick(400, 350).set({ color: ["#000000", "#ffffff"] }).confirm();
    expect(t.editor.scene.strokes[0]?.points[2]?.color).toEqual(["#000000", "#ffffff"]);
    t.editor.undo();
    expect(t.editor.scene.strokes[0]?.points[2]?.color).toEqual(DEFAULT_ATTRIBUTES.color);
  });

  it("Escape during a drag puts the point back", () => {
    const t = drawFig8(new TestEditor());
    t.pointerDown(250, 150).pointerMove(300, 200);
    t.tool.cancel();
    expect(t.editor.scene.strokes[0]?.points[1]).toMatchObject({ x: 250, y: 150 });
  });

  it("Space+drag pans the camera and edits nothing", () => {
    const t = drawFig8(new TestEditor());
    const scene = t.editor.scene;
    t.pointerDown(250, 150, { space: true }).pointerMove(280, 170, { space: true }).pointerUp(280, 170, { space: true });
    expect(t.editor.camera).toEqual({ zoom: 1, x: 30, y: 20 });
    expect(t.editor.scene).toBe(scene);
  });
});

describe("stroke settings, selection and deletion", () => {
  it("sets caps, degree, colour mode and outline mode, each undoable", () => {
    const t = drawFig8(new TestEditor());
    expect(t.editor.setStroke("s1", { start: { shape: "flat" }, end: { shape: "point", length: 2 } })).toBe(true);
    expect(t.editor.setStroke("s1", { degree: 2, colorMode: "radial", outlineMode: "offset" })).toBe(true);
    expect(t.editor.scene.strokes[0]).toMatchObject({
      degree: 2,
      colorMode: "radial",
      outlineMode: "offset",
      caps: { start: { shape: "flat" }, end: { shape: "point", length: 2 } },
    });
    t.editor.undo();
    expect(t.editor.scene.strokes[0]).toMatchObject({ degree: 3, colorMode: "linear" });
  });

  it("refuses a degree the stroke has too few points for", () => {
    const t = drawFig8(new TestEditor());
    expect(t.editor.setStroke("s1", { degree: 4 })).toBe(false);
    expect(t.editor.message?.text).toBe("Degree 4 needs 5 control points; stroke s1 has 4");
    expect(t.editor.scene.strokes[0]?.degree).toBe(3);
  });

  it("Shift-click adds strokes to the selection; Delete removes them and orphans their markings", () => {
    const core = { strokeAt: (s: SceneDoc) => (s.strokes.length === 1 ? "s1" : null) };
    const t = new TestEditor(core);
    drawFig8(t);
    FIG8_POINTS.forEach(([x, y]) => t.place(x + 3, y + 60, { r: [2, 2] }));
    t.rightClick();
    expect(t.editor.scene.strokes[1]?.parent).toBe("s1");
    FIG8_POINTS.forEach(([x, y]) => t.place(x, y + 200, { r: [3, 3] }));
    t.rightClick();
    t.click(100, 300);
    t.click(100, 500, { shift: true });
    expect([...t.editor.selection].sort()).toEqual(["s1", "s3"]);
    t.editor.deleteSelection();
    expect(t.editor.scene.strokes.map((s) => s.id)).toEqual(["s2"]);
    expect(t.editor.scene.strokes[0]).not.toHaveProperty("parent");
    t.editor.undo();
    expect(t.editor.scene.strokes.map((s) => s.id)).toEqual(["s1", "s2", "s3"]);
    expect(t.editor.scene.strokes[1]?.parent).toBe("s1");
  });

  it("Delete with nothing selected removes the last ungrouped point", () => {
    const t = new TestEditor();
    t.place(100, 100).place(200, 200);
    t.editor.select([]);
    t.editor.deleteSelection();
    expect(t.editor.pending.map((p) => p.x)).toEqual([100]);
  });

  it("undo and redo step through every edit back to the empty drawing", () => {
    const t = drawFig8(new TestEditor());
    t.drag([250, 150], [260, 140]);
    const steps = 4 + 1 + 1; // four points, the grouping, the drag
    for (let i = 0; i < steps; i++) expect(t.editor.undo()).toBe(true);
    expect(t.editor.undo()).toBe(false);
    expect(t.editor.scene.strokes).toHaveLength(0);
    expect(t.editor.pending).toHaveLength(0);
    for (let i = 0; i < steps; i++) expect(t.editor.redo()).toBe(true);
    expect(t.editor.scene.strokes[0]?.points[1]).toMatchObject({ x: 260, y: 140 });
  });
});

describe("lock mode", () => {
  it("clicking a circle locks its radius, clicking a point fixes it; clicking again frees", () => {
    const t = drawFig8(new TestEditor());
    t.editor.setLockMode(true);
    t.click(110, 300); // side-1 circle of point 0 (r = 10)
    t.click(250, 150); // point 1
    expect(t.editor.lockedRadii).toEqual([{ stroke: "s1", index: 0, side: 0 }]);
    expect(t.editor.fixedPoints).toEqual([{ stroke: "s1", index: 1 }]);
    t.click(110, 300);
    expect(t.editor.lockedRadii).toHaveLength(0);
    // In lock mode nothing moves and no window opens.
    const scene = t.editor.scene;
    t.drag([250, 150], [300, 300]).click(20, 20);
    expect(t.editor.scene).toBe(scene);
    expect(t.editor.placement).toBeNull();
  });
});

describe("camera", () => {
  it("zooming about a screen point keeps the canvas point under it", () => {
    const t = new TestEditor();
    t.editor.setCamera({ zoom: 1.5, x: 40, y: -20 });
    const before = t.editor.toCanvas(300, 200);
    t.editor.zoomAt(300, 200, 2.7);
    const after = t.editor.toCanvas(300, 200);
    expect(after.x).toBeCloseTo(before.x, 9);
    expect(after.y).toBeCloseTo(before.y, 9);
    expect(t.editor.camera.zoom).toBeCloseTo(4.05, 12);
  });

  it("zoom to fit centres the whole canvas in the viewport", () => {
    const t = new TestEditor();
    t.editor.zoomToFit(1000, 748, 24);
    const { zoom, x, y } = t.editor.camera;
    expect(zoom).toBeCloseTo(1, 12); // 700 px into 748 - 48
    expect(x).toBeCloseTo(150, 9);
    expect(y).toBeCloseTo(24, 9);
  });
});

describe("small traps", () => {
  it("a right-click while a new point's window is open groups that point too, rather than losing it", () => {
    const t = new TestEditor();
    FIG8_POINTS.slice(0, 3).forEach(([x, y]) => t.place(x, y));
    t.click(550, 200);
    expect(t.editor.placement).not.toBeNull();
    t.rightClick();
    expect(t.editor.scene.strokes[0]?.points).toHaveLength(4);
    expect(t.editor.pending).toHaveLength(0);
  });

  it("the status line says what Delete did", () => {
    const t = new TestEditor();
    t.place(10, 10).place(20, 20);
    t.editor.select([]);
    t.editor.deleteSelection();
    expect(t.editor.message?.text).toBe("Ungrouped point removed; 1 left");
  });
});

describe("the canvas", () => {
  it("setCanvas is one undo step; newDrawing empties the scene and resets the point values", () => {
    const t = new TestEditor();
    t.place(10, 10, { r: [250, 250] });
    t.editor.setCanvas({ width: 800, height: 500, background: "#203040", diffusion: "canvas" });
    expect(t.editor.scene.canvas).toEqual({ width: 800, height: 500, background: "#203040", diffusion: "canvas" });
    t.editor.undo();
    expect(t.editor.scene.canvas.width).toBe(700);
    t.editor.newDrawing({ width: 300, height: 200, background: "#ffffff" });
    expect(t.editor.scene.strokes).toHaveLength(0);
    expect(t.editor.pending).toHaveLength(0);
    expect(t.editor.scene.canvas).toEqual({ width: 300, height: 200, background: "#ffffff" });
    expect(t.editor.lastAttributes).toEqual(DEFAULT_ATTRIBUTES);
    t.editor.undo();
    expect(t.editor.pending).toHaveLength(1);
  });
});

describe("colours with alpha and recent colours", () => {
  it("alpha makes #rrggbbaa (opaque stays #rrggbb) and reads back", () => {
    expect(withAlpha("#FF0080", 1)).toBe("#ff0080");
    expect(withAlpha("#ff0080", 0.5)).toBe("#ff008080");
    expect(withAlpha("#ff0080", 0)).toBe("#ff008000");
    expect(alphaOf("#ff008080")).toBeCloseTo(128 / 255, 12);
    expect(alphaOf("#ff0080")).toBe(1);
  });

  it("confirmed points' colours are the recent colours, latest first, each once", () => {
    const t = new TestEditor();
    t.place(10, 10, { color: ["#111111", "#222222"] });
    t.place(20, 20, { color: ["#333333", "#111111"] });
    expect(t.editor.recentColors).toEqual(["#333333", "#111111", "#222222"]);
    t.click(30, 30);
    t.editor.cancelPlacement();
    expect(t.editor.recentColors).toHaveLength(3);
  });
});
