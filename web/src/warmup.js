// Warming up software WebGL (compositor.js warm, warmPlayback): SwiftShader turns a shader into
// machine code when it is first drawn with a render state (a Vulkan pipeline), not when it is
// linked, so a program's first draw costs tens of milliseconds of the GPU process. Drawing a
// stand-in of each kind of object on one pixel before the real objects have vertices makes them
// then.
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
