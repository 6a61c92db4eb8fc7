//! The fastest timing within limits (time-optimal path parameterisation, TOPP): the
//! rest-to-rest motion over arc length L from the scene's start that honours every limit of
//! the scene's `limits` ([`crate::motion_limits::Limits`]), written back into the scene as its speed
//! profile and duration ([`fit`], `velocurve fit`).
//!
//! # Algorithm
//! 1. The path: the exact march ([`path::grid`]) gives k, c (eq. 5) and, with `jerk`, dc/ds
//!    ([`crate::kinematics::dc_ds`]) at 2N + 1 evenly spaced arc lengths (N = `intervals`);
//!    with joint limits, the arm's joint angles there and their derivatives along s. L defaults
//!    to one loop of the start's component when it is closed ([`path::loop_length`]).
//! 2. Second-order limits (speed, tangential, normal, |p̈|, per-axis, joint): TOPP-RA on the N
//!    even points ([`second`]): closed-form admissible intervals per grid interval, a backward
//!    pass for the controllable sets and a greedy forward pass. ṡ is linear in t on each
//!    interval, so the result is exactly a `linear` speed profile with N + 1 knots.
//! 3. With `jerk` (third order): a time-domain greedy ([`jerk`]) on constant-jerk steps: each
//!    step takes the largest s⃛ after which braking to rest is still possible within every limit
//!    (checked by simulating the braking), found by bisection. On a straight line this is the
//!    7-segment S-curve. v(t) is then C¹ piecewise quadratic, stored exactly as a
//!    `kochanek-bartels` profile whose tension and bias at each knot make its tangent v̇(tᵢ)
//!    (`knots.rs`).
//! 4. Check and repeat: the motion is evaluated between the grid points too (the odd points of
//!    step 1; for jerk, at quarter steps); each limit exceeded there by a factor r > 1 is
//!    lowered by r³ and the fit is redone (at most [`MAX_REFITS`] times), so the stored motion
//!    honours the limits everywhere, not just on the grid.
//!
//! # Why not the `copp` crate
//! Measured on 2026-12-15 on this 2-core machine (copp 0.2.3 builds with our Rust 1.95): its
//! TOPP2-RA takes 0.33 ms natively and 3.5 ms in wasm (Node 20) for a 1000-interval ellipse with
//! axis limits, TOPP3-SOCP (clarabel) 270 ms natively and 414 ms in wasm for one iteration; but
//! it pulls in 70 crates (nalgebra, clarabel, rayon, chrono, …), a wasm module with only a fit
//! in it is 458 KiB (175 KiB gzip, more than the page's whole module, 138 KiB), and its
//! constraints are per axis (`with_axial_velocity`, `_acceleration`, `_jerk`, `_torque`): the
//! path limits here (|p̈|, |jerk|, normal acceleration, speed along the curve) would need
//! virtual axes and conservative polytopes. So the fit is ours: TOPP-RA needs only closed-form
//! intervals for these constraint types, and the jerk method a bisection on one number per step.

pub mod jerk;
mod knots;
pub mod path;
pub mod second;
#[cfg(test)]
mod tests;

use crate::curve::fmt_num;
use crate::motion_limits::{measure, LimitKind, Limits};
use crate::scene::{Scene, MAX_FRAMES};
use crate::speed::{Interp, Knot, SpeedProfile, MAX_KNOTS};
use crate::Error;
use path::PathGrid;

/// Grid intervals of the second-order fit (N + 1 = 1000 knots, [`MAX_KNOTS`]).
pub const DEFAULT_INTERVALS: usize = MAX_KNOTS - 1;
/// Most refits after the check between grid points (step 4 of the module docs).
pub const MAX_REFITS: usize = 6;

/// Options of [`fit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Grid intervals N (2 to [`DEFAULT_INTERVALS`]).
    pub intervals: usize,
    /// Target number of time steps of the jerk fit (10 to [`jerk::STEPS`]).
    pub steps: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { intervals: DEFAULT_INTERVALS, steps: jerk::STEPS }
    }
}

