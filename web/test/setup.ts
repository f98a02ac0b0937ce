// Every test file: the core loaded from web/pkg (scripts/build-wasm.sh), so that the format's
// rules come from it as in the browser.
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { loadCore } from "../src/core/wasm";

await loadCore(readFileSync(fileURLToPath(new URL("../pkg/xbsc_wasm_bg.wasm", import.meta.url))));
