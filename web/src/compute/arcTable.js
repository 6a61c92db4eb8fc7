// The page-only Method "three.js arc table": what a three.js user would do with the traced
// curve. The component through the start becomes a CatmullRomCurve3 (three's defaults:
// centripetal, tension 0.5), starting at the start and running the way the motion goes, and
// frame n is curve.getPointAt(u) at u = (s(tₙ) − s(0)) / curve.getLength(), where getPointAt
// and getLength use three's arc-length table of arcLengthDivisions = 200 chords (the default).
// The curve's code is three's, written out in catmullRom.js (this module stays pure).
// The scene file keeps method "exact" (the core validates it and knows exact | taylor |
// taylor-projected only), so the bundle's velocity samples are the exact ones: they become the
// ghosts, and these samples are compared with them per frame — the position error |p − p_exact|
// and the timing error, the along-track part |(p − p_exact)·k| with k the exact frame's tangent.
// The arm, the arrows and the math panel stay on the exact samples.
import { layout } from './layout.js';
import { arcLengths, parameterAt, pointAtParameter } from './catmullRom.js';

export const ARC_LABEL = 'three.js arc table';
/** three's Curve.arcLengthDivisions default, kept as is (the point of the method). */
export const ARC_DIVISIONS = 200;

/** The traced component through the start as points (flat xyz) from the start in the direction
 * of travel `dir` (a closed loop goes once round). `comp` is a flat xyz Float64Array. */
export function pointsFromStart(comp, closed, p0, dir) {
  const n = comp.length / 3;
  let i0 = 0;
  let best = Infinity;
  for (let i = 0; i < n; i++) {
    const d = Math.hypot(comp[3 * i] - p0[0], comp[3 * i + 1] - p0[1], comp[3 * i + 2] - p0[2]);
    if (d < best) [best, i0] = [d, i];
  }
  const next = closed ? (i0 + 1) % n : Math.min(i0 + 1, n - 1);
  const prev = closed ? (i0 - 1 + n) % n : Math.max(i0 - 1, 0);
  let along = 0;
  for (let k = 0; k < 3; k++) along += (comp[3 * next + k] - comp[3 * prev + k]) * dir[k];
  const step = along >= 0 ? 1 : -1;
  const order = [];
  if (closed) for (let j = 0; j < n; j++) order.push((i0 + step * j + n * n) % n);
  else for (let i = i0; i >= 0 && i < n; i += step) order.push(i);
  const pts = new Float64Array(3 * order.length);
  order.forEach((i, j) => pts.set(comp.subarray(3 * i, 3 * i + 3), 3 * j));
  return pts;
}

/**
 * The method's part of a bundle solved with method exact, by the three.js arc table: `arc` (the
 * samples), `exact` (the ghosts: the velocity samples), `frameErrors` (layout.errors records),
 * `errors` ([NaN: no residual, position, timing]), `methodLabel` and `arcLength` (the table's
 * length). Null when the curve is not traced (no component through the start).
 * @param {{positions: Float64Array, s: Float64Array, frames: Float64Array}} vel the velocity
 *   sequence of the bundle
 * @param {Float64Array | undefined} comp the traced component through the start (flat xyz)
 * @param {boolean} closed whether that component is a loop
 */
export function arcTable(vel, comp, closed) {
  const count = vel.positions.length / 3;
  if (!comp || comp.length < 6 || count < 1) return null;
  const F = layout.frame;
  const E = layout.errors;
  const p0 = vel.positions.subarray(0, 3);
  const dir =
    count > 1
      ? [0, 1, 2].map((i) => vel.positions[3 + i] - p0[i])
      : Array.from(vel.frames.subarray(F.K, F.K + 3));
  const pts = pointsFromStart(comp, closed, p0, dir);
  if (pts.length < 6) return null;
  const table = arcLengths(pts, closed, ARC_DIVISIONS);
  const L = table[ARC_DIVISIONS];
  const out = new Float64Array(3 * count);
  const errs = new Float64Array(count * E.Stride);
  let maxP = 0;
  let maxS = 0;
  for (let n = 0; n < count; n++) {
    let u = (vel.s[n] - vel.s[0]) / L;
    u = closed ? u - Math.floor(u) : Math.min(Math.max(u, 0), 1);
    const p = pointAtParameter(pts, closed, parameterAt(table, u));
    out.set(p, 3 * n);
    const f = n * F.Stride;
    const dx = p[0] - vel.positions[3 * n];
    const dy = p[1] - vel.positions[3 * n + 1];
    const dz = p[2] - vel.positions[3 * n + 2];
    const ep = Math.sqrt(dx * dx + dy * dy + dz * dz);
    const es = Math.abs(
      dx * vel.frames[f + F.K] + dy * vel.frames[f + F.K + 1] + dz * vel.frames[f + F.K + 2],
    );
    errs[n * E.Stride + E.Position] = ep;
    errs[n * E.Stride + E.Timing] = es;
    maxP = Math.max(maxP, ep);
    maxS = Math.max(maxS, es);
  }
  return {
    arc: out,
    exact: vel.positions,
    frameErrors: errs,
    errors: new Float64Array([NaN, maxP, maxS]),
    methodLabel: ARC_LABEL,
    arcLength: L,
  };
}
