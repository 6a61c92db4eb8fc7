//! # velocurve-core
//!
//! Velocity interpolation along implicit curves, after Li Dan, Lu Zheng-Ding, Xu Hai-Yin and
//! Hu Li-An, "Research and Realization of Velocity Interpolation Algorithm along Implicit
//! Curves" (HUST). A motion path is the intersection of two implicit surfaces g = 0 and q = 0
//! (eq. 1); a speed profile v(t) gives the timing (eq. 6); one target point per frame is placed
//! on the path, and an arm follows the targets by inverse kinematics.
//!
//! Where each equation lives:
//! - eq. (1) the curve g = q = 0: [`curve::Curve`]; the surfaces: [`surface`], [`expr`];
//! - eqs. (2)–(5) the frame k, c: [`curve::Frame`], [`curve::frame_from_jets`];
//! - eq. (6) v, v̇, s: [`speed`];
//! - eqs. (7)–(10) the velocity interpolation step: [`sampler`] (`Method::Taylor`);
//! - eqs. (7)–(8) and the jerk per sample: [`kinematics`]; limits and violations: [`motion_limits`];
//!   the fastest timing within limits (TOPP): [`topp`];
//! - the exact-timing method and the "linear" sequence: [`sampler`];
//! - whole-curve tracing for display: [`trace`]; surface meshes: [`mesh`];
//! - the exports, one writer per format: [`export`] (JSON, CSV, BVH, binary glTF);
//! - the arm (section 2.4): analytic two-bone IK [`ik`], BVH export [`export::bvh`];
//! - scene files: [`scene`]; the pipeline, one scene in, everything computed for it out:
//!   [`solve`] (`Scene::solve` → [`Solution`]).
//!
//! Everything is `f64` on glam's `DVec3`; errors are [`Error`] values with one-line messages.

pub mod curve;
pub mod error;
pub mod export;
pub mod expr;
pub mod ik;
pub mod kinematics;
pub mod mesh;
pub mod motion_limits;
pub mod sampler;
pub mod scene;
pub mod solve;
pub mod speed;
pub mod surface;
pub mod topp;
pub mod trace;

pub use curve::{Curve, Frame};
pub use error::Error;
pub use expr::{Expr, ExprError};
pub use glam;
pub use ik::{ArmConfig, ArmPose};
pub use kinematics::Kinematics;
pub use mesh::{Mesh, Mesher};
pub use motion_limits::{LimitKind, Limits, Violation};
pub use sampler::{Method, MethodErrors, Sample, Sampling, SingularPoint};
pub use scene::Scene;
pub use solve::{Sequence, Solution};
pub use speed::{Interp, Knot, SpeedProfile};
pub use surface::{EvalCounts, Surface};
