import { defineConfig } from 'vite';

// Cross-origin isolation lets the page share the motion library with the search worker as a
// SharedArrayBuffer and gives precise timers. Any other static host must send these two headers
// too (see README); without them Burst falls back to transferring copies.
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  base: './',
  publicDir: 'public',
  server: { headers: isolation, host: '127.0.0.1' },
  preview: { headers: isolation, host: '127.0.0.1' },
  worker: { format: 'es' },
  build: {
    outDir: 'dist/site',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 1500,
  },
});
