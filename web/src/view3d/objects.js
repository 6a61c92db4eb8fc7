// The scene's drawable objects: both surfaces, the traced curve, the sample markers of each
// sequence (linear markers only in the left view, velocity markers only in the right one), the
// start point and the singular points, and — when the method is a Taylor one — the exact samples
// as ghosts in the velocity view. Buffers grow when a scene needs more room and are
// otherwise updated in place. The current sample of each sequence is a marker of its own, larger
// (it hides the sample's own marker), on the view's moving layer: a frame change moves two
// meshes and nothing else, so the rest stays in the static layer (compositor.js); the surfaces
// and the ghosts are on the transparent layers.
import * as THREE from 'three';
import { LAYER_LINEAR, LAYER_VELOCITY, GLASS_COMMON, glassLayer, movingLayer } from '../render/views.js';
import { layout } from '../compute/layout.js';

export const COLORS = {
  g: 0x5c6bc0,
  q: 0x26a69a,
  curve: 0xffffff,
  curveOther: 0x7d838c,
  linear: 0x4fc3f7,
  velocity: 0xffb74d,
  current: 0xff4081,
  unreached: 0xe53935,
  singular: 0xffee58,
  start: 0xffffff,
};

/** The colours that change on a light background (theme.js; the rest read well on both). */
const DARK = { ...COLORS, ghost: 0xffffff };
const LIGHT = {
  ...DARK,
  curve: 0x1b1e24,
  curveOther: 0x8a9099,
  linear: 0x0277bd,
  velocity: 0xe65100,
  singular: 0xb08900,
  start: 0x1b1e24,
  ghost: 0x1b1e24,
};

/** Curve lines kept ready: the core traces at most 64 components (trace::MAX_COMPONENTS). */
const MAX_COMPONENTS = 64;
const MAX_SINGULAR = 64;
/** Sequences up to this many samples draw a marker for every sample. */
const ALL_MARKERS = 1000;
/** Most sample markers drawn per sequence (and ghosts). */
export const MAX_MARKERS = 4000;

/** The samples of `xyz` (flat triples) that get a marker: all of them for up to ALL_MARKERS;
 * beyond, a sample is skipped while it lies closer than `gap` to the last one kept (unless its
 * `flag` differs, e.g. an unreached target) — spheres of radius 2·gap that close overlap into the
 * same tube on screen — and if that still leaves more than MAX_MARKERS, the gap is widened.
 * Found by the soak and measured (bench/heavy.mjs): 100,001 samples drew 4000 spheres per view,
 * 1.15 million triangles that kept software WebGL busy for seconds per frame. */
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

function surfaceMaterial(color) {
  return new THREE.MeshLambertMaterial({
    color,
    transparent: true,
    opacity: 0.38,
    side: THREE.DoubleSide,
    depthWrite: false,
  });
}

/** Copy flat arrays into `obj`'s geometry, growing it (a new geometry, the old one disposed)
 * only when they do not fit. `attrs` maps names to [array, itemSize]. */
function fillGeometry(obj, attrs, index = null) {
  let geo = obj.geometry;
  const vertices = attrs.position[0].length / 3;
  const cap = geo.userData.cap ?? -1;
  const icap = geo.userData.icap ?? -1;
  if (vertices > cap || (index && index.length > icap)) {
    geo.dispose();
    geo = new THREE.BufferGeometry();
    const newCap = Math.max(vertices, Math.ceil(1.5 * cap), 64);
    for (const [name, [, size]] of Object.entries(attrs)) {
      geo.setAttribute(name, new THREE.BufferAttribute(new Float32Array(newCap * size), size));
    }
    geo.userData.cap = newCap;
    if (index) {
      const newICap = Math.max(index.length, Math.ceil(1.5 * icap), 64);
      geo.setIndex(new THREE.BufferAttribute(new Uint32Array(newICap), 1));
      geo.userData.icap = newICap;
    }
    obj.geometry = geo;
  }
  for (const [name, [src]] of Object.entries(attrs)) {
    const a = geo.attributes[name];
    a.array.set(src);
    a.clearUpdateRanges();
    a.addUpdateRange(0, src.length);
    a.needsUpdate = true;
  }
  if (index) {
    geo.index.array.set(index);
    geo.index.clearUpdateRanges();
    geo.index.addUpdateRange(0, index.length);
    geo.index.needsUpdate = true;
  }
  geo.setDrawRange(0, index ? index.length : vertices);
  geo.boundingSphere = null;
  geo.boundingBox = null;
}

