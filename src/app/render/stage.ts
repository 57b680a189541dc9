/**
 * The three.js stage, DOM-free so that it runs in the render worker on an OffscreenCanvas (or on
 * the page when that is unavailable): renderer, ground with a grid, a hemisphere fill and a sun
 * whose soft (filtered PCF) shadows follow the fight. The camera copies the page's orbit camera.
 * Y up, metres.
 */
import * as THREE from 'three';
import type { CameraMessage } from './protocol.ts';

export class Stage {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(40, 1, 0.05, 100);
  private readonly sun: THREE.DirectionalLight;

  constructor(canvas: HTMLCanvasElement | OffscreenCanvas, width: number, height: number, pixelRatio: number) {
    // preserveDrawingBuffer lets the tests and the screenshot read the picture back.
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.resize(width, height, pixelRatio);

    const scene = this.scene;
    scene.background = new THREE.Color(0x23262d);
    scene.fog = new THREE.Fog(0x23262d, 14, 34);
    scene.add(new THREE.HemisphereLight(0xdde6ff, 0x3a3128, 1.4));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    sun.shadow.radius = 5; // filtered PCF: an edge a few texels soft
    sun.shadow.bias = -0.0005;
    sun.shadow.camera.near = 1;
    sun.shadow.camera.far = 20;
    scene.add(sun, sun.target);
    this.sun = sun;
    this.followShadow(0, 0, 2.5);

    const ground = new THREE.Mesh(
      new THREE.PlaneGeometry(60, 60),
      new THREE.MeshStandardMaterial({ color: 0x3b4048, roughness: 0.95 }),
    );
    ground.rotation.x = -Math.PI / 2;
    ground.receiveShadow = true;
    scene.add(ground);
    const grid = new THREE.GridHelper(60, 60, 0x8a93a3, 0x535a66);
    grid.position.y = 0.001;
    scene.add(grid);
  }

  /** Sizes in CSS pixels; the drawing buffer is that times pixelRatio. */
  resize(width: number, height: number, pixelRatio: number): void {
    const w = Math.max(1, Math.round(width)), h = Math.max(1, Math.round(height));
    this.renderer.setPixelRatio(pixelRatio);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  setCamera(c: CameraMessage): void {
    this.camera.position.fromArray(c.position);
    this.camera.quaternion.fromArray(c.quaternion);
    if (c.fov !== this.camera.fov) {
      this.camera.fov = c.fov;
      this.camera.updateProjectionMatrix();
    }
  }

  /** Moves the sun and its shadow box over (x, z), covering `radius` metres around it. */
  followShadow(x: number, z: number, radius: number): void {
    const r = Math.max(2, radius * 1.2);
    this.sun.target.position.set(x, 0, z);
    this.sun.position.set(x + 3, 7, z + 4);
    const sc = this.sun.shadow.camera;
    sc.left = -r; sc.right = r; sc.top = r; sc.bottom = -r;
    sc.updateProjectionMatrix();
  }

  render(): void {
    this.renderer.render(this.scene, this.camera);
  }
}
