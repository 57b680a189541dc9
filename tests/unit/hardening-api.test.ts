/**
 * Issue 13, items 11 and 12: `burst respond --out` checks its target first and writes by rename;
 * the API refuses a bad recipientTime, a null scenario or library, and options out of range, with
 * `Burst.Respond: ...` messages that say what was expected. No physics is loaded here.
 */
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { checkOutFile, CliError, writeFileAtomic, type AtomicWriteIo } from '../../src/cli/command.ts';
import respondCommand from '../../src/cli/commands/respond.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { computeImpulseResponse } from '../../src/core/response/impulse.ts';
import { computeResponse, type ResponseContext } from '../../src/core/response/pipeline.ts';
import { DEFAULT_RESPONSE_OPTIONS, type ResponseOptions } from '../../src/core/response/options.ts';
import { Responder, type ResponderServices } from '../../src/core/response/responder.ts';
import type { ImpulseScenario, Scenario } from '../../src/core/response/types.ts';
import { RESPONSE_OPTION_RANGES, SEARCH_OPTION_RANGES, validateResponseOptions } from '../../src/core/response/validate-options.ts';
import { DEFAULT_SEARCH_OPTIONS } from '../../src/core/search/query.ts';
import { syntheticClip } from './search.fixture.ts';

const tmp = (p: string) => mkdtempSync(join(tmpdir(), `burst-${p}-`));
const library: MotionLibrary = { clips: [syntheticClip('walk', { seconds: 2, fps: 30, seed: 1 })] };

/** Services that count their use and free(); physics and search must never be reached. */
function fakeServices() {
  const used = { physics: 0, search: 0, setLibrary: 0, free: 0 };
  const services: ResponderServices = {
    physics: { run: () => (used.physics++, Promise.reject(new Error('physics reached'))) },
    search: {
      query: () => (used.search++, Promise.reject(new Error('search reached'))),
      setLibrary: async () => void used.setLibrary++,
    },
    searchWindowFrames: 10,
    searchRate: 30,
    free: () => void used.free++,
  };
  return { used, services };
}

function ctx(options?: Partial<ResponseOptions>): ResponseContext & { used: ReturnType<typeof fakeServices>['used'] } {
  const { used, services } = fakeServices();
  return { character: HUMANOID, library, physics: services.physics, search: services.search, searchWindowFrames: 10, searchRate: 30, options, used };
}

function hit(recipientTime: number): ImpulseScenario {
  const pose = library.clips[0]!.poses.slice(0, POSE_STRIDE);
  return { pose, velocity: new Float32Array(VEL_STRIDE), recipientClip: 'walk', recipientTime, body: 0, point: [0, 1, 0], impulse: [0, 0, 10] };
}

describe('11. burst respond --out checks the target first and writes by rename', () => {
  it('a missing directory, a directory as the file, an empty name are refused before the library loads', async () => {
    const dir = tmp('respond-out');
    mkdirSync(join(dir, 'taken.json'));
    // --library names a folder that does not exist: had the command got as far as loading it
    // (let alone computing), the error would name the library instead of --out.
    const run = (out: string) => respondCommand.run(['--attacker', 'a', '--recipient', 'b', '--library', join(dir, 'no-library'), '--out', out]);
    await expect(run(join(dir, 'missing', 'x.json'))).rejects.toThrow(`--out: ${join(dir, 'missing', 'x.json')}: its directory ${join(dir, 'missing')} does not exist`);
    await expect(run(join(dir, 'taken.json'))).rejects.toThrow(`--out: ${join(dir, 'taken.json')} is a directory, not a file`);
    await expect(run(join(dir, 'taken.json', 'x', 'y.bvh'))).rejects.toThrow(CliError);
    await expect(run('')).rejects.toThrow(CliError);
    writeFileSync(join(dir, 'file'), 'x');
    await expect(run(join(dir, 'file', 'y.json'))).rejects.toThrow(`${join(dir, 'file')} is not a directory`);
  });

  it('checkOutFile accepts a new or existing file in a writable directory and refuses the empty path', () => {
    const dir = tmp('check-out');
    expect(() => checkOutFile(join(dir, 'new.json'))).not.toThrow();
    writeFileSync(join(dir, 'old.json'), '{}');
    expect(() => checkOutFile(join(dir, 'old.json'))).not.toThrow();
    expect(() => checkOutFile('')).toThrow('--out: expected a file, got an empty path');
  });

  it('a write that fails part-way (disk full) leaves the old file whole, no temporary file, and names the path', () => {
    const dir = tmp('atomic');
    const target = join(dir, 'result.json');
    writeFileSync(target, '{"old":true}');
    // A disk that fills after 5 bytes: the real write of a part, then ENOSPC.
    const full: AtomicWriteIo = {
      writeFileSync(path, data) {
        writeFileSync(path, String(data).slice(0, 5));
        throw Object.assign(new Error('ENOSPC: no space left on device, write'), { code: 'ENOSPC' });
      },
      renameSync: () => { throw new Error('rename reached'); },
      rmSync,
    };
    expect(() => writeFileAtomic(target, '{"new":true,"long":"' + 'x'.repeat(1000) + '"}', full)).toThrow(`${target}: cannot write (ENOSPC)`);
    expect(readFileSync(target, 'utf8')).toBe('{"old":true}');
    expect(readdirSync(dir)).toEqual(['result.json']);
  });

  it('a successful write replaces the file and leaves nothing else', () => {
    const dir = tmp('atomic-ok');
    const target = join(dir, 'result.json');
    writeFileSync(target, 'old');
    writeFileAtomic(target, 'new');
    expect(readFileSync(target, 'utf8')).toBe('new');
    expect(readdirSync(dir)).toEqual(['result.json']);
  });
});

