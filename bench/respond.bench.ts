/**
 * The response's end-to-end cost (issue: p50 <= 50 ms, p95 <= 100 ms): totalMs over the 8 facings
 * for each of kick, punch and spinkick against a standing recipient, with the stage breakdown, in
 * one Node process, the physics and search in-process (what the workers run in the page). Of
 * blendMs (everything outside the passes and the search), two stages are timed on their own:
 * placementMs, the scene's placement and kinematic contact check (placeSceneApart, called again
 * with the response's own arguments, outside its timing), and clearanceMs, moving the found clip
 * out of the attacker (moveClearOfAttacker, read from its clock over the response's bursts).
 */
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { clearanceClock } from '../src/core/response/clearance.ts';
import { LocalPhysics, LocalSearch } from '../src/core/response/local.ts';
import { computeResponse, resolveClip, resolveScenario, type ResponseContext } from '../src/core/response/pipeline.ts';
import { placeSceneApart } from '../src/core/response/scene.ts';
import type { Scenario, Timings } from '../src/core/response/types.ts';
import { threadServices } from './threads.ts';

function quantile(xs: number[], q: number): number {
  const s = [...xs].sort((a, b) => a - b);
  const i = (s.length - 1) * q;
  const lo = Math.floor(i), hi = Math.ceil(i);
  return s[lo]! + (s[hi]! - s[lo]!) * (i - lo);
}

const round = (v: number) => Math.round(v * 100) / 100;

/** placeSceneApart as computeResponse calls it for this scenario, ms. */
function placementMs(ctx: ResponseContext, scenario: Scenario): number {
  const s = resolveScenario(ctx.library, scenario);
  const aClip = resolveClip(ctx.library, s.attackerClip, 'attackerClip'), rClip = resolveClip(ctx.library, s.recipientClip, 'recipientClip');
  const t0 = performance.now();
  placeSceneApart(ctx.character, aClip, rClip, {
    facing: (s.facingDeg * Math.PI) / 180, distance: s.distance, attackerStart: s.attackerStart, recipientStart: s.recipientStart, recipientHold: s.recipientHold,
  });
  return performance.now() - t0;
}

type Stages = Omit<Timings, 'physicsSteps'> & { placementMs: number; clearanceMs: number; steps: number; criticalSteps: number };

/**
 * A step with both characters in the world counted as this many with the recipient alone, for the
 * counted cost (bench/physics's usPerStepTwoCharactersWasm over usPerStepWasm: 1.9 and 2.06 on two
 * runs of 2026-12-24).
 */
const PAIR_STEP_COST = 2;

