/**
 * Messages between the page and its render worker, which draws the three.js scene into an
 * OffscreenCanvas so that the page's main thread never waits on the GPU (or on a software
 * rasteriser): it runs the controls, the panels and the playback clock, and posts the time and the
 * camera each frame.
 *
 * Body frames are world body transforms, BODY_FRAME_STRIDE floats a frame (layout.ts), metres,
 * quaternions x y z w. Arrays are copied by structured clone; the sender keeps its own.
 */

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

export interface CameraMessage {
  position: [number, number, number];
  quaternion: [number, number, number, number];
  /** Vertical field of view, degrees (three.js's convention). */
  fov: number;
}

export type ToRender =
  | { type: 'init'; canvas: OffscreenCanvas; width: number; height: number; pixelRatio: number }
  | { type: 'resize'; width: number; height: number; pixelRatio: number }
  | { type: 'shown'; frames: FramesMessage }
  | { type: 'row-clear' }
  | { type: 'row-result'; facingDeg: number; frames: FramesMessage }
  | { type: 'row-visible'; visible: boolean }
  | { type: 'row-place'; x: number; z: number }
  | { type: 'ghost'; ghost: GhostMessage | null }
  /** Draw the scene at scene time `time` (seconds) from `camera` (null: unchanged). */
  | { type: 'frame'; time: number; camera: CameraMessage | null };

export type FromRender =
  | { type: 'ready' }
  /** Something failed in the renderer; `message` says what, with the Burst.Render prefix. */
  | { type: 'error'; message: string }
  /** Frames drawn so far and the current pixel ratio (lowered when frames take too long). */
  | { type: 'stats'; frames: number; pixelRatio: number; frameMs: number };