/** A geometry with no vertices yet but the attributes it will hold: the shader compiled for it
 * before the first scene arrives (views.warm) is then the one used once it is filled (without
 * a position attribute three.js compiles another variant: three wasted programs at start-up,
 * each about 80 ms of software WebGL before the first frame). */
function emptyGeometry(...names) {
  const geo = new THREE.BufferGeometry();
  for (const n of names) geo.setAttribute(n, new THREE.BufferAttribute(new Float32Array(0), 3));
  return geo;
}

/** Marker spheres coarser as there are more of them: a long sequence's markers are a few
 * pixels across, and software WebGL pays per triangle (4000 spheres of 288 triangles a view
 * kept a frame of the 100,001-frame scene near a second: bench/heavy.mjs). */
const MARKER_LODS = [
  [300, new THREE.SphereGeometry(1, 16, 10)], // up to 300 markers: 288 triangles each
  [1000, new THREE.SphereGeometry(1, 8, 6)], // up to 1000: 80
  [Infinity, new THREE.IcosahedronGeometry(1, 0)], // more: 20
];
export const markerGeometry = (n) => MARKER_LODS.find(([most]) => n <= most)[1];
/** The next coarser level for fast frames (compositor.js fast: userData.fastGeometry). */
const fastMarkerGeometry = (n) =>
  MARKER_LODS[Math.min(MARKER_LODS.findIndex(([most]) => n <= most) + 1, 2)][1];

function markerMesh(geometry, material, capacity, layer, warmLater = false) {
  const mesh = new THREE.InstancedMesh(geometry, material, capacity);
  // Drawn for some scenes only: its programs are made after the first frame (compositor.js warm).
  mesh.userData.warmLater = warmLater;
  mesh.layers.set(layer);
  mesh.count = 0;
  mesh.frustumCulled = false;
  mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
  mesh.setColorAt(0, new THREE.Color());
  return mesh;
}

