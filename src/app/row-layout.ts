/**
 * Where the Figure 2 row stands: one slot per facing (every 45 degrees), ROW_SPACING metres apart
 * along world X, ROW_BEHIND metres behind (towards -Z of) the main fight's centre.
 */
export const ROW_FACINGS_DEG: readonly number[] = [0, 45, 90, 135, 180, -135, -90, -45];
export const ROW_SPACING = 2.6;
export const ROW_BEHIND = 6.5;

/** The row's centre on the ground (x, z, metres) and its half-width, for a fight centred at (x, z). */
export function rowExtent(x: number, z: number): { x: number; z: number; radius: number } {
  return { x, z: z - ROW_BEHIND, radius: (ROW_SPACING * ROW_FACINGS_DEG.length) / 2 };
}

/** Ground position (x, z) of slot k for a row centred at (cx, cz). */
export function slotPosition(k: number, cx: number, cz: number): [number, number] {
  return [cx + (k - (ROW_FACINGS_DEG.length - 1) / 2) * ROW_SPACING, cz];
}
