/**
 * A min-heap of the search's pending work (search.ts): entries (lower bound, node of the feature
 * tree, node of the tree of hand-over starts). Parallel typed arrays that grow by doubling and are
 * reused across queries, so a query allocates only while the heap grows past its largest size so far.
 */
export class BoundHeap {
  key = new Float64Array(1024);
  node = new Int32Array(1024);
  starts = new Int32Array(1024);
  n = 0;

  clear(): void {
    this.n = 0;
  }

  push(key: number, node: number, starts: number): void {
    if (this.n === this.key.length) this.grow();
    let i = this.n++;
    while (i > 0) {
      const p = (i - 1) >> 1;
      if (this.key[p]! <= key) break;
      this.move(i, p);
      i = p;
    }
    this.set(i, key, node, starts);
  }

  /** Removes the smallest entry; read it first from key[0], node[0] and starts[0]. */
  pop(): void {
    const n = --this.n;
    if (n === 0) return;
    const K = this.key;
    const key = K[n]!, node = this.node[n]!, starts = this.starts[n]!;
    let i = 0;
    for (;;) {
      let c = 2 * i + 1;
      if (c >= n) break;
      if (c + 1 < n && K[c + 1]! < K[c]!) c++;
      if (K[c]! >= key) break;
      this.move(i, c);
      i = c;
    }
    this.set(i, key, node, starts);
  }

  private move(to: number, from: number): void {
    this.set(to, this.key[from]!, this.node[from]!, this.starts[from]!);
  }

  private set(i: number, key: number, node: number, starts: number): void {
    this.key[i] = key;
    this.node[i] = node;
    this.starts[i] = starts;
  }

  private grow(): void {
    const m = this.key.length * 2;
    const k = new Float64Array(m);
    k.set(this.key);
    this.key = k;
    const grown = (a: Int32Array<ArrayBuffer>): Int32Array<ArrayBuffer> => {
      const b = new Int32Array(m);
      b.set(a);
      return b;
    };
    this.node = grown(this.node);
    this.starts = grown(this.starts);
  }
}
