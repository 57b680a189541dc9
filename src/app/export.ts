/**
 * Export of the current result: JSON (every field of the ResponseResult, typed arrays as plain
 * number arrays, plus the page's controls and a link that reproduces it) and file downloads.
 */
import type { ResponseResult } from '../core/response/types.ts';
import type { Controls } from './controls-state.ts';

function plain(value: unknown): unknown {
  if (ArrayBuffer.isView(value) && !(value instanceof DataView)) return Array.from(value as unknown as ArrayLike<number>);
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === 'object') {
    const out: Record<string, unknown> = {};
    for (const [k, v] of Object.entries(value)) out[k] = plain(v);
    return out;
  }
  return value;
}

/** The result as JSON text (units as in core/response/types.ts: metres, seconds, radians). */
export function resultToJson(result: ResponseResult, controls: Controls, link: string): string {
  return JSON.stringify(
    { format: 'burst-response', version: 1, link, controls, result: plain(result) },
    (_k, v) => (typeof v === 'number' && !Number.isFinite(v) ? null : v),
  );
}

/** Offers `text` as a file download named `name`. */
export function download(name: string, text: string, type: string): void {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** A file-name-safe stem for the current scenario, e.g. "kick-walk-facing90". */
export function fileStem(c: Controls): string {
  const s = (x: string): string => x.replace(/[^a-z0-9]+/gi, '_').replace(/^_|_$/g, '');
  return `burst-${s(c.attackerClip)}-${s(c.recipientClip)}-facing${Math.round(c.facingDeg)}`;
}
