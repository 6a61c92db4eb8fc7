// The screen box of objects (compositor.js composite: what playback redraws of a view): their
// geometries' bounding boxes, placed and projected (the whole view when a box reaches the
// camera's near plane), 2 px wider for antialiasing.
import * as THREE from 'three';

const _test = new THREE.Layers();
const _box = new THREE.Box3();
const _p = new THREE.Vector3();
/** The box of the visible objects of `scene` under `layersMask` seen by `camera` in a view of
 * w × h device pixels: [x0, y0, x1, y1] (GL origin), or null for none. */
export function screenBox(scene, camera, layersMask, w, h) {
  _test.mask = layersMask;
  let box = null;
  scene.traverseVisible((o) => {
    if (!o.geometry || !o.layers.test(_test)) return;
    const g = o.geometry;
    // A line's points change in place (the arm's miss line): measured each time.
    if (!g.boundingBox || o.isLine) g.computeBoundingBox();
    _box.copy(g.boundingBox);
    if (_box.isEmpty()) return;
    let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
    for (let c = 0; c < 8; c++) {
      _p.set(
        c & 1 ? _box.max.x : _box.min.x,
        c & 2 ? _box.max.y : _box.min.y,
        c & 4 ? _box.max.z : _box.min.z,
      );
      _p.applyMatrix4(o.matrixWorld).applyMatrix4(camera.matrixWorldInverse);
      if (-_p.z <= camera.near) {
        [x0, y0, x1, y1] = [0, 0, w, h];
        break;
      }
      _p.applyMatrix4(camera.projectionMatrix);
      const x = ((_p.x + 1) / 2) * w;
      const y = ((_p.y + 1) / 2) * h;
      x0 = Math.min(x0, x - 2);
      y0 = Math.min(y0, y - 2);
      x1 = Math.max(x1, x + 2);
      y1 = Math.max(y1, y + 2);
    }
    if (!box) box = [x0, y0, x1, y1];
    else box = [Math.min(box[0], x0), Math.min(box[1], y0), Math.max(box[2], x1), Math.max(box[3], y1)];
  });
  if (!box) return null;
  const b = [Math.floor(box[0]), Math.floor(box[1]), Math.ceil(box[2]), Math.ceil(box[3])];
  b[0] = Math.max(0, b[0]);
  b[1] = Math.max(0, b[1]);
  b[2] = Math.min(w, b[2]);
  b[3] = Math.min(h, b[3]);
  return b[2] > b[0] && b[3] > b[1] ? b : null;
}
/** The box covering boxes a and b (either may be null). */
export const union = (a, b) =>
  !a ? b : !b ? a : [Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.max(a[2], b[2]), Math.max(a[3], b[3])];
