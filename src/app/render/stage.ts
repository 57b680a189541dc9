/**
 * The three.js stage, DOM-free so that it runs in the render worker on an OffscreenCanvas (or on
 * the page when that is unavailable): renderer, ground with a grid, a hemisphere fill and a sun
 * whose soft (filtered PCF) shadows follow the fight. The camera copies the page's orbit camera.
 * Y up, metres.
 */
import * as THREE from 'three';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import type { CameraMessage } from './protocol.ts';

/**
 * A ground grid of `size` metres with a line every `step` metres, as thin quads rather than GL
 * lines (one-pixel lines vanish near the camera on some rasterisers, SwiftShader's among them):
 * lines clearly lighter than the ground, every fifth brighter, so a foot that slides shows.
 */
function groundGrid(size: number, step: number): THREE.Mesh {
  const half = size / 2;
  const parts: THREE.BufferGeometry[] = [];
  for (let k = 0, n = Math.round(size / step); k <= n; k++) {
    const at = -half + k * step;
    const width = k % 5 === 0 ? 0.022 : 0.012;
    for (const along of ['x', 'z'] as const) {
      const g = new THREE.PlaneGeometry(along === 'x' ? size : width, along === 'x' ? width : size);
      g.rotateX(-Math.PI / 2);
      if (along === 'x') g.translate(0, 0, at); else g.translate(at, 0, 0);
      parts.push(g);
    }
  }
  const merged = mergeGeometries(parts)!;
  for (const p of parts) p.dispose();
  const grid = new THREE.Mesh(merged, new THREE.MeshBasicMaterial({ color: 0x6f7886, polygonOffset: true, polygonOffsetFactor: -1, polygonOffsetUnits: -4 }));
  grid.position.y = 0.001;
  return grid;
}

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
      new THREE.MeshStandardMaterial({ color: 0x343940, roughness: 0.95 }),
    );
    ground.rotation.x = -Math.PI / 2;
    ground.receiveShadow = true;
    scene.add(ground);
    scene.add(groundGrid(60, 1));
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
    const o = c.offset;
    const v = this.camera.view;
    const same = o ? !!v?.enabled && v.fullWidth === o[0] && v.fullHeight === o[1] && v.offsetX === o[2] && v.offsetY === o[3] : !v?.enabled;
    if (c.fov !== this.camera.fov || !same) {
      this.camera.fov = c.fov;
      if (o) this.camera.setViewOffset(o[0], o[1], o[2], o[3], o[0], o[1]);
      else this.camera.clearViewOffset();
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
