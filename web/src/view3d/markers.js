// The sample markers of each sequence (linear markers only in the left view, velocity markers
// only in the right one), the current sample of each as a marker of its own on the view's
// moving layer (a frame change moves two meshes and nothing else), and the exact samples as
// ghosts in the velocity view when the method is a Taylor one (on its glass layer).
import * as THREE from 'three';
import { LAYER_LINEAR, LAYER_VELOCITY } from '../render/layers.js';
import { onGlassLayer, onMovingLayer, onStaticLayer, markFast, warmLater } from '../render/contract.js';
import { COLORS } from './palette.js';

/** Sequences up to this many samples draw a marker for every sample. */
const ALL_MARKERS = 1000;
/** Most sample markers drawn per sequence (and ghosts). */
export const MAX_MARKERS = 4000;

/** The samples of `xyz` (flat triples) that get a marker: all of them for up to ALL_MARKERS;
 * beyond, a sample is skipped while it lies closer than `gap` to the last one kept (unless its
 * `flag` differs, e.g. an unreached target) — spheres of radius 2·gap that close overlap into the
 * same tube on screen — and if that still leaves more than MAX_MARKERS, the gap is widened (a
 * long sequence's spheres would otherwise keep software WebGL busy for seconds per frame). */
export function markerSamples(xyz, gap, flag = null) {
  const all = xyz.length / 3;
  if (all <= ALL_MARKERS) return null; // every sample
  let kept = [];
  // Each pass with a wider gap (at most a few: the count falls about as the gap grows).
  for (let pass = 0, g = gap; pass < 4; pass++, g *= (1.1 * kept.length) / MAX_MARKERS) {
    kept = [0];
    let last = 0;
    const g2 = g * g;
    for (let i = 1; i < all; i++) {
      const dx = xyz[3 * i] - xyz[3 * last];
      const dy = xyz[3 * i + 1] - xyz[3 * last + 1];
      const dz = xyz[3 * i + 2] - xyz[3 * last + 2];
      if (dx * dx + dy * dy + dz * dz >= g2 || i === all - 1 || (flag && flag[i] !== flag[last])) {
        kept.push(i);
        last = i;
      }
    }
    if (kept.length <= MAX_MARKERS) return Int32Array.from(kept);
  }
  // Flags changing everywhere: every k-th.
  const k = Math.ceil(kept.length / MAX_MARKERS);
  return Int32Array.from(kept.filter((_, j) => j % k === 0 || j === kept.length - 1));
}

/** Marker spheres coarser as there are more of them: a long sequence's markers are a few
 * pixels across, and software WebGL pays per triangle. */
const MARKER_LODS = [
  [300, new THREE.SphereGeometry(1, 16, 10)], // up to 300 markers: 288 triangles each
  [1000, new THREE.SphereGeometry(1, 8, 6)], // up to 1000: 80
  [Infinity, new THREE.IcosahedronGeometry(1, 0)], // more: 20
];
export const markerGeometry = (n) => MARKER_LODS.find(([most]) => n <= most)[1];
/** The next coarser level, for fast frames (render/contract.js markFast). */
const fastMarkerGeometry = (n) =>
  MARKER_LODS[Math.min(MARKER_LODS.findIndex(([most]) => n <= most) + 1, 2)][1];

function markerMesh(geometry, material, capacity, later = false) {
  const mesh = new THREE.InstancedMesh(geometry, material, capacity);
  warmLater(mesh, later); // drawn for some scenes only (ghosts)
  mesh.count = 0;
  mesh.frustumCulled = false;
  mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
  mesh.setColorAt(0, new THREE.Color());
  return mesh;
}

/** `mesh` with room for `n` instances: itself, or a bigger one in its place (same layers,
 * visibility and warm-up), the old one disposed. */
function withRoom(scene, mesh, n) {
  if (mesh.instanceMatrix.count >= n) return mesh;
  const bigger = markerMesh(
    mesh.geometry,
    mesh.material,
    Math.max(n, 2 * mesh.instanceMatrix.count),
    mesh.userData.warmLater,
  );
  bigger.layers.mask = mesh.layers.mask;
  bigger.visible = mesh.visible;
  scene.add(bigger);
  scene.remove(mesh);
  mesh.dispose();
  return bigger;
}

