//! Per-frame samples along the curve: the paper's velocity interpolation (eq. 10), the same
//! step projected back onto the curve, an exact-timing method, and the "linear" (equal
//! arc-length) comparison sequence.
//!
//! # Methods
//! - [`Method::Taylor`]: eq. (10) exactly as written,
//!   pₙ₊₁ = pₙ + vT k + ½(vT)² c + ½v̇T² k, with k (eq. 3) and c (eq. 5) at pₙ and v, v̇ at tₙ.
//!   No correction: it drifts off the curve and off the timing, which the page shows.
//! - [`Method::TaylorProjected`]: eq. (10), then Gauss–Newton projection onto g = q = 0.
//!   On the curve, but the timing error of eq. (10) remains.
//! - [`Method::Exact`] (default): sample n lies on the curve at arc length s(tₙ) = ∫₀^{tₙ} v dt
//!   from the start, with s(t) in closed form ([`crate::speed`]).
//!
//! # The exact march ("plane-section quadrature")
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
//! located by bisection, in [`Sampling::singular_points`].

use crate::curve::{fmt_num, fmt_point, Curve, Frame, SINGULAR_SIGMA};
use crate::speed::SpeedProfile;
use crate::Error;
use glam::DVec3;

/// How the velocity samples are made (the scene's `method` field).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    Taylor,
    TaylorProjected,
    #[default]
    Exact,
}

impl Method {
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "taylor" => Some(Method::Taylor),
            "taylor-projected" => Some(Method::TaylorProjected),
            "exact" => Some(Method::Exact),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Method::Taylor => "taylor",
            Method::TaylorProjected => "taylor-projected",
            Method::Exact => "exact",
        }
    }
}

/// One sample: frame time `t`, target arc length `s` = s(t), speed `v`, its derivative `vdot`,
/// the position `p`, the unit travel tangent `k` at `p`, its residual (see
/// [`Curve::residual`]) and the curve's frame at `p` (∇g, ∇q, eq. (3)'s k, eq. (5)'s c, σ),
/// evaluated once when the sample is made and kept, so that nothing downstream (the arm's
/// hand, the overlays, the error readout) evaluates the Hessians at the sample again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub s: f64,
    pub v: f64,
    pub vdot: f64,
    pub p: DVec3,
    pub k: DVec3,
    pub residual: f64,
    /// The frame at `p` (`frame.k` is eq. (3)'s raw k; `k` above is the travel direction).
    pub frame: Frame,
}

impl Sample {
    /// Eq. (3)'s k oriented along the travel direction.
    pub fn travel_k(&self) -> DVec3 {
        if self.frame.k.dot(self.k) >= 0.0 {
            self.frame.k
        } else {
            -self.frame.k
        }
    }

    /// The curvature vector c (eq. 5), zero where it is not finite (at a singular point).
    pub fn c_or_zero(&self) -> DVec3 {
        if self.frame.c.is_finite() {
            self.frame.c
        } else {
            DVec3::ZERO
        }
    }
}

/// A singular point passed by a sequence: where σ = |∇g×∇q|/(|∇g||∇q|) vanishes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularPoint {
    pub p: DVec3,
    /// Arc length from the start where the sequence crosses it (approximate to 1e-9).
    pub s: f64,
    pub sigma: f64,
}

/// Frame timing of a sequence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    pub fps: f64,
    pub duration: f64,
}

impl Timing {
    /// N = round(duration · fps); there are N + 1 samples, tₙ = n / fps.
    pub fn frames(&self) -> usize {
        (self.duration * self.fps).round().max(0.0) as usize
    }
}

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

/// The sequences may travel at most this many times the longest substep in all.
pub const MAX_TRAVEL_STEPS: f64 = 1e5;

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

/// Everything a sampling run needs.
pub struct SampleSpec<'a> {
    pub curve: &'a Curve,
    pub start: DVec3,
    pub reverse: bool,
    pub speed: &'a SpeedProfile,
    pub timing: Timing,
    pub method: Method,
    /// Longest exact-march substep (scene units).
    pub max_step: f64,
}

fn check_finite(n: usize, p: DVec3, what: &str) -> Result<(), Error> {
    if p.is_finite() {
        Ok(())
    } else {
        Err(Error::new(format!("frame {n}: the {what} sample is not finite (p = {})", fmt_point(p))))
    }
}

/// What one frame of a sequence asks for: its time, the signed arc length from the start, and
/// the speed v and its derivative v̇ at that time (eq. 6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTarget {
    pub t: f64,
    pub s: f64,
    pub v: f64,
    pub vdot: f64,
}

