// Warming up software WebGL (compositor.js warm, warmRest, warmFull, warmPlayback): SwiftShader
// turns a shader into machine code when it is first drawn with a render state (a Vulkan
// pipeline), not when it is linked, so a program's first draw costs the GPU process a long
// while (for each kind of object, an instanced Lambert marker the most). Drawing a stand-in of
// each kind of object on one pixel before the real objects have vertices makes them then.
import * as THREE from 'three';

/** One object of each kind in `scene` (meshes, lines, points with one material, for which
 * `keep(o)` holds): a kind is a material, an object type and a geometry's attribute names. */
export function objectKinds(scene, keep = () => true) {
  const kinds = new Map();
  scene.traverse((o) => {
    if (!(o.isMesh || o.isLine || o.isPoints) || !o.material || Array.isArray(o.material) || !keep(o)) return;
    const key = [o.material.uuid, o.type, ...Object.keys(o.geometry.attributes), Boolean(o.geometry.index)];
    if (!kinds.has(key.join())) kinds.set(key.join(), o);
  });
  return [...kinds.values()];
}

/** A copy of mesh, line or points `o` drawing one triangle with the attributes of `o`'s
 * geometry (their types and sizes: the pipeline's vertex layout), its material and layers. */
export function standIn(o) {
  const g = new THREE.BufferGeometry();
  for (const [name, a] of Object.entries(o.geometry.attributes)) {
    const array = new a.array.constructor(3 * a.itemSize);
    if (name === 'position') array.set([0, 0, 0, 1e-3, 0, 0, 0, 1e-3, 0].slice(0, array.length));
    g.setAttribute(name, new THREE.BufferAttribute(array, a.itemSize, a.normalized));
  }
  if (o.geometry.index) g.setIndex([0, 1, 2]);
  let c;
  if (o.isInstancedMesh) {
    c = new THREE.InstancedMesh(g, o.material, 1);
    if (o.instanceColor) c.setColorAt(0, new THREE.Color());
  } else if (o.isMesh) c = new THREE.Mesh(g, o.material);
  else if (o.isLineSegments) c = new THREE.LineSegments(g, o.material);
  else if (o.isLineLoop) c = new THREE.LineLoop(g, o.material);
  else if (o.isLine) c = new THREE.Line(g, o.material);
  else c = new THREE.Points(g, o.material);
  c.layers.mask = o.layers.mask;
  c.renderOrder = o.renderOrder;
  c.frustumCulled = false;
  return c;
}

/** A layer no object of the page uses: stand-ins are drawn on it one at a time. */
const WARM_LAYER = 31;

/** Draw a stand-in of each kind of object of `scene` for which `keep(o)` holds, each alone
 * (the scene's lights must light every layer), into one of two targets of one pixel made by
 * `makeTarget()` (in the formats of the frames to come: their render states are made, and the
 * clears and multisample resolves cost nothing). `render(rt, layersMask)` draws the scene;
 * `copy(rt, texture)` draws a texture into a target. Each kind goes into the other target than
 * the one before and is flushed: that ends the render pass before it (ANGLE holds a flush back
 * while one is open), so that SwiftShader makes each kind's machine code on its own threads
 * while this thread sets up the next; the last is ended by a copy of it. `options.singlePass`:
 * double-sided transparent materials drawn in one pass, as fast frames draw them. */
export function warmKinds(renderer, scene, keep, { makeTarget, render, copy, singlePass = false }) {
  const stand = objectKinds(scene, keep).map(standIn);
  if (!stand.length) return;
  const rts = [makeTarget(), makeTarget()];
  const gl = renderer.getContext();
  const glass = singlePass ? stand.filter((c) => c.material.transparent && !c.material.forceSinglePass) : [];
  for (const c of glass) c.material.forceSinglePass = true;
  try {
    stand.forEach((c, k) => {
      c.layers.set(WARM_LAYER);
      scene.add(c);
      try {
        render(rts[k % 2], 1 << WARM_LAYER);
      } finally {
        scene.remove(c);
      }
      gl.flush();
    });
    copy(rts[stand.length % 2], rts[(stand.length - 1) % 2].texture);
    renderer.setRenderTarget(null);
    gl.flush();
  } finally {
    for (const c of glass) c.material.forceSinglePass = false;
    for (const c of stand) {
      c.geometry.dispose();
      c.dispose?.();
    }
    for (const rt of rts) rt.dispose();
  }
}

const _v = new THREE.Vector3();
const _q = new THREE.Quaternion();

/** Draw a stand-in of each kind of object of `scene` for which `keep(o)` holds onto the canvas,
 * behind `camera` (clipped: no pixel changes): the canvas's formats are not a target's, and
 * what is drawn straight onto it (playback's arrows, compositor.js composite) has render states
 * of its own, made at the first playback frame otherwise (which then costs more than the next). */
export function warmOnCanvas(renderer, scene, camera, keep) {
  const stand = objectKinds(scene, keep).map(standIn);
  if (!stand.length) return;
  camera.updateMatrixWorld();
  const behind = _v.set(0, 0, 10).applyQuaternion(camera.getWorldQuaternion(_q));
  behind.add(camera.getWorldPosition(new THREE.Vector3()));
  const mask = camera.layers.mask;
  const auto = renderer.autoClear;
  for (const c of stand) {
    c.position.copy(behind);
    c.layers.set(WARM_LAYER);
    scene.add(c);
  }
  try {
    renderer.setRenderTarget(null);
    renderer.autoClear = false;
    camera.layers.mask = 1 << WARM_LAYER;
    renderer.render(scene, camera);
  } finally {
    camera.layers.mask = mask;
    renderer.autoClear = auto;
    for (const c of stand) {
      scene.remove(c);
      c.geometry.dispose();
      c.dispose?.();
    }
  }
}
