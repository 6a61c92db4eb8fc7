//! The solve (section 2.4 of the paper: θ = f⁻¹(p_n) per frame): hand direction, the two-bone
//! triangle with the elbow's flip guard, the pose and its local rotations, forward kinematics and
//! the BVH Euler angles. The joint limits are enforced in [`super::joint_limits`], on the vector
//! helpers of [`super::geom`]; the model and the solve order are documented on [`crate::ik`].

use super::config::{rest_axis, ArmConfig, HandMode};
use super::geom::{angle, perp_unit, reach_range, signed_angle, unit_quat};
use glam::{DMat3, DQuat, DVec3};

/// BVH channel order of [`ArmPose::euler_deg`]: R = Rz(z)·Rx(x)·Ry(y), applied as BVH does.
pub const EULER_CHANNELS: [&str; 3] = ["Zrotation", "Xrotation", "Yrotation"];
/// Maximum swivel turn per frame, in units of the axis' angular step δ.
pub(super) const SWIVEL_RATE: f64 = 4.0;
/// The flip guard blends between these sines of the angle between the pole and the shoulder→wrist
/// axis: sin 2° and sin 15°.
const GUARD_SIN: [f64; 2] = [0.034_899_496_702_500_97, 0.258_819_045_102_520_74];

/// A target: position p, the curve's unit tangent k and curvature vector c there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    pub p: DVec3,
    pub k: DVec3,
    pub c: DVec3,
}

/// A solved pose. Invariant: [`fk`]`(cfg, &rotations)` = [shoulder, elbow, wrist, tip].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmPose {
    pub shoulder: DVec3,
    pub elbow: DVec3,
    pub wrist: DVec3,
    pub tip: DVec3,
    /// Local rotations of shoulder, elbow, wrist relative to the rest pose, as in the BVH hierarchy.
    pub rotations: [DQuat; 3],
    /// Per joint, degrees in [`EULER_CHANNELS`] order [z, x, y]: q = Rz(z)·Rx(x)·Ry(y).
    pub euler_deg: [[f64; 3]; 3],
    /// φ in degrees.
    pub elbow_flexion_deg: f64,
    /// Radians: signed angle about the shoulder→wrist axis from the pole's bend direction to the
    /// one used (0 = the pole is followed; nonzero while the flip guard or shoulder cone acts).
    pub swivel: f64,
    /// distance ≤ 1e-9·(L₀ + L₁ + L₂).
    pub reached: bool,
    /// |tip − target|.
    pub distance: f64,
}

/// Solve one frame (section 2.4 of the paper). FK(solve(target)) ≈ target when reachable within
/// the limits; `prev` (the previous frame's pose) keeps the elbow's swivel continuous.
///
/// `cfg` should be valid (the invariant on [`ArmConfig`]); it is checked ([`ArmConfig::validate`])
/// and used as it is. An invalid configuration, possible only when its fields are set by hand,
/// gives a collapsed pose: every joint at the shoulder (`base`, or the origin when that is not
/// finite), no rotation, `reached` false and `distance` = |shoulder − p|.
pub fn solve(cfg: &ArmConfig, target: &Target, prev: Option<&ArmPose>) -> ArmPose {
    match cfg.validate() {
        Ok(()) => Rig::new(cfg).solve(target, prev),
        Err(_) => unsolved(cfg, target),
    }
}

/// Solve every target in order, passing each pose as `prev` to the next. `cfg` is checked once,
/// as in [`solve`].
pub fn solve_sequence(cfg: &ArmConfig, targets: &[Target]) -> Vec<ArmPose> {
    if cfg.validate().is_err() {
        return targets.iter().map(|t| unsolved(cfg, t)).collect();
    }
    let rig = Rig::new(cfg);
    let mut out: Vec<ArmPose> = Vec::with_capacity(targets.len());
    for t in targets {
        let pose = rig.solve(t, out.last());
        out.push(pose);
    }
    out
}

