//! Kinematics per sample (eqs. 7–8 of the paper and one order more): velocity, acceleration,
//! jerk, their tangential and normal parts, per-axis components, and the arm's joint rates.
//!
//! Along the curve, with s the arc length, k = dp/ds the unit travel tangent (eq. 3) and
//! c = d²p/ds² the curvature vector (eq. 5), a motion s(t) with ṡ = v, s̈ = v̇ and s⃛ = v̈ has
//! - velocity ṗ = v k (eq. 7);
//! - acceleration p̈ = v̇ k + v² c (eq. 8), tangential part a_t = v̇, normal part a_n = v² |c|
//!   (k ⟂ c, so |p̈|² = a_t² + a_n²);
//! - jerk d³p/dt³ = v̈ k + 3 v v̇ c + v³ dc/ds.
//!
//! # How each quantity is computed
//! - v, v̇ come from the sample (the speed profile in closed form, [`crate::speed`]). v̈ is not
//!   in the profile: [`vddot`] takes it from the profile's own polynomial piece — v̇ is a
//!   quadratic on each cubic piece, so the derivative of the interpolating quadratic through
//!   three points of that piece is exact to rounding. A linear profile has v̈ = 0 between knots
//!   (its Dirac impulses at the knots are not represented); like v̇, v̈ is the right-hand value.
//! - dc/ds needs third derivatives of g and q, which the surfaces' jets (second order) do not
//!   give. [`dc_ds`] differentiates eq. (5) numerically along the curve: the curve points on the
//!   planes n·(x − p) = ±h (n the travel tangent; [`Curve::solve_on_plane`]) are found by
//!   Newton, c is evaluated there (eq. 5), and dc/ds ≈ (c₊ − c₋)/(2h). As ds/dσ = 1/(k·n) is
//!   1 + O(σ²) at σ = 0, the plane distance σ can stand for s in a central difference. The
//!   step h = 1e-4·min(1/κ, ℓ) (ℓ the scene's longest march substep) puts the truncation error
//!   at ~(κh)²/6 ≈ 2e-9 relative and the rounding error (~1e-15·κ/h) below it: the helix and
//!   circle tests below measure 1e-9 or better. Two frame evaluations (Hessians) per sample, so
//!   kinematics are computed on request, not in every solve ([`crate::Solution::kinematics`]).
//! - Joint rates: the arm's Euler angles per BVH channel (degrees, `ArmPose::euler_deg`) are
//!   differentiated over the frames (period T = 1/fps) after unwrapping ±360° jumps: rate by
//!   central differences (θₙ₊₁ − θₙ₋₁)/2T, one-sided (θ₁ − θ₀)/T at the ends; acceleration by
//!   (θₙ₊₁ − 2θₙ + θₙ₋₁)/T², the neighbour's value at the two ends. Every such difference is a
//!   weighted average of the true rate (acceleration) with non-negative weights, so a motion
//!   that honours a joint limit never shows a violation from the differencing itself.

use crate::curve::Curve;
use crate::ik::ArmPose;
use crate::sampler::Sample;
use crate::speed::{Interp, SpeedProfile};
use glam::DVec3;

/// Relative step of [`dc_ds`]'s central difference, in units of min(1/κ, ℓ).
pub const DC_DS_STEP: f64 = 1e-4;

/// The kinematics of one sample; see the module docs. Joint quantities are per BVH channel:
/// 3 joints (shoulder, elbow, wrist) × [`crate::ik::EULER_CHANNELS`], in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// ṗ = v k (eq. 7): the per-axis velocity.
    pub velocity: DVec3,
    /// p̈ = v̇ k + v² c (eq. 8): the per-axis acceleration.
    pub acceleration: DVec3,
    /// d³p/dt³ = v̈ k + 3 v v̇ c + v³ dc/ds.
    pub jerk: DVec3,
    /// Tangential acceleration a_t = v̇ (signed, along the travel tangent).
    pub a_t: f64,
    /// Normal acceleration a_n = v² |c| (≥ 0).
    pub a_n: f64,
    /// v̈ = s⃛ (right-hand value).
    pub vddot: f64,
    /// dc/ds along the travel direction.
    pub dc_ds: DVec3,
    /// Joint angles (degrees), unwrapped along the sequence so that rates are continuous.
    pub joint_angle: [f64; 9],
    /// Joint angular velocity (deg/s).
    pub joint_rate: [f64; 9],
    /// Joint angular acceleration (deg/s²).
    pub joint_acc: [f64; 9],
}

