/**
 * The autosave's store for drawings too big for localStorage: one IndexedDB object store of
 * texts by key. Null where the browser has no IndexedDB (the autosave then says when a drawing
 * does not fit).
 */
import type { BigStore } from "../editor/autosave";

const DB = "xbsc-editor";
const STORE = "autosave";

function request<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error ?? new Error("IndexedDB request failed"));
  });
}

export function indexedDbStore(): BigStore | null {
  if (typeof indexedDB === "undefined") return null;
  let db: Promise<IDBDatabase> | null = null;
  const open = () => {
    db ??= new Promise((resolve, reject) => {
      const r = indexedDB.open(DB, 1);
      r.onupgradeneeded = () => r.result.createObjectStore(STORE);
      r.onsuccess = () => resolve(r.result);
      r.onerror = () => reject(r.error ?? new Error("IndexedDB did not open"));
    });
    return db;
  };
  return {
    async get(key) {
      const d = await open();
      const value: unknown = await request(d.transaction(STORE, "readonly").objectStore(STORE).get(key));
      return typeof value === "string" ? value : null;
    },
    async set(key, value) {
      const d = await open();
      const tx = d.transaction(STORE, "readwrite");
      tx.objectStore(STORE).put(value, key);
      await new Promise<void>((resolve, reject) => {
        tx.oncomplete = () => resolve();
        tx.onerror = () => reject(tx.error ?? new Error("IndexedDB write failed"));
        tx.onabort = () => reject(tx.error ?? new Error("IndexedDB write aborted"));
      });
    },
  };
}
