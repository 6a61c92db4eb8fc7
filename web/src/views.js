// Two side-by-side views of one 3D scene, sharing one orbit camera. On narrow screens the views
// stack. Each view renders the common objects (layer 0) plus its own sequence's layer.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const LAYER_LINEAR = 1;
export const LAYER_VELOCITY = 2;
const NARROW = 720; // px: below this width the views stack vertically
const CLEAR = 0x15171c;

export function createViews(canvas, labels) {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setClearColor(CLEAR, 1);
  renderer.setScissorTest(true);
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.7));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(3, 5, 4);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  camera.up.set(0, 0, 1); // scenes are z-up
  camera.position.set(3.2, -4.2, 2.6);
  const controls = new OrbitControls(camera, canvas);
  controls.enableDamping = true;

  const rects = [
    { x: 0, y: 0, w: 1, h: 1 },
    { x: 0, y: 0, w: 1, h: 1 },
  ];

  function layout() {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.setSize(w, h, false);
    const stacked = w < NARROW;
    if (stacked) {
      rects[0] = { x: 0, y: 0, w, h: Math.floor(h / 2) };
      rects[1] = { x: 0, y: Math.floor(h / 2), w, h: h - Math.floor(h / 2) };
    } else {
      rects[0] = { x: 0, y: 0, w: Math.floor(w / 2), h };
      rects[1] = { x: Math.floor(w / 2), y: 0, w: w - Math.floor(w / 2), h };
    }
    camera.aspect = rects[0].w / Math.max(rects[0].h, 1);
    camera.updateProjectionMatrix();
    labels.forEach((el, i) => {
      el.style.left = `${rects[i].x + 8}px`;
      el.style.top = `${rects[i].y + 8}px`;
    });
  }
  new ResizeObserver(layout).observe(canvas);
  window.addEventListener('resize', layout);
  layout();

  /** Frame the camera on a box [[x0,y0,z0],[x1,y1,z1]]. */
  function frame(bounds) {
    const lo = new THREE.Vector3(...bounds[0]);
    const hi = new THREE.Vector3(...bounds[1]);
    const c = lo.clone().add(hi).multiplyScalar(0.5);
    const r = hi.clone().sub(lo).length() * 0.5;
    controls.target.copy(c);
    camera.position.copy(c).add(new THREE.Vector3(0.75, -1.0, 0.62).multiplyScalar(r * 2.1));
    camera.near = r / 100;
    camera.far = r * 100;
    camera.updateProjectionMatrix();
    controls.update();
  }

  function render() {
    controls.update();
    const h = canvas.clientHeight;
    [LAYER_LINEAR, LAYER_VELOCITY].forEach((layer, i) => {
      const r = rects[i];
      // WebGL's viewport origin is bottom-left.
      const y = h - r.y - r.h;
      renderer.setViewport(r.x, y, r.w, r.h);
      renderer.setScissor(r.x, y, r.w, r.h);
      camera.layers.set(0);
      camera.layers.enable(layer);
      renderer.render(scene, camera);
    });
  }

  return { renderer, scene, camera, controls, frame, render, rects };
}