/// v̈(t) of `speed` (right-hand value); see the module docs. 0 outside the knot range, for
/// linear profiles and for a single knot.
pub fn vddot(speed: &SpeedProfile, t: f64) -> f64 {
    let knots = speed.knots();
    let (t0, t1) = speed.t_range();
    if speed.interp() == Interp::Linear || knots.len() < 2 || !(t >= t0 && t < t1) {
        return 0.0;
    }
    // The piece [ta, tb) that holds t (right-hand).
    let i = knots.partition_point(|k| k.t <= t).saturating_sub(1);
    let (ta, tb) = (knots[i].t, knots[i + 1].t);
    let h = (tb - ta) / 4.0;
    // v̇ at three interior points of the piece: a quadratic there, so Lagrange is exact.
    let xs = [ta + h, ta + 2.0 * h, ta + 3.0 * h];
    let ys = xs.map(|x| speed.vdot(x));
    let mut d = 0.0;
    for j in 0..3 {
        let (a, b) = ((j + 1) % 3, (j + 2) % 3);
        let den = (xs[j] - xs[a]) * (xs[j] - xs[b]);
        d += ys[j] * ((t - xs[a]) + (t - xs[b])) / den;
    }
    d
}

/// dc/ds at the curve point `p` along the unit travel tangent `n`, by a central difference of
/// eq. (5) on the planes n·(x − p) = ±h with h = [`DC_DS_STEP`]·min(1/κ, `scale`) (see the
/// module docs). Zero when the planes cannot be solved (at a singular point).
pub fn dc_ds(curve: &Curve, p: DVec3, n: DVec3, kappa: f64, scale: f64) -> DVec3 {
    let len = if kappa > 0.0 { (1.0 / kappa).min(scale) } else { scale };
    let h = DC_DS_STEP * len;
    let mut c = [DVec3::ZERO; 2];
    for (j, sigma) in [h, -h].into_iter().enumerate() {
        // The second-order guess p + σn + ½σ²c is within O(σ³) of the curve point.
        match curve.solve_on_plane(p + sigma * n, p, n, sigma) {
            Some((q, _, _)) => c[j] = curve.frame(q).c,
            None => return DVec3::ZERO,
        }
    }
    let d = (c[0] - c[1]) / (2.0 * h);
    if d.is_finite() {
        d
    } else {
        DVec3::ZERO
    }
}

/// The joint angles (unwrapped), rates and accelerations of one frame, each per BVH channel.
pub type JointRow = ([f64; 9], [f64; 9], [f64; 9]);

/// Joint rates and accelerations by finite differences over frames of period `dt` (see the
/// module docs), one frame at a time: keeps the unwrapped angles of frames n − 2 … n + 2 only.
/// Each channel's jumps of more than 180° between frames are taken as wraps (±360°).
pub struct JointRates<'a> {
    poses: &'a [ArmPose],
    dt: f64,
    /// Unwrapped angles of frame j at `ring[j % 5]`, for the last 5 frames unwrapped.
    ring: [[f64; 9]; 5],
    /// Frames unwrapped so far.
    unwrapped: usize,
    /// The next frame.
    at: usize,
}

impl<'a> JointRates<'a> {
    pub fn new(poses: &'a [ArmPose], dt: f64) -> JointRates<'a> {
        JointRates { poses, dt, ring: [[0.0; 9]; 5], unwrapped: 0, at: 0 }
    }

    /// The unwrapped angles of frame `j` (at most 4 frames before the last one unwrapped).
    fn theta(&mut self, j: usize) -> [f64; 9] {
        while self.unwrapped <= j {
            let u = self.unwrapped;
            let p = &self.poses[u];
            let mut a = [0.0; 9];
            for jt in 0..3 {
                for ch in 0..3 {
                    a[3 * jt + ch] = p.euler_deg[jt][ch];
                }
            }
            if u > 0 {
                let prev = self.ring[(u - 1) % 5];
                for c in 0..9 {
                    a[c] -= 360.0 * ((a[c] - prev[c]) / 360.0).round();
                }
            }
            self.ring[u % 5] = a;
            self.unwrapped += 1;
        }
        self.ring[j % 5]
    }
}

impl Iterator for JointRates<'_> {
    type Item = JointRow;