/// The phase plane of a fit, at the grid points: s, the maximum velocity curve ṡ_max(s) (the
/// fastest ṡ each point's limits admit), the controllable ṡ (the fastest from which rest at the
/// end can still be reached, second order) and the fitted ṡ(s).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhasePlane {
    pub s: Vec<f64>,
    pub sdot_max: Vec<f64>,
    pub sdot_controllable: Vec<f64>,
    pub sdot: Vec<f64>,
}

/// A fitted scene.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The scene with the fitted `speed` and `duration` (and, with joint limits and no arm, the
    /// arm used for them).
    pub scene: Scene,
    pub duration: f64,
    pub length: f64,
    /// Whether the third-order (jerk) method was used.
    pub jerk: bool,
    pub phase: PhasePlane,
    /// Limits lowered by the check between grid points: (kind, factor < 1).
    pub margins: Vec<(LimitKind, f64)>,
}

/// One motion candidate: knots and the states to check.
pub(crate) struct Motion {
    pub speed: SpeedProfile,
    pub duration: f64,
    /// ṡ at the grid points (the phase plane's fitted curve).
    pub sdot: Vec<f64>,
    /// The worst value/limit per kind between the grid points.
    pub worst: Vec<(LimitKind, f64)>,
}

fn check_limits(lim: &Limits) -> Result<(), Error> {
    if lim.is_empty() {
        return Err(Error::at("limits", "no limits given: add at least one (e.g. \"limits\": {\"speed\": 1, \"tangential_acceleration\": 2})"));
    }
    let accel = [
        LimitKind::TangentialAcceleration,
        LimitKind::Acceleration,
        LimitKind::AxisAcceleration,
        LimitKind::JointAcceleration,
    ];
    if !accel.iter().any(|&k| lim.has(k)) {
        return Err(Error::at(
            "limits",
            "nothing limits the acceleration, so the fastest motion would jump to speed: add \
             tangential_acceleration, acceleration or axis_acceleration",
        ));
    }
    Ok(())
}

/// The worst value/limit per kind over `states`, each a kinematic state measured by
/// [`measure`].
pub(crate) fn worst_ratios(
    lim: &Limits,
    states: impl Iterator<Item = crate::Kinematics>,
) -> Vec<(LimitKind, f64)> {
    let mut worst: Vec<(LimitKind, f64)> =
        LimitKind::ALL.iter().filter(|k| lim.has(**k)).map(|&k| (k, 0.0)).collect();
    for st in states {
        for w in &mut worst {
            if let Some((r, _)) = measure(lim, w.0, &st) {
                w.1 = w.1.max(r);
            }
        }
    }
    worst
}

/// Fit the fastest rest-to-rest motion over `length` (default: one loop of a closed start
/// component) within the scene's limits; see the module docs. Errors name the field: `limits`
/// (none given, or nothing bounds the motion), `limits.…` (from the scene), `length`.
pub fn fit(scene: &Scene, length: Option<f64>, opts: &FitOptions) -> Result<Fit, Error> {
    let lim = scene.limits.unwrap_or_default();
    check_limits(&lim)?;
    let length = match length {
        Some(l) if !(l > 0.0 && l.is_finite()) => {
            return Err(Error::at("length", format!("must be a positive number, got {}", fmt_num(l))))
        }
        Some(l) => l,
        None => path::loop_length(scene)?,
    };
    let n = opts.intervals.clamp(2, DEFAULT_INTERVALS);
    let jerk = lim.jerk.is_some();
    let joints = lim.joint_speed.is_some() || lim.joint_acceleration.is_some();
    let grid = path::grid(scene, length, 2 * n, jerk, joints)?;
    let mut eff = lim;
    let mut margins: Vec<(LimitKind, f64)> = Vec::new();
    let mut last = None;
    for _ in 0..=MAX_REFITS {
        let (motion, phase) = if jerk {
            jerk::fit(&grid, &eff, &lim, opts.steps.clamp(10, jerk::STEPS))?
        } else {
            fit_second(&grid, &eff, &lim)?
        };
        let over: Vec<(LimitKind, f64)> =
            motion.worst.iter().copied().filter(|w| w.1 > 1.0 + 1e-12).collect();
        last = Some((motion, phase));
        if over.is_empty() {
            break;
        }
        for (kind, r) in over {
            // Three times the excess: where it lands moves from one fit to the next.
            let f = 1.0 / (r * r * r * (1.0 + 1e-9));
            eff = eff.scaled(kind, f);
            match margins.iter_mut().find(|m| m.0 == kind) {
                Some(m) => m.1 *= f,
                None => margins.push((kind, f)),
            }
        }
    }
    let (motion, mut phase) = last.expect("at least one fit");
    phase.sdot = motion.sdot;
    finish(scene, &grid, motion.speed, motion.duration, jerk, phase, margins)
}

