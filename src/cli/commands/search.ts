/**
 * `burst search --clip NAME --time T [--yaw DEG] [--offset X,Z] [--noise METRES] [--seed N]
 * [--library DIR|FILE] [--json]`: cuts one search window out of a library clip at time T, turns it
 * by DEG degrees about +Y and moves it by (X, Z) metres, adds seeded noise, searches the library
 * for it and prints the best matches. The original clip at T should come first, with the
 * alignment that undoes the move.
 */
import { statSync } from 'node:fs';
import { HUMANOID } from '../../core/character/humanoid.ts';
import type { MotionLibrary } from '../../core/motion/clip.ts';
import { loadShippedLibrary, readLibraryDir, readLibraryFile } from '../../core/motion/node-library.ts';
import { buildSearchDatabase } from '../../core/search/database.ts';
import { makeProbe } from '../../core/search/probe.ts';
import { MotionSearcher } from '../../core/search/search.ts';
import type { SearchMatch } from '../../core/search/search.ts';
import { BODY_GROUPS } from '../../core/search/weights.ts';
import type { Command } from '../command.ts';
import { CliError, numberFlag, parseArgs, parseDecimal, shownArg } from '../command.ts';

const usage = `usage: burst search --clip NAME --time T [--yaw DEG] [--offset X,Z] [--noise METRES]
                    [--seed N] [--matches N] [--library DIR|FILE] [--json]

Cuts one search window (0.333 s at 30 Hz) out of clip NAME starting at T seconds, turns it DEG
degrees about +Y (default 0) and moves it by X,Z metres on the ground (default 0,0), adds Gaussian
noise of METRES per axis to every body position (and as many radians to every rotation; default
0, seeded by N, default 1), then searches the library for it (paper section 3) and prints the
best matches: clip, time in the clip, distance D, the alignment found, and D by body group.
The original clip at T should come first, with yaw DEG and offset X,Z.

  --matches N          how many matches to print (default 5)
  --library DIR|FILE   a library folder or .burstlib file (default: the shipped library)
  --json               print JSON instead of a table`;

function readLibrary(path: string): MotionLibrary {
  let dir: boolean;
  try {
    dir = statSync(path).isDirectory();
  } catch {
    throw new CliError(`--library: no such file or folder "${shownArg(path)}"`);
  }
  return dir ? readLibraryDir(path) : readLibraryFile(path);
}

function parseOffset(v: string | boolean | undefined): [number, number] {
  if (v === undefined) return [0, 0];
  const parts = typeof v === 'string' ? v.split(',') : [];
  const x = parseDecimal(parts[0] ?? '');
  const z = parseDecimal(parts[1] ?? '');
  if (parts.length !== 2 || !Number.isFinite(x) || !Number.isFinite(z)) {
    throw new CliError(`--offset: expected X,Z in metres (decimal numbers), e.g. --offset 1.5,-2, got "${shownArg(String(v))}"`);
  }
  return [x, z];
}

const deg = (r: number) => (r * 180) / Math.PI;

function groups(m: SearchMatch): Record<string, number> {
  const out: Record<string, number> = {};
  for (const g of BODY_GROUPS) out[g] = m.breakdown[g].position + m.breakdown[g].orientation;
  return out;
}

const command: Command = {
  name: 'search',
  summary: 'find where a moved, noisy window of a clip matches the library',
  usage,
  async run(args) {
    const { flags, positional } = parseArgs(args, {
      clip: 'string', time: 'string', yaw: 'string', offset: 'string', noise: 'string', seed: 'string',
      matches: 'string', library: 'string', json: 'boolean',
    });
    if (positional.length) throw new CliError(`unexpected argument "${positional[0]}"`);
    if (typeof flags.clip !== 'string') throw new CliError('--clip NAME is required (burst library lists the clips)');
    if (flags.time === undefined) throw new CliError('--time T (seconds into the clip) is required');
    const time = numberFlag(flags, 'time', 0);
    const yawDeg = numberFlag(flags, 'yaw', 0);
    const offset = parseOffset(flags.offset);
    const noise = numberFlag(flags, 'noise', 0);
    if (noise < 0) throw new CliError(`--noise: expected metres >= 0, got ${noise}`);
    const seed = numberFlag(flags, 'seed', 1);
    const matches = numberFlag(flags, 'matches', 5);
    if (!Number.isInteger(matches) || matches < 1) throw new CliError(`--matches: expected a whole number >= 1, got ${matches}`);

    const library = typeof flags.library === 'string' ? readLibrary(flags.library) : await loadShippedLibrary();
    const t0 = performance.now();
    const db = buildSearchDatabase(library, HUMANOID);
    const buildMs = performance.now() - t0;
    const probe = makeProbe(library, { clip: flags.clip, time, yaw: (yawDeg * Math.PI) / 180, offset, noise, seed }, db.windowFrames, db.rate);
    const searcher = new MotionSearcher(db);
    const t1 = performance.now();
    const result = searcher.search(probe.query, { ...probe.options, alternatives: matches - 1, alternativeBand: 1e9 });
    const queryMs = performance.now() - t1;
    const all = [result.best, ...result.alternatives];
    const first = result.best;
    const originalFirst = first.clipName === flags.clip && Math.abs(first.clipTime - time) <= 0.5 / db.rate + 1e-9;

    if (flags.json) {
      console.log(
        JSON.stringify(
          {
            query: { clip: flags.clip, time, yawDeg, offset, noise, seed },
            library: { clips: db.clipNames.length, frames: db.frameCount, rate: db.rate, windows: db.windowCount, uniqueFrames: db.clusterCount, buildMs },
            queryMs,
            originalFirst,
            matches: all.map((m) => ({
              clip: m.clipName,
              clipTime: m.clipTime,
              distance: m.distance,
              alignment: { ...m.alignment, yawDeg: deg(m.alignment.yaw) },
              breakdown: m.breakdown,
            })),
          },
          null,
          2,
        ),
      );
      return 0;
    }
    console.log(
      `query: "${flags.clip}" at ${time.toFixed(3)} s, turned ${yawDeg.toFixed(1)} deg, moved (${offset[0].toFixed(2)}, ${offset[1].toFixed(2)}) m, noise ${noise.toFixed(3)} m (seed ${seed})`,
    );
    console.log(
      `library: ${db.clipNames.length} clips, ${db.frameCount} frames at ${db.rate} Hz, ${db.windowCount} windows, ${db.clusterCount} unique frames (built in ${buildMs.toFixed(0)} ms); search ${queryMs.toFixed(2)} ms`,
    );
    const head = ['#', 'clip'.padEnd(36), 'time s', 'distance', 'yaw deg', 'offset m'.padEnd(14), ...BODY_GROUPS.map((g) => g.padStart(7))];
    console.log(head.join('  '));
    all.forEach((m, i) => {
      const g = groups(m);
      console.log(
        [
          String(i + 1),
          m.clipName.slice(0, 36).padEnd(36),
          m.clipTime.toFixed(3).padStart(6),
          m.distance.toFixed(4).padStart(8),
          deg(m.alignment.yaw).toFixed(1).padStart(7),
          `${m.alignment.x.toFixed(2)}, ${m.alignment.z.toFixed(2)}`.padEnd(14),
          ...BODY_GROUPS.map((k) => g[k]!.toFixed(3).padStart(7)),
        ].join('  '),
      );
    });
    console.log(originalFirst ? `found: "${flags.clip}" at ${first.clipTime.toFixed(3)} s came first` : `note: the original clip at ${time.toFixed(3)} s did not come first`);
    return 0;
  },
};

export default command;
