/**
 * Exporting a response as one BVH file holding both characters (recipient_* and attacker_*
 * chains under a still scene root; the attacker is left out of impulse results), in centimetres,
 * rotations ZXY in degrees, at the result's frame rate (../motion/bvh-write.ts).
 */
import type { CharacterDefinition } from '../character/types.ts';
import { writeBvhCharacters, type BvhCharacter } from '../motion/bvh-write.ts';
import type { ResponseResult } from './types.ts';

export function writeResultBvh(r: ResponseResult, def: CharacterDefinition): string {
  const chars: BvhCharacter[] = [{ prefix: 'recipient_', poses: r.recipient.poses }];
  if (r.attacker.poses.length === r.recipient.poses.length) chars.push({ prefix: 'attacker_', poses: r.attacker.poses });
  return writeBvhCharacters(chars, r.frameCount, r.fps, { def });
}
