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
//!
//! The exact march, its substep control and the treatment of singular points are in
//! [`march`] (`sampler/march.rs`).

mod march;
mod quad;
pub mod singular;
#[cfg(test)]
mod tests;

pub use march::{MarchState, Marcher, MAX_SUBSTEPS, SIGMA_CROSSING, SIGMA_NEAR};

use crate::curve::{fmt_num, fmt_point, Curve, Frame, SINGULAR_SIGMA};
use crate::speed::SpeedProfile;
use crate::surface::EvalCounts;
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

/// A singular point passed by a sequence, where σ = |∇g×∇q|/(|∇g||∇q|) vanishes, or a
/// near-singular passage, where σ has a minimum below [`SIGMA_NEAR`] (see `march.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularPoint {
    /// The point of least σ found (bisection for a crossing, golden-section search for a passage).
    pub p: DVec3,
    /// Arc length from the start where a sequence first meets it.
    pub s: f64,
    /// σ at `p`: ≤ [`SIGMA_CROSSING`] for a crossing, σ_min of the passage otherwise.
    pub sigma: f64,
    /// True when the crossing rule was applied (the march continued straight onto the branch
    /// continuing the incoming tangent); false when the march followed the curve round.
    pub crossing: bool,
    /// How many times one sequence passes it (the most over the marched sequences: the
    /// velocity sequence for `exact`, the linear one for the eq. (10) methods).
    pub crossings: usize,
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

/// The sequences may travel at most this many times the longest substep in all.
pub const MAX_TRAVEL_STEPS: f64 = 1e5;

/// Singular points closer than this times `max_step` are one point ([`singular::merge`]).
pub const MERGE_TOL: f64 = 1e-5;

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
/// the velocity targets. One frame evaluation per sample after the first (counted in `counts`):
/// the frame at pₙ makes the step to pₙ₊₁ and is kept in sample n.
pub fn taylor(
    curve: &Curve,
    st0: MarchState,
    targets: &[FrameTarget],
    fps: f64,
    project: bool,
    counts: &mut EvalCounts,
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
            f = curve.frame_counted(p, counts);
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
    sample_counted(spec, with_exact, &mut EvalCounts::default())
}

/// [`sample`], adding to `counts` the Hessian evaluations of every frame it evaluates: one at the
/// start (shared by every sequence), one per accepted substep of every march, one per eq. (10)
/// step.
pub fn sample_counted(
    spec: &SampleSpec,
    with_exact: bool,
    counts: &mut EvalCounts,
) -> Result<Sampling, Error> {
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
            let project = spec.method == Method::TaylorProjected;
            taylor(spec.curve, st0, &vel_targets, spec.timing.fps, project, counts)?
        }
    };
    let met_velocity = std::mem::take(&mut m.singular);
    let linear = march_to(&mut m, st0, &linear_targets(spec.timing, length), "linear")?;
    let met_linear = std::mem::take(&mut m.singular);
    // One entry per point: points within 1e-5 max_step (1e-6 of a scene's box diagonal) merge.
    let singular_points = singular::merge(&[&met_velocity, &met_linear], MERGE_TOL * spec.max_step);
    let exact = if with_exact && spec.method != Method::Exact {
        // The reference's own crossings are not the method's: keep them out of the list.
        let mut mx = Marcher::new(spec.curve, spec.max_step);
        let seq = march_to(&mut mx, st0, &vel_targets, "velocity")?;
        m.substeps += mx.substeps;
        counts.add(mx.counts);
        Some(seq)
    } else {
        None
    };
    counts.add(m.counts);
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

/// A method's error against exact at one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameError {
    /// |p_method − p_exact|.
    pub position: f64,
    /// The arc length along the curve from the exact sample to the method's sample projected
    /// onto the curve: |s_reached − s(tₙ)|.
    pub timing: f64,
}

/// The errors of `method` samples against the `exact` samples of the same scene, frame by frame
/// (using the frames kept in the exact samples; no Hessian is evaluated).
pub fn frame_errors(curve: &Curve, method: &[Sample], exact: &[Sample], max_step: f64) -> Vec<FrameError> {
    let m = Marcher::new(curve, max_step);
    method
        .iter()
        .zip(exact)
        .map(|(a, b)| {
            let on = curve.project(a.p).map(|pr| pr.p).unwrap_or(a.p);
            FrameError {
                position: (a.p - b.p).length(),
                timing: m.arc_between(b.p, b.k, b.frame.c, on).abs(),
            }
        })
        .collect()
}

/// The readout of [`frame_errors`]: the largest residual, position and timing errors.
pub fn summarize(method: &[Sample], errors: &[FrameError]) -> MethodErrors {
    let mut e = MethodErrors::default();
    for (a, f) in method.iter().zip(errors) {
        e.max_residual = e.max_residual.max(a.residual);
        e.max_position_error = e.max_position_error.max(f.position);
        e.max_timing_error = e.max_timing_error.max(f.timing);
    }
    e
}

/// Compare `method` samples with `exact` samples of the same scene: [`summarize`] of
/// [`frame_errors`].
pub fn compare(curve: &Curve, method: &[Sample], exact: &[Sample], max_step: f64) -> MethodErrors {
    summarize(method, &frame_errors(curve, method, exact, max_step))
}
