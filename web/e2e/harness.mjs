// A small sequential test harness for the end-to-end run: named steps, one shared page, a
// closing "N passed, N failed" line, and a non-zero exit on any failure.
import assert from "node:assert/strict";

const tests = [];

export function test(name, fn) {
  tests.push({ name, fn });
}

export async function runAll(context) {
  let passed = 0;
  let failed = 0;
  // E2E_ONLY=regex runs the first scenario (it opens the page) and those whose names match.
  const only = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY) : null;
  for (const [index, { name, fn }] of tests.entries()) {
    if (only && index > 0 && !only.test(name)) continue;
    const started = Date.now();
    try {
      await fn(context);
      passed++;
      console.log(`  ok   ${name} (${Date.now() - started} ms)`);
    } catch (error) {
      failed++;
      console.log(`  FAIL ${name}\n       ${String(error?.stack ?? error).split("\n").join("\n       ")}`);
      if (context.onFailure) await context.onFailure(name).catch(() => {});
    }
  }
  console.log(`${passed} passed, ${failed} failed`);
  return failed === 0;
}

export { assert };
