/**
 * BurstRig: Burst's 16 bodies on a three.js skeleton (a SkinnedMesh's bones, a glTF or FBX rig).
 *
 * Mapping: a preset of joint names (core/motion/bvh-maps.ts: mixamo in every spelling, cmu,
 * biovision, unreal, biped, deepmimic; "auto" picks the best fit) or a map from body names to bone
 * names. Rest alignment: the rig's rest pose (T, A or anything between) is read as a BVH rest pose
 * is (bvh-retarget.ts bvhRestAlignment): Q_b, Burst body b's rest frame as the rig's rest places it,
 * from the bones' rest world positions. With B_j the rest world rotation of body b's bone j, the
 * constant offset O_b = conj(Q_b) * B_j turns a Burst body's world rotation R_b into the bone's:
 * R_b * O_b (and back: R_b = bone * conj(O_b)). O_b does not change under a common rotation of the
 * rest, so the rig's ancestors (a rotated, scaled Armature) do not matter.
 *
 * Scale: the rig's leg length (thigh to ankle, world units) over Burst's. A Burst root at height y
 * puts the rig's hip centre at scale * y; horizontally the rig follows Burst's root, its travel
 * scaled about an anchor (a response's first frame), so the feet do not slide on longer legs.
 *
 * Frames: three.js world (Y up, right-handed), which is Burst's world; metres; the ground at y = 0.
 * Driven bones: the mapped bones and their ancestors (which take their rest local rotation); other
 * bones (fingers, toes) are left as the game has them.
 */
import { Matrix4, Quaternion, Vector3, type Bone, type Object3D, type Skeleton, type SkinnedMesh } from 'three';
import { HUMANOID } from '../core/character/humanoid.ts';
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_NAMES, BODY_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_STRIDE, VEL_STRIDE, type BodyName } from '../core/character/layout.ts';
import type { CharacterDefinition } from '../core/character/types.ts';
import { chooseBvhMap, resolveBvhMap, type BvhMap } from '../core/motion/bvh-maps.ts';
import type { Bvh } from '../core/motion/bvh-parse.ts';
import { bvhRestAlignment } from '../core/motion/bvh-retarget.ts';
import { computeBodyTransforms } from '../core/motion/fk.ts';
import { quatMul, quatMulConjA, quatMulConjB, quatNormalize, quatRotate } from '../core/motion/quat.ts';
import { poseVelocity } from '../core/motion/sample.ts';
import type { ImpulseScenario } from '../core/response/types.ts';
import { BurstError } from '../core/errors.ts';

const E = 'Burst.Three';

export interface RigOptions {
  /** A preset name ("auto", the default: the preset that maps the most bones), or a map from body names to bone names. */
  map?: string | BvhMap;
  /**
   * The rest pose to align with: "current" (default: the bones as they stand when the rig is made,
   * e.g. a glTF rig right after loading), or "bind" (the skeleton's bind pose, from its
   * boneInverses; the bones are not moved).
   */
  rest?: 'current' | 'bind';
  /** Rig units per Burst metre (default: the rig's leg length over Burst's). */
  scale?: number;
  /** Burst's character (default HUMANOID). */
  character?: CharacterDefinition;
}

/** A game's hit on the rig, in the rig's world (see BurstRig.impulse). */
export interface RigHit {
  /** The body hit, by name ("chest") or index (layout.ts). */
  body: BodyName | number;
  /** The world point hit (rig world, as the game sees it) and the impulse, N s, world. */
  point: [number, number, number];
  impulse: [number, number, number];
  /** A library clip close to what the rig was playing, and the time in it (the blend's "previous motion"). */
  clip: string;
  time: number;
  delay?: number;
  friction?: number;
}

const _q = new Quaternion();
const _v = new Vector3();
const _s = new Vector3();
const _m = new Matrix4();
const _identity = new Matrix4();
const _bodies = new Float64Array(BODY_FRAME_STRIDE);
const _t = new Float64Array(4);
const _p = new Float64Array(3);

/** The skeleton's bones, whatever the game hands over. */
function bonesOf(root: Object3D | SkinnedMesh | Skeleton): { bones: Bone[]; skeleton: Skeleton | null; top: Object3D } {
  if (!(root as Object3D).isObject3D && Array.isArray((root as Skeleton).bones)) {
    const sk = root as Skeleton;
    return { bones: sk.bones, skeleton: sk, top: sk.bones[0]! };
  }
  const obj = root as Object3D;
  let mesh: SkinnedMesh | null = null;
  obj.traverse((o) => {
    if (!mesh && (o as SkinnedMesh).isSkinnedMesh) mesh = o as SkinnedMesh;
  });
  if (mesh) return { bones: (mesh as SkinnedMesh).skeleton.bones, skeleton: (mesh as SkinnedMesh).skeleton, top: obj };
  const bones: Bone[] = [];
  obj.traverse((o) => {
    if ((o as Bone).isBone) bones.push(o as Bone);
  });
  return { bones, skeleton: null, top: obj };
}