/// The second-order fit on the even grid points, checked at the odd ones against `lim`.
fn fit_second(grid: &PathGrid, eff: &Limits, lim: &Limits) -> Result<(Motion, PhasePlane), Error> {
    let nodes: Vec<path::PathPoint> = grid.points.iter().step_by(2).copied().collect();
    let prof = second::solve(&nodes, eff)?;
    let n = nodes.len() - 1;
    let knots: Vec<Knot> = (0..=n).map(|i| Knot::new(prof.t[i], prof.u[i].sqrt())).collect();
    let speed = SpeedProfile::new(Interp::Linear, knots)?;
    // The states at every grid point: nodes with the x of the interval after them, midpoints
    // with u halfway (u is linear in s on an interval).
    let states = (0..2 * n).map(|j| {
        let i = j / 2;
        let u = if j % 2 == 0 { prof.u[i] } else { 0.5 * (prof.u[i] + prof.u[i + 1]) };
        state(&grid.points[j], u, prof.x[i], 0.0)
    });
    let worst = worst_ratios(lim, states);
    let phase = PhasePlane {
        s: nodes.iter().map(|p| p.s).collect(),
        sdot_max: prof.mvc.iter().map(|u| u.sqrt()).collect(),
        sdot_controllable: prof.controllable.iter().map(|u| u.sqrt()).collect(),
        sdot: Vec::new(),
    };
    let sdot = prof.u.iter().map(|u| u.sqrt()).collect();
    Ok((Motion { speed, duration: prof.t[n], sdot, worst }, phase))
}

/// The kinematic state at a path point moving with ṡ² = u, s̈ = x, s⃛ = j.
pub(crate) fn state(pt: &path::PathPoint, u: f64, x: f64, j: f64) -> crate::Kinematics {
    let v = u.max(0.0).sqrt();
    let mut rate = [0.0; 9];
    let mut acc = [0.0; 9];
    for c in 0..9 {
        rate[c] = pt.dtheta[c] * v;
        acc[c] = pt.ddtheta[c] * u + pt.dtheta[c] * x;
    }
    crate::Kinematics {
        velocity: v * pt.k,
        acceleration: x * pt.k + u * pt.c,
        jerk: j * pt.k + 3.0 * v * x * pt.c + u * v * pt.dc,
        a_t: x,
        a_n: u * pt.c.length(),
        vddot: j,
        dc_ds: pt.dc,
        joint_angle: [0.0; 9],
        joint_rate: rate,
        joint_acc: acc,
    }
}

/// The fitted scene.
fn finish(
    scene: &Scene,
    grid: &PathGrid,
    speed: SpeedProfile,
    duration: f64,
    jerk: bool,
    phase: PhasePlane,
    margins: Vec<(LimitKind, f64)>,
) -> Result<Fit, Error> {
    let frames = (duration * scene.fps).round();
    if !(frames <= MAX_FRAMES as f64) {
        return Err(Error::at(
            "limits",
            format!(
                "the fastest motion within these limits takes {} s, {frames} frames at {} fps; the limit is {MAX_FRAMES} frames",
                fmt_num(duration),
                fmt_num(scene.fps)
            ),
        ));
    }
    let mut out = scene.clone();
    out.speed = speed;
    out.duration = duration;
    if out.arm.is_none() {
        out.arm = grid.arm.clone();
    }
    Ok(Fit { scene: out, duration, length: grid.length, jerk, phase, margins })
}

impl Scene {
    /// [`fit`] with the default options.
    pub fn fit(&self, length: Option<f64>) -> Result<Fit, Error> {
        fit(self, length, &FitOptions::default())
    }
}
