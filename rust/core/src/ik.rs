//! Inverse kinematics of the paper's arm (class `MArm`), section 2.4 of the paper: the arm follows
//! the targets p_n, one per frame, with θ = f⁻¹(p_n) computed by "an existing IK algorithm". Ours is
//! an analytic two-bone solve (law of cosines) for shoulder and elbow plus a wrist that orients the
//! hand from the curve's unit tangent k and curvature vector c at the target.
//!
//! # Model
//! Shoulder S = `base` (fixed), segment lengths L₀ (upper), L₁ (fore), L₂ (hand).
//! A pose is an upper-arm direction u, a bend axis b ⟂ u, an elbow flexion φ ∈ [0, π] and a hand
//! direction h; the forearm is f = Rot(b, φ)·u and
//! E = S + L₀u, W = E + L₁f, T = W + L₂h (elbow, wrist, hand tip).
//!
//! The rest pose has every segment along r = unit(`rest_dir`) and the rest bend axis b₀ = n₀ × r,
//! where n₀ is the pole direction made perpendicular to r (when the pole is parallel to r, the
//! coordinate axis least aligned with r, made perpendicular to it). Local rotations, as in the BVH
//! hierarchy: q₀ maps (r, b₀) ↦ (u, b); q₁ = Rot(b₀, φ); q₂ is the shortest arc r ↦ (q₀q₁)⁻¹h
//! (the hand has no twist of its own). Hence
//! `fk`: E = S + q₀·L₀r, W = E + q₀q₁·L₁r, T = W + q₀q₁q₂·L₂r, and fk(solve(t).rotations) equals
//! the pose's joint positions to rounding.
//!
//! # Solve order
//! 1. Hand direction h: `Tangent` h = k̂; `Fixed` h = unit(`hand_dir`); `Frenet` h = unit(k̂ + L₂·c),
//!    the hand leans into the turn by atan(L₂·|c|) and equals `Tangent` continuously as c → 0.
//!    When that vector is ≈ 0: the previous hand direction, else unit(p − S), else r.
//! 2. Wrist target W* = p − L₂h, distance d = |W* − S| along a = unit(W* − S) (when W* = S, the
//!    previous axis, else h).
//! 3. d is clamped into the elbow-limited reach [d(φ_max), d(φ_min)], d(φ)² = L₀² + L₁² + 2L₀L₁cos φ,
//!    after the soft clamp (soft > 0, d_soft = d_max·(1 − soft), w = d_max − d_soft:
//!    d ↦ d_soft + w·(1 − exp(−(d − d_soft)/w)) beyond d_soft). Then the triangle (L₀, L₁, d) gives
//!    the shoulder angle α and φ, and u = a·cos α + n·sin α with n the bend direction.
//! 4. n = the pole direction (`pole`, or `pole` − S when `pole_is_point`) made perpendicular to a.
//!    Flip guard, with a previous pose: n starts from the previous bend plane carried to the new axis
//!    (n_prev = unit(a × q₀_prev·b₀)) and turns toward the pole by t·Δ, where Δ is the signed angle
//!    between them about a and t = smoothstep(sin 2°, sin 15°, sin ∠(pole, a)); the turn per frame is
//!    at most 4·δ, δ = the angle the shoulder→wrist axis moved since the previous frame. More than
//!    15° from the pole axis the pole azimuth moves at most cot 15° ≈ 3.73·δ per frame, so there the
//!    swivel follows the pole exactly once caught up; near the axis it stays continuous.
//! 5. Limits, which no output violates: φ ∈ `limits.elbow`; ∠(u, r) ≤ `shoulder_cone`, first by
//!    turning the swivel as little as possible, else by clamping u to the cone and aiming the
//!    forearm at W* within the elbow range; ∠(h, f) ≤ `wrist_cone`: when h does not fit, the hand
//!    is the fixed point h = clamp(h_want, f(p − L₂h)) (h_want turned toward the forearm onto the
//!    cone), iterated with Anderson acceleration from the previous hand for at most 24 passes; if it
//!    does not settle, the straight hand h = f (a two-bone solve with fore L₁ + L₂) is used when it
//!    gets closer to p. The final hand is clamped to the final forearm.
//!
//! # Invariants
//! - fk(cfg, solve(t).rotations) = [shoulder, elbow, wrist, tip] (to rounding, ~1e-14).
//! - FK(solve(target)) ≈ target when reachable: |tip − p| ≤ 1e-9·(L₀ + L₁ + L₂) ⇔ `reached`.
//! - `limits.elbow[0] ≤ φ ≤ limits.elbow[1]`, ∠(u, r) ≤ shoulder_cone, ∠(h, f) ≤ wrist_cone, always.
//! - Over `solve_sequence`, while the shoulder cone is not active, the bend direction turns at
//!   most 5·δ per frame (4δ swivel + δ axis): the elbow never flips.
//!
//! `distance` = |T − p|. Nothing panics or yields NaN.

use glam::{DMat3, DQuat, DVec3};
use serde_json::{json, Map, Value};
use std::f64::consts::PI;

/// BVH channel order of [`ArmPose::euler_deg`]: R = Rz(z)·Rx(x)·Ry(y), applied as BVH does.
pub const EULER_CHANNELS: [&str; 3] = ["Zrotation", "Xrotation", "Yrotation"];
/// Maximum swivel turn per frame, in units of the axis' angular step δ.
const SWIVEL_RATE: f64 = 4.0;
/// The flip guard blends between these sines of the angle between the pole and the shoulder→wrist
/// axis: sin 2° and sin 15°.
const GUARD_SIN: [f64; 2] = [0.034_899_496_702_500_97, 0.258_819_045_102_520_74];
const WRIST_PASSES: usize = 24;

/// How the hand is oriented at the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HandMode {
    /// h = k̂: the hand lies along the curve's tangent.
    Tangent,
    /// h = unit(`hand_dir`).
    Fixed,
    /// h = unit(k̂ + L₂·c): in the k/c plane, leaning into the turn; `Tangent` when c = 0.
    Frenet,
}

/// Joint limits, in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Elbow flexion range [min, max], 0 = straight; 0 ≤ min ≤ max ≤ 180. Default [0, 150].
    pub elbow: [f64; 2],
    /// Max ∠(upper arm, rest_dir) in [0, 180]. Default 180 (unlimited).
    pub shoulder_cone: f64,
    /// Max ∠(hand, forearm) in [0, 180]. Default 90.
    pub wrist_cone: f64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits { elbow: [0.0, 150.0], shoulder_cone: 180.0, wrist_cone: 90.0 }
    }
}

