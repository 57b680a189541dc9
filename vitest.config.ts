import { defineConfig } from 'vitest/config';

// Node suites only; the Chromium suite (tests/e2e) is driven by scripts/e2e.ts against the built page.
export default defineConfig({
  test: {
    include: ['tests/unit/**/*.test.ts', 'tests/wasm/**/*.test.ts'],
    environment: 'node',
    testTimeout: 120_000,
    hookTimeout: 120_000,
    pool: 'forks',
  },
});