export class BurstRig {
  readonly character: CharacterDefinition;
  /** The map's name ("mixamo", "user map", ...) and how many of the 16 bodies it maps. */
  readonly mapName: string;
  readonly mappedBodies: number;
  /** Rig units per Burst metre. */
  readonly scale: number;
  /** Body index -> its bone, or null (unmapped: it turns with its parent). */
  readonly bodyBones: readonly (Bone | null)[];
  /** Driven bones in tree order (the mapped bones and their ancestors). */
  readonly driven: readonly Bone[];
  /** The bone that takes the root position (the pelvis's). */
  readonly pelvisBone: Bone;

  #parentIndex: Int32Array; // per driven bone: index in driven, or -1 (an Object3D parent or none)
  #bodyOf: Int32Array; // per driven bone: the body it is mapped to, or -1
  #restLocalQ: Float64Array;
  #restLocalP: Float64Array;
  #restLocalS: Float64Array;
  #offset = new Float64Array(4 * BODY_COUNT); // O_b
  #hipLocal = new Float64Array(3); // pelvis bone minus hip centre at rest, in the pelvis's Burst frame
  #pelvisDriven: number;
  #thighs: [Bone, Bone];
  #worldQ: Float64Array;
  #world: Matrix4[];
  #prev: Float32Array | null = null;
  #cur = new Float32Array(POSE_STRIDE);
  #vel = new Float32Array(VEL_STRIDE);

