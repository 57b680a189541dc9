import { defineConfig } from 'vitest/config';

// The browser suite: the built page (vite build) served by vite preview on localhost, driven in
// Debian's Chromium by playwright-core. tests/e2e/global-setup.ts builds and serves it.
export default defineConfig({
  test: {
    include: ['tests/e2e/**/*.e2e.test.ts'],
    environment: 'node',
    globalSetup: ['tests/e2e/global-setup.ts'],
    testTimeout: 180_000,
    hookTimeout: 180_000,
    fileParallelism: false,
  },
});
