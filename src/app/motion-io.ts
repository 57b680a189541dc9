/**
 * BVH in and out for the page: dropped files are read and retargeted onto the Burst character in
 * the import worker, with the chosen joint map (a preset, "auto", or a JSON map file dropped with
 * them); the current result is written as BVH by the library's result writer.
 */
import { HUMANOID } from '../core/character/humanoid.ts';
import { BVH_PRESETS, parseBvhMap, type BvhMap } from '../core/motion/bvh-maps.ts';
import type { Clip } from '../core/motion/clip.ts';
import { writeResultBvh } from '../core/response/export.ts';
import type { ResponseResult } from '../core/response/types.ts';
import type { ImportReply, ImportRequest } from './import.worker.ts';

/** Names of the joint maps the user can choose from: "auto" (best-fitting preset) and the presets. */
export const JOINT_MAPS: string[] = ['auto', ...Object.keys(BVH_PRESETS)];

/** User maps loaded from dropped .json files, by name ("map: FILE"). */
const userMaps = new Map<string, BvhMap>();

export interface ImportedClip {
  clip: Clip;
  file: string;
}

export interface ImportOutcome {
  clips: ImportedClip[];
  /** One message per failed file, naming the file and what is wrong and where. */
  errors: string[];
  /** Joint maps added from .json files (names to add to the chooser). */
  maps: string[];
}

let worker: Worker | null = null;
let nextId = 1;
const waiting = new Map<number, (r: ImportReply) => void>();

function importer(): Worker {
  if (worker) return worker;
  const w = new Worker(new URL('./import.worker.ts', import.meta.url), { type: 'module', name: 'burst-import' });
  w.onmessage = (e: MessageEvent<ImportReply>) => {
    const done = waiting.get(e.data.id);
    waiting.delete(e.data.id);
    done?.(e.data);
  };
  w.onerror = (e) => {
    e.preventDefault();
    // The worker itself failed: fail every file in flight and start afresh next time.
    for (const [id, done] of waiting) done({ id, ok: false, message: `Burst.App: the import worker stopped (${e.message})` });
    waiting.clear();
    w.terminate();
    worker = null;
  };
  worker = w;
  return w;
}

function uniqueName(base: string, taken: Set<string>): string {
  let name = base, k = 2;
  while (taken.has(name)) name = `${base} (${k++})`;
  taken.add(name);
  return name;
}

/**
 * Imports the files with the joint map `jointMap`: .json files first become user maps (and, when
 * dropped together with BVH files, the map those use); each .bvh becomes a clip whose name, from the
 * file name, avoids the names in `taken`. Every failure becomes one message; the other files load.
 */
export async function importBvhFiles(files: File[], jointMap: string, taken: Set<string>): Promise<ImportOutcome> {
  const out: ImportOutcome = { clips: [], errors: [], maps: [] };
  let map: string | BvhMap = userMaps.get(jointMap) ?? jointMap;
  for (const f of files.filter((f) => /\.json$/i.test(f.name))) {
    try {
      const m = parseBvhMap(await f.text(), f.name);
      const name = `map: ${f.name}`;
      userMaps.set(name, m);
      out.maps.push(name);
      map = m;
    } catch (err) {
      out.errors.push(err instanceof Error ? err.message : String(err));
    }
  }
  const names = new Set(taken);
  const jobs = files
    .filter((f) => !/\.json$/i.test(f.name))
    .map(async (f) => {
      if (!/\.bvh$/i.test(f.name)) {
        out.errors.push(`Burst.App: ${f.name}: not a .bvh file (drop BVH motion files, or a .json joint map)`);
        return;
      }
      const text = await f.text();
      const id = nextId++;
      const name = uniqueName(f.name.replace(/\.bvh$/i, ''), names);
      const reply = await new Promise<ImportReply>((resolve) => {
        waiting.set(id, resolve);
        importer().postMessage({ id, text, file: f.name, map, name } satisfies ImportRequest);
      });
      if (reply.ok) out.clips.push({ clip: reply.clip, file: f.name });
      else out.errors.push(reply.message);
    });
  await Promise.all(jobs);
  // keep the drop order
  out.clips.sort((a, b) => files.findIndex((f) => f.name === a.file) - files.findIndex((f) => f.name === b.file));
  return out;
}

/**
 * The result as BVH text: both characters in one file (recipient_* and attacker_* joint chains
 * under a still scene root), centimetres, at the result's frame rate (core/response/export.ts).
 */
export function resultToBvh(result: ResponseResult): string {
  return writeResultBvh(result, HUMANOID);
}
