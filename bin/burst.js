#!/usr/bin/env node
// The `burst` command. In the installed package it runs the bundled CLI (dist/lib/cli.js, built by
// `npm run build:lib` with the library: no run-time dependency). In a clone of the repository,
// where src/cli is, it runs the TypeScript itself through tsx (a development dependency), so the
// command always runs the sources a developer is editing.
import { existsSync } from 'node:fs';

// `burst library --json | head` closes the pipe early: that is not an error.
process.stdout.on('error', (err) => {
  if (err.code === 'EPIPE') process.exit(0);
  throw err;
});

const source = new URL('../src/cli/main.ts', import.meta.url);
let main;
if (existsSync(source)) {
  const { tsImport } = await import('tsx/esm/api');
  ({ main } = await tsImport(source.href, import.meta.url));
} else {
  ({ main } = await import('../dist/lib/cli.js'));
}
process.exitCode = await main(process.argv.slice(2));
