/**
 * glTF and GLB files read in Node, for `burst import`: three's GLTFLoader parses them, images and
 * textures dropped first (animation import needs the nodes, the skin and the animations; decoding
 * an image needs a DOM that Node has not). Needs three.js installed (burst/three's peer).
 */
import type { AnimationClip, Object3D } from 'three';
import { BurstError } from '../core/errors.ts';

const E = 'Burst.Three';

/** The file's JSON without images, textures, samplers and the materials' texture references. */
function withoutImages(json: Record<string, unknown>): Record<string, unknown> {
  const out: Record<string, unknown> = { ...json };
  delete out.images;
  delete out.textures;
  delete out.samplers;
  if (Array.isArray(out.materials)) {
    // A material keeps its factors; every "...Texture" reference goes.
    const strip = (v: unknown): unknown => {
      if (Array.isArray(v)) return v.map(strip);
      if (v === null || typeof v !== 'object') return v;
      return Object.fromEntries(Object.entries(v).filter(([k]) => !k.endsWith('Texture')).map(([k, x]) => [k, strip(x)]));
    };
    out.materials = out.materials.map(strip);
  }
  const used = Array.isArray(out.extensionsUsed) ? (out.extensionsUsed as string[]) : [];
  // Texture and compression extensions would ask for decoders; none matters to the animation.
  out.extensionsUsed = used.filter((x) => !/texture|draco|meshopt|basisu|webp|avif/i.test(x));
  if (Array.isArray(out.extensionsRequired)) out.extensionsRequired = (out.extensionsRequired as string[]).filter((x) => (out.extensionsUsed as string[]).includes(x));
  return out;
}

/** Splits a GLB into its JSON and binary chunks, or reads .gltf JSON text; `file` names it in errors. */
function parts(bytes: Uint8Array, file: string): { json: Record<string, unknown>; bin: Uint8Array | null } {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length >= 20 && dv.getUint32(0, true) === 0x46546c67) {
    const jsonLength = dv.getUint32(12, true);
    if (dv.getUint32(16, true) !== 0x4e4f534a || 20 + jsonLength > bytes.length) throw new BurstError(`${E}: ${file}: a GLB whose first chunk is not its JSON`);
    const json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength))) as Record<string, unknown>;
    const at = 20 + jsonLength;
    const bin = at + 8 <= bytes.length ? bytes.subarray(at + 8, at + 8 + dv.getUint32(at, true)) : null;
    return { json, bin };
  }
  try {
    return { json: JSON.parse(new TextDecoder().decode(bytes)) as Record<string, unknown>, bin: null };
  } catch (e) {
    throw new BurstError(`${E}: ${file}: neither a GLB nor glTF JSON (${(e as Error).message})`);
  }
}

function glb(json: Record<string, unknown>, bin: Uint8Array | null): ArrayBuffer {
  let text = JSON.stringify(json);
  while (text.length % 4) text += ' ';
  const j = new TextEncoder().encode(text);
  const binLength = bin ? Math.ceil(bin.length / 4) * 4 : 0;
  const out = new Uint8Array(20 + j.length + (bin ? 8 + binLength : 0));
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, out.length, true);
  dv.setUint32(12, j.length, true);
  dv.setUint32(16, 0x4e4f534a, true);
  out.set(j, 20);
  if (bin) {
    dv.setUint32(20 + j.length, binLength, true);
    dv.setUint32(24 + j.length, 0x004e4942, true);
    out.set(bin, 28 + j.length);
  }
  return out.buffer;
}

/**
 * Parses a glTF or GLB file's bytes into three.js objects (scene and animations). A .gltf whose
 * buffers are separate files is read relative to `dir` by GLTFLoader through fetch of file: URLs,
 * which Node does not do: such files must be GLB or embed their buffers (data: URIs).
 */
export async function parseGltfNode(bytes: Uint8Array, file: string): Promise<{ scene: Object3D; animations: AnimationClip[] }> {
  let loader;
  try {
    const mod = 'three/examples/jsm/loaders/GLTFLoader.js';
    const { GLTFLoader } = (await import(/* @vite-ignore */ mod)) as typeof import('three/examples/jsm/loaders/GLTFLoader.js');
    loader = new GLTFLoader();
  } catch (e) {
    throw new BurstError(`${E}: ${file}: reading glTF needs three.js (npm install three): ${(e as Error).message}`);
  }
  const { json, bin } = parts(bytes, file);
  const data = glb(withoutImages(json), bin);
  try {
    return await loader.parseAsync(data, '');
  } catch (e) {
    throw new BurstError(`${E}: ${file}: ${(e as Error).message}`);
  }
}
