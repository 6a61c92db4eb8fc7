// The page's view model (web/src/compute/viewModel.js) and the three.js arc table it applies
// (arcTable.js, catmullRom.js): what the page derives from a bundle, without writing to it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CatmullRomCurve3, Vector3 } from 'three';
import { setLayout } from '../../web/src/compute/layout.js';
import { toViewModel, radiusOf } from '../../web/src/compute/viewModel.js';
import { freezeBundle } from '../../web/src/compute/bundle.js';
import { ARC_DIVISIONS, ARC_LABEL } from '../../web/src/compute/arcTable.js';
import { arcLengths, parameterAt, pointAtParameter } from '../../web/src/compute/catmullRom.js';

// A frame record: t, s, then the tangent k; an error record: residual, position, timing.
const F = { Stride: 5, Time: 0, S: 1, K: 2 };
const E = { Stride: 3, Residual: 0, Position: 1, Timing: 2 };
setLayout({ frame: F, errors: E });

const R = 0.8;
const Z = 0.6;
const circle = (a) => [R * Math.cos(a), R * Math.sin(a), Z];

/** A bundle of `count` exact samples on the circle x² + y² = R², z = Z, spaced evenly in arc
 * length from angle 0, with the circle traced as `traced` points (a closed component). */
function circleBundle({ count = 40, traced = 48, method = 'exact', trace = true } = {}) {
  const positions = new Float64Array(3 * count);
  const s = new Float64Array(count);
  const frames = new Float64Array(count * F.Stride);
  const L = 2 * Math.PI * R * 0.9; // most of one turn
  for (let n = 0; n < count; n++) {
    s[n] = (n * L) / (count - 1);
    const a = s[n] / R;
    positions.set(circle(a), 3 * n);
    frames.set([n / 10, s[n], -Math.sin(a), Math.cos(a), 0], n * F.Stride);
  }
  const comp = new Float64Array(3 * traced);
  for (let i = 0; i < traced; i++) comp.set(circle((2 * Math.PI * i) / traced), 3 * i);
  const own = new Float64Array(count * E.Stride).fill(1e-9);
  return {
    method,
    count,
    scene: { method, fps: 10 },
    bounds: new Float64Array([-1, -2, -3, 1, 2, 3]),
    velocity: { positions, s, frames, t: s, arm: null },
    linear: { positions: positions.slice(), s, frames, t: s, arm: null },
    exact: method === 'exact' ? null : positions.slice(),
    errors: new Float64Array([1e-12, 1e-9, 1e-10]),
    frameErrors: own,
    trace: trace ? { components: [comp], closed: [true], active: 0 } : null,
    meshes: null,
  };
}

test('the scene radius is half the diagonal of the bounds', () => {
  assert.equal(radiusOf([0, 0, 0, 2, 3, 6]), 3.5); // 0.5 · √(4 + 9 + 36)
  const b = circleBundle();
  assert.equal(toViewModel(b, null, '').radius, 0.5 * Math.hypot(2, 4, 6));
});

test('a bundle without a trace keeps the curves drawn before; one with a trace brings its own', () => {
  const first = toViewModel(circleBundle(), null, '');
  assert.equal(first.components, first.bundle.trace.components);
  assert.deepEqual(first.closed, [true]);
  const next = toViewModel(circleBundle({ trace: false }), first, '');
  assert.equal(next.components, first.components, 'carried over from the previous view model');
  assert.equal(next.closed, first.closed);
  const none = toViewModel(circleBundle({ trace: false }), null, '');
  assert.deepEqual([none.components, none.closed], [[], []], 'nothing drawn before: no curves');
  const own = circleBundle();
  assert.equal(toViewModel(own, first, '').components, own.trace.components);
});

test('the page method applies to a bundle solved with method exact only', () => {
  const exact = circleBundle();
  const plain = toViewModel(exact, null, '');
  assert.equal(plain.arc, null);
  assert.equal(plain.methodLabel, null);
  assert.equal(plain.exact, null);
  assert.equal(plain.errors, exact.errors, "without the page method: the bundle's own part");
  const arc = toViewModel(exact, null, 'three-arc');
  assert.equal(arc.methodLabel, ARC_LABEL);
  assert.equal(arc.arc.length, exact.velocity.positions.length);
  assert.equal(arc.exact, exact.velocity.positions, 'the ghosts are the exact samples');
  assert.ok(Number.isNaN(arc.errors[0]), 'no residual');
  assert.notEqual(arc.frameErrors, exact.frameErrors);
  const taylor = circleBundle({ method: 'taylor' });
  const t = toViewModel(taylor, null, 'three-arc');
  assert.equal(t.arc, null, 'not on method taylor');
  assert.equal(t.exact, taylor.exact);
  assert.equal(t.errors, taylor.errors);
  assert.equal(t.frameErrors, taylor.frameErrors);
  // The page method switched off again: derived from the same bundle, its own part is back.
  const back = toViewModel(arc.bundle, arc, '');
  assert.equal(back.arc, null);
  assert.equal(back.errors, exact.errors);
  assert.equal(back.frameErrors, exact.frameErrors);
});

