/**
 * One-click scenarios for a first visit: each sets the response controls (the others keep their
 * values) and recomputes once. What each shows is checked by the browser suite
 * (tests/e2e/presets.e2e.test.ts): the hard hit takes the recipient lower than the stumble, the hit from behind
 * lands on the recipient's back.
 */
import type { Controls } from './controls-state.ts';

export interface Preset {
  id: string;
  label: string;
  title: string;
  controls: Pick<Controls, 'attackerClip' | 'recipientClip' | 'facingDeg' | 'strength' | 'delay' | 'distance' | 'hold'>;
}

export const PRESETS: readonly Preset[] = [
  {
    // Not called a knockdown: the shipped library has no fall to return to (its only clips on the
    // floor are get-ups, rolls and a crawl), so a hit this hard throws the walker aside and low,
    // but on its feet. With a reaction library (burst import, --library) the same hit falls.
    id: 'knockdown', label: 'hard hit', title: 'a spin kick at 2.5x strength on a walker\'s left side: thrown aside, low (the shipped library has no falls; add your own reaction library for those)',
    controls: { attackerClip: 'humanoid3d_spinkick', recipientClip: 'humanoid3d_walk', facingDeg: 90, strength: 2.5, delay: 0.15, distance: 0, hold: false },
  },
  {
    id: 'stumble', label: 'stumble', title: 'a kick on a walker\'s left side: it stumbles away and stays up',
    controls: { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: 90, strength: 1, delay: 0.15, distance: 0, hold: false },
  },
  {
    id: 'behind', label: 'hit from behind', title: 'a kick at 1.5x strength in a walker\'s back',
    controls: { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: 180, strength: 1.5, delay: 0.15, distance: 0, hold: false },
  },
];

/** The preset buttons, in a row; `apply` is called with the preset clicked. */
export function presetBar(apply: (p: Preset) => void): HTMLElement {
  const bar = document.createElement('div');
  bar.id = 'presets';
  const label = document.createElement('span');
  label.className = 'muted';
  label.textContent = 'try: ';
  bar.append(label);
  for (const p of PRESETS) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = p.label;
    b.title = p.title;
    b.dataset.preset = p.id;
    b.addEventListener('click', () => apply(p));
    bar.append(b);
  }
  return bar;
}