describe('12. the API refuses bad input with Burst.Respond messages', () => {
  it('recipientTime must be a finite time >= 0 within the clip, named with its value', async () => {
    for (const t of [-0.1, NaN, Infinity, 2.5, 1e9]) {
      const c = ctx();
      await expect(computeImpulseResponse(c, hit(t))).rejects.toThrow(`Burst.Respond: impulse: recipientTime: expected a time in "walk" from 0 to 2.000 s, got ${t}`);
      expect(c.used.physics).toBe(0);
    }
    await expect(computeImpulseResponse(ctx(), { ...hit(0), recipientTime: '1' as unknown as number })).rejects.toThrow('recipientTime');
  });

  it('respond(null), respondToImpulse(null) and setLibrary(null) say what was expected', async () => {
    const { used, services } = fakeServices();
    const r = new Responder({ library }, Promise.resolve(services));
    await expect(r.respond(null as unknown as Scenario)).rejects.toThrow('Burst.Respond: respond: expected a Scenario ({ attackerClip, recipientClip, facingDeg, ... }), got null');
    await expect(r.respond(undefined as unknown as Scenario)).rejects.toThrow('Burst.Respond: respond: expected a Scenario');
    await expect(r.respondToImpulse(null as unknown as ImpulseScenario)).rejects.toThrow('Burst.Respond: respondToImpulse: expected an ImpulseScenario');
    await expect(r.setLibrary(null as unknown as MotionLibrary)).rejects.toThrow('Burst.Respond: setLibrary: expected a MotionLibrary ({ clips: Clip[] }), got null');
    await expect(r.setLibrary({} as MotionLibrary)).rejects.toThrow('Burst.Respond: setLibrary: expected a MotionLibrary ({ clips: Clip[] }), got an object without a clips array');
    await expect(r.setLibrary({ clips: [null] } as unknown as MotionLibrary)).rejects.toThrow('Burst.Respond: setLibrary: clips[0]: expected a Clip');
    expect(used.setLibrary).toBe(0);
    expect(r.library).toBe(library);
    await r.setLibrary(library); // a good one still goes through
    expect(used.setLibrary).toBe(1);
    r.free();
  });

  it('a responder with options out of range is refused when it is made, and its services are freed', async () => {
    const { used, services } = fakeServices();
    expect(() => new Responder({ library, options: { search: { latest: 1e3 } } }, Promise.resolve(services))).toThrow(
      'Burst.Respond: options: search.latest: expected a number from more than 0 to 2 s, got 1000',
    );
    await Promise.resolve();
    await Promise.resolve();
    expect(used.free).toBe(1);
    expect(() => new Responder(null as unknown as { library: MotionLibrary }, Promise.resolve(fakeServices().services))).toThrow('Burst.Respond: expected a ResponderConfig');
    expect(() => new Responder({ library: null as unknown as MotionLibrary }, Promise.resolve(fakeServices().services))).toThrow('Burst.Respond: library: expected a MotionLibrary');
  });

  it('computeResponse and computeImpulseResponse check the options first', async () => {
    const c = ctx({ search: { latest: 1e3 } });
    await expect(computeResponse(c, { attackerClip: 'walk', recipientClip: 'walk', facingDeg: 0 })).rejects.toThrow('Burst.Respond: options: search.latest');
    await expect(computeImpulseResponse(c, hit(0))).rejects.toThrow('Burst.Respond: options: search.latest');
    expect(c.used.physics + c.used.search).toBe(0);
  });

  it('the defaults pass, and every field has a documented range they lie in', () => {
    expect(() => validateResponseOptions(DEFAULT_RESPONSE_OPTIONS)).not.toThrow();
    expect(() => validateResponseOptions({ ...DEFAULT_SEARCH_OPTIONS })).toThrow('unknown option "earliest"');
    expect(() => validateResponseOptions({ search: DEFAULT_SEARCH_OPTIONS })).not.toThrow();
    expect(() => validateResponseOptions(undefined)).not.toThrow();
    expect(() => validateResponseOptions({})).not.toThrow();
    expect(() => validateResponseOptions({ coarseAfter: Infinity })).not.toThrow();
    expect(Object.keys(RESPONSE_OPTION_RANGES).sort()).toEqual(Object.keys(DEFAULT_RESPONSE_OPTIONS).filter((k) => k !== 'search').sort());
    expect(Object.keys(SEARCH_OPTION_RANGES).sort()).toEqual(Object.keys(DEFAULT_SEARCH_OPTIONS).filter((k) => k !== 'weights').sort());
  });

  it('refuses every numeric field beyond its range, NaN and strings, naming the field and value', () => {
    const bad: [Record<string, unknown>, string][] = [
      [{ search: { latest: 1e3 } }, 'search.latest: expected a number from more than 0 to 2 s, got 1000'],
      [{ search: { latest: 0 } }, 'search.latest: expected a number from more than 0 to 2 s, got 0'],
      [{ search: { earliest: -0.1 } }, 'search.earliest: expected a number from 0 to 2 s, got -0.1'],
      [{ search: { earliest: 1.5 } }, 'search.earliest (1.5 s) is after search.latest (1 s)'],
      [{ search: { alternatives: 2.5 } }, 'search.alternatives: expected a whole number from 0 to 32, got 2.5'],
      [{ search: { alternatives: 33 } }, 'search.alternatives: expected a whole number from 0 to 32, got 33'],
      [{ search: { alternativeBand: 0.5 } }, 'search.alternativeBand: expected a number from 1 to 10, got 0.5'],
      [{ search: { alternativeBand: 11 } }, 'search.alternativeBand: expected a number from 1 to 10, got 11'],
      [{ search: { contactLimit: NaN } }, 'search.contactLimit: expected a number from 0 to 2 s, got NaN'],
      [{ search: { separation: Infinity } }, 'search.separation: expected a number from 0 to 10 s, got Infinity'],
      [{ search: { weights: { position: [1, 2] } } }, `search.weights.position: expected ${16} numbers, got an array of 2`],
      [{ search: { weights: { supportPosition: -1 } } }, 'search.weights.supportPosition: expected a number from 0 to 1000000 per metre, got -1'],
      [{ search: { weights: { window: [1, NaN] } } }, 'search.weights.window[1]: expected a number from 0 to 1000000, got NaN'],
      [{ search: { latset: 1 } }, 'search: unknown option "latset"'],
      [{ search: null }, 'search: expected an object of SearchOptions fields, got null'],
      [{ kp: 0 }, 'kp: expected a number from more than 0 to 100000 s^-2, got 0'],
      [{ kp: -600 }, 'kp: expected a number from more than 0 to 100000 s^-2, got -600'],
      [{ kv: Infinity }, 'kv: expected a number from more than 0 to 10000 s^-1, got Infinity'],
      [{ kv: '50' }, 'kv: expected a number from more than 0 to 10000 s^-1, got "50"'],
      [{ maxBursts: 0 }, 'maxBursts: expected a whole number from 1 to 8, got 0'],
      [{ maxBursts: 9 }, 'maxBursts: expected a whole number from 1 to 8, got 9'],
      [{ maxBursts: 1.5 }, 'maxBursts: expected a whole number from 1 to 8, got 1.5'],
      [{ afterTime: 11 }, 'afterTime: expected a number from 0 to 10 s, got 11'],
      [{ afterTime: -1 }, 'afterTime: expected a number from 0 to 10 s, got -1'],
      [{ coarseAfter: -Infinity }, 'coarseAfter: expected a number from 0 to 10 s, or Infinity, got -Infinity'],
      [{ coarseStepsPerFrame: 5 }, 'coarseStepsPerFrame: expected an even whole number from 4 to 68, got 5'],
      [{ maxMove: 100 }, 'maxMove: expected a number from 0 to 2 m, got 100'],
      [{ kP: 600 }, 'unknown option "kP"'],
    ];
    for (const [o, message] of bad) expect(() => validateResponseOptions(o), JSON.stringify(o)).toThrow(`Burst.Respond: options: ${message}`);
    expect(() => validateResponseOptions(null)).toThrow('Burst.Respond: options: expected an object of ResponseOptions fields, got null');
    // Every field is checked: a value past each range is refused, naming that field.
    for (const [k, g] of Object.entries(RESPONSE_OPTION_RANGES)) {
      expect(() => validateResponseOptions({ [k]: g.hi * 2 + 1 })).toThrow(`Burst.Respond: options: ${k}: expected`);
      expect(() => validateResponseOptions({ [k]: NaN })).toThrow(`Burst.Respond: options: ${k}: expected`);
      expect(() => validateResponseOptions({ [k]: g.hi })).not.toThrow();
    }
    for (const [k, g] of Object.entries(SEARCH_OPTION_RANGES)) {
      expect(() => validateResponseOptions({ search: { [k]: g.hi * 2 + 1 } })).toThrow(`Burst.Respond: options: search.${k}: expected`);
      expect(() => validateResponseOptions({ search: { [k]: -1 } })).toThrow(`Burst.Respond: options: search.${k}: expected`);
    }
  });

  it('a 100 KB option name is capped in the message', () => {
    let message = '';
    try {
      validateResponseOptions({ ['x'.repeat(100_000)]: 1 });
    } catch (e) {
      message = (e as Error).message;
    }
    expect(message).toContain('unknown option');
    expect(message.length).toBeLessThan(1000);
  });
});
