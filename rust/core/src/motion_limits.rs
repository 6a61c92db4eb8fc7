//! Kinematic limits (the scene's `limits` object) and their violations by a sampled sequence.
//!
//! Every limit is optional and positive; `acceleration` bounds |p̈|, `jerk` bounds |d³p/dt³|,
//! `axis_*` bound each coordinate's |ṗᵢ|, |p̈ᵢ|, and the joint limits bound every joint channel's
//! |θ̇| (deg/s) and |θ̈| (deg/s²). The quantities are [`Kinematics`]' (see
//! [`crate::kinematics`] for how each is computed).

use crate::kinematics::Kinematics;

/// The kinematic limits; `None` is "no limit".
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits {
    /// |ṗ| = |v|.
    pub speed: Option<f64>,
    /// |a_t| = |v̇|.
    pub tangential_acceleration: Option<f64>,
    /// a_n = v²|c|.
    pub normal_acceleration: Option<f64>,
    /// |p̈|.
    pub acceleration: Option<f64>,
    /// |d³p/dt³|.
    pub jerk: Option<f64>,
    /// |ṗₓ|, |ṗᵧ|, |ṗ_z|.
    pub axis_speed: Option<[f64; 3]>,
    /// |p̈ₓ|, |p̈ᵧ|, |p̈_z|.
    pub axis_acceleration: Option<[f64; 3]>,
    /// |θ̇| of every joint channel, deg/s.
    pub joint_speed: Option<f64>,
    /// |θ̈| of every joint channel, deg/s².
    pub joint_acceleration: Option<f64>,
}

/// Which limit; its [`LimitKind::name`] is the scene key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LimitKind {
    Speed = 0,
    TangentialAcceleration = 1,
    NormalAcceleration = 2,
    Acceleration = 3,
    Jerk = 4,
    AxisSpeed = 5,
    AxisAcceleration = 6,
    JointSpeed = 7,
    JointAcceleration = 8,
}

impl LimitKind {
    /// Every kind, in the order of the scene file's documentation (and of the enum's values).
    pub const ALL: [LimitKind; 9] = [
        LimitKind::Speed,
        LimitKind::TangentialAcceleration,
        LimitKind::NormalAcceleration,
        LimitKind::Acceleration,
        LimitKind::Jerk,
        LimitKind::AxisSpeed,
        LimitKind::AxisAcceleration,
        LimitKind::JointSpeed,
        LimitKind::JointAcceleration,
    ];

    /// The scene key: `speed`, `tangential_acceleration`, …
    pub fn name(self) -> &'static str {
        match self {
            LimitKind::Speed => "speed",
            LimitKind::TangentialAcceleration => "tangential_acceleration",
            LimitKind::NormalAcceleration => "normal_acceleration",
            LimitKind::Acceleration => "acceleration",
            LimitKind::Jerk => "jerk",
            LimitKind::AxisSpeed => "axis_speed",
            LimitKind::AxisAcceleration => "axis_acceleration",
            LimitKind::JointSpeed => "joint_speed",
            LimitKind::JointAcceleration => "joint_acceleration",
        }
    }

    pub fn parse(s: &str) -> Option<LimitKind> {
        LimitKind::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// How far `k` is from the limit of `kind`: `(value / limit, value)`, for the component
/// (axis, joint channel) with the largest ratio, the value in that component's own units.
/// `None` when the kind is not limited.
pub fn measure(lim: &Limits, kind: LimitKind, k: &Kinematics) -> Option<(f64, f64)> {
    let one = |x: f64, l: Option<f64>| l.map(|l| (x.abs() / l, x.abs()));
    let worst = |v: &[f64], l: &[f64]| {
        v.iter().zip(l.iter().cycle()).map(|(x, l)| (x.abs() / l, x.abs())).fold((0.0, 0.0), |a, b| {
            if b.0 > a.0 {
                b
            } else {
                a
            }
        })
    };
    match kind {
        LimitKind::Speed => one(k.velocity.length(), lim.speed),
        LimitKind::TangentialAcceleration => one(k.a_t, lim.tangential_acceleration),
        LimitKind::NormalAcceleration => one(k.a_n, lim.normal_acceleration),
        LimitKind::Acceleration => one(k.acceleration.length(), lim.acceleration),
        LimitKind::Jerk => one(k.jerk.length(), lim.jerk),
        LimitKind::AxisSpeed => lim.axis_speed.map(|l| worst(&k.velocity.to_array(), &l)),
        LimitKind::AxisAcceleration => lim.axis_acceleration.map(|l| worst(&k.acceleration.to_array(), &l)),
        LimitKind::JointSpeed => lim.joint_speed.map(|l| worst(&k.joint_rate, &[l])),
        LimitKind::JointAcceleration => lim.joint_acceleration.map(|l| worst(&k.joint_acc, &[l])),
    }
}

/// Relative tolerance of [`violations`]: a value counts as over its limit when
/// value > limit·(1 + `VIOLATION_TOLERANCE`), so that a motion fitted exactly to a limit
/// ([`crate::topp`]) is not reported for rounding.
pub const VIOLATION_TOLERANCE: f64 = 1e-9;

/// One run of consecutive frames over one limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    pub limit: LimitKind,
    pub first_frame: usize,
    pub last_frame: usize,
    /// The largest value over the run (for per-axis and joint limits: of the worst component,
    /// in its own units).
    pub max: f64,
    /// The largest value / limit over the run (> 1).
    pub max_ratio: f64,
}