/// The arm. Defaults (see [`ArmConfig::new`]): pole [0, 0, −1] (a direction: the elbow points
/// toward −z), `pole_is_point` false, hand `Tangent`, hand_dir [1, 0, 0], default [`Limits`],
/// soft 0, rest_dir [1, 0, 0].
#[derive(Clone, Debug, PartialEq)]
pub struct ArmConfig {
    /// Shoulder position S.
    pub base: DVec3,
    /// [upper, fore, hand] lengths, all > 0.
    pub lengths: [f64; 3],
    /// The direction the elbow bends toward, or a point it bends toward when `pole_is_point`.
    pub pole: DVec3,
    pub pole_is_point: bool,
    pub hand: HandMode,
    /// Hand direction for [`HandMode::Fixed`].
    pub hand_dir: DVec3,
    pub limits: Limits,
    /// Soft reach in [0, 1]: the fraction of the max reach over which the arm eases into full
    /// extension (0 = hard clamp).
    pub soft: f64,
    /// Direction of the straight arm in the rest pose (shoulder cone, BVH offsets).
    pub rest_dir: DVec3,
}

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

impl ArmConfig {
    /// An arm at `base` with the given lengths and every other field at its default.
    pub fn new(base: DVec3, lengths: [f64; 3]) -> ArmConfig {
        ArmConfig {
            base,
            lengths,
            pole: DVec3::new(0.0, 0.0, -1.0),
            pole_is_point: false,
            hand: HandMode::Tangent,
            hand_dir: DVec3::X,
            limits: Limits::default(),
            soft: 0.0,
            rest_dir: DVec3::X,
        }
    }

