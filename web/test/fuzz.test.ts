/**
 * Seeded random sessions of clicks, drags, right-clicks, window edits, undo and redo: the
 * document never holds a number that is not finite or a negative radius, and undoing
 * everything returns to the empty drawing.
 */
import { describe, expect, it } from "vitest";
import { TestEditor } from "./helpers";

/** SplitMix32-style generator: a fixed seed gives the same session everywhere. */
function random(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x9e3779b9) >>> 0;
    let z = s;
    z = Math.imul(z ^ (z >>> 16), 0x85ebca6b) >>> 0;
    z = Math.imul(z ^ (z >>> 13), 0xc2b2ae35) >>> 0;
    return ((z ^ (z >>> 16)) >>> 0) / 2 ** 32;
  };
}

describe("random sessions", () => {
  for (const seed of [1, 2, 3, 4, 5, 6, 7, 8]) {
    it(`seed ${seed}: no NaN, no negative radius, undo returns to the start`, () => {
      const rnd = random(seed);
      const t = new TestEditor();
      const at = () => [Math.round(rnd() * 700), Math.round(rnd() * 700)] as [number, number];
      for (let step = 0; step < 300; step++) {
        const r = rnd();
        if (r < 0.3) {
          const [x, y] = at();
          t.click(x, y);
          if (t.editor.placement) {
            if (rnd() < 0.8) t.set({ r: [rnd() * 60 - 5, rnd() * 60 - 5] }).confirm();
            else t.editor.cancelPlacement();
          }
        } else if (r < 0.4) {
          t.rightClick();
        } else if (r < 0.7) {
          // Drag from a control point (when there is one) or from anywhere.
          const strokes = t.editor.scene.strokes;
          const stroke = strokes[Math.floor(rnd() * strokes.length)];
          const p = stroke?.points[Math.floor(rnd() * stroke.points.length)];
          const from: [number, number] = p ? [p.x + (rnd() < 0.5 ? 0 : p.r[0]), p.y] : at();
          t.drag(from, at(), 1 + Math.floor(rnd() * 5));
          if (t.editor.placement) t.editor.cancelPlacement();
        } else if (r < 0.8) {
          t.editor.undo();
        } else if (r < 0.88) {
          t.editor.redo();
        } else if (r < 0.93) {
          const id = t.editor.scene.strokes[0]?.id;
          if (id) t.editor.setStroke(id, { degree: 1 + Math.floor(rnd() * 5) });
        } else {
          t.editor.select(t.editor.scene.strokes.filter(() => rnd() < 0.3).map((s) => s.id));
          t.editor.deleteSelection();
        }
        for (const p of [...t.editor.pending, ...t.editor.scene.strokes.flatMap((s) => s.points)]) {
          expect(Number.isFinite(p.x) && Number.isFinite(p.y)).toBe(true);
          expect(p.r.every((v) => Number.isFinite(v) && v >= 0)).toBe(true);
        }
        for (const s of t.editor.scene.strokes) expect(s.points.length).toBeGreaterThan(s.degree);
      }
      expect(t.editor.inGesture).toBe(false);
      while (t.editor.undo());
      expect(t.editor.scene.strokes).toEqual([]);
      expect(t.editor.pending).toEqual([]);
    });
  }
});
