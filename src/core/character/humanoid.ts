/**
 * HUMANOID: the Burst character, 16 bodies and 51 DOFs (paper section 5), one data definition read
 * by the physics, the search and the page.
 *
 * Segment lengths are DeepMimic's humanoid (pybullet 3.2.7, pybullet_data/humanoid/humanoid.urdf),
 * which pybullet's DeepMimic code (pybullet_envs/deep_mimic/env/humanoid_stable_pd.py) loads with
 * globalScaling = 0.25; the shipped motion library was recorded on that skeleton. The URDF's frame
 * is Y up, facing +X, right side toward +Z; ours faces +Z with the left side toward +X, so a URDF
 * vector (x, y, z) is ours (-z, y, x) (a rotation of -90 degrees about Y). Scaled URDF joint
 * origins, in metres, in our frame:
 *   chest joint   (0, 0.236151, 0) above the root; neck (0, 0.223894, 0) above the chest joint
 *   shoulders     (-/+0.183110, 0.243500, -0.024050) from the chest joint (right is -X)
 *   elbow         (0, -0.274788, 0);  wrist (0, -0.258947, 0)
 *   hips          (-/+0.084887, 0, 0) from the root;  knee (0, -0.421546, 0);  ankle (0, -0.409870, 0)
 * DeepMimic has one chest joint where we have a waist and a back. We put the waist SPINE_SPLIT below
 * and the back SPINE_SPLIT above DeepMimic's chest joint, and the importer gives each half of the
 * chest rotation: the chest body then lands within (1/4) theta^2 * SPINE_SPLIT of DeepMimic's (2 mm
 * at 40 degrees, 1.7 cm at the library's worst frame, 75 degrees in humanoid3d_roll). DeepMimic has
 * no wrist joint (a fixed 4 cm sphere); we add a hand body on a ball joint.
 * Standing height: about 1.62 m (sole to crown).
 *
 * Shapes follow the URDF's collision shapes (capsules, box feet; its spheres for the trunk and head
 * become capsules), with a box hand. Masses come from the shapes' volumes at BODY_DENSITY,
 * 1010 kg/m^3 (living human tissue and whole-body densities lie between 1.0 and 1.1 g/cm^3; the
 * segment densities of Dempster's cadaver study, as tabulated in biomechanics texts, are in that
 * range), and are then scaled uniformly so that the total is TOTAL_MASS, 62 kg: an adult of 1.62 m
 * at a body-mass index of 23.6. The slim collision shapes hold 46.4 kg at that density, so the scale
 * is 1.34. Inertias are those of the same uniform-density shapes at the scaled masses (mass.ts).
 * Resulting masses (kg): pelvis 8.20, abdomen 6.87, chest 10.75, head 6.87, upper arm 2.06,
 * forearm 1.29, hand 0.58, thigh 5.65, shin 3.89, foot 1.18 (each side); computed below, not typed
 * in. The URDF's own masses (45 kg in all, inertias a placeholder 0.1) are not used.
 */
import { BODY_NAMES, BODY_PARENT } from './layout.ts';
import { shapeInertia, shapeVolume } from './mass.ts';
import type { BodyDefinition, BodyShape, CharacterDefinition, Vec3 } from './types.ts';

/** DeepMimic's pybullet loading scale for humanoid.urdf. */
export const DEEPMIMIC_SCALE = 0.25;
/** Distance (m) of our waist below, and of our back above, DeepMimic's single chest joint. */
export const SPINE_SPLIT = 0.04;
/** Human body density used for the shapes, kg/m^3. */
export const BODY_DENSITY = 1010;
/** The character's total mass, kg. */
export const TOTAL_MASS = 62;

const S = DEEPMIMIC_SCALE;
const CHEST_JOINT_Y = 0.944604 * S;
const NECK_Y = 0.895576 * S;
const SHOULDER = { x: 0.73244 * S, y: 0.974 * S, z: -0.0962 * S };
const HIP_X = 0.339548 * S;

function capsule(center: Vec3, axis: 'x' | 'y' | 'z', radius: number, halfLength: number): BodyShape {
  return { kind: 'capsule', center, axis, radius, halfLength };
}
function box(center: Vec3, halfExtents: Vec3): BodyShape {
  return { kind: 'box', center, halfExtents };
}