    /// The scene's `arm` object: keys `base` `[x, y, z]` and `lengths` `[upper, fore, hand]`
    /// (required), `pole` `[x, y, z]`, `pole_is_point`, `hand` (`"tangent"` | `"fixed"` |
    /// `"frenet"`), `hand_dir` `[x, y, z]` (required iff hand = "fixed"), `limits`
    /// `{"elbow": [min, max], "shoulder_cone": deg, "wrist_cone": deg}`, `soft` in 0..=1, and
    /// `rest_dir` `[x, y, z]`; defaults as in [`ArmConfig::new`].
    /// Errors are one line naming the field path; unknown keys are errors.
    pub fn from_json(v: &Value) -> Result<ArmConfig, String> {
        const KEYS: [&str; 9] =
            ["base", "lengths", "pole", "pole_is_point", "hand", "hand_dir", "limits", "soft", "rest_dir"];
        let obj = object(v, "arm", &KEYS)?;
        let base = vec3(obj.get("base").ok_or("arm.base: missing, expected [x, y, z]")?, "arm.base")?;
        let lv = obj.get("lengths").ok_or("arm.lengths: missing, expected [upper, fore, hand]")?;
        let lengths = match numbers(lv).as_deref() {
            Some(&[a, b, c]) if [a, b, c].iter().all(|x| x.is_finite() && *x > 0.0) => [a, b, c],
            _ => return Err(format!("arm.lengths: expected 3 positive numbers, got {}", show(lv))),
        };
        let mut cfg = ArmConfig::new(base, lengths);
        if let Some(x) = obj.get("pole_is_point") {
            cfg.pole_is_point = x
                .as_bool()
                .ok_or_else(|| format!("arm.pole_is_point: expected true or false, got {}", show(x)))?;
        }
        if let Some(x) = obj.get("pole") {
            cfg.pole = vec3(x, "arm.pole")?;
        }
        if cfg.pole_is_point && cfg.pole == base {
            return Err("arm.pole: the pole point coincides with arm.base".into());
        } else if !cfg.pole_is_point && cfg.pole == DVec3::ZERO {
            return Err("arm.pole: must be a non-zero direction, got [0, 0, 0]".into());
        }
        if let Some(x) = obj.get("hand") {
            cfg.hand = match x.as_str() {
                Some("tangent") => HandMode::Tangent,
                Some("fixed") => HandMode::Fixed,
                Some("frenet") => HandMode::Frenet,
                _ => {
                    return Err(format!(
                        r#"arm.hand: expected "tangent", "fixed" or "frenet", got {}"#,
                        show(x)
                    ))
                }
            };
        }
        match (obj.get("hand_dir"), cfg.hand) {
            (Some(x), HandMode::Fixed) => cfg.hand_dir = direction(x, "arm.hand_dir")?,
            (None, HandMode::Fixed) => {
                return Err(r#"arm.hand_dir: required when arm.hand is "fixed""#.into())
            }
            (Some(_), _) => return Err(r#"arm.hand_dir: only allowed when arm.hand is "fixed""#.into()),
            (None, _) => {}
        }
        if let Some(x) = obj.get("rest_dir") {
            cfg.rest_dir = direction(x, "arm.rest_dir")?;
        }
        if let Some(x) = obj.get("soft") {
            let s = x.as_f64().ok_or_else(|| format!("arm.soft: expected a number, got {}", show(x)))?;
            if !(0.0..=1.0).contains(&s) {
                return Err(format!("arm.soft: must be between 0 and 1, got {s}"));
            }
            cfg.soft = s;
        }
        if let Some(lv) = obj.get("limits") {
            let lim = object(lv, "arm.limits", &["elbow", "shoulder_cone", "wrist_cone"])?;
            if let Some(x) = lim.get("elbow") {
                let [lo, hi] = match numbers(x).as_deref() {
                    Some(&[lo, hi]) if lo.is_finite() && hi.is_finite() => [lo, hi],
                    _ => {
                        return Err(format!(
                            "arm.limits.elbow: expected [min, max] in degrees, got {}",
                            show(x)
                        ))
                    }
                };
                if !(0.0..=180.0).contains(&lo) || !(0.0..=180.0).contains(&hi) {
                    return Err(format!(
                        "arm.limits.elbow: must lie within [0, 180] degrees, got {}",
                        show(x)
                    ));
                }
                if lo > hi {
                    return Err(format!("arm.limits.elbow: min {lo} is greater than max {hi}"));
                }
                cfg.limits.elbow = [lo, hi];
            }
            for (key, slot) in
                [("shoulder_cone", &mut cfg.limits.shoulder_cone), ("wrist_cone", &mut cfg.limits.wrist_cone)]
            {
                if let Some(x) = lim.get(key) {
                    let deg = x.as_f64().ok_or_else(|| {
                        format!("arm.limits.{key}: expected a number of degrees, got {}", show(x))
                    })?;
                    if !(0.0..=180.0).contains(&deg) {
                        return Err(format!(
                            "arm.limits.{key}: must be between 0 and 180 degrees, got {deg}"
                        ));
                    }
                    *slot = deg;
                }
            }
        }
        Ok(cfg)
    }

    /// Every field, in the form [`ArmConfig::from_json`] reads (`hand_dir` only for "fixed").
    pub fn to_json(&self) -> Value {
        let v3 = |v: DVec3| json!([v.x, v.y, v.z]);
        let hand = match self.hand {
            HandMode::Tangent => "tangent",
            HandMode::Fixed => "fixed",
            HandMode::Frenet => "frenet",
        };
        let mut v = json!({
            "base": v3(self.base), "lengths": self.lengths, "pole": v3(self.pole),
            "pole_is_point": self.pole_is_point, "hand": hand,
            "limits": {"elbow": self.limits.elbow, "shoulder_cone": self.limits.shoulder_cone,
                       "wrist_cone": self.limits.wrist_cone},
            "soft": self.soft, "rest_dir": v3(self.rest_dir),
        });
        if self.hand == HandMode::Fixed {
            v["hand_dir"] = v3(self.hand_dir);
        }
        v
    }

    /// An arm that reaches the whole sampled path, for scenes without `arm`. With C the centroid of
    /// the finite points and R = max |pᵢ − C| (1 when all points coincide or there are none):
    /// rest_dir = +x, base = C − 3R·x̂, upper = fore = L = max |pᵢ − base| / 1.6, hand = 0.2·L,
    /// hand "tangent", limits elbow [0, 150], shoulder_cone 180 and wrist_cone 180 (the tangent may
    /// point anywhere), other fields default. Since 2R ≤ |pᵢ − base| ≤ 4R, every wrist target lies
    /// within [0.6·L, 1.8·L] ⊂ [1.1·min_reach, 0.9·max_reach] (min_reach = 2L·sin 15°,
    /// max_reach = 2L), whatever the hand direction: every point is reached.
    pub fn auto(points: &[DVec3]) -> ArmConfig {
        let pts: Vec<DVec3> = points.iter().copied().filter(|p| p.is_finite()).collect();
        let c = if pts.is_empty() { DVec3::ZERO } else { pts.iter().sum::<DVec3>() / pts.len() as f64 };
        let r = pts.iter().map(|p| p.distance(c)).fold(0.0, f64::max);
        let r = if r > 1e-12 * (1.0 + c.abs().max_element()) && r.is_finite() { r } else { 1.0 };
        let base = c - 3.0 * r * DVec3::X;
        let l = pts.iter().map(|p| p.distance(base)).fold(4.0 * r, f64::max) / 1.6;
        let mut cfg = ArmConfig::new(base, [l, l, 0.2 * l]);
        cfg.limits.wrist_cone = 180.0;
        cfg
    }

    /// The segment vectors of the rest pose, rest_dir·length (the BVH OFFSETs).
    pub fn rest_offsets(&self) -> [DVec3; 3] {
        let r = rest_axis(self);
        seg_lengths(self).map(|l| r * l)
    }
}

/// Solve one frame (section 2.4 of the paper). FK(solve(target)) ≈ target when reachable within
/// the limits; `prev` (the previous frame's pose) keeps the elbow's swivel continuous.
pub fn solve(cfg: &ArmConfig, target: &Target, prev: Option<&ArmPose>) -> ArmPose {
    let rig = Rig::new(cfg);
    let fin = |v: DVec3| if v.is_finite() { v } else { DVec3::ZERO };
    let (p, bad) = match (target.p.is_finite(), prev) {
        (true, _) => (target.p, false),
        (false, Some(q)) => (q.tip, true),
        (false, None) => (rig.s + rig.r * rig.l.iter().sum::<f64>(), true),
    };
    let h_want = rig.hand_direction(p, fin(target.k), fin(target.c), prev);
    let (arm, h) = rig.solve_hand(p, h_want, prev);
    let mut pose = rig.pose(&arm, h);
    pose.distance = if bad { f64::INFINITY } else { pose.tip.distance(p) };
    pose.reached = pose.distance <= 1e-9 * rig.l.iter().sum::<f64>();
    pose
}

/// Solve every target in order, passing each pose as `prev` to the next.
pub fn solve_sequence(cfg: &ArmConfig, targets: &[Target]) -> Vec<ArmPose> {
    let mut out: Vec<ArmPose> = Vec::with_capacity(targets.len());
    for t in targets {
        let pose = solve(cfg, t, out.last());
        out.push(pose);
    }
    out
}

/// Forward kinematics: [shoulder, elbow, wrist, tip] for local rotations (BVH hierarchy order).
pub fn fk(cfg: &ArmConfig, rotations: &[DQuat; 3]) -> [DVec3; 4] {
    let [o0, o1, o2] = cfg.rest_offsets();
    let q0 = unit_quat(rotations[0]);
    let q01 = (q0 * unit_quat(rotations[1])).normalize();
    let q012 = (q01 * unit_quat(rotations[2])).normalize();
    let s = if cfg.base.is_finite() { cfg.base } else { DVec3::ZERO };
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
struct Arm {
    u: DVec3,
    b: DVec3,
    phi: f64,
    f: DVec3,
}

impl Arm {
    fn new(u: DVec3, b: DVec3, phi: f64) -> Arm {
        let b = perp_unit(b, u).unwrap_or_else(|| u.any_orthonormal_vector());
        Arm { u, b, phi, f: (u * phi.cos() + b.cross(u) * phi.sin()).normalize() }
    }
}

/// `ArmConfig` sanitised for solving (angles in radians).
#[derive(Clone, Copy)]
struct Rig {
    s: DVec3,
    r: DVec3,
    b0: DVec3,
    n0: DVec3,
    l: [f64; 3],
    pole: DVec3,
    phi: [f64; 2],
    reach: [f64; 2],
    shoulder_cone: f64,
    wrist_cone: f64,
    soft: f64,
    hand: HandMode,
    hand_dir: DVec3,
}

impl Rig {
    fn new(cfg: &ArmConfig) -> Rig {
        let s = if cfg.base.is_finite() { cfg.base } else { DVec3::ZERO };
        let r = rest_axis(cfg);
        let l = seg_lengths(cfg);
        let pole = if cfg.pole_is_point { cfg.pole - s } else { cfg.pole };
        let pole = if pole.is_finite() { pole } else { DVec3::ZERO };
        let least = if r.x.abs() <= r.y.abs().min(r.z.abs()) {
            DVec3::X
        } else if r.y.abs() <= r.z.abs() {
            DVec3::Y
        } else {
            DVec3::Z
        };
        let n0 = perp_unit(pole, r).or_else(|| perp_unit(least, r)).unwrap_or(DVec3::Y);
        let deg = |x: f64, d: f64| if x.is_nan() { d } else { x.clamp(0.0, 180.0).to_radians() };
        let lo = deg(cfg.limits.elbow[0], 0.0);
        let hi = deg(cfg.limits.elbow[1], 150f64.to_radians()).max(lo);
        Rig {
            s,
            r,
            b0: n0.cross(r),
            n0,
            l,
            pole,
            phi: [lo, hi],
            reach: reach_range(l, [lo, hi]),
            shoulder_cone: deg(cfg.limits.shoulder_cone, PI),
            wrist_cone: deg(cfg.limits.wrist_cone, 0.5 * PI),
            soft: if cfg.soft.is_nan() { 0.0 } else { cfg.soft.clamp(0.0, 1.0) },
            hand: cfg.hand,
            hand_dir: cfg.hand_dir,
        }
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

    /// Soft clamp then hard clamp of the wrist distance into the reach.
    fn reach(&self, d: f64) -> f64 {
        let [dmin, dmax] = self.reach;
        let ds = dmax * (1.0 - self.soft);
        let w = dmax - ds;
        let d = if self.soft > 0.0 && d > ds && w > 0.0 { ds + w * (1.0 - (-(d - ds) / w).exp()) } else { d };
        d.clamp(dmin, dmax)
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

    /// The arm and hand for tip target p: h = h_want when that fits the wrist cone; else the fixed
    /// point h = clamp(h_want, f(p − L₂h)) (Anderson-accelerated, warm-started from the previous
    /// hand); if that does not settle, the straight hand (h = f, a two-bone solve with fore
    /// L₁ + L₂) when it gets closer to p.
    fn solve_hand(&self, p: DVec3, h_want: DVec3, prev: Option<&ArmPose>) -> (Arm, DVec3) {
        let step = |h: DVec3| {
            let arm = self.solve_arm(p - self.l[2] * h, prev, h_want);
            (clamp_cone(h_want, arm.f, self.wrist_cone, arm.b.cross(arm.f)), arm)
        };
        let (g0, arm0) = step(h_want);
        if g0 == h_want {
            return (arm0, h_want);
        }
        let mut h = prev.and_then(|q| (q.tip - q.wrist).try_normalize()).unwrap_or(h_want);
        let (mut gh, mut arm) = if h == h_want { (g0, arm0) } else { step(h) };
        let mut best = (f64::INFINITY, h, arm);
        let mut last: Option<(DVec3, DVec3)> = None;
        let mut stalled = 0;
        for _ in 0..WRIST_PASSES {
            let r = gh - h;
            stalled = if r.length() < 0.5 * best.0 { 0 } else { stalled + 1 };
            if r.length() < best.0 {
                best = (r.length(), h, arm);
            }
            if r.length() <= 1e-15 || stalled == 4 {
                break;
            }
            let next = match last {
                Some((h0, g0)) => {
                    let dr = r - (g0 - h0);
                    let den = dr.length_squared();
                    if den > 0.0 {
                        gh - r.dot(dr) / den * (gh - g0)
                    } else {
                        gh
                    }
                }
                None => gh,
            };
            last = Some((h, gh));
            h = next.try_normalize().unwrap_or(gh);
            (gh, arm) = step(h);
        }
        let (res, h, arm) = best;
        let h = clamp_cone(h, arm.f, self.wrist_cone, arm.b.cross(arm.f));
        if res > 1e-12 {
            let tip = |a: &Arm, h: DVec3| self.s + self.l[0] * a.u + self.l[1] * a.f + self.l[2] * h;
            let [l0, l1, l2] = self.l;
            let straight =
                Rig { l: [l0, l1 + l2, 0.0], reach: reach_range([l0, l1 + l2, 0.0], self.phi), ..*self };
            let s_arm = straight.solve_arm(p, prev, h_want);
            if tip(&s_arm, s_arm.f).distance(p) < tip(&arm, h).distance(p) {
                return (s_arm, s_arm.f);
            }
        }
        (arm, h)
    }

    /// Shoulder and elbow for the wrist target `wt`, within the elbow and shoulder limits; when
    /// wt = S the axis is the previous one, else `fallback`.
    fn solve_arm(&self, wt: DVec3, prev: Option<&ArmPose>, fallback: DVec3) -> Arm {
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
        let (mut n, _) = self.bend_direction(a, prev);
        let (ca, sa) = (alpha.cos(), alpha.sin());
        let u = a * ca + n * sa;
        if angle(u, self.r) <= self.shoulder_cone {
            return Arm::new(u, n.cross(a), phi);
        }
        // Turn the swivel ψ about a: u·r = A + B·cos(ψ − ψr) must reach cos(cone).
        let m = a.cross(n);
        let (cn, cm) = (n.dot(self.r), m.dot(self.r));
        let (big_a, big_b, cos_c) = (ca * a.dot(self.r), sa * cn.hypot(cm), self.shoulder_cone.cos());
        let psi_r = cm.atan2(cn);
        if big_b > 1e-12 && big_a + big_b >= cos_c {
            let spread = (((cos_c - big_a) / big_b).clamp(-1.0, 1.0).acos() - 1e-12).max(0.0);
            let (lo, hi) = (wrap(psi_r - spread), wrap(psi_r + spread));
            let psi = if lo.abs() <= hi.abs() { lo } else { hi };
            let nn = n * psi.cos() + m * psi.sin();
            let u = a * ca + nn * sa;
            if angle(u, self.r) <= self.shoulder_cone {
                return Arm::new(u, nn.cross(a), phi);
            }
        }
        // Infeasible: the upper arm closest to r, clamped onto the cone; aim the forearm at wt.
        if big_b > 1e-12 {
            n = n * psi_r.cos() + m * psi_r.sin();
        }
        let side = perp_unit(a * ca + n * sa, self.r).unwrap_or(self.n0);
        let u = clamp_cone(a * ca + n * sa, self.r, self.shoulder_cone, side);
        let g = wt - (self.s + l0 * u);
        let b_pref = n.cross(a);
        let (b, phi) = match u.cross(g).try_normalize() {
            Some(b) if u.cross(g).length() > 1e-12 * g.length() => (b, angle(u, g)),
            _ if g.dot(u) < 0.0 => (b_pref, PI),
            _ => (b_pref, 0.0),
        };
        Arm::new(u, b, phi.clamp(self.phi[0], self.phi[1]))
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

/// [d(φ_max), d(φ_min)] with d(φ)² = (L₀ + L₁)² − 4L₀L₁·sin²(φ/2) = L₀² + L₁² + 2L₀L₁·cos φ.
fn reach_range(l: [f64; 3], phi: [f64; 2]) -> [f64; 2] {
    let d = |phi: f64| {
        let h = (0.5 * phi).sin();
        ((l[0] + l[1]).powi(2) - 4.0 * l[0] * l[1] * h * h).max(0.0).sqrt()
    };
    [d(phi[1]), d(phi[0])]
}

fn rest_axis(cfg: &ArmConfig) -> DVec3 {
    cfg.rest_dir.try_normalize().unwrap_or(DVec3::X)
}

fn seg_lengths(cfg: &ArmConfig) -> [f64; 3] {
    cfg.lengths.map(|x| if x.is_finite() && x > 0.0 { x } else { 0.0 })
}

fn unit_quat(q: DQuat) -> DQuat {
    let len = q.length();
    if len.is_finite() && len > 0.0 {
        q / len
    } else {
        DQuat::IDENTITY
    }
}

/// ∠(u, v) in [0, π], accurate near 0 and π.
fn angle(u: DVec3, v: DVec3) -> f64 {
    u.cross(v).length().atan2(u.dot(v))
}

/// Signed angle from `from` to `to` about `axis` (both ⟂ axis).
fn signed_angle(from: DVec3, to: DVec3, axis: DVec3) -> f64 {
    axis.dot(from.cross(to)).atan2(from.dot(to))
}

fn wrap(x: f64) -> f64 {
    (x + PI).rem_euclid(2.0 * PI) - PI
}

/// unit(v − axis·(axis·v)), if it exists.
fn perp_unit(v: DVec3, axis: DVec3) -> Option<DVec3> {
    let p = v - axis * axis.dot(v);
    if p.length() > 1e-12 * v.length() {
        p.try_normalize()
    } else {
        None
    }
}

/// `v` turned toward `axis` until ∠(v, axis) ≤ max (toward `side` when v ∥ −axis).
fn clamp_cone(v: DVec3, axis: DVec3, max: f64, side: DVec3) -> DVec3 {
    if angle(v, axis) <= max {
        return v;
    }
    let perp =
        perp_unit(v, axis).or_else(|| perp_unit(side, axis)).unwrap_or_else(|| axis.any_orthonormal_vector());
    axis * max.cos() + perp * max.sin()
}

// ---- JSON helpers ----

fn object<'a>(v: &'a Value, path: &str, keys: &[&str]) -> Result<&'a Map<String, Value>, String> {
    let obj = v.as_object().ok_or_else(|| format!("{path}: expected an object, got {}", show(v)))?;
    match obj.keys().find(|k| !keys.contains(&k.as_str())) {
        Some(k) => Err(format!("{path}: unknown key '{}'", clip(k, 40))),
        None => Ok(obj),
    }
}

fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(Value::as_f64).collect()
}

fn vec3(v: &Value, path: &str) -> Result<DVec3, String> {
    match numbers(v).as_deref() {
        Some(&[x, y, z]) if x.is_finite() && y.is_finite() && z.is_finite() => Ok(DVec3::new(x, y, z)),
        _ => Err(format!("{path}: expected 3 finite numbers [x, y, z], got {}", show(v))),
    }
}

fn direction(v: &Value, path: &str) -> Result<DVec3, String> {
    let d = vec3(v, path)?;
    if d == DVec3::ZERO {
        return Err(format!("{path}: must be a non-zero direction, got [0, 0, 0]"));
    }
    Ok(d)
}

/// A short one-line rendering of a JSON value for error messages.
fn show(v: &Value) -> String {
    fn go(v: &Value, depth: usize) -> String {
        match v {
            Value::Array(a) if depth < 3 => {
                let items: Vec<String> = a.iter().take(8).map(|x| go(x, depth + 1)).collect();
                format!("[{}{}]", items.join(", "), if a.len() > 8 { ", …" } else { "" })
            }
            Value::Array(_) => "[…]".into(),
            Value::Object(m) => format!("an object with {} keys", m.len()),
            Value::String(s) => format!("{:?}", clip(s, 40)),
            other => other.to_string(),
        }
    }
    clip(&go(v, 0), 120)
}

fn clip(s: &str, n: usize) -> String {
    match s.char_indices().nth(n) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    /// splitmix64: deterministic random numbers for the exhaustive tests.
    struct Rng(u64);

    impl Rng {
        fn f(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.f()
        }
        fn unit(&mut self) -> DVec3 {
            loop {
                let v = DVec3::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0));
                if (0.1..=1.0).contains(&v.length()) {
                    return v.normalize();
                }
            }
        }
    }

    fn wide(mut cfg: ArmConfig) -> ArmConfig {
        cfg.limits = Limits { elbow: [0.0, 180.0], shoulder_cone: 180.0, wrist_cone: 180.0 };
        cfg
    }

    fn target(p: DVec3, k: DVec3) -> Target {
        Target { p, k, c: DVec3::ZERO }
    }

    fn quat_angle(q: DQuat) -> f64 {
        2.0 * q.xyz().length().atan2(q.w.abs())
    }

    /// Upper arm, forearm and hand directions measured from the joint positions.
    fn dirs(p: &ArmPose) -> [DVec3; 3] {
        [p.elbow - p.shoulder, p.wrist - p.elbow, p.tip - p.wrist].map(|v| v.normalize_or_zero())
    }

    /// Every limit, measured on the positions (degrees, tolerance 1e-9°).
    fn check_limits(cfg: &ArmConfig, p: &ArmPose) -> Result<(), String> {
        let [u, f, h] = dirs(p);
        let (flex, sh, wr) =
            (angle(u, f).to_degrees(), angle(u, rest_axis(cfg)).to_degrees(), angle(f, h).to_degrees());
        let [lo, hi] = cfg.limits.elbow;
        let tol = 1e-9;
        let all = [p.shoulder, p.elbow, p.wrist, p.tip];
        if !all.iter().all(|v| v.is_finite()) || !p.swivel.is_finite() || p.distance.is_nan() {
            return Err(format!("non-finite pose {p:?}"));
        }
        if flex < lo - tol || flex > hi + tol || (flex - p.elbow_flexion_deg).abs() > 1e-6 {
            return Err(format!("elbow {flex} (reported {}) outside [{lo}, {hi}]", p.elbow_flexion_deg));
        }
        if sh > cfg.limits.shoulder_cone + tol {
            return Err(format!("shoulder {sh} > {}", cfg.limits.shoulder_cone));
        }
        if wr > cfg.limits.wrist_cone + tol {
            return Err(format!("wrist {wr} > {}", cfg.limits.wrist_cone));
        }
        Ok(())
    }

    fn fk_error(cfg: &ArmConfig, p: &ArmPose) -> f64 {
        let f = fk(cfg, &p.rotations);
        [p.shoulder, p.elbow, p.wrist, p.tip].iter().zip(f).map(|(a, b)| a.distance(b)).fold(0.0, f64::max)
    }

    static MAX_FK_ERR: AtomicU64 = AtomicU64::new(0);

    proptest! {
        #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]
        /// fk(solve(t).rotations) = joint positions and tip = p (within 1e-9) for reachable targets.
        #[test]
        fn fk_reproduces_pose_and_reaches_target(
            l in prop::array::uniform3(0.3f64..2.0), wdir in prop::array::uniform3(-1f64..1.0),
            frac in 0.01f64..0.99, k in prop::array::uniform3(-1f64..1.0), c in prop::array::uniform3(-2f64..2.0),
            mode in 0usize..3, pole in prop::array::uniform3(-1f64..1.0), base in prop::array::uniform3(-5f64..5.0),
            rest in prop::array::uniform3(-1f64..1.0), hand_dir in prop::array::uniform3(-1f64..1.0),
        ) {
            let (wdir, k, c) = (DVec3::from(wdir), DVec3::from(k), DVec3::from(c));
            prop_assume!(wdir.length() > 0.1 && k.length() > 0.1 && DVec3::from(pole).length() > 0.1);
            prop_assume!(DVec3::from(rest).length() > 0.1 && DVec3::from(hand_dir).length() > 0.1);
            let mut cfg = wide(ArmConfig::new(DVec3::from(base), [l[0], l[1], l[2] * 0.5]));
            cfg.pole = DVec3::from(pole);
            cfg.rest_dir = DVec3::from(rest);
            cfg.hand_dir = DVec3::from(hand_dir);
            cfg.hand = [HandMode::Tangent, HandMode::Fixed, HandMode::Frenet][mode];
            // The hand direction as documented, computed independently of the solver.
            let h = match cfg.hand {
                HandMode::Tangent => k.normalize(),
                HandMode::Fixed => cfg.hand_dir.normalize(),
                HandMode::Frenet => (k.normalize() + cfg.lengths[2] * c).normalize(),
            };
            prop_assume!(h.is_finite());
            let [l0, l1, l2] = cfg.lengths;
            let d = (l0 - l1).abs() + frac * (l0 + l1 - (l0 - l1).abs());
            let p = cfg.base + wdir.normalize() * d + l2 * h;
            let pose = solve(&cfg, &Target { p, k, c }, None);
            let err = fk_error(&cfg, &pose).max(pose.tip.distance(p));
            if err > f64::from_bits(MAX_FK_ERR.fetch_max(err.to_bits(), Ordering::Relaxed)) {
                eprintln!("max FK/tip error so far: {err:e}");
            }
            prop_assert!(err < 1e-9, "error {err}");
            prop_assert!(pose.reached && pose.distance < 1e-9);
            prop_assert!((pose.tip - pose.wrist).normalize().distance(h) < 1e-9);
            for j in 0..3 {
                let back = euler_to_quat(pose.euler_deg[j]);
                prop_assert!(quat_angle(back * pose.rotations[j].inverse()) < 1e-9);
            }
        }
    }

    #[test]
    fn euler_is_rz_rx_ry_and_round_trips() {
        let mut rng = Rng(7);
        let mut cases: Vec<[f64; 3]> = (0..2000)
            .map(|_| [rng.range(-180.0, 180.0), rng.range(-90.0, 90.0), rng.range(-180.0, 180.0)])
            .collect();
        cases.extend([[30.0, 90.0, 20.0], [-75.0, -90.0, 110.0], [0.0, 0.0, 0.0], [180.0, 45.0, -180.0]]);
        for e in cases {
            let [z, x, y] = e.map(f64::to_radians);
            let m = DMat3::from_rotation_z(z) * DMat3::from_rotation_x(x) * DMat3::from_rotation_y(y);
            let q = euler_to_quat(e);
            assert!(quat_angle(q * DQuat::from_mat3(&m).inverse()) < 1e-12);
            let back = euler_to_quat(quat_to_euler(q));
            assert!(quat_angle(back * q.inverse()) < 1e-12, "{e:?} -> {:?}", quat_to_euler(q));
            if x.abs() < 89f64.to_radians() && z.abs() < PI - 1e-9 && y.abs() < PI - 1e-9 {
                let r = quat_to_euler(q);
                assert!((0..3).all(|i| (r[i] - e[i]).abs() < 1e-9), "{e:?} -> {r:?}");
            }
        }
    }

    #[test]
    fn straight_rest_target_gives_identity_rotations() {
        let cfg = ArmConfig::new(DVec3::new(1.0, 2.0, 3.0), [1.0, 0.8, 0.3]);
        let pose = solve(&cfg, &target(cfg.base + DVec3::X * 2.1, DVec3::X), None);
        assert!(pose.reached && pose.elbow_flexion_deg.abs() < 1e-9 && pose.swivel.abs() < 1e-12);
        for q in pose.rotations {
            assert!(quat_angle(q) < 1e-9, "{q:?}");
        }
        // A straight arm keeps the pole-defined bend plane: bend axis = n × a = (−z) × x = −y.
        let pose = solve(&cfg, &target(cfg.base + DVec3::Y * 3.0, DVec3::Y), None);
        assert!(pose.elbow_flexion_deg.abs() < 1e-9);
        let b = pose.rotations[0] * Rig::new(&cfg).b0;
        assert!(b.distance(DVec3::X) < 1e-12, "{b}");
    }

    /// Sweep the tip along the line (x, y_off, −1.5), x ∈ [−1, 1], hand fixed along −z, so the
    /// wrist runs along (x, y_off, −1.2) and crosses the shoulder→pole axis (0, 0, −t) when
    /// y_off = 0. Per frame, δ = the shoulder→wrist axis' angular step; returns the maxima of
    /// [joint rotation / δ, joint rotation (rad), bend-direction turn / δ, bend turn (rad)].
    fn sweep(y_off: f64, guard: bool) -> [f64; 4] {
        let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.3]);
        cfg.hand = HandMode::Fixed;
        cfg.hand_dir = -DVec3::Z;
        let b0 = Rig::new(&cfg).b0;
        let targets: Vec<Target> =
            (0..=2000).map(|i| target(DVec3::new(-1.0 + 0.001 * i as f64, y_off, -1.5), DVec3::X)).collect();
        let poses: Vec<ArmPose> = if guard {
            solve_sequence(&cfg, &targets)
        } else {
            targets.iter().map(|t| solve(&cfg, t, None)).collect()
        };
        let axis = |p: &ArmPose| (p.wrist - p.shoulder).normalize();
        let bend = |p: &ArmPose| axis(p).cross(p.rotations[0] * b0).normalize();
        let mut max = [0.0f64; 4];
        for w in poses.windows(2) {
            assert!(w[1].reached && check_limits(&cfg, &w[1]).is_ok());
            let delta = angle(axis(&w[0]), axis(&w[1]));
            let joint = (0..3)
                .map(|j| quat_angle(w[1].rotations[j] * w[0].rotations[j].inverse()))
                .fold(0.0, f64::max);
            let turn = angle(bend(&w[0]), bend(&w[1]));
            for (m, x) in max.iter_mut().zip([joint / delta, joint, turn / delta, turn]) {
                *m = m.max(x);
            }
        }
        max
    }

