/**
 * A response result without its frame arrays: what the CLI prints as JSON and the page shows.
 */
import type { ResponseResult } from './types.ts';

export function summarizeResult(r: ResponseResult) {
  return {
    contact: r.contact,
    scenario: r.scenario,
    impactTime: r.impactTime,
    fps: r.fps,
    frameCount: r.frameCount,
    match: r.match,
    transition: r.transition,
    timings: r.timings,
    quality: r.quality,
    laterHits: r.laterHits,
    warnings: r.warnings,
  };
}

export type ResultSummary = ReturnType<typeof summarizeResult>;
