/**
 * Exporting a response: one BVH file that holds both characters, each a 6-channel chain of the
 * Burst skeleton under a still scene root, in centimetres, rotations ZXY in degrees (as the CMU
 * conversions write them), at the result's frame rate. The attacker is left out of impulse results.
 */
import { BODY_COUNT, BODY_NAMES, BODY_PARENT, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { eulerOrder, quatToEuler } from '../motion/bvh-euler.ts';
import type { ResponseResult } from './types.ts';

const ORDER = eulerOrder('ZXY');
const CM = 100;
const DEG = 180 / Math.PI;

function hierarchy(def: CharacterDefinition, prefix: string, indent: string): string[] {
  const lines: string[] = [];
  const emit = (b: number, pad: string) => {
    const o = def.bodies[b]!.jointOffset;
    lines.push(`${pad}JOINT ${prefix}${BODY_NAMES[b]}`, `${pad}{`);
    lines.push(`${pad}\tOFFSET ${(o[0] * CM).toFixed(4)} ${(o[1] * CM).toFixed(4)} ${(o[2] * CM).toFixed(4)}`);
    lines.push(b === 0 ? `${pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation` : `${pad}\tCHANNELS 3 Zrotation Xrotation Yrotation`);
    const children = BODY_PARENT.map((p, i) => (p === b ? i : -1)).filter((i) => i >= 0);
    if (children.length === 0) {
      lines.push(`${pad}\tEnd Site`, `${pad}\t{`, `${pad}\t\tOFFSET 0 0 0`, `${pad}\t}`);
    }
    for (const c of children) emit(c, pad + '\t');
    lines.push(`${pad}}`);
  };
  emit(0, indent);
  return lines;
}

const _e = new Float64Array(3);

function frameValues(poses: Float32Array, f: number, out: string[]): void {
  const o = f * POSE_STRIDE;
  out.push((poses[o]! * CM).toFixed(4), (poses[o + 1]! * CM).toFixed(4), (poses[o + 2]! * CM).toFixed(4));
  for (let j = -1; j < JOINT_COUNT; j++) {
    quatToEuler(poses, o + (j < 0 ? POSE_ROOT_ROT : POSE_JOINT_ROT + 4 * j), ORDER, _e, 0);
    out.push((_e[0]! * DEG).toFixed(4), (_e[1]! * DEG).toFixed(4), (_e[2]! * DEG).toFixed(4));
  }
}

/** The BVH text of a result: recipient_* and (when there is one) attacker_* chains, every frame. */
export function writeResultBvh(r: ResponseResult, def: CharacterDefinition): string {
  if (def.bodies.length !== BODY_COUNT) throw new Error(`Burst.Export: expected a ${BODY_COUNT}-body character`);
  const withAttacker = r.attacker.poses.length === r.recipient.poses.length;
  const lines = ['HIERARCHY', 'ROOT scene', '{', '\tOFFSET 0 0 0', '\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation'];
  lines.push(...hierarchy(def, 'recipient_', '\t'));
  if (withAttacker) lines.push(...hierarchy(def, 'attacker_', '\t'));
  lines.push('}', 'MOTION', `Frames: ${r.frameCount}`, `Frame Time: ${(1 / r.fps).toFixed(6)}`);
  const vals: string[] = [];
  for (let f = 0; f < r.frameCount; f++) {
    vals.length = 0;
    vals.push('0', '0', '0', '0', '0', '0');
    frameValues(r.recipient.poses, f, vals);
    if (withAttacker) frameValues(r.attacker.poses, f, vals);
    lines.push(vals.join(' '));
  }
  return lines.join('\n') + '\n';
}
