/**
 * Joint-name maps from BVH rigs onto the Burst character's bodies: presets for common rigs, a
 * user map (JSON), and their resolution against a parsed file.
 *
 * A map names, for each Burst body (BODY_NAMES in layout.ts), the BVH joint whose global rotation
 * drives it, as one name or a list of candidates tried in order. Names match exactly first, then
 * ignoring case, a namespace prefix ("mixamorig:", "mixamorig1:", and three.js's sanitised
 * "mixamorig" as in "mixamorigHips") and spaces/underscores.
 * Unmapped bodies keep the identity rotation relative to their parent.
 */
import { BODY_NAMES, type BodyName } from '../character/layout.ts';
import type { Bvh } from './bvh-parse.ts';
import { echo } from '../echo.ts';

/** Candidates listed as `"A", "B", ...`: at most 8 names, each capped (a map may list thousands). */
const listed = (names: string[]) =>
  names.slice(0, 8).map((c) => `"${echo(c, 80)}"`).join(', ') + (names.length > 8 ? `, ... (${names.length} candidates)` : '');

export type BvhMap = Partial<Record<BodyName, string | string[]>>;

const side = (l: string, r: string, m: Record<string, string[]>): BvhMap => {
  const out: BvhMap = {};
  for (const [body, names] of Object.entries(m)) {
    if (body.startsWith('left')) out[body as BodyName] = names.map((n) => n.replaceAll('$', l));
    else if (body.startsWith('right')) out[body as BodyName] = names.map((n) => n.replaceAll('$', r));
    else out[body as BodyName] = names;
  }
  return out;
};

const LIMBS = (upperArm: string[], forearm: string[], hand: string[], thigh: string[], shin: string[], foot: string[]) => ({
  leftUpperArm: upperArm, leftForearm: forearm, leftHand: hand, leftThigh: thigh, leftShin: shin, leftFoot: foot,
  rightUpperArm: upperArm, rightForearm: forearm, rightHand: hand, rightThigh: thigh, rightShin: shin, rightFoot: foot,
});

