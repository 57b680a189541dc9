/**
 * The Figure 2 strip's facings, degrees, in cell order (render/facing-row.ts draws them, the page's
 * figure2-strip.ts labels them).
 */
export const ROW_FACINGS_DEG: readonly number[] = [0, 45, 90, 135, 180, -135, -90, -45];
