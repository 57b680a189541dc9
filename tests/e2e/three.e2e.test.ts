/**
 * burst/three in Chromium on a real glTF rig: our own skinned fixture (tests/fixtures/rig, Mixamo
 * names, which three's GLTFLoader sanitises to mixamorigHips), loaded by GLTFLoader, driven by the
 * README's "On a glTF rig" example as written (its imports resolved to the sources), with the
 * physics and the search in their Web Workers. The page then steps three's AnimationMixer through
 * the response's clip and reads the rig back: every limb bone points along its Burst body, the hip
 * centre stands where Burst's root does (scaled by leg length), and the skinned mesh stays on the
 * ground and draws; and the file's own animation, imported by clipsFromAnimations, is the shipped
 * walk it was keyed from.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, expect, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { buildLibPage, repo, type LibPage } from './lib-page.ts';

/** The README's glTF example: the ```ts block under "### On a glTF rig". */
export function readmeRigExample(): string {
  const text = readFileSync(join(repo, 'README.md'), 'utf8');
  const at = text.indexOf('### On a glTF rig');
  const block = at < 0 ? null : /```ts\n([\s\S]*?)```/.exec(text.slice(at));
  if (!block) throw new Error('three e2e: README.md has no ```ts block under "### On a glTF rig"');
  return block[1]!;
}

/** What the game has before the example runs: the loaded glTF, its mixer, and where the hit lands. */
const BEFORE = `import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { AnimationMixer as __Mixer } from 'three';
const gltf = await new GLTFLoader().parseAsync(await (await fetch('./mixamo-apose.glb')).arrayBuffer(), './');
const mixer = new __Mixer(gltf.scene);
const point = [0, 1.3, 0.1];
`;

/** The checks, in the page, after the example: the mixer stepped through the clip, the rig read back. */
const AFTER = `
import * as __B from 'burst';
import * as __T from 'three';
import { clipsFromAnimations as __import } from 'burst/three';
import { fetchShippedLibrary as __library } from 'burst/shipped-library';
{
  const fps = result.fps, n = result.frameCount, S = __B.POSE_STRIDE;
  const limbs = [[1, 2], [4, 5], [5, 6], [7, 8], [8, 9], [10, 11], [11, 12], [13, 14], [14, 15]];
  const bodies = new Float32Array(__B.BODY_FRAME_STRIDE);
  const at = (b) => new __T.Vector3().setFromMatrixPosition(b.matrixWorld);
  const ax = result.recipient.poses[0], az = result.recipient.poses[2];
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) mesh = o; });
  const v = new __T.Vector3();
  let worstAngle = 0, worstHip = 0, lowest = Infinity, first = NaN;
  for (let k = 0; k < n; k += 3) {
    mixer.setTime(k / fps);
    gltf.scene.updateMatrixWorld(true);
    __B.computeBodyTransforms(__B.HUMANOID, result.recipient.poses, 1, bodies, k * S);
    const o = (b) => new __T.Vector3(bodies[b * 7], bodies[b * 7 + 1], bodies[b * 7 + 2]);
    for (const [b, c] of limbs) {
      const d = at(rig.bodyBones[c]).sub(at(rig.bodyBones[b])).normalize();
      worstAngle = Math.max(worstAngle, d.angleTo(o(c).sub(o(b)).normalize()));
    }
    const hip = at(rig.bodyBones[10]).add(at(rig.bodyBones[13])).multiplyScalar(0.5);
    const p = result.recipient.poses;
    const want = new __T.Vector3(ax + rig.scale * (p[k * S] - ax), rig.scale * p[k * S + 1], az + rig.scale * (p[k * S + 2] - az));
    worstHip = Math.max(worstHip, hip.distanceTo(want));
    let lo = Infinity;
    for (let i = 0; i < mesh.geometry.attributes.position.count; i++) lo = Math.min(lo, mesh.getVertexPosition(i, v).applyMatrix4(mesh.matrixWorld).y);
    lowest = Math.min(lowest, lo);
    if (k === 0) first = lo;
  }
  // One picture of the last frame, to see that the skinned mesh draws.
  const canvas = document.createElement('canvas');
  canvas.width = 160; canvas.height = 160;
  document.body.append(canvas);
  const renderer = new __T.WebGLRenderer({ canvas, preserveDrawingBuffer: true });
  renderer.setClearColor(0x000000);
  const scene = new __T.Scene();
  scene.add(gltf.scene, new __T.HemisphereLight(0xffffff, 0x444444, 3));
  const camera = new __T.PerspectiveCamera(45, 1, 0.1, 50);
  const hip = at(rig.bodyBones[0]);
  camera.position.set(hip.x + 4, 1.2, hip.z + 4);
  camera.lookAt(hip.x, 0.9, hip.z);
  renderer.render(scene, camera);
  const gl = renderer.getContext();
  const px = new Uint8Array(160 * 160 * 4);
  gl.readPixels(0, 0, 160, 160, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let lit = 0;
  for (let i = 0; i < px.length; i += 4) if (px[i] + px[i + 1] + px[i + 2] > 30) lit++;
  // The file's own animation ("Walk", the shipped walk as keyed on this skeleton) imported as a Burst clip.
  const imported = __import(gltf.scene, gltf.animations, { fps: 30, prefix: 'rig/' });
  const walk = (await __library()).clips.find((c) => c.name === 'humanoid3d_walk');
  const imp = imported[0];
  let importAngle = 0, importRoot = 0;
  for (let k = 0; k < Math.min(imp.frameCount, walk.frameCount); k++) {
    const a = imp.poses, b = walk.poses, o = k * S;
    for (const c of [0, 1, 2]) importRoot = Math.max(importRoot, Math.abs(a[o + c] - (c === 1 ? 0 : a[c]) - (b[o + c] - (c === 1 ? 0 : b[c]))));
    for (let q = 3; q < S; q += 4) {
      const d = Math.abs(a[o + q] * b[o + q] + a[o + q + 1] * b[o + q + 1] + a[o + q + 2] * b[o + q + 2] + a[o + q + 3] * b[o + q + 3]);
      importAngle = Math.max(importAngle, 2 * Math.acos(Math.min(1, d)));
    }
  }
  window.__three = {
    imported: imported.map((c) => [c.name, c.frameCount, c.fps]), walkFrames: walk.frameCount, importAngle, importRoot,
    ok: true, mapName: rig.mapName, mapped: rig.mappedBodies, pelvisBone: rig.pelvisBone.name, scale: rig.scale,
    contact: result.contact, frameCount: n, finite: result.recipient.poses.every(Number.isFinite),
    clip: result.match && result.match.clip, tracks: mixer._actions.length,
    worstAngle, worstHip, lowest, first, lit: lit / (160 * 160),
  };
}
`;