/// The velocity sequence's targets: tₙ = n/fps, s(tₙ) − s(0), v(tₙ), v̇(tₙ) for n = 0..=N.
pub fn velocity_targets(speed: &SpeedProfile, timing: Timing) -> Vec<FrameTarget> {
    let s0 = speed.s(0.0);
    (0..=timing.frames())
        .map(|n| {
            let t = n as f64 / timing.fps;
            let e = speed.eval(t);
            FrameTarget { t, s: e.s - s0, v: e.v, vdot: e.vdot }
        })
        .collect()
}

/// The linear ("equal arc-length", Figs. 4 and 7) sequence's targets: sₙ = L·n/N over the
/// signed length L = s(duration) − s(0), at the constant speed L/duration.
pub fn linear_targets(timing: Timing, length: f64) -> Vec<FrameTarget> {
    let n_frames = timing.frames();
    let v = if timing.duration > 0.0 { length / timing.duration } else { 0.0 };
    (0..=n_frames)
        .map(|n| {
            let t = n as f64 / timing.fps;
            let s = if n_frames == 0 { 0.0 } else { length * n as f64 / n_frames as f64 };
            FrameTarget { t, s, v, vdot: 0.0 }
        })
        .collect()
}

/// Exact samples at the targets' arc lengths (signed, the first 0), marching from `st0`.
/// Evaluates the frame (Hessians) once per accepted substep and keeps the one at each sample.
pub fn march_to(
    m: &mut Marcher,
    st0: MarchState,
    targets: &[FrameTarget],
    what: &str,
) -> Result<Vec<Sample>, Error> {
    let mut st = st0;
    let mut out = Vec::with_capacity(targets.len());
    let mut s_prev = 0.0;
    for (n, tg) in targets.iter().enumerate() {
        m.advance(&mut st, tg.s - s_prev, s_prev).map_err(|e| e.context(format!("frame {n}")))?;
        s_prev = tg.s;
        check_finite(n, st.p, what)?;
        out.push(Sample {
            t: tg.t,
            s: tg.s,
            v: tg.v,
            vdot: tg.vdot,
            p: st.p,
            k: st.t,
            residual: m.curve.residual(st.p),
            frame: st.frame,
        });
    }
    Ok(out)
}

/// The three terms of the paper's eq. (10) for one frame period `dt` from a point whose frame
/// is `f`, with `k` the travel tangent there (eq. 3, oriented) and v, v̇ at the frame's time:
/// `[vT·k, ½(vT)²·c, ½v̇T²·k]`; their sum is Δp = pₙ₊₁ − pₙ.
pub fn taylor_terms(f: &Frame, k: DVec3, v: f64, vdot: f64, dt: f64) -> [DVec3; 3] {
    let vt = v * dt;
    [vt * k, 0.5 * vt * vt * f.c, 0.5 * vdot * dt * dt * k]
}

/// The paper's eq. (10), optionally followed by projection onto the curve, from `st0` through
/// the velocity targets. One frame evaluation per sample: the frame at pₙ makes the step to
/// pₙ₊₁ and is kept in sample n.
pub fn taylor(
    curve: &Curve,
    st0: MarchState,
    targets: &[FrameTarget],
    fps: f64,
    project: bool,
) -> Result<Vec<Sample>, Error> {
    let dt = 1.0 / fps;
    let mut p = st0.p;
    let mut d = st0.t;
    let mut f = st0.frame;
    let mut out: Vec<Sample> = Vec::with_capacity(targets.len());
    for (n, tg) in targets.iter().enumerate() {
        if n > 0 {
            let prev = &targets[n - 1];
            if !(f.sigma > SINGULAR_SIGMA) {
                return Err(Error::new(format!(
                    "frame {n}: eq. (10) reached a singular point at {} (σ = {}); the paper's method \
                     cannot continue there (use method \"exact\")",
                    fmt_point(p),
                    fmt_num(f.sigma)
                )));
            }
            // Keep the direction of travel continuous (eq. 3 fixes k only up to the order g, q).
            let k = if f.k.dot(d) >= 0.0 { f.k } else { -f.k };
            // eq. (10): Δp = vT k + ½(vT)² c + ½ v̇ T² k, with v, v̇ at t_{n−1}.
            let vt = prev.v * dt;
            p += vt * k + 0.5 * vt * vt * f.c + 0.5 * prev.vdot * dt * dt * k;
            if project {
                p = curve.project(p).map_err(|e| e.context(format!("frame {n}")))?.p;
            }
            d = k;
            check_finite(n, p, "velocity")?;
            f = curve.frame(p);
        }
        out.push(Sample {
            t: tg.t,
            s: tg.s,
            v: tg.v,
            vdot: tg.vdot,
            p,
            k: d,
            residual: curve.residual(p),
            frame: f,
        });
    }
    Ok(out)
}

