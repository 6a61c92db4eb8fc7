// The speed editor's knot rules (web/src/ui/knotModel.js), without a canvas: a plot frame maps
// data to pixels as the editor's does.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as K from '../../web/src/ui/knotModel.js';
import { frameOf } from '../../web/src/plots/plotkit.js';
import { layout as bufferLayout } from '../../web/src/compute/layout.js';

/** Three knots over [0, 2], the plotted ranges of a duration of 2 and no curve, and a
 * 200 × 100 px plot of t ∈ [0, 2], v ∈ [0, vMax]. */
function setup(
  knots = [
    [0, 1],
    [1, 2],
    [2, 1],
  ],
  interp = 'linear',
) {
  const m = K.loadProfile({ interp, knots });
  const view = K.viewOf(m.knots, 2, new Float64Array(0));
  const f = frameOf({ x: 0, y: 0, w: 200, h: 100 }, view.tRange[0], view.tRange[1], 0, view.vMax);
  return { m, view, f };
}
const ts = (m) => m.knots.map((k) => k.t);

test('a click adds a knot in t order, selected, with v ≥ 0; none next to a knot or off the plot', () => {
  const { m, f } = setup();
  const added = K.addAt(m, f, f.px(1.5), f.py(0.7));
  assert.equal(added.knots.length, 4);
  assert.ok(Math.abs(added.knots[2].t - 1.5) < 1e-12, `t = ${added.knots[2].t}`);
  assert.equal(added.selected, 2);
  assert.ok(Math.abs(added.knots[2].v - 0.7) < 1e-12);
  assert.deepEqual(m.knots.length, 3, 'the model it came from is unchanged');
  // Below the axis (inside the plot rectangle's bottom edge): v clamps to 0.
  const low = K.addAt(m, f, f.px(0.5), f.rect.y + f.rect.h);
  assert.equal(low.knots[1].v, 0);
  // On a plot reaching below v = 0, a click there still adds v = 0.
  const below = frameOf(f.rect, f.x0, f.x1, -1, f.y1);
  assert.equal(K.addAt(m, below, below.px(0.5), below.py(-0.5)).knots[1].v, 0);
  // Within NEAR_PX of a knot in x, or outside the plot: nothing.
  assert.equal(K.addAt(m, f, f.px(1) + K.NEAR_PX - 0.5, f.py(0.2)), null);
  assert.equal(K.addAt(m, f, f.rect.x + f.rect.w + 1, f.py(0.2)), null);
});

test('a drag keeps the knot between its neighbours (a thousandth of the span away) and 0 ≤ v ≤ vMax', () => {
  const { m, view } = setup();
  const eps = (view.tRange[1] - view.tRange[0]) / 1000;
  const right = K.dragTo(m, 1, 5, 99, view);
  assert.ok(Math.abs(right.knots[1].t - (2 - eps)) < 1e-12, `t = ${right.knots[1].t}`);
  assert.equal(right.knots[1].v, view.vMax);
  const left = K.dragTo(m, 1, -5, -3, view);
  assert.ok(Math.abs(left.knots[1].t - eps) < 1e-12);
  assert.equal(left.knots[1].v, 0);
  // An end knot stays within the plotted span.
  assert.equal(K.dragTo(m, 2, 7, 1, view).knots[2].t, view.tRange[1]);
  assert.equal(K.dragTo(m, 0, -7, 1, view).knots[0].t, view.tRange[0]);
});

test('delete removes the knot and selects the next, never below MIN_KNOTS; a key on Delete says so', () => {
  const { m, view } = setup();
  const r = K.remove(m, 1);
  assert.deepEqual(ts(r), [0, 2]);
  assert.equal(r.selected, 1);
  assert.equal(K.remove(K.remove(m, 2), 0), null, 'two knots are the fewest');
  assert.equal(K.remove(m, -1), null);
  assert.equal(K.remove(m, 3), null);
  assert.deepEqual(K.keyEdit({ ...r, selected: 0 }, 'Delete', false, view).change, 'none');
  assert.deepEqual(K.keyEdit({ ...m, selected: 2 }, 'Backspace', false, view).change, 'remove');
});

test('keyboard nudges: ↑↓ by 2 % of vMax (Shift 5×, v ≥ 0), ←→ by 1 % of the span, clamped to the neighbours', () => {
  const { m, view } = setup();
  const s = { ...m, selected: 1 };
  const up = K.keyEdit(s, 'ArrowUp', false, view);
  assert.equal(up.change, 'edit');
  assert.ok(Math.abs(up.model.knots[1].v - (2 + 0.02 * view.vMax)) < 1e-12);
  const big = K.keyEdit(s, 'ArrowDown', true, view).model.knots[1].v;
  assert.ok(Math.abs(big - (2 - 0.1 * view.vMax)) < 1e-12);
  let z = s;
  for (let i = 0; i < 20; i++) z = K.keyEdit(z, 'ArrowDown', true, view).model;
  assert.equal(z.knots[1].v, 0, 'v stops at 0');
  const span = view.tRange[1] - view.tRange[0];
  assert.ok(Math.abs(K.keyEdit(s, 'ArrowRight', false, view).model.knots[1].t - (1 + 0.01 * span)) < 1e-12);
  let r = s;
  for (let i = 0; i < 30; i++) r = K.keyEdit(r, 'ArrowRight', true, view).model;
  assert.ok(Math.abs(r.knots[1].t - (2 - span / 1000)) < 1e-12, 'stops short of the next knot');
  // An end knot may be nudged past the plotted span (its neighbour only bounds one side).
  const end = K.keyEdit({ ...m, selected: 2 }, 'ArrowRight', true, view).model;
  assert.ok(end.knots[2].t > view.tRange[1]);
  const first = K.keyEdit({ ...m, selected: 0 }, 'ArrowLeft', true, view).model;
  assert.ok(first.knots[0].t < view.tRange[0]);
  // No knot selected: arrows are not the editor's.
  assert.equal(K.keyEdit(m, 'ArrowUp', false, view), null);
});

