/**
 * Writes Burst clips as BVH text, to export results and for round trips: one joint per body,
 * named as in BODY_NAMES, rest pose = Burst's rest pose (upright, arms down, facing +Z), offsets
 * from the character definition. The root has 6 channels (position, then rotation), every other
 * joint 3 rotation channels, all in the order ZXY; angles in degrees. Read back with the "burst" map.
 */
import { HUMANOID } from '../character/humanoid.ts';
import { BODY_COUNT, BODY_NAMES, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { eulerOrder, quatToEuler } from './bvh-euler.ts';
import type { Clip } from './clip.ts';

export interface WriteBvhOptions {
  /** Units of the file: "cm" (default) or "m". */
  units?: 'cm' | 'm';
  def?: CharacterDefinition;
  /** Digits after the point for every value (default 6). */
  digits?: number;
}

/** End Sites of the leaf bodies, metres in the body frame: crown, fingertips, toes. */
const END_SITES: Record<number, [number, number, number]> = {
  3: [0, 0.25, 0], 6: [0, -0.16, 0], 9: [0, -0.16, 0], 12: [0, -0.05, 0.13], 15: [0, -0.05, 0.13],
};

/** One character's frames for writeBvhCharacters: POSE_STRIDE floats a frame. */
export interface BvhCharacter {
  /** Prefix of this character's joint names, e.g. "recipient_" ("" for one character). */
  prefix: string;
  poses: Float32Array;
}

/** The clip as BVH text (LF line ends). */
export function writeBvh(clip: Clip, options: WriteBvhOptions = {}): string {
  return writeBvhCharacters([{ prefix: '', poses: clip.poses }], clip.frameCount, clip.fps, options);
}

/**
 * Several characters' motion as one BVH file (LF line ends). One character is written with its
 * pelvis as the ROOT; several hang their 6-channel pelvises under a still ROOT "scene" (the
 * BVH format has one root), joint names prefixed so they stay unique.
 */
export function writeBvhCharacters(chars: BvhCharacter[], frameCount: number, fps: number, options: WriteBvhOptions = {}): string {
  const def = options.def ?? HUMANOID;
  const k = (options.units ?? 'cm') === 'cm' ? 100 : 1;
  const digits = options.digits ?? 6;
  const order = eulerOrder('ZXY');
  const num = (v: number) => {
    const s = v.toFixed(digits);
    return s === `-${(0).toFixed(digits)}` ? s.slice(1) : s;
  };
  for (const c of chars) {
    if (c.poses.length < frameCount * POSE_STRIDE) {
      throw new Error(`Burst.BVH: write: character "${c.prefix}" has ${c.poses.length / POSE_STRIDE} frames, expected ${frameCount}`);
    }
  }
  const scene = chars.length > 1;
  const lines: string[] = ['HIERARCHY'];
  if (scene) lines.push('ROOT scene', '{', '\tOFFSET 0 0 0', '\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation');
  const children: number[][] = Array.from({ length: BODY_COUNT }, () => []);
  for (let b = 1; b < BODY_COUNT; b++) children[def.bodies[b]!.parent]!.push(b);
  const emit = (prefix: string, b: number, depth: number): void => {
    const pad = '\t'.repeat(depth);
    const o = def.bodies[b]!.jointOffset;
    lines.push(`${pad}${b === 0 && !scene ? 'ROOT' : 'JOINT'} ${prefix}${BODY_NAMES[b]}`, `${pad}{`);
    lines.push(`${pad}\tOFFSET ${num(o[0] * k)} ${num(o[1] * k)} ${num(o[2] * k)}`);
    lines.push(b === 0 ? `${pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation` : `${pad}\tCHANNELS 3 Zrotation Xrotation Yrotation`);
    for (const c of children[b]!) emit(prefix, c, depth + 1);
    const e = END_SITES[b];
    if (e) lines.push(`${pad}\tEnd Site`, `${pad}\t{`, `${pad}\t\tOFFSET ${num(e[0] * k)} ${num(e[1] * k)} ${num(e[2] * k)}`, `${pad}\t}`);
    lines.push(`${pad}}`);
  };
  for (const c of chars) emit(c.prefix, 0, scene ? 1 : 0);
  if (scene) lines.push('}');
  lines.push('MOTION', `Frames: ${frameCount}`, `Frame Time: ${(1 / fps).toPrecision(12)}`);
  const e = new Float64Array(3);
  const deg = 180 / Math.PI;
  const per = 3 + 3 * BODY_COUNT;
  const base = scene ? 6 : 0;
  const row: string[] = new Array(base + per * chars.length).fill(num(0));
  for (let f = 0; f < frameCount; f++) {
    const p = f * POSE_STRIDE;
    for (let ci = 0; ci < chars.length; ci++) {
      const poses = chars[ci]!.poses;
      const r = base + ci * per;
      row[r] = num(poses[p]! * k);
      row[r + 1] = num(poses[p + 1]! * k);
      row[r + 2] = num(poses[p + 2]! * k);
      for (let b = 0; b < BODY_COUNT; b++) {
        quatToEuler(poses, b === 0 ? p + POSE_ROOT_ROT : p + POSE_JOINT_ROT + 4 * (b - 1), order, e, 0);
        row[r + 3 + 3 * b] = num(e[0]! * deg);
        row[r + 4 + 3 * b] = num(e[1]! * deg);
        row[r + 5 + 3 * b] = num(e[2]! * deg);
      }
    }
    lines.push(row.join(' '));
  }
  lines.push('');
  return lines.join('\n');
}
