/**
 * Messages between the page and its render worker. The worker owns the playback clock and draws
 * everything that moves each frame: the three.js scene (into an OffscreenCanvas), the timeline bar
 * and the Figure 1 plot (transferred 2D canvases). So the page's main thread never waits on the
 * GPU (or on a software rasteriser) and does no per-frame drawing: it runs the controls and the
 * DOM panels, posts commands, and shows the clock the worker reports.
 *
 * Body frames are world body transforms, BODY_FRAME_STRIDE floats a frame (layout.ts), metres,
 * quaternions x y z w. Arrays are copied by structured clone; the sender keeps its own.
 */
import type { PlotData, TextBox } from './figure1-painter.ts';
import type { TimelineMarks } from './timeline-painter.ts';

export type { PlotData, TextBox, TimelineMarks };

/** A result (or preview) as the renderer needs it. */
export interface FramesMessage {
  fps: number;
  frameCount: number;
  /** Seconds. */
  duration: number;
  recipient: Float32Array;
  attacker: Float32Array;
  /** One SEGMENT value per frame, or null (all "before"). */
  segment: Uint8Array | null;
  /** Ground-plane centre of the fight (x, z, metres) and its radius. */
  focus: { x: number; z: number; radius: number };
}

/** A picked search candidate, drawn as a ghost playing its clip, placed by its alignment. */
export interface GhostMessage {
  /** The clip's body frames (frameCount * BODY_FRAME_STRIDE floats) at its own fps. */
  bodies: Float32Array;
  frameCount: number;
  fps: number;
  /** Clip time (s) that coincides with scene time `sceneTime` (s). */
  clipTime: number;
  sceneTime: number;
  /** Rotation about +Y (radians), then translation (x, z, metres). */
  yaw: number;
  x: number;
  z: number;
}

/**
 * The recipient as the first burst's physics passes moved it (ResponseResult.simulations), drawn
 * as ghosts from the impact to the end of each pass: world body frames, frameCount *
 * BODY_FRAME_STRIDE floats at fps, frame 0 at scene time `from` (s, the impact).
 */
export interface SimulationGhost {
  bodies: Float32Array;
  frameCount: number;
  fps: number;
  from: number;
}

/** Simulation 1's and simulation 2's ghosts of a result (null: none, e.g. a miss or a click's hit). */
export interface SimulationGhosts {
  sim1: SimulationGhost | null;
  sim2: SimulationGhost | null;
}

export interface CameraMessage {
  position: [number, number, number];
  quaternion: [number, number, number, number];
  /** Vertical field of view, degrees (three.js's convention). */
  fov: number;
  /**
   * The projection's view offset (three.js setViewOffset: full width and height, offset x and y,
   * CSS pixels; the rendered window is the full size), which moves the picture's centre to the
   * part of the view no panel covers; null for none.
   */
  offset: [number, number, number, number] | null;
}

export type PlaybackCommand =
  | { op: 'toggle' }
  | { op: 'play' }
  | { op: 'pause' }
  /** Steps `value` display frames (negative: back) and pauses. */
  | { op: 'step'; value: number }
  /** Moves to scene time `value` (seconds), pausing if `pause`. */
  | { op: 'seek'; value: number; pause?: boolean }
  /** Playback speed, a multiple of real time (below 1: slow motion). */
  | { op: 'speed'; value: number }
  | { op: 'loop'; value: boolean };

/** CSS pixel sizes of the four drawing surfaces. */
export interface Sizes {
  view: { width: number; height: number };
  plot: { width: number; height: number };
  timeline: { width: number; height: number };
  /** The Figure 2 strip (eight cells side by side). */
  strip: { width: number; height: number };
}

export type ToRender =
  | { type: 'init'; canvas: OffscreenCanvas; plot: OffscreenCanvas; timeline: OffscreenCanvas; strip: OffscreenCanvas; sizes: Sizes; pixelRatio: number }
  | { type: 'resize'; sizes: Sizes; pixelRatio: number }
  /** A new result (or preview): the 3D frames, the timeline marks and the plot's curves. */
  | { type: 'shown'; frames: FramesMessage; marks: TimelineMarks; plot: PlotData; sims: SimulationGhosts }
  /** Which simulation ghosts the user wants drawn (each only while its pass lasts). */
  | { type: 'sims-visible'; sim1: boolean; sim2: boolean }
  | { type: 'row-clear' }
  | { type: 'row-result'; facingDeg: number; frames: FramesMessage }
  | { type: 'row-visible'; visible: boolean }
  /** The main response's facing (degrees): its Figure 2 cell is outlined. */
  | { type: 'row-facing'; facingDeg: number }
  | { type: 'ghost'; ghost: GhostMessage | null }
  | { type: 'playback'; command: PlaybackCommand }
  /** Test hook: the worker fails on purpose (an uncaught error), to exercise the page's recovery. */
  | { type: 'crash' }
  | { type: 'camera'; camera: CameraMessage };

export type FromRender =
  | { type: 'ready' }
  /** The text the Figure 1 plot and the timeline bar drew (canvas pixels), whenever it changes. */
  | { type: 'labels'; plot: TextBox[]; timeline: TextBox[]; plotSize: [number, number] }
  /** The first picture is drawn (the page shows the canvas from then on). */
  | { type: 'drawn' }
  /** Something failed in the renderer; `message` says what, with the Burst.Render prefix. */
  | { type: 'error'; message: string }
  /** Frames drawn so far, the pixel ratio, the mean time (ms) spent in render() and the mean frame cost (ms). */
  | { type: 'stats'; frames: number; pixelRatio: number; frameMs: number; intervalMs: number }
  /**
   * The clock: scene time and the result's length (seconds), its display rate, playing or not, the
   * speed (a multiple of real time) and the scene seconds played so far over every loop; 3D frames
   * drawn per second of wall time (renderFps) and so far, the scene time of the last one (-1
   * before the first), and how many playback commands had been received when it was drawn (so
   * the page knows a frame shows them), and how often the Figure 2 strip has been drawn.
   */
  | {
    type: 'clock'; time: number; duration: number; fps: number; playing: boolean; speed: number; played: number;
    renderFps: number; frames: number; drawnTime: number; drawnCommands: number;
    /** Times the Figure 2 strip was drawn so far (render/facing-row.ts). */
    stripRenders: number;
    /** The simulation ghosts in the last 3D frame drawn (at drawnTime): each one's pelvis position (world, metres), null where it was hidden. */
    simsDrawn: { sim1: [number, number, number] | null; sim2: [number, number, number] | null };
  };
