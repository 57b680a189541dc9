/**
 * `burst import FILE... --out DIR`: converts BVH files (and DeepMimic .txt motion files, and the
 * animations of glTF/GLB files) into one Burst motion library file in DIR. All files are read and converted first; if any fails, nothing
 * is written and DIR's existing libraries are left as they were.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { mirrorClip, resampleClip } from '../../core/motion/clip-ops.ts';
import type { Clip } from '../../core/motion/clip.ts';
import { BODY_COUNT } from '../../core/character/layout.ts';
import { BVH_PRESETS, chooseBvhMap, parseBvhMap, type BvhMap } from '../../core/motion/bvh-maps.ts';
import { parseBvh } from '../../core/motion/bvh-parse.ts';
import { BVH_UNITS, retargetBvh, type BvhUnits } from '../../core/motion/bvh-retarget.ts';
import { MAX_FPS, MIN_FPS } from '../../core/motion/limits.ts';
import { parseDeepMimic } from '../../core/motion/deepmimic.ts';
import { LIBRARY_EXTENSION } from '../../core/motion/library-file.ts';
import { listLibraryFiles, makeDirectory, readLibraryFile, writeLibraryFile } from '../../core/motion/node-library.ts';
import { withDirLock } from '../dir-lock.ts';
import { CliError, numberFlag, parseArgs, shownArg, type Command } from '../command.ts';

const usage = `usage: burst import FILE.bvh... --out DIR [--map NAME|FILE.json] [--units auto|cm|m|mm|in]
                    [--up y|z] [--ground contact|as-is] [--fps N] [--name NAME] [--no-mirror] [--force]

Converts motion-capture files into a Burst motion library file, DIR/NAME${LIBRARY_EXTENSION}.
  FILE          .bvh files (any skeleton with a known or given joint map), DeepMimic .txt files, or
                .glb/.gltf files: each animation becomes a clip FILE/ANIMATION, read through the
                skin's bones with the same maps (needs three.js installed; --units, --up do not apply)
  --out DIR     the library directory (created if missing); other library files there are kept
  --map         joint-name map: auto (default: the preset that maps the most bodies, named on
                stderr), ${Object.keys(BVH_PRESETS).join(', ')},
                or a JSON file mapping Burst body names (pelvis, abdomen, chest, head, leftUpperArm,
                leftForearm, leftHand, leftThigh, leftShin, leftFoot, right...) to BVH joint names
  --units       BVH file units; auto (default) guesses from the skeleton's height
  --up          the BVH file's up axis (default y)
  --ground      contact (default): mend the ground contact the retarget breaks on a skeleton of
                other proportions: no body below the floor (the root raised, an arm turned out of
                it at the shoulder), a body lying down on it, a hover of a few cm lowered; what
                changed is said on stderr. as-is: the retarget's frames untouched
  --fps N       resample every clip to N frames per second, ${MIN_FPS} to ${MAX_FPS} (default: keep each file's rate)
  --name NAME   library file name (default: the first file's name, or "imported" for several)
  --no-mirror   do not add a left-right mirrored copy of each clip (added by default)
  --force       replace DIR/NAME${LIBRARY_EXTENSION} if it exists

A library directory holds one or more ${LIBRARY_EXTENSION} files; \`burst library DIR\` lists them all.
Clip names are the file names without extension; they must be unique across the directory. A
library file in DIR that cannot be read is skipped (and named) in that check.`;

/**
 * Refuses an --out target that cannot be a library directory before anything is computed: the
 * empty path (it would write into the current directory), an existing file, or a path under an
 * ancestor that is not a writable directory. Missing directories are created later, one level at
 * a time (node-library.ts makeDirectory; Node 20's recursive mkdir never returns for /proc/x).
 */
function checkOutDir(dir: string): void {
  if (dir === '') throw new CliError('--out: expected a directory, got an empty path');
  let d = resolve(dir);
  for (;;) {
    let st;
    try {
      st = statSync(d);
    } catch (e) {
      if ((e as NodeJS.ErrnoException).code !== 'ENOENT') throw new CliError(`--out: ${shownArg(d)}: ${(e as NodeJS.ErrnoException).code ?? (e as Error).message}`);
      const up = dirname(d);
      if (up === d) break;
      d = up;
      continue;
    }
    if (!st.isDirectory()) throw new CliError(`--out: ${shownArg(d)} is not a directory`);
    break;
  }
}

