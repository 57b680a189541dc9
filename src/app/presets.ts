/**
 * One-click scenarios for a first visit: each sets the response controls (the others keep their
 * values) and recomputes once. What each shows is checked by the browser suite
 * (tests/e2e/presets.e2e.test.ts): the knockdown falls (its pelvis under a fall's height), the
 * hard hit takes the recipient lower than the stumble.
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
    // The shipped library has no fall, but it has the crawl: kicked hard in the side, a standing
    // walker falls flat and goes on on hands and knees. With a reaction library (burst import,
    // --library) hard hits find real falls and get-ups.
    id: 'knockdown', label: 'knockdown', title: 'a kick at 3x strength in a standing walker\'s right side: knocked flat, it goes on crawling (the shipped library has no falls; add your own reaction library for those)',
    controls: { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: -90, strength: 3, delay: 0.15, distance: 0, hold: true },
  },
  {
    id: 'hard', label: 'hard hit', title: 'a spin kick at 2.5x strength on a walker\'s left side: thrown aside, low, on its feet',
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
