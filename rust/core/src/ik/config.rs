//! The arm's configuration (the paper's `MArm`, section 2.4): where the shoulder is, how long the
//! segments are, how the elbow and hand are aimed and how far each joint may turn; the automatic
//! placement for scenes without `arm`; and the one statement of what a valid configuration is
//! ([`ArmConfig::validate`], whose per-field checks the scene parser shares).

use crate::Error;
use glam::DVec3;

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
///
/// # Invariant
/// The solver ([`crate::ik::solve`], [`crate::ik::fk`], [`ArmConfig::rest_offsets`]) uses the
/// fields as they are, without repairing them, so a configuration must be valid, which is what
/// [`ArmConfig::validate`] checks:
/// - `base` is finite; every length is finite and > 0;
/// - `pole` is finite; as a direction it is non-zero, as a point (`pole_is_point`) it differs
///   from `base` and `pole − base` is finite;
/// - `rest_dir`, and `hand_dir` when the hand is `Fixed`, are finite and normalisable (non-zero);
/// - `soft` ∈ [0, 1]; 0 ≤ `limits.elbow[0]` ≤ `limits.elbow[1]` ≤ 180; both cones ∈ [0, 180].
///
/// Every configuration the crate makes is valid: the scene's `arm` (parsed by
/// `ArmConfig::from_json`, which rejects what breaks the invariant), [`ArmConfig::auto`], and
/// [`ArmConfig::new`] when `base` is finite and the lengths positive. The fields are public, so a
/// configuration edited by hand may break it; [`crate::ik::solve`] then returns an unreached,
/// collapsed pose instead of NaN (see there).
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

/// Points farther than this from the origin (in any coordinate) are ignored by
/// [`ArmConfig::auto`], so that its sums cannot overflow.
const AUTO_MAX_COORD: f64 = 1e300;

impl ArmConfig {
    /// An arm at `base` with the given lengths and every other field at its default. Valid when
    /// `base` is finite and the lengths are finite and positive.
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

    /// An arm that reaches the whole sampled path, for scenes without `arm`. With C the centroid of
    /// the finite points with coordinates within ±1e300 (others are ignored) and R = max |pᵢ − C|
    /// (1 when all points coincide or there are none):
    /// rest_dir = +x, base = C − 3R·x̂, upper = fore = L = max |pᵢ − base| / 1.6, hand = 0.2·L,
    /// hand "tangent", limits elbow [0, 150], shoulder_cone 180 and wrist_cone 180 (the tangent may
    /// point anywhere), other fields default. Since 2R ≤ |pᵢ − base| ≤ 4R, every wrist target lies
    /// within [0.6·L, 1.8·L] ⊂ [1.1·min_reach, 0.9·max_reach] (min_reach = 2L·sin 15°,
    /// max_reach = 2L), whatever the hand direction: every point is reached. The result is always
    /// valid (see the invariant on [`ArmConfig`]): the bound on the coordinates keeps C, R, base
    /// and L finite, and R ≥ 1e-12 keeps L positive.
    pub fn auto(points: &[DVec3]) -> ArmConfig {
        let pts: Vec<DVec3> = points
            .iter()
            .copied()
            .filter(|p| p.is_finite() && p.abs().max_element() <= AUTO_MAX_COORD)
            .collect();
        let c = if pts.is_empty() { DVec3::ZERO } else { pts.iter().sum::<DVec3>() / pts.len() as f64 };
        let r = pts.iter().map(|p| p.distance(c)).fold(0.0, f64::max);
        let r = if r > 1e-12 * (1.0 + c.abs().max_element()) && r.is_finite() { r } else { 1.0 };
        let base = c - 3.0 * r * DVec3::X;
        let l = pts.iter().map(|p| p.distance(base)).fold(4.0 * r, f64::max) / 1.6;
        let mut cfg = ArmConfig::new(base, [l, l, 0.2 * l]);
        cfg.limits.wrist_cone = 180.0;
        cfg
    }

    /// The segment vectors of the rest pose, rest_dir·length (the BVH OFFSETs). `self` must be
    /// valid.
    pub fn rest_offsets(&self) -> [DVec3; 3] {
        let r = rest_axis(self);
        self.lengths.map(|l| r * l)
    }

