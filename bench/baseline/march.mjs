// The JavaScript baseline's sampler: the same algorithms as rust/core/src/curve.rs and
// sampler/march.rs (Gauss–Newton projection, the frame of eqs. (3) and (5), the plane-section march
// with 6-point Gauss–Legendre, eq. (10)), with the same tolerances, so that both take the same
// iterations. Vectors are [x, y, z] arrays; the jets go through Float64Array scratch buffers.
// Not ported: locating singular crossings (the benchmark curve has none). Never used by the app.

import { compileJet } from './expr.mjs';

const EPS = 2.220446049250313e-16;
const MAX_NEWTON = 50;
const ON_CURVE = 1e-12;
const SINGULAR_SIGMA = 1e-9;
const GL_X = [
  -0.932469514203152, -0.6612093864662645, -0.2386191860831969, 0.2386191860831969, 0.6612093864662645,
  0.932469514203152,
];
const GL_W = [
  0.1713244923791704, 0.3607615730481386, 0.467913934572691, 0.467913934572691, 0.3607615730481386,
  0.1713244923791704,
];

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const len = (a) => Math.sqrt(dot(a, a));
const finite3 = (a) => Number.isFinite(a[0]) && Number.isFinite(a[1]) && Number.isFinite(a[2]);
/** a + s·b + t·c */
const axpy = (a, s, b, t = 0, c = b) => [
  a[0] + s * b[0] + t * c[0],
  a[1] + s * b[1] + t * c[1],
  a[2] + s * b[2] + t * c[2],
];

/** Solve the 3×3 system with rows r0, r1, r2 and right-hand side b (partial pivoting). */
const M = new Float64Array(12);
export function solve3(r0, r1, r2, b0, b1, b2) {
  M.set([r0[0], r0[1], r0[2], b0, r1[0], r1[1], r1[2], b1, r2[0], r2[1], r2[2], b2]);
  const scale = Math.max(
    Math.abs(r0[0]),
    Math.abs(r0[1]),
    Math.abs(r0[2]),
    Math.abs(r1[0]),
    Math.abs(r1[1]),
    Math.abs(r1[2]),
    Math.abs(r2[0]),
    Math.abs(r2[1]),
    Math.abs(r2[2]),
  );
  if (!(scale > 0) || !Number.isFinite(scale)) return null;
  for (let col = 0; col < 3; col++) {
    let piv = col;
    for (let i = col + 1; i < 3; i++) if (Math.abs(M[4 * i + col]) >= Math.abs(M[4 * piv + col])) piv = i;
    if (Math.abs(M[4 * piv + col]) <= 1e-15 * scale) return null;
    if (piv !== col)
      for (let k = 0; k < 4; k++) {
        const t = M[4 * col + k];
        M[4 * col + k] = M[4 * piv + k];
        M[4 * piv + k] = t;
      }
    for (let row = col + 1; row < 3; row++) {
      const f = M[4 * row + col] / M[4 * col + col];
      for (let k = col; k < 4; k++) M[4 * row + k] -= f * M[4 * col + k];
    }
  }
  const x2 = M[11] / M[10];
  const x1 = (M[7] - M[6] * x2) / M[5];
  const x0 = (M[3] - M[1] * x1 - M[2] * x2) / M[0];
  const v = [x0, x1, x2];
  return finite3(v) ? v : null;
}

function residualOf(g, q, a, b) {
  if (!(Number.isFinite(g) && Number.isFinite(q) && finite3(a) && finite3(b))) return Infinity;
  const rg = g === 0 ? 0 : Math.abs(g) / len(a);
  const rq = q === 0 ? 0 : Math.abs(q) / len(b);
  return Math.max(rg, rq);
}