/// Every run of frames of `kin` over a limit of `lim`, by limit kind, then frame.
pub fn violations(lim: &Limits, kin: &[Kinematics]) -> Vec<Violation> {
    let mut out = Vec::new();
    for kind in LimitKind::ALL {
        let mut run: Option<Violation> = None;
        for (n, k) in kin.iter().enumerate() {
            let Some((r, v)) = measure(lim, kind, k) else { break };
            if r > 1.0 + VIOLATION_TOLERANCE {
                match &mut run {
                    Some(run) => {
                        run.last_frame = n;
                        if r > run.max_ratio {
                            run.max_ratio = r;
                            run.max = v;
                        }
                    }
                    None => {
                        run = Some(Violation {
                            limit: kind,
                            first_frame: n,
                            last_frame: n,
                            max: v,
                            max_ratio: r,
                        })
                    }
                }
            } else if let Some(done) = run.take() {
                out.push(done);
            }
        }
        out.extend(run);
    }
    out
}

impl Limits {
    /// Whether no limit is set.
    pub fn is_empty(&self) -> bool {
        LimitKind::ALL.iter().all(|&k| !self.has(k))
    }

    /// Whether `kind` is limited.
    pub fn has(&self, kind: LimitKind) -> bool {
        match kind {
            LimitKind::Speed => self.speed.is_some(),
            LimitKind::TangentialAcceleration => self.tangential_acceleration.is_some(),
            LimitKind::NormalAcceleration => self.normal_acceleration.is_some(),
            LimitKind::Acceleration => self.acceleration.is_some(),
            LimitKind::Jerk => self.jerk.is_some(),
            LimitKind::AxisSpeed => self.axis_speed.is_some(),
            LimitKind::AxisAcceleration => self.axis_acceleration.is_some(),
            LimitKind::JointSpeed => self.joint_speed.is_some(),
            LimitKind::JointAcceleration => self.joint_acceleration.is_some(),
        }
    }

    /// The same limits with those of `kind` multiplied by `f` (used by the fit's safety margins).
    pub fn scaled(&self, kind: LimitKind, f: f64) -> Limits {
        let mut l = *self;
        let s = |x: &mut Option<f64>| *x = x.map(|v| v * f);
        let s3 = |x: &mut Option<[f64; 3]>| *x = x.map(|v| v.map(|v| v * f));
        match kind {
            LimitKind::Speed => s(&mut l.speed),
            LimitKind::TangentialAcceleration => s(&mut l.tangential_acceleration),
            LimitKind::NormalAcceleration => s(&mut l.normal_acceleration),
            LimitKind::Acceleration => s(&mut l.acceleration),
            LimitKind::Jerk => s(&mut l.jerk),
            LimitKind::AxisSpeed => s3(&mut l.axis_speed),
            LimitKind::AxisAcceleration => s3(&mut l.axis_acceleration),
            LimitKind::JointSpeed => s(&mut l.joint_speed),
            LimitKind::JointAcceleration => s(&mut l.joint_acceleration),
        }
        l
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn kin(v: DVec3, a: DVec3) -> Kinematics {
        Kinematics {
            velocity: v,
            acceleration: a,
            jerk: DVec3::ZERO,
            a_t: 0.0,
            a_n: 0.0,
            vddot: 0.0,
            dc_ds: DVec3::ZERO,
            joint_angle: [0.0; 9],
            joint_rate: [0.0; 9],
            joint_acc: [0.0; 9],
        }
    }

    #[test]
    fn runs_of_frames_over_each_limit() {
        let lim = Limits { speed: Some(1.0), axis_acceleration: Some([1.0, 0.5, 2.0]), ..Limits::default() };
        let speeds = [0.5, 1.2, 1.5, 0.9, 1.0, 1.0 + 1e-12, 1.1];
        let ks: Vec<Kinematics> =
            speeds.iter().map(|&v| kin(DVec3::new(0.0, v, 0.0), DVec3::new(0.0, 0.4 * v, 0.0))).collect();
        let got = violations(&lim, &ks);
        assert_eq!(got.len(), 3, "{got:?}");
        assert_eq!((got[0].limit, got[0].first_frame, got[0].last_frame), (LimitKind::Speed, 1, 2));
        assert_eq!(got[0].max, 1.5);
        assert_eq!((got[1].first_frame, got[1].last_frame), (6, 6));
        // y acceleration 0.4·v over 0.5: frames with v > 1.25.
        assert_eq!(
            (got[2].limit, got[2].first_frame, got[2].last_frame),
            (LimitKind::AxisAcceleration, 2, 2)
        );
        assert!((got[2].max - 0.6).abs() < 1e-15 && (got[2].max_ratio - 1.2).abs() < 1e-12);
        assert!(violations(&Limits::default(), &ks).is_empty());
        for k in LimitKind::ALL {
            assert_eq!(LimitKind::parse(k.name()), Some(k));
        }
    }
}
