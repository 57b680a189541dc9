/**
 * Node-only: converts pybullet's DeepMimic humanoid clips (pybullet_data/data/motions) into a Burst
 * library, every clip followed by its mirror. Used by scripts/import-deepmimic.sh.
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Clip, MotionLibrary } from './clip.ts';
import { mirrorClip } from './clip-ops.ts';
import { parseDeepMimic } from './deepmimic.ts';

/** The humanoid clips pybullet 3.2.7 ships (names relative to data/motions, without .txt). */
export const DEEPMIMIC_CLIPS: readonly string[] = [
  'humanoid3d_walk', 'humanoid3d_run', 'humanoid3d_jump', 'humanoid3d_kick', 'humanoid3d_spinkick',
  'humanoid3d_punch', 'humanoid3d_roll', 'humanoid3d_cartwheel', 'humanoid3d_backflip', 'humanoid3d_crawl',
  'humanoid3d_dance_a', 'humanoid3d_dance_b', 'humanoid3d_spin', 'humanoid3d_getup_facedown',
  'humanoid3d_getup_faceup',
];

/**
 * Reads the DEEPMIMIC_CLIPS plus every walker/*.txt under `motionsDir` and returns them as a
 * library: each clip, then "NAME (mirrored)". `sourcePrefix` + the relative path is each source.
 */
export function importDeepMimicDir(motionsDir: string, sourcePrefix: string): MotionLibrary {
  const names = [...DEEPMIMIC_CLIPS];
  const walker = join(motionsDir, 'walker');
  if (existsSync(walker)) {
    for (const f of readdirSync(walker).sort()) if (f.endsWith('.txt')) names.push(`walker/${f.slice(0, -4)}`);
  }
  const clips: Clip[] = [];
  for (const name of names) {
    const rel = `${name}.txt`;
    const path = join(motionsDir, rel);
    if (!existsSync(path)) throw new Error(`Burst.DeepMimic: ${path}: missing (expected every humanoid clip of pybullet 3.2.7)`);
    const clip = parseDeepMimic(readFileSync(path, 'utf8'), name, path, sourcePrefix + rel);
    clips.push(clip, mirrorClip(clip));
  }
  return { clips };
}
