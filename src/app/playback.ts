/**
 * Playback of the current result: scene time in seconds, play and pause, step one display frame,
 * scrub, slow motion (speed below 1) and loop. Pure state, advanced by the render loop with the
 * wall time that passed, so 1x is real time whatever the render rate (the renderer interpolates
 * between result frames, sampling.ts).
 */

/** The longest wall-time step taken at once, seconds: a longer gap (a hidden tab) is a pause, not a jump. */
export const MAX_STEP = 1;

export class Playback {
  /** Scene time, seconds, in [0, duration]. */
  time = 0;
  /** Length of the current result, seconds. */
  duration = 0;
  /** Display frame rate of the current result, frames per second (the step size). */
  fps = 30;
  playing = true;
  /** Multiplier of real time; 0.25 is quarter-speed slow motion. */
  speed = 1;
  loop = true;
  /** Scene seconds played so far, over every loop (a test reads the clock's rate from it). */
  played = 0;

  /** Advances by dt seconds of real time (at most MAX_STEP). */
  advance(dt: number): void {
    if (!this.playing || this.duration <= 0) return;
    const step = Math.min(Math.max(dt, 0), MAX_STEP) * this.speed;
    this.played += step;
    let t = this.time + step;
    if (t > this.duration) {
      if (this.loop) t = t % this.duration;
      else {
        t = this.duration;
        this.playing = false;
      }
    }
    this.time = t;
  }

  /** Steps `frames` display frames (negative steps back) and pauses. */
  step(frames: number): void {
    this.playing = false;
    const f = Math.round(this.time * this.fps) + frames;
    this.seek(f / this.fps);
  }

  seek(t: number): void {
    this.time = Math.min(Math.max(t, 0), this.duration);
  }

  toggle(): void {
    if (!this.playing && this.time >= this.duration) this.time = 0;
    this.playing = !this.playing;
  }

  /** Adopts a new result's length, keeping the time if it still fits. */
  setDuration(duration: number, fps: number): void {
    this.duration = Math.max(0, duration);
    this.fps = fps;
    if (this.time > this.duration) this.time = 0;
  }
}
