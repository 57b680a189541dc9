/**
 * `burst library [DIR|FILE] [--json]`: lists every clip of a motion library directory (all its
 * .burstlib files), of one library file, or, without an argument, of the shipped library.
 */
import { statSync } from 'node:fs';
import type { Clip } from '../../core/motion/clip.ts';
import { LIBRARY_EXTENSION } from '../../core/motion/library-file.ts';
import { listLibraryFiles, readLibraryFile, shippedLibraryPath } from '../../core/motion/node-library.ts';
import { clipDuration } from '../../core/motion/sample.ts';
import { CliError, parseArgs, shownArg, type Command } from '../command.ts';

const usage = `usage: burst library [DIR|FILE${LIBRARY_EXTENSION}] [--json]

Lists every clip of a motion library: name, frames, fps, duration (s), mirrored, source.
  DIR     a library directory: every ${LIBRARY_EXTENSION} file in it (default: the shipped library)
  --json  print a JSON array of {name, frames, fps, duration, mirrored, source, file}`;

export interface ClipListing {
  name: string;
  frames: number;
  fps: number;
  /** Seconds: (frames - 1) / fps. */
  duration: number;
  mirrored: boolean;
  source: string;
  file: string;
}

/**
 * The listing of every clip in `target` (a directory or a file; default the shipped library). In a
 * directory, a file that cannot be read is skipped and named on stderr (`burst library: skipped
 * FILE: why`); a single FILE that cannot be read is an error.
 */
export function listClips(target?: string): ClipListing[] {
  let files: string[];
  let dir = false;
  if (target === undefined) files = [shippedLibraryPath()];
  else {
    try {
      dir = statSync(target).isDirectory();
    } catch (e) {
      throw new CliError(`${shownArg(target)}: ${(e as NodeJS.ErrnoException).code === 'ENOENT' ? 'no such file or directory' : (e as Error).message}`);
    }
    files = dir ? listLibraryFiles(target) : [target];
    if (files.length === 0) throw new CliError(`${target}: no ${LIBRARY_EXTENSION} files`);
  }
  const out: ClipListing[] = [];
  const owner = new Map<string, string>();
  for (const file of files) {
    if (!dir) {
      for (const c of readLibraryFile(file).clips) out.push(listing(c, file));
      break;
    }
    let clips: Clip[];
    try {
      clips = readLibraryFile(file).clips;
    } catch (e) {
      console.error(`burst library: skipped ${file}: ${(e as Error).message}`);
      continue;
    }
    const clash = clips.find((c) => owner.has(c.name));
    if (clash) {
      console.error(`burst library: skipped ${file}: clip "${shownArg(clash.name)}" is already in ${owner.get(clash.name)}`);
      continue;
    }
    for (const c of clips) {
      owner.set(c.name, file);
      out.push(listing(c, file));
    }
  }
  if (dir && out.length === 0) throw new Error(`${target}: no readable ${LIBRARY_EXTENSION} file`);
  return out;
}

function listing(c: Clip, file: string): ClipListing {
  return { name: c.name, frames: c.frameCount, fps: c.fps, duration: Number(clipDuration(c).toFixed(6)), mirrored: c.mirrored, source: c.source, file };
}

const command: Command = {
  name: 'library',
  summary: 'list the clips of a motion library',
  usage,
  async run(args) {
    const { flags, positional } = parseArgs(args, { json: 'boolean' });
    if (positional.length > 1) throw new CliError(`expected at most one DIR or FILE, got ${positional.length}`);
    const clips = listClips(positional[0]);
    if (flags.json === true) {
      console.log(JSON.stringify(clips, null, 2));
      return 0;
    }
    const w = Math.max(4, ...clips.map((c) => c.name.length));
    console.log(`${'name'.padEnd(w)}  frames    fps  duration  mirrored  source`);
    for (const c of clips) {
      console.log(
        `${c.name.padEnd(w)}  ${String(c.frames).padStart(6)}  ${String(Number(c.fps.toFixed(3))).padStart(5)}  ${c.duration.toFixed(3).padStart(8)}  ${(c.mirrored ? 'yes' : 'no').padEnd(8)}  ${c.source}`,
      );
    }
    return 0;
  },
};

export default command;
