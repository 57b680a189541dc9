/**
 * The page's test hook, `window.__burst`: what the browser tests read back (results, counts,
 * errors) and the few actions they drive (set a control as a user would, seek, pick a candidate).
 * Read-only figures are refreshed by the page; nothing here changes what the page computes.
 */
import { POSE_ROOT_POS, POSE_STRIDE } from '../core/character/layout.ts';
import type { ResponseResult } from '../core/response/types.ts';
import type { Controls } from './controls-state.ts';
import type { LoadingScreen } from './loading.ts';
import type { TextBox } from './render/figure1-painter.ts';
import type { ViewCheck } from './view-check.ts';

export interface ResultSummary {
  /** The scenario key (controls-state.ts scenarioKey) this result answers. */
  key: string;
  contact: boolean;
  impactTime: number;
  frameCount: number;
  fps: number;
  match: { clip: string; clipTime: number; handoverTime: number; distance: number } | null;
  alternatives: number;
  transition: { start: number; end: number } | null;
  /** FNV-1a hash of the recipient's poses (bytes): equal hashes, equal motion. */
  recipientHash: string;
  /** The recipient fell (its pelvis went below quality.ts's fall height), and how many later hits (a one-two) followed. */
  fell: boolean;
  laterHits: number;
  /** The recipient's lowest root (pelvis) height over the result, metres. */
  lowestRoot: number;
  /** The result's warnings (e.g. a simulation pass that diverged). */
  warnings: string[];
  /** Request-to-result wall time on the page, milliseconds, and the responder's own total. */
  pageMs: number;
  totalMs: number;
  /** The first burst's simulation passes (ResponseResult.simulations): the frame each starts at and its length in frames; null without them. */
  simulations: { fromFrame: number; sim1Frames: number; sim2Frames: number } | null;
}

export interface BurstHook {
  /** True once the library is loaded, the first response is requested and the view shows its first picture. */
  ready: boolean;
  /** 'starting'; 'ready'; 'failed' (the responder could not start; see errors). */
  responder: 'starting' | 'ready' | 'failed';
  /** Results shown so far (each one a completed recompute). */
  recomputeCount: number;
  /** A response is pending or computing. */
  busy: boolean;
  /**
   * Requests made (control changes), requests sent to the workers (after the debounce), results
   * shown, stale results dropped, failures, background results, worker deaths.
   */
  counts: { requested: number; started: number; shown: number; stale: number; failed: number; background: number; workerDeaths: number };
  lastResult: ResultSummary | null;
  controls: Controls;
  /** Clip names in the library, shipped and dropped. */
  library: string[];
  /** Every error the page has shown, in order. */
  errors: string[];
  /** Worker deaths and restarts the page reported. */
  workerEvents: string[];
  /**
   * The Figure 2 row: results in so far, slots, each result's recipient hash by facing (degrees),
   * and how many times the renderer has drawn the strip (as of its last clock report).
   */
  facingRow: { filled: number; size: number; hashes: Record<string, string>; renders: number };
  /** The renderer's figures: frames drawn, pixel ratio, mean render() time and frame cost (ms), and where it draws. */
  render: { frames: number; pixelRatio: number; frameMs: number; intervalMs: number; mode: 'worker' | 'page' } | null;
  /**
   * The renderer's clock (seconds): scene time, the result's length, the time of the last 3D frame
   * drawn; playback commands the page sent, and how many of them the last 3D frame shows.
   */
  playback: {
    time: number; duration: number; playing: boolean; drawnTime: number; sent: number; drawnCommands: number;
    /** Speed (a multiple of real time), scene seconds played over every loop, 3D frames drawn per second. */
    speed: number; played: number; renderFps: number;
  };
  /** The loading screen's steps, the order they finished in, and whether it is still up. */
  loading: LoadingScreen['state'];
  /** The orbit camera: gliding to a framing; turned by the user. */
  camera: { settling: boolean; userMoved: boolean };
  /** The part of the 3D view no panel covers, CSS pixels of the view, which the camera frames the fight in. */
  clear: { left: number; top: number; right: number; bottom: number } | null;
  /** The text the Figure 1 plot and the timeline drew (boxes in canvas pixels), and the plot's size. */
  labels: { plot: TextBox[]; timeline: TextBox[]; plotSize: [number, number] } | null;
  /** Test hook: puts the camera at `from` looking at `to` (world, metres). */
  lookAt(from: [number, number, number], to: [number, number, number]): void;
  /** A body's world position (m) and its +Z axis (where a head looks) at scene time t (s), from the shown frames; null before any. */
  bodyPose(role: 'recipient' | 'attacker', body: number, t: number): { position: number[]; forward: number[] } | null;
  /** Where the shown fight sits in the picture (view-check.ts); null before the camera or a result. */
  viewCheck(): ViewCheck | null;
  /** BVH imports in progress. */
  importing: number;
  /** The page's URL query for the current controls. */
  query: string;
  /** The status line's account of the current result, and the distance (m) it suggests after a miss. */
  status: { text: string; suggestedDistance: number | null };
  setControl(name: keyof Controls, value: unknown): void;
  seek(time: number): void;
  play(): void;
  pause(): void;
  pickCandidate(index: number): void;
  exportJson(): string | null;
  /**
   * Test hook: makes a worker fail as if it had crashed: 'render', 'responder' (the host of the
   * responder), 'physics' or 'search' (the responder's own workers), 'import'; resolves false when
   * there is no such worker.
   */
  crashWorker(worker: string): Promise<boolean>;
  /** The current result as BVH text (both characters); null before a result. */
  exportBvh(): string | null;
  /** Click hits on the current strike (click-hit.ts), shown or computing. */
  clickHits: number;
  /**
   * The simulation ghosts (controls showSim1, showSim2) in the last 3D frame drawn (at
   * playback.drawnTime): each one's pelvis position (world, metres), null where it was hidden
   * (toggled off, or the frame outside its pass).
   */
  simGhosts: { sim1: number[] | null; sim2: number[] | null };
  /** Test hook: where a world point (metres) is on the page, CSS pixels from its top left; null before the camera. */
  screenOf(p: [number, number, number]): [number, number] | null;
}

