/**
 * The orbit camera, on the page: OrbitControls read the pointer on the 3D view's canvas and move a
 * camera whose pose is sent to the renderer whenever it changes.
 *
 * Framing: the camera frames a fight's bounding box (both characters over the whole response,
 * shown.ts) so that every corner of it is in the picture, gliding there over about half a second.
 * Until the user turns the view it looks from three-quarters (THREE_QUARTER off the line from the
 * attacker to the recipient, a little from above), so a strike along that line is seen from the
 * side and never hidden behind the attacker; after that, framing keeps the user's direction.
 * Framing fits the clear part of the view (the rectangle the panels leave free, setClear): the
 * projection's centre moves to that rectangle's centre (a view offset), so the fight is never
 * under a panel. World frame: Y up, metres; the clear rectangle in CSS pixels of the view.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { CameraMessage } from './render/protocol.ts';

/** Angle between the default view direction and the attacker-to-recipient line, radians. */
export const THREE_QUARTER = (72 * Math.PI) / 180;
/** Height of the default view above the horizon, radians. */
export const ELEVATION = (14 * Math.PI) / 180;
/** Rate of the glide to a new framing, 1/s (about 95% there after 0.6 s). */
const GLIDE_RATE = 5;

/** What to frame: an axis-aligned box (world, metres) and the horizontal line of the fight (unit x, z). */
export interface FightView {
  min: [number, number, number];
  max: [number, number, number];
  line: [number, number];
}

/** A rectangle of the view no panel covers, CSS pixels from the view's top left. */
export interface ClearRect {
  left: number;
  top: number;
  right: number;
  bottom: number;
}

export class CameraRig {
  readonly camera = new THREE.PerspectiveCamera(40, 1, 0.05, 100);
  private controls: OrbitControls;
  private dirty = true;
  private readonly message: CameraMessage = { position: [0, 0, 0], quaternion: [0, 0, 0, 1], fov: 40, offset: null };
  /** The view's size and the clear rectangle in it, CSS pixels. */
  private size = { width: 1, height: 1 };
  private clear: ClearRect | null = null;
  /** The user turned or zoomed the view since the last "frame the fight". */
  userMoved = false;
  private view: FightView | null = null;
  private readonly goalTarget = new THREE.Vector3();
  private readonly goalPosition = new THREE.Vector3();
  private gliding = false;
  private lastUpdate = 0;

  constructor(element: HTMLElement) {
    this.camera.position.set(4.2, 2.0, 3.6);
    this.controls = this.attach(element);
  }

  /** Binds the controls to a (new) canvas, keeping the camera where it is. */
  attach(element: HTMLElement): OrbitControls {
    const target = this.controls ? this.controls.target.clone() : new THREE.Vector3(0, 0.9, 0);
    this.controls?.dispose();
    const c = new OrbitControls(this.camera, element);
    c.enableDamping = true;
    c.maxPolarAngle = Math.PI * 0.495;
    c.target.copy(target);
    c.addEventListener('change', () => (this.dirty = true));
    // the user takes the camera: stop any glide, and keep their direction from now on
    c.addEventListener('start', () => {
      this.userMoved = true;
      this.gliding = false;
    });
    c.update();
    this.controls = c;
    this.dirty = true;
    return c;
  }

  /** The view's size (CSS pixels) and the part of it no panel covers (null: all of it). */
  setViewport(width: number, height: number, clear: ClearRect | null): void {
    const w = Math.max(1, width), h = Math.max(1, height);
    const same = this.size.width === w && this.size.height === h &&
      JSON.stringify(clear) === JSON.stringify(this.clear);
    if (same) return;
    this.size = { width: w, height: h };
    this.clear = clear && clear.right - clear.left > 40 && clear.bottom - clear.top > 40 ? { ...clear } : null;
    this.camera.aspect = w / h;
    const c = this.clear;
    if (c) this.camera.setViewOffset(w, h, w / 2 - (c.left + c.right) / 2, h / 2 - (c.top + c.bottom) / 2, w, h);
    else this.camera.clearViewOffset();
    this.camera.updateProjectionMatrix();
    this.dirty = true;
    if (this.view) this.frameFight(this.view, { glide: false, keepDirection: true });
  }

  /** The clear rectangle (CSS pixels), or the whole view. */
  get clearRect(): ClearRect {
    return this.clear ?? { left: 0, top: 0, right: this.size.width, bottom: this.size.height };
  }

  /** True while the camera glides to a framing. */
  get settling(): boolean {
    return this.gliding;
  }

