/**
 * Checks a responder's tuning (ResponseOptions, partial) against documented ranges before anything
 * runs: a value out of range is refused with a message naming the field and the value, never run
 * (`search.latest: 1e3` made one response cost 17 s and 600 MB).
 *
 * The ranges, inclusive unless marked (units as in ResponseOptions, options.ts):
 *
 * | field                      | range                 | default |
 * |----------------------------|-----------------------|---------|
 * | kp                         | > 0 to 1e5 s^-2       | 600     |
 * | kv                         | > 0 to 1e4 s^-1       | 50      |
 * | holdScale                  | 0 to 10               | 0.5     |
 * | legGainScale               | > 0 to 100            | 5       |
 * | attackerKp                 | > 0 to 1e5 s^-2       | 1500    |
 * | attackerKv                 | > 0 to 1e4 s^-1       | 80      |
 * | attackerRootOmega          | > 0 to 100 rad/s      | 15      |
 * | attackerRootZeta           | 0 to 10               | 1       |
 * | attackerSimTime            | 0 to 5 s              | 0.5     |
 * | attackerSimAfterStrike     | 0 to 5 s              | 0.3     |
 * | attackerLeaveAfterContact  | 0 to 5 s              | 0.05    |
 * | coarseAfter                | 0 to 10 s, or Infinity (never) | 0 |
 * | coarseStepsPerFrame        | even, 4 to 68         | 6       |
 * | attackerFollowTime         | 0 to 2 s              | 4/30    |
 * | attackerBlendTime          | 0 to 2 s              | 0.25    |
 * | afterTime                  | 0 to 10 s             | 2       |
 * | sim1FrictionRatio          | 0 to 10               | 2       |
 * | minActiveTime              | 0 to 2 s              | 0.15    |
 * | impulseLead                | 0 to 0.5 s            | 0       |
 * | maxHandoverTurn            | 0 to 4 rad            | 0.8     |
 * | reachWeight                | 0 to 1e3              | 20      |
 * | reachTolerance             | 0 to 10               | 0.25    |
 * | reachCarry                 | 0 to 10 s             | 1.5     |
 * | reachStanceSpeed           | 0 to 5 m/s            | 0.3     |
 * | maxBlowReach               | 0 to 10 m             | 2       |
 * | maxCharacterOverlap        | 0 to 0.5 m            | 0.01    |
 * | pushMargin                 | 0 to 5 m              | 0.03    |
 * | maxMove                    | 0 to 2 m              | 1       |
 * | contactHold                | 0 to 1                | 0.5     |
 * | maxBursts                  | whole number 1 to 8   | 4       |
 * | nextHitGap                 | 0 to 5 s              | 0.1     |
 * | nextHitSpeed               | 0 to 100 m/s          | 1.5     |
 * | search.earliest            | 0 to 2 s, at most search.latest | 0.1 |
 * | search.latest              | > 0 to 2 s            | 1.0     |
 * | search.contactLimit        | 0 to 2 s              | 0.25    |
 * | search.alternatives        | whole number 0 to 32  | 10 (the response's) |
 * | search.separation          | 0 to 10 s             | 0.5     |
 * | search.alternativeBand     | 1 to 10               | 3 (the response's) |
 * | search.weights.position, .orientation | BODY_COUNT numbers, each 0 to 1e6 | weights.ts |
 * | search.weights.supportPosition, .supportOrientation | 0 to 1e6 | weights.ts |
 * | search.weights.window      | null, or numbers each 0 to 1e6 (one per window frame) | null |
 *
 * The time bounds keep a response's simulation, search and memory within a stated budget: the
 * latest hand-over decides how long simulation 1 runs and how many windows the search compares.
 * Unknown field names are refused too (a misspelt option would otherwise be silently ignored).
 */
import { BODY_COUNT } from '../character/layout.ts';
import { DEFAULT_SEARCH_OPTIONS, type SearchOptions } from '../search/query.ts';
import type { SearchWeights } from '../search/weights.ts';
import type { ResponseOptions } from './options.ts';

const E = 'Burst.Respond: options';

