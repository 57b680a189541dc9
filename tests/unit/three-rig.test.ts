/**
 * burst/three's math in Node: a rig of our own (tests/fixtures/rig) in T and A poses, with Mixamo
 * names in three spellings and renamed to the Unreal, CMU and Biovision conventions, posed by
 * Burst poses of the shipped library. After BurstRig.applyPose the rig's bones point where Burst's
 * bodies do, the hip centre stands at Burst's scaled by leg length, readPose gives the pose back,
 * and the AnimationClip plays the same frames in three's own AnimationMixer.
 */
import { AnimationMixer, BufferGeometry, Group, LoopOnce, Quaternion, Skeleton, SkinnedMesh, Vector3, type Bone } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { quatAngleBetween, quatRotate } from '../../src/core/motion/quat.ts';
import { poseVelocity } from '../../src/core/motion/sample.ts';
import type { ResponseResult } from '../../src/core/response/types.ts';
import { BurstRig, CapsuleMan, clipsFromAnimations, playResponse, responseToClip, ResponsePlayer } from '../../src/three/index.ts';
import { buildRig, rigSpec, type RigBone } from '../fixtures/rig/make-rig-fixture.ts';

const EPS_ANGLE = 1e-5; // radians
const EPS_POS = 1e-5; // metres

let library: MotionLibrary;
/** Burst poses to try: frames of a walk, a kick, a roll, and the rest pose. */
let poses: Float32Array[];

beforeAll(async () => {
  library = await loadShippedLibrary();
  poses = [];
  for (const name of ['humanoid3d_walk', 'humanoid3d_kick', 'humanoid3d_roll', 'humanoid3d_backflip']) {
    const clip = library.clips.find((c) => c.name === name);
    if (!clip) continue;
    for (const f of [0, Math.floor(clip.frameCount / 3), Math.floor((2 * clip.frameCount) / 3)]) poses.push(clip.poses.slice(f * POSE_STRIDE, (f + 1) * POSE_STRIDE));
  }
  const rest = new Float32Array(POSE_STRIDE);
  for (let q = 3; q < POSE_STRIDE; q += 4) rest[q + 3] = 1;
  rest[1] = 0.9;
  poses.push(rest);
  expect(poses.length).toBeGreaterThan(9);
});

/** The spec with every Mixamo name renamed by `table` ("$" in a value: Left/Right or l/r by `sides`). */
function renamed(table: Record<string, string>, sides: [string, string]): RigBone[] {
  const name = (n: string) => {
    const side = n.startsWith('Left') ? 0 : n.startsWith('Right') ? 1 : -1;
    const key = side < 0 ? n : n.slice(side === 0 ? 4 : 5);
    const v = table[key];
    if (v === undefined) throw new Error(`no name for ${n}`);
    return side < 0 ? v : v.replace('$', sides[side as 0 | 1]);
  };
  return rigSpec('T', '').map((b) => ({ ...b, name: name(b.name), parent: b.parent === null ? null : name(b.parent) }));
}

const UNREAL = renamed({
  Hips: 'pelvis', Spine: 'spine_01', Spine1: 'spine_02', Spine2: 'spine_03', Neck: 'neck_01', Head: 'head', HeadTop_End: 'head_end',
  Shoulder: 'clavicle_$', Arm: 'upperarm_$', ForeArm: 'lowerarm_$', Hand: 'hand_$', HandMiddle1: 'middle_01_$',
  UpLeg: 'thigh_$', Leg: 'calf_$', Foot: 'foot_$', ToeBase: 'ball_$', Toe_End: 'ball_end_$',
}, ['l', 'r']);
const BIOVISION = renamed({
  Hips: 'Hips', Spine: 'Waist', Spine1: 'Ab', Spine2: 'Chest', Neck: 'Neck', Head: 'Head', HeadTop_End: 'HeadEnd',
  Shoulder: '$Collar', Arm: '$Shoulder', ForeArm: '$Elbow', Hand: '$Wrist', HandMiddle1: '$Finger', UpLeg: '$Hip', Leg: '$Knee',
  Foot: '$Ankle', ToeBase: '$Toes', Toe_End: '$ToesEnd',
}, ['Left', 'Right']);
const CMU = renamed({
  Hips: 'Hips', Spine: 'LowerBack', Spine1: 'Spine', Spine2: 'Spine1', Neck: 'Neck', Head: 'Head', HeadTop_End: 'HeadEnd',
  Shoulder: '$Shoulder', Arm: '$Arm', ForeArm: '$ForeArm', Hand: '$Hand', HandMiddle1: '$HandEnd', UpLeg: '$UpLeg', Leg: '$Leg',
  Foot: '$Foot', ToeBase: '$ToeBase', Toe_End: '$ToeEnd',
}, ['Left', 'Right']);

