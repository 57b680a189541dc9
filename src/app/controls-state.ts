/**
 * The page's controls, their ranges and units, and their round trip through the URL's query string
 * (so that a link reproduces a response exactly). Degrees only here, at the user's edge; the
 * scenario handed to the responder carries the same numbers (Scenario.facingDeg is degrees too).
 */
import type { Scenario } from '../core/response/types.ts';

export interface Controls {
  /** Recipient facing relative to the attacker, degrees (0 faces the attacker, 90 shows its left side). */
  facingDeg: number;
  /** Reaction delay before the active response, seconds. */
  delay: number;
  /** Ground friction (Coulomb mu) of the second simulation pass. */
  friction: number;
  attackerClip: string;
  recipientClip: string;
  /** Root-to-root distance at the start, metres; 0 means automatic (the strike lands on the trunk). */
  distance: number;
  /** Strike strength: a factor on the striking limb's mass (the blow's momentum), the clip played as captured. */
  strength: number;
  /** The recipient holds its first pose (stands still) instead of playing its clip on. */
  hold: boolean;
  /** The size of a click's hit on the recipient (click-hit.ts), N s, along the view direction. */
  hitImpulse: number;
  /** Playback speed (1 = real time, below 1 = slow motion); display only. */
  speed: number;
  loop: boolean;
  /** Show the Figure 2 row (and compute it in the background); display only. */
  showRow: boolean;
  /** Ghosts of the recipient as simulation 1 (the naive pass) and simulation 2 (the active pass) moved it, from the impact to the end of each pass; display only. */
  showSim1: boolean;
  showSim2: boolean;
}

/** Numeric controls: URL key, range, step and unit (the unit is shown beside each slider). */
export const NUMERIC: Record<'facingDeg' | 'delay' | 'friction' | 'distance' | 'strength' | 'hitImpulse' | 'speed',
  { key: string; min: number; max: number; step: number; unit: string; label: string }> = {
  facingDeg: { key: 'facing', min: -180, max: 180, step: 1, unit: 'deg', label: 'facing' },
  delay: { key: 'delay', min: 0, max: 0.5, step: 0.01, unit: 's', label: 'reaction delay' },
  friction: { key: 'friction', min: 0, max: 1.5, step: 0.05, unit: 'mu', label: 'friction (pass 2)' },
  distance: { key: 'distance', min: 0, max: 3, step: 0.01, unit: 'm', label: 'distance (0 = auto)' },
  strength: { key: 'strength', min: 0.5, max: 3, step: 0.05, unit: 'x', label: 'strike strength (limb mass)' },
  hitImpulse: { key: 'impulse', min: 10, max: 300, step: 5, unit: 'N s', label: 'click hit' },
  speed: { key: 'speed', min: 0.05, max: 1, step: 0.05, unit: 'x', label: 'playback speed' },
};

export const DEFAULT_CONTROLS: Controls = {
  facingDeg: 0,
  delay: 0.15,
  friction: 0.5,
  attackerClip: 'humanoid3d_kick',
  recipientClip: 'humanoid3d_walk',
  distance: 0,
  strength: 1,
  hold: false,
  hitImpulse: 80,
  speed: 1,
  loop: true,
  showRow: true,
  showSim1: false,
  showSim2: false,
};

/** The controls that change the response (the others only change playback). */
export const RESPONSE_KEYS: readonly (keyof Controls)[] = [
  'facingDeg', 'delay', 'friction', 'attackerClip', 'recipientClip', 'distance', 'strength', 'hold',
];

/** The scenario these controls describe. */
export function scenarioOf(c: Controls): Scenario {
  const s: Scenario = {
    attackerClip: c.attackerClip,
    recipientClip: c.recipientClip,
    facingDeg: c.facingDeg,
    delay: c.delay,
    friction: c.friction,
    strength: c.strength,
    recipientHold: c.hold,
  };
  if (c.distance > 0) s.distance = c.distance;
  return s;
}

/** A stable key of the response-changing controls: equal keys, equal responses. */
export function scenarioKey(c: Controls): string {
  return JSON.stringify(RESPONSE_KEYS.map((k) => c[k]));
}

/** The query string (without '?') for `c`: every control, numbers as typed, so a link is exact. */
export function controlsToQuery(c: Controls): string {
  const q = new URLSearchParams();
  for (const name of Object.keys(NUMERIC) as (keyof typeof NUMERIC)[]) q.set(NUMERIC[name].key, String(c[name]));
  q.set('attacker', c.attackerClip);
  q.set('recipient', c.recipientClip);
  q.set('hold', c.hold ? '1' : '0');
  q.set('loop', c.loop ? '1' : '0');
  q.set('row', c.showRow ? '1' : '0');
  q.set('sim1', c.showSim1 ? '1' : '0');
  q.set('sim2', c.showSim2 ? '1' : '0');
  return q.toString();
}

/**
 * Reads controls from a query string over `base`. Returns the controls and one message per value
 * that was present but unusable (out of range or not a number); those keep the base value.
 */
export function controlsFromQuery(search: string, base: Controls): { controls: Controls; problems: string[] } {
  const q = new URLSearchParams(search.startsWith('?') ? search.slice(1) : search);
  const c: Controls = { ...base };
  const problems: string[] = [];
  for (const name of Object.keys(NUMERIC) as (keyof typeof NUMERIC)[]) {
    const spec = NUMERIC[name];
    const raw = q.get(spec.key);
    if (raw === null) continue;
    const v = Number(raw);
    if (raw.trim() === '' || !Number.isFinite(v)) {
      problems.push(`Burst.URL: ${spec.key}=${raw}: not a number`);
    } else if (v < spec.min || v > spec.max) {
      problems.push(`Burst.URL: ${spec.key}=${raw}: outside [${spec.min}, ${spec.max}] ${spec.unit}`);
    } else {
      c[name] = v;
    }
  }
  const attacker = q.get('attacker');
  if (attacker) c.attackerClip = attacker;
  const recipient = q.get('recipient');
  if (recipient) c.recipientClip = recipient;
  const hold = q.get('hold');
  if (hold !== null) c.hold = hold !== '0' && hold !== 'false';
  const loop = q.get('loop');
  if (loop !== null) c.loop = loop !== '0' && loop !== 'false';
  const flag = (key: string): boolean | null => {
    const v = q.get(key);
    return v === null ? null : v !== '0' && v !== 'false';
  };
  c.showRow = flag('row') ?? c.showRow;
  c.showSim1 = flag('sim1') ?? c.showSim1;
  c.showSim2 = flag('sim2') ?? c.showSim2;
  return { controls: c, problems };
}