/** Joint offsets (in the parent frame) and shapes, in BODY_NAMES order. */
const GEOMETRY: { jointOffset: Vec3; shape: BodyShape }[] = [
  // pelvis: the URDF root sphere (r 0.09 at y 0.07), as a lateral capsule over the hips, narrow
  // enough (0.13 m each side) to clear the hanging forearms (inner side 0.145 m out).
  { jointOffset: [0, 0, 0], shape: capsule([0, 0.07, 0], 'x', 0.1, 0.03) },
  // abdomen: from the waist to the back, the lower half of the URDF chest sphere.
  { jointOffset: [0, CHEST_JOINT_Y - SPINE_SPLIT, 0], shape: capsule([0, 0.04, 0], 'x', 0.09, 0.04) },
  // chest: the URDF chest sphere (r 0.11, 0.12 above its joint) as a lateral capsule.
  { jointOffset: [0, 2 * SPINE_SPLIT, 0], shape: capsule([0, 0.09, 0], 'x', 0.1, 0.06) },
  // head: the URDF neck sphere (r 0.1025, 0.175 above the neck joint).
  { jointOffset: [0, NECK_Y - SPINE_SPLIT, 0], shape: capsule([0, 0.16, 0.01], 'y', 0.09, 0.04) },
  // right arm (URDF capsules: upper arm r 0.045, length 0.18; forearm r 0.04, length 0.135)
  { jointOffset: [-SHOULDER.x, SHOULDER.y - SPINE_SPLIT, SHOULDER.z], shape: capsule([0, -0.14, 0], 'y', 0.045, 0.09) },
  { jointOffset: [0, -1.099152 * S, 0], shape: capsule([0, -0.13, 0], 'y', 0.038, 0.08) },
  { jointOffset: [0, -1.035788 * S, 0], shape: box([0, -0.08, 0], [0.015, 0.08, 0.045]) },
  // left arm
  { jointOffset: [SHOULDER.x, SHOULDER.y - SPINE_SPLIT, SHOULDER.z], shape: capsule([0, -0.14, 0], 'y', 0.045, 0.09) },
  { jointOffset: [0, -1.099152 * S, 0], shape: capsule([0, -0.13, 0], 'y', 0.038, 0.08) },
  { jointOffset: [0, -1.035788 * S, 0], shape: box([0, -0.08, 0], [0.015, 0.08, 0.045]) },
  // right leg (URDF capsules: thigh r 0.055, length 0.3; shin r 0.05, length 0.31; foot box
  // 0.177 x 0.055 x 0.09 centred 0.045 forward and 0.0225 below the ankle)
  { jointOffset: [-HIP_X, 0, 0], shape: capsule([0, -0.21, 0], 'y', 0.06, 0.145) },
  { jointOffset: [0, -1.686184 * S, 0], shape: capsule([0, -0.205, 0], 'y', 0.05, 0.15) },
  { jointOffset: [0, -1.63948 * S, 0], shape: box([0, -0.0225, 0.045], [0.045, 0.0275, 0.0885]) },
  // left leg
  { jointOffset: [HIP_X, 0, 0], shape: capsule([0, -0.21, 0], 'y', 0.06, 0.145) },
  { jointOffset: [0, -1.686184 * S, 0], shape: capsule([0, -0.205, 0], 'y', 0.05, 0.15) },
  { jointOffset: [0, -1.63948 * S, 0], shape: box([0, -0.0225, 0.045], [0.045, 0.0275, 0.0885]) },
];

function build(): CharacterDefinition {
  let rawTotal = 0;
  for (const g of GEOMETRY) rawTotal += shapeVolume(g.shape) * BODY_DENSITY;
  const scale = TOTAL_MASS / rawTotal;
  const bodies: BodyDefinition[] = GEOMETRY.map((g, b) => {
    const mass = shapeVolume(g.shape) * BODY_DENSITY * scale;
    const c = g.shape.center;
    return {
      name: BODY_NAMES[b]!,
      parent: BODY_PARENT[b]!,
      jointOffset: [g.jointOffset[0], g.jointOffset[1], g.jointOffset[2]],
      mass,
      com: [c[0], c[1], c[2]],
      inertia: shapeInertia(g.shape, mass),
      shape: g.shape,
    };
  });
  let totalMass = 0;
  for (const b of bodies) totalMass += b.mass;
  return { name: 'Burst humanoid (DeepMimic proportions)', bodies, totalMass };
}

/**
 * The Burst character. Body frames, offsets and shapes as in types.ts (metres, kg, kg m^2, rest pose
 * Y up, facing +Z, left toward +X). Treat as read-only: every module shares this one object.
 */
export const HUMANOID: CharacterDefinition = build();

/** Root height (m) of the rest pose standing with the soles on y = 0. */
export const HUMANOID_STANDING_ROOT_HEIGHT: number = (() => {
  const foot = HUMANOID.bodies[12]!;
  const sh = foot.shape.kind === 'box' ? foot.shape.halfExtents[1] : 0;
  const soleBelowAnkle = -(foot.shape.center[1] - sh);
  return -(HUMANOID.bodies[10]!.jointOffset[1] + HUMANOID.bodies[11]!.jointOffset[1] + HUMANOID.bodies[12]!.jointOffset[1]) + soleBelowAnkle;
})();