function readMap(value: string | boolean | undefined): string | BvhMap {
  if (value === undefined) return 'auto';
  if (typeof value !== 'string') throw new CliError('--map needs a value');
  if (value === 'auto' || value in BVH_PRESETS) return value;
  if (!value.endsWith('.json') && !existsSync(value)) {
    throw new CliError(`--map: "${value}" is neither a preset (auto, ${Object.keys(BVH_PRESETS).join(', ')}) nor a JSON file`);
  }
  let text: string;
  try {
    text = readFileSync(value, 'utf8');
  } catch (e) {
    throw new CliError(`--map: cannot read ${value} (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  return parseBvhMap(text, value);
}

function readUnits(value: string | boolean | undefined): 'auto' | BvhUnits {
  if (value === undefined || value === 'auto') return 'auto';
  if (typeof value === 'string' && value in BVH_UNITS) return value as BvhUnits;
  throw new CliError(`--units: expected auto, ${Object.keys(BVH_UNITS).join(', ')}, got "${String(value)}"`);
}

/**
 * Parses and retargets one BVH file, printing on stderr the joint map it took (with --map auto,
 * the preset that maps the most bodies) and the parser's and retargeter's warnings.
 */
function bvhClip(text: string, file: string, options: NonNullable<Parameters<typeof retargetBvh>[1]>): Clip {
  const bvh = parseBvh(text, file);
  const chosen = chooseBvhMap(bvh, options.map);
  const how = options.map === 'auto' ? 'auto: ' : '';
  console.error(`burst import: ${file}: joint map ${how}${typeof options.map === 'object' ? 'from --map' : `"${chosen.name}"`}, ${chosen.bodies} of ${BODY_COUNT} bodies`);
  const cm = (m: number) => (m * 100).toFixed(0);
  const clip = retargetBvh(bvh, {
    ...options,
    map: typeof options.map === 'object' ? options.map : chosen.name,
    onGroundContact: (g) => {
      const said = [
        g.raised ? `raised ${g.raised} frames out of the floor (up to ${cm(g.maxRaise)} cm)` : '',
        g.lowered ? `lowered ${g.lowered} onto it (up to ${cm(g.maxLower)} cm)` : '',
        g.arms ? `turned an arm out of it at the shoulder ${g.arms} times (up to ${((g.maxArmTurn * 180) / Math.PI).toFixed(1)} deg)` : '',
      ].filter((x) => x !== '');
      if (said.length > 0) console.error(`burst import: ${file}: ground contact: ${said.join(', ')}`);
    },
  });
  for (const w of bvh.warnings) console.error(`burst import: warning: ${w}`);
  return clip;
}

/**
 * The animations of a glTF/GLB file as clips named FILE/ANIMATION, sampled at `fps`, through
 * burst/three (three.js loaded only here, so that BVH import never needs it).
 */
async function gltfClips(file: string, map: string | BvhMap, fps: number): Promise<Clip[]> {
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(file);
  } catch (e) {
    throw new Error(`${file}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  const { parseGltfNode } = await import('../../three/gltf-node.ts');
  const gltf = await parseGltfNode(bytes, file);
  let clipsFromAnimations: typeof import('../../three/import.ts').clipsFromAnimations;
  try {
    ({ clipsFromAnimations } = await import('../../three/import.ts'));
  } catch (e) {
    throw new Error(`${file}: reading glTF needs three.js (npm install three): ${(e as Error).message}`);
  }
  if (gltf.animations.length === 0) throw new Error(`${file}: no animations`);
  const base = basename(file).replace(/\.[^.]*$/, '');
  const clips = clipsFromAnimations(gltf.scene, gltf.animations, { map, fps, prefix: `${base}/`, source: `glTF ${basename(file)}` });
  console.error(`burst import: ${file}: ${clips.length} animation${clips.length === 1 ? '' : 's'} (${gltf.animations.map((a) => a.name).join(', ')})`);
  return clips;
}

const command: Command = {
  name: 'import',
  summary: 'convert BVH files (or glTF animations) into a Burst motion library',
  usage,
  async run(args) {
    const { flags, positional } = parseArgs(args, {
      out: 'string', map: 'string', units: 'string', up: 'string', ground: 'string', fps: 'string', name: 'string', 'no-mirror': 'boolean', force: 'boolean',
    });
    if (positional.length === 0) throw new CliError('no input files');
    if (typeof flags.out !== 'string') throw new CliError('--out DIR is required');
    const map = readMap(flags.map);
    const units = readUnits(flags.units);
    const up = flags.up ?? 'y';
    if (up !== 'y' && up !== 'z') throw new CliError(`--up: expected y or z, got "${String(up)}"`);
    const ground = flags.ground ?? 'contact';
    if (ground !== 'contact' && ground !== 'as-is') throw new CliError(`--ground: expected contact or as-is, got ${shownArg(String(ground))}`);
    const fps = numberFlag(flags, 'fps', 0);
    if (flags.fps !== undefined && !(fps >= MIN_FPS && fps <= MAX_FPS)) {
      throw new CliError(`--fps: expected ${MIN_FPS} to ${MAX_FPS} frames per second, got ${shownArg(String(flags.fps))}`);
    }
    const outDir = flags.out;
    checkOutDir(outDir);
    const name = typeof flags.name === 'string' ? flags.name : positional.length === 1 ? basename(positional[0]!).replace(/\.[^.]*$/, '') : 'imported';
    if (!/^[\w.-]+$/.test(name) || name.length > 200) throw new CliError(`--name: "${shownArg(name)}" must be at most 200 letters, digits, "_", "-" or "."`);
    const outFile = join(outDir, name + LIBRARY_EXTENSION);

    const clips: Clip[] = [];
    for (const file of positional) {
      if (/\.(glb|gltf)$/i.test(file)) {
        for (let clip of await gltfClips(file, map, fps > 0 ? fps : 30)) {
          if (fps > 0 && clip.fps !== fps) clip = resampleClip(clip, fps);
          clips.push(clip);
          if (flags['no-mirror'] !== true) clips.push(mirrorClip(clip));
        }
        continue;
      }
      let text: string;
      try {
        text = readFileSync(file, 'utf8');
      } catch (e) {
        throw new Error(`${file}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
      }
      const clipName = basename(file).replace(/\.[^.]*$/, '');
      let clip = /\.(txt|json)$/i.test(file)
        ? parseDeepMimic(text, clipName, file, `DeepMimic ${basename(file)}`)
        : bvhClip(text, file, { map, units, up, ground, name: clipName, source: `BVH ${basename(file)}` });
      if (fps > 0) clip = resampleClip(clip, fps);
      clips.push(clip);
      if (flags['no-mirror'] !== true) clips.push(mirrorClip(clip));
    }
    // The name check and the write hold the directory's lock: two imports cannot both pass it.
    makeDirectory(outDir);
    withDirLock(outDir, () => {
      // Names must stay unique across the directory (other than the file being replaced).
      const taken = new Map<string, string>();
      for (const f of listLibraryFiles(outDir)) {
        if (f === outFile) {
          if (flags.force !== true) throw new Error(`${outFile} exists (pass --force to replace it, or --name for another file)`);
          continue;
        }
        let lib;
        try {
          lib = readLibraryFile(f);
        } catch (e) {
          console.error(`burst import: skipped ${f} in the name check: ${(e as Error).message}`);
          continue;
        }
        for (const c of lib.clips) taken.set(c.name, f);
      }
      const seen = new Set<string>();
      for (const c of clips) {
        if (seen.has(c.name)) throw new Error(`two inputs give the clip name "${c.name}"`);
        seen.add(c.name);
        const other = taken.get(c.name);
        if (other) throw new Error(`clip "${c.name}" is already in ${other} (rename the input file or import into another DIR)`);
      }
      writeLibraryFile(outFile, { clips });
    });
    for (const c of clips) console.log(`${c.name}\t${c.frameCount} frames\t${c.fps} fps${c.mirrored ? '\tmirrored' : ''}`);
    console.error(`burst import: wrote ${outFile} (${clips.length} clips)`);
    return 0;
  },
};

export default command;
