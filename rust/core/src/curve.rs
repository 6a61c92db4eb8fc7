//! The curve g = q = 0 (eq. 1 of the paper) and its frame: unit tangent k (eq. 3) and
//! curvature vector c (eq. 5); projection of points onto the curve (Gauss–Newton); and the
//! "plane section" solve used by the exact sampler.

use crate::surface::{EvalCounts, Jet, Surface};
use crate::Error;
use glam::DVec3;

/// Below this singularity measure σ the frame is treated as undefined (surfaces tangent or the
/// curve crossing itself).
pub const SINGULAR_SIGMA: f64 = 1e-9;

/// Iteration cap of every Newton loop in this module.
pub const MAX_NEWTON: usize = 50;

/// Residual accepted as "on the curve" by projections (see [`Curve::residual`]).
pub const ON_CURVE: f64 = 1e-12;

/// The curve's frame at a point, with the quantities it is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The point.
    pub p: DVec3,
    /// g(p) and q(p).
    pub g: f64,
    pub q: f64,
    /// ∇g (the paper's G1) and ∇q (Q1).
    pub grad_g: DVec3,
    pub grad_q: DVec3,
    /// Unit tangent k = (G1 × Q1)/|G1 × Q1|, eq. (3). Zero where σ = 0.
    pub k: DVec3,
    /// Curvature vector c = d²p/ds², eq. (5): the solution of W cᵀ = [−k G2 kᵀ, −k Q2 kᵀ, 0]ᵀ
    /// where W has rows G1, Q1, k. Zero where σ = 0.
    pub c: DVec3,
    /// Singularity measure σ = |∇g × ∇q| / (|∇g| |∇q|) in [0, 1]; 0 at singular points.
    pub sigma: f64,
    /// dσ/ds along eq. (3)'s k: with a = ∇g, b = ∇q, t = a × b and their derivatives
    /// a' = G2 k, b' = Q2 k, t' = a' × b + a × b',
    /// σ' = σ (t·t'/|t|² − a·a'/|a|² − b·b'/|b|²). Zero where σ = 0. The exact march limits its
    /// substeps by σ/|σ'| where σ falls (see `sampler/march.rs`).
    pub dsigma: f64,
}

/// Solve the 3×3 system with rows `r` and right-hand side `b` by Gaussian elimination with
/// partial pivoting. Returns `None` when the matrix is singular to working precision.
pub fn solve3(r: [DVec3; 3], b: [f64; 3]) -> Option<DVec3> {
    let mut m =
        [[r[0].x, r[0].y, r[0].z, b[0]], [r[1].x, r[1].y, r[1].z, b[1]], [r[2].x, r[2].y, r[2].z, b[2]]];
    let scale = r.iter().map(|v| v.abs().max_element()).fold(0.0, f64::max);
    if !(scale > 0.0) || !scale.is_finite() {
        return None;
    }
    for col in 0..3 {
        let piv = (col..3).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[piv][col].abs() <= 1e-15 * scale {
            return None;
        }
        m.swap(col, piv);
        for row in col + 1..3 {
            let f = m[row][col] / m[col][col];
            for k in col..4 {
                m[row][k] -= f * m[col][k];
            }
        }
    }
    let mut x = [0.0; 3];
    for i in (0..3).rev() {
        let mut s = m[i][3];
        for (k, xk) in x.iter().enumerate().skip(i + 1) {
            s -= m[i][k] * xk;
        }
        x[i] = s / m[i][i];
    }
    let v = DVec3::from_array(x);
    v.is_finite().then_some(v)
}

/// Format a point for messages: `(0.8, 0, 0.6)`.
pub fn fmt_point(p: DVec3) -> String {
    format!("({}, {}, {})", fmt_num(p.x), fmt_num(p.y), fmt_num(p.z))
}

/// Format a number for messages with up to 6 significant digits.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-4..1e6).contains(&a) {
        let s = format!("{:.6}", x);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{:.3e}", x)
    }
}

/// The intersection curve of two implicit surfaces, g = 0 and q = 0 (eq. 1).
#[derive(Clone, Debug)]
pub struct Curve {
    pub g: Surface,
    pub q: Surface,
}

/// Result of projecting a point onto the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    pub p: DVec3,
    pub residual: f64,
    pub iterations: usize,
}

impl Curve {
    pub fn new(g: Surface, q: Surface) -> Curve {
        Curve { g, q }
    }

    /// The full frame at `p` (needs Hessians): eqs. (3) and (5). Not counted: the pipeline
    /// evaluates its frames with [`Curve::frame_counted`].
    pub fn frame(&self, p: DVec3) -> Frame {
        let gj = self.g.jet(p);
        let qj = self.q.jet(p);
        frame_from_jets(p, &gj, &qj)
    }

    /// [`Curve::frame`], counted: two Hessian evaluations (g's and q's) added to `counts`.
    #[inline]
    pub fn frame_counted(&self, p: DVec3, counts: &mut EvalCounts) -> Frame {
        counts.hessians += 2;
        self.frame(p)
    }