/// The pose for a configuration that breaks the [`ArmConfig`] invariant: every joint at the
/// shoulder (`base`, or the origin when `base` is not finite), no rotation, not reached, and
/// `distance` = |shoulder − p| (∞ when p is not finite).
fn unsolved(cfg: &ArmConfig, target: &Target) -> ArmPose {
    let s = if cfg.base.is_finite() { cfg.base } else { DVec3::ZERO };
    let distance = if target.p.is_finite() { s.distance(target.p) } else { f64::INFINITY };
    ArmPose {
        shoulder: s,
        elbow: s,
        wrist: s,
        tip: s,
        rotations: [DQuat::IDENTITY; 3],
        euler_deg: [[0.0; 3]; 3],
        elbow_flexion_deg: 0.0,
        swivel: 0.0,
        reached: false,
        distance,
    }
}

/// Forward kinematics: [shoulder, elbow, wrist, tip] for local rotations (BVH hierarchy order).
/// `cfg` must be valid; the rotations need not be unit (each is normalised, a zero or non-finite
/// one counts as the identity).
pub fn fk(cfg: &ArmConfig, rotations: &[DQuat; 3]) -> [DVec3; 4] {
    let [o0, o1, o2] = cfg.rest_offsets();
    let q0 = unit_quat(rotations[0]);
    let q01 = (q0 * unit_quat(rotations[1])).normalize();
    let q012 = (q01 * unit_quat(rotations[2])).normalize();
    let s = cfg.base;
    let e = s + q0 * o0;
    let w = e + q01 * o1;
    [s, e, w, w + q012 * o2]
}

/// q = Rz(z)·Rx(x)·Ry(y) for degrees [z, x, y] ([`EULER_CHANNELS`] order).
pub fn euler_to_quat(deg: [f64; 3]) -> DQuat {
    let [z, x, y] = deg.map(f64::to_radians);
    DQuat::from_rotation_z(z) * DQuat::from_rotation_x(x) * DQuat::from_rotation_y(y)
}

/// Degrees [z, x, y] with x ∈ [−90, 90], z, y ∈ (−180, 180]; euler_to_quat(quat_to_euler(q)) = ±q,
/// also at gimbal lock (y is taken from the residual Ry = (Rz·Rx)ᵀ·R).
pub fn quat_to_euler(q: DQuat) -> [f64; 3] {
    let m = DMat3::from_quat(unit_quat(q));
    let (m01, m11, m21) = (m.y_axis.x, m.y_axis.y, m.y_axis.z);
    let cx = m01.hypot(m11);
    let (z, x) = ((-m01).atan2(m11), m21.atan2(cx));
    // Rz·Rx from the sines and cosines of z and x (z = 0 at gimbal lock, cx = 0).
    let (sz, cz) = if cx > 0.0 { (-m01 / cx, m11 / cx) } else { (0.0, 1.0) };
    let (sx, cx) = (m21 / cx.hypot(m21), cx / cx.hypot(m21));
    let rzx = DMat3::from_cols(
        DVec3::new(cz, sz, 0.0),
        DVec3::new(-sz * cx, cz * cx, sx),
        DVec3::new(sz * sx, -cz * sx, cx),
    );
    let ry = rzx.transpose() * m;
    let y = ry.z_axis.x.atan2(ry.x_axis.x);
    [z, x, y].map(f64::to_degrees)
}

/// The solved arm before the hand: upper arm u, bend axis b ⟂ u, flexion φ, forearm f.
#[derive(Clone, Copy)]
pub(super) struct Arm {
    pub(super) u: DVec3,
    pub(super) b: DVec3,
    pub(super) phi: f64,
    pub(super) f: DVec3,
}

impl Arm {
    pub(super) fn new(u: DVec3, b: DVec3, phi: f64) -> Arm {
        let b = perp_unit(b, u).unwrap_or_else(|| u.any_orthonormal_vector());
        Arm { u, b, phi, f: (u * phi.cos() + b.cross(u) * phi.sin()).normalize() }
    }
}

