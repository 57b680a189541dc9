/**
 * The best few matches found so far, as parallel typed arrays sorted by cost: (cost, library
 * frame, hand-over start index). Two entries in the same clip closer than `separation` frames are
 * one answer (the better stays), so the list holds distinct clips or well-separated times. The
 * cut-off, the cost a candidate must not exceed to matter, is the worst entry's cost once the list
 * is full, and never more than `band` times the best's. Ties rank by earlier frame, then earlier
 * start, so the fast search and the brute force agree. Nothing here allocates after reset.
 */
export class BestFew {
  cost = new Float64Array(0);
  frame = new Int32Array(0);
  start = new Int32Array(0);
  n = 0;
  private cap = 0;
  private separation = 0;
  private band = 1;
  private clipOf: Int32Array = new Int32Array(0);

  /** Empties the list for `cap` entries; `clipOf` maps a library frame to its clip. */
  reset(cap: number, separationFrames: number, band: number, clipOf: Int32Array): void {
    if (this.cost.length < cap) {
      this.cost = new Float64Array(cap);
      this.frame = new Int32Array(cap);
      this.start = new Int32Array(cap);
    }
    this.cap = cap;
    this.n = 0;
    this.separation = separationFrames;
    this.band = band;
    this.clipOf = clipOf;
  }

  /** The cost above which a candidate cannot enter the list. */
  cutoff(): number {
    let c = this.n < this.cap ? Infinity : this.cost[this.n - 1]!;
    if (this.n > 0) {
      const b = this.cost[0]! * this.band;
      if (b < c) c = b;
    }
    return c;
  }

  /** True when (cost, frame, start) ranks before entry j. */
  private before(cost: number, frame: number, start: number, j: number): boolean {
    const c = this.cost[j]!;
    if (cost !== c) return cost < c;
    const f = this.frame[j]!;
    if (frame !== f) return frame < f;
    return start < this.start[j]!;
  }

  private near(frame: number, clip: number, j: number): boolean {
    const fj = this.frame[j]!;
    return this.clipOf[fj] === clip && Math.abs(fj - frame) < this.separation;
  }

  offer(cost: number, frame: number, start: number): void {
    const clip = this.clipOf[frame]!;
    let n = this.n;
    for (let j = 0; j < n; j++) if (this.near(frame, clip, j) && !this.before(cost, frame, start, j)) return;
    // Drop the entries this one supersedes.
    let k = 0;
    for (let j = 0; j < n; j++) {
      if (this.near(frame, clip, j)) continue;
      this.cost[k] = this.cost[j]!;
      this.frame[k] = this.frame[j]!;
      this.start[k] = this.start[j]!;
      k++;
    }
    n = k;
    if (n === this.cap) {
      if (!this.before(cost, frame, start, n - 1)) {
        this.n = n;
        return;
      }
      n--;
    }
    let i = n;
    while (i > 0 && this.before(cost, frame, start, i - 1)) {
      this.cost[i] = this.cost[i - 1]!;
      this.frame[i] = this.frame[i - 1]!;
      this.start[i] = this.start[i - 1]!;
      i--;
    }
    this.cost[i] = cost;
    this.frame[i] = frame;
    this.start[i] = start;
    this.n = n + 1;
  }

  /** How many entries are within the band of the best (the ones a result reports). */
  reported(): number {
    const limit = this.cost[0]! * this.band;
    let j = 1;
    while (j < this.n && this.cost[j]! <= limit) j++;
    return Math.min(j, this.n);
  }
}