    /// g, q, ∇g, ∇q at `p` (no Hessians).
    #[inline]
    pub fn grads(&self, p: DVec3) -> (f64, f64, DVec3, DVec3) {
        let (g, gg) = self.g.grad(p);
        let (q, gq) = self.q.grad(p);
        (g, q, gg, gq)
    }

    /// The unnormalised tangent ∇g × ∇q at `p` and σ.
    pub fn tangent(&self, p: DVec3) -> (DVec3, f64) {
        let (_, _, a, b) = self.grads(p);
        let t = a.cross(b);
        let d = a.length() * b.length();
        (t, if d > 0.0 { t.length() / d } else { 0.0 })
    }

    /// max(|g|/|∇g|, |q|/|∇q|): a first-order estimate of the distance to each surface.
    pub fn residual(&self, p: DVec3) -> f64 {
        let (g, q, a, b) = self.grads(p);
        residual_of(g, q, a, b)
    }

    /// Project `p` onto g = q = 0 by Gauss–Newton with the least-norm step
    /// δ = −Jᵀ (J Jᵀ)⁻¹ F, J = [∇g; ∇q], F = [g, q]. Converges quadratically near regular
    /// points; the step is perpendicular to k, so the projection does not slide along the curve
    /// to first order. Gives up after [`MAX_NEWTON`] iterations.
    pub fn project(&self, p0: DVec3) -> Result<Projection, Error> {
        let mut p = p0;
        let mut last = f64::INFINITY;
        for it in 0..MAX_NEWTON {
            let (g, q, a, b) = self.grads(p);
            let res = residual_of(g, q, a, b);
            if !res.is_finite() {
                return Err(Error::new(format!(
                    "point {} is not near the curve g=q=0: g, q or their gradients are not finite at {}",
                    fmt_point(p0),
                    fmt_point(p)
                )));
            }
            if res <= 1e-15 * (1.0 + p.length()) || (res <= ON_CURVE && res >= last * 0.5) {
                return Ok(Projection { p, residual: res, iterations: it });
            }
            last = res;
            let step = least_norm_step(g, q, a, b);
            p -= step;
        }
        let res = self.residual(p);
        if res <= ON_CURVE {
            return Ok(Projection { p, residual: res, iterations: MAX_NEWTON });
        }
        Err(Error::new(format!(
            "point {} is not near the curve g=q=0: residual {} after {} iterations",
            fmt_point(p0),
            fmt_num(res),
            MAX_NEWTON
        )))
    }

    /// The point of the curve on the plane n·(p − a) = σ nearest the guess `p0`, by Newton on
    /// F = [g, q, n·(p − a) − σ] with Jacobian rows ∇g, ∇q, n. Well conditioned wherever n is
    /// transverse to the curve. Returns the point, the unit tangent ∇g×∇q/|…| there and the
    /// singularity measure σ there (from the same gradients).
    pub fn solve_on_plane(&self, p0: DVec3, a: DVec3, n: DVec3, sigma: f64) -> Option<(DVec3, DVec3, f64)> {
        let mut p = p0;
        let mut prev = f64::INFINITY;
        for _ in 0..MAX_NEWTON {
            let (g, q, gg, gq) = self.grads(p);
            let h = n.dot(p - a) - sigma;
            let d = solve3([gg, gq, n], [g, q, h])?;
            p -= d;
            let dl = d.length();
            let scale = 1.0 + p.length();
            // Converged: Newton converges quadratically, so after a step of 1e-9 the error is
            // ~κ·1e-18, below rounding. Near a singular point, where the Jacobian is
            // ill-conditioned, also accept a step that stopped shrinking far below 1e-12.
            let stalled = dl <= 1e-13 * scale && dl > 0.25 * prev;
            prev = dl;
            if dl <= 1e-9 * scale || stalled {
                let (_, _, gg, gq) = self.grads(p);
                let t = gg.cross(gq);
                let l = t.length();
                if !(l > 0.0) || !p.is_finite() {
                    return None;
                }
                return Some((p, t / l, l / (gg.length() * gq.length())));
            }
        }
        None
    }
}

/// max(|g|/|∇g|, |q|/|∇q|).
#[inline]
pub fn residual_of(g: f64, q: f64, a: DVec3, b: DVec3) -> f64 {
    if !(g.is_finite() && q.is_finite() && a.is_finite() && b.is_finite()) {
        return f64::INFINITY;
    }
    let rg = if g == 0.0 { 0.0 } else { g.abs() / a.length() };
    let rq = if q == 0.0 { 0.0 } else { q.abs() / b.length() };
    rg.max(rq)
}

