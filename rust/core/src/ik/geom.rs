//! Vector helpers shared by the solve ([`super::solver`]) and the joint limits
//! ([`super::joint_limits`]): angles between directions, perpendicular parts, the cone clamp and the
//! elbow-limited reach (step 3 of the solve order in [`crate::ik`]). Pure functions of their
//! arguments.

use glam::{DQuat, DVec3};
use std::f64::consts::PI;

/// q/|q|, or the identity when q is zero or not finite.
pub(super) fn unit_quat(q: DQuat) -> DQuat {
    let len = q.length();
    if len.is_finite() && len > 0.0 {
        q / len
    } else {
        DQuat::IDENTITY
    }
}

/// ∠(u, v) in [0, π], accurate near 0 and π.
pub(super) fn angle(u: DVec3, v: DVec3) -> f64 {
    u.cross(v).length().atan2(u.dot(v))
}

/// Signed angle from `from` to `to` about `axis` (both ⟂ axis).
pub(super) fn signed_angle(from: DVec3, to: DVec3, axis: DVec3) -> f64 {
    axis.dot(from.cross(to)).atan2(from.dot(to))
}

/// x wrapped into [−π, π).
pub(super) fn wrap(x: f64) -> f64 {
    (x + PI).rem_euclid(2.0 * PI) - PI
}

/// unit(v − axis·(axis·v)), if it exists.
pub(super) fn perp_unit(v: DVec3, axis: DVec3) -> Option<DVec3> {
    let p = v - axis * axis.dot(v);
    if p.length() > 1e-12 * v.length() {
        p.try_normalize()
    } else {
        None
    }
}

/// [d(φ_max), d(φ_min)] with d(φ)² = (L₀ + L₁)² − 4L₀L₁·sin²(φ/2) = L₀² + L₁² + 2L₀L₁·cos φ.
pub(super) fn reach_range(l: [f64; 3], phi: [f64; 2]) -> [f64; 2] {
    let d = |phi: f64| {
        let h = (0.5 * phi).sin();
        ((l[0] + l[1]).powi(2) - 4.0 * l[0] * l[1] * h * h).max(0.0).sqrt()
    };
    [d(phi[1]), d(phi[0])]
}

/// `v` turned toward `axis` until ∠(v, axis) ≤ max (toward `side` when v ∥ −axis).
pub(super) fn clamp_cone(v: DVec3, axis: DVec3, max: f64, side: DVec3) -> DVec3 {
    if angle(v, axis) <= max {
        return v;
    }
    let perp =
        perp_unit(v, axis).or_else(|| perp_unit(side, axis)).unwrap_or_else(|| axis.any_orthonormal_vector());
    axis * max.cos() + perp * max.sin()
}