  constructor(root: Object3D | SkinnedMesh | Skeleton, options: RigOptions = {}) {
    this.character = options.character ?? HUMANOID;
    const { bones, skeleton, top } = bonesOf(root);
    if (bones.length === 0) throw new BurstError(`${E}: no bones found (pass a SkinnedMesh, its Skeleton, or an object holding one)`);
    top.updateWorldMatrix(true, true);
    for (const b of bones) b.updateWorldMatrix(true, false);
    // The rest pose's world matrices: the bones' own, or the bind pose's (the inverses of the
    // skeleton's boneInverses: world space at the time of binding, which O_b does not mind).
    let rest: Matrix4[];
    if (options.rest === 'bind') {
      if (!skeleton || skeleton.boneInverses.length !== skeleton.bones.length) throw new BurstError(`${E}: rest "bind" needs a SkinnedMesh's skeleton with its boneInverses; these bones have none`);
      const byBone = new Map(skeleton.bones.map((b, i) => [b, new Matrix4().copy(skeleton.boneInverses[i]!).invert()]));
      rest = bones.map((b) => byBone.get(b)!);
    } else {
      rest = bones.map((b) => b.matrixWorld.clone());
    }
    const restOf = new Map(bones.map((b, i) => [b, rest[i]!]));

    // Tree order: a bone after its parent.
    const set = new Set(bones);
    const depth = (b: Object3D) => {
      let d = 0;
      for (let p = b.parent; p && set.has(p as Bone); p = p.parent) d++;
      return d;
    };
    const ordered = [...bones].sort((a, b) => depth(a) - depth(b));
    const index = new Map(ordered.map((b, i) => [b, i]));
    const pos = ordered.map((b) => new Vector3().setFromMatrixPosition(restOf.get(b)!));
    const bvh: Bvh = {
      file: 'rig',
      joints: ordered.map((b, i) => {
        const p = index.get(b.parent as Bone) ?? -1;
        const o = p >= 0 ? pos[i]!.clone().sub(pos[p]!) : pos[i]!;
        return { name: b.name, parent: p, offset: [o.x, o.y, o.z], channels: new Uint8Array(0), channelStart: 0, endSite: null, line: i + 1 };
      }),
      frameCount: 0, frameTime: 1 / 30, channelCount: 0, motion: new Float32Array(0), warnings: [],
    };
    let jb: Int32Array, Q: Float64Array;
    try {
      const chosen = chooseBvhMap(bvh, options.map ?? 'auto');
      this.mapName = chosen.name;
      jb = resolveBvhMap(bvh, chosen.map, chosen.name);
      Q = bvhRestAlignment(bvh, jb, this.character);
    } catch (e) {
      throw new BurstError((e as Error).message.replace(/^Burst\.BVH: (rig: )?/, `${E}: `).replace(/\bline (\d+)\b/g, 'bone $1'));
    }
    this.mappedBodies = jb.reduce((n, j) => n + (j >= 0 ? 1 : 0), 0);
    this.bodyBones = BODY_NAMES.map((_, b) => (jb[b]! >= 0 ? ordered[jb[b]!]! : null));
    this.pelvisBone = this.bodyBones[0]!;
    this.#thighs = [this.bodyBones[10]!, this.bodyBones[13]!];

    // Driven: the mapped bones and every ancestor bone of theirs.
    const drivenSet = new Set<Bone>();
    for (const b of this.bodyBones) {
      for (let o: Object3D | null = b; o && set.has(o as Bone); o = o.parent) drivenSet.add(o as Bone);
    }
    this.driven = ordered.filter((b) => drivenSet.has(b));
    const di = new Map(this.driven.map((b, i) => [b, i]));
    const n = this.driven.length;
    this.#parentIndex = new Int32Array(n).map((_, i) => di.get(this.driven[i]!.parent as Bone) ?? -1);
    this.#bodyOf = new Int32Array(n).fill(-1);
    this.bodyBones.forEach((b, body) => {
      if (b) this.#bodyOf[di.get(b)!] = body;
    });
    this.#restLocalQ = new Float64Array(4 * n);
    this.#restLocalP = new Float64Array(3 * n);
    this.#restLocalS = new Float64Array(3 * n);
    this.driven.forEach((b, i) => {
      // Local rest transforms: relative to the parent bone's rest; a top bone keeps its own.
      const p = restOf.get(b.parent as Bone);
      const m = p ? new Matrix4().copy(p).invert().multiply(restOf.get(b)!) : new Matrix4().compose(b.position, b.quaternion, b.scale);
      const lp = new Vector3(), lq = new Quaternion(), ls = new Vector3();
      m.decompose(lp, lq, ls);
      this.#restLocalQ.set([lq.x, lq.y, lq.z, lq.w], 4 * i);
      this.#restLocalP.set([lp.x, lp.y, lp.z], 3 * i);
      this.#restLocalS.set([ls.x, ls.y, ls.z], 3 * i);
    });
    this.#pelvisDriven = di.get(this.pelvisBone)!;
    this.#worldQ = new Float64Array(4 * n);
    this.#world = this.driven.map(() => new Matrix4());

    // O_b = conj(Q_b) * B_j, from the rest world rotations.
    const B = new Float64Array(4);
    for (let b = 0; b < BODY_COUNT; b++) {
      const bone = this.bodyBones[b];
      if (!bone) continue;
      restOf.get(bone)!.decompose(_v, _q, _s);
      B[0] = _q.x; B[1] = _q.y; B[2] = _q.z; B[3] = _q.w;
      quatMulConjA(Q, 4 * b, B, 0, this.#offset, 4 * b);
      quatNormalize(this.#offset, 4 * b);
    }
    const hip = pos[jb[10]!]!.clone().add(pos[jb[13]!]!).multiplyScalar(0.5);
    const d = pos[jb[0]!]!.clone().sub(hip);
    const conjF = new Float64Array([-Q[0]!, -Q[1]!, -Q[2]!, Q[3]!]);
    quatRotate(conjF, 0, [d.x, d.y, d.z], 0, this.#hipLocal, 0);

    if (options.scale !== undefined) {
      if (!(options.scale > 0 && Number.isFinite(options.scale))) throw new BurstError(`${E}: scale: expected a positive number, got ${String(options.scale)}`);
      this.scale = options.scale;
    } else {
      const leg = (t: number, s: number, f: number) => pos[jb[t]!]!.distanceTo(pos[jb[s]!]!) + (jb[f]! >= 0 ? pos[jb[s]!]!.distanceTo(pos[jb[f]!]!) : 0);
      const rig = (leg(10, 11, 12) + leg(13, 14, 15)) / 2;
      const def = this.character.bodies;
      const own = Math.hypot(...def[11]!.jointOffset) + (jb[12]! >= 0 || jb[15]! >= 0 ? Math.hypot(...def[12]!.jointOffset) : 0);
      if (!(rig > 1e-9)) throw new BurstError(`${E}: the rig's thigh, shin and foot bones share one rest position: no leg length to scale by (pass options.scale)`);
      this.scale = rig / own;
    }
  }

  /**
   * Computes the driven bones' local rotations for a Burst pose (POSE_STRIDE floats at `o`) into
   * #worldQ / #world and returns nothing; `anchor` (x, z) is the point about which horizontal travel
   * is scaled (default: the pose's own root, i.e. no scaling of the position).
   */
  #solve(pose: ArrayLike<number>, o: number, anchor: readonly [number, number] | undefined, localQ: Float64Array, pelvisP: Float64Array): void {
    computeBodyTransforms(this.character, pose, 1, _bodies, o, 0);
    const s = this.scale;
    const ax = anchor ? anchor[0] : pose[o]!, az = anchor ? anchor[1] : pose[o + 2]!;
    // The pelvis bone's world position: the hip centre plus the rest offset, turned with the pelvis.
    quatRotate(_bodies, 3, this.#hipLocal, 0, _p, 0);
    const px = ax + s * (pose[o]! - ax) + _p[0]!, py = s * pose[o + 1]! + _p[1]!, pz = az + s * (pose[o + 2]! - az) + _p[2]!;
    const n = this.driven.length;
    for (let i = 0; i < n; i++) {
      const bone = this.driven[i]!;
      const pi = this.#parentIndex[i]!;
      let pw: Matrix4;
      if (pi >= 0) {
        pw = this.#world[pi]!;
        _t.set(this.#worldQ.subarray(4 * pi, 4 * pi + 4));
      } else if (bone.parent) {
        bone.parent.updateWorldMatrix(true, false);
        pw = bone.parent.matrixWorld;
        pw.decompose(_v, _q, _s);
        _t[0] = _q.x; _t[1] = _q.y; _t[2] = _q.z; _t[3] = _q.w;
      } else {
        pw = _identity;
        _t[0] = 0; _t[1] = 0; _t[2] = 0; _t[3] = 1;
      }
      const body = this.#bodyOf[i]!;
      if (body >= 0) {
        // world = R_b * O_b; local = conj(parent world) * world
        quatMul(_bodies, body * BODY_STRIDE + 3, this.#offset, 4 * body, this.#worldQ, 4 * i);
        quatMulConjA(_t, 0, this.#worldQ, 4 * i, localQ, 4 * i);
        quatNormalize(localQ, 4 * i);
      } else {
        localQ.set(this.#restLocalQ.subarray(4 * i, 4 * i + 4), 4 * i);
      }
      quatMul(_t, 0, localQ, 4 * i, this.#worldQ, 4 * i);
      if (i === this.#pelvisDriven) {
        _v.set(px, py, pz).applyMatrix4(_m.copy(pw).invert());
        pelvisP[0] = _v.x; pelvisP[1] = _v.y; pelvisP[2] = _v.z;
      } else {
        _v.set(this.#restLocalP[3 * i]!, this.#restLocalP[3 * i + 1]!, this.#restLocalP[3 * i + 2]!);
      }
      _q.set(localQ[4 * i]!, localQ[4 * i + 1]!, localQ[4 * i + 2]!, localQ[4 * i + 3]!);
      _s.set(this.#restLocalS[3 * i]!, this.#restLocalS[3 * i + 1]!, this.#restLocalS[3 * i + 2]!);
      this.#world[i]!.multiplyMatrices(pw, _m.compose(_v, _q, _s));
    }
  }

  #localQ = new Float64Array(0);
  #pelvisP = new Float64Array(3);

  /**
   * Puts the rig in a Burst pose (POSE_STRIDE floats at `offset`): the driven bones' quaternions
   * and the pelvis bone's position, then their world matrices. `anchor` (x, z): see the file comment.
   */
  applyPose(pose: ArrayLike<number>, offset = 0, anchor?: readonly [number, number]): void {
    if (this.#localQ.length !== 4 * this.driven.length) this.#localQ = new Float64Array(4 * this.driven.length);
    this.#solve(pose, offset, anchor, this.#localQ, this.#pelvisP);
    this.driven.forEach((b, i) => {
      b.quaternion.set(this.#localQ[4 * i]!, this.#localQ[4 * i + 1]!, this.#localQ[4 * i + 2]!, this.#localQ[4 * i + 3]!);
    });
    this.pelvisBone.position.set(this.#pelvisP[0]!, this.#pelvisP[1]!, this.#pelvisP[2]!);
    for (let i = 0; i < this.driven.length; i++) if (this.#parentIndex[i]! < 0) this.driven[i]!.updateWorldMatrix(false, true);
  }

  /** The driven bones' local quaternions (4 floats each, `driven` order) and the pelvis bone's local position, for a pose. */
  solve(pose: ArrayLike<number>, offset = 0, anchor?: readonly [number, number]): { quaternions: Float64Array; pelvisPosition: Float64Array } {
    const quaternions = new Float64Array(4 * this.driven.length), pelvisPosition = new Float64Array(3);
    this.#solve(pose, offset, anchor, quaternions, pelvisPosition);
    return { quaternions, pelvisPosition };
  }

  /**
   * Reads the rig's current pose as a Burst pose (POSE_STRIDE floats into `out` at `offset`): each
   * mapped body's world rotation from its bone, unmapped bodies turning with their parent, the root
   * at the hip centre (its height divided by the scale; horizontally where the rig stands).
   */
  readPose(out: Float32Array = new Float32Array(POSE_STRIDE), offset = 0): Float32Array {
    const R = _rotations;
    for (const b of this.#thighs) b.updateWorldMatrix(true, false);
    for (let b = 0; b < BODY_COUNT; b++) {
      const bone = this.bodyBones[b];
      if (!bone) {
        R.set(R.subarray(4 * this.character.bodies[b]!.parent, 4 * this.character.bodies[b]!.parent + 4), 4 * b);
        continue;
      }
      bone.updateWorldMatrix(true, false);
      bone.matrixWorld.decompose(_v, _q, _s);
      _t[0] = _q.x; _t[1] = _q.y; _t[2] = _q.z; _t[3] = _q.w;
      quatMulConjB(_t, 0, this.#offset, 4 * b, R, 4 * b);
      quatNormalize(R, 4 * b);
    }
    const l = _v.setFromMatrixPosition(this.#thighs[0].matrixWorld);
    const x = l.x, y = l.y, z = l.z;
    const r = _v.setFromMatrixPosition(this.#thighs[1].matrixWorld);
    out[offset] = (x + r.x) / 2;
    out[offset + 1] = (y + r.y) / 2 / this.scale;
    out[offset + 2] = (z + r.z) / 2;
    out.set(R.subarray(0, 4), offset + 3);
    for (let j = 0; j < JOINT_COUNT; j++) {
      quatMulConjA(R, 4 * this.character.bodies[j + 1]!.parent, R, 4 * (j + 1), _t, 0);
      quatNormalize(_t, 0);
      out.set(_t, offset + POSE_JOINT_ROT + 4 * j);
    }
    return out;
  }

  /**
   * Call once a frame while the game animates the rig (after its mixer updates), with the frame's
   * time step (s): reads the pose and the velocity since the previous call (zero the first time).
   * The returned arrays are the rig's own and change at the next call.
   */
  sample(dt: number): { pose: Float32Array; velocity: Float32Array } {
    const prev = this.#prev ?? new Float32Array(POSE_STRIDE);
    prev.set(this.#cur);
    const first = this.#prev === null;
    this.#prev = prev;
    this.readPose(this.#cur);
    if (first || !(dt > 0)) this.#vel.fill(0);
    else poseVelocity(prev, 0, this.#cur, 0, dt, this.#vel);
    return { pose: this.#cur, velocity: this.#vel };
  }

  /**
   * A game's hit on the rig as Burst's ImpulseScenario for Responder.respondToImpulse: the pose and
   * velocity of the last sample() (the pose now and no velocity when sample was never called), the
   * hit point brought from the rig's scale to Burst's.
   */
  impulse(hit: RigHit): ImpulseScenario {
    const body = typeof hit.body === 'number' ? hit.body : (BODY_NAMES as readonly string[]).indexOf(hit.body);
    if (body < 0) throw new BurstError(`${E}: impulse: unknown body "${String(hit.body)}" (expected one of ${BODY_NAMES.join(', ')})`);
    const pose = this.#prev ? this.#cur.slice() : this.readPose();
    const velocity = this.#prev ? this.#vel.slice() : new Float32Array(VEL_STRIDE);
    const s = this.scale;
    const point: [number, number, number] = [pose[0]! + (hit.point[0] - pose[0]!) / s, hit.point[1] / s, pose[2]! + (hit.point[2] - pose[2]!) / s];
    return {
      pose, velocity, recipientClip: hit.clip, recipientTime: hit.time, body, point, impulse: [...hit.impulse],
      ...(hit.delay !== undefined ? { delay: hit.delay } : {}), ...(hit.friction !== undefined ? { friction: hit.friction } : {}),
    };
  }
}

const _rotations = new Float64Array(4 * BODY_COUNT);