    #[test]
    fn pole_sweep_never_flips_and_rotations_stay_bounded() {
        for y_off in [0.0, 1e-4, 0.01, 0.05] {
            let [rot, rot_abs, turn, turn_abs] = sweep(y_off, true);
            eprintln!(
                "pole sweep y_off {y_off}: max joint rotation {rot:.3}·δ ({rot_abs:.2e} rad), \
                 bend turn {turn:.3}·δ ({turn_abs:.2e} rad)"
            );
            // The swivel turns at most 4δ and the axis moves δ: the bend direction turns ≤ 5δ.
            assert!(turn <= SWIVEL_RATE + 1.0 + 1e-6, "bend turned {turn}·δ");
            // A joint: the axis' δ plus the swivel's 4δ plus the change of the shoulder angle α.
            assert!(rot <= 6.0, "joint rotated {rot}·δ");
        }
        // Without the previous frame the elbow flips to the other side at the crossing.
        for y_off in [0.0, 1e-4] {
            let [.., flip] = sweep(y_off, false);
            eprintln!("pole sweep y_off {y_off} without prev: bend turn {flip:.3} rad in one frame");
            assert!(flip > 1.0, "no flip without the guard: {flip}");
        }
    }

    #[test]
    fn far_and_near_targets_are_clamped_with_closed_form_distance() {
        let mut rng = Rng(3);
        for i in 0..200 {
            let dir = rng.unit();
            let mut cfg = ArmConfig::new(DVec3::new(0.5, -1.0, 2.0), [1.0, 0.8, 0.3]);
            if i % 2 == 0 {
                cfg.hand = HandMode::Fixed;
                cfg.hand_dir = dir * 2.0;
            }
            let dist = rng.range(2.2, 10.0);
            let pose = solve(&cfg, &target(cfg.base + dir * dist, dir), None);
            assert!(!pose.reached);
            assert!((pose.distance - (dist - 2.1)).abs() < 1e-12, "{} vs {}", pose.distance, dist - 2.1);
            assert!(pose.tip.distance(cfg.base + dir * 2.1) < 1e-12);
        }
        // Near: the default elbow max 150° gives min reach d = 2·sin 15° for equal segments; the
        // hand along the line puts the tip at d + 0.3 along it.
        let dmin = 2.0 * 15f64.to_radians().sin();
        for i in 0..200 {
            let dir = rng.unit();
            let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.3]);
            cfg.hand = HandMode::Fixed;
            cfg.hand_dir = dir;
            let dist = if i == 0 { 0.3 } else { rng.range(0.3, dmin + 0.3 - 1e-3) };
            let pose = solve(&cfg, &target(dir * dist, DVec3::ZERO), None);
            assert!(!pose.reached && check_limits(&cfg, &pose).is_ok());
            assert!((pose.distance - (dmin + 0.3 - dist)).abs() < 1e-12, "{i} {dist} {}", pose.distance);
            assert!((pose.elbow_flexion_deg - 150.0).abs() < 1e-9);
        }
    }

    #[test]
    fn limits_hold_on_random_targets() {
        let mut rng = Rng(11);
        let (mut reached, mut total) = (0, 0);
        for case in 0..300 {
            let mut cfg =
                ArmConfig::new(rng.unit() * rng.range(0.0, 3.0), [0.0; 3].map(|_| rng.range(0.1, 2.0)));
            let lo = if rng.f() < 0.3 { 0.0 } else { rng.range(0.0, 60.0) };
            cfg.limits = Limits {
                elbow: [lo, rng.range(lo, 180.0)],
                shoulder_cone: if rng.f() < 0.2 { 180.0 } else { rng.range(0.0, 180.0) },
                wrist_cone: rng.range(0.0, 180.0),
            };
            cfg.pole_is_point = case % 5 == 0;
            cfg.pole = rng.unit() * rng.range(0.5, 4.0);
            cfg.hand = [HandMode::Tangent, HandMode::Fixed, HandMode::Frenet][case % 3];
            cfg.hand_dir = rng.unit();
            cfg.rest_dir = rng.unit();
            cfg.soft = if case % 4 == 0 { rng.range(0.0, 0.5) } else { 0.0 };
            let reach = cfg.lengths.iter().sum::<f64>();
            let mut prev: Option<ArmPose> = None;
            let mut p = cfg.base + rng.unit() * reach;
            for step in 0..20 {
                p = if case % 2 == 0 {
                    p + rng.unit() * 0.05 * reach
                } else {
                    cfg.base + rng.unit() * rng.range(0.0, 1.5) * reach
                };
                let k = if step % 7 == 3 { DVec3::ZERO } else { rng.unit() };
                let t = Target { p, k, c: rng.unit() * rng.range(0.0, 3.0) };
                let pose = solve(&cfg, &t, prev.as_ref());
                if let Err(e) = check_limits(&cfg, &pose) {
                    panic!("case {case} step {step}: {e}\n{cfg:?}\n{t:?}");
                }
                assert!(fk_error(&cfg, &pose) < 1e-9);
                assert!((pose.distance - pose.tip.distance(p)).abs() < 1e-12);
                assert_eq!(pose.reached, pose.distance <= 1e-9 * reach);
                reached += pose.reached as usize;
                total += 1;
                prev = Some(pose);
            }
        }
        eprintln!("limits: {reached} of {total} random targets reached");
        assert!(reached > 100 && reached < total);
    }

    #[test]
    fn soft_reach_has_no_pop() {
        let run = |soft: f64| {
            let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.2]);
            cfg.hand = HandMode::Fixed;
            cfg.hand_dir = DVec3::X;
            cfg.soft = soft;
            let xs: Vec<f64> = (0..=12000).map(|i| 1.4 + 1e-4 * i as f64).collect();
            let poses = solve_sequence(
                &cfg,
                &xs.iter().map(|&x| target(DVec3::new(x, 0.0, 0.0), DVec3::X)).collect::<Vec<_>>(),
            );
            let rate = poses
                .windows(2)
                .map(|w| (w[1].elbow_flexion_deg - w[0].elbow_flexion_deg).abs().to_radians() / 1e-4)
                .fold(0.0, f64::max);
            (xs, poses, rate)
        };
        let (_, _, hard) = run(0.0);
        let (xs, poses, soft) = run(0.2);
        eprintln!("max |dφ/dd|: hard {hard:.1} rad/unit, soft 0.2 {soft:.3} rad/unit");
        // d_soft = 1.6: dφ/dd there = d/(L₀L₁ sin φ) = 1.6/0.96 ≈ 1.67, and it only decreases beyond.
        assert!(soft < 1.7 && hard > 50.0);
        for (x, p) in xs.iter().zip(&poses) {
            let wrist = x - 0.2;
            assert_eq!(p.reached, wrist <= 1.6, "x {x}");
            assert!(p.elbow_flexion_deg > 0.0 && p.wrist.x < 2.0);
        }
    }

    #[test]
    fn auto_reaches_every_point() {
        let mut rng = Rng(5);
        let helix: Vec<DVec3> = (0..500)
            .map(|i| {
                let t = i as f64 * 0.05;
                DVec3::new(t.cos() * 3.0, t.sin() * 3.0, 0.2 * t) + DVec3::new(10.0, -4.0, 7.0)
            })
            .collect();
        let cloud: Vec<DVec3> = (0..500).map(|_| rng.unit() * rng.range(0.0, 0.01)).collect();
        for pts in [helix, cloud, vec![DVec3::ONE], vec![DVec3::ONE; 3]] {
            let cfg = ArmConfig::auto(&pts);
            assert!(ArmConfig::from_json(&cfg.to_json()).as_ref() == Ok(&cfg));
            let n = pts.len();
            let targets: Vec<Target> = (0..n)
                .map(|i| {
                    let k = (pts[(i + 1).min(n - 1)] - pts[i.saturating_sub(1)]).normalize_or_zero();
                    target(pts[i], k)
                })
                .collect();
            for pose in solve_sequence(&cfg, &targets) {
                assert!(pose.reached, "{pose:?}");
            }
            for p in &pts {
                assert!(solve(&cfg, &target(*p, rng.unit()), None).reached);
            }
        }
        assert!(ArmConfig::auto(&[]).lengths[0] > 0.0);
    }

    #[test]
    fn degenerate_inputs_stay_finite() {
        let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.5]);
        cfg.limits.elbow = [0.0, 180.0];
        let bad = DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 0.0);
        let junk = ArmPose { rotations: [bad; 3], ..solve(&cfg, &target(DVec3::X, DVec3::X), None) };
        for t in [
            target(DVec3::ZERO, DVec3::ZERO),
            target(DVec3::ZERO, DVec3::X),
            target(DVec3::new(0.5, 0.0, 0.0), DVec3::X),
            target(DVec3::new(0.0, 0.0, -1.0), DVec3::ZERO),
            target(DVec3::splat(f64::NAN), DVec3::X),
            Target { p: DVec3::X, k: DVec3::splat(f64::INFINITY), c: DVec3::splat(f64::NAN) },
        ] {
            for prev in [None, Some(&junk)] {
                for mode in [HandMode::Tangent, HandMode::Frenet] {
                    let pose = solve(&ArmConfig { hand: mode, ..cfg.clone() }, &t, prev);
                    check_limits(&cfg, &pose).unwrap();
                    assert!(pose.rotations.iter().all(|q| q.is_finite()) && fk_error(&cfg, &pose) < 1e-9);
                }
            }
        }
        assert!(fk(&cfg, &[bad, DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0), DQuat::IDENTITY])
            .iter()
            .all(|v| v.is_finite()));
        let mut broken = cfg.clone();
        broken.lengths = [0.0, f64::NAN, -1.0];
        broken.pole = DVec3::ZERO;
        broken.rest_dir = DVec3::splat(f64::NAN);
        broken.limits = Limits { elbow: [f64::NAN, -5.0], shoulder_cone: f64::NAN, wrist_cone: 400.0 };
        let pose = solve(&broken, &target(DVec3::ONE, DVec3::X), None);
        assert!(pose.tip.is_finite() && pose.distance.is_finite() && !pose.reached);
    }

    #[test]
    fn from_json_reads_defaults_and_reports_errors() {
        let cfg = ArmConfig::from_json(&json!({"base": [0, 1, 2], "lengths": [1, 0.8, 0.2]})).unwrap();
        assert_eq!(cfg, ArmConfig::new(DVec3::new(0.0, 1.0, 2.0), [1.0, 0.8, 0.2]));
        let full = json!({"base": [0, 0, 0], "lengths": [1, 1, 0.3], "pole": [1, 2, 3], "pole_is_point": true,
            "hand": "fixed", "hand_dir": [0, 1, 0], "limits": {"elbow": [10, 120], "shoulder_cone": 90, "wrist_cone": 45},
            "soft": 0.25, "rest_dir": [0, -1, 0]});
        let cfg = ArmConfig::from_json(&full).unwrap();
        assert_eq!(ArmConfig::from_json(&cfg.to_json()), Ok(cfg.clone()));
        assert_eq!((cfg.hand, cfg.limits.elbow, cfg.soft), (HandMode::Fixed, [10.0, 120.0], 0.25));
        let err = |v: Value| ArmConfig::from_json(&v).unwrap_err();
        let cases = [
            (
                json!({"base": [0, 0, 0], "lengths": [1, -2, 0.3]}),
                "arm.lengths: expected 3 positive numbers, got [1, -2, 0.3]",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 2, 0]}),
                "arm.lengths: expected 3 positive numbers, got [1, 2, 0]",
            ),
            (json!({"base": [0, 0, 0], "lenghts": [1, 2, 3]}), "arm: unknown key 'lenghts'"),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbow": [40, 10]}}),
                "arm.limits.elbow: min 40 is greater than max 10",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbow": [-5, 10]}}),
                "arm.limits.elbow: must lie within [0, 180] degrees, got [-5, 10]",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbw": [0, 10]}}),
                "arm.limits: unknown key 'elbw'",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"wrist_cone": 200}}),
                "arm.limits.wrist_cone: must be between 0 and 180 degrees, got 200",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"shoulder_cone": "x"}}),
                r#"arm.limits.shoulder_cone: expected a number of degrees, got "x""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "soft": 2}),
                "arm.soft: must be between 0 and 1, got 2",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "soft": true}),
                "arm.soft: expected a number, got true",
            ),
            (
                json!({"base": [0, 0], "lengths": [1, 1, 1]}),
                "arm.base: expected 3 finite numbers [x, y, z], got [0, 0]",
            ),
            (json!({"lengths": [1, 1, 1]}), "arm.base: missing, expected [x, y, z]"),
            (json!({"base": [0, 0, 0]}), "arm.lengths: missing, expected [upper, fore, hand]"),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "fixed"}),
                r#"arm.hand_dir: required when arm.hand is "fixed""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand_dir": [1, 0, 0]}),
                r#"arm.hand_dir: only allowed when arm.hand is "fixed""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "fixed", "hand_dir": [0, 0, 0]}),
                "arm.hand_dir: must be a non-zero direction, got [0, 0, 0]",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "tangnet"}),
                r#"arm.hand: expected "tangent", "fixed" or "frenet", got "tangnet""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "pole": [0, 0, 0]}),
                "arm.pole: must be a non-zero direction, got [0, 0, 0]",
            ),
            (
                json!({"base": [1, 2, 3], "lengths": [1, 1, 1], "pole": [1, 2, 3], "pole_is_point": true}),
                "arm.pole: the pole point coincides with arm.base",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "pole_is_point": 1}),
                "arm.pole_is_point: expected true or false, got 1",
            ),
            (json!([1, 2]), "arm: expected an object, got [1, 2]"),
        ];
        for (v, want) in cases {
            assert_eq!(err(v), want);
        }
        // Never panics, always one line, whatever the value at whatever key.
        let mut deep = json!(1);
        for _ in 0..100 {
            deep = json!([deep]);
        }
        let weird = [
            json!(null),
            json!(true),
            json!("a\nb"),
            json!({"x": 1}),
            json!([]),
            json!([1e300, -1e300, 1]),
            deep,
            json!(-0.0),
            json!(u64::MAX),
        ];
        for key in [
            "base",
            "lengths",
            "pole",
            "pole_is_point",
            "hand",
            "hand_dir",
            "limits",
            "soft",
            "rest_dir",
            "zz",
        ] {
            for w in &weird {
                let mut v =
                    json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "fixed", "hand_dir": [1, 0, 0]});
                v[key] = w.clone();
                if let Err(e) = ArmConfig::from_json(&v) {
                    assert!(!e.contains('\n') && e.starts_with("arm"), "{e}");
                }
                let mut v = json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {}});
                v["limits"][key] = w.clone();
                let _ = ArmConfig::from_json(&v);
            }
        }
    }

    /// `cargo test --release -- --ignored --nocapture ik_timing`
    #[test]
    #[ignore]
    fn ik_timing() {
        let pts: Vec<DVec3> = (0..1000)
            .map(|i| {
                let t = i as f64 * 0.01;
                DVec3::new((3.0 * t).cos(), (2.0 * t).sin(), (5.0 * t).sin() * 0.5)
            })
            .collect();
        let targets: Vec<Target> = pts
            .windows(2)
            .map(|w| Target { p: w[0], k: (w[1] - w[0]).normalize(), c: DVec3::ZERO })
            .collect();
        for (name, mut cfg) in [("auto", ArmConfig::auto(&pts)), ("limited", ArmConfig::auto(&pts))] {
            if name == "limited" {
                cfg.limits = Limits { elbow: [20.0, 120.0], shoulder_cone: 40.0, wrist_cone: 30.0 };
            }
            let reps = 300;
            let start = std::time::Instant::now();
            let mut acc = 0.0;
            for _ in 0..reps {
                acc += solve_sequence(&cfg, &targets).iter().map(|p| p.distance).sum::<f64>();
            }
            let ns = start.elapsed().as_nanos() as f64 / (reps * targets.len()) as f64;
            eprintln!("IK {name}: {ns:.0} ns per frame (checksum {acc:.3})");
        }
    }
}
