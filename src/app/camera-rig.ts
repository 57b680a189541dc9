/**
 * The orbit camera, on the page: OrbitControls read the pointer on the 3D view's canvas and move a
 * camera whose pose is sent to the renderer whenever it changes. Framing points it at the fight.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { CameraMessage } from './render/protocol.ts';

export class CameraRig {
  readonly camera = new THREE.PerspectiveCamera(40, 1, 0.05, 100);
  private controls: OrbitControls;
  private dirty = true;
  private readonly message: CameraMessage = { position: [0, 0, 0], quaternion: [0, 0, 0, 1], fov: 40 };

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
    c.update();
    this.controls = c;
    this.dirty = true;
    return c;
  }

  setAspect(aspect: number): void {
    this.camera.aspect = aspect;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  /** Points the camera at `centre` (world, metres) from far enough to see a sphere of `radius`, keeping its direction. */
  frame(centre: THREE.Vector3, radius: number): void {
    const dir = _v.copy(this.camera.position).sub(this.controls.target).normalize();
    const fov = (this.camera.fov * Math.PI) / 180;
    const dist = Math.max(2.5, radius / Math.sin(fov / 2)) * Math.max(1, 1 / this.camera.aspect);
    this.controls.target.copy(centre);
    this.camera.position.copy(centre).addScaledVector(dir, dist);
    this.controls.update();
    this.dirty = true;
  }

  /** Distance (m) from the point the camera orbits to `p`. */
  distanceToTarget(p: THREE.Vector3): number {
    return this.controls.target.distanceTo(p);
  }

  /** Steps the damping; returns the camera pose if it changed since the last call, else null. */
  update(): CameraMessage | null {
    this.controls.update();
    if (!this.dirty) return null;
    this.dirty = false;
    const m = this.message;
    this.camera.position.toArray(m.position);
    this.camera.quaternion.toArray(m.quaternion);
    m.fov = this.camera.fov;
    return m;
  }
}

const _v = new THREE.Vector3();
