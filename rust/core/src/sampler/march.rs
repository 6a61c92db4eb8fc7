//! The exact march ("plane-section quadrature") of [`Method::Exact`](super::Method::Exact).
//!
//! To advance a point p on the curve by arc length h along the unit travel tangent n = ±k(p):
//! 1. Parametrise the curve near p by σ = n·(x − p), the distance along the tangent. The curve
//!    point p(σ) solves g = 0, q = 0, n·(x − p) = σ: Newton on three equations whose Jacobian
//!    rows ∇g, ∇q, n are well conditioned while the curve turns less than 90° from n.
//! 2. Along the curve ds/dσ = 1/|k(p(σ))·n|, so the arc length is S(σ) = ∫₀^σ dσ'/|k·n|.
//!    We integrate it with 3-, 4- or 6-point Gauss–Legendre chosen by κh (see [`rule`]), each
//!    keeping the relative error below ~1e-15 for its range of substep lengths.
//! 3. Solve S(σ) = h for σ by one Newton step with a second-order correction, starting from
//!    σ₀ = h − κ²h³/6 (the chord of a circle); the quadrature is redone only if the first guess
//!    was far off.
//!
//! Substeps are limited to κh ≤ 0.3 (κ = |c| at the substep's start, eq. 5) and to a maximum
//! length fitted to the scene; a substep whose end tangent turns by more than 45° is halved.
//! Each substep costs one Hessian evaluation (for c) and 4 to 8 plane solves of 2 to 3 Newton
//! iterations on gradients. The position error per substep is at rounding level (~1e-16), so
//! after thousands of frames it stays well under 1e-10 (see the README's Accuracy table).
//!
//! # Singular points
//! Where ∇g × ∇q = 0 the tangent of eq. (3) is 0/0. Along a branch through a transversal
//! self-crossing the cross product changes sign, so the march tracks the travel direction by
//! continuity (the branch whose tangent continues the incoming one) and reports the crossing,
//! located by bisection, in [`Sampling::singular_points`](super::Sampling::singular_points).

use super::SingularPoint;
use crate::curve::{fmt_num, fmt_point, Curve, Frame};
use crate::Error;
use glam::DVec3;

/// Travel state: a point on the curve, the curve's frame there, and the orientation of travel
/// relative to eq. (3)'s k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarchState {
    pub p: DVec3,
    /// The frame at `p` ([`Curve::frame`]): evaluated once per accepted substep.
    pub frame: Frame,
    /// Unit travel tangent (±k).
    pub t: DVec3,
    /// +1 when travel follows ∇g×∇q, −1 when against it.
    pub orient: f64,
}

/// Gauss–Legendre nodes (positive half) and weights on [−1, 1], for 3, 4 and 6 points.
const GL3: [(f64, f64); 2] =
    [(0.0, 0.888_888_888_888_889), (0.774_596_669_241_483_4, 0.555_555_555_555_555_6)];
const GL4: [(f64, f64); 2] =
    [(0.339_981_043_584_856_3, 0.652_145_154_862_546_1), (0.861_136_311_594_052_6, 0.347_854_845_137_453_9)];
const GL6: [(f64, f64); 3] = [
    (0.238_619_186_083_196_9, 0.467_913_934_572_691),
    (0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (0.932_469_514_203_152, 0.171_324_492_379_170_4),
];

/// The Gauss–Legendre rule for a substep with κh = `kh`: the m-point rule's error on
/// S(σ) = ∫ dσ/|k·n| is about c_m (κh)^{2m} h, so 3 points suffice below κh = 0.003, 4 below
/// 0.06 and 6 up to the substep limit 0.3, each keeping the relative error under ~1e-15.
fn rule(kh: f64) -> (&'static [(f64, f64)], bool) {
    if kh <= 0.003 {
        (&GL3, true)
    } else if kh <= 0.06 {
        (&GL4, false)
    } else {
        (&GL6, false)
    }
}

/// A solved quadrature node: its σ, the curve point and the unit tangent oriented along n.
#[derive(Clone, Copy, Debug)]
struct Node {
    sigma: f64,
    p: DVec3,
    k: DVec3,
    /// ±1: eq. (3)'s raw k (∇g×∇q normalised) is `raw * k`.
    raw: f64,
}

/// Most substeps one call to [`Marcher::advance`] may take.
pub const MAX_SUBSTEPS: usize = 200_000;

/// Exact arc-length marching along a curve (see the module docs).
pub struct Marcher<'a> {
    pub curve: &'a Curve,
    /// Longest substep, in scene units.
    pub max_step: f64,
    /// Singular points crossed so far.
    pub singular: Vec<SingularPoint>,
    /// Substeps accepted so far (each evaluated the frame, i.e. the Hessians, once).
    pub substeps: usize,
}