/** Preset maps, by name. */
export const BVH_PRESETS: Record<string, BvhMap> = {
  /** Mixamo (mixamorig:Hips, Spine, Spine1, Spine2, Neck, Head, LeftArm, LeftUpLeg, ...); also MotionBuilder/HumanIK names. */
  mixamo: side('Left', 'Right', {
    pelvis: ['mixamorig:Hips', 'Hips'],
    abdomen: ['mixamorig:Spine1', 'Spine1', 'mixamorig:Spine', 'Spine'],
    chest: ['mixamorig:Spine2', 'Spine2', 'mixamorig:Spine1', 'Spine1'],
    head: ['mixamorig:Head', 'Head'],
    ...LIMBS(['mixamorig:$Arm', '$Arm'], ['mixamorig:$ForeArm', '$ForeArm'], ['mixamorig:$Hand', '$Hand'],
      ['mixamorig:$UpLeg', '$UpLeg'], ['mixamorig:$Leg', '$Leg'], ['mixamorig:$Foot', '$Foot']),
  }),
  /** The CMU database's BVH conversions: Hips, LowerBack, Spine, Spine1, Neck, Neck1, Head, LeftUpLeg, ... */
  cmu: side('Left', 'Right', {
    pelvis: ['Hips'],
    abdomen: ['Spine', 'LowerBack'],
    chest: ['Spine1', 'Spine'],
    head: ['Head', 'Neck1', 'Neck'],
    ...LIMBS(['$Arm'], ['$ForeArm'], ['$Hand'], ['$UpLeg'], ['$Leg'], ['$Foot']),
  }),
  /**
   * Biovision and MotionBuilder style (Hips, Ab or Spine, Chest, Neck, Head, LeftCollar,
   * LeftShoulder, LeftElbow, LeftWrist, LeftHip, LeftKnee, LeftAnkle, LeftToes, Right...): here
   * "Shoulder" is the upper arm and "Hip" the thigh, unlike CMU's and Mixamo's names.
   */
  biovision: side('Left', 'Right', {
    pelvis: ['Hips', 'Hip'],
    abdomen: ['Ab', 'Abdomen', 'Spine'],
    chest: ['Chest', 'Chest1', 'Spine1'],
    head: ['Head', 'Neck'],
    // No "$ForeArm" or "$UpLeg" fallbacks: with them this map would half-fit CMU and Mixamo files
    // (whose "LeftShoulder" is the collar).
    ...LIMBS(['$Shoulder', '$UpArm'], ['$Elbow', '$LowArm'], ['$Wrist', '$Hand'],
      ['$Hip', '$Thigh'], ['$Knee', '$LowLeg'], ['$Ankle', '$Foot']),
  }),
  /** DeepMimic's and AMP's humanoid (pelvis, torso, head, right_upper_arm, right_lower_arm, right_hand, right_thigh, right_shin, right_foot, left_...). */
  deepmimic: side('left', 'right', {
    pelvis: ['pelvis'],
    abdomen: ['abdomen', 'spine', 'lower_torso'],
    chest: ['torso', 'chest', 'upper_torso'],
    head: ['head', 'neck'],
    ...LIMBS(['$_upper_arm', '$_shoulder'], ['$_lower_arm', '$_elbow', '$_forearm'], ['$_hand', '$_wrist'],
      ['$_thigh', '$_hip'], ['$_shin', '$_knee'], ['$_foot', '$_ankle']),
  }),
  /** 3ds Max Biped (Bip01 Pelvis, Bip01 Spine, Bip01 L Thigh, Bip01 L Calf, Bip01 L UpperArm, ...). */
  biped: side('L', 'R', {
    pelvis: ['Bip01 Pelvis', 'Bip001 Pelvis'],
    abdomen: ['Bip01 Spine1', 'Bip001 Spine1', 'Bip01 Spine', 'Bip001 Spine'],
    chest: ['Bip01 Spine2', 'Bip001 Spine2', 'Bip01 Spine1', 'Bip001 Spine1'],
    head: ['Bip01 Head', 'Bip001 Head'],
    ...LIMBS(['Bip01 $ UpperArm', 'Bip001 $ UpperArm'], ['Bip01 $ Forearm', 'Bip001 $ Forearm'], ['Bip01 $ Hand', 'Bip001 $ Hand'],
      ['Bip01 $ Thigh', 'Bip001 $ Thigh'], ['Bip01 $ Calf', 'Bip001 $ Calf'], ['Bip01 $ Foot', 'Bip001 $ Foot']),
  }),
  /** Unreal Engine's mannequin (pelvis, spine_01..03, neck_01, head, upperarm_l, lowerarm_l, thigh_l, calf_l, ...). */
  unreal: side('l', 'r', {
    pelvis: ['pelvis'],
    abdomen: ['spine_02', 'spine_01'],
    chest: ['spine_03', 'spine_02'],
    head: ['head'],
    ...LIMBS(['upperarm_$'], ['lowerarm_$'], ['hand_$'], ['thigh_$'], ['calf_$'], ['foot_$']),
  }),
  /** Burst's own BVH export (bvh-write.ts): joints named as the bodies. */
  burst: Object.fromEntries(BODY_NAMES.map((b) => [b, [b]])) as BvhMap,
};

/** Bodies every map must resolve: without them the motion cannot be carried over. */
export const REQUIRED_BODIES: readonly BodyName[] = [
  'pelvis', 'leftThigh', 'rightThigh', 'leftShin', 'rightShin', 'leftUpperArm', 'rightUpperArm',
];

function loose(name: string): string {
  const colon = name.lastIndexOf(':');
  // three.js's PropertyBinding.sanitizeNodeName drops the colon: "mixamorigHips".
  return (colon >= 0 ? name.slice(colon + 1) : name).toLowerCase().replace(/[\s_]+/g, '').replace(/^mixamorig\d*(?=.)/, '');
}

/**
 * Resolves a map against a file: for each body, the index of its BVH joint, or -1. Throws
 * `Burst.BVH: FILE: map "NAME": ...` when the map names an unknown body, or when a required body
 * finds none of its candidates (listing them).
 */
export function resolveBvhMap(bvh: Bvh, map: BvhMap, mapName: string): Int32Array {
  return resolveDetailed(bvh, map, mapName).joints;
}