interface Range {
  lo: number;
  hi: number;
  /** The low bound itself is refused (a gain of 0). */
  above?: boolean;
  integer?: boolean;
  /** Even whole numbers only (coarseStepsPerFrame: a control tick takes half). */
  even?: boolean;
  /** Infinity is allowed as well (coarseAfter: never). */
  infinite?: boolean;
  unit: string;
}

const r = (lo: number, hi: number, unit: string, more: Partial<Range> = {}): Range => ({ lo, hi, unit, ...more });

/** The range of every numeric ResponseOptions field (the type check makes a new field need one). */
export const RESPONSE_OPTION_RANGES: Readonly<Record<Exclude<keyof ResponseOptions, 'search'>, Range>> = {
  kp: r(0, 1e5, 's^-2', { above: true }),
  kv: r(0, 1e4, 's^-1', { above: true }),
  holdScale: r(0, 10, ''),
  legGainScale: r(0, 100, '', { above: true }),
  attackerKp: r(0, 1e5, 's^-2', { above: true }),
  attackerKv: r(0, 1e4, 's^-1', { above: true }),
  attackerRootOmega: r(0, 100, 'rad/s', { above: true }),
  attackerRootZeta: r(0, 10, ''),
  attackerSimTime: r(0, 5, 's'),
  attackerSimAfterStrike: r(0, 5, 's'),
  attackerLeaveAfterContact: r(0, 5, 's'),
  coarseAfter: r(0, 10, 's', { infinite: true }),
  coarseStepsPerFrame: r(4, 68, '', { integer: true, even: true }),
  attackerFollowTime: r(0, 2, 's'),
  attackerBlendTime: r(0, 2, 's'),
  afterTime: r(0, 10, 's'),
  sim1FrictionRatio: r(0, 10, ''),
  minActiveTime: r(0, 2, 's'),
  impulseLead: r(0, 0.5, 's'),
  maxHandoverTurn: r(0, 4, 'rad'),
  reachWeight: r(0, 1e3, ''),
  reachTolerance: r(0, 10, ''),
  reachCarry: r(0, 10, 's'),
  reachStanceSpeed: r(0, 5, 'm/s'),
  maxBlowReach: r(0, 10, 'm'),
  maxCharacterOverlap: r(0, 0.5, 'm'),
  pushMargin: r(0, 5, 'm'),
  maxMove: r(0, 2, 'm'),
  contactHold: r(0, 1, ''),
  maxBursts: r(1, 8, '', { integer: true }),
  nextHitGap: r(0, 5, 's'),
  nextHitSpeed: r(0, 100, 'm/s'),
};

/** The range of every numeric SearchOptions field the response passes to the search. */
export const SEARCH_OPTION_RANGES: Readonly<Record<Exclude<keyof SearchOptions, 'weights'>, Range>> = {
  earliest: r(0, 2, 's'),
  latest: r(0, 2, 's', { above: true }),
  contactLimit: r(0, 2, 's'),
  alternatives: r(0, 32, '', { integer: true }),
  separation: r(0, 10, 's'),
  alternativeBand: r(1, 10, ''),
};

const MAX_WEIGHT = 1e6;
const WEIGHT_KEYS: readonly (keyof SearchWeights)[] = ['position', 'orientation', 'supportPosition', 'supportOrientation', 'window'];

const shown = (v: unknown): string => {
  let t: string;
  if (typeof v === 'number' || typeof v === 'bigint' || typeof v === 'boolean' || v === null || v === undefined) t = String(v);
  else if (typeof v === 'string') t = JSON.stringify(v);
  else if (Array.isArray(v)) t = `an array of ${v.length}`;
  else t = `a ${typeof v}`;
  return t.length <= 80 ? t : `${t.slice(0, 80)}...`;
};
const shownKey = (k: string) => (k.length <= 80 ? k : `${k.slice(0, 80)}... (${k.length} characters)`);

function describe(g: Range): string {
  const lo = g.above ? `more than ${g.lo}` : `${g.lo}`;
  const kind = g.even ? 'an even whole number' : g.integer ? 'a whole number' : 'a number';
  const unit = g.unit ? ` ${g.unit}` : '';
  return `${kind} from ${lo} to ${g.hi}${unit}${g.infinite ? ', or Infinity' : ''}`;
}