/** The curve g = q = 0 from the two expression texts. */
export function makeCurve(gText, qText, params) {
  const g1 = compileJet(gText, params, 1);
  const q1 = compileJet(qText, params, 1);
  const g2 = compileJet(gText, params, 2);
  const q2 = compileJet(qText, params, 2);
  const G = new Float64Array(10);
  const Q = new Float64Array(10);

  /** [g, q, ∇g, ∇q] at p. */
  function grads(p) {
    g1(p[0], p[1], p[2], G);
    q1(p[0], p[1], p[2], Q);
    return [G[0], Q[0], [G[1], G[2], G[3]], [Q[1], Q[2], Q[3]]];
  }
  const residual = (p) => {
    const [g, q, a, b] = grads(p);
    return residualOf(g, q, a, b);
  };
  const hessTimes = (J, k) => [
    J[4] * k[0] + J[5] * k[1] + J[6] * k[2],
    J[5] * k[0] + J[7] * k[1] + J[8] * k[2],
    J[6] * k[0] + J[8] * k[1] + J[9] * k[2],
  ];

  /** {k, c, sigma} at p: eqs. (3) and (5). */
  function frame(p) {
    g2(p[0], p[1], p[2], G);
    q2(p[0], p[1], p[2], Q);
    const a = [G[1], G[2], G[3]];
    const b = [Q[1], Q[2], Q[3]];
    const t = cross(a, b);
    const tl = len(t);
    const d = len(a) * len(b);
    const sigma = d > 0 ? tl / d : 0;
    if (!(sigma > SINGULAR_SIGMA) || !Number.isFinite(sigma)) return { k: [0, 0, 0], c: [0, 0, 0], sigma };
    const k = [t[0] / tl, t[1] / tl, t[2] / tl];
    const kgk = dot(k, hessTimes(G, k));
    const kqk = dot(k, hessTimes(Q, k));
    const c = solve3(a, b, k, -kgk, -kqk, 0) ?? [0, 0, 0];
    return { k, c, sigma };
  }

  function leastNormStep(g, q, a, b) {
    const aa = dot(a, a);
    const bb = dot(b, b);
    const ab = dot(a, b);
    const det = aa * bb - ab * ab;
    if (det > 1e-20 * aa * bb) {
      const l0 = (bb * g - ab * q) / det;
      const l1 = (aa * q - ab * g) / det;
      return axpy([0, 0, 0], l0, a, l1, b);
    }
    let s = [0, 0, 0];
    if (aa > 0) s = axpy(s, g / aa, a);
    if (bb > 0 && aa === 0) s = axpy(s, q / bb, b);
    return s;
  }

  /** Gauss–Newton onto g = q = 0 (Curve::project). */
  function project(p0) {
    let p = p0;
    let last = Infinity;
    for (let it = 0; it < MAX_NEWTON; it++) {
      const [g, q, a, b] = grads(p);
      const res = residualOf(g, q, a, b);
      if (!Number.isFinite(res)) throw new Error('not near the curve');
      if (res <= 1e-15 * (1 + len(p)) || (res <= ON_CURVE && res >= last * 0.5)) return p;
      last = res;
      p = axpy(p, -1, leastNormStep(g, q, a, b));
    }
    if (residual(p) <= ON_CURVE) return p;
    throw new Error('projection did not converge');
  }

  /** The curve point on the plane n·(x − a) = sigma nearest p0, and the unit k there. */
  function solveOnPlane(p0, a, n, sigma) {
    let p = p0;
    let prev = Infinity;
    for (let it = 0; it < MAX_NEWTON; it++) {
      const [g, q, gg, gq] = grads(p);
      const h = n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2]) - sigma;
      const d = solve3(gg, gq, n, g, q, h);
      if (d === null) return null;
      p = [p[0] - d[0], p[1] - d[1], p[2] - d[2]];
      const dl = len(d);
      const scale = 1 + len(p);
      const stalled = dl <= 1e-13 * scale && dl > 0.25 * prev;
      prev = dl;
      if (dl <= 4 * EPS * scale || stalled) {
        const [, , g2v, q2v] = grads(p);
        const t = cross(g2v, q2v);
        const l = len(t);
        if (!(l > 0) || !finite3(p)) return null;
        return [p, [t[0] / l, t[1] / l, t[2] / l]];
      }
    }
    return null;
  }

  return { grads, residual, frame, project, solveOnPlane };
}

