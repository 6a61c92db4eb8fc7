// The tour's own objects in the velocity view: the osculating circle (step 4), eq. (10)'s three
// terms head to tail with the sample and the next exact sample (step 6).
import * as THREE from 'three';
import { LAYER_VELOCITY } from '../render/layers.js';
import { layout } from '../compute/layout.js';
import { ARROW_COLORS } from '../view3d/overlay.js';

/** The tour's own objects in the velocity view: the osculating circle, eq. (10)'s three
 * terms and the next exact sample. */
export function createVisuals(scene) {
  const group = new THREE.Group();
  const circleGeo = new THREE.BufferGeometry();
  circleGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(129 * 3), 3));
  const circle = new THREE.Line(circleGeo, new THREE.LineBasicMaterial({ color: ARROW_COLORS.c }));
  circle.frustumCulled = false;
  const light = document.documentElement.dataset.theme === 'light';
  const ink = light ? 0x111111 : 0xffffff;
  const terms = [ink, ARROW_COLORS.c, 0x9e9e9e].map((color) => {
    const a = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, color);
    a.traverse((o) => o.material && ((o.material.depthTest = false), (o.renderOrder = 12)));
    return a;
  });
  const next = new THREE.Mesh(
    new THREE.TorusGeometry(1, 0.18, 8, 24),
    new THREE.MeshBasicMaterial({ color: ink, depthTest: false }),
  );
  const here = new THREE.Mesh(
    new THREE.SphereGeometry(1, 12, 8),
    new THREE.MeshBasicMaterial({ color: 0xff4081 }),
  );
  group.add(circle, ...terms, next, here);
  group.traverse((o) => o.layers.set(LAYER_VELOCITY));
  scene.add(group);
  const _p = new THREE.Vector3();
  const _d = new THREE.Vector3();
  const _u = new THREE.Vector3();
  const _w = new THREE.Vector3();
  return {
    /** Show what step `s` draws at frame record f[i..]; `nextP` the next exact sample. */
    show(s, f, i, nextP) {
      const F = layout.frame;
      circle.visible = false;
      terms.forEach((a) => (a.visible = false));
      next.visible = false;
      here.visible = false;
      _p.fromArray(f, i + F.P);
      if (s.circle) {
        _d.fromArray(f, i + F.C);
        const kappa = _d.length();
        if (kappa > 1e-9) {
          const r = 1 / kappa;
          const centre = _w.copy(_p).addScaledVector(_d, r * r);
          _u.fromArray(f, i + F.K).normalize();
          _d.normalize();
          const pos = circleGeo.attributes.position;
          for (let j = 0; j <= 128; j++) {
            const a = (j / 128) * 2 * Math.PI;
            // p = centre − r·ĉ at a = 0, along k first.
            pos.setXYZ(
              j,
              centre.x + r * (-Math.cos(a) * _d.x + Math.sin(a) * _u.x),
              centre.y + r * (-Math.cos(a) * _d.y + Math.sin(a) * _u.y),
              centre.z + r * (-Math.cos(a) * _d.z + Math.sin(a) * _u.z),
            );
          }
          pos.needsUpdate = true;
          circle.visible = true;
        }
      }
      if (s.terms) {
        const start = _w.copy(_p);
        let total = 0;
        for (const key of ['TermV', 'TermC', 'TermA'])
          total += Math.hypot(...f.subarray(i + F[key], i + F[key] + 3));
        [F.TermV, F.TermC, F.TermA].forEach((off, j) => {
          _d.fromArray(f, i + off);
          const len = _d.length();
          const a = terms[j];
          if (len > 1e-15) {
            a.position.copy(start);
            a.setDirection(_d.clone().normalize());
            const head = Math.min(0.25 * len, 0.06 * total);
            a.setLength(len, head, head * 0.5);
            a.visible = true;
          }
          start.add(_d);
        });
        here.position.copy(_p);
        here.scale.setScalar(0.04 * total);
        here.visible = true;
        if (nextP) {
          next.position.fromArray(nextP);
          next.scale.setScalar(0.08 * total);
          next.lookAt(next.position.clone().add(_u.fromArray(f, i + F.K)));
          next.visible = true;
        }
      }
    },
    dispose() {
      scene.remove(group);
      group.traverse((o) => {
        o.geometry?.dispose();
        o.material?.dispose();
      });
    },
  };
}
