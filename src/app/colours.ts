/**
 * The page's colours, shared by the 3D view (render worker) and the 2D panels: the paper's Figure 1
 * segment colours (index = SEGMENT value: blue before the impact, red for the transition, green
 * after), the two simulation passes, a neutral attacker and the picked candidate's ghost. 0xRRGGBB.
 */
export const SEGMENT_COLOURS: readonly number[] = [0x3f7fe0, 0xe0463c, 0x3fbf5a];
export const ATTACKER_COLOUR = 0xb9b2a6;
export const GHOST_COLOUR = 0xffd34d;
/**
 * The first burst's two physics passes, as the Figure 1 plot draws their waist heights and the 3D
 * view their ghosts: simulation 1 (the naive, ragdoll-like pass the search compares; orange) and
 * simulation 2 (the active response; violet).
 */
export const SIM1_COLOUR = 0xf0a640;
export const SIM2_COLOUR = 0xc77dff;

/** CSS "#rrggbb" for a 0xRRGGBB colour. */
export function cssColour(hex: number): string {
  return '#' + hex.toString(16).padStart(6, '0');
}