test('the input is not written to: a deep-frozen bundle works, the view model is frozen', () => {
  const b = freezeBundle(circleBundle());
  assert.ok(Object.isFrozen(b) && Object.isFrozen(b.velocity) && Object.isFrozen(b.trace.components));
  const before = JSON.stringify(b, (k, v) => (ArrayBuffer.isView(v) ? Array.from(v) : v));
  const keys = Object.keys(b).sort();
  const prev = freezeBundle(toViewModel(b, null, 'three-arc'));
  const vm = toViewModel(freezeBundle(circleBundle({ trace: false })), prev, 'three-arc');
  toViewModel(b, vm, '');
  assert.deepEqual(Object.keys(b).sort(), keys, 'no field added to the bundle');
  assert.equal(
    JSON.stringify(b, (k, v) => (ArrayBuffer.isView(v) ? Array.from(v) : v)),
    before,
  );
  assert.ok(Object.isFrozen(vm));
  const again = toViewModel(b, vm, '');
  assert.equal(again.velocity, b.velocity, 'sequences and typed arrays shared, not copied');
  assert.equal(again.bounds, b.bounds);
  assert.equal(vm.bundle.velocity, vm.velocity, 'typed arrays and sequences shared, not copied');
});

test("the arc-table samples are three's CatmullRomCurve3.getPointAt on its 200-chord table", () => {
  const b = circleBundle({ count: 57, traced: 31 });
  const vm = toViewModel(b, null, 'three-arc');
  // Independently: three itself, through the traced points from the start (angle 0, direction
  // of increasing angle: the component as traced), closed, default arcLengthDivisions.
  const comp = b.trace.components[0];
  const pts = [];
  for (let i = 0; i < comp.length / 3; i++) pts.push(new Vector3().fromArray(comp, 3 * i));
  const curve = new CatmullRomCurve3(pts, true);
  assert.equal(curve.arcLengthDivisions, ARC_DIVISIONS);
  const L = curve.getLength();
  assert.equal(vm.arcLength, L);
  const vel = b.velocity;
  let maxP = 0;
  let maxS = 0;
  for (let n = 0; n < b.count; n++) {
    const u = (vel.s[n] - vel.s[0]) / L;
    const p = curve.getPointAt(u - Math.floor(u), new Vector3());
    assert.deepEqual(Array.from(vm.arc.subarray(3 * n, 3 * n + 3)), p.toArray(), `frame ${n}`);
    const d = p.clone().sub(new Vector3().fromArray(vel.positions, 3 * n));
    const k = new Vector3().fromArray(vel.frames, n * F.Stride + F.K);
    assert.equal(vm.frameErrors[n * E.Stride + E.Position], d.length());
    assert.equal(vm.frameErrors[n * E.Stride + E.Timing], Math.abs(d.dot(k)));
    maxP = Math.max(maxP, d.length());
    maxS = Math.max(maxS, Math.abs(d.dot(k)));
  }
  assert.deepEqual(Array.from(vm.errors.subarray(1)), [maxP, maxS]);
  // The table's error is real (the point of the method) and, on a circle, along the curve.
  assert.ok(maxP > 1e-6 && maxS > 0.5 * maxP, `position ${maxP}, timing ${maxS}`);
});

test('an open component: the samples run from the start the way the motion goes', () => {
  const b = circleBundle({ count: 20, traced: 40 });
  // The traced arc from angle 0.9·2π back to 0 (reversed), open: the table must run it
  // backwards from the start at angle 0 — the motion's direction.
  const comp = b.trace.components[0];
  const n = comp.length / 3;
  const rev = new Float64Array(comp.length);
  for (let i = 0; i < n; i++) rev.set(comp.subarray(3 * i, 3 * i + 3), 3 * (n - 1 - i));
  const open = { ...b, trace: { components: [rev], closed: [false], active: 0 } };
  const vm = toViewModel(open, null, 'three-arc');
  assert.ok(Math.hypot(...[0, 1, 2].map((k) => vm.arc[k] - b.velocity.positions[k])) < 1e-12, 'at the start');
  for (let m = 1; m < b.count; m++) {
    const [x, y] = vm.arc.subarray(3 * m, 3 * m + 2);
    const a = Math.atan2(y, x);
    const want = b.velocity.s[m] / R;
    assert.ok(Math.abs(Math.hypot(x, y) - R) < 1e-3, `frame ${m} on the circle`);
    assert.ok(
      Math.abs(((a - want + 3 * Math.PI) % (2 * Math.PI)) - Math.PI) < 0.05,
      `frame ${m} at angle ${a}`,
    );
  }
});

test("catmullRom.js is three's curve to the bit: open, closed, a repeated point, both ends", () => {
  // A wavy open polyline with a point repeated (three's safety check for dt < 1e-4).
  const raw = [
    [0, 0, 0],
    [1, 0.2, 0],
    [1, 0.2, 0],
    [2, 1, 0.5],
    [2.5, 0.3, 1],
    [3, -0.4, 1.2],
  ];
  const flat = Float64Array.from(raw.flat());
  for (const closed of [false, true]) {
    const curve = new CatmullRomCurve3(
      raw.map((p) => new Vector3(...p)),
      closed,
    );
    const table = arcLengths(flat, closed, ARC_DIVISIONS);
    assert.deepEqual(Array.from(table), curve.getLengths(), `closed ${closed}: the table`);
    for (const u of [0, 0.1, 0.25, 1 / 3, 0.5, 0.999, 1]) {
      const want = curve.getPointAt(u).toArray();
      assert.deepEqual(
        pointAtParameter(flat, closed, parameterAt(table, u)),
        want,
        `closed ${closed}, u ${u}`,
      );
    }
  }
});