/// A valid [`ArmConfig`] in the solver's terms: unit rest axis r, rest bend axis b₀ = n₀ × r and
/// pole direction n₀ ⟂ r (see [`crate::ik`]), the pole relative to the shoulder, angles in
/// radians, and the elbow-limited reach [d(φ_max), d(φ_min)]. Built once per solve or sequence;
/// no value is repaired here: the configuration was validated when it was made (the invariant on
/// [`ArmConfig`]) and checked again by [`solve`] / [`solve_sequence`].
#[derive(Clone, Copy)]
pub(super) struct Rig {
    pub(super) s: DVec3,
    pub(super) r: DVec3,
    pub(super) b0: DVec3,
    pub(super) n0: DVec3,
    pub(super) l: [f64; 3],
    pub(super) pole: DVec3,
    pub(super) phi: [f64; 2],
    pub(super) reach: [f64; 2],
    pub(super) shoulder_cone: f64,
    pub(super) wrist_cone: f64,
    pub(super) soft: f64,
    pub(super) hand: HandMode,
    pub(super) hand_dir: DVec3,
}

impl Rig {
    /// `cfg` must be valid.
    pub(super) fn new(cfg: &ArmConfig) -> Rig {
        let s = cfg.base;
        let r = rest_axis(cfg);
        let l = cfg.lengths;
        let pole = if cfg.pole_is_point { cfg.pole - s } else { cfg.pole };
        let least = if r.x.abs() <= r.y.abs().min(r.z.abs()) {
            DVec3::X
        } else if r.y.abs() <= r.z.abs() {
            DVec3::Y
        } else {
            DVec3::Z
        };
        let n0 = perp_unit(pole, r).or_else(|| perp_unit(least, r)).unwrap_or(DVec3::Y);
        let phi = cfg.limits.elbow.map(f64::to_radians);
        Rig {
            s,
            r,
            b0: n0.cross(r),
            n0,
            l,
            pole,
            phi,
            reach: reach_range(l, phi),
            shoulder_cone: cfg.limits.shoulder_cone.to_radians(),
            wrist_cone: cfg.limits.wrist_cone.to_radians(),
            soft: cfg.soft,
            hand: cfg.hand,
            hand_dir: cfg.hand_dir,
        }
    }

    /// One frame: the body of [`solve`] for this rig.
    pub(super) fn solve(&self, target: &Target, prev: Option<&ArmPose>) -> ArmPose {
        let fin = |v: DVec3| if v.is_finite() { v } else { DVec3::ZERO };
        let (p, bad) = match (target.p.is_finite(), prev) {
            (true, _) => (target.p, false),
            (false, Some(q)) => (q.tip, true),
            (false, None) => (self.s + self.r * self.l.iter().sum::<f64>(), true),
        };
        let h_want = self.hand_direction(p, fin(target.k), fin(target.c), prev);
        let (arm, h) = self.solve_hand(p, h_want, prev);
        let mut pose = self.pose(&arm, h);
        pose.distance = if bad { f64::INFINITY } else { pose.tip.distance(p) };
        pose.reached = pose.distance <= 1e-9 * self.l.iter().sum::<f64>();
        pose
    }

    fn hand_direction(&self, p: DVec3, k: DVec3, c: DVec3, prev: Option<&ArmPose>) -> DVec3 {
        let k = k.try_normalize().unwrap_or(DVec3::ZERO);
        let want = match self.hand {
            HandMode::Tangent => k,
            HandMode::Fixed => self.hand_dir,
            HandMode::Frenet => k + self.l[2] * c,
        };
        want.try_normalize()
            .or_else(|| prev.and_then(|q| (q.tip - q.wrist).try_normalize()))
            .or_else(|| (p - self.s).try_normalize())
            .unwrap_or(self.r)
    }

