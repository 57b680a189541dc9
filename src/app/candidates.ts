/**
 * The search's top candidates beside the Figure 1 plot: clip, re-entry time, hand-over time and
 * window distance, with the picked candidate's cost broken down by body group (position and
 * orientation terms, drawn as bars). Picking a row calls onPick; the page shows its ghost.
 */
import type { MatchCandidate } from '../core/response/types.ts';

export class CandidatesPanel {
  readonly element = document.createElement('div');
  private readonly table = document.createElement('table');
  private readonly breakdown = document.createElement('div');
  private candidates: MatchCandidate[] = [];
  private picked = -1;
  onPick: (c: MatchCandidate | null, index: number) => void = () => {};

  constructor() {
    this.element.id = 'candidates';
    const title = document.createElement('div');
    title.className = 'panel-title';
    title.textContent = 'search: top candidates';
    this.breakdown.className = 'breakdown';
    this.element.append(title, this.table, this.breakdown);
    this.table.addEventListener('click', (e) => {
      const row = (e.target as HTMLElement).closest('tr[data-index]') as HTMLElement | null;
      if (!row) return;
      const i = Number(row.dataset.index);
      this.pick(i === this.picked ? -1 : i);
    });
  }

  /** Shows the chosen match first, then its alternatives; clears any pick. */
  setCandidates(list: MatchCandidate[], note = ''): void {
    this.candidates = list;
    this.picked = -1;
    const rows: string[] = [
      '<tr><th>#</th><th>clip</th><th title="clip time where the motion re-enters motion capture, seconds">at s</th>' +
        '<th title="transition length after the impact, seconds">hand-over</th><th title="window distance D">cost</th></tr>',
    ];
    list.forEach((c, i) => {
      rows.push(
        `<tr data-index="${i}" class="${i === 0 ? 'chosen' : ''}"><td>${i + 1}</td><td title="${esc(c.clip)}">${esc(shortClipName(c.clip))}</td>` +
          `<td>${c.clipTime.toFixed(2)}</td><td>${c.handoverTime.toFixed(2)}</td><td>${fmt(c.distance)}</td></tr>`,
      );
    });
    if (list.length === 0) rows.push(`<tr><td colspan="5" class="muted">${esc(note || 'no match yet')}</td></tr>`);
    this.table.innerHTML = rows.join('');
    this.showBreakdown(list[0] ?? null, list.length ? 'chosen match' : '');
  }

  /** Picks candidate i (or none with -1) and reports it. */
  pick(i: number): void {
    this.picked = i >= 0 && i < this.candidates.length ? i : -1;
    for (const row of this.table.querySelectorAll('tr[data-index]')) {
      row.classList.toggle('picked', Number((row as HTMLElement).dataset.index) === this.picked);
    }
    const c = this.picked >= 0 ? this.candidates[this.picked]! : null;
    this.showBreakdown(c ?? this.candidates[0] ?? null, c ? `candidate ${this.picked + 1} (ghost shown)` : 'chosen match');
    this.onPick(c, this.picked);
  }

  get pickedIndex(): number {
    return this.picked;
  }

  private showBreakdown(c: MatchCandidate | null, label: string): void {
    if (!c) {
      this.breakdown.innerHTML = '';
      return;
    }
    const groups = Object.entries(c.breakdown);
    let max = 1e-12;
    for (const [, g] of groups) max = Math.max(max, g.position, g.orientation);
    const bars = groups
      .map(([name, g]) =>
        `<div class="bar-row"><span class="g">${esc(name)}</span>` +
        `<span class="bar pos" style="width:${((g.position / max) * 60).toFixed(1)}px" title="position ${fmt(g.position)}"></span>` +
        `<span class="bar ori" style="width:${((g.orientation / max) * 60).toFixed(1)}px" title="orientation ${fmt(g.orientation)}"></span>` +
        `<span class="v">${fmt(g.position)} / ${fmt(g.orientation)}</span></div>`,
      )
      .join('');
    this.breakdown.innerHTML =
      `<div class="muted">${esc(label)}: cost by group</div>` +
      `<div class="muted"><span class="key pos"></span>position <span class="key ori"></span>orientation</div>${bars}`;
  }
}

/** A clip name without the shipped library's common "humanoid3d_" prefix, for narrow columns. */
export function shortClipName(name: string): string {
  return name.replace(/^humanoid3d_/, '');
}

function fmt(v: number): string {
  return Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(2);
}

function esc(s: string): string {
  return s.replace(/[&<>"]/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[ch]!);
}
