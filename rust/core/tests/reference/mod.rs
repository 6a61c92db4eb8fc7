//! An independent reference for the exact sampler: the ODE dp/ds = ±k(p) of eq. (3),
//! k = ∇g×∇q/|∇g×∇q|, integrated by the Dormand–Prince 5(4) pair (Dormand & Prince 1980,
//! "A family of embedded Runge–Kutta formulae"; local extrapolation, FSAL) with adaptive steps at
//! a tight tolerance, and read at the target arc lengths s(tₙ).
//!
//! Nothing of the march is used: only the gradients of g and q ([`Curve::grads`]). The sign of k
//! is kept continuous at every evaluation (each stage takes the sign whose k has a positive dot
//! product with the travel tangent at the step's start), so the reference follows the smooth
//! curve round every near-tangency and passes straight through a true crossing. After every
//! step the point is projected back onto g = q = 0 (Gauss–Newton with the least-norm step,
//! written here; the step is normal to k, so it does not move the point along the curve to
//! first order): without it the ODE drifts onto neighbouring level sets g = δ₁, q = δ₂, whose
//! loops near a near-tangency have measurably different lengths (a curve of 0.003 run round
//! 1000 times disagreed with itself by 4e-7 between tolerances 1e-13 and 1e-15).

#![allow(dead_code)]

use velocurve_core::glam::DVec3;
use velocurve_core::Curve;

// Dormand–Prince 5(4) (the ODE is autonomous, so the nodes c are not needed): matrix a, 5th-order weights b (= the last row of a, FSAL)
// and the difference e = b − b̂ to the embedded 4th-order weights.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
const E: [f64; 7] = [
    35.0 / 384.0 - 5179.0 / 57600.0,
    0.0,
    500.0 / 1113.0 - 7571.0 / 16695.0,
    125.0 / 192.0 - 393.0 / 640.0,
    -2187.0 / 6784.0 + 92097.0 / 339200.0,
    11.0 / 84.0 - 187.0 / 2100.0,
    -1.0 / 40.0,
];

/// The reference integrator.
pub struct Reference<'a> {
    pub curve: &'a Curve,
    /// Local error tolerance per step (absolute and relative to |p|).
    pub tol: f64,
    /// Steps accepted so far.
    pub steps: usize,
    /// Smallest σ = |∇g×∇q|/(|∇g||∇q|) seen at a stage.
    pub sigma_min: f64,
    /// Project onto g = q = 0 after every step (default true).
    pub project: bool,
}

impl<'a> Reference<'a> {
    pub fn new(curve: &'a Curve, tol: f64) -> Reference<'a> {
        Reference { curve, tol, steps: 0, sigma_min: f64::INFINITY, project: true }
    }

    /// Gauss–Newton onto g = q = 0: δ = −Jᵀ(JJᵀ)⁻¹F, J = [∇g; ∇q], F = [g, q], three iterations
    /// at most (the point is within ~1e-15 of the curve already).
    fn projected(&self, p0: DVec3) -> DVec3 {
        let mut p = p0;
        for _ in 0..3 {
            let (g, q, a, b) = self.curve.grads(p);
            let (aa, bb, ab) = (a.length_squared(), b.length_squared(), a.dot(b));
            let det = aa * bb - ab * ab;
            if !(det > 0.0) {
                return p;
            }
            let l0 = (bb * g - ab * q) / det;
            let l1 = (aa * q - ab * g) / det;
            let d = l0 * a + l1 * b;
            p -= d;
            if d.length() <= 1e-17 * (1.0 + p.length()) {
                break;
            }
        }
        p
    }

    /// k(p) of eq. (3) with the sign that has a positive dot product with `r`.
    fn field(&mut self, p: DVec3, r: DVec3) -> Option<DVec3> {
        let (_, _, a, b) = self.curve.grads(p);
        let t = a.cross(b);
        let l = t.length();
        let d = a.length() * b.length();
        if !(l > 0.0) || !l.is_finite() {
            return None;
        }
        self.sigma_min = self.sigma_min.min(l / d);
        let k = t / l;
        Some(if k.dot(r) >= 0.0 { k } else { -k })
    }

    /// The points at signed arc lengths `targets` (the first is the start, 0) from `p0`, whose
    /// travel tangent (direction of increasing s) is `t0`.
    pub fn trace(&mut self, p0: DVec3, t0: DVec3, targets: &[f64]) -> Result<Vec<DVec3>, String> {
        let mut p = p0;
        let mut comp = DVec3::ZERO; // Kahan compensation of p
        let mut d = t0.normalize(); // travel tangent along increasing s
        let mut out = Vec::with_capacity(targets.len());
        let mut s_prev = targets.first().copied().unwrap_or(0.0);
        let mut h: f64 = 1e-3;
        for &s in targets {
            let delta = s - s_prev;
            s_prev = s;
            if delta != 0.0 {
                let sign = delta.signum();
                let mut r = sign * d; // the direction we integrate along
                let mut k1 = self.field(p, r).ok_or("singular start")?;
                let mut left = delta.abs();
                let mut guard = 0usize;
                while left > 0.0 {
                    guard += 1;
                    if guard > 50_000_000 {
                        return Err("too many steps".into());
                    }
                    let hs = h.min(left);
                    let last = hs == left;
                    let mut ks = [DVec3::ZERO; 7];
                    ks[0] = k1;
                    let mut ok = true;
                    for i in 1..7 {
                        let mut y = p;
                        for j in 0..i {
                            y += hs * A[i][j] * ks[j];
                        }
                        match self.field(y, r) {
                            Some(k) => ks[i] = k,
                            None => {
                                ok = false;
                                break;
                            }
                        }
                    }
                    if !ok {
                        h = hs * 0.25;
                        if h < 1e-14 {
                            return Err(format!("the field vanishes near {p}"));
                        }
                        continue;
                    }
                    let mut err = DVec3::ZERO;
                    for i in 0..7 {
                        err += hs * E[i] * ks[i];
                    }
                    let scale = self.tol * (1.0 + p.length());
                    let e = err.abs().max_element() / scale;
                    if e <= 1.0 {
                        // Accept: p += hs Σ bᵢ kᵢ (b = A[6]), with compensated summation.
                        let mut inc = DVec3::ZERO;
                        for j in 0..6 {
                            inc += hs * A[6][j] * ks[j];
                        }
                        let y = inc - comp;
                        let t = p + y;
                        comp = (t - p) - y;
                        p = t;
                        if self.project {
                            let q = self.projected(p);
                            comp += q - p;
                            p = q;
                        }
                        left = if last { 0.0 } else { left - hs };
                        k1 = ks[6];
                        r = k1;
                        self.steps += 1;
                        let fac = if e == 0.0 { 5.0 } else { (0.9 * e.powf(-0.2)).clamp(0.2, 5.0) };
                        // A step shortened to land on the target does not shrink the next one.
                        h = if last { h.max(hs * fac) } else { hs * fac };
                    } else {
                        h = hs * (0.9 * e.powf(-0.2)).clamp(0.1, 0.9);
                    }
                }
                d = sign * r;
            }
            out.push(p);
        }
        Ok(out)
    }
}