/** The ghosts: the exact samples, as faint spheres of the velocity view. */
function createGhosts(scene, m4) {
  const ghostMat = new THREE.MeshBasicMaterial({
    color: 0xffffff,
    transparent: true,
    opacity: 0.35,
    depthWrite: false,
  });
  const ghostGeo = new THREE.SphereGeometry(1, 10, 6);
  const state = { mesh: onGlassLayer(markerMesh(ghostGeo, ghostMat, 256, true), LAYER_VELOCITY) };
  scene.add(state.mesh);

  /** Ghost markers at `xyz` (thinned as markerSamples says), or none when `xyz` is null. */
  function setGhosts(xyz, r) {
    const kept = xyz ? markerSamples(xyz, 0.5 * r) : null;
    const n = kept ? kept.length : xyz ? xyz.length / 3 : 0;
    state.mesh.geometry = n > MARKER_LODS[0][0] ? markerGeometry(n) : ghostGeo;
    const ghosts = (state.mesh = withRoom(scene, state.mesh, n));
    markFast(ghosts, fastMarkerGeometry(n));
    for (let i = 0; i < n; i++) {
      const j = 3 * (kept ? kept[i] : i);
      m4.makeScale(r, r, r).setPosition(xyz[j], xyz[j + 1], xyz[j + 2]);
      ghosts.setMatrixAt(i, m4);
    }
    ghosts.count = n;
    ghosts.instanceMatrix.needsUpdate = true;
  }
  return { setGhosts, material: ghostMat };
}

/** The markers of both sequences and their current samples; `colorOf(hex)`: a shared Color. */
export function createMarkers(scene, m4, colorOf) {
  const markerGeo = markerGeometry(0);
  const markerMat = new THREE.MeshLambertMaterial();
  const markers = {};
  const currents = {};
  /** Per sequence: its samples `xyz`, `unreached` flags, `current` sample (−1: none) and
   * `kept` (the samples with a marker, null: all). */
  const seq = {};
  for (const [name, layer] of [
    ['linear', LAYER_LINEAR],
    ['velocity', LAYER_VELOCITY],
  ]) {
    markers[name] = onStaticLayer(markerMesh(markerGeo, markerMat, 256), layer);
    scene.add(markers[name]);
    seq[name] = { xyz: new Float64Array(0), unreached: null, current: -1, kept: null };
    const cur = onMovingLayer(new THREE.Mesh(markerGeo, new THREE.MeshLambertMaterial()), layer);
    cur.visible = false;
    cur.frustumCulled = false;
    scene.add(cur);
    currents[name] = cur;
  }
  const state = { radius: 0.01 };
  const ghosts = createGhosts(scene, m4);

  /** Draw sample `i` of sequence `name` in instance `slot`. */
  function placeMarker(name, i, slot) {
    const s = seq[name];
    const p = s.xyz;
    m4.makeScale(state.radius, state.radius, state.radius).setPosition(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    const mesh = markers[name];
    mesh.setMatrixAt(slot, m4);
    const hex = s.unreached && s.unreached[i] ? COLORS.unreached : COLORS[name];
    mesh.setColorAt(slot, colorOf(hex));
  }

  /** Place every instance of sequence `name`: one per kept sample (all without thinning). */
  function placeMarkers(name) {
    const s = seq[name];
    if (s.kept) s.kept.forEach((i, j) => placeMarker(name, i, j));
    else for (let i = 0; i < s.xyz.length / 3; i++) placeMarker(name, i, i);
    markers[name].count = s.kept ? s.kept.length : s.xyz.length / 3;
    markers[name].instanceMatrix.needsUpdate = true;
    if (markers[name].instanceColor) markers[name].instanceColor.needsUpdate = true;
  }

  /** The current sample's own marker (1.7 × larger: it hides the sample's marker, if it has one). */
  function placeCurrent(name) {
    const s = seq[name];
    const cur = currents[name];
    const i = s.current;
    cur.visible = markers[name].visible && i >= 0;
    if (i < 0) return;
    const p = s.xyz;
    cur.position.set(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    cur.scale.setScalar(state.radius * 1.7);
    cur.material.color.copy(colorOf(s.unreached && s.unreached[i] ? COLORS.unreached : COLORS.current));
  }

  /** Place the markers of sequence `name` (xyz Float64Array; thinned for long sequences, see
   * markerSamples). `unreached` (Uint8Array or null) marks the frames whose target the arm
   * cannot reach. */
  function setMarkers(name, xyz, r, unreached = null) {
    state.radius = r;
    const all = xyz.length / 3;
    const kept = markerSamples(xyz, 0.5 * r, unreached);
    const n = kept ? kept.length : all;
    markers[name].geometry = markerGeometry(n);
    const mesh = (markers[name] = withRoom(scene, markers[name], n));
    markFast(mesh, fastMarkerGeometry(n));
    Object.assign(seq[name], { xyz, unreached, kept });
    if (seq[name].current >= all) seq[name].current = -1;
    placeMarkers(name);
    placeCurrent(name);
  }

  /** Highlight frame `n` in both sequences: moves the current markers. No allocation. */
  function setCurrent(n) {
    for (const name of ['linear', 'velocity']) {
      const s = seq[name];
      const count = s.xyz.length / 3;
      s.current = n >= 0 && n < count ? n : -1;
      placeCurrent(name);
    }
  }

  /** Place both sequences' markers again (their colours changed). */
  function replace() {
    for (const name of ['linear', 'velocity']) {
      placeMarkers(name);
      placeCurrent(name);
    }
  }

  return {
    markers,
    setMarkers,
    setCurrent,
    setGhosts: ghosts.setGhosts,
    ghostMaterial: ghosts.material,
    placeCurrent,
    replace,
  };
}
