// three.js's CatmullRomCurve3 with its defaults (centripetal) and the arc-length table of its
// Curve base (getLengths, getUtoTmapping, getPointAt), written out as pure functions over a flat
// xyz array: the same operations in the same order, so the same numbers to the last bit
// (tests/unit/viewModel.test.mjs holds them equal to three's own), without importing three —
// the page's view model (viewModel.js) stays a pure module that Node can test.

/** The coefficients of three's CubicPoly.initNonuniformCatmullRom for one coordinate. */
function cubic(x0, x1, x2, x3, dt0, dt1, dt2) {
  // Tangents for the parameter in [t1, t2], then rescaled to [0, 1].
  let t1 = (x1 - x0) / dt0 - (x2 - x0) / (dt0 + dt1) + (x2 - x1) / dt1;
  let t2 = (x2 - x1) / dt1 - (x3 - x1) / (dt1 + dt2) + (x3 - x2) / dt2;
  t1 *= dt1;
  t2 *= dt1;
  return [x1, t1, -3 * x1 + 3 * x2 - 2 * t1 - t2, 2 * x1 - 2 * x2 + t1 + t2];
}

const calc = (c, t) => {
  const t2 = t * t;
  const t3 = t2 * t;
  return c[0] + c[1] * t + c[2] * t2 + c[3] * t3;
};

const distanceSquared = (a, b) => {
  const dx = a[0] - b[0];
  const dy = a[1] - b[1];
  const dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
};

/** The point at parameter `t` ∈ [0, 1] of the centripetal Catmull–Rom curve through the points
 * `pts` (flat xyz, at least two; `closed`: a loop), as [x, y, z] (three's getPoint). */
export function pointAtParameter(pts, closed, t) {
  const l = pts.length / 3;
  const at = (i) => [pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]];
  const p = (l - (closed ? 0 : 1)) * t;
  let i = Math.floor(p);
  let weight = p - i;
  if (closed) i += i > 0 ? 0 : (Math.floor(Math.abs(i) / l) + 1) * l;
  else if (weight === 0 && i === l - 1) {
    i = l - 2;
    weight = 1;
  }
  // The first and the last point of an open curve are extrapolated (p0 − p1 + p0).
  const extrapolate = (a, b) => [a[0] - b[0] + a[0], a[1] - b[1] + a[1], a[2] - b[2] + a[2]];
  const p0 = closed || i > 0 ? at((i - 1) % l) : extrapolate(at(0), at(1));
  const p1 = at(i % l);
  const p2 = at((i + 1) % l);
  const p3 = closed || i + 2 < l ? at((i + 2) % l) : extrapolate(at(l - 1), at(l - 2));
  let dt0 = Math.pow(distanceSquared(p0, p1), 0.25);
  let dt1 = Math.pow(distanceSquared(p1, p2), 0.25);
  let dt2 = Math.pow(distanceSquared(p2, p3), 0.25);
  // three's safety check for repeated points.
  if (dt1 < 1e-4) dt1 = 1.0;
  if (dt0 < 1e-4) dt0 = dt1;
  if (dt2 < 1e-4) dt2 = dt1;
  return [0, 1, 2].map((k) => calc(cubic(p0[k], p1[k], p2[k], p3[k], dt0, dt1, dt2), weight));
}

/** The curve's arc-length table (three's getLengths): the summed chord lengths between the
 * points at parameters 0, 1/divisions, …, 1; the last entry is the curve's length. */
export function arcLengths(pts, closed, divisions) {
  const table = new Float64Array(divisions + 1);
  let last = pointAtParameter(pts, closed, 0);
  let sum = 0;
  for (let d = 1; d <= divisions; d++) {
    const current = pointAtParameter(pts, closed, d / divisions);
    sum += Math.sqrt(distanceSquared(current, last));
    table[d] = sum;
    last = current;
  }
  return table;
}

/** The parameter at the fraction `u` ∈ [0, 1] of the length (three's getUtoTmapping): a binary
 * search in the table, then linear between its two entries. */
export function parameterAt(table, u) {
  const il = table.length;
  const target = u * table[il - 1];
  let low = 0;
  let high = il - 1;
  while (low <= high) {
    const i = Math.floor(low + (high - low) / 2);
    const comparison = table[i] - target;
    if (comparison < 0) low = i + 1;
    else if (comparison > 0) high = i - 1;
    else {
      high = i;
      break;
    }
  }
  const i = high;
  if (table[i] === target) return i / (il - 1);
  const fraction = (target - table[i]) / (table[i + 1] - table[i]);
  return (i + fraction) / (il - 1);
}
