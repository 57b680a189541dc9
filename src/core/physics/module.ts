/**
 * Loads wasm/dist/burst_physics.wasm (a standalone module built by wasm/build.sh) in Node, in a
 * Web Worker or in the page, and wraps its raw exports. The module needs only two imports, which
 * this file supplies: a memory-growth notice and WASI's proc_exit. Nothing here touches a
 * Node-only module at import time: node:fs is imported dynamically, and only under Node.
 */
import { BW_ERROR } from './constants.ts';

/** The raw C exports (wasm/src/burst_physics.h). Pointers are byte offsets into `memory`. */
export interface RawExports {
  memory: WebAssembly.Memory;
  _initialize(): void;
  bw_version(): number;
  bw_last_error(): number;
  bw_heap_used(): number;
  bw_malloc(bytes: number): number;
  bw_free(ptr: number): void;
  bw_world_create(): number;
  bw_world_destroy(world: number): number;
  bw_world_set_param(world: number, param: number, value: number): number;
  bw_world_get_param(world: number, param: number): number;
  bw_world_step(world: number, substeps: number): number;
  bw_world_contact_count(world: number): number;
  bw_world_contacts(world: number): number;
  bw_world_snapshot_size(world: number): number;
  bw_world_snapshot(world: number, out: number): number;
  bw_world_restore(world: number, input: number): number;
  bw_character_create(world: number, bodies: number, count: number): number;
  bw_character_destroy(character: number): number;
  bw_character_body_count(character: number): number;
  bw_character_set_param(character: number, param: number, value: number): number;
  bw_character_get_param(character: number, param: number): number;
  bw_character_set_state(character: number, pose: number, vel: number): number;
  bw_character_read_state(character: number, pose: number, vel: number): number;
  bw_character_read_bodies(character: number, out: number): number;
  bw_character_set_targets(character: number, quats: number): number;
  bw_character_set_gain_scales(character: number, scales: number): number;
  bw_character_set_target_velocities(character: number, velocities: number): number;
  bw_character_read_torques(character: number, out: number): number;
  bw_character_set_root_target(character: number, target: number, omega: number, zeta: number): number;
  bw_character_apply_impulse(character: number, body: number, pointAndVector: number): number;
  bw_character_apply_force(character: number, body: number, pointAndVector: number): number;
}

/** What loadPhysics accepts: the module's bytes, a compiled module, or where to find it. */
export type PhysicsSource = ArrayBuffer | ArrayBufferView | WebAssembly.Module | URL | string;

function isNode(): boolean {
  const p = (globalThis as { process?: { versions?: { node?: string } } }).process;
  return typeof p?.versions?.node === 'string';
}

async function bytesFrom(source: URL | string): Promise<ArrayBuffer | Uint8Array> {
  let url: URL | null = null;
  if (source instanceof URL) url = source;
  else if (/^[a-z][a-z0-9+.-]*:/i.test(source) && !/^[a-z]:[\\/]/i.test(source)) url = new URL(source);
  if (isNode() && (url === null || url.protocol === 'file:')) {
    const fs = await import('node:fs/promises');
    const path = url ? (await import('node:url')).fileURLToPath(url) : source as string;
    try {
      return await fs.readFile(path);
    } catch (e) {
      throw new Error(`Burst.Physics: cannot read the module at ${path} (run bash wasm/build.sh): ${(e as Error).message}`);
    }
  }
  const target = url ?? new URL(source as string, (globalThis as { location?: { href: string } }).location?.href);
  const res = await fetch(target);
  if (!res.ok) throw new Error(`Burst.Physics: fetching ${target.href} failed: HTTP ${res.status}`);
  return await res.arrayBuffer();
}

