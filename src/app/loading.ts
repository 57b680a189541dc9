/**
 * The loading screen: index.html paints it (with inline CSS) before any script runs; this drives
 * its four steps (the page code and 3D view, the motion library, the physics module and search
 * database, the first response) and fades it out once the fight can be shown.
 */
export type LoadingStep = 'module' | 'library' | 'database' | 'response';
export type StepState = 'pending' | 'active' | 'done' | 'failed';

export const LOADING_STEPS: readonly LoadingStep[] = ['module', 'library', 'database', 'response'];

export class LoadingScreen {
  /** Each step's state, and the steps in the order they finished (done or failed). */
  readonly state: { steps: Record<LoadingStep, StepState>; finished: LoadingStep[]; shown: boolean } = {
    steps: { module: 'active', library: 'pending', database: 'pending', response: 'pending' },
    finished: [],
    shown: true,
  };
  private readonly root: HTMLElement | null;
  private readonly t0 = performance.now();

  constructor() {
    this.root = document.getElementById('loading');
    if (!this.root) this.state.shown = false;
  }

  /** Sets a step's state, with an optional note (a count, a time or why it failed). */
  set(step: LoadingStep, state: StepState, note = ''): void {
    if (this.state.steps[step] === state) return;
    this.state.steps[step] = state;
    if (state === 'done' || state === 'failed') this.state.finished.push(step);
    const li = this.root?.querySelector(`li[data-step="${step}"]`);
    if (!li) return;
    li.className = state;
    const n = li.querySelector('.note');
    if (n) n.textContent = note || (state === 'done' ? `${((performance.now() - this.t0) / 1000).toFixed(1)} s` : '');
  }

  /** Marks `step` done and the next one active. */
  advance(step: LoadingStep, note = ''): void {
    this.set(step, 'done', note);
    const next = LOADING_STEPS[LOADING_STEPS.indexOf(step) + 1];
    if (next && this.state.steps[next] === 'pending') this.set(next, 'active');
  }

  /** Fades the screen out (after `delayMs`, so a failure can be read) and removes it. */
  finish(delayMs = 0): void {
    const root = this.root;
    if (!root || !this.state.shown) return;
    this.state.shown = false;
    setTimeout(() => {
      root.classList.add('done');
      setTimeout(() => root.remove(), 450);
    }, delayMs);
  }
}