impl<'a> Marcher<'a> {
    pub fn new(curve: &'a Curve, max_step: f64) -> Marcher<'a> {
        Marcher { curve, max_step, singular: Vec::new(), substeps: 0 }
    }

    /// Start on the curve: project `p0`, check it is regular, orient along k (or against it).
    pub fn start(&self, p0: DVec3, reverse: bool) -> Result<MarchState, Error> {
        let pr = self
            .curve
            .project(p0)
            .map_err(|e| Error::new(e.to_string().replacen("point ", "start point ", 1)))?;
        let f = self.curve.frame(pr.p);
        if !(f.sigma > 1e-7) {
            return Err(Error::new(format!(
                "start point {} projects to {}, a singular point of g=q=0 (σ = {}): the surfaces are \
                 tangent there, so the curve is a single point, empty, or crosses itself; move the start",
                fmt_point(p0),
                fmt_point(pr.p),
                fmt_num(f.sigma)
            )));
        }
        let orient = if reverse { -1.0 } else { 1.0 };
        Ok(MarchState { p: pr.p, frame: f, t: orient * f.k, orient })
    }

    /// Advance `st` by the signed arc length `ds` (negative: backwards). `s_now` is the arc
    /// length at `st`, used to report singular points.
    pub fn advance(&mut self, st: &mut MarchState, ds: f64, s_now: f64) -> Result<(), Error> {
        if ds == 0.0 {
            return Ok(());
        }
        if !ds.is_finite() {
            return Err(Error::new(format!("arc-length step {ds} is not finite")));
        }
        let dir = ds.signum();
        let mut remaining = ds.abs();
        let mut done = 0.0;
        let mut n = dir * st.t;
        let mut h_try = f64::INFINITY;
        for _ in 0..MAX_SUBSTEPS {
            if remaining <= 0.0 {
                st.t = dir * n;
                return Ok(());
            }
            let frame = st.frame;
            let kappa = frame.c.length();
            let mut h = remaining.min(self.max_step).min(h_try * 2.0);
            if kappa > 0.0 {
                h = h.min(0.3 / kappa);
            }
            let mut ok = None;
            for _ in 0..40 {
                if let Some((pb, kb)) = self.substep(st.p, n, frame.c, h) {
                    if kb.dot(n).abs() >= std::f64::consts::FRAC_1_SQRT_2 {
                        ok = Some((pb, kb));
                        break;
                    }
                }
                h *= 0.5;
            }
            // A substep this small means the curve ends here (e.g. at the edge of sqrt's domain)
            // or is singular beyond repair: stop instead of crawling.
            let ok = ok.filter(|_| h >= 1e-9 * self.max_step);
            let Some((pb, kb)) = ok else {
                return Err(Error::new(format!(
                    "cannot advance along the curve from {} at arc length {} (the curve ends, \
                     turns back sharply or is singular there)",
                    fmt_point(st.p),
                    fmt_num(s_now + dir * done)
                )));
            };
            // Orientation by continuity: travel keeps the side of the incoming tangent.
            let raw_sign_before = st.orient * dir; // travel n = raw_sign_before · k_raw(pa)
            let raw_sign_after = if kb.dot(n) >= 0.0 { 1.0 } else { -1.0 };
            if raw_sign_after != raw_sign_before {
                self.locate_crossing(st.p, n, h, raw_sign_before, s_now + dir * done, dir);
            }
            n = raw_sign_after * kb;
            st.orient = raw_sign_after * dir;
            st.p = pb;
            st.frame = self.curve.frame(pb);
            self.substeps += 1;
            remaining -= h;
            done += h;
            h_try = h;
        }
        Err(Error::new(format!("gave up after {MAX_SUBSTEPS} substeps advancing from {}", fmt_point(st.p))))
    }

    /// S(σ) = ∫₀^σ dσ'/|k·n| by Gauss–Legendre (see [`rule`]). The nodes are solved in order
    /// along the curve, each seeded by a second-order step from the previous one
    /// (p + τk + ½τ²c, τ = Δσ/|k·n|), so that Newton needs two iterations. Returns S and the last
    /// node (σ, point, k oriented along n), which seeds the end point.
    fn arc(&self, pa: DVec3, n: DVec3, c: DVec3, sigma: f64) -> Option<(f64, Node)> {
        let (half, has_centre) = rule(sigma.abs() * c.length());
        let mut sum = 0.0;
        let mut prev = Node { sigma: 0.0, p: pa, k: n, raw: 1.0 };
        // Nodes in increasing x: the negative half reversed, the centre, the positive half.
        let neg = half.iter().rev().filter(|(x, _)| *x > 0.0).map(|&(x, w)| (-x, w));
        let pos = half.iter().filter(|(x, _)| *x > 0.0 || has_centre).copied();
        for (x, w) in neg.chain(pos) {
            let node = self.next_node(&prev, pa, n, c, 0.5 * sigma * (1.0 + x))?;
            sum += w / node.k.dot(n);
            prev = node;
        }
        Some((0.5 * sigma * sum, prev))
    }

    /// The curve point on the plane n·(x − pa) = σ, seeded from the node `prev`.
    fn next_node(&self, prev: &Node, pa: DVec3, n: DVec3, c: DVec3, sigma: f64) -> Option<Node> {
        let tau = (sigma - prev.sigma) / prev.k.dot(n);
        let guess = prev.p + tau * prev.k + 0.5 * tau * tau * c;
        let (p, k) = self.curve.solve_on_plane(guess, pa, n, sigma)?;
        let raw = if k.dot(n) >= 0.0 { 1.0 } else { -1.0 };
        let k = raw * k;
        (k.dot(n) > 0.2).then_some(Node { sigma, p, k, raw })
    }

    /// One substep of arc length `h` from `pa` along the unit tangent `n`; `c` is the
    /// curvature vector at `pa`. Returns the end point and the unit k (eq. 3, raw sign) there.
    fn substep(&self, pa: DVec3, n: DVec3, c: DVec3, h: f64) -> Option<(DVec3, DVec3)> {
        let kappa2 = c.length_squared();
        let mut sigma = h - kappa2 * h * h * h / 6.0;
        for _ in 0..6 {
            let (s, last) = self.arc(pa, n, c, sigma)?;
            let end = self.next_node(&last, pa, n, c, sigma)?;
            let kn = end.k.dot(n);
            // f = dS/dσ = 1/(k·n), f' = −(c·n)/(k·n)³ (c at the end approximated by c at pa).
            let f = 1.0 / kn;
            let fp = -c.dot(n) / (kn * kn * kn);
            let r = h - s;
            // Solve r = f δ + ½ f' δ² for the small root δ.
            let d0 = r / f;
            let d = d0 - 0.5 * fp * d0 * d0 / f;
            if d.abs() <= 1e-5 * h {
                let fin = if d == 0.0 { end } else { self.next_node(&end, pa, n, c, sigma + d)? };
                // Return k with the raw sign of eq. (3), as the caller tracks orientation.
                return Some((fin.p, fin.raw * fin.k));
            }
            sigma += d;
        }
        None
    }

    /// Signed arc length from `pa` (travel tangent `n`, curvature vector `c` there) to a
    /// nearby curve point `pb`.
    pub fn arc_between(&self, pa: DVec3, n: DVec3, c: DVec3, pb: DVec3) -> f64 {
        let sigma = n.dot(pb - pa);
        self.arc(pa, n, c, sigma).map_or(sigma, |(s, _)| s)
    }

    /// A crossing lies within the substep from `pa` of length `h`: bisect on the sign of
    /// k_raw·n along the plane sections and record the point of least σ.
    fn locate_crossing(&mut self, pa: DVec3, n: DVec3, h: f64, sign_a: f64, s_at_a: f64, dir: f64) {
        let (mut lo, mut hi) = (0.0, h * 1.05);
        let mut best = (pa, f64::INFINITY, 0.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let guess = pa + mid * n;
            match self.curve.solve_on_plane(guess, pa, n, mid) {
                Some((p, k)) => {
                    let (_, sig) = self.curve.tangent(p);
                    if sig < best.1 {
                        best = (p, sig, mid);
                    }
                    if (k.dot(n) >= 0.0) == (sign_a > 0.0) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                None => hi = mid,
            }
            if hi - lo < 1e-13 {
                break;
            }
        }
        let (p, sig, at) = best;
        if sig < 1e-3 {
            let s = s_at_a + dir * at;
            if !self.singular.iter().any(|q| (q.p - p).length() < 1e-6) {
                self.singular.push(SingularPoint { p, s, sigma: sig.max(0.0) });
            }
        }
    }
}