/** Instantiates the module and runs its static constructors. */
export async function instantiate(source?: PhysicsSource): Promise<RawExports> {
  let module: WebAssembly.Module;
  if (source instanceof WebAssembly.Module) {
    module = source;
  } else {
    let bytes: ArrayBuffer | ArrayBufferView;
    // The literal URL inside new URL(..., import.meta.url) lets vite bundle the module as an asset.
    if (source === undefined) bytes = await bytesFrom(new URL('../../../wasm/dist/burst_physics.wasm', import.meta.url));
    else if (source instanceof URL || typeof source === 'string') bytes = await bytesFrom(source);
    else bytes = source;
    try {
      module = await WebAssembly.compile(bytes as BufferSource);
    } catch (e) {
      throw new Error(`Burst.Physics: the bytes are not a wasm module: ${(e as Error).message}`);
    }
  }
  const imports: Record<string, Record<string, WebAssembly.ImportValue>> = {};
  for (const imp of WebAssembly.Module.imports(module)) {
    if (imp.kind !== 'function') continue;
    const table = (imports[imp.module] ??= {});
    if (imp.name === 'emscripten_notify_memory_growth') table[imp.name] = () => {};
    else if (imp.name === 'proc_exit') {
      table[imp.name] = (code: number) => {
        throw new Error(`Burst.Physics: the module aborted (exit code ${code})`);
      };
    } else {
      const name = `${imp.module}.${imp.name}`;
      table[imp.name] = () => {
        throw new Error(`Burst.Physics: the module called ${name}, which this loader does not provide`);
      };
    }
  }
  const instance = await WebAssembly.instantiate(module, imports);
  const raw = instance.exports as unknown as RawExports;
  if (typeof raw.bw_world_create !== 'function') {
    throw new Error('Burst.Physics: the module has no bw_world_create export: not burst_physics.wasm');
  }
  raw._initialize();
  return raw;
}

/**
 * The module's memory and a reusable transfer buffer of doubles inside it. Views are re-taken after
 * any call that may allocate (the memory can grow, which detaches old views).
 */
export class Heap {
  readonly raw: RawExports;
  #buffer: ArrayBuffer | null = null;
  #f64: Float64Array = new Float64Array(0);
  #u8: Uint8Array = new Uint8Array(0);
  /** Byte offset of the transfer buffer and its size in doubles. */
  scratch = 0;
  scratchDoubles = 0;

  constructor(raw: RawExports) {
    this.raw = raw;
    this.reserve(4096);
  }

  /** Makes the transfer buffer hold at least `doubles` doubles; returns its byte offset. */
  reserve(doubles: number): number {
    if (doubles <= this.scratchDoubles) return this.scratch;
    if (this.scratch) this.raw.bw_free(this.scratch);
    const n = Math.max(doubles, this.scratchDoubles * 2);
    this.scratch = this.raw.bw_malloc(n * 8);
    if (!this.scratch) throw new Error(`Burst.Physics: out of wasm memory allocating ${n * 8} bytes`);
    this.scratchDoubles = n;
    return this.scratch;
  }

  /** A Float64Array over the whole memory (re-taken if the memory grew). */
  f64(): Float64Array {
    const buf = this.raw.memory.buffer;
    if (buf !== this.#buffer) {
      this.#buffer = buf;
      this.#f64 = new Float64Array(buf);
      this.#u8 = new Uint8Array(buf);
    }
    return this.#f64;
  }

  u8(): Uint8Array {
    this.f64();
    return this.#u8;
  }

  lastError(): string {
    const p = this.raw.bw_last_error();
    const u8 = this.u8();
    let end = p;
    while (end < u8.length && u8[end] !== 0) end++;
    let s = '';
    for (let i = p; i < end; i++) s += String.fromCharCode(u8[i]!);
    return s;
  }

  /** Throws `Burst.Physics: <the module's message>` if status is negative. */
  check(status: number, context: string): number {
    if (status < 0) throw new Error(`Burst.Physics: ${context}: ${this.lastError()}`);
    return status;
  }
}

export { BW_ERROR };