    /// Check the invariant documented on [`ArmConfig`]. The error names the first offending
    /// field by its path in the scene file (`arm.lengths`, `arm.limits.elbow`, …), with the same
    /// message the scene parser gives for that value.
    pub fn validate(&self) -> Result<(), Error> {
        check::point("arm.base", self.base)?;
        check::lengths(self.lengths)?;
        check::pole(self.pole, self.pole_is_point, self.base)?;
        if self.hand == HandMode::Fixed {
            check::direction("arm.hand_dir", self.hand_dir)?;
        }
        check::direction("arm.rest_dir", self.rest_dir)?;
        check::soft(self.soft)?;
        check::elbow(self.limits.elbow)?;
        check::cone("shoulder_cone", self.limits.shoulder_cone)?;
        check::cone("wrist_cone", self.limits.wrist_cone)
    }
}

/// unit(rest_dir) (`cfg` valid, so it exists).
pub(super) fn rest_axis(cfg: &ArmConfig) -> DVec3 {
    cfg.rest_dir.normalize()
}

/// The per-field checks of the invariant, shared by [`ArmConfig::validate`] and the scene's
/// `arm` parser, so that a value is judged, and its error worded, in one place.
pub(crate) mod check {
    use crate::Error;
    use glam::DVec3;

    /// A number as JSON writes it, without a trailing ".0" (`1`, `-2`, `0.3`, `1e300`).
    fn num(x: f64) -> String {
        match serde_json::Number::from_f64(x) {
            Some(n) => {
                let s = n.to_string();
                s.strip_suffix(".0").map_or(s.clone(), str::to_string)
            }
            None => x.to_string(),
        }
    }

    fn list(xs: &[f64]) -> String {
        format!("[{}]", xs.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", "))
    }

    /// Finite coordinates.
    pub(crate) fn point(field: &str, p: DVec3) -> Result<(), Error> {
        if p.is_finite() {
            Ok(())
        } else {
            Err(Error::at(field, format!("expected 3 finite numbers [x, y, z], got {}", list(&p.to_array()))))
        }
    }

    /// `arm.lengths`: three finite positive numbers.
    pub(crate) fn lengths(l: [f64; 3]) -> Result<(), Error> {
        if l.iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(())
        } else {
            Err(Error::at("arm.lengths", format!("expected 3 positive numbers, got {}", list(&l))))
        }
    }

    /// `arm.pole`: finite; a non-zero direction, or a point other than `base` whose offset from
    /// `base` is finite.
    pub(crate) fn pole(pole: DVec3, is_point: bool, base: DVec3) -> Result<(), Error> {
        point("arm.pole", pole)?;
        if is_point && pole == base {
            return Err(Error::at("arm.pole", "the pole point coincides with arm.base"));
        }
        if is_point && !(pole - base).is_finite() {
            return Err(Error::at("arm.pole", "the pole point is too far from arm.base"));
        }
        if !is_point && pole == DVec3::ZERO {
            return Err(Error::at("arm.pole", "must be a non-zero direction, got [0, 0, 0]"));
        }
        Ok(())
    }

    /// A direction (`arm.hand_dir`, `arm.rest_dir`): finite, and long enough to normalise.
    pub(crate) fn direction(field: &str, d: DVec3) -> Result<(), Error> {
        point(field, d)?;
        if d.try_normalize().is_none() {
            return Err(Error::at(
                field,
                format!("must be a non-zero direction, got {}", list(&d.to_array())),
            ));
        }
        Ok(())
    }

    /// `arm.soft` ∈ [0, 1].
    pub(crate) fn soft(s: f64) -> Result<(), Error> {
        if (0.0..=1.0).contains(&s) {
            Ok(())
        } else {
            Err(Error::at("arm.soft", format!("must be between 0 and 1, got {s}")))
        }
    }

    /// `arm.limits.elbow`: 0 ≤ min ≤ max ≤ 180.
    pub(crate) fn elbow([lo, hi]: [f64; 2]) -> Result<(), Error> {
        let field = "arm.limits.elbow";
        if !(0.0..=180.0).contains(&lo) || !(0.0..=180.0).contains(&hi) {
            return Err(Error::at(
                field,
                format!("must lie within [0, 180] degrees, got {}", list(&[lo, hi])),
            ));
        }
        if lo > hi {
            return Err(Error::at(field, format!("min {lo} is greater than max {hi}")));
        }
        Ok(())
    }

    /// `arm.limits.<key>` (a cone) ∈ [0, 180] degrees.
    pub(crate) fn cone(key: &str, deg: f64) -> Result<(), Error> {
        if (0.0..=180.0).contains(&deg) {
            Ok(())
        } else {
            Err(Error::at(
                &format!("arm.limits.{key}"),
                format!("must be between 0 and 180 degrees, got {deg}"),
            ))
        }
    }
}