    /// The bend direction n ⟂ a (elbow side) and the pole's own, when defined.
    fn bend_direction(&self, a: DVec3, prev: Option<&ArmPose>) -> (DVec3, Option<DVec3>) {
        let pole_perp = self.pole - a * a.dot(self.pole);
        let sin_t = pole_perp.length() / self.pole.length();
        let n_pole = if sin_t > 1e-9 { pole_perp.try_normalize() } else { None };
        let fallback =
            || perp_unit(self.n0, a).or_else(|| perp_unit(self.b0, a)).unwrap_or(a.any_orthonormal_vector());
        let Some(q) = prev else { return (n_pole.unwrap_or_else(fallback), n_pole) };
        let n_prev = a.cross(unit_quat(q.rotations[0]) * self.b0).try_normalize();
        let n = match (n_prev, n_pole) {
            (None, np) => np.unwrap_or_else(fallback),
            (Some(n), None) => n,
            (Some(n), Some(np)) => {
                let [lo, hi] = GUARD_SIN;
                let x = ((sin_t - lo) / (hi - lo)).clamp(0.0, 1.0);
                let t = x * x * (3.0 - 2.0 * x);
                let delta = (q.wrist - q.shoulder).try_normalize().map_or(0.0, |ap| angle(ap, a));
                let turn = (t * signed_angle(n, np, a)).clamp(-SWIVEL_RATE * delta, SWIVEL_RATE * delta);
                (n * turn.cos() + a.cross(n) * turn.sin()).normalize()
            }
        };
        (n, n_pole)
    }

    /// Shoulder and elbow for the wrist target `wt`, within the elbow and shoulder limits; when
    /// wt = S the axis is the previous one, else `fallback`.
    pub(super) fn solve_arm(&self, wt: DVec3, prev: Option<&ArmPose>, fallback: DVec3) -> Arm {
        let [l0, l1, _] = self.l;
        let v = wt - self.s;
        let a = Some(v)
            .filter(|v| v.length() > 1e-12 * (l0 + l1))
            .and_then(DVec3::try_normalize)
            .or_else(|| prev.and_then(|q| (q.wrist - q.shoulder).try_normalize()))
            .unwrap_or(fallback);
        let d = self.reach(v.length());
        // Triangle (l0, l1, d) by Kahan's stable Heron: 4·area, then angles by atan2.
        let mut s = [l0, l1, d];
        s.sort_by(|x, y| y.total_cmp(x));
        let [x, y, z] = s;
        let area4 = ((x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z))).max(0.0).sqrt();
        let alpha = area4.atan2(l0 * l0 + d * d - l1 * l1);
        let phi = area4.atan2(d * d - l0 * l0 - l1 * l1).clamp(self.phi[0], self.phi[1]);
        let (n, _) = self.bend_direction(a, prev);
        let (ca, sa) = (alpha.cos(), alpha.sin());
        let u = a * ca + n * sa;
        if angle(u, self.r) <= self.shoulder_cone {
            return Arm::new(u, n.cross(a), phi);
        }
        self.fit_shoulder_cone(wt, a, n, (ca, sa), phi)
    }

    fn pose(&self, arm: &Arm, h: DVec3) -> ArmPose {
        let [l0, l1, l2] = self.l;
        let e = self.s + l0 * arm.u;
        let w = e + l1 * arm.f;
        let tip = w + l2 * h;
        let rest = DMat3::from_cols(self.r, self.b0, self.r.cross(self.b0));
        let now = DMat3::from_cols(arm.u, arm.b, arm.u.cross(arm.b));
        let q0 = DQuat::from_mat3(&(now * rest.transpose())).normalize();
        let q1 = DQuat::from_axis_angle(self.b0, arm.phi);
        let q2 = DQuat::from_rotation_arc(self.r, ((q0 * q1).inverse() * h).normalize()).normalize();
        let a = (w - self.s).try_normalize().unwrap_or(arm.u);
        let n_pole = self.bend_direction(a, None).1;
        let swivel = match (n_pole, a.cross(arm.b).try_normalize()) {
            (Some(np), Some(n)) => signed_angle(np, n, a),
            _ => 0.0,
        };
        ArmPose {
            shoulder: self.s,
            elbow: e,
            wrist: w,
            tip,
            rotations: [q0, q1, q2],
            euler_deg: [q0, q1, q2].map(quat_to_euler),
            elbow_flexion_deg: arm.phi.to_degrees(),
            swivel,
            reached: false,
            distance: 0.0,
        }
    }
}