test('[ ] select within the knots; Insert adds half-way to the next knot, or a tenth of the span after the last', () => {
  const { m, view } = setup();
  assert.equal(K.keyEdit(m, ']', false, view).model.selected, 0);
  assert.equal(K.keyEdit({ ...m, selected: 2 }, 'PageDown', false, view).model.selected, 2);
  assert.equal(K.keyEdit(m, '[', false, view).model.selected, 0);
  assert.equal(K.keyEdit({ ...m, selected: 2 }, '[', false, view).change, 'select');
  const mid = K.keyEdit({ ...m, selected: 0 }, 'Insert', false, view).model;
  assert.deepEqual([mid.knots[1].t, mid.knots[1].v, mid.selected], [0.5, 1.5, 1]);
  const after = K.keyEdit({ ...m, selected: 2 }, '+', false, view).model;
  assert.deepEqual([after.knots[3].t, after.knots[3].v], [2 + 0.1 * (view.tRange[1] - view.tRange[0]), 1]);
  assert.equal(K.keyEdit(K.emptyModel(), 'Insert', false, view), null);
});

test('hit-testing: the nearest knot within HIT_PX pixels', () => {
  const { m, f } = setup();
  assert.equal(K.hitKnot(m.knots, f, f.px(1) + 3, f.py(2) - 3), 1);
  assert.equal(K.hitKnot(m.knots, f, f.px(1) + K.HIT_PX, f.py(2)), 1, 'on the radius');
  assert.equal(K.hitKnot(m.knots, f, f.px(1) + K.HIT_PX + 0.1, f.py(2)), -1);
  // Two knots in range: the nearer.
  const close = K.loadProfile({
    knots: [
      [0, 1],
      [0.02, 1],
      [2, 1],
    ],
  });
  assert.equal(K.hitKnot(close.knots, f, f.px(0.02) - 0.5, f.py(1)), 1);
  assert.equal(K.hitKnot(close.knots, f, f.px(0) + 0.5, f.py(1)), 0);
});

test('the profile written: T/C/B only for Kochanek–Bartels; a preset keeps the distance travelled', () => {
  const { m } = setup([
    [0, 1, 0.5, 0, -0.5],
    [2, 1],
  ]);
  assert.deepEqual(K.profileOf(m).knots, [
    [0, 1],
    [2, 1],
  ]);
  const kb = K.setInterp(m, 'kochanek-bartels');
  assert.deepEqual(K.profileOf(kb).knots, [
    [0, 1, 0.5, 0, -0.5],
    [2, 1, 0, 0, 0],
  ]);
  assert.equal(K.profileOf(K.setField({ ...kb, selected: 1 }, 'tension', 0.3)).knots[1][2], 0.3);
  // s(2) = 3 on the core's curve: mean speed 1.5; 'constant' is then v = 1.5 over [0, 2].
  const layout = { Stride: 4, T: 0, V: 1, Vdot: 2, S: 3 };
  const p = withSpeedLayout(layout, () =>
    K.applyPreset('constant', 2, new Float64Array([0, 1, 0, 0, 2, 2, 0, 3])),
  );
  assert.deepEqual(K.profileOf(p), {
    interp: 'linear',
    knots: [
      [0, 1.5],
      [2, 1.5],
    ],
  });
  assert.equal(p.selected, -1);
  assert.equal(K.applyPreset('', 2, new Float64Array(0)), null);
});

test('the plotted ranges: t over [min(0, knots), max(duration, knots)], v to 1.25 × the largest', () => {
  const v = K.viewOf(
    K.loadProfile({
      knots: [
        [-1, 0.5],
        [3, 2],
      ],
    }).knots,
    2,
    new Float64Array(0),
  );
  assert.deepEqual(v.tRange, [-1, 3]);
  assert.equal(v.vMax, 2.5);
  assert.deepEqual(K.viewOf([], 1, new Float64Array(0)), { tRange: [0, 1], vMax: 1, sMin: 0, sMax: 1 });
});

/** Run `f` with bufferLayout.speed set to `l` (the worker installs it with the first bundle). */
function withSpeedLayout(l, f) {
  const prev = bufferLayout.speed;
  bufferLayout.speed = l;
  try {
    return f();
  } finally {
    bufferLayout.speed = prev;
  }
}
