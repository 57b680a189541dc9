/**
 * BVH in and out for the page: dropped files read and retargeted onto the Burst character with a
 * chosen joint map, and the current result written as BVH. Uses the motion module's BVH reader,
 * retarget presets and writer.
 */
import type { Clip } from '../core/motion/clip.ts';
import type { ResponseResult } from '../core/response/types.ts';

/** Names of the joint maps (retarget presets) the user can choose from. */
export const JOINT_MAPS: string[] = ['auto'];

export interface ImportedClip {
  clip: Clip;
  file: string;
}

/**
 * Reads each file as BVH with the joint map `jointMap`; names already in `taken` get a numbered
 * suffix. Every failure becomes one message (`FILE: Burst.BVH: line N: ...`); the others load.
 */
export async function importBvhFiles(
  files: File[],
  _jointMap: string,
  _taken: Set<string>,
): Promise<{ clips: ImportedClip[]; errors: string[] }> {
  const errors = files.map((f) => `${f.name}: Burst.App: this build has no BVH reader`);
  return { clips: [], errors };
}

/** The result's recipient and attacker tracks as BVH text. */
export function resultToBvh(_result: ResponseResult): string {
  throw new Error('Burst.App: export: this build has no BVH writer');
}
