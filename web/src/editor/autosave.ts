/**
 * The drawing kept in the browser's localStorage, so that a reload or a crash loses nothing:
 * the scene, the ungrouped points and the attributes of the last confirmed point.
 */
import { messageOf } from "../util/errors";
import type { Drawing, Editor, PointAttributes, ViewMode } from "./editor";
import type { SceneDoc } from "../doc/scene";

export const AUTOSAVE_KEY = "xbsc.editor.autosave";

export interface Saved {
  version: 1;
  drawing: Drawing;
  lastAttributes: PointAttributes;
  view: ViewMode;
}

/** The part of `Storage` used here, so tests can pass a Map-backed one. */
export interface KeyValueStore {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

export function snapshot(editor: Editor): Saved {
  return { version: 1, drawing: editor.document, lastAttributes: editor.lastAttributes, view: editor.view };
}

/** Write the editor's state; false (and nothing thrown) when the store refuses, e.g. full. */
export function save(store: KeyValueStore, editor: Editor): boolean {
  try {
    store.setItem(AUTOSAVE_KEY, JSON.stringify(snapshot(editor)));
    return true;
  } catch {
    return false;
  }
}

/**
 * Read the saved state. The scene goes through `validate` (the core), so a damaged store
 * cannot put an invalid document in the editor: it gives an error to show instead.
 */
export function load(
  store: KeyValueStore,
  validate: (json: string) => SceneDoc,
): { saved: Saved } | { error: string } | null {
  const text = store.getItem(AUTOSAVE_KEY);
  if (text === null) return null;
  try {
    const raw = JSON.parse(text) as Partial<Saved>;
    if (raw.version !== 1 || !raw.drawing || typeof raw.drawing !== "object") {
      return { error: "the autosaved drawing is of an unknown version" };
    }
    const scene = validate(JSON.stringify(raw.drawing.scene));
    const pending = Array.isArray(raw.drawing.pending) ? raw.drawing.pending.filter(isPoint) : [];
    const view: ViewMode = raw.view === "flat" || raw.view === "diffused" ? raw.view : "construction";
    const last = raw.lastAttributes;
    const lastAttributes: PointAttributes =
      last && isPair(last.r, "number") && isPair(last.color, "string")
        ? { r: last.r, color: last.color, outer: Array.isArray(last.outer) && last.outer.length === 2 ? last.outer : [null, null] }
        : { r: [20, 20], color: ["#e53935", "#1e88e5"], outer: [null, null] };
    return { saved: { version: 1, drawing: { scene, pending }, lastAttributes, view } };
  } catch (e) {
    return { error: `the autosaved drawing could not be read: ${messageOf(e)}` };
  }
}

function isPair(v: unknown, type: "number" | "string"): v is [never, never] {
  return Array.isArray(v) && v.length === 2 && v.every((x) => typeof x === type && (type !== "number" || Number.isFinite(x)));
}

function isPoint(p: unknown): p is Drawing["pending"][number] {
  if (!p || typeof p !== "object") return false;
  const q = p as Record<string, unknown>;
  return typeof q.x === "number" && Number.isFinite(q.x) && typeof q.y === "number" && Number.isFinite(q.y) && isPair(q.r, "number") && isPair(q.color, "string");
}

/**
 * Save after every change of the drawing (once per burst of changes, in a microtask) and when
 * the page goes away; a refusal of the store shows on the status line.
 */
export function keep(store: KeyValueStore, editor: Editor, page: Pick<Window, "addEventListener">): void {
  let queued = false;
  let savedRevision = -1;
  editor.subscribe(() => {
    if (queued || editor.documentRevision === savedRevision) return;
    queued = true;
    queueMicrotask(() => {
      queued = false;
      savedRevision = editor.documentRevision;
      if (!save(store, editor)) editor.say("Autosave failed: this browser's storage is full or off", true);
    });
  });
  page.addEventListener("pagehide", () => save(store, editor));
}