export function createObjects(scene) {
  const surfaces = [COLORS.g, COLORS.q].map((c) => {
    const m = new THREE.Mesh(emptyGeometry('position', 'normal'), surfaceMaterial(c));
    m.renderOrder = 2;
    m.frustumCulled = false;
    m.layers.set(GLASS_COMMON);
    scene.add(m);
    return m;
  });

  // Holders of the surfaces' coarse geometries (fillGeometry replaces a holder's geometry).
  const coarseSurfaces = surfaces.map(() => ({ geometry: emptyGeometry('position', 'normal') }));

  const curves = new THREE.Group();
  scene.add(curves);
  const curveMats = [
    new THREE.LineBasicMaterial({ color: COLORS.curve }),
    new THREE.LineBasicMaterial({ color: COLORS.curveOther }),
  ];
  const lines = [];
  for (let i = 0; i < MAX_COMPONENTS; i++) {
    const line = new THREE.Line(emptyGeometry('position'), curveMats[1]);
    line.renderOrder = 1;
    line.visible = false;
    line.frustumCulled = false;
    curves.add(line);
    lines.push(line);
  }

  const markerGeo = markerGeometry(0);
  const markerMat = new THREE.MeshLambertMaterial();
  const markers = {};
  const seq = {};
  const currents = {};
  for (const [name, layer] of [
    ['linear', LAYER_LINEAR],
    ['velocity', LAYER_VELOCITY],
  ]) {
    markers[name] = markerMesh(markerGeo, markerMat, 256, layer);
    scene.add(markers[name]);
    // kept: the samples with a marker (null: all). The current sample is not an instance: it is
    // the mesh `currents[name]`, on the view's moving layer.
    seq[name] = { xyz: new Float64Array(0), unreached: null, current: -1, kept: null };
    const cur = new THREE.Mesh(markerGeo, new THREE.MeshLambertMaterial());
    cur.layers.set(movingLayer(layer));
    cur.visible = false;
    cur.frustumCulled = false;
    scene.add(cur);
    currents[name] = cur;
  }
  let radius = 0.01;

  // The exact samples, as faint rings of the velocity view, when the method is not exact.
  const ghostMat = new THREE.MeshBasicMaterial({
    color: 0xffffff,
    transparent: true,
    opacity: 0.35,
    depthWrite: false,
  });
  const ghostGeo = new THREE.SphereGeometry(1, 10, 6);
  let ghosts = markerMesh(ghostGeo, ghostMat, 256, glassLayer(LAYER_VELOCITY), true);
  ghosts.count = 0;
  scene.add(ghosts);

  /** Ghost markers at `xyz` (the exact samples; thinned as markerSamples says), or none when
   * `xyz` is null. */
  function setGhosts(xyz, r) {
    const kept = xyz ? markerSamples(xyz, 0.5 * r) : null;
    const n = kept ? kept.length : xyz ? xyz.length / 3 : 0;
    ghosts.geometry = n > MARKER_LODS[0][0] ? markerGeometry(n) : ghostGeo;
    ghosts.userData.fastGeometry = fastMarkerGeometry(n);
    if (ghosts.instanceMatrix.count < n) {
      const bigger = markerMesh(
        ghosts.geometry,
        ghostMat,
        Math.max(n, 2 * ghosts.instanceMatrix.count),
        0,
        true,
      );
      bigger.layers.mask = ghosts.layers.mask;
      scene.add(bigger);
      scene.remove(ghosts);
      ghosts.dispose();
      ghosts = bigger;
    }
    for (let i = 0; i < n; i++) {
      const j = 3 * (kept ? kept[i] : i);
      m4.makeScale(r, r, r).setPosition(xyz[j], xyz[j + 1], xyz[j + 2]);
      ghosts.setMatrixAt(i, m4);
    }
    ghosts.count = n;
    ghosts.instanceMatrix.needsUpdate = true;
  }

  const singular = new THREE.InstancedMesh(
    new THREE.OctahedronGeometry(1),
    new THREE.MeshBasicMaterial({ color: COLORS.singular, wireframe: true }),
    MAX_SINGULAR,
  );
  singular.count = 0;
  singular.frustumCulled = false;
  singular.userData.warmLater = true; // see markerMesh
  scene.add(singular);

  const start = new THREE.Mesh(
    new THREE.OctahedronGeometry(1),
    new THREE.MeshBasicMaterial({ color: COLORS.start, wireframe: true }),
  );
  scene.add(start);

  /** Replace surface `i`'s triangles with flat buffers from the core, and its coarse mesh
   * (`coarse`: {positions, normals, indices}, drawn by fast frames) when given. */
  function setSurface(i, positions, normals, indices, coarse = null) {
    fillGeometry(surfaces[i], { position: [positions, 3], normal: [normals, 3] }, indices);
    if (coarse) {
      fillGeometry(
        coarseSurfaces[i],
        { position: [coarse.positions, 3], normal: [coarse.normals, 3] },
        coarse.indices,
      );
      surfaces[i].userData.fastGeometry = coarseSurfaces[i].geometry;
    } else delete surfaces[i].userData.fastGeometry;
  }

  /** Draw curve components (Float64Array xyz each); component `active` highlighted. */
  function setCurves(components, closed, active) {
    lines.forEach((line, i) => {
      const pts = components[i];
      line.visible = Boolean(pts && pts.length >= 6);
      if (!line.visible) return;
      let src = pts;
      if (closed[i]) {
        src = new Float64Array(pts.length + 3);
        src.set(pts);
        src.set(pts.subarray(0, 3), pts.length);
      }
      fillGeometry(line, { position: [src, 3] });
      line.material = i === active ? curveMats[0] : curveMats[1];
      line.renderOrder = i === active ? 3 : 1;
    });
  }

  const m4 = new THREE.Matrix4();
  // One Color per hex value: THREE.Color.setHex converts from sRGB each time (measurable over
  // thousands of markers).
  const colors = new Map();
  const colorOf = (hex) => colors.get(hex) ?? colors.set(hex, new THREE.Color(hex)).get(hex);

  /** Draw sample `i` of sequence `name` in instance `slot`. */
  function placeMarker(name, i, slot) {
    const s = seq[name];
    const p = s.xyz;
    m4.makeScale(radius, radius, radius).setPosition(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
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
    cur.scale.setScalar(radius * 1.7);
    cur.material.color.copy(colorOf(s.unreached && s.unreached[i] ? COLORS.unreached : COLORS.current));
  }

  /** Place the markers of sequence `name` (xyz Float64Array; thinned for long sequences, see
   * markerSamples). `unreached` (Uint8Array or null) marks the frames whose target the arm
   * cannot reach. */
  function setMarkers(name, xyz, r, unreached = null) {
    radius = r;
    const all = xyz.length / 3;
    const kept = markerSamples(xyz, 0.5 * r, unreached);
    const n = kept ? kept.length : all;
    let mesh = markers[name];
    mesh.geometry = markerGeometry(n);
    if (mesh.instanceMatrix.count < n) {
      const bigger = markerMesh(mesh.geometry, markerMat, Math.max(n, 2 * mesh.instanceMatrix.count), 0);
      bigger.layers.mask = mesh.layers.mask;
      bigger.visible = mesh.visible;
      scene.add(bigger);
      scene.remove(mesh);
      mesh.dispose();
      markers[name] = mesh = bigger;
    }
    mesh.userData.fastGeometry = fastMarkerGeometry(n);
    const s = seq[name];
    s.xyz = xyz;
    s.unreached = unreached;
    s.kept = kept;
    if (s.current >= all) s.current = -1;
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

  /** Mark the singular points (layout.singular records) and the start point. */
  function setPoints(points, startXyz, r) {
    const L = layout.singular;
    const n = Math.min(points.length / L.Stride, MAX_SINGULAR);
    for (let i = 0; i < n; i++) {
      const j = i * L.Stride + L.P;
      m4.makeScale(r, r, r).setPosition(points[j], points[j + 1], points[j + 2]);
      singular.setMatrixAt(i, m4);
    }
    singular.count = n;
    singular.instanceMatrix.needsUpdate = true;
    start.position.set(startXyz[0], startXyz[1], startXyz[2]);
    start.scale.setScalar(r * 0.8);
  }

  /** The curve lines, for picking the start point. */
  const pickables = () => lines.filter((l) => l.visible);

  const display = {
    set surfaceG(v) {
      surfaces[0].visible = v;
    },
    set surfaceQ(v) {
      surfaces[1].visible = v;
    },
    set opacity(v) {
      surfaces.forEach((m) => (m.material.opacity = v));
    },
    set otherComponents(v) {
      curveMats[1].visible = v;
    },
    set markers(v) {
      markers.linear.visible = markers.velocity.visible = v;
      placeCurrent('linear');
      placeCurrent('velocity');
    },
  };

  /** Colours for a light (true) or dark background; the caller places the markers again. */
  function setPalette(light) {
    const p = light ? LIGHT : DARK;
    for (const k of Object.keys(COLORS)) COLORS[k] = p[k];
    curveMats[0].color.setHex(p.curve);
    curveMats[1].color.setHex(p.curveOther);
    start.material.color.setHex(p.start);
    singular.material.color.setHex(p.singular);
    ghostMat.color.setHex(p.ghost);
    for (const name of ['linear', 'velocity']) {
      placeMarkers(name);
      placeCurrent(name);
    }
  }

  return {
    surfaces,
    setSurface,
    setPalette,
    setCurves,
    setMarkers,
    setGhosts,
    setCurrent,
    setPoints,
    pickables,
    display,
    markers,
  };
}
