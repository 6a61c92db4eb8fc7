//! Second-order time-optimal timing on an s-grid: TOPP-RA (Pham & Pham 2018) with the
//! 2-variable LPs of each grid point replaced by closed-form intervals.
//!
//! Unknowns: u = ṡ² at the grid points and x = s̈, constant on each interval of length Δ, so
//! u_{i+1} = u_i + 2Δx_i and ṡ is linear in t on each interval (a `linear` speed profile
//! through the grid times reproduces the motion exactly). Every limit is a constraint on
//! (u, x) at a point ([`Rows`]): linear rows a_u·u + a_x·x ≤ b (speed, normal, tangential, axis
//! and joint limits) and one ellipse x² + κ²u² ≤ A² for |p̈| ≤ A (k ⟂ c). The interval's x must
//! satisfy the constraints of both its ends (toppra's "interpolation" discretisation), at u_i
//! and at u_{i+1} = u_i + 2Δx: for a given u_i every such constraint is an interval of x in
//! closed form (a linear row stays linear in x; the ellipse becomes a quadratic).
//! - Backward pass: the controllable set at the end is {0} (rest); K_i = [0, hi_i] where hi_i
//!   is the largest u at point i with an admissible x leading into K_{i+1}. The feasible u form
//!   an interval containing 0 (all constraints are convex and (0, 0) is feasible), so hi_i is
//!   found by bisection on that closed-form test (to 1e-15 relative).
//! - Forward pass: from u_0 = 0 take the largest admissible x that keeps u_{i+1} ≤ hi_{i+1}.
//! - Time: Δt_i = 2Δ/(√u_i + √u_{i+1}).

use super::path::PathPoint;
use crate::motion_limits::Limits;
use crate::Error;

/// The constraints of one grid point on (u, x).
#[derive(Clone, Debug, Default)]
pub struct Rows {
    /// a_u·u + a_x·x ≤ b.
    lin: Vec<[f64; 3]>,
    /// x² + κ²u² ≤ A²: (κ², A²).
    ell: Option<(f64, f64)>,
}

impl Rows {
    pub fn new(pt: &PathPoint, lim: &Limits) -> Rows {
        let mut lin = Vec::new();
        let kappa = pt.c.length();
        let (k, c) = (pt.k.to_array(), pt.c.to_array());
        if let Some(v) = lim.speed {
            lin.push([1.0, 0.0, v * v]);
        }
        if let Some(a) = lim.normal_acceleration {
            lin.push([kappa, 0.0, a]);
        }
        if let Some(a) = lim.tangential_acceleration {
            lin.push([0.0, 1.0, a]);
            lin.push([0.0, -1.0, a]);
        }
        if let Some(v) = lim.axis_speed {
            for j in 0..3 {
                lin.push([k[j] * k[j], 0.0, v[j] * v[j]]);
            }
        }
        if let Some(a) = lim.axis_acceleration {
            for j in 0..3 {
                lin.push([c[j], k[j], a[j]]);
                lin.push([-c[j], -k[j], a[j]]);
            }
        }
        if let Some(w) = lim.joint_speed {
            for d in pt.dtheta {
                lin.push([d * d, 0.0, w * w]);
            }
        }
        if let Some(a) = lim.joint_acceleration {
            for j in 0..9 {
                lin.push([pt.ddtheta[j], pt.dtheta[j], a]);
                lin.push([-pt.ddtheta[j], -pt.dtheta[j], a]);
            }
        }
        lin.retain(|r| r[0] != 0.0 || r[1] != 0.0);
        let ell = lim.acceleration.map(|a| (kappa * kappa, a * a));
        Rows { lin, ell }
    }
}

/// An interval of x, possibly empty (lo > hi).
#[derive(Clone, Copy, Debug)]
struct Span {
    lo: f64,
    hi: f64,
}

impl Span {
    fn all() -> Span {
        Span { lo: f64::NEG_INFINITY, hi: f64::INFINITY }
    }
    /// Intersect with {x: α x ≤ β}.
    fn cut(&mut self, alpha: f64, beta: f64) {
        if alpha > 0.0 {
            self.hi = self.hi.min(beta / alpha);
        } else if alpha < 0.0 {
            self.lo = self.lo.max(beta / alpha);
        } else if !(beta >= 0.0) {
            self.lo = f64::INFINITY;
        }
    }
    /// Intersect with {x: a x² + b x + c ≤ 0}, a > 0.
    fn quad(&mut self, a: f64, b: f64, c: f64) {
        let d = b * b - 4.0 * a * c;
        if !(d >= 0.0) {
            self.lo = f64::INFINITY;
            return;
        }
        let r = d.sqrt();
        // Roots without cancellation.
        let q = -0.5 * (b + b.signum() * r);
        let (r1, r2) = if q != 0.0 { (q / a, c / q) } else { (0.0, 0.0) };
        self.lo = self.lo.max(r1.min(r2));
        self.hi = self.hi.min(r1.max(r2));
    }
    fn empty(&self) -> bool {
        !(self.lo <= self.hi)
    }
}