/** Burst bodies whose rig bone points straight at the bone of the body named second. */
const LIMBS: [number, number][] = [[1, 2], [4, 5], [5, 6], [7, 8], [8, 9], [10, 11], [11, 12], [13, 14], [14, 15]];

const bodies = new Float64Array(BODY_FRAME_STRIDE);
const worldOf = (b: Bone) => new Vector3().setFromMatrixPosition(b.matrixWorld);

/** Largest angle (rad) between a rig limb and its Burst body, and the hip centre's error (m), for a pose. */
function misfit(rig: BurstRig, pose: Float32Array): { angle: number; hip: number; left: number } {
  rig.applyPose(pose);
  computeBodyTransforms(HUMANOID, pose, 1, bodies);
  let angle = 0;
  for (const [b, c] of LIMBS) {
    const rigDir = worldOf(rig.bodyBones[c]!).sub(worldOf(rig.bodyBones[b]!)).normalize();
    const o = (k: number) => new Vector3(bodies[k * BODY_STRIDE]!, bodies[k * BODY_STRIDE + 1]!, bodies[k * BODY_STRIDE + 2]!);
    const burstDir = o(c).sub(o(b)).normalize();
    angle = Math.max(angle, rigDir.angleTo(burstDir));
  }
  // The pelvis's left axis: left thigh minus right thigh, against Burst's pelvis +X.
  const left = worldOf(rig.bodyBones[13]!).sub(worldOf(rig.bodyBones[10]!)).normalize();
  const x = new Float64Array(3);
  quatRotate(bodies, 3, [1, 0, 0], 0, x, 0);
  const hip = worldOf(rig.bodyBones[13]!).add(worldOf(rig.bodyBones[10]!)).multiplyScalar(0.5);
  const want = new Vector3(pose[0]!, rig.scale * pose[1]!, pose[2]!);
  return { angle, hip: hip.distanceTo(want), left: left.angleTo(new Vector3(x[0], x[1], x[2])) };
}

function expectAligned(rig: BurstRig): void {
  for (const pose of poses) {
    const m = misfit(rig, pose);
    expect(m.angle).toBeLessThan(EPS_ANGLE);
    expect(m.left).toBeLessThan(EPS_ANGLE);
    expect(m.hip).toBeLessThan(EPS_POS);
  }
}

