/**
 * The motion search's public face (paper section 3): build a database from a motion library once,
 * then search it with simulated trajectories, in this thread (MotionSearcher) or in the search
 * worker (SearchClient). See search.ts for the exact fast scheme, window.ts for D, weights.ts for
 * the weights and their defaults, query.ts for the hand-over times.
 */
export { buildSearchDatabase, DEFAULT_DATABASE_OPTIONS } from './database.ts';
export type { DatabaseOptions, SearchDatabase } from './database.ts';
export { MotionSearcher, breakdownTotal } from './search.ts';
export type { CostBreakdown, SearchMatch, SearchResult, SearchStats } from './search.ts';
export { DEFAULT_SEARCH_OPTIONS, handoverRange } from './query.ts';
export type { SearchOptions, SearchQuery } from './query.ts';
export {
  BODY_GROUPS,
  DEFAULT_ORIENTATION_WEIGHTS,
  DEFAULT_POSITION_WEIGHTS,
  DEFAULT_SUPPORT_ORIENTATION,
  DEFAULT_SUPPORT_POSITION,
  DEFAULT_WINDOW_FRAMES,
  defaultWeights,
  quadraticWindowWeights,
} from './weights.ts';
export type { BodyGroup, SearchWeights } from './weights.ts';
export { SearchClient, browserWorkerEndpoint, inProcessEndpoint, nodeWorkerEndpoint } from './client.ts';
export type { SearchEndpoint } from './client.ts';
export { makeProbe } from './probe.ts';
export type { Probe, ProbeOptions } from './probe.ts';
export { paperSizeLibrary } from './paper-library.ts';
