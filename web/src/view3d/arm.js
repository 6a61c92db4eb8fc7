// The arm of one view: upper arm, forearm and hand as cylinders between the joints, the joints
// as spheres, driven by the core's arm poses (layout.arm, the ArmField enum of rust/wasm:
// shoulder, elbow, wrist, hand tip xyz, reached 1/0, distance to the target). A frame whose
// target is out of reach draws a red line from the hand tip to the target. show(n) only moves
// existing objects.
import * as THREE from 'three';
import { layout } from '../compute/layout.js';
import { onMovingLayer } from '../render/contract.js';

/** The joints in layout.arm, shoulder to hand tip. */
const JOINT_FIELDS = ['Shoulder', 'Elbow', 'Wrist', 'Tip'];
const SEGMENT = 0xc9ced6;
const MISS = 0xe53935;

const _a = new THREE.Vector3();
const _b = new THREE.Vector3();
const _d = new THREE.Vector3();
const _up = new THREE.Vector3(0, 1, 0);
const WIDTHS = [1, 0.8, 0.5]; // upper arm, forearm, hand (× radius)
const JOINTS = [1.5, 1.25, 1.05, 0.7]; // shoulder, elbow, wrist, tip (× radius)

export function createArm(scene, layer, jointColor) {
  const group = new THREE.Group();
  group.visible = false;
  scene.add(group);
  const cyl = new THREE.CylinderGeometry(1, 1, 1, 20, 1); // along +y, centred
  const ball = new THREE.SphereGeometry(1, 20, 12);
  const segMat = new THREE.MeshLambertMaterial({ color: SEGMENT });
  const jointMat = new THREE.MeshLambertMaterial({ color: jointColor });
  const segments = [0, 1, 2].map(() => new THREE.Mesh(cyl, segMat));
  const joints = [0, 1, 2, 3].map(() => new THREE.Mesh(ball, jointMat));
  const base = new THREE.Mesh(cyl, segMat);
  const missGeo = new THREE.BufferGeometry();
  missGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
  const miss = new THREE.Line(missGeo, new THREE.LineBasicMaterial({ color: MISS }));
  miss.frustumCulled = false;
  // Moved every frame: on the view's moving layer.
  for (const o of [...segments, ...joints, base, miss]) group.add(onMovingLayer(o, layer));

  /** The poses and targets shown (null: none), the segments' radius, whether the arm is shown. */
  const state = { poses: null, targets: null, radius: 0.02, enabled: true };

  function placeCylinder(mesh, a, b, r) {
    _d.subVectors(b, a);
    const len = _d.length();
    mesh.position.addVectors(a, b).multiplyScalar(0.5);
    if (len > 1e-12) mesh.quaternion.setFromUnitVectors(_up, _d.multiplyScalar(1 / len));
    mesh.scale.set(r, Math.max(len, 1e-9), r);
  }

  /** Poses (Float64Array, layout.arm.Stride per frame) or null to hide the arm; `xyz` are the
   * targets. */
  function setPoses(p, xyz, sceneRadius) {
    state.poses = p && p.length >= layout.arm.Stride ? p : null;
    state.targets = xyz;
    group.visible = state.enabled && state.poses !== null;
    if (!state.poses) return;
    // Segment thickness from the arm's own size: the summed bone lengths of frame 0.
    let total = 0;
    for (let j = 0; j < 3; j++) {
      _a.fromArray(state.poses, layout.arm[JOINT_FIELDS[j]]);
      _b.fromArray(state.poses, layout.arm[JOINT_FIELDS[j + 1]]);
      total += _a.distanceTo(_b);
    }
    state.radius = Math.min(Math.max(total * 0.022, sceneRadius * 0.004), sceneRadius * 0.03);
  }

  /** Move the arm to frame n. */
  function show(n) {
    if (!state.poses) return;
    const A = layout.arm;
    const count = state.poses.length / A.Stride;
    const i = Math.min(Math.max(n, 0), count - 1) * A.Stride;
    for (let j = 0; j < 3; j++) {
      _a.fromArray(state.poses, i + A[JOINT_FIELDS[j]]);
      _b.fromArray(state.poses, i + A[JOINT_FIELDS[j + 1]]);
      placeCylinder(segments[j], _a, _b, state.radius * WIDTHS[j]);
    }
    for (let j = 0; j < 4; j++) {
      joints[j].position.fromArray(state.poses, i + A[JOINT_FIELDS[j]]);
      joints[j].scale.setScalar(state.radius * JOINTS[j]);
    }
    // A short pedestal under the shoulder: the arm's root.
    _a.fromArray(state.poses, i + A.Shoulder);
    _b.copy(_a);
    _b.z -= state.radius * 6;
    placeCylinder(base, _b, _a, state.radius * 2.2);
    const reached = state.poses[i + A.Reached] > 0.5;
    miss.visible = !reached && state.targets !== null;
    if (miss.visible) {
      const arr = missGeo.attributes.position.array;
      for (let k = 0; k < 3; k++) {
        arr[k] = state.poses[i + A.Tip + k];
        arr[3 + k] = state.targets[3 * n + k];
      }
      missGeo.attributes.position.needsUpdate = true;
    }
  }

  return {
    setPoses,
    show,
    set enabled(v) {
      state.enabled = v;
      group.visible = v && state.poses !== null;
    },
    get visible() {
      return group.visible;
    },
  };
}