/// Everything one sampling run produces.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampling {
    pub method: Method,
    /// s(duration): the signed arc length travelled.
    pub length: f64,
    pub velocity: Vec<Sample>,
    pub linear: Vec<Sample>,
    /// The exact velocity sequence when `method` is not exact and it was asked for
    /// ([`sample`]'s `with_exact`): the reference of the error readout.
    pub exact: Option<Vec<Sample>>,
    pub singular_points: Vec<SingularPoint>,
    /// Accepted substeps of every march (each evaluated the frame once).
    pub substeps: usize,
}

/// Sample the velocity sequence with `spec.method` and the linear sequence (exact, equal
/// arc-length spacing from 0 to s(duration)); with `with_exact` and a method other than exact,
/// also the exact velocity sequence (the reference for [`compare`]). Each sequence is sampled
/// once.
pub fn sample(spec: &SampleSpec, with_exact: bool) -> Result<Sampling, Error> {
    let mut m = Marcher::new(spec.curve, spec.max_step);
    let st0 = m.start(spec.start, spec.reverse)?;
    let vel_targets = velocity_targets(spec.speed, spec.timing);
    let length = spec.speed.s(spec.timing.duration) - spec.speed.s(0.0);

    // Guard against absurd speeds: bound the total distance the two sequences travel.
    let limit = MAX_TRAVEL_STEPS * spec.max_step;
    let total: f64 = vel_targets.windows(2).map(|w| (w[1].s - w[0].s).abs()).sum();
    if !(total <= limit) || !(length.abs() <= limit) {
        return Err(Error::at(
            "speed",
            format!(
                "the samples would travel an arc length of {}, more than the limit of {} \
                 ({} times the longest substep); lower the speed or the duration",
                fmt_num(total.max(length.abs())),
                fmt_num(limit),
                MAX_TRAVEL_STEPS
            ),
        ));
    }
    let velocity = match spec.method {
        Method::Exact => march_to(&mut m, st0, &vel_targets, "velocity")?,
        Method::Taylor | Method::TaylorProjected => {
            taylor(spec.curve, st0, &vel_targets, spec.timing.fps, spec.method == Method::TaylorProjected)?
        }
    };
    let linear = march_to(&mut m, st0, &linear_targets(spec.timing, length), "linear")?;
    let mut singular_points = std::mem::take(&mut m.singular);
    singular_points.sort_by(|a, b| a.s.abs().total_cmp(&b.s.abs()));
    singular_points.dedup_by(|a, b| (a.p - b.p).length() < 1e-6);
    let exact = if with_exact && spec.method != Method::Exact {
        // The reference's own crossings are not the method's: keep them out of the list.
        let mut mx = Marcher::new(spec.curve, spec.max_step);
        let seq = march_to(&mut mx, st0, &vel_targets, "velocity")?;
        m.substeps += mx.substeps;
        Some(seq)
    } else {
        None
    };
    Ok(Sampling {
        method: spec.method,
        length,
        velocity,
        linear,
        exact,
        singular_points,
        substeps: m.substeps,
    })
}

/// How far a method's velocity samples are from the exact ones (the page's error readout).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MethodErrors {
    /// Largest residual max(|g|/|∇g|, |q|/|∇q|) of the method's samples: distance off the curve.
    pub max_residual: f64,
    /// Largest |p_method − p_exact| over the frames.
    pub max_position_error: f64,
    /// Largest timing error: the arc length along the curve between the method's sample
    /// (projected onto the curve) and the exact one, i.e. |s_reached − s(tₙ)|.
    pub max_timing_error: f64,
}

/// Compare `method` samples with `exact` samples of the same scene, frame by frame (using the
/// frames kept in the exact samples; no Hessian is evaluated).
pub fn compare(curve: &Curve, method: &[Sample], exact: &[Sample], max_step: f64) -> MethodErrors {
    let m = Marcher::new(curve, max_step);
    let mut e = MethodErrors::default();
    for (a, b) in method.iter().zip(exact) {
        e.max_residual = e.max_residual.max(a.residual);
        e.max_position_error = e.max_position_error.max((a.p - b.p).length());
        let on = curve.project(a.p).map(|pr| pr.p).unwrap_or(a.p);
        let ds = m.arc_between(b.p, b.k, b.frame.c, on).abs();
        e.max_timing_error = e.max_timing_error.max(ds);
    }
    e
}

