/**
 * The page's click hits (click-hit.ts) on the current strike: the hits in order, and the response
 * each one made (stage 0 is the strike's own result; stage k lands hits 1..k). A new click lands
 * on the stage shown at its frame: hits at or after that frame are dropped. A link's hits are
 * replayed the same way once the strike's result is in, and only the last stage is shown.
 *
 * Keys: a stage's key is the strike's scenario key (controls-state.ts scenarioKey, a JSON array)
 * with the hits' link values appended, so equal keys mean equal responses.
 */
import type { Clip } from '../core/motion/clip.ts';
import type { ImpulseScenario, ResponseResult } from '../core/response/types.ts';
import { composeHit, hitFromParam, hitToParam, impulseScenarioOf, type ClickHit } from './click-hit.ts';

export interface HitChainHost {
  /** Ask the responder for a hit's response, answering `key`. */
  request(key: string, hit: ImpulseScenario): void;
  /** The clips by name, the reaction delay and the friction (the strike's controls). */
  clips: Map<string, Clip>;
  delay(): number;
  friction(): number;
}

export class HitChain {
  /** The hits, in order (the last ones may still be computing). */
  private hits: ClickHit[] = [];
  /** stages[k]: the response after the first k hits; stages[0] the strike's. */
  private stages: ResponseResult[] = [];
  private baseKey = '';
  /** The stage being computed, or -1. */
  private computing = -1;

  constructor(private readonly host: HitChainHost) {}

  /** The hits of a link (every `hit` value of the query); messages for the ones that are unusable. */
  fromQuery(search: string): string[] {
    const problems: string[] = [];
    const q = new URLSearchParams(search.startsWith('?') ? search.slice(1) : search);
    this.hits = [];
    for (const raw of q.getAll('hit')) {
      try {
        const h = hitFromParam(raw);
        const last = this.hits[this.hits.length - 1];
        if (last && h.frame <= last.frame) throw new Error(`Burst.URL: hit=${raw}: each hit must land after the one before it`);
        this.hits.push(h);
      } catch (err) {
        problems.push(err instanceof Error ? err.message : String(err));
      }
    }
    return problems;
  }

  /** The link's part for the hits ('' without any), starting with '&'. */
  query(): string {
    return this.hits.map((h) => `&hit=${encodeURIComponent(hitToParam(h))}`).join('');
  }

  get count(): number {
    return this.hits.length;
  }

  /** A hit's response is being computed. */
  get pending(): boolean {
    return this.computing >= 0;
  }

  /** Forgets every hit (the strike changed). */
  clear(): void {
    this.hits = [];
    this.stages = [];
    this.computing = -1;
  }

  private keyOf(stage: number): string {
    if (stage === 0) return this.baseKey;
    return JSON.stringify([...(JSON.parse(this.baseKey) as unknown[]), this.hits.slice(0, stage).map(hitToParam).join(';')]);
  }

  /**
   * A result from the session for `key`. Returns what to show (the result and its key), or null
   * when it is a step of the chain that is not the last (its next hit has been requested) or a
   * result the chain no longer wants.
   */
  onResult(key: string, strikeKey: string, r: ResponseResult): { key: string; result: ResponseResult } | null {
    if (key === strikeKey) {
      this.baseKey = strikeKey;
      this.stages = [r];
      this.computing = -1;
      if (this.hits.length > 0 && r.frameCount > 0) {
        this.next(1);
        return null;
      }
      return { key, result: r };
    }
    const k = this.computing;
    if (k < 1 || key !== this.keyOf(k)) return null;
    this.stages[k] = composeHit(this.stages[k - 1]!, this.hits[k - 1]!, r);
    this.stages.length = k + 1;
    if (k < this.hits.length) {
      this.next(k + 1);
      return null;
    }
    this.computing = -1;
    return { key, result: this.stages[k]! };
  }

  /** A hit's request failed: the chain stops at the last stage it has, which is returned to show (null if none was pending). */
  failed(): { key: string; result: ResponseResult } | null {
    if (this.computing < 0) return null;
    const k = this.computing - 1;
    this.hits.length = k;
    this.stages.length = k + 1;
    this.computing = -1;
    return { key: this.keyOf(k), result: this.stages[k]! };
  }

  /**
   * A click's hit at frame `hit.frame` of the shown response: lands on the stage that frame
   * belongs to (dropping later hits) and asks for its response. False if there is no result to
   * land on yet.
   */
  add(hit: ClickHit): boolean {
    if (this.stages.length === 0 || this.computing >= 0) return false;
    let k = 0;
    while (k < this.hits.length && k + 1 < this.stages.length && this.hits[k]!.frame < hit.frame) k++;
    this.hits.length = k;
    this.stages.length = k + 1;
    this.hits.push(hit);
    this.next(k + 1);
    return true;
  }

  private next(stage: number): void {
    this.computing = stage;
    const base = this.stages[stage - 1]!;
    const h = this.host;
    h.request(this.keyOf(stage), impulseScenarioOf(base, this.hits[stage - 1]!, h.clips, h.delay(), h.friction()));
  }
}