/// The admissible x at u on the interval from point `a` (at u) to point `b` (at u + 2Δx),
/// with u + 2Δx ∈ [0, hi_b].
fn admissible(u: f64, a: &Rows, b: &Rows, delta: f64, hi_b: f64) -> Span {
    let mut sp = Span::all();
    for r in &a.lin {
        sp.cut(r[1], r[2] - r[0] * u);
    }
    if let Some((k2, a2)) = a.ell {
        sp.quad(1.0, 0.0, k2 * u * u - a2);
    }
    let d2 = 2.0 * delta;
    for r in &b.lin {
        sp.cut(r[1] + d2 * r[0], r[2] - r[0] * u);
    }
    if let Some((k2, a2)) = b.ell {
        // x² + κ²(u + 2Δx)² ≤ A².
        sp.quad(1.0 + d2 * d2 * k2, 2.0 * d2 * k2 * u, k2 * u * u - a2);
    }
    sp.cut(d2, hi_b - u);
    sp.cut(-d2, u);
    sp
}

/// Whether some x is admissible at u at point `a` alone (the maximum velocity curve's test).
fn admissible_alone(u: f64, a: &Rows) -> bool {
    let mut sp = Span::all();
    for r in &a.lin {
        sp.cut(r[1], r[2] - r[0] * u);
    }
    if let Some((k2, a2)) = a.ell {
        sp.quad(1.0, 0.0, k2 * u * u - a2);
    }
    !sp.empty()
}

/// The largest u in [0, ∞) passing `ok` (which holds at 0 and fails above some value), by
/// doubling then bisection to 1e-15 relative. `None` when no bound is found below 1e300.
fn largest(ok: impl Fn(f64) -> bool, start: f64) -> Option<f64> {
    let mut hi = start.max(1e-300);
    let mut lo = 0.0;
    while ok(hi) {
        lo = hi;
        hi *= 4.0;
        if hi > 1e300 {
            return None;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    Some(lo)
}

/// The result of [`solve`]: u = ṡ² and the bounds at the grid points, x = s̈ per interval, and
/// the times at the grid points.
#[derive(Clone, Debug)]
pub struct Profile2 {
    pub u: Vec<f64>,
    pub x: Vec<f64>,
    pub t: Vec<f64>,
    /// The controllable bound hi_i (backward pass).
    pub controllable: Vec<f64>,
    /// The maximum velocity curve: the largest u admissible at each point alone.
    pub mvc: Vec<f64>,
}

/// Second-order TOPP-RA over `points` (evenly spaced in s), rest to rest; see the module docs.
pub fn solve(points: &[PathPoint], lim: &Limits) -> Result<Profile2, Error> {
    let n = points.len() - 1;
    let delta = points[1].s - points[0].s;
    let rows: Vec<Rows> = points.iter().map(|p| Rows::new(p, lim)).collect();
    let unbounded = || {
        Error::at(
            "limits",
            "these limits do not bound the motion (nothing limits the acceleration or the speed here); \
             add tangential_acceleration, acceleration or axis_acceleration",
        )
    };
    let mut hi = vec![0.0f64; n + 1];
    for i in (0..n).rev() {
        let (a, b, hb) = (&rows[i], &rows[i + 1], hi[i + 1]);
        hi[i] = largest(|u| !admissible(u, a, b, delta, hb).empty(), hb.max(1.0)).ok_or_else(unbounded)?;
    }
    let mvc: Vec<f64> =
        rows.iter().map(|r| largest(|u| admissible_alone(u, r), 1.0).unwrap_or(f64::INFINITY)).collect();
    let mut u = vec![0.0f64; n + 1];
    let mut x = vec![0.0; n];
    let mut t = vec![0.0; n + 1];
    for i in 0..n {
        let ui = u[i].min(hi[i]);
        let sp = admissible(ui, &rows[i], &rows[i + 1], delta, hi[i + 1]);
        let xi = if sp.empty() { sp.lo.min(sp.hi) } else { sp.hi };
        x[i] = xi;
        u[i + 1] = (ui + 2.0 * delta * xi).clamp(0.0, hi[i + 1]);
        let rate = u[i].sqrt() + u[i + 1].sqrt();
        if !(rate > 0.0) {
            return Err(Error::at(
                "limits",
                format!("these limits allow no motion at arc length {}", crate::curve::fmt_num(points[i].s)),
            ));
        }
        t[i + 1] = t[i] + 2.0 * delta / rate;
    }
    Ok(Profile2 { u, x, t, controllable: hi, mvc })
}
