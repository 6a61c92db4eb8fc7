// The JavaScript baseline's kernels: the same work as rust/core/src/bench.rs, on the same
// scene, points and arc-length targets (taken from the wasm side's spec), with the same names.
// Never used by the app.

import { compileValue, compileJet } from './expr.mjs';
import { makeCurve, makeMarcher, marchTo, taylor } from './march.mjs';
import { makeMesher } from './mesh.mjs';

const sum3 = (p, i) => p[i] + 2 * p[i + 1] + 3 * p[i + 2];

/** The kernels for `spec` (BenchKernels.specJson()): [{name, unit, count, run() → checksum}]. */
export function makeKernels(spec) {
  const scene = spec.scene;
  const params = scene.params ?? {};
  const { g: gText, q: qText } = scene.surfaces;
  const valueOf = (text) => {
    try {
      return compileValue(text, params);
    } catch {
      // Text JS cannot take as is (e.g. -x^2): use the generated code.
      const jet = compileJet(text, params, 1);
      const out = new Float64Array(4);
      return (x, y, z) => jet(x, y, z, out);
    }
  };
  const gValue = valueOf(gText);
  const gJet1 = compileJet(gText, params, 1);
  const gJet2 = compileJet(gText, params, 2);

  // Cell centres of the lattice, x fastest (as bench.rs).
  const [lo, hi] = scene.bounds;
  const n = spec.lattice;
  const pts = new Float64Array(3 * n * n * n);
  let i = 0;
  for (let k = 0; k < n; k++)
    for (let j = 0; j < n; j++)
      for (let l = 0; l < n; l++) {
        pts[i++] = lo[0] + ((hi[0] - lo[0]) / n) * (l + 0.5);
        pts[i++] = lo[1] + ((hi[1] - lo[1]) / n) * (j + 0.5);
        pts[i++] = lo[2] + ((hi[2] - lo[2]) / n) * (k + 0.5);
      }
  const npts = pts.length / 3;

  const curve = makeCurve(gText, qText, params);
  const marcher = makeMarcher(curve, spec.maxStep);
  const st0 = marcher.start(spec.start, scene.reverse ?? false);
  const vel = Float64Array.from(spec.velTargets);
  const lin = Float64Array.from(spec.linTargets);
  const speeds = Float64Array.from(spec.velSpeeds);
  const frames = vel.length;
  const positions = new Float64Array(3 * frames);
  const residuals = new Float64Array(frames);
  const sampleSum = () => {
    let s = 0;
    for (let f = 0; f < frames; f++) s += sum3(positions, 3 * f) + residuals[f];
    return s;
  };
  const mesher = makeMesher();
  const jet = new Float64Array(10);
  const meshSum = (m) => {
    let s = m.positions.length + m.indices.length;
    for (let j = 0; j < m.normals.length; j++) s += m.normals[j];
    return s;
  };
  const size = (name) => spec.kernels.find((k) => k.name === name)?.size;

  const kernels = [
    {
      name: 'expr_value',
      unit: 'point',
      count: npts,
      run() {
        let s = 0;
        for (let j = 0; j < pts.length; j += 3) s += gValue(pts[j], pts[j + 1], pts[j + 2]);
        return s;
      },
    },
    {
      name: 'expr_jet2',
      unit: 'point',
      count: npts,
      run() {
        let s = 0;
        for (let j = 0; j < pts.length; j += 3) {
          gJet2(pts[j], pts[j + 1], pts[j + 2], jet);
          s += jet[0] + jet[1] + jet[2] + jet[3] + (jet[4] + jet[5] + jet[6] + jet[7] + jet[8] + jet[9]);
        }
        return s;
      },
    },
    // The exact march to each sequence's arc-length targets.
    ...[
      ['sample_exact', vel],
      ['sample_linear', lin],
    ].map(([name, targets]) => ({
      name,
      unit: 'sample',
      count: frames,
      run() {
        marchTo(curve, marcher, st0, targets, positions, residuals);
        return sampleSum();
      },
    })),
    {
      name: 'sample_taylor',
      unit: 'sample',
      count: frames,
      run() {
        taylor(curve, st0, speeds, 1 / scene.fps, positions, residuals);
        return sampleSum();
      },
    },
    ...['mesh_64', 'mesh_128'].map((name) => ({
      name,
      unit: 'mesh',
      count: 1,
      run: () => meshSum(mesher.mesh(gValue, gJet1, scene.bounds, size(name))),
    })),
  ];

  /** Cross-checks against the wasm results: exact positions, mesh counts. */
  function checks() {
    marchTo(curve, marcher, st0, vel, positions, residuals);
    const m = mesher.mesh(gValue, gJet1, scene.bounds, size('mesh_64'));
    return { exactPositions: positions.slice(), meshCounts: [m.positions.length / 3, m.indices.length / 3] };
  }

  return { kernels, checks };
}
