/**
 * The one way tests/wasm loads the physics module: the artifact wasm/build.sh just wrote,
 * wasm/dist/burst_physics.wasm, refused if its build stamp is missing (a half-built or foreign file).
 */
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { loadPhysics, type Physics } from '../../src/core/physics/index.ts';
import { instantiate, type RawExports } from '../../src/core/physics/module.ts';

export const WASM_PATH = fileURLToPath(new URL('../../wasm/dist/burst_physics.wasm', import.meta.url));
const STAMP_PATH = fileURLToPath(new URL('../../wasm/dist/.stamp-wasm', import.meta.url));

function artifact(): Uint8Array {
  if (!existsSync(WASM_PATH) || !existsSync(STAMP_PATH)) {
    throw new Error(`tests/wasm: ${WASM_PATH} is missing or has no build stamp: run bash wasm/build.sh`);
  }
  return readFileSync(WASM_PATH);
}

let shared: Promise<Physics> | null = null;

/** One module instance per test file (vitest forks a process per file). */
export function physics(): Promise<Physics> {
  shared ??= loadPhysics(artifact());
  return shared;
}

/** A fresh, separate module instance (its own memory). */
export function freshPhysics(): Promise<Physics> {
  return loadPhysics(artifact());
}

/** The raw C exports of a fresh instance, for tests of the C-level checks. */
export function rawModule(): Promise<RawExports> {
  return instantiate(artifact());
}