    fn next(&mut self) -> Option<JointRow> {
        let (i, n, dt) = (self.at, self.poses.len(), self.dt);
        if i >= n {
            return None;
        }
        self.at += 1;
        // Rate: central, one-sided at the ends; acceleration: central, the neighbour's at the ends.
        let rate = match (i, n) {
            (_, 1) => None,
            (0, _) => Some((self.theta(0), self.theta(1), dt)),
            (i, n) if i == n - 1 => Some((self.theta(i - 1), self.theta(i), dt)),
            (i, _) => Some((self.theta(i - 1), self.theta(i + 1), 2.0 * dt)),
        };
        let acc = (n >= 3).then(|| {
            let j = i.clamp(1, n - 2);
            (self.theta(j - 1), self.theta(j), self.theta(j + 1))
        });
        let th = self.theta(i);
        let (mut r, mut a) = ([0.0; 9], [0.0; 9]);
        for c in 0..9 {
            if let Some((lo, hi, h)) = rate {
                r[c] = (hi[c] - lo[c]) / h;
            }
            if let Some((lo, mid, hi)) = acc {
                a[c] = (hi[c] - 2.0 * mid[c] + lo[c]) / (dt * dt);
            }
        }
        Some((th, r, a))
    }
}

/// Joint rates and accelerations by finite differences over frames of period `dt` (see the
/// module docs): (angles, rates, accelerations) per frame ([`JointRates`], collected).
pub fn joint_rates(poses: &[ArmPose], dt: f64) -> Vec<JointRow> {
    JointRates::new(poses, dt).collect()
}

/// The kinematics of a sequence one sample at a time ([`sequence_kinematics_iter`]): nothing
/// is kept but the few joint angles the differences need.
pub struct SequenceKinematics<'a> {
    curve: &'a Curve,
    samples: std::slice::Iter<'a, Sample>,
    joints: JointRates<'a>,
    speed: Option<&'a SpeedProfile>,
    scale: f64,
}

impl Iterator for SequenceKinematics<'_> {
    type Item = Kinematics;

    fn next(&mut self) -> Option<Kinematics> {
        let smp = self.samples.next()?;
        let k = smp.k;
        let c = smp.c_or_zero();
        let (v, vd) = (smp.v, smp.vdot);
        let vdd = self.speed.map_or(0.0, |sp| vddot(sp, smp.t));
        let dc = if v != 0.0 { dc_ds(self.curve, smp.p, k, c.length(), self.scale) } else { DVec3::ZERO };
        let (angle, rate, acc) = self.joints.next().unwrap_or(([0.0; 9], [0.0; 9], [0.0; 9]));
        Some(Kinematics {
            velocity: v * k,
            acceleration: vd * k + v * v * c,
            jerk: vdd * k + 3.0 * v * vd * c + v * v * v * dc,
            a_t: vd,
            a_n: v * v * c.length(),
            vddot: vdd,
            dc_ds: dc,
            joint_angle: angle,
            joint_rate: rate,
            joint_acc: acc,
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.samples.size_hint()
    }
}

/// The kinematics of a sequence, one per sample, computed as they are read: its samples, the
/// arm's poses along it, the frame period `dt` and the speed profile that timed it (`None` for
/// a constant-speed sequence, v̈ = 0). `scale` is [`dc_ds`]'s length cap (the scene's longest
/// march substep).
pub fn sequence_kinematics_iter<'a>(
    curve: &'a Curve,
    samples: &'a [Sample],
    poses: &'a [ArmPose],
    dt: f64,
    speed: Option<&'a SpeedProfile>,
    scale: f64,
) -> SequenceKinematics<'a> {
    SequenceKinematics { curve, samples: samples.iter(), joints: JointRates::new(poses, dt), speed, scale }
}

/// [`sequence_kinematics_iter`], collected.
pub fn sequence_kinematics(
    curve: &Curve,
    samples: &[Sample],
    poses: &[ArmPose],
    dt: f64,
    speed: Option<&SpeedProfile>,
    scale: f64,
) -> Vec<Kinematics> {
    sequence_kinematics_iter(curve, samples, poses, dt, speed, scale).collect()
}

#[cfg(test)]
mod tests;