/// The readout of `sampling`'s method against the exact one: for `exact` itself only the max
/// residual; otherwise [`compare`] with the exact sequence sampled alongside (`with_exact`).
pub fn method_errors(curve: &Curve, sampling: &Sampling, max_step: f64) -> MethodErrors {
    match &sampling.exact {
        Some(exact) if sampling.method != Method::Exact => {
            compare(curve, &sampling.velocity, exact, max_step)
        }
        _ => {
            let max_residual = sampling.velocity.iter().map(|s| s.residual).fold(0.0, f64::max);
            MethodErrors { max_residual, ..MethodErrors::default() }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speed::{Interp, Knot};
    use crate::surface::Surface;

    fn curve(g: &str, q: &str) -> Curve {
        Curve::new(Surface::parse(g, &[]).unwrap(), Surface::parse(q, &[]).unwrap())
    }

    fn ramp(v0: f64, v1: f64, d: f64) -> SpeedProfile {
        SpeedProfile::new(Interp::Linear, vec![Knot::new(0.0, v0), Knot::new(d, v1)]).unwrap()
    }

    fn run(c: &Curve, start: DVec3, sp: &SpeedProfile, fps: f64, d: f64, m: Method) -> Sampling {
        let spec = SampleSpec {
            curve: c,
            start,
            reverse: false,
            speed: sp,
            timing: Timing { fps, duration: d },
            method: m,
            max_step: 0.5,
        };
        sample(&spec, false).unwrap()
    }

    /// Sphere ∩ plane: the circle of radius 0.8; k at (0.8, 0, 0.6) is (0, −1, 0), so the point
    /// at arc length s is at angle −s/0.8.
    #[test]
    fn exact_on_circle_matches_closed_form() {
        let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
        for fps in [24.0, 60.0] {
            let sp = ramp(1.0, 3.0, 10.0);
            let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, fps, 10.0, Method::Exact);
            assert_eq!(out.velocity.len(), (10.0 * fps) as usize + 1);
            let mut worst: f64 = 0.0;
            for smp in &out.velocity {
                let th = -smp.s / 0.8;
                let truth = DVec3::new(0.8 * th.cos(), 0.8 * th.sin(), 0.6);
                worst = worst.max((smp.p - truth).length());
                assert!(smp.residual <= 1e-12, "residual {}", smp.residual);
            }
            assert!(worst < 1e-10, "fps {fps}: max position error wanted < 1e-10, got {worst:e}");
            assert!((out.length - 20.0).abs() < 1e-12);
        }
    }

    #[test]
    fn linear_samples_are_equally_spaced_on_the_circle() {
        let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
        let sp = ramp(0.5, 1.5, 2.0);
        let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, 24.0, 2.0, Method::Taylor);
        assert_eq!(out.linear.len(), 49);
        let chord = |a: DVec3, b: DVec3| (a - b).length();
        let d0 = chord(out.linear[0].p, out.linear[1].p);
        for w in out.linear.windows(2) {
            assert!((chord(w[0].p, w[1].p) - d0).abs() < 1e-12);
        }
        // Equal arc lengths 2/48 each: chord = 2 r sin(Δs / 2r).
        let ds: f64 = 2.0 / 48.0;
        assert!((d0 - 2.0 * 0.8 * (ds / 1.6).sin()).abs() < 1e-13);
    }

    /// Cylinder ∩ helicoid: the helix (cos u, sin u, c u), arc length s = u·sqrt(1 + c²).
    #[test]
    fn exact_on_helix_matches_closed_form() {
        let c = curve("x^2 + y^2 - 1", "x*sin(z/0.3) - y*cos(z/0.3)");
        let sp = ramp(0.5, 2.0, 6.0);
        let out = run(&c, DVec3::new(1.0, 0.0, 0.0), &sp, 24.0, 6.0, Method::Exact);
        let f = c.frame(DVec3::new(1.0, 0.0, 0.0));
        let sign = f.k.z.signum(); // travel direction along u
        let mut worst: f64 = 0.0;
        for smp in &out.velocity {
            let u = sign * smp.s / (1.0f64 + 0.09).sqrt();
            let truth = DVec3::new(u.cos(), u.sin(), 0.3 * u);
            worst = worst.max((smp.p - truth).length());
        }
        assert!(worst < 1e-10, "max position error wanted < 1e-10, got {worst:e}");
    }

    /// One eq. (10) step by hand on the circle from (0.8, 0, 0.6): k = (0, −1, 0),
    /// c = (−1.25, 0, 0), v(0) = 0.5, v̇ = 0.5, T = 1/24.
    #[test]
    fn taylor_step_matches_hand_computation() {
        let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
        let sp = ramp(0.5, 1.5, 2.0);
        let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, 24.0, 2.0, Method::Taylor);
        let t = 1.0 / 24.0;
        let (v, a) = (0.5, 0.5);
        let k = DVec3::new(0.0, -1.0, 0.0);
        let cv = DVec3::new(-1.25, 0.0, 0.0);
        let want = DVec3::new(0.8, 0.0, 0.6) + v * t * k + 0.5 * (v * t) * (v * t) * cv + 0.5 * a * t * t * k;
        assert!((out.velocity[1].p - want).length() < 1e-15, "wanted {want}, got {}", out.velocity[1].p);
        // It drifts: after 2 s the point is off the circle by more than 1e-6.
        assert!(out.velocity.last().unwrap().residual > 1e-6);
    }

    /// Two cylinders x²+y²=1, x²+z²=1 meet in two ellipses (y = z and y = −z) crossing at
    /// (±1, 0, 0), where σ = 0. The march stays on the incoming branch and reports both.
    #[test]
    fn crossing_continues_on_the_incoming_branch() {
        let c = curve("x^2 + y^2 - 1", "x^2 + z^2 - 1");
        let sp = ramp(1.0, 1.0, 9.0);
        let r2 = std::f64::consts::FRAC_1_SQRT_2;
        let out = run(&c, DVec3::new(0.0, r2, r2), &sp, 24.0, 9.0, Method::Exact);
        for smp in out.velocity.iter().chain(&out.linear) {
            assert!((smp.p.y - smp.p.z).abs() < 1e-9, "left the branch y = z at {}", smp.p);
            assert!(smp.residual < 1e-12);
        }
        assert!(out.singular_points.len() >= 2, "{:?}", out.singular_points);
        for sp in &out.singular_points {
            assert!((sp.p.x.abs() - 1.0).abs() < 1e-6 && sp.p.y.abs() < 1e-6, "{:?}", sp);
        }
    }

    /// Viviani's curve crosses itself at (2, 0, 0), where the sphere and the cylinder touch.
    #[test]
    fn viviani_passes_its_crossing() {
        let c = curve("x^2 + y^2 + z^2 - 4", "(x - 1)^2 + y^2 - 1");
        let sp = ramp(1.0, 1.0, 8.0);
        let out = run(&c, DVec3::new(1.0, 1.0, 2f64.sqrt()), &sp, 24.0, 8.0, Method::Exact);
        let ds = 1.0 / 24.0;
        for w in out.velocity.windows(2) {
            let chord = (w[1].p - w[0].p).length();
            assert!(chord <= ds && chord > 0.99 * ds, "chord {chord} for arc {ds} at {}", w[0].p);
            assert!(w[1].residual < 1e-12);
        }
        assert!(
            out.singular_points.iter().any(|s| (s.p - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-5),
            "{:?}",
            out.singular_points
        );
    }

    #[test]
    fn negative_speed_moves_backwards_and_reverse_flips() {
        let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
        let sp = SpeedProfile::new(Interp::Linear, vec![Knot::new(0.0, 1.0), Knot::new(2.0, -1.0)]).unwrap();
        let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, 24.0, 2.0, Method::Exact);
        // s(2) = 0: back at the start.
        assert!((out.velocity.last().unwrap().p - DVec3::new(0.8, 0.0, 0.6)).length() < 1e-12);
        let sp = ramp(1.0, 1.0, 1.0);
        let mut spec = SampleSpec {
            curve: &c,
            start: DVec3::new(0.8, 0.0, 0.6),
            reverse: true,
            speed: &sp,
            timing: Timing { fps: 24.0, duration: 1.0 },
            method: Method::Exact,
            max_step: 0.5,
        };
        let rev = sample(&spec, false).unwrap();
        spec.reverse = false;
        let fwd = sample(&spec, false).unwrap();
        let (a, b) = (rev.velocity.last().unwrap().p, fwd.velocity.last().unwrap().p);
        assert!((a.y + b.y).abs() < 1e-12 && (a.x - b.x).abs() < 1e-12);
    }

    /// The error of sampling `g = q = 0` from `start` for 1 s.
    fn sample_err(g: &str, q: &str, start: DVec3) -> String {
        let c = curve(g, q);
        let sp = ramp(1.0, 1.0, 1.0);
        let spec = SampleSpec {
            curve: &c,
            start,
            reverse: false,
            speed: &sp,
            timing: Timing { fps: 24.0, duration: 1.0 },
            method: Method::Exact,
            max_step: 0.5,
        };
        sample(&spec, false).unwrap_err().to_string()
    }

    #[test]
    fn tangent_surfaces_give_a_clear_error() {
        // Sphere touching the plane z = 1 at a single point.
        let e = sample_err("x^2 + y^2 + z^2 - 1", "z - 1", DVec3::new(0.0, 0.0, 1.0));
        assert!(e.contains("singular point of g=q=0"), "{e}");
        let e = sample_err("x^2 + y^2 + z^2 - 1", "z - 0.6", DVec3::new(0.0, 0.0, 0.6));
        assert!(e.starts_with("start point (0, 0, 0.6) is not near the curve g=q=0: residual"), "{e}");
    }

    mod props {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(48))]

            /// Random sphere ∩ tilted plane (a circle of radius ρ in closed form) and random
            /// ramps: every exact sample is on the curve (residual ≤ 1e-12) and within 1e-10 of
            /// the point at arc length s(tₙ).
            #[test]
            fn exact_samples_on_random_circles(
                r in 0.5f64..2.0, frac in -0.8f64..0.8, th in 0.0f64..3.1, ph in 0.0f64..6.2,
                v0 in 0.2f64..3.0, v1 in 0.2f64..3.0, fps in prop::sample::select(vec![24.0, 30.0, 60.0]),
            ) {
                let n = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                let d = frac * r;
                let rho = (r * r - d * d).sqrt();
                let u = n.any_orthonormal_vector();
                let w = n.cross(u);
                let g = format!("x^2 + y^2 + z^2 - {r}^2");
                let q = format!("{} * x + {} * y + {} * z - {d}", n.x, n.y, n.z);
                let c = curve(&g, &q);
                let start = d * n + rho * u;
                let sp = ramp(v0, v1, 3.0);
                let out = run(&c, start, &sp, fps, 3.0, Method::Exact);
                // Direction of travel at the start: k = ±w.
                let sign = c.frame(start).k.dot(w).signum();
                for smp in &out.velocity {
                    let a = sign * smp.s / rho;
                    let truth = d * n + rho * (a.cos() * u + a.sin() * w);
                    let err = (smp.p - truth).length();
                    prop_assert!(err < 1e-10, "position error {err:e} at s = {}", smp.s);
                    prop_assert!(smp.residual <= 1e-12, "residual {:e}", smp.residual);
                }
            }

            /// Random ellipsoids ∩ planes (no closed form): residual ≤ 1e-12, and consecutive
            /// samples are a chord shorter than, but close to, the arc between them.
            #[test]
            fn exact_samples_on_random_ellipses(
                a in 0.6f64..2.0, b in 0.6f64..2.0, cz in 0.6f64..2.0, h in -0.5f64..0.5, v in 0.3f64..2.0,
            ) {
                let c = curve(&format!("(x/{a})^2 + (y/{b})^2 + (z/{cz})^2 - 1"), &format!("z - {h}*{cz}"));
                let start = DVec3::new(a * (1.0 - h * h).sqrt(), 0.0, h * cz);
                let sp = ramp(v, v, 2.0);
                let out = run(&c, start, &sp, 24.0, 2.0, Method::Exact);
                let ds = v / 24.0;
                // Largest curvature |c| (eq. 5) along the samples, with a margin for between them.
                let kmax = 1.2 * out.velocity.iter().map(|s| c.frame(s.p).c.length()).fold(0.0, f64::max);
                for w in out.velocity.windows(2) {
                    prop_assert!(w[1].residual <= 1e-12);
                    let chord = (w[1].p - w[0].p).length();
                    prop_assert!(chord <= ds * (1.0 + 1e-12), "chord {chord} > arc {ds}");
                    prop_assert!(chord >= ds * (1.0 - kmax * kmax * ds * ds / 24.0) - 1e-12, "chord {chord} too short");
                }
            }
        }
    }
}