/** The exact arc-length march (sampler/march.rs `Marcher`). */
export function makeMarcher(curve, maxStep) {
  function arc(pa, n, c, sigma) {
    let sum = 0;
    for (let i = 0; i < 6; i++) {
      const si = 0.5 * sigma * (1 + GL_X[i]);
      const guess = axpy(pa, si, n, 0.5 * si * si, c);
      const r = curve.solveOnPlane(guess, pa, n, si);
      if (r === null) return null;
      const kn = Math.abs(dot(r[1], n));
      if (!(kn > 0.2)) return null;
      sum += GL_W[i] / kn;
    }
    return 0.5 * sigma * sum;
  }

  function substep(pa, n, c, h) {
    const kappa2 = dot(c, c);
    let sigma = h - (kappa2 * h * h * h) / 6;
    for (let it = 0; it < 6; it++) {
      const s = arc(pa, n, c, sigma);
      if (s === null) return null;
      const guess = axpy(pa, sigma, n, 0.5 * sigma * sigma, c);
      const r = curve.solveOnPlane(guess, pa, n, sigma);
      if (r === null) return null;
      const [pe, ke] = r;
      const ken = dot(ke, n);
      const kn = Math.abs(ken);
      const f = 1 / kn;
      const fp = (-dot(c, n) * Math.sign(ken)) / (kn * kn * kn);
      const rr = h - s;
      const d0 = rr / f;
      const d = d0 - (0.5 * fp * d0 * d0) / f;
      if (Math.abs(d) <= 1e-5 * h) {
        if (d === 0) return r;
        const g2 = axpy(pe, d * Math.sign(ken) * f, ke);
        return curve.solveOnPlane(g2, pa, n, sigma + d);
      }
      sigma += d;
    }
    return null;
  }

  function start(p0, reverse) {
    const p = curve.project(p0);
    const f = curve.frame(p);
    if (!(f.sigma > 1e-7)) throw new Error('singular start');
    const orient = reverse ? -1 : 1;
    return { p, t: [orient * f.k[0], orient * f.k[1], orient * f.k[2]], orient };
  }

  /** Advance `st` by the signed arc length ds. */
  function advance(st, ds) {
    if (ds === 0) return;
    const dir = Math.sign(ds);
    let remaining = Math.abs(ds);
    let n = [dir * st.t[0], dir * st.t[1], dir * st.t[2]];
    let hTry = Infinity;
    for (let step = 0; step < 200000; step++) {
      if (remaining <= 0) {
        st.t = [dir * n[0], dir * n[1], dir * n[2]];
        return;
      }
      const c = curve.frame(st.p).c;
      const kappa = len(c);
      let h = Math.min(remaining, maxStep, hTry * 2);
      if (kappa > 0) h = Math.min(h, 0.3 / kappa);
      let ok = null;
      for (let i = 0; i < 40; i++) {
        const r = substep(st.p, n, c, h);
        if (r !== null && Math.abs(dot(r[1], n)) >= Math.SQRT1_2) {
          ok = r;
          break;
        }
        h *= 0.5;
      }
      if (ok === null) throw new Error('cannot advance');
      const [pb, kb] = ok;
      const after = dot(kb, n) >= 0 ? 1 : -1;
      n = [after * kb[0], after * kb[1], after * kb[2]];
      st.orient = after * dir;
      st.p = pb;
      remaining -= h;
      hTry = h;
    }
    throw new Error('too many substeps');
  }

  return { start, advance };
}

/** Exact samples at the arc lengths `targets` (s[0] = 0): positions (x, y, z per sample) and
 * residuals, as sampler/mod.rs `march_to` makes them. */
export function marchTo(curve, marcher, st0, targets, positions, residuals) {
  const st = { p: st0.p, t: st0.t, orient: st0.orient };
  let prev = 0;
  for (let i = 0; i < targets.length; i++) {
    marcher.advance(st, targets[i] - prev);
    prev = targets[i];
    positions[3 * i] = st.p[0];
    positions[3 * i + 1] = st.p[1];
    positions[3 * i + 2] = st.p[2];
    residuals[i] = curve.residual(st.p);
  }
}

/** eq. (10) per frame from the start (the sampler's `taylor` loop); `speeds` holds v, v̇ per
 * frame, `dt` is the frame time. */
export function taylor(curve, st0, speeds, dt, positions, residuals) {
  let p = st0.p;
  let d = st0.t;
  for (let i = 0; i < speeds.length / 2; i++) {
    if (i > 0) {
      const vp = speeds[2 * (i - 1)];
      const vdp = speeds[2 * (i - 1) + 1];
      const f = curve.frame(p);
      if (!(f.sigma > SINGULAR_SIGMA)) throw new Error('singular point');
      const k = dot(f.k, d) >= 0 ? f.k : [-f.k[0], -f.k[1], -f.k[2]];
      const vt = vp * dt;
      p = axpy(p, vt + 0.5 * vdp * dt * dt, k, 0.5 * vt * vt, f.c);
      d = k;
    }
    positions[3 * i] = p[0];
    positions[3 * i + 1] = p[1];
    positions[3 * i + 2] = p[2];
    residuals[i] = curve.residual(p);
  }
}
