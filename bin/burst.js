#!/usr/bin/env node
// The `burst` command. The CLI is TypeScript (src/cli); tsx compiles it on the fly, so a clone
// needs no build step beyond `npm install` and the wasm build.
import { tsImport } from 'tsx/esm/api';

const { main } = await tsImport('../src/cli/main.ts', import.meta.url);
process.exitCode = await main(process.argv.slice(2));
