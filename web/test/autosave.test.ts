import { describe, expect, it, vi } from "vitest";
import { TestEditor, FIG8_POINTS } from "./helpers";
import { AUTOSAVE_DELAY_MS, AUTOSAVE_KEY, SPILLED, keep, load, loadAnywhere, save, saveAnywhere, serialize, snapshot, type BigStore, type KeyValueStore } from "../src/editor/autosave";
import type { SceneDoc } from "../src/doc/scene";

class MapStore implements KeyValueStore {
  readonly map = new Map<string, string>();
  getItem(key: string) {
    return this.map.get(key) ?? null;
  }
  setItem(key: string, value: string) {
    this.map.set(key, value);
  }
}

const passThrough = (json: string) => JSON.parse(json) as SceneDoc;

describe("autosave", () => {
  it("round-trips the scene, the ungrouped points and the last attributes", () => {
    const t = new TestEditor();
    FIG8_POINTS.forEach(([x, y]) => t.place(x, y, { r: [4, 8] }));
    t.rightClick();
    t.place(5, 6, { color: ["#010203", "#040506"] });
    t.editor.setView("flat");
    const store = new MapStore();
    expect(save(store, t.editor)).toBe(true);

    const result = load(store, passThrough);
    expect(result && "saved" in result).toBe(true);
    if (!result || !("saved" in result)) return;
    const fresh = new TestEditor();
    fresh.editor.restore(result.saved.drawing);
    expect(fresh.editor.scene).toEqual(t.editor.scene);
    expect(fresh.editor.pending).toEqual(t.editor.pending);
    expect(result.saved.lastAttributes.color).toEqual(["#010203", "#040506"]);
    expect(result.saved.view).toBe("flat");
  });

  it("nothing saved yet gives null", () => {
    expect(load(new MapStore(), passThrough)).toBeNull();
  });

  it("a damaged or invalid save gives an error, not a drawing", () => {
    const store = new MapStore();
    store.setItem(AUTOSAVE_KEY, "{not json");
    expect(load(store, passThrough)).toMatchObject({ error: expect.stringContaining("could not be read") });
    store.setItem(AUTOSAVE_KEY, JSON.stringify({ version: 1, drawing: { scene: {}, pending: [] } }));
    const refuse = () => {
      throw new Error("canvas: missing field");
    };
    expect(load(store, refuse)).toEqual({ error: "the autosaved drawing could not be read: canvas: missing field" });
    store.setItem(AUTOSAVE_KEY, JSON.stringify({ version: 7 }));
    expect(load(store, passThrough)).toEqual({ error: "the autosaved drawing is of an unknown version" });
  });

  it("drops malformed ungrouped points", () => {
    const store = new MapStore();
    const scene = { format: "xbsc", version: 1, canvas: { width: 10, height: 10 }, strokes: [] };
    const good = { x: 1, y: 2, r: [3, 4], color: ["#000000", "#ffffff"] };
    store.setItem(AUTOSAVE_KEY, JSON.stringify({ version: 1, drawing: { scene, pending: [good, { x: "a" }, null] } }));
    const result = load(store, passThrough);
    expect(result && "saved" in result && result.saved.drawing.pending).toEqual([good]);
  });

  it("a store that refuses (full) makes save return false", () => {
    const t = new TestEditor();
    const full: KeyValueStore = {
      getItem: () => null,
      setItem: () => {
        throw new Error("QuotaExceededError");
      },
    };
    expect(save(full, t.editor)).toBe(false);
  });

  it("writes exactly what JSON.stringify writes, reusing each unchanged stroke's text", () => {
    const t = new TestEditor();
    FIG8_POINTS.forEach(([x, y]) => t.place(x, y, { r: [4, 8] }));
    t.rightClick();
    FIG8_POINTS.forEach(([x, y]) => t.place(x + 5, y + 40));
    t.rightClick();
    t.place(1, 2);
    expect(serialize(snapshot(t.editor))).toBe(JSON.stringify(snapshot(t.editor)));
    t.editor.movePoint({ stroke: "s2", index: 0 }, 7, 8);
    expect(serialize(snapshot(t.editor))).toBe(JSON.stringify(snapshot(t.editor)));
    const empty = new TestEditor();
    expect(serialize(snapshot(empty.editor))).toBe(JSON.stringify(snapshot(empty.editor)));
  });

  it("keeps the drawing once it rests, once per drag, not while the stage's frames are busy, and when the page goes away", () => {
    vi.useFakeTimers();
    try {
      const t = new TestEditor();
      const store = new MapStore();
      let writes = 0;
      const counting: KeyValueStore = { getItem: (k) => store.getItem(k), setItem: (k, v) => (writes++, store.setItem(k, v)) };
      const handlers: Record<string, () => void> = {};
      keep(counting, t.editor, { addEventListener: (type: string, f: () => void) => (handlers[type] = f), setTimeout, clearTimeout } as never);
      FIG8_POINTS.forEach(([x, y]) => t.place(x, y));
      expect(writes).toBe(0);
      vi.advanceTimersByTime(AUTOSAVE_DELAY_MS + 1);
      expect(writes).toBe(1);
      t.rightClick();
      t.editor.beginGesture();
      for (let i = 0; i < 20; i++) {
        t.editor.movePoint({ stroke: "s1", index: 0 }, 100 + i, 300);
        vi.advanceTimersByTime(AUTOSAVE_DELAY_MS + 1);
      }
      expect(writes).toBe(1);
      t.editor.endGesture();
      vi.advanceTimersByTime(AUTOSAVE_DELAY_MS + 1);
      expect(writes).toBe(2);
      expect(JSON.parse(store.getItem(AUTOSAVE_KEY)!).drawing.scene.strokes[0].points[0].x).toBe(119);
      // While the stage draws a slice a frame, the save waits for it to end.
      let busy = true;
      t.editor.framesBusy = () => busy;
      t.editor.movePoint({ stroke: "s1", index: 0 }, 7, 7);
      vi.advanceTimersByTime(3 * (AUTOSAVE_DELAY_MS + 1));
      expect(writes).toBe(2);
      busy = false;
      vi.advanceTimersByTime(AUTOSAVE_DELAY_MS + 1);
      expect(writes).toBe(3);
      t.editor.movePoint({ stroke: "s1", index: 0 }, 5, 5);
      handlers.pagehide!();
      expect(writes).toBe(4);
    } finally {
      vi.useRealTimers();
    }
  });

  it("a drawing too big for localStorage goes to the big store, the marker written only once it is there", async () => {
    const t = new TestEditor();
    FIG8_POINTS.forEach(([x, y]) => t.place(x, y));
    t.rightClick();
    const store = new MapStore();
    const kept = new Map<string, string>();
    let fail = false;
    const big: BigStore = {
      get: async (k) => kept.get(k) ?? null,
      set: async (k, v) => {
        if (fail) throw new Error("quota");
        kept.set(k, v);
      },
    };
    const text = serialize(snapshot(t.editor));
    // Small enough: localStorage, as before.
    expect(await saveAnywhere(store, big, t.editor, text.length)).toBe(true);
    expect(store.getItem(AUTOSAVE_KEY)).toBe(text);
    // Too big: the big store, and the marker.
    t.editor.movePoint({ stroke: "s1", index: 0 }, 1, 2);
    expect(await saveAnywhere(store, big, t.editor, 10)).toBe(true);
    expect(store.getItem(AUTOSAVE_KEY)).toBe(SPILLED);
    const back = await loadAnywhere(store, big, passThrough);
    expect(back && "saved" in back && back.saved.drawing.scene.strokes[0]!.points[0]).toMatchObject({ x: 1, y: 2 });
    // A failed big write keeps the last complete save.
    fail = true;
    t.editor.movePoint({ stroke: "s1", index: 0 }, 3, 4);
    expect(await saveAnywhere(store, big, t.editor, 10)).toBe(false);
    const still = await loadAnywhere(store, big, passThrough);
    expect(still && "saved" in still && still.saved.drawing.scene.strokes[0]!.points[0]).toMatchObject({ x: 1, y: 2 });
    // The marker without the big store's copy is an error, not an empty drawing.
    kept.clear();
    expect(await loadAnywhere(store, big, passThrough)).toEqual({ error: expect.stringMatching(/IndexedDB/) });
  });
});
