// The page-only Method "three.js arc table": what a three.js user would do with the traced
// curve. The component through the start becomes a CatmullRomCurve3 (three's defaults:
// centripetal, tension 0.5), starting at the start and running the way the motion goes, and
// frame n is curve.getPointAt(u) at u = (s(tₙ) − s(0)) / curve.getLength(), where getPointAt
// and getLength use three's arc-length table of arcLengthDivisions = 200 chords (the default).
// The scene file keeps method "exact" (the core validates it and knows exact | taylor |
// taylor-projected only), so the bundle's velocity samples are the exact ones: they become the
// ghosts, and these samples are compared with them per frame — the position error |p − p_exact|
// and the timing error, the along-track part |(p − p_exact)·k| with k the exact frame's tangent.
// The arm, the arrows and the math panel stay on the exact samples.
import { CatmullRomCurve3, Vector3 } from 'three';
import { layout } from './layout.js';

export const ARC_LABEL = 'three.js arc table';
/** three's Curve.arcLengthDivisions default, kept as is (the point of the method). */
export const ARC_DIVISIONS = 200;

const _a = new Vector3();

/** The traced component through the start as points from the start in the direction of travel
 * (a closed loop goes once round). `comp` is a flat xyz Float64Array. */
function pointsFromStart(comp, closed, p0, dir) {
  const n = comp.length / 3;
  let i0 = 0;
  let best = Infinity;
  for (let i = 0; i < n; i++) {
    const d = Math.hypot(comp[3 * i] - p0[0], comp[3 * i + 1] - p0[1], comp[3 * i + 2] - p0[2]);
    if (d < best) [best, i0] = [d, i];
  }
  const at = (i) => new Vector3(comp[3 * i], comp[3 * i + 1], comp[3 * i + 2]);
  const next = closed ? (i0 + 1) % n : Math.min(i0 + 1, n - 1);
  const prev = closed ? (i0 - 1 + n) % n : Math.max(i0 - 1, 0);
  const along = at(next).sub(at(prev)).dot(_a.fromArray(dir));
  const step = along >= 0 ? 1 : -1;
  const pts = [];
  if (closed) for (let j = 0; j < n; j++) pts.push(at((i0 + step * j + n * n) % n));
  else for (let i = i0; i >= 0 && i < n; i += step) pts.push(at(i));
  return pts;
}

/** Replace the method's part of a bundle drawn with method exact by the three.js arc table:
 * `arc` (the samples), `exact` (the ghosts), `frameErrors`, `errors` ([NaN: no residual,
 * position, timing]) and `methodLabel`. Leaves the bundle alone when the curve is not traced. */
export function applyArcTable(b) {
  const comp = b.components?.[0];
  const vel = b.velocity;
  const count = vel.positions.length / 3;
  if (!comp || comp.length < 6 || count < 1) return b;
  const F = layout.frame;
  const E = layout.errors;
  const p0 = vel.positions.subarray(0, 3);
  const dir =
    count > 1
      ? [0, 1, 2].map((i) => vel.positions[3 + i] - p0[i])
      : Array.from(vel.frames.subarray(F.K, F.K + 3));
  const closed = Boolean(b.closed?.[0]);
  const pts = pointsFromStart(comp, closed, p0, dir);
  if (pts.length < 2) return b;
  const curve = new CatmullRomCurve3(pts, closed);
  curve.arcLengthDivisions = ARC_DIVISIONS;
  const L = curve.getLength();
  const out = new Float64Array(3 * count);
  const errs = new Float64Array(count * E.Stride);
  let maxP = 0;
  let maxS = 0;
  const p = new Vector3();
  for (let n = 0; n < count; n++) {
    let u = (vel.s[n] - vel.s[0]) / L;
    u = closed ? u - Math.floor(u) : Math.min(Math.max(u, 0), 1);
    curve.getPointAt(u, p);
    p.toArray(out, 3 * n);
    const f = n * F.Stride;
    const d = _a.set(
      p.x - vel.positions[3 * n],
      p.y - vel.positions[3 * n + 1],
      p.z - vel.positions[3 * n + 2],
    );
    const ep = d.length();
    const es = Math.abs(
      d.x * vel.frames[f + F.K] + d.y * vel.frames[f + F.K + 1] + d.z * vel.frames[f + F.K + 2],
    );
    errs[n * E.Stride + E.Position] = ep;
    errs[n * E.Stride + E.Timing] = es;
    maxP = Math.max(maxP, ep);
    maxS = Math.max(maxS, es);
  }
  b.arc = out;
  b.exact = vel.positions;
  b.frameErrors = errs;
  b.errors = new Float64Array([NaN, maxP, maxS]);
  b.methodLabel = ARC_LABEL;
  b.arcLength = L;
  return b;
}
