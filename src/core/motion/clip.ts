/**
 * A motion clip as typed arrays (see ../character/layout.ts for the strides and frames).
 *
 * Owners hold the arrays; functions that read clips take views and never allocate per frame.
 */
export interface Clip {
  /** Unique in a library, e.g. "humanoid3d_walk" or "humanoid3d_walk (mirrored)". */
  name: string;
  /** The clip's own frame rate, frames per second. */
  fps: number;
  frameCount: number;
  mirrored: boolean;
  /** Where the clip came from, e.g. "pybullet 3.2.7 pybullet_data/data/motions/humanoid3d_walk.txt". */
  source: string;
  /** frameCount * POSE_STRIDE floats, frame-major. */
  poses: Float32Array;
  /** frameCount * BODY_FRAME_STRIDE floats, frame-major: forward kinematics of poses, computed once. */
  bodies: Float32Array;
}

export interface MotionLibrary {
  clips: Clip[];
}
