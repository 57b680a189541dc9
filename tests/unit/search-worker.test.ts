import { afterAll, describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { SearchClient, inProcessEndpoint, nodeWorkerEndpoint } from '../../src/core/search/client.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import { startSearchWorkerThread } from '../../src/core/search/node-worker.ts';
import { MotionSearcher } from '../../src/core/search/search.ts';
import { SearchWorkerCore, packLibrary, unpackLibrary } from '../../src/core/search/service.ts';
import { syntheticClip, syntheticLibrary } from './search.fixture.ts';

const lib = syntheticLibrary(4, 21, 3);
const query = { bodies: syntheticClip('q', { seconds: 1.5, fps: 30, seed: 99 }).bodies, rate: 30 };
const direct = new MotionSearcher(buildSearchDatabase(lib, HUMANOID)).search(query);

const nodeWorker = startSearchWorkerThread;

describe('packing the library', () => {
  it('round-trips every clip body exactly, in one copied buffer', () => {
    const { bodies, clips } = packLibrary(lib);
    const back = unpackLibrary(bodies, clips);
    expect(back.clips.map((c) => c.name)).toEqual(lib.clips.map((c) => c.name));
    for (let c = 0; c < lib.clips.length; c++) expect(back.clips[c]!.bodies).toEqual(lib.clips[c]!.bodies);
    expect(bodies.buffer).not.toBe(lib.clips[0]!.bodies.buffer);
  });
  it('rejects a header that runs past the data', () => {
    const { bodies, clips } = packLibrary(lib);
    clips[1]!.frameCount += 1000;
    expect(() => unpackLibrary(bodies, clips)).toThrow(/Burst\.Search: setLibrary: clip 1 "synthetic_1": .* run past/);
  });
});

describe('search worker core', () => {
  it('answers with errors, not exceptions, and keeps the loaded library after a failed load', () => {
    const core = new SearchWorkerCore();
    const early = core.handle({ type: 'search/query', id: 1, query });
    expect(early).toEqual({ type: 'search/error', id: 1, message: expect.stringMatching(/query before setLibrary/) });
    const { bodies, clips } = packLibrary(lib);
    const ready = core.handle({ type: 'search/setLibrary', id: 2, bodies, clips, character: HUMANOID });
    expect(ready.type).toBe('search/ready');
    const bad = core.handle({ type: 'search/setLibrary', id: 3, bodies: new Float32Array(0), clips: [], character: HUMANOID });
    expect(bad).toMatchObject({ type: 'search/error', id: 3, message: 'Burst.Search: library: empty (no clips)' });
    const r = core.handle({ type: 'search/query', id: 4, query });
    expect(r.type).toBe('search/result');
    if (r.type === 'search/result') expect(r.result.best).toEqual(direct.best);
  });
});

describe('SearchClient', () => {
  const clients: SearchClient[] = [];
  afterAll(() => clients.forEach((c) => c.close()));

  it('in-process: same answer as a direct search, errors carry their message', async () => {
    const client = new SearchClient(inProcessEndpoint());
    clients.push(client);
    const info = await client.setLibrary(lib, HUMANOID);
    expect(info.clips).toBe(4);
    expect(info.uniqueFrames).toBeLessThanOrEqual(info.windows);
    const r = await client.query(query);
    expect(r.best).toEqual(direct.best);
    const nan = query.bodies.slice();
    nan[5 * 112 + 7 * 2 + 1] = NaN;
    await expect(client.query({ bodies: nan, rate: 30 })).rejects.toThrow('Burst.Search: query: frame 5, body 2 (chest): NaN is not a finite number');
    // Still alive after an error.
    expect(client.dead).toBeNull();
    expect((await client.query(query)).best).toEqual(direct.best);
  });

  it('worker thread: same answer (determinism across threads), library sent once', async () => {
    const client = new SearchClient(nodeWorkerEndpoint(nodeWorker()));
    clients.push(client);
    await client.setLibrary(lib, HUMANOID);
    const [a, b] = await Promise.all([client.query(query), client.query(query, { alternatives: 1 })]);
    expect(a.best).toEqual(direct.best);
    expect(b.best).toEqual(direct.best);
    expect(b.alternatives.length).toBeLessThanOrEqual(1);
    await expect(client.query({ bodies: query.bodies.subarray(0, 112 * 12), rate: 30 })).rejects.toThrow(/too short: 12 frames/);
  });

  it('detects a dead worker: pending and later calls reject with the reason', async () => {
    const w = nodeWorker();
    const client = new SearchClient(nodeWorkerEndpoint(w));
    clients.push(client);
    await client.setLibrary(lib, HUMANOID);
    const pending = client.query(query);
    await w.terminate();
    await expect(pending).rejects.toThrow(/Burst\.Search: worker died: the worker thread exited/);
    expect(client.dead).toMatch(/exited/);
    await expect(client.query(query)).rejects.toThrow(/worker died/);
  });
});
