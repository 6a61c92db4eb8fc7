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
//!
//! # Validity
//! The solver takes an [`ArmConfig`] as it is and repairs nothing: the configuration is valid by
//! construction (see the invariant on [`ArmConfig`]; the scene parser and [`ArmConfig::auto`]
//! only make valid ones). [`solve`] and [`solve_sequence`] check it once ([`ArmConfig::validate`])
//! and answer a hand-made invalid one with a collapsed, unreached pose.
//!
//! # Files
//! `config.rs`: [`ArmConfig`], [`HandMode`], [`Limits`], the automatic placement and the
//! validity checks; `solver.rs`: the solve above (steps 1–4), [`fk`] and the Euler angles;
//! `joint_limits.rs`: step 5, the reach and the joint limits; `geom.rs`: the vector helpers both
//! use (angles, perpendicular parts, the cone clamp, the reach range). The scene file's `arm`
//! object is read and written in `crate::scene::arm` ([`ArmConfig::from_json`],
//! [`ArmConfig::to_json`]).

mod config;
mod geom;
mod joint_limits;
mod solver;
#[cfg(test)]
mod tests;

pub(crate) use config::check;
pub use config::{ArmConfig, HandMode, Limits};
pub use solver::{euler_to_quat, fk, quat_to_euler, solve, solve_sequence, ArmPose, Target, EULER_CHANNELS};
