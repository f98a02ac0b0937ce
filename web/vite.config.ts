import { defineConfig } from "vitest/config";

// The examples live at the repository root (one scene per figure of the paper) and are bundled
// into the gallery; the dev server needs leave to read them.
export default defineConfig({
  base: "./",
  server: { fs: { allow: [".."] } },
  build: { target: "es2022" },
  // Two module workers import the core like the page does: the diffused view's solver
  // (src/core/diffusionWorker.ts) and the flat picture's (src/view/flatWorker.ts).
  worker: { format: "es" },
  test: {
    include: ["test/**/*.test.ts"],
    environment: "node",
    setupFiles: ["test/setup.ts"],
    // Some tests run real solves through the wasm core (a diffused view's drags and undo, about
    // 1 s each on an idle machine). Vitest's default of 5 s failed them on a machine busy with
    // builds; a test that truly hangs still fails.
    testTimeout: 60_000,
  },
});
