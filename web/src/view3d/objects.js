// The scene's drawable objects: both surfaces, the traced curve, the sample markers of each
// sequence and their current samples (markers.js), the start point and the singular points.
// Buffers grow when a scene needs more room and are otherwise updated in place. Each object
// says which render layer it is on through render/contract.js: the surfaces and the ghosts are
// glass (transparent, static), the current markers move with playback, the rest is static.
import * as THREE from 'three';
import { onGlassLayer, markFast, warmLater } from '../render/contract.js';
import { layout } from '../compute/layout.js';
import { COLORS, DARK, LIGHT } from './palette.js';
import { createMarkers } from './markers.js';
export { COLORS } from './palette.js';
export { markerSamples, markerGeometry, MAX_MARKERS } from './markers.js';

/** Curve lines kept ready: the core traces at most 64 components (trace::MAX_COMPONENTS). */
const MAX_COMPONENTS = 64;
const MAX_SINGULAR = 64;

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
 * before the first scene arrives (the pipeline's prepare) is then the one used once it is
 * filled (without a position attribute three.js compiles another variant: wasted programs at
 * start-up, each costly in software WebGL before the first frame). */
function emptyGeometry(...names) {
  const geo = new THREE.BufferGeometry();
  for (const n of names) geo.setAttribute(n, new THREE.BufferAttribute(new Float32Array(0), 3));
  return geo;
}

/** Both surfaces (transparent, on the common glass layer), with the holders of their coarse
 * meshes for fast frames (fillGeometry replaces a holder's geometry). */
function createSurfaces(scene) {
  const surfaces = [COLORS.g, COLORS.q].map((c) => {
    const m = onGlassLayer(new THREE.Mesh(emptyGeometry('position', 'normal'), surfaceMaterial(c)));
    m.renderOrder = 2;
    m.frustumCulled = false;
    scene.add(m);
    return m;
  });
  const coarse = surfaces.map(() => ({ geometry: emptyGeometry('position', 'normal') }));

  /** Replace surface `i`'s triangles with flat buffers from the core, and its coarse mesh
   * (`coarseMesh`: {positions, normals, indices}, drawn by fast frames) when given. */
  function setSurface(i, positions, normals, indices, coarseMesh = null) {
    fillGeometry(surfaces[i], { position: [positions, 3], normal: [normals, 3] }, indices);
    if (coarseMesh) {
      fillGeometry(
        coarse[i],
        { position: [coarseMesh.positions, 3], normal: [coarseMesh.normals, 3] },
        coarseMesh.indices,
      );
      markFast(surfaces[i], coarse[i].geometry);
    } else markFast(surfaces[i], null);
  }
  return { surfaces, setSurface };
}

/** The traced curve's components as lines (static, in both views); the active one highlighted. */
function createCurves(scene) {
  const curves = new THREE.Group();
  scene.add(curves);
  const materials = [
    new THREE.LineBasicMaterial({ color: COLORS.curve }),
    new THREE.LineBasicMaterial({ color: COLORS.curveOther }),
  ];
  const lines = [];
  for (let i = 0; i < MAX_COMPONENTS; i++) {
    const line = new THREE.Line(emptyGeometry('position'), materials[1]);
    line.renderOrder = 1;
    line.visible = false;
    line.frustumCulled = false;
    curves.add(line);
    lines.push(line);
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
      line.material = i === active ? materials[0] : materials[1];
      line.renderOrder = i === active ? 3 : 1;
    });
  }
  return { lines, materials, setCurves };
}

/** The singular points (wireframe octahedra, drawn by some scenes only) and the start point. */
function createPoints(scene, m4) {
  const singular = new THREE.InstancedMesh(
    new THREE.OctahedronGeometry(1),
    new THREE.MeshBasicMaterial({ color: COLORS.singular, wireframe: true }),
    MAX_SINGULAR,
  );
  singular.count = 0;
  singular.frustumCulled = false;
  scene.add(warmLater(singular));
  const start = new THREE.Mesh(
    new THREE.OctahedronGeometry(1),
    new THREE.MeshBasicMaterial({ color: COLORS.start, wireframe: true }),
  );
  scene.add(start);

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
  return { singular, start, setPoints };
}

/** The scene's drawable objects (see the header) in `scene`. */
export function createObjects(scene) {
  const m4 = new THREE.Matrix4();
  // One Color per hex value: THREE.Color.setHex converts from sRGB each time (measurable over
  // thousands of markers).
  const colors = new Map();
  const colorOf = (hex) => colors.get(hex) ?? colors.set(hex, new THREE.Color(hex)).get(hex);
  const { surfaces, setSurface } = createSurfaces(scene);
  const curves = createCurves(scene);
  const marks = createMarkers(scene, m4, colorOf);
  const points = createPoints(scene, m4);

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
      curves.materials[1].visible = v;
    },
    set markers(v) {
      marks.markers.linear.visible = marks.markers.velocity.visible = v;
      marks.placeCurrent('linear');
      marks.placeCurrent('velocity');
    },
  };

  /** Colours for a light (true) or dark background; the caller places the markers again. */
  function setPalette(light) {
    const p = light ? LIGHT : DARK;
    for (const k of Object.keys(COLORS)) COLORS[k] = p[k];
    curves.materials[0].color.setHex(p.curve);
    curves.materials[1].color.setHex(p.curveOther);
    points.start.material.color.setHex(p.start);
    points.singular.material.color.setHex(p.singular);
    marks.ghostMaterial.color.setHex(p.ghost);
    marks.replace();
  }

  return {
    surfaces,
    setSurface,
    setPalette,
    setCurves: curves.setCurves,
    setMarkers: marks.setMarkers,
    setGhosts: marks.setGhosts,
    setCurrent: marks.setCurrent,
    setPoints: points.setPoints,
    /** The curve lines, for picking the start point. */
    pickables: () => curves.lines.filter((l) => l.visible),
    display,
    markers: marks.markers,
  };
}