let built: LibPage | undefined;
let session: BrowserSession | undefined;

beforeAll(async () => {
  const main = `${BEFORE}\n${readmeRigExample()}\n${AFTER}\n`;
  built = await buildLibPage(main, '__three', [join(repo, 'tests/fixtures/rig/mixamo-apose.glb')]);
  session = await openBrowser();
}, 170_000);

afterAll(async () => {
  await session?.close();
  await built?.close();
});

test('the README\'s glTF example plays a response on a Mixamo-named glTF rig, bones along Burst\'s bodies; the file\'s animation imports as a clip', async () => {
  const { page, errors } = session!;
  await page.goto(built!.url, { waitUntil: 'load' });
  await page.waitForFunction(() => (window as unknown as { __three?: unknown }).__three !== undefined, undefined, { timeout: 120_000 });
  const got = await page.evaluate(() => (window as unknown as { __three: Record<string, unknown> }).__three);
  expect(got.error).toBeUndefined();
  expect(got.ok).toBe(true);
  // GLTFLoader named the bones as three sanitises them; the mixamo preset found all 16 bodies.
  expect(got.pelvisBone).toBe('mixamorigHips');
  expect(got.mapName).toBe('mixamo');
  expect(got.mapped).toBe(16);
  expect(got.scale as number).toBeGreaterThan(1.02); // a taller rig than Burst's
  expect(got.contact).toBe(true);
  expect(got.finite).toBe(true);
  expect(typeof got.clip).toBe('string');
  expect(got.frameCount as number).toBeGreaterThan(30);
  // The mixer, through the AnimationClip's float32 keys, puts every limb along its Burst body.
  expect(got.worstAngle as number).toBeLessThan(1e-3);
  expect(got.worstHip as number).toBeLessThan(1e-3);
  // The skin stands on the ground at the hit and never sinks below it by more than the rig's own
  // foot height (it may leave it: the found clip can be a backflip); and it draws.
  expect(Math.abs(got.first as number)).toBeLessThan(0.12);
  expect(got.lowest as number).toBeGreaterThan(-0.12);
  expect(got.lit as number).toBeGreaterThan(0.01);
  // The glTF's own animation, imported through GLTFLoader and the same rig, is the walk it was keyed from.
  expect(got.imported).toEqual([['rig/Walk', got.walkFrames, 30]]);
  expect(got.importAngle as number).toBeLessThan(2e-3);
  expect(got.importRoot as number).toBeLessThan(1e-4);
  expect(errors).toEqual([]);
});
