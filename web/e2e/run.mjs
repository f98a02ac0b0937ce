// End-to-end tests of the editor: the built app served by `vite preview` on a free local port,
// driven in Debian's Chromium through playwright-core (no browser download).
//   node e2e/run.mjs            (after `npm run build`; scripts/e2e.sh does both)
//   node e2e/run.mjs bench      the scale measurement instead (scripts/e2e-bench.sh)
//   E2E_DIST=dir                serve the build in dir instead of web/dist (a baseline's)
// Screenshots go to out/screenshots/ at the repository root (or E2E_SCREENSHOTS).
import { spawn } from "node:child_process";
import { mkdirSync, readdirSync, rmSync } from "node:fs";
import { createServer } from "node:net";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { runAll } from "./harness.mjs";

const suites = { tests: "./tests.mjs", bench: "./bench.mjs" };
const suite = process.argv[2] ?? "tests";
if (!(suite in suites)) {
  console.log(`e2e: unknown suite ${suite}; expected one of: ${Object.keys(suites).join(", ")}`);
  process.exit(2);
}
await import(suites[suite]);

const here = dirname(fileURLToPath(import.meta.url));
const web = resolve(here, "..");
const root = resolve(web, "..");
const shots = resolve(process.env.E2E_SCREENSHOTS ?? join(root, "out", "screenshots"));
const chromiumPath = process.env.CHROMIUM ?? "/usr/bin/chromium";

function freePort() {
  return new Promise((res, rej) => {
    const srv = createServer();
    srv.once("error", rej);
    srv.listen(0, "127.0.0.1", () => {
      const { port } = srv.address();
      srv.close(() => res(port));
    });
  });
}

async function waitForServer(url, child, ms = 30_000) {
  const deadline = Date.now() + ms;
  while (Date.now() < deadline) {
    if (child.exitCode !== null) throw new Error(`vite preview exited with ${child.exitCode}`);
    try {
      const r = await fetch(url);
      if (r.ok) return;
    } catch {
      // not up yet
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error(`vite preview did not answer at ${url} within ${ms} ms`);
}

async function main() {
  mkdirSync(shots, { recursive: true });
  // Only this run's pictures: drop the PNGs an earlier run left.
  for (const name of readdirSync(shots)) if (name.endsWith(".png")) rmSync(join(shots, name));
  const port = await freePort();
  const url = `http://127.0.0.1:${port}/`;
  const vite = join(web, "node_modules", "vite", "bin", "vite.js");
  // E2E_DIST: another build of the app to serve (a baseline's, measured beside this one).
  const dist = process.env.E2E_DIST ? ["--outDir", resolve(process.env.E2E_DIST)] : [];
  const server = spawn(process.execPath, [vite, "preview", "--host", "127.0.0.1", "--port", String(port), "--strictPort", "--bypass-lock", ...dist], {
    cwd: web,
    stdio: ["ignore", "pipe", "pipe"],
  });
  let serverLog = "";
  server.stdout.on("data", (d) => (serverLog += d));
  server.stderr.on("data", (d) => (serverLog += d));
  let browser;
  let ok = false;
  try {
    await waitForServer(url, server);
    // playwright-core starts Chromium with a fresh temporary profile (--user-data-dir) each run.
    browser = await chromium.launch({
      executablePath: chromiumPath,
      headless: true,
      args: [
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
      ],
    });
    const context = await browser.newContext({ viewport: { width: 1280, height: 860 }, acceptDownloads: true });
    const page = await context.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
    console.log(`e2e: ${url} in ${chromiumPath}; screenshots in ${shots}`);
    ok = await runAll({
      page,
      url,
      shots,
      errors,
      onFailure: (name) => page.screenshot({ path: join(shots, `FAILED-${name.replace(/[^a-z0-9]+/gi, "-")}.png`) }),
    });
  } catch (e) {
    console.log(`e2e: could not run: ${e?.stack ?? e}\n${serverLog}`);
    console.log("0 passed, 1 failed");
  } finally {
    await browser?.close();
    server.kill("SIGTERM");
  }
  console.log(`e2e: screenshots in ${shots}`);
  process.exit(ok ? 0 : 1);
}

await main();