function checkRange(name: string, v: unknown, g: Range): void {
  const ok =
    typeof v === 'number' &&
    ((g.infinite && v === Infinity) ||
      (Number.isFinite(v) && (g.above ? v > g.lo : v >= g.lo) && v <= g.hi && (!g.integer || Number.isInteger(v)) && (!g.even || v % 2 === 0)));
  if (!ok) throw new Error(`${E}: ${name}: expected ${describe(g)}, got ${shown(v)}`);
}

function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function checkKnown(where: string, o: Record<string, unknown>, known: readonly string[]): void {
  for (const k of Object.keys(o)) {
    if (!known.includes(k)) throw new Error(`${E}: ${where}unknown option "${shownKey(k)}" (known: ${known.join(', ')})`);
  }
}

function checkWeightList(name: string, v: unknown, length: number | null): void {
  const isList = Array.isArray(v) || ArrayBuffer.isView(v);
  const list = v as ArrayLike<unknown>;
  if (!isList || (length !== null && list.length !== length) || list.length > 10_000) {
    throw new Error(`${E}: ${name}: expected ${length ?? 'a list of'} numbers${length !== null ? '' : ' (one per window frame)'}, got ${shown(v)}`);
  }
  for (let i = 0; i < list.length; i++) checkRange(`${name}[${i}]`, list[i], r(0, MAX_WEIGHT, ''));
}

function checkWeights(w: unknown): void {
  if (!isRecord(w)) throw new Error(`${E}: search.weights: expected an object of weights, got ${shown(w)}`);
  checkKnown('search.weights: ', w, WEIGHT_KEYS);
  if (w.position !== undefined) checkWeightList('search.weights.position', w.position, BODY_COUNT);
  if (w.orientation !== undefined) checkWeightList('search.weights.orientation', w.orientation, BODY_COUNT);
  if (w.supportPosition !== undefined) checkRange('search.weights.supportPosition', w.supportPosition, r(0, MAX_WEIGHT, 'per metre'));
  if (w.supportOrientation !== undefined) checkRange('search.weights.supportOrientation', w.supportOrientation, r(0, MAX_WEIGHT, 'per radian'));
  if (w.window !== undefined && w.window !== null) checkWeightList('search.weights.window', w.window, null);
}

/**
 * Checks a ResponseOptions partial (ResponderConfig.options) against the ranges above; undefined
 * fields take their defaults and are not checked. Throws `Burst.Respond: options: FIELD: expected
 * ..., got VALUE`.
 */
export function validateResponseOptions(options: unknown): void {
  if (options === undefined) return;
  if (!isRecord(options)) throw new Error(`${E}: expected an object of ResponseOptions fields, got ${shown(options)}`);
  const known = [...Object.keys(RESPONSE_OPTION_RANGES), 'search'];
  checkKnown('', options, known);
  for (const [k, g] of Object.entries(RESPONSE_OPTION_RANGES) as [string, Range][]) {
    if (options[k] !== undefined) checkRange(k, options[k], g);
  }
  const s = options.search;
  if (s === undefined) return;
  if (!isRecord(s)) throw new Error(`${E}: search: expected an object of SearchOptions fields, got ${shown(s)}`);
  checkKnown('search: ', s, [...Object.keys(SEARCH_OPTION_RANGES), 'weights']);
  for (const [k, g] of Object.entries(SEARCH_OPTION_RANGES) as [string, Range][]) {
    if (s[k] !== undefined) checkRange(`search.${k}`, s[k], g);
  }
  const earliest = (s.earliest as number | undefined) ?? DEFAULT_SEARCH_OPTIONS.earliest;
  const latest = (s.latest as number | undefined) ?? DEFAULT_SEARCH_OPTIONS.latest;
  if (earliest > latest) throw new Error(`${E}: search.earliest (${earliest} s) is after search.latest (${latest} s)`);
  if (s.weights !== undefined) checkWeights(s.weights);
}
