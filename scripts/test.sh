#!/usr/bin/env bash
# Every test Burst has, after scripts/setup.sh: the type check, the Node suites (tests/unit and
# tests/wasm, with vitest) and the browser suite (tests/e2e: the built page in Chromium). Ends
# with one summary line, "burst: N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
status=0

echo "== type check (tsc --noEmit)"
if npx tsc --noEmit -p tsconfig.json; then tsc_ok=1; else tsc_ok=0; status=1; fi

echo "== Node suites (vitest: tests/unit, tests/wasm)"
npx vitest run --passWithNoTests --reporter=default --reporter=json --outputFile.json="$out/node.json" || status=1

echo "== browser suite (vitest + playwright-core + Chromium: tests/e2e)"
npx vitest run --config vitest.e2e.config.ts --passWithNoTests --reporter=default --reporter=json --outputFile.json="$out/e2e.json" || status=1

node -e '
  const fs = require("fs");
  let passed = Number(process.argv[1]), failed = 1 - passed, skipped = 0;
  for (const f of process.argv.slice(2)) {
    if (!fs.existsSync(f)) { failed++; continue; }
    const r = JSON.parse(fs.readFileSync(f, "utf8"));
    passed += r.numPassedTests; failed += r.numFailedTests; skipped += r.numPendingTests + r.numTodoTests;
    if (!r.success && r.numFailedTests === 0) failed++; // a suite that failed to load
  }
  console.log(`burst: ${passed} passed, ${failed} failed` + (skipped ? `, ${skipped} skipped` : ""));
' "$tsc_ok" "$out/node.json" "$out/e2e.json"
exit $status
