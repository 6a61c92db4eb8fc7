//! The exact march ("plane-section quadrature") of [`Method::Exact`](super::Method::Exact).
//!
//! To advance a point p on the curve by arc length h along the unit travel tangent n = ±k(p):
//! 1. Parametrise the curve near p by σ = n·(x − p), the distance along the tangent. The curve
//!    point p(σ) solves g = 0, q = 0, n·(x − p) = σ: Newton on three equations whose Jacobian
//!    rows ∇g, ∇q, n are well conditioned while the curve turns less than 90° from n.
//! 2. Along the curve ds/dσ = 1/|k(p(σ))·n|, so the arc length is S(σ) = ∫₀^σ dσ'/|k·n|.
//!    We integrate it with 3-, 4- or 6-point Gauss–Legendre chosen by κh (`quad.rs`), each
//!    keeping the relative error below ~1e-15 for its range of substep lengths.
//! 3. Solve S(σ) = h for σ by one Newton step with a second-order correction, starting from
//!    σ₀ = h − κ²h³/6 (the chord of a circle); the quadrature is redone only if the first guess
//!    was far off.
//!
//! # Substep control
//! Before a substep, from the frame at its start (κ = |c|, eq. 5; the singularity measure
//! σ_s = |∇g×∇q|/(|∇g||∇q|) and its derivative σ_s' along the travel, [`Frame::dsigma`]):
//! - κh ≤ 0.3 (0.2 where σ_s < 0.1) and h ≤ the scene's maximum step;
//! - where σ_s > [`SIGMA_CROSSING`]: h ≤ 0.2 σ_s/|σ_s'| (0.15 where σ_s < 0.1), a fifth of the
//!   distance to where σ_s would vanish; not on the way out of a crossing just passed, where the
//!   branch is smooth. Near a near-tangency σ_s ≈ √(σ_min² + u²/L²) at distance u from its
//!   narrowest point (L the surfaces' length scale), so σ_s/|σ_s'| ≥ ρ²/u with
//!   ρ = √(u² + σ_min²L²) the distance to the complex singular point of the parametrisation,
//!   which bounds the Gauss–Legendre error, ~(h/4ρ)^{2m}. Approaching, the substeps shrink
//!   geometrically down to the size of the turn (≈ σ_min L, where κ ≈ 1/ρ takes over) and grow
//!   again leaving it, so that the quadrature sees the turn instead of jumping the gap beside
//!   it; the 6-point rule is used while this limit binds.
//!
//! After it, from its nodes (no further evaluation, see `quad.rs`), the substep is rejected and
//! retried shorter when
//! - the end tangent turned by more than 45°, or a node's by more than ~78°;
//! - the curvature between nodes, |Δk|/|Δp|, exceeds 0.45/h (the curve turns tighter inside
//!   the substep than at its start): retried with h = 0.3/that curvature; or it exceeds 1.5×
//!   the start's κ while above 0.005/h (curvature growing inside the substep); the quadrature
//!   rule is in any case chosen by the largest curvature seen;
//! - a node lies farther from its second-order seed than a quarter of the node spacing (Newton
//!   found another branch);
//! - σ_s fell below a quarter of its start value while above [`SIGMA_CROSSING`];
//! - k_raw·n changed sign (the branch was left or a crossing passed) and bisection along the
//!   plane sections finds no point with σ_s ≤ [`SIGMA_CROSSING`]: the substep jumped a gap.
//!
//! Each accepted substep costs one Hessian evaluation (the frame at its end, which gives c and
//! σ_s' for the next one) and 4 to 8 plane solves of 2 to 3 Newton iterations on gradients; a
//! rejected one costs only its plane solves. The position error per substep is at rounding
//! level (~1e-16), so after thousands of frames it stays well under 1e-10 (see the README's
//! Accuracy table).
//!
//! # Singular points
//! Where ∇g × ∇q = 0 the tangent of eq. (3) is 0/0. Along a branch through a transversal
//! self-crossing the cross product changes sign, so the march tracks the travel direction by
//! continuity (the branch whose tangent continues the incoming one). A substep whose k_raw·n
//! changes sign is accepted as a crossing only if bisection finds σ_s ≤ [`SIGMA_CROSSING`]
//! inside it; the point is recorded with `crossing: true`. A passage whose σ_s has a minimum
//! below [`SIGMA_NEAR`] without a crossing is followed round and recorded with
//! `crossing: false` and its σ_min (golden-section search). Both are listed in
//! [`Sampling::singular_points`](super::Sampling::singular_points), merged per point.

use super::quad::{arc, rule_points, substep, Seen};
use super::SingularPoint;
use crate::curve::{fmt_num, fmt_point, Curve, Frame};
use crate::surface::EvalCounts;
use crate::Error;
use glam::DVec3;

