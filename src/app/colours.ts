/**
 * The page's colours, shared by the 3D view (render worker) and the 2D panels: the paper's Figure 1
 * segment colours (index = SEGMENT value: blue before the impact, red for the transition, green
 * after) and a neutral attacker. 0xRRGGBB.
 */
export const SEGMENT_COLOURS: readonly number[] = [0x3f7fe0, 0xe0463c, 0x3fbf5a];
export const ATTACKER_COLOUR = 0xb9b2a6;
export const GHOST_COLOUR = 0xffd34d;

/** CSS "#rrggbb" for a 0xRRGGBB colour. */
export function cssColour(hex: number): string {
  return '#' + hex.toString(16).padStart(6, '0');
}
