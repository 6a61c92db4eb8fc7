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
//! - eqs. (7)–(8) and the jerk per sample: [`kinematics`]; limits and violations:
//!   [`motion_limits`]; the fastest timing within limits (TOPP): [`topp`];
//! - the exact-timing method and the "linear" sequence: [`sampler`];
//! - whole-curve tracing for display: [`trace`]; surface meshes: [`mesh`];
//! - the arm (section 2.4): analytic two-bone IK [`ik`]; its motion as BVH (section 2.5):
//!   [`export::bvh`];
//! - scene files: [`scene`]; the pipeline, one scene in, everything computed for it out:
//!   [`solve`] (`Scene::solve` → [`Solution`]); the exports of a solution, one writer per
//!   format: [`export`] (JSON, CSV, BVH, binary glTF).
//!
//! # Modules
//! ```text
//! error.rs          Error { field, message }: the one error type
//! expr/             user expressions: parse.rs, compile.rs (tape, constant folding), jet.rs
//!                   (value/gradient/Hessian scalars), eval.rs, batch.rs (grid rows), interval.rs
//! surface.rs        an implicit surface f = 0 (compiled expression + scratch registers);
//!                   EvalCounts, the work counted and passed explicitly through parse and solve
//! curve.rs          g = q = 0 (eq. 1): frame k (eq. 3), c (eq. 5), σ; projection, plane sections
//! speed.rs          speed profiles v(t), s(t) in closed form (eq. 6)
//! sampler/          the sequences: mod.rs (methods, targets, eq. 10), march.rs (the exact march),
//!                   quad.rs (its Gauss–Legendre quadrature), singular.rs (crossings, passages)
//! trace.rs          whole-curve polylines for display
//! mesh.rs           surface meshes (surface nets over grid rows)
//! ik/               the arm (section 2.4): config.rs (ArmConfig, placement, validity),
//!                   solver.rs (two-bone + wrist, flip guard, FK, Euler angles),
//!                   joint_limits.rs (reach, shoulder and wrist cones), geom.rs (vector helpers)
//! kinematics.rs     per-sample velocity, acceleration, jerk (eqs. 7–8, dc/ds), joint rates
//! motion_limits.rs  the scene's kinematic limits and the runs of frames over them
//! scene/            the scene file: mod.rs (Scene, top-level keys), fields.rs (JSON helpers),
//!                   speed_field.rs (`speed`), limits_field.rs (`limits`), arm.rs (`arm`),
//!                   auto.rs (`"bounds": "auto"`)
//! solve/            Scene::solve → Solution: samples with frames, errors, arm, trace, stats
//! topp/             the fastest timing within limits: path.rs, second.rs (TOPP-RA), jerk.rs,
//!                   knots.rs
//! export/           the writers of a Solution: json.rs (streamed), csv.rs, bvh/ (writer, reader),
//!                   gltf/ (binary glTF 2.0, doc.rs its document), axes.rs (Up: z or y)
//! ```
//! Each module uses only modules above it in this list: the solve knows neither the exports nor
//! any format, and no two modules (nor two files of a folder) use each other in a cycle, which
//! `tests/module_cycles.rs` checks. The benchmark kernels are a crate of their own, `rust/bench`.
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
