/**
 * A simulation pass's rates: the physics' fixed step, the record and display rate, and the
 * controller's update rate (passes.ts re-exports them).
 */

/** The simulation's fixed step, seconds: the paper's 0.5 ms, as 1/2040 s so that 1/60 s is exactly 34 substeps. */
export const SIM_DT = 1 / 2040;
/** Display and record rate, Hz. */
export const RECORD_RATE = 60;
/** Controller target updates per recorded frame (120 Hz). */
export const TICKS_PER_FRAME = 2;
export const SUBSTEPS_PER_TICK = Math.round(1 / (SIM_DT * RECORD_RATE * TICKS_PER_FRAME)); // 17
export const CONTROL_RATE = RECORD_RATE * TICKS_PER_FRAME;
