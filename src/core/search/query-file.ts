/**
 * A file of recorded search queries (the trajectories the response pipeline sends to the search),
 * for benchmarks and tests that must run on real simulated motion rather than on library cuts.
 *
 * Layout, little-endian: the 4 bytes "BSQ1", a uint32 byte length J of a UTF-8 JSON header, the
 * header padded with spaces to a multiple of 4 bytes, then every query's bodies as float32s back
 * to back (BODY_FRAME_STRIDE floats a frame, layout.ts: world positions in metres, rotations
 * x y z w). The header is { queries: [{ label, rate, frames, contactEndTime, options, reach? }] }:
 * rate in Hz, frames the query's frame count, contactEndTime in seconds after the impact (a JSON
 * number round-trips the float64 exactly), options the search options sent with it, reach the
 * query's reach target if it had one (reach.ts ReachTarget: the target (x, z) in metres, its
 * weight and tolerance).
 */
import { BODY_FRAME_STRIDE } from '../character/layout.ts';
import type { SearchOptions, SearchQuery } from './query.ts';
import type { ReachTarget } from './reach.ts';

/** One recorded query and the options it was sent with. */
export interface RecordedQuery {
  /** Where it came from, e.g. "humanoid3d_kick facing 90 burst 0". */
  label: string;
  query: SearchQuery & { bodies: Float32Array; contactEndTime: number };
  options: Partial<SearchOptions>;
}

const MAGIC = 'BSQ1';
const E = 'Burst.SearchQueries';

interface HeaderEntry {
  label: string;
  rate: number;
  frames: number;
  contactEndTime: number;
  options: Partial<SearchOptions>;
  reach?: ReachTarget;
}

/** Encodes queries into a new byte array (owned by the caller). Bodies are stored as float32. */
export function encodeQueries(queries: readonly RecordedQuery[]): Uint8Array {
  const entries: HeaderEntry[] = queries.map((r, i) => {
    const n = r.query.bodies.length;
    if (n === 0 || n % BODY_FRAME_STRIDE !== 0) {
      throw new Error(`${E}: query ${i} "${r.label}": bodies: expected a whole number of ${BODY_FRAME_STRIDE}-float frames, got ${n} floats`);
    }
    const reach = r.query.reach;
    return {
      label: r.label, rate: r.query.rate, frames: n / BODY_FRAME_STRIDE, contactEndTime: r.query.contactEndTime, options: r.options,
      ...(reach ? { reach: { reach: [reach.reach[0], reach.reach[1]] as [number, number], weight: reach.weight, tolerance: reach.tolerance } } : {}),
    };
  });
  let json = JSON.stringify({ queries: entries });
  const raw = new TextEncoder().encode(json);
  json += ' '.repeat((4 - (raw.length % 4)) % 4);
  const head = new TextEncoder().encode(json);
  let floats = 0;
  for (const e of entries) floats += e.frames * BODY_FRAME_STRIDE;
  const out = new Uint8Array(8 + head.length + 4 * floats);
  const view = new DataView(out.buffer);
  for (let i = 0; i < 4; i++) out[i] = MAGIC.charCodeAt(i);
  view.setUint32(4, head.length, true);
  out.set(head, 8);
  let o = 8 + head.length;
  for (const r of queries) {
    const b = r.query.bodies;
    for (let i = 0; i < b.length; i++, o += 4) view.setFloat32(o, b[i]!, true);
  }
  return out;
}

/** A header's reach target, checked: `where` names the query in the error. */
function readReach(raw: unknown, where: string): ReachTarget {
  const r = raw as Partial<ReachTarget> | null;
  const xz = r?.reach;
  if (typeof r !== 'object' || r === null || !Array.isArray(xz) || xz.length !== 2 || !xz.every(Number.isFinite)) {
    throw new Error(`${where}: reach.reach must be two finite numbers (x, z in metres), got ${JSON.stringify(xz)}`);
  }
  if (!(typeof r.weight === 'number' && r.weight >= 0)) throw new Error(`${where}: reach.weight must be a number >= 0, got ${JSON.stringify(r.weight)}`);
  if (!(typeof r.tolerance === 'number' && r.tolerance >= 0)) throw new Error(`${where}: reach.tolerance must be a number >= 0, got ${JSON.stringify(r.tolerance)}`);
  return { reach: [xz[0]!, xz[1]!], weight: r.weight, tolerance: r.tolerance };
}

/**
 * Decodes a file of recorded queries. Each query's bodies are a new Float32Array (owned by the
 * caller). Throws `Burst.SearchQueries: byte N: ...` or `... query i: ...` on a malformed file.
 */
export function decodeQueries(bytes: Uint8Array): RecordedQuery[] {
  if (bytes.length < 8) throw new Error(`${E}: byte 0: expected at least 8 bytes, got ${bytes.length}`);
  const magic = String.fromCharCode(bytes[0]!, bytes[1]!, bytes[2]!, bytes[3]!);
  if (magic !== MAGIC) throw new Error(`${E}: byte 0: expected the magic "${MAGIC}", got ${JSON.stringify(magic)}`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const J = view.getUint32(4, true);
  if (J % 4 !== 0 || 8 + J > bytes.length) throw new Error(`${E}: byte 4: header length ${J} is not a multiple of 4 within ${bytes.length} bytes`);
  let header: { queries?: unknown };
  try {
    header = JSON.parse(new TextDecoder().decode(bytes.subarray(8, 8 + J))) as { queries?: unknown };
  } catch (e) {
    throw new Error(`${E}: byte 8: the header is not JSON (${(e as Error).message})`);
  }
  if (!Array.isArray(header.queries)) throw new Error(`${E}: byte 8: the header has no "queries" list`);
  const out: RecordedQuery[] = [];
  let o = 8 + J;
  header.queries.forEach((raw: unknown, i: number) => {
    const e = raw as HeaderEntry;
    const where = `${E}: query ${i}`;
    if (typeof e !== 'object' || e === null) throw new Error(`${where}: expected an object`);
    if (!Number.isInteger(e.frames) || e.frames < 1) throw new Error(`${where}: frames must be a whole number >= 1, got ${e.frames}`);
    if (!(e.rate > 0)) throw new Error(`${where}: rate must be > 0 Hz, got ${e.rate}`);
    if (!(e.contactEndTime >= 0)) throw new Error(`${where}: contactEndTime must be >= 0 s, got ${e.contactEndTime}`);
    const n = e.frames * BODY_FRAME_STRIDE;
    if (o + 4 * n > bytes.length) {
      throw new Error(`${where}: byte ${o}: ${e.frames} frames need ${4 * n} bytes, only ${bytes.length - o} left`);
    }
    const bodies = new Float32Array(n);
    for (let k = 0; k < n; k++, o += 4) bodies[k] = view.getFloat32(o, true);
    const query: RecordedQuery['query'] = { bodies, rate: e.rate, contactEndTime: e.contactEndTime };
    if (e.reach !== undefined) query.reach = readReach(e.reach, where);
    out.push({ label: String(e.label), query, options: e.options ?? {} });
  });
  if (o !== bytes.length) throw new Error(`${E}: byte ${o}: ${bytes.length - o} bytes left after the last query`);
  return out;
}
