// The views' one orbit camera: OrbitControls with damping, the automatic framing (fit.js),
// the keyboard (with the views focused, arrow keys orbit, Shift faster, + and − zoom), and the
// camera as saved in share links (getView/setView). Scenes are z-up.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { fitView } from './fit.js';

const VIEW_DIR = new THREE.Vector3(0.75, -1.0, 0.62).normalize();
const KEY_TURNS = (step) => ({
  ArrowLeft: [-step, 0],
  ArrowRight: [step, 0],
  ArrowUp: [0, -step],
  ArrowDown: [0, step],
});
const KEY_ZOOMS = { '+': 0.85, '=': 0.85, '-': 1 / 0.85, _: 1 / 0.85 };

/** Turn the camera about the orbit target by `turn` ([dθ, dφ]) or zoom by `zoom`. */
function orbitBy(camera, target, turn, zoom) {
  const zUp = new THREE.Quaternion().setFromUnitVectors(camera.up, new THREE.Vector3(0, 1, 0));
  const off = new THREE.Vector3().subVectors(camera.position, target).applyQuaternion(zUp);
  const sph = new THREE.Spherical().setFromVector3(off);
  if (turn) {
    sph.theta += turn[0];
    sph.phi = Math.min(Math.max(sph.phi + turn[1], 0.05), Math.PI - 0.05);
  } else {
    sph.radius *= zoom;
  }
  off.setFromSpherical(sph).applyQuaternion(zUp.invert());
  camera.position.copy(target).add(off);
  camera.lookAt(target);
}

/**
 * The camera and its controls on `canvas`. `onChange()` is called whenever the camera moved
 * (framed, keys, set, orbiting); `onRest()` when it comes to rest after it moved (a drag and
 * its damping). Its state: `refit` (the last automatic framing, redone on resize until the user
 * moves the camera) and `moving` (the controls move it).
 */
export function createCameraRig(canvas, { onChange, onRest }) {
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  camera.up.set(0, 0, 1); // scenes are z-up
  camera.position.set(3.2, -4.2, 2.6);
  const controls = new OrbitControls(camera, canvas);
  controls.enableDamping = true;
  // OrbitControls claims every touch gesture (touch-action: none); let a vertical swipe scroll
  // the page instead (a phone's views would otherwise trap it), horizontal drags still orbit.
  canvas.style.touchAction = 'pan-y';
  const state = { refit: null, moving: false };
  /** The camera before the controls' update of this animation frame (see update). */
  const atRest = { p: new THREE.Vector3(), q: new THREE.Quaternion() };
  controls.addEventListener('start', () => (state.refit = null));

  /** Aim along the default direction at the centre of `arrays` (flat xyz arrays) from the
   * nearest distance at which every point is inside both views (with a small margin). */
  function fitPoints(arrays) {
    const fit = fitView(arrays, camera, VIEW_DIR);
    if (!fit) return false;
    const { center, dist, radius } = fit;
    state.refit = () => fitPoints(arrays);
    controls.target.copy(center);
    camera.position.copy(center).addScaledVector(VIEW_DIR, Math.max(dist, radius * 0.5));
    camera.near = radius / 100;
    camera.far = dist + radius * 100;
    camera.updateProjectionMatrix();
    controls.update();
    onChange();
    return true;
  }

  /** Frame the camera on a box [[x0,y0,z0],[x1,y1,z1]]. */
  function frame([lo, hi]) {
    const corners = [];
    for (let i = 0; i < 8; i++)
      corners.push(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
    fitPoints([corners]);
  }

  canvas.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const turn = KEY_TURNS(e.shiftKey ? 0.25 : 0.08)[e.key];
    const zoom = KEY_ZOOMS[e.key];
    if (!turn && !zoom) return;
    e.preventDefault();
    orbitBy(camera, controls.target, turn, zoom);
    state.refit = null;
    onChange();
  });

  /** The camera, for share links and reloads: {p: position, t: orbit target}. */
  function getView() {
    return { p: camera.position.toArray(), t: controls.target.toArray() };
  }
  /** Put the camera back where getView() saw it (ignored unless both are finite triples). */
  function setView(v) {
    const ok = (a) => Array.isArray(a) && a.length === 3 && a.every(Number.isFinite);
    if (!v || !ok(v.p) || !ok(v.t)) return false;
    controls.target.fromArray(v.t);
    camera.position.fromArray(v.p);
    camera.lookAt(controls.target);
    controls.update();
    state.refit = null;
    onChange();
    return true;
  }

  /** The controls' step of an animation frame; returns whether the camera moves. When it comes
   * to rest (the damping after a drag ends later than the drag): the damping has a tail below
   * OrbitControls' change threshold that would go on moving the camera unreported, so that the
   * camera saved now would not be the one shown later (found by the soak): one update without
   * damping takes the camera where the tail would, at once, and ends it. */
  function update() {
    atRest.p.copy(camera.position);
    atRest.q.copy(camera.quaternion);
    if (controls.update()) {
      state.moving = true;
      onChange();
    } else if (state.moving) {
      state.moving = false;
      controls.enableDamping = false;
      if (controls.update()) onChange();
      controls.enableDamping = true;
      onRest();
    } else {
      // At rest, OrbitControls' update still takes the position through spherical coordinates
      // and back, which moves it in the last digits every frame (unreported: below its change
      // threshold): the camera saved at rest then differed from the one shown a moment later.
      // An update that moved nothing leaves the camera exactly as it was.
      camera.position.copy(atRest.p);
      camera.quaternion.copy(atRest.q);
    }
    return state.moving;
  }

  return {
    camera,
    controls,
    fitPoints,
    frame,
    getView,
    setView,
    update,
    /** Frame the camera again as it was last framed automatically; false if it was moved since. */
    refit() {
      if (!state.refit) return false;
      state.refit();
      return true;
    },
    /** Run `fn` with no refit (the camera stays where it is), then restore it. */
    withoutRefit(fn) {
      const keep = state.refit;
      state.refit = null;
      try {
        fn();
      } finally {
        state.refit = keep;
      }
    },
  };
}
