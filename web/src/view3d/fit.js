// The camera's automatic framing (cameraRig.js fitPoints): where to stand, looking along a fixed
// direction, so that a set of points fills both views. Pure (reads the camera's up, fov and
// aspect; moves nothing).
import * as THREE from 'three';

const _right = new THREE.Vector3();
const _upv = new THREE.Vector3();
const _p = new THREE.Vector3();

/** The camera looking along −`viewDir` (a unit vector pointing at the camera) at `center`
 * from `dist` sees every point of `arrays` (flat xyz arrays) within 0.8 of its half-field of
 * view (as tangents) across and up: { center, dist, radius } (radius: the points' bounding-box
 * half diagonal), or null for no points. */
export function fitView(arrays, camera, viewDir) {
  const box = new THREE.Box3();
  for (const a of arrays) for (let i = 0; i + 2 < a.length; i += 3) box.expandByPoint(_p.fromArray(a, i));
  if (box.isEmpty()) return null;
  const center = box.getCenter(new THREE.Vector3());
  _right.crossVectors(camera.up, viewDir).normalize(); // viewDir points at the camera
  _upv.crossVectors(viewDir, _right).normalize();
  const tv = Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2) * 0.8;
  const th = tv * camera.aspect;
  // The view frame's axes as numbers: the loops below run over up to ~25,000 points (a
  // 100,001-frame scene), and Vector3 calls made that a long task. The re-aiming passes read
  // every `step`-th point (at most ~4,000 in all); the last pass, the fit itself, reads all.
  const total = arrays.reduce((n, a) => n + Math.floor(a.length / 3), 0);
  const coarse = Math.max(1, Math.ceil(total / 4000));
  const { x: wx, y: wy, z: wz } = viewDir;
  const { x: rx, y: ry, z: rz } = _right;
  const { x: ux, y: uy, z: uz } = _upv;
  // The nearest distance at which every point fits, then re-aim at the middle of what the
  // camera sees (slopes x/(D − w), y/(D − w) in the view frame) and fit again.
  let dist = 0;
  for (let pass = 0; pass < 4; pass++) {
    dist = 0;
    const { x: cx, y: cy, z: cz } = center;
    const step = 3 * (pass === 3 ? 1 : coarse);
    for (const a of arrays) {
      for (let i = 0; i + 2 < a.length; i += step) {
        const px = a[i] - cx;
        const py = a[i + 1] - cy;
        const pz = a[i + 2] - cz;
        const w = px * wx + py * wy + pz * wz;
        const r = Math.abs(px * rx + py * ry + pz * rz);
        const u = Math.abs(px * ux + py * uy + pz * uz);
        dist = Math.max(dist, w + r / th, w + u / tv);
      }
    }
    if (pass === 3) break;
    let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const a of arrays) {
      for (let i = 0; i + 2 < a.length; i += step) {
        const px = a[i] - cx;
        const py = a[i + 1] - cy;
        const pz = a[i + 2] - cz;
        const depth = Math.max(dist - (px * wx + py * wy + pz * wz), 1e-9);
        const sx = (px * rx + py * ry + pz * rz) / depth;
        const sy = (px * ux + py * uy + pz * uz) / depth;
        if (sx < x0) x0 = sx;
        if (sx > x1) x1 = sx;
        if (sy < y0) y0 = sy;
        if (sy > y1) y1 = sy;
      }
    }
    center.addScaledVector(_right, ((x0 + x1) / 2) * dist).addScaledVector(_upv, ((y0 + y1) / 2) * dist);
  }
  return { center, dist, radius: Math.max(box.getSize(_p).length() / 2, 1e-6) };
}
