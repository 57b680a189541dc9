/**
 * The search's top candidates beside the Figure 1 plot, in cost order (the search's window
 * distance, least first): clip, re-entry time, hand-over time and cost, the chosen match marked,
 * with the picked candidate's cost broken down by body group (position and orientation terms,
 * drawn as bars). The chosen match is not always the cheapest: the response passes over a
 * candidate that would walk into the attacker or come back against the blow (burst.ts
 * chooseMatch), and its row says so. Picking a row calls onPick; the page shows its ghost.
 */
import type { MatchCandidate } from '../core/response/types.ts';

export class CandidatesPanel {
  readonly element = document.createElement('div');
  private readonly table = document.createElement('table');
  private readonly breakdown = document.createElement('div');
  private candidates: MatchCandidate[] = [];
  private picked = -1;
  /** Index of the chosen match in the list shown, or -1. */
  private chosen = -1;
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

  /**
   * Shows the chosen match and its alternatives in cost order (a candidate listed twice, once),
   * the chosen one marked; clears any pick. `byAttacker`: the constraints that passed over a
   * cheaper candidate are the attacker's (a strike) rather than the blow's alone (a click's hit).
   */
  setCandidates(chosen: MatchCandidate | null, alternatives: MatchCandidate[], note = '', byAttacker = true): void {
    const list = orderByCost(chosen, alternatives);
    this.candidates = list;
    this.picked = -1;
    this.chosen = chosen ? list.indexOf(chosen) : -1;
    const why = byAttacker ? 'clears the attacker' : 'moves with the blow';
    const whyLong = byAttacker
      ? 'the cheaper candidates would walk into the attacker after the hand-over, or carry the body back against the blow'
      : 'the cheaper candidates would carry the body back against the blow';
    const rows: string[] = [
      '<tr><th>#</th><th>clip</th><th title="clip time where the motion re-enters motion capture, seconds">at s</th>' +
        '<th title="transition length after the impact, seconds">hand-over</th><th title="window distance D">cost</th></tr>',
    ];
    list.forEach((c, i) => {
      const mark = i !== this.chosen ? '' : i === 0
        ? '<span class="tag" title="the chosen match: the cheapest candidate">chosen</span>'
        : `<span class="tag" title="the chosen match, though ${i} cost${i > 1 ? '' : 's'} less: ${esc(whyLong)}">chosen: ${esc(why)}</span>`;
      rows.push(
        `<tr data-index="${i}" class="${i === this.chosen ? 'chosen' : ''}"><td>${i + 1}</td><td title="${esc(c.clip)}">${esc(shortClipName(c.clip))}${mark}</td>` +
          `<td>${c.clipTime.toFixed(2)}</td><td>${c.handoverTime.toFixed(2)}</td><td>${fmt(c.distance)}</td></tr>`,
      );
    });
    if (list.length === 0) rows.push(`<tr><td colspan="5" class="muted">${esc(note || 'no match yet')}</td></tr>`);
    this.table.innerHTML = rows.join('');
    this.showBreakdown(chosen, chosen ? 'chosen match' : '');
  }

  /** Picks candidate i (or none with -1) and reports it. */
  pick(i: number): void {
    this.picked = i >= 0 && i < this.candidates.length ? i : -1;
    for (const row of this.table.querySelectorAll('tr[data-index]')) {
      row.classList.toggle('picked', Number((row as HTMLElement).dataset.index) === this.picked);
    }
    const c = this.picked >= 0 ? this.candidates[this.picked]! : null;
    this.showBreakdown(c ?? this.candidates[this.chosen] ?? null, c ? `candidate ${this.picked + 1} (ghost shown)` : 'chosen match');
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

/**
 * The chosen match and its alternatives, each once (the same clip, re-entry and hand-over is one
 * candidate), least cost first; the chosen object itself is in the list. Ties keep the given order.
 */
export function orderByCost(chosen: MatchCandidate | null, alternatives: MatchCandidate[]): MatchCandidate[] {
  const out: MatchCandidate[] = chosen ? [chosen] : [];
  const same = (a: MatchCandidate, b: MatchCandidate) => a.clip === b.clip && a.clipTime === b.clipTime && a.handoverTime === b.handoverTime;
  for (const c of alternatives) if (!out.some((o) => same(o, c))) out.push(c);
  return out.map((c, i) => ({ c, i })).sort((a, b) => a.c.distance - b.c.distance || a.i - b.i).map((x) => x.c);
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