function resolveDetailed(bvh: Bvh, map: BvhMap, mapName: string): { joints: Int32Array; firstChoice: number } {
  const exact = new Map<string, number>();
  const fuzzy = new Map<string, number>();
  bvh.joints.forEach((j, i) => {
    exact.set(j.name, i);
    const k = loose(j.name);
    if (!fuzzy.has(k)) fuzzy.set(k, i);
  });
  for (const key of Object.keys(map)) {
    if (!(BODY_NAMES as readonly string[]).includes(key)) {
      throw new Error(`Burst.BVH: ${bvh.file}: map "${mapName}": unknown body "${echo(key)}" (expected one of ${BODY_NAMES.join(', ')})`);
    }
  }
  const out = new Int32Array(BODY_NAMES.length).fill(-1);
  let firstChoice = 0;
  BODY_NAMES.forEach((body, b) => {
    const v = map[body];
    const candidates = v === undefined ? [] : Array.isArray(v) ? v : [v];
    for (let k = 0; k < candidates.length; k++) {
      const i = exact.get(candidates[k]!) ?? fuzzy.get(loose(candidates[k]!));
      if (i !== undefined) {
        out[b] = i;
        if (k === 0) firstChoice++;
        break;
      }
    }
    if (out[b] === -1 && REQUIRED_BODIES.includes(body)) {
      throw new Error(
        `Burst.BVH: ${bvh.file}: map "${mapName}": body ${body} needs one of the joints ${listed(candidates) || '(none given)'}, ` +
          `none is in the file (joints: ${bvh.joints.slice(0, 12).map((j) => echo(j.name, 80)).join(', ')}${bvh.joints.length > 12 ? ', ...' : ''})`,
      );
    }
  });
  return { joints: out, firstChoice };
}

/**
 * How well a map fits a file, without throwing: one point per resolved body and half a point more
 * when it resolved through its first candidate; -1 when a required body is missing. Ties go to the
 * preset listed first.
 */
function score(bvh: Bvh, map: BvhMap): number {
  try {
    const r = resolveDetailed(bvh, map, '');
    let n = 0;
    for (const i of r.joints) if (i >= 0) n++;
    return n + 0.5 * r.firstChoice;
  } catch {
    return -1;
  }
}

/**
 * Picks a map: a preset name (a key of BVH_PRESETS), "auto" (the preset that maps the most bodies,
 * see score), or a user map object. Returns the map, its name and how many bodies it maps.
 */
export function chooseBvhMap(bvh: Bvh, map: string | BvhMap = 'auto'): { map: BvhMap; name: string; bodies: number } {
  if (typeof map !== 'string') return { map, name: 'user map', bodies: mappedBodies(bvh, map) };
  if (map !== 'auto') {
    const preset = BVH_PRESETS[map];
    if (!preset) throw new Error(`Burst.BVH: unknown map "${map}" (expected auto, ${Object.keys(BVH_PRESETS).join(', ')}, or a JSON file)`);
    return { map: preset, name: map, bodies: mappedBodies(bvh, preset) };
  }
  let best = '', bestScore = -1;
  for (const [name, preset] of Object.entries(BVH_PRESETS)) {
    const s = score(bvh, preset);
    if (s > bestScore) { best = name; bestScore = s; }
  }
  if (bestScore < 0) {
    throw new Error(
      `Burst.BVH: ${bvh.file}: no preset map (${Object.keys(BVH_PRESETS).join(', ')}) fits the joints ` +
        `${bvh.joints.slice(0, 12).map((j) => echo(j.name, 80)).join(', ')}${bvh.joints.length > 12 ? ', ...' : ''}; pass a map file`,
    );
  }
  return { map: BVH_PRESETS[best]!, name: best, bodies: mappedBodies(bvh, BVH_PRESETS[best]!) };
}

/** How many of the 16 bodies a map resolves in a file (0 when a required body is missing). */
function mappedBodies(bvh: Bvh, map: BvhMap): number {
  try {
    return resolveDetailed(bvh, map, '').joints.reduce((n, i) => n + (i >= 0 ? 1 : 0), 0);
  } catch {
    return 0;
  }
}

/**
 * Parses a user map from JSON text: an object from Burst body names to a BVH joint name or a list of
 * candidates. `file` names it in errors.
 */
export function parseBvhMap(text: string, file: string): BvhMap {
  let doc: unknown;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    throw new Error(`Burst.BVH: map ${file}: not JSON (${(e as Error).message})`);
  }
  if (typeof doc !== 'object' || doc === null || Array.isArray(doc)) throw new Error(`Burst.BVH: map ${file}: expected an object from body names to joint names`);
  const out: BvhMap = {};
  for (const [k, v] of Object.entries(doc as Record<string, unknown>)) {
    if (!(BODY_NAMES as readonly string[]).includes(k)) throw new Error(`Burst.BVH: map ${file}: unknown body "${echo(k)}" (expected one of ${BODY_NAMES.join(', ')})`);
    if (typeof v === 'string') out[k as BodyName] = v;
    else if (Array.isArray(v) && v.every((x) => typeof x === 'string')) out[k as BodyName] = v as string[];
    else throw new Error(`Burst.BVH: map ${file}: body "${echo(k)}": expected a joint name or a list of joint names`);
  }
  return out;
}