  /**
   * Frames `view`: every corner of its box (grown by the bodies' thickness) inside the picture.
   * The direction is the three-quarter view of its line unless the user turned the view (or
   * keepDirection); `glide` moves there smoothly, else at once. `reset` forgets the user's turn.
   */
  frameFight(view: FightView, opts: { glide?: boolean; keepDirection?: boolean; reset?: boolean } = {}): void {
    this.view = view;
    if (opts.reset) this.userMoved = false;
    const pad = 0.18;
    const lo = _lo.set(view.min[0] - pad, 0, view.min[2] - pad);
    const hi = _hi.set(view.max[0] + pad, view.max[1] + pad, view.max[2] + pad);
    const centre = _c.copy(lo).add(hi).multiplyScalar(0.5);
    const dir = _dir;
    if (this.userMoved || opts.keepDirection) {
      dir.copy(this.gliding ? this.goalPosition : this.camera.position).sub(this.gliding ? this.goalTarget : this.controls.target).normalize();
    } else {
      const [lx, lz] = view.line;
      const c = Math.cos(THREE_QUARTER), s = Math.sin(THREE_QUARTER);
      // the line turned by THREE_QUARTER about +Y, raised by ELEVATION
      const hx = c * lx + s * lz, hz = -s * lx + c * lz;
      dir.set(hx * Math.cos(ELEVATION), Math.sin(ELEVATION), hz * Math.cos(ELEVATION));
    }
    const r = this.clearRect;
    const sx = (r.right - r.left) / this.size.width, sy = (r.bottom - r.top) / this.size.height;
    const distance = fitDistance(lo, hi, centre, dir, this.camera.fov, this.camera.aspect, sx, sy);
    this.goalTarget.copy(centre);
    this.goalPosition.copy(centre).addScaledVector(dir, distance);
    if (opts.glide) {
      this.gliding = true;
    } else {
      this.gliding = false;
      this.controls.target.copy(this.goalTarget);
      this.camera.position.copy(this.goalPosition);
      this.controls.update();
    }
    this.dirty = true;
  }

  /** Puts the camera at `from` looking at `to` (world, metres), as a user's turn would (framing keeps the direction). */
  lookAt(from: [number, number, number], to: [number, number, number]): void {
    this.userMoved = true;
    this.gliding = false;
    this.controls.target.fromArray(to);
    this.camera.position.fromArray(from);
    this.controls.update();
    this.dirty = true;
  }

  /** Steps the glide and the damping; returns the camera pose if it changed since the last call, else null. */
  update(now = performance.now()): CameraMessage | null {
    const dt = this.lastUpdate > 0 ? Math.min(0.1, (now - this.lastUpdate) / 1000) : 0;
    this.lastUpdate = now;
    if (this.gliding) {
      const a = 1 - Math.exp(-GLIDE_RATE * dt);
      this.controls.target.lerp(this.goalTarget, a);
      this.camera.position.lerp(this.goalPosition, a);
      if (this.camera.position.distanceTo(this.goalPosition) < 1e-3 && this.controls.target.distanceTo(this.goalTarget) < 1e-3) {
        this.controls.target.copy(this.goalTarget);
        this.camera.position.copy(this.goalPosition);
        this.gliding = false;
      }
      this.dirty = true;
    }
    this.controls.update();
    if (!this.dirty) return null;
    this.dirty = false;
    const m = this.message;
    this.camera.position.toArray(m.position);
    this.camera.quaternion.toArray(m.quaternion);
    m.fov = this.camera.fov;
    const v = this.camera.view;
    m.offset = v?.enabled ? [v.fullWidth, v.fullHeight, v.offsetX, v.offsetY] : null;
    return m;
  }
}

/**
 * The camera distance from `centre` along unit `dir` at which every corner of the box lo..hi lies
 * inside a view of vertical field `fovDeg` and `aspect`, or inside the centred fraction sx by sy
 * of it, with a small margin (metres).
 */
export function fitDistance(
  lo: THREE.Vector3, hi: THREE.Vector3, centre: THREE.Vector3, dir: THREE.Vector3, fovDeg: number, aspect: number, sx = 1, sy = 1,
): number {
  const t = Math.tan((fovDeg * Math.PI) / 360) * 0.92;
  const tv = t * sy, th = t * aspect * sx;
  // camera basis: forward looks back along dir, right and up across it
  const f = _f.copy(dir).negate();
  const r = _r.crossVectors(f, _up).normalize();
  const u = _u.crossVectors(r, f);
  let d = 1.5;
  for (let k = 0; k < 8; k++) {
    _p.set(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z).sub(centre);
    const x = _p.dot(r), y = _p.dot(u), z = _p.dot(f);
    d = Math.max(d, Math.abs(x) / th - z, Math.abs(y) / tv - z);
  }
  return d;
}

const _lo = new THREE.Vector3();
const _hi = new THREE.Vector3();
const _c = new THREE.Vector3();
const _dir = new THREE.Vector3();
const _f = new THREE.Vector3();
const _r = new THREE.Vector3();
const _u = new THREE.Vector3();
const _p = new THREE.Vector3();
const _up = new THREE.Vector3(0, 1, 0);