/// The Gauss–Newton least-norm step for F = [g, q] with J = [a; b]; falls back to the two
/// single-surface steps when a ∥ b.
fn least_norm_step(g: f64, q: f64, a: DVec3, b: DVec3) -> DVec3 {
    let aa = a.length_squared();
    let bb = b.length_squared();
    let ab = a.dot(b);
    let det = aa * bb - ab * ab;
    if det > 1e-20 * aa * bb {
        let l0 = (bb * g - ab * q) / det;
        let l1 = (aa * q - ab * g) / det;
        l0 * a + l1 * b
    } else {
        // Parallel normals (singular point): step onto g, then the part of q's step along b.
        let mut s = DVec3::ZERO;
        if aa > 0.0 {
            s += g / aa * a;
        }
        if bb > 0.0 && aa == 0.0 {
            s += q / bb * b;
        }
        s
    }
}

/// Frame from the jets of g and q at `p`: eqs. (3) and (5).
pub fn frame_from_jets(p: DVec3, gj: &Jet, qj: &Jet) -> Frame {
    let a = gj.grad;
    let b = qj.grad;
    let t = a.cross(b);
    let tl = t.length();
    let d = a.length() * b.length();
    let sigma = if d > 0.0 { tl / d } else { 0.0 };
    let mut f = Frame {
        p,
        g: gj.value,
        q: qj.value,
        grad_g: a,
        grad_q: b,
        k: DVec3::ZERO,
        c: DVec3::ZERO,
        sigma,
        dsigma: 0.0,
    };
    if !(sigma > SINGULAR_SIGMA) || !sigma.is_finite() {
        return f;
    }
    let k = t / tl; // eq. (3)
    let kgk = k.dot(gj.hess * k);
    let kqk = k.dot(qj.hess * k);
    // eq. (5): W cᵀ = [−k G2 kᵀ, −k Q2 kᵀ, 0]ᵀ, W = rows (G1, Q1, k).
    let c = solve3([a, b, k], [-kgk, -kqk, 0.0]).unwrap_or(DVec3::ZERO);
    // dσ/ds along k (see [`Frame::dsigma`]).
    let (da, db) = (gj.hess * k, qj.hess * k);
    let dt = da.cross(b) + a.cross(db);
    let ds =
        sigma * (t.dot(dt) / (tl * tl) - a.dot(da) / a.length_squared() - b.dot(db) / b.length_squared());
    f.k = k;
    f.c = c;
    f.dsigma = if ds.is_finite() { ds } else { 0.0 };
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle() -> Curve {
        Curve::new(
            Surface::parse("x^2 + y^2 + z^2 - 1", &[]).unwrap(),
            Surface::parse("z - 0.6", &[]).unwrap(),
        )
    }

    #[test]
    fn frame_of_sphere_plane_circle() {
        let c = circle();
        for i in 0..12 {
            let th = i as f64 * 0.5;
            let p = DVec3::new(0.8 * th.cos(), 0.8 * th.sin(), 0.6);
            let f = c.frame(p);
            assert!(f.k.dot(f.grad_g).abs() < 1e-15, "k ⟂ ∇g");
            assert!(f.k.dot(f.grad_q).abs() < 1e-15, "k ⟂ ∇q");
            assert!(f.c.dot(f.k).abs() < 1e-14, "c ⟂ k");
            assert!((f.c.length() - 1.0 / 0.8).abs() < 1e-14, "|c| wanted 1.25 got {}", f.c.length());
            // c points to the circle's centre (0, 0, 0.6).
            let inward = (DVec3::new(0.0, 0.0, 0.6) - p).normalize();
            assert!((f.c.normalize() - inward).length() < 1e-14);
            // ∇g × ∇q = (2p) × e_z runs clockwise seen from +z: k = (sin θ, −cos θ, 0).
            assert!((f.k - DVec3::new(th.sin(), -th.cos(), 0.0)).length() < 1e-14);
        }
    }

    #[test]
    fn projection_lands_on_the_curve_perpendicularly() {
        let c = circle();
        let pr = c.project(DVec3::new(0.9, 0.1, 0.7)).unwrap();
        assert!(pr.residual < 1e-15);
        assert!((pr.p.z - 0.6).abs() < 1e-15);
        assert!((pr.p.truncate().length() - 0.8).abs() < 1e-15);
        let err = c.project(DVec3::new(0.0, 0.0, 0.6)).unwrap_err().to_string();
        assert!(err.contains("is not near the curve g=q=0: residual"), "{err}");
    }

    #[test]
    fn solve3_solves_and_detects_singularity() {
        let r = [DVec3::new(2.0, 1.0, 0.0), DVec3::new(0.0, 3.0, 1.0), DVec3::new(1.0, 0.0, 4.0)];
        let x = DVec3::new(0.3, -1.2, 2.5);
        let b = [r[0].dot(x), r[1].dot(x), r[2].dot(x)];
        assert!((solve3(r, b).unwrap() - x).length() < 1e-14);
        assert!(solve3([r[0], r[0], r[2]], b).is_none());
    }
}
