// The scene's objects the compositor's paths treat apart, by layer mask and by the marks of
// contract.js.
import * as THREE from 'three';
import { fastGeometryOf } from './contract.js';

const _test = new THREE.Layers();

/** The transparent meshes under `glassMask` (the glass layers: surfaces, ghosts). */
export function glassObjects(scene, glassMask) {
  const out = [];
  const test = new THREE.Layers();
  test.mask = glassMask;
  scene.traverse((o) => {
    if ((o.isMesh || o.isInstancedMesh) && o.layers.test(test) && o.material?.transparent) out.push(o);
  });
  return out;
}

/** The visible objects under `mask` that have a fast geometry (contract.js markFast). */
export function fastObjects(scene, mask) {
  const out = [];
  const test = new THREE.Layers();
  test.mask = mask;
  scene.traverseVisible((o) => {
    if (fastGeometryOf(o) && o.layers.test(test)) out.push(o);
  });
  return out;
}

/** The objects under `layersMask` with a material, `except` aside. */
export function objectsOf(scene, layersMask, except = null) {
  const out = [];
  _test.mask = layersMask;
  scene.traverse((o) => {
    if (o.material && o !== except && o.layers.test(_test)) out.push(o);
  });
  return out;
}