declare global {
  interface Window {
    __burst?: BurstHook;
  }
}

/** FNV-1a over the bytes of a typed array, as 8 hex digits. */
export function hashBytes(a: ArrayBufferView): string {
  const b = new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
  let h = 0x811c9dc5;
  for (let i = 0; i < b.length; i++) {
    h ^= b[i]!;
    h = Math.imul(h, 0x01000193);
  }
  return (h >>> 0).toString(16).padStart(8, '0');
}

function lowestRoot(r: ResponseResult): number {
  let lo = Infinity;
  for (let f = 0; f < r.frameCount; f++) lo = Math.min(lo, r.recipient.poses[f * POSE_STRIDE + POSE_ROOT_POS + 1]!);
  return lo;
}

/** The summary the hook keeps of a result that answers scenario `key`, shown `pageMs` after its request. */
export function summariseResult(key: string, r: ResponseResult, pageMs: number): ResultSummary {
  return {
    key,
    contact: r.contact,
    impactTime: r.impactTime,
    frameCount: r.frameCount,
    fps: r.fps,
    match: r.match ? { clip: r.match.clip, clipTime: r.match.clipTime, handoverTime: r.match.handoverTime, distance: r.match.distance } : null,
    alternatives: r.match ? r.match.alternatives.length : 0,
    transition: r.transition,
    recipientHash: hashBytes(r.recipient.poses),
    fell: r.quality?.fell ?? false,
    laterHits: (r.laterHits ?? []).length,
    lowestRoot: lowestRoot(r),
    warnings: r.warnings ?? [],
    pageMs,
    totalMs: r.timings.totalMs,
    simulations: r.simulations ? { fromFrame: r.simulations.sim1.fromFrame, sim1Frames: r.simulations.sim1.frameCount, sim2Frames: r.simulations.sim2.frameCount } : null,
  };
}
