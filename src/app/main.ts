/**
 * The demo page's entry: the three.js scene. (The full demo lands with issue 7.)
 */
import * as THREE from 'three';

const host = document.getElementById('viewport')!;
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
renderer.setSize(host.clientWidth, host.clientHeight);
renderer.shadowMap.enabled = true;
host.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0x23262d);
const camera = new THREE.PerspectiveCamera(45, host.clientWidth / host.clientHeight, 0.05, 100);
camera.position.set(3.5, 2.2, 4.5);
camera.lookAt(0, 0.9, 0);

scene.add(new THREE.HemisphereLight(0xdde6ff, 0x35302a, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(4, 8, 3);
sun.castShadow = true;
scene.add(sun);

const ground = new THREE.Mesh(new THREE.PlaneGeometry(40, 40), new THREE.MeshStandardMaterial({ color: 0x3a3f47 }));
ground.rotation.x = -Math.PI / 2;
ground.receiveShadow = true;
scene.add(ground);
scene.add(new THREE.GridHelper(40, 40, 0x7a8290, 0x505661));

window.addEventListener('resize', () => {
  camera.aspect = host.clientWidth / host.clientHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(host.clientWidth, host.clientHeight);
});

renderer.setAnimationLoop(() => renderer.render(scene, camera));
