/**
 * What the search's lower bounds (feature-index.ts) give up for rounding, so that none can ever
 * prune the true best. Nothing here allocates.
 */

/**
 * Slack (weighted metres) taken off every lower bound, so that rounding can never prune the true
 * best: float64 rounding through acos near 1 (~4e-8 rad a term) and the kernel's polynomial acos
 * (within 4.4e-8 rad, window.ts) let a computed D fall short of the exact one (which the bounds
 * bound) by at most about 1e-7 rad per unit of orientation weight. boundSlack gives
 * BOUND_SLACK plus 1e-6 per unit of the largest orientation-weight sum, far below any meaningful
 * difference between matches.
 */
export const BOUND_SLACK = 1e-5;

/** The slack for a query's weight tables (weights.ts) and window-weight ratio. */
export function boundSlack(body: Float64Array, ratio: number): number {
  let most = 0;
  for (let k = 0; k < 4; k++) {
    let sum = 0;
    for (let b = 16; b < 32; b++) sum += body[k * 32 + b]!;
    if (sum > most) most = sum;
  }
  return BOUND_SLACK + 1e-6 * most * Math.max(1, ratio);
}