describe('BurstRig on a rig of its own', () => {
  it('maps Mixamo names in every spelling (mixamorig:Hips, three\'s mixamorigHips, Hips), T and A poses, and its bones follow Burst\'s bodies', () => {
    for (const [prefix, arms] of [['mixamorig:', 'A'], ['mixamorig', 'T'], ['', 'A'], ['mixamorig', 'A']] as const) {
      const { armature } = buildRig(rigSpec(arms, prefix));
      const rig = new BurstRig(armature);
      expect(rig.mapName).toBe('mixamo');
      expect(rig.mappedBodies).toBe(16);
      expect(rig.pelvisBone.name).toBe(`${prefix}Hips`);
      expect(rig.bodyBones[2]!.name).toBe(`${prefix}Spine2`);
      expectAligned(rig);
    }
  });

  it('maps the Unreal mannequin, Biovision and CMU conventions by their presets', () => {
    const cases = [[UNREAL, 'auto', 'unreal', 'thigh_l'], [BIOVISION, 'auto', 'biovision', 'LeftHip'], [CMU, 'cmu', 'cmu', 'LeftUpLeg']] as const;
    for (const [spec, map, name, leftThigh] of cases) {
      const rig = new BurstRig(buildRig(spec).armature, { map });
      expect(rig.mapName).toBe(name);
      expect(rig.bodyBones[13]!.name).toBe(leftThigh);
      expectAligned(rig);
    }
  });

  it('takes an explicit map, and refuses one that misses a required body, naming it', () => {
    const spec = rigSpec('A', 'mixamorig:');
    const map = { pelvis: 'mixamorig:Hips', leftThigh: 'mixamorig:LeftUpLeg', rightThigh: 'mixamorig:RightUpLeg', leftShin: 'mixamorig:LeftLeg', rightShin: 'mixamorig:RightLeg', leftUpperArm: 'mixamorig:LeftArm', rightUpperArm: 'mixamorig:RightArm' };
    const rig = new BurstRig(buildRig(spec).armature, { map });
    expect(rig.mapName).toBe('user map');
    expect(rig.mappedBodies).toBe(7);
    // The mapped limbs still follow their bodies (the unmapped ones turn with their parents).
    for (const pose of poses) {
      rig.applyPose(pose);
      computeBodyTransforms(HUMANOID, pose, 1, bodies);
      const o = (k: number) => new Vector3(bodies[k * BODY_STRIDE]!, bodies[k * BODY_STRIDE + 1]!, bodies[k * BODY_STRIDE + 2]!);
      for (const [b, c] of [[10, 11], [13, 14]] as const) {
        const rigDir = worldOf(rig.bodyBones[c]!).sub(worldOf(rig.bodyBones[b]!)).normalize();
        expect(rigDir.angleTo(o(c).sub(o(b)).normalize())).toBeLessThan(EPS_ANGLE);
      }
    }
    expect(() => new BurstRig(buildRig(spec).armature, { map: { ...map, leftShin: 'Knee' } })).toThrow(/^Burst\.Three: map "user map": body leftShin needs one of the joints "Knee"/);
    expect(() => new BurstRig(new Group())).toThrow(/^Burst\.Three: no bones found/);
  });

  it('scales by leg length: the hip centre of a 1.8 m rig stands at Burst\'s height times the legs\' ratio', () => {
    const spec = rigSpec('A', '');
    const at = (n: string) => new Vector3(...spec.find((b) => b.name === n)!.at);
    const rigLeg = at('LeftUpLeg').distanceTo(at('LeftLeg')) + at('LeftLeg').distanceTo(at('LeftFoot'));
    const burstLeg = Math.hypot(...HUMANOID.bodies[11]!.jointOffset) + Math.hypot(...HUMANOID.bodies[12]!.jointOffset);
    const rig = new BurstRig(buildRig(spec).armature);
    expect(rig.scale).toBeCloseTo(rigLeg / burstLeg, 9);
    expect(rig.scale).toBeGreaterThan(1.02);
    // Travel is scaled about the anchor: a root 1 m from it lands `scale` metres from it.
    const pose = poses[0]!.slice();
    rig.applyPose(pose, 0, [pose[0]! - 1, pose[2]!]);
    const hip = worldOf(rig.bodyBones[13]!).add(worldOf(rig.bodyBones[10]!)).multiplyScalar(0.5);
    expect(hip.x - (pose[0]! - 1)).toBeCloseTo(rig.scale, 6);
  });

  it('rest "bind" aligns with the skeleton\'s bind pose, whatever pose the bones are in', () => {
    const { armature, bones } = buildRig(rigSpec('T', 'mixamorig'));
    const mesh = new SkinnedMesh(new BufferGeometry());
    const model = new Group();
    model.add(armature, mesh);
    model.updateMatrixWorld(true);
    mesh.bind(new Skeleton(bones));
    // The game has played something since: the bones are far from the bind pose.
    const perturb = (bs: Bone[]) => bs.forEach((b, i) => b.quaternion.multiply(new Quaternion().setFromAxisAngle(new Vector3(1, 0.5, -0.3).normalize(), 0.3 + 0.05 * i)));
    perturb(bones);
    model.updateMatrixWorld(true);
    const bound = new BurstRig(mesh, { rest: 'bind' });
    expectAligned(bound);
    // Bone for bone, twist included, as a rig made in the bind pose itself; the same bones taken
    // as they stand (rest "current") turn some bone another way.
    const fresh = buildRig(rigSpec('T', 'mixamorig'));
    const atRest = new BurstRig(fresh.armature);
    const other = buildRig(rigSpec('T', 'mixamorig'));
    perturb(other.bones);
    other.armature.updateMatrixWorld(true);
    const standing = new BurstRig(other.armature);
    const worldQ = (b: Bone) => b.getWorldQuaternion(new Quaternion());
    let worstBind = 0, worstCurrent = 0;
    for (const pose of poses) {
      bound.applyPose(pose);
      atRest.applyPose(pose);
      standing.applyPose(pose);
      for (let i = 0; i < bones.length; i++) {
        if (!bound.driven.includes(bones[i]!)) continue;
        worstBind = Math.max(worstBind, worldQ(bones[i]!).angleTo(worldQ(fresh.bones[i]!)));
        worstCurrent = Math.max(worstCurrent, worldQ(other.bones[i]!).angleTo(worldQ(fresh.bones[i]!)));
      }
    }
    expect(worstBind).toBeLessThan(1e-5);
    expect(worstCurrent).toBeGreaterThan(0.1);
  });

  it('follows Burst in world coordinates when the model itself is moved and turned', () => {
    const { armature } = buildRig(rigSpec('A', 'mixamorig'));
    const model = new Group();
    model.add(armature);
    model.position.set(3, 0.2, -7);
    model.rotation.set(0, 2.1, 0);
    model.updateMatrixWorld(true);
    expectAligned(new BurstRig(model));
  });

  it('reads the pose back (readPose inverts applyPose) and the velocity between two samples', () => {
    const built = buildRig(rigSpec('A', 'mixamorig'));
    const rig = new BurstRig(built.armature);
    // The rig's own rest, read and applied, gives every bone back its rest rotation, twist included.
    const rest = built.bones.map((b) => b.quaternion.clone());
    rig.applyPose(rig.readPose());
    built.bones.forEach((b, i) => expect(b.quaternion.angleTo(rest[i]!)).toBeLessThan(1e-6));
    for (const pose of poses) {
      rig.applyPose(pose);
      const back = rig.readPose();
      for (let k = 0; k < 3; k++) expect(Math.abs(back[k]! - pose[k]!)).toBeLessThan(EPS_POS);
      for (let q = 3; q < POSE_STRIDE; q += 4) expect(quatAngleBetween(back, q, pose, q)).toBeLessThan(1e-4);
    }
    const walk = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
    const dt = 1 / walk.fps;
    rig.applyPose(walk.poses, 10 * POSE_STRIDE);
    rig.sample(dt);
    rig.applyPose(walk.poses, 11 * POSE_STRIDE);
    const { velocity } = rig.sample(dt);
    const want = new Float32Array(VEL_STRIDE);
    poseVelocity(walk.poses, 10 * POSE_STRIDE, walk.poses, 11 * POSE_STRIDE, dt, want);
    for (let k = 0; k < VEL_STRIDE; k++) expect(Math.abs(velocity[k]! - want[k]!)).toBeLessThan(2e-3);
    expect(Math.hypot(velocity[0]!, velocity[2]!)).toBeGreaterThan(0.3); // a walk moves
    // impulse(): the last sample, the point brought to Burst's scale.
    const hit = rig.impulse({ body: 'chest', point: [walk.poses[11 * POSE_STRIDE]!, 1.3, walk.poses[11 * POSE_STRIDE + 2]!], impulse: [0, 0, -50], clip: 'humanoid3d_walk', time: 11 * dt });
    expect(hit.body).toBe(2);
    expect(hit.point[1]).toBeCloseTo(1.3 / rig.scale, 6);
    expect([...hit.velocity]).toEqual([...velocity]);
    expect(() => rig.impulse({ ...hit, body: 'torso' as never, clip: '', time: 0 })).toThrow(/^Burst\.Three: impulse: unknown body "torso"/);
  });

  it('plays a result as an AnimationClip in three\'s mixer, frame for frame as applyPose', () => {
    const kick = library.clips.find((c) => c.name === 'humanoid3d_kick')!;
    const n = 40;
    const result = { fps: kick.fps, frameCount: n, recipient: { poses: kick.poses.slice(0, n * POSE_STRIDE), segment: new Uint8Array(n) } } as unknown as ResponseResult;
    const a = buildRig(rigSpec('A', 'mixamorig'));
    const b = buildRig(rigSpec('A', 'mixamorig'));
    const rigA = new BurstRig(a.armature), rigB = new BurstRig(b.armature);
    const clip = responseToClip(rigA, result);
    expect(clip.duration).toBeCloseTo((n - 1) / kick.fps, 9);
    const mixer = new AnimationMixer(a.armature);
    const action = playResponse(mixer, rigA, result);
    expect(action.loop).toBe(LoopOnce);
    const player = new ResponsePlayer(rigB, result);
    // ... and as the game's clock runs on past its end, the rig holds the last frame (not its rest pose).
    for (const t of [0, 7 / kick.fps, 20 / kick.fps, 39 / kick.fps, clip.duration + 0.5]) {
      if (t > clip.duration) mixer.update(t - mixer.time);
      else mixer.setTime(t);
      a.armature.updateMatrixWorld(true);
      player.update(t - player.time);
      for (let i = 0; i < a.bones.length; i++) {
        expect(worldOf(a.bones[i]!).distanceTo(worldOf(b.bones[i]!)), `t ${t} bone ${i}`).toBeLessThan(1e-5);
      }
    }
    expect(player.update(1)).toBe(false);
  });

  it('the capsule man puts each body\'s shape where Burst\'s forward kinematics does', () => {
    const man = new CapsuleMan();
    expect(man.bodies.length).toBe(16);
    for (const pose of poses.slice(0, 4)) {
      man.applyPose(pose);
      computeBodyTransforms(HUMANOID, pose, 1, bodies);
      HUMANOID.bodies.forEach((def, b) => {
        const c = new Float64Array(3);
        quatRotate(bodies, b * BODY_STRIDE + 3, def.shape.center, 0, c, 0);
        const want = new Vector3(bodies[b * BODY_STRIDE]! + c[0]!, bodies[b * BODY_STRIDE + 1]! + c[1]!, bodies[b * BODY_STRIDE + 2]! + c[2]!);
        expect(new Vector3().setFromMatrixPosition(man.bodies[b]!.children[0]!.matrixWorld).distanceTo(want)).toBeLessThan(1e-6);
      });
    }
    man.dispose();
  });

  it('imports a three.js animation as a Burst clip: the walk, played on the rig and read back, is the walk', () => {
    const walk = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
    const result = { fps: walk.fps, frameCount: walk.frameCount, recipient: { poses: walk.poses, segment: new Uint8Array(walk.frameCount) } } as unknown as ResponseResult;
    const { armature, bones } = buildRig(rigSpec('A', 'mixamorig'));
    const model = new Group();
    const mesh = new SkinnedMesh(new BufferGeometry());
    model.add(armature, mesh);
    model.updateMatrixWorld(true);
    mesh.bind(new Skeleton(bones));
    const anim = responseToClip(new BurstRig(model), result, { name: 'walk on the rig' });
    const [clip, ...rest] = clipsFromAnimations(model, [anim], { fps: walk.fps, prefix: 'hero/' });
    expect(rest).toEqual([]);
    expect(clip!.name).toBe('hero/walk on the rig');
    expect(clip!.frameCount).toBe(walk.frameCount);
    const S = POSE_STRIDE;
    for (let k = 0; k < walk.frameCount; k++) {
      const a = clip!.poses, b = walk.poses, o = k * S;
      // The travel from the first frame and the height are the walk's (the rig's scale undone).
      expect(Math.abs(a[o]! - a[0]! - (b[o]! - b[0]!))).toBeLessThan(1e-4);
      expect(Math.abs(a[o + 1]! - b[o + 1]!)).toBeLessThan(1e-4);
      expect(Math.abs(a[o + 2]! - a[2]! - (b[o + 2]! - b[2]!))).toBeLessThan(1e-4);
      for (let q = 3; q < S; q += 4) expect(quatAngleBetween(a, o + q, b, o + q)).toBeLessThan(1e-3);
    }
    expect(() => clipsFromAnimations(model, [anim], { fps: 0 })).toThrow(/^Burst\.Three: fps: expected a positive number/);
  });
});