/// Crossing tolerance: a substep may continue straight across a point where the branch is
/// left (k_raw·n changes sign) only if σ_s ≤ this somewhere inside it. Passages with a larger
/// σ_min are always followed round their turn.
pub const SIGMA_CROSSING: f64 = 1e-4;
/// Passages with σ_min below this are reported in `singular_points`.
pub const SIGMA_NEAR: f64 = 1e-2;
/// The near-singularity rule: h ≤ BETA σ_s/|σ_s'| (module docs).
const BETA: f64 = 0.2;
/// Below this σ_s the substep limits tighten to κh ≤ 0.2 and h ≤ 0.15 σ_s/|σ_s'|.
const SIGMA_TIGHT: f64 = 0.1;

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
    /// A crossing was passed and σ_s has been rising since: the branch is smooth there, so the
    /// near-singularity rule does not limit the substeps leaving it.
    pub leaving_crossing: bool,
}

/// An accepted substep: the end point, eq. (3)'s raw k there, and the located crossing
/// (point, σ, plane offset) when the crossing rule was applied.
type Accepted = (DVec3, DVec3, Option<(DVec3, f64, f64)>);

/// Most substeps one call to [`Marcher::advance`] may take.
pub const MAX_SUBSTEPS: usize = 200_000;

/// Exact arc-length marching along a curve (see the module docs).
pub struct Marcher<'a> {
    pub curve: &'a Curve,
    /// Longest substep, in scene units.
    pub max_step: f64,
    /// Singular points and near-singular passages met so far, one entry per passage (merged
    /// per point by [`super::singular::merge`]).
    pub singular: Vec<SingularPoint>,
    /// Substeps accepted so far (each evaluated the frame, i.e. the Hessians, once).
    pub substeps: usize,
    /// Substeps rejected by the substep control (no Hessian evaluated).
    pub rejected: usize,
    /// The Hessian evaluations of the frames evaluated so far (the start's, then one frame per
    /// accepted substep), for the pipeline's statistics.
    pub counts: EvalCounts,
}

impl<'a> Marcher<'a> {
    pub fn new(curve: &'a Curve, max_step: f64) -> Marcher<'a> {
        Marcher {
            curve,
            max_step,
            singular: Vec::new(),
            substeps: 0,
            rejected: 0,
            counts: EvalCounts::default(),
        }
    }

    /// Start on the curve: project `p0`, check it is regular, orient along k (or against it).
    pub fn start(&mut self, p0: DVec3, reverse: bool) -> Result<MarchState, Error> {
        let pr = self.curve.project(p0).map_err(|e| Error::at("start", e))?;
        let f = self.curve.frame_counted(pr.p, &mut self.counts);
        if !(f.sigma > 1e-7) {
            return Err(Error::at(
                "start",
                format!(
                    "point {} projects to {}, a singular point of g=q=0 (σ = {}): the surfaces are \
                 tangent there, so the curve is a single point, empty, or crosses itself; move the start",
                    fmt_point(p0),
                    fmt_point(pr.p),
                    fmt_num(f.sigma)
                ),
            ));
        }
        let orient = if reverse { -1.0 } else { 1.0 };
        Ok(MarchState { p: pr.p, frame: f, t: orient * f.k, orient, leaving_crossing: false })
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
            // travel n = raw_sign_before · k_raw(pa)
            let raw_sign_before = st.orient * dir;
            let dsig = raw_sign_before * frame.dsigma; // dσ_s/ds along n
            if dsig < 0.0 {
                st.leaving_crossing = false;
            }
            // Within the crossing tolerance the substep may jump straight across: it is not
            // limited by the previous one (whose end may lie on the crossing itself).
            let near_crossing = frame.sigma <= SIGMA_CROSSING;
            let mut h = remaining.min(self.max_step);
            if !near_crossing {
                h = h.min(h_try * 2.0);
            }
            // Where σ_s < 0.1 the nearest complex singular point is close (≈ σ_s L): tighter limits.
            let tight = frame.sigma < SIGMA_TIGHT;
            if kappa > 0.0 {
                h = h.min(if tight { 0.2 } else { 0.3 } / kappa);
            }
            // Near-singularity rule (module docs).
            let h_sigma = if !near_crossing && dsig != 0.0 && !(st.leaving_crossing && dsig > 0.0) {
                (if tight { 0.15 } else { BETA }) * frame.sigma / dsig.abs()
            } else {
                f64::INFINITY
            };
            h = h.min(h_sigma);
            let mut ok = None;
            for _ in 0..40 {
                // The quadrature rule is chosen by the limiting rate: κ, or 0.3/h_σ.
                let rate = kappa.max(0.3 / h_sigma);
                match self.try_substep(st.p, n, &frame, rate, h, raw_sign_before) {
                    Ok(r) => {
                        ok = Some(r);
                        break;
                    }
                    Err(h_next) => {
                        self.rejected += 1;
                        h = h_next;
                    }
                }
            }
            // A substep this small means the curve ends here (e.g. at the edge of sqrt's domain)
            // or is singular beyond repair: stop instead of crawling. (Unless it is all that is
            // left of the step, e.g. the last sliver of a frame next to a stop in the speed.)
            let ok = ok.filter(|_| h >= (1e-9 * self.max_step).min(remaining));
            let Some((pb, kb, crossing)) = ok else {
                return Err(Error::new(format!(
                    "cannot advance along the curve from {} at arc length {} (the curve ends, \
                     turns back sharply or is singular there)",
                    fmt_point(st.p),
                    fmt_num(s_now + dir * done)
                )));
            };
            let s_at_a = s_now + dir * done;
            // Orientation by continuity: travel keeps the side of the incoming tangent.
            let raw_sign_after = if kb.dot(n) >= 0.0 { 1.0 } else { -1.0 };
            let pa = st.p;
            let n_new = raw_sign_after * kb;
            st.orient = raw_sign_after * dir;
            st.p = pb;
            st.frame = self.curve.frame_counted(pb, &mut self.counts);
            self.substeps += 1;
            if let Some(at) = crossing {
                self.record(at, pa, n, frame.c, s_at_a, dir, true);
                st.leaving_crossing = true;
            } else if dsig < 0.0
                && raw_sign_after * st.frame.dsigma >= 0.0
                && frame.sigma.min(st.frame.sigma) < 2.0 * SIGMA_NEAR
            {
                // σ_s has its minimum inside this substep: a near-singular passage, followed.
                let at = self.locate_passage(pa, n, frame.c, n.dot(pb - pa));
                if at.1 < SIGMA_NEAR {
                    self.record(at, pa, n, frame.c, s_at_a, dir, false);
                }
            }
            n = n_new;
            remaining -= h;
            done += h;
            h_try = h;
        }
        Err(Error::new(format!("gave up after {MAX_SUBSTEPS} substeps advancing from {}", fmt_point(st.p))))
    }

