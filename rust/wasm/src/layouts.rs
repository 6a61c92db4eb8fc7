//! The enums JavaScript imports by name: which sequence, method and surface, and the offsets of
//! every flat buffer of [`Bundle::pack`] or `Fitted`, after
//! rapier's `DebugRenderBuffers` (see the crate docs).

#[cfg(doc)]
use crate::Bundle;
use velocurve_core::sampler::Method as CoreMethod;
use velocurve_core::{LimitKind, Sequence as CoreSequence};
use wasm_bindgen::prelude::*;

/// Which sample sequence.
#[wasm_bindgen]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sequence {
    /// The velocity sequence (the scene's method).
    Velocity = 0,
    /// The linear (equal arc-length) sequence.
    Linear = 1,
}

impl From<Sequence> for CoreSequence {
    fn from(s: Sequence) -> Self {
        match s {
            Sequence::Velocity => CoreSequence::Velocity,
            Sequence::Linear => CoreSequence::Linear,
        }
    }
}

/// How the velocity samples were made (the scene's `method`).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Exact = 0,
    Taylor = 1,
    TaylorProjected = 2,
}

/// [`Limit`]'s numbers are [`LimitKind`]'s, every one (a wasm-bindgen enum must be declared
/// here; this keeps the two from drifting apart).
const _: () = {
    assert!(Limit::Speed as u8 == LimitKind::Speed as u8);
    assert!(Limit::TangentialAcceleration as u8 == LimitKind::TangentialAcceleration as u8);
    assert!(Limit::NormalAcceleration as u8 == LimitKind::NormalAcceleration as u8);
    assert!(Limit::Acceleration as u8 == LimitKind::Acceleration as u8);
    assert!(Limit::Jerk as u8 == LimitKind::Jerk as u8);
    assert!(Limit::AxisSpeed as u8 == LimitKind::AxisSpeed as u8);
    assert!(Limit::AxisAcceleration as u8 == LimitKind::AxisAcceleration as u8);
    assert!(Limit::JointSpeed as u8 == LimitKind::JointSpeed as u8);
    assert!(Limit::JointAcceleration as u8 == LimitKind::JointAcceleration as u8);
};

impl From<CoreMethod> for Method {
    fn from(m: CoreMethod) -> Self {
        match m {
            CoreMethod::Exact => Method::Exact,
            CoreMethod::Taylor => Method::Taylor,
            CoreMethod::TaylorProjected => Method::TaylorProjected,
        }
    }
}

/// Which surface of eq. (1).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceId {
    G = 0,
    Q = 1,
}

/// Offsets into a sequence's `frames` in [`Bundle::pack`] (and [`Bundle::frames`]), per frame: the
/// point, the gradients, the travel tangent k (eq. 3), the curvature vector c (eq. 5), the three
/// terms of eq. (10) (vT·k, ½(vT)²·c, ½v̇T²·k) as xyz triples, then σ, v, v̇, T, t, s and the
/// residual. `Stride` numbers a frame.
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum FrameField {
    P = 0,
    GradG = 3,
    GradQ = 6,
    K = 9,
    C = 12,
    TermV = 15,
    TermC = 18,
    TermA = 21,
    Sigma = 24,
    V = 25,
    Vdot = 26,
    Period = 27,
    Time = 28,
    S = 29,
    Residual = 30,
    Stride = 31,
}

/// Offsets into a sequence's `arm` in [`Bundle::pack`] (and [`Bundle::arm`]), per frame: shoulder,
/// elbow, wrist and hand tip (xyz), then reached (1 or 0) and the distance from the tip to the
/// target.
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum ArmField {
    Shoulder = 0,
    Elbow = 3,
    Wrist = 6,
    Tip = 9,
    Reached = 12,
    Distance = 13,
    Stride = 14,
}

/// Offsets into `speed` in [`Bundle::pack`], per point: t, v, v̇ and s(t) − s(0) (eq. 6).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum SpeedField {
    T = 0,
    V = 1,
    Vdot = 2,
    S = 3,
    Stride = 4,
}

/// Offsets into `singular` in [`Bundle::pack`], per point: xyz, the arc length where it is first
/// met, σ there, 1 when the crossing rule was applied (σ reached 0: a true crossing) or 0 for a
/// near passage followed round, and how many times a sequence passes it.
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum SingularField {
    P = 0,
    S = 3,
    Sigma = 4,
    Crossing = 5,
    Crossings = 6,
    Stride = 7,
}

/// Offsets into `frameErrors` in [`Bundle::pack`], per frame of the velocity sequence: the method's
/// position error |p − p_exact| and timing error (arc length to the exact sample).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum ErrorField {
    Position = 0,
    Timing = 1,
    Stride = 2,
}

/// Offsets into `limits.velocity` and `limits.linear` in [`Bundle::pack`], per frame (see
/// `velocurve_core::kinematics`): velocity ṗ = v k, acceleration p̈ = v̇ k + v² c and jerk d³p/dt³
/// (xyz each, i.e. per axis), a_t = v̇, a_n = v²|c|, |p̈|, |jerk|, |ṗ|, then the 9 joint channels'
/// angles (degrees, unwrapped), rates (deg/s) and accelerations (deg/s²), each 3 joints × the BVH
/// channels.
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum KinematicsField {
    Velocity = 0,
    Acceleration = 3,
    Jerk = 6,
    At = 9,
    An = 10,
    AccelerationNorm = 11,
    JerkNorm = 12,
    Speed = 13,
    JointAngle = 14,
    JointRate = 23,
    JointAcc = 32,
    Stride = 41,
}

/// A kind of limit (the scene's `limits` keys), as numbered in [`ViolationField::Limit`].
#[wasm_bindgen]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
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

/// Offsets into `limits.violations` in [`Bundle::pack`], per run of consecutive frames over one
/// limit: the [`Sequence`], the [`Limit`], the first and last frame, the largest value (for
/// per-axis and joint limits: the worst component's, in its own units) and the largest value /
/// limit.
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum ViolationField {
    Sequence = 0,
    Limit = 1,
    FirstFrame = 2,
    LastFrame = 3,
    Max = 4,
    MaxRatio = 5,
    Stride = 6,
}

/// Offsets into `Fitted.phasePlane()` (feature `fit`), per grid point: s, the maximum velocity
/// curve ṡ_max(s) (each point's limits alone), the controllable ṡ (the fastest from which rest at
/// the end is reachable, second order) and the fitted ṡ(s).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug)]
pub enum PhaseField {
    S = 0,
    SdotMax = 1,
    SdotControllable = 2,
    Sdot = 3,
    Stride = 4,
}