export default async function respondBench(): Promise<object> {
  const library = await loadShippedLibrary();
  const physics = await LocalPhysics.load(HUMANOID);
  const tDb = performance.now();
  const search = new LocalSearch(library, HUMANOID);
  const databaseMs = performance.now() - tDb;
  const ctx: ResponseContext = { character: HUMANOID, library, physics, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate };
  const strikes = ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick'];
  const out: Record<string, unknown> = { databaseMs: round(databaseMs), recipient: 'humanoid3d_walk held at 0 s', facings: [0, 45, 90, 135, 180, 225, 270, 315] };
  const all: number[] = [], allPlacement: number[] = [], allClearance: number[] = [], allSteps: number[] = [], allCritical: number[] = [];
  try {
    // Warm-up: the first response pays for JIT compilation.
    await computeResponse(ctx, { attackerClip: strikes[0]!, recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 0 });
    for (const strike of strikes) {
      const timings: Stages[] = [];
      let diverged = 0, withLaterHits = 0;
      for (let f = 0; f < 360; f += 45) {
        const scenario: Scenario = { attackerClip: strike, recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: f };
        const placement = placementMs(ctx, scenario);
        const clear0 = clearanceClock.ms;
        const r = await computeResponse(ctx, scenario);
        const { physicsSteps, ...ms } = r.timings;
        timings.push({ ...ms, placementMs: placement, clearanceMs: clearanceClock.ms - clear0, steps: physicsSteps.one + PAIR_STEP_COST * physicsSteps.two,
          criticalSteps: physicsSteps.one + PAIR_STEP_COST * physicsSteps.two - (physicsSteps.besideSearch.one + PAIR_STEP_COST * physicsSteps.besideSearch.two) });
        if (r.warnings.some((w) => w.includes('diverged'))) diverged++;
        if (r.laterHits.length) withLaterHits++;
      }
      const stage = (k: keyof Stages) => ({ p50: round(quantile(timings.map((t) => t[k]), 0.5)), p95: round(quantile(timings.map((t) => t[k]), 0.95)) });
      all.push(...timings.map((t) => t.totalMs));
      allSteps.push(...timings.map((t) => t.steps));
      allCritical.push(...timings.map((t) => t.criticalSteps));
      allPlacement.push(...timings.map((t) => t.placementMs));
      allClearance.push(...timings.map((t) => t.clearanceMs));
      out[strike.replace('humanoid3d_', '')] = {
        p50Ms: stage('totalMs').p50,
        p95Ms: stage('totalMs').p95,
        physicsSteps: stage('steps'),
        responsesWithADivergedPass: diverged,
        responsesWithLaterHits: withLaterHits,
        stages: {
          sim1Ms: stage('sim1Ms'), searchMs: stage('searchMs'), sim2Ms: stage('sim2Ms'), blendMs: stage('blendMs'),
          // Parts of blendMs.
          placementMs: stage('placementMs'), clearanceMs: stage('clearanceMs'),
        },
      };
    }
    out.workers = await workersSideBySide(ctx, strikes);
  } finally {
    physics.free();
  }
  out.p50Ms = round(quantile(all, 0.5));
  out.p95Ms = round(quantile(all, 0.95));
  out.placementMs = { p50: round(quantile(allPlacement, 0.5)), p95: round(quantile(allPlacement, 0.95)) };
  out.clearanceMs = { p50: round(quantile(allClearance, 0.5)), p95: round(quantile(allClearance, 0.95)) };
  // The counted cost: the physics steps a response took (a two-character one as PAIR_STEP_COST), what
  // issue 15's targets of 2,000 / 4,000 native substeps measure without the machine's noise.
  out.physicsSteps = { p50: Math.round(quantile(allSteps, 0.5)), p95: Math.round(quantile(allSteps, 0.95)), pairStepCost: PAIR_STEP_COST, target: { p50: 2000, p95: 4000 } };
  // The same without the steps that run beside the search where the physics and the search have a
  // worker each (simulation 2's head): what the page waits for, if the search outlasts the head.
  out.criticalPathSteps = { p50: Math.round(quantile(allCritical, 0.5)), p95: Math.round(quantile(allCritical, 0.95)) };
  out.targets = { p50Ms: 50, p95Ms: 100 };
  return out;
}

/**
 * The page's arrangement in Node: the physics in a worker thread (physics.worker.ts), the search in
 * another (search.worker.ts), the pipeline on this one, so that simulation 2's head runs while the
 * search does (pass-head.ts). The same 24 responses as above, each computed in-process and in the
 * workers in turn (interleaved, so the machine's load falls on both alike); the responses are the
 * same bits either way (checked here).
 */
async function workersSideBySide(local: ResponseContext, strikes: string[]): Promise<object> {
  const services = await threadServices(local.library);
  try {
    const threads: ResponseContext = { ...local, physics: services.physics, search: services.search };
    const inProcess: number[] = [], inWorkers: number[] = [], ratios: number[] = [];
    let differ = 0;
    const warm: Scenario = { attackerClip: strikes[0]!, recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 0 };
    await computeResponse(threads, warm);
    for (const strike of strikes) {
      for (let f = 0; f < 360; f += 45) {
        const scenario: Scenario = { attackerClip: strike, recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: f };
        const a = await computeResponse(local, scenario);
        const b = await computeResponse(threads, scenario);
        inProcess.push(a.timings.totalMs);
        inWorkers.push(b.timings.totalMs);
        ratios.push(b.timings.totalMs / a.timings.totalMs);
        const bits = (x: Float32Array) => Buffer.from(x.buffer, x.byteOffset, x.byteLength);
        if (!bits(a.recipient.poses).equals(bits(b.recipient.poses)) || !bits(a.attacker.poses).equals(bits(b.attacker.poses))) differ++;
      }
    }
    return {
      inProcessMs: { p50: round(quantile(inProcess, 0.5)), p95: round(quantile(inProcess, 0.95)) },
      workersMs: { p50: round(quantile(inWorkers, 0.5)), p95: round(quantile(inWorkers, 0.95)) },
      // Per response, workers over in-process, same scenario back to back.
      workersOverInProcess: { p50: round(quantile(ratios, 0.5)), p95: round(quantile(ratios, 0.95)) },
      responsesThatDiffer: differ,
    };
  } finally {
    services.free();
  }
}
