// The scene's drawable objects: both surfaces, the traced curve, and the sample markers of each
// sequence (linear markers only in the left view, velocity markers only in the right one).
import * as THREE from 'three';
import { LAYER_LINEAR, LAYER_VELOCITY } from './views.js';

export const COLORS = {
  g: 0x5c6bc0,
  q: 0x26a69a,
  curve: 0xffffff,
  curveOther: 0x8a8f98,
  linear: 0x4fc3f7,
  velocity: 0xffb74d,
  current: 0xff4081,
};

function surfaceMaterial(color) {
  return new THREE.MeshStandardMaterial({
    color,
    transparent: true,
    opacity: 0.38,
    side: THREE.DoubleSide,
    depthWrite: false,
    roughness: 0.6,
    metalness: 0.0,
  });
}

export function createObjects(scene) {
  const surfaces = [COLORS.g, COLORS.q].map((c) => {
    const m = new THREE.Mesh(new THREE.BufferGeometry(), surfaceMaterial(c));
    m.renderOrder = 2;
    scene.add(m);
    return m;
  });
  const curves = new THREE.Group();
  scene.add(curves);

  const markerGeo = new THREE.SphereGeometry(1, 12, 8);
  const markers = {};
  for (const [name, layer] of [
    ['linear', LAYER_LINEAR],
    ['velocity', LAYER_VELOCITY],
  ]) {
    const mat = new THREE.MeshStandardMaterial({ color: COLORS[name], roughness: 0.4 });
    const mesh = new THREE.InstancedMesh(markerGeo, mat, 1);
    mesh.layers.set(layer);
    mesh.count = 0;
    mesh.frustumCulled = false;
    scene.add(mesh);
    markers[name] = mesh;
  }

  /** Replace surface `i`'s geometry with flat buffers from the core. */
  function setSurface(i, positions, normals, indices) {
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geo.setAttribute('normal', new THREE.BufferAttribute(normals, 3));
    geo.setIndex(new THREE.BufferAttribute(indices, 1));
    surfaces[i].geometry.dispose();
    surfaces[i].geometry = geo;
  }

  /** Draw curve components (arrays of Float64Array xyz); component `active` highlighted. */
  function setCurves(components, closed, active) {
    for (const c of curves.children) c.geometry.dispose();
    curves.clear();
    components.forEach((pts, i) => {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(pts), 3));
      const mat = new THREE.LineBasicMaterial({
        color: i === active ? COLORS.curve : COLORS.curveOther,
      });
      const line = closed[i] ? new THREE.LineLoop(geo, mat) : new THREE.Line(geo, mat);
      line.renderOrder = 1;
      curves.add(line);
    });
  }

  const m4 = new THREE.Matrix4();
  const color = new THREE.Color();
  /** Place one marker per sample (xyz Float64Array); `current` is highlighted. */
  function setMarkers(name, xyz, radius, current = -1) {
    const n = xyz.length / 3;
    let mesh = markers[name];
    if (mesh.instanceMatrix.count < n) {
      const bigger = new THREE.InstancedMesh(
        mesh.geometry,
        mesh.material,
        Math.max(n, 2 * mesh.instanceMatrix.count),
      );
      bigger.layers.mask = mesh.layers.mask;
      bigger.frustumCulled = false;
      mesh.parent.add(bigger);
      mesh.parent.remove(mesh);
      mesh.dispose();
      markers[name] = mesh = bigger;
    }
    for (let i = 0; i < n; i++) {
      const r = i === current ? radius * 1.8 : radius;
      m4.makeScale(r, r, r).setPosition(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      mesh.setMatrixAt(i, m4);
      mesh.setColorAt(i, color.setHex(i === current ? COLORS.current : COLORS[name]));
    }
    mesh.count = n;
    mesh.instanceMatrix.needsUpdate = true;
    if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
  }

  return { surfaces, setSurface, setCurves, setMarkers };
}
