import { describe, expect, it } from "vitest";
import { TestEditor, FIG8_POINTS } from "./helpers";
import { AUTOSAVE_KEY, load, save, type KeyValueStore } from "../src/editor/autosave";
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
});
