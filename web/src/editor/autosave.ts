/**
 * The drawing kept in the browser's localStorage, so that a reload or a crash loses nothing:
 * the scene, the ungrouped points and the attributes of the last confirmed point.
 */
import { messageOf } from "../util/errors";
import type { Drawing, Editor, PointAttributes, ViewMode } from "./editor";
import { sceneJson, type SceneDoc } from "../doc/scene";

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

/**
 * Where a drawing too big for localStorage goes (IndexedDB in the browser: `ui/bigStore.ts`).
 * Browsers give localStorage about five million characters; ten thousand strokes take some six.
 */
export interface BigStore {
  get(key: string): Promise<string | null>;
  set(key: string, value: string): Promise<void>;
}

/** Texts longer than this go to the big store; localStorage then holds `SPILLED`. */
export const LOCAL_LIMIT = 4_000_000;
export const SPILLED = '{"version":1,"in":"big store"}';

export function snapshot(editor: Editor): Saved {
  return { version: 1, drawing: editor.document, lastAttributes: editor.lastAttributes, view: editor.view };
}

/**
 * `JSON.stringify(saved)`, with each stroke's text kept from the last time (`sceneJson`): a save
 * after an edit of one stroke of ten thousand writes one stroke's JSON and joins the others'.
 */
export function serialize(saved: Saved): string {
  const drawing = `{"scene":${sceneJson(saved.drawing.scene)},"pending":${JSON.stringify(saved.drawing.pending)}}`;
  return `{"version":${saved.version},"drawing":${drawing},"lastAttributes":${JSON.stringify(saved.lastAttributes)},"view":${JSON.stringify(saved.view)}}`;
}

/** Write the editor's state; false (and nothing thrown) when the store refuses, e.g. full. */
export function save(store: KeyValueStore, editor: Editor): boolean {
  try {
    store.setItem(AUTOSAVE_KEY, serialize(snapshot(editor)));
    return true;
  } catch {
    return false;
  }
}

/**
 * Write the editor's state to localStorage, or, when longer than `LOCAL_LIMIT`, to `big`: the
 * marker `SPILLED` replaces the local copy only once the big store has the text, so a failure
 * or a closed page on the way leaves the last complete save readable.
 */
export async function saveAnywhere(store: KeyValueStore, big: BigStore | null, editor: Editor, limit = LOCAL_LIMIT): Promise<boolean> {
  const text = serialize(snapshot(editor));
  try {
    if (text.length <= limit || !big) {
      store.setItem(AUTOSAVE_KEY, text);
      return true;
    }
    await big.set(AUTOSAVE_KEY, text);
    store.setItem(AUTOSAVE_KEY, SPILLED);
    return true;
  } catch {
    return false;
  }
}

/** `load`, following the marker to the big store when the drawing is there. */
export async function loadAnywhere(
  store: KeyValueStore,
  big: BigStore | null,
  validate: (json: string) => SceneDoc,
): Promise<{ saved: Saved } | { error: string } | null> {
  let text = store.getItem(AUTOSAVE_KEY);
  if (text === SPILLED) {
    try {
      text = big ? await big.get(AUTOSAVE_KEY) : null;
    } catch (e) {
      return { error: `the autosaved drawing could not be read from this browser's IndexedDB: ${messageOf(e)}` };
    }
    if (text === null) return { error: "the autosaved drawing was kept in this browser's IndexedDB, and is not there any more" };
  }
  return parseSaved(text, validate);
}

/**
 * Read the saved state. The scene goes through `validate` (the core), so a damaged store
 * cannot put an invalid document in the editor: it gives an error to show instead.
 */
export function load(
  store: KeyValueStore,
  validate: (json: string) => SceneDoc,
): { saved: Saved } | { error: string } | null {
  return parseSaved(store.getItem(AUTOSAVE_KEY), validate);
}

function parseSaved(text: string | null, validate: (json: string) => SceneDoc): { saved: Saved } | { error: string } | null {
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

/** How long the drawing rests before it is saved, ms. */
export const AUTOSAVE_DELAY_MS = 400;

/**
 * Save once the drawing has rested `AUTOSAVE_DELAY_MS` after a change (not during a drag: one
 * save per gesture, not one per frame), and when the page goes away; a refusal of the store
 * shows on the status line.
 */
export function keep(
  store: KeyValueStore,
  editor: Editor,
  page: Pick<Window, "addEventListener" | "setTimeout" | "clearTimeout">,
  big: BigStore | null = null,
): void {
  let timer: number | null = null;
  // The document's revision: a new time on the timeline changes nothing that is saved.
  let savedRevision = editor.documentRevision;
  const flush = () => {
    timer = null;
    if (editor.documentRevision === savedRevision) return;
    // Not in a drag, nor while the stage draws a slice a frame (the lines of a scene just
    // opened): writing ten thousand strokes takes some 50-90 ms that those frames would wait for.
    if (editor.inGesture || editor.framesBusy()) {
      timer = page.setTimeout(flush, AUTOSAVE_DELAY_MS);
      return;
    }
    savedRevision = editor.documentRevision;
    void saveAnywhere(store, big, editor).then((ok) => {
      if (!ok) editor.say("Autosave failed: this browser's storage is full or off", true);
    });
  };
  editor.subscribe(() => {
    if (editor.documentRevision === savedRevision) return;
    if (timer !== null) page.clearTimeout(timer);
    timer = page.setTimeout(flush, AUTOSAVE_DELAY_MS);
  });
  // A big drawing's write to IndexedDB may not finish as the page goes; the last one that did stays.
  page.addEventListener("pagehide", () => void saveAnywhere(store, big, editor));
}
