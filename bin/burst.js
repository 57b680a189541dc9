#!/usr/bin/env node
// The `burst` command. The CLI is TypeScript (src/cli); tsx compiles it on the fly, so a clone
// needs no build step beyond `npm install` and the wasm build.
import { tsImport } from 'tsx/esm/api';

// `burst library --json | head` closes the pipe early: that is not an error.
process.stdout.on('error', (err) => {
  if (err.code === 'EPIPE') process.exit(0);
  throw err;
});

const { main } = await tsImport('../src/cli/main.ts', import.meta.url);
process.exitCode = await main(process.argv.slice(2));