    /// Signed arc length from `pa` (travel tangent `n`, curvature vector `c` there) to a
    /// nearby curve point `pb`.
    pub fn arc_between(&self, pa: DVec3, n: DVec3, c: DVec3, pb: DVec3) -> f64 {
        let sigma = n.dot(pb - pa);
        arc(self.curve, pa, n, c, 0.0, sigma, &mut Seen::new()).map_or(sigma, |(s, _)| s)
    }

    /// One substep of length `h` from `pa` (travel tangent `n`, frame `frame`), checked by the
    /// substep control (module docs). Accepted: the end point, k_raw there, and the located
    /// crossing if the crossing rule was applied. Rejected: the length to retry with.
    fn try_substep(
        &self,
        pa: DVec3,
        n: DVec3,
        frame: &Frame,
        rate: f64,
        h: f64,
        raw_sign_before: f64,
    ) -> Result<Accepted, f64> {
        let Some(mut sub) = substep(self.curve, pa, n, frame.c, rate, h) else { return Err(0.5 * h) };
        if sub.k.dot(n).abs() < std::f64::consts::FRAC_1_SQRT_2 {
            return Err(0.5 * h);
        }
        if sub.seen.kappa * h > 0.45 {
            return Err((0.3 / sub.seen.kappa).min(0.5 * h));
        }
        // The rule is chosen by the largest curvature seen, not only the one at the start.
        if rule_points(sub.seen.kappa * h) > sub.seen.points {
            match substep(self.curve, pa, n, frame.c, sub.seen.kappa, h) {
                Some(s2) => sub = s2,
                None => return Err(0.5 * h),
            }
        }
        let seen = sub.seen;
        // Curvature growing inside a substep that is not short for it: the integrand varies on
        // a scale the start did not see; retry shorter.
        if seen.kappa * h > 0.005 && seen.kappa > 1.5 * frame.c.length() {
            return Err(0.5 * h);
        }
        if seen.seed > 0.25 {
            return Err(0.5 * h);
        }
        let sig_a = frame.sigma;
        if sig_a > SIGMA_CROSSING && seen.sigma < 0.25 * sig_a {
            return Err(0.5 * h);
        }
        let raw_sign_after = if sub.k.dot(n) >= 0.0 { 1.0 } else { -1.0 };
        if raw_sign_after == raw_sign_before {
            return Ok((sub.p, sub.k, None));
        }
        let at = self.locate_crossing(pa, n, n.dot(sub.p - pa), raw_sign_before);
        if at.1 <= SIGMA_CROSSING {
            Ok((sub.p, sub.k, Some(at)))
        } else {
            // k_raw·n flipped with σ_s > SIGMA_CROSSING all along: a jump across a gap.
            Err(0.5 * h)
        }
    }
}
