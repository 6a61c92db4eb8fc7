//! One pipeline: [`Scene::solve`] → [`Solution`], everything computed for one scene, once.
//!
//! ```text
//! Scene (validated, g and q compiled once)
//!   └─ solve ─┬─ sample: the velocity sequence (the scene's method: eq. 10, eq. 10 projected,
//!             │          or exact), the linear sequence (exact, equal arc length), and — when
//!             │          the method is not exact — the exact velocity sequence as the reference;
//!             │          each sample keeps the frame (∇g, ∇q, k, c, σ; eqs. 3 and 5) evaluated
//!             │          when it was made
//!             ├─ errors: the method against the exact sequence (from the sequences above)
//!             ├─ arm:    IK for both sequences (section 2.4), hand from the kept k and c
//!             └─ trace:  every component of the curve in the box, for display (reused from a
//!                        previous solution when g, q, params, bounds and start are unchanged)
//! ```
//! On request, not in every solve: the kinematics of each sequence ([`Solution::kinematics`]:
//! velocity, acceleration, jerk, joint rates; the jerk costs two frame evaluations per sample)
//! and the frames over the scene's limits ([`Solution::violations`]), each computed once and
//! kept.
//! Meshes are not part of a solution: they depend on g, q, params, bounds and resolution only,
//! so [`Scene::mesh_key`] says when a mesh can be kept and [`Solution::mesh`] makes one from
//! the solution's compiled surfaces.
//!
//! The CLI, the wasm layer and the benchmarks all call [`Scene::solve`] (or
//! [`Scene::solve_reusing`]); the writers of every format (JSON, CSV, BVH, glTF) read the
//! solution in [`crate::export`], which the solve does not know.

use crate::ik::{solve_sequence, ArmConfig, ArmPose, Target};
use crate::kinematics::{sequence_kinematics, sequence_kinematics_iter, Kinematics};
use crate::mesh::{Mesh, Mesher};
use crate::motion_limits::{violations, Violation};
use crate::sampler::{
    frame_errors, sample_counted, summarize, FrameError, Method, MethodErrors, Sample, Sampling,
};
use crate::scene::Scene;
use crate::surface::EvalCounts;
use crate::trace::{trace_scene_counted, Polyline};
use crate::Error;
use std::hash::{Hash, Hasher};
use std::sync::OnceLock;

/// Which sequence of a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sequence {
    /// The velocity sequence: the scene's method (eq. 10 or exact timing).
    Velocity,
    /// The linear (equal arc-length) sequence, the paper's baseline (Figs. 4, 7).
    Linear,
}

impl Sequence {
    pub fn parse(s: &str) -> Option<Sequence> {
        match s {
            "velocity" => Some(Sequence::Velocity),
            "linear" => Some(Sequence::Linear),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Sequence::Velocity => "velocity",
            Sequence::Linear => "linear",
        }
    }
}

/// Which surface: g or q (eq. 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    G,
    Q,
}

/// The arm's poses for both sequences (the paper's "skeleton sequence", section 2.5).
#[derive(Clone, Debug, PartialEq)]
pub struct ArmSequences {
    /// The arm used: the scene's, or the automatic placement ([`ArmConfig::auto`]).
    pub config: ArmConfig,
    pub velocity: Vec<ArmPose>,
    pub linear: Vec<ArmPose>,
}

/// The work one solve did, counted (not estimated): what the pipeline promises is checked
/// against these in the tests and printed by the benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolveStats {
    /// Expressions compiled during the solve: 0, as the scene was compiled when it was parsed
    /// (so a recompute, parse + solve, compiles g and q once each).
    pub compiles: u64,
    /// Hessian evaluations (frames, eq. 5) while sampling, per surface: one at the start (shared
    /// by every sequence), one per accepted march substep, one per eq. (10) step — so
    /// `sampling_hessians == 1 + substeps + eq10_steps`, and none per sample afterwards.
    pub sampling_hessians: u64,
    /// Accepted substeps of every march.
    pub substeps: u64,
    /// Steps of eq. (10) (methods taylor and taylor-projected: one per frame after the first).
    pub eq10_steps: u64,
    /// Hessian evaluations of the display trace (0 when it was reused).
    pub trace_hessians: u64,
    /// Whether the trace came from the previous solution.
    pub trace_reused: bool,
}

/// Everything computed for one scene.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The scene solved (its compiled curve: `scene.curve()`).
    pub scene: Scene,
    /// The sequences: velocity (the scene's method), linear, the exact reference when the
    /// method is not exact, and the singular points crossed.
    pub sampling: Sampling,
    /// The method against exact, per frame of the velocity sequence (empty for exact).
    pub frame_errors: Vec<FrameError>,
    /// The method against exact: the largest residual, and the largest of `frame_errors`.
    pub errors: MethodErrors,
    pub arm: ArmSequences,
    /// The traced components inside the box; index 0 is the one through the start.
    pub components: Vec<Polyline>,
    pub stats: SolveStats,
    /// The kinematics of the velocity and linear sequences, computed on first request.
    kinematics: [OnceLock<Vec<Kinematics>>; 2],
}

/// The frames of one sequence over one limit (see [`crate::motion_limits::violations`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SequenceViolation {
    pub sequence: Sequence,
    pub violation: Violation,
}

/// A hash of the scene parts a result depends on (stable for a given build).
fn key(f: impl FnOnce(&mut std::hash::DefaultHasher)) -> u64 {
    let mut h = std::hash::DefaultHasher::new();
    f(&mut h);
    h.finish()
}

impl Scene {
    fn hash_surfaces(&self, h: &mut std::hash::DefaultHasher) {
        (self.g(), self.q()).hash(h);
        for (name, v) in self.params() {
            (name, v.to_bits()).hash(h);
        }
        for b in &self.bounds {
            b.to_array().map(f64::to_bits).hash(h);
        }
    }

    /// What a surface mesh depends on: g, q, params, bounds and resolution. Equal keys, equal
    /// meshes.
    pub fn mesh_key(&self) -> u64 {
        key(|h| {
            self.hash_surfaces(h);
            self.resolution.hash(h);
        })
    }

    /// What the display trace depends on: g, q, params, bounds and start.
    pub fn trace_key(&self) -> u64 {
        key(|h| {
            self.hash_surfaces(h);
            self.start.to_array().map(f64::to_bits).hash(h);
        })
    }

    /// Solve the scene: see the module docs.
    pub fn solve(&self) -> Result<Solution, Error> {
        self.solve_reusing(None)
    }

    /// Solve the scene, keeping `previous`'s trace when [`Scene::trace_key`] is unchanged.
    pub fn solve_reusing(&self, previous: Option<&Solution>) -> Result<Solution, Error> {
        self.solve_counted(previous, &mut EvalCounts::default())
    }

    /// [`Scene::solve_reusing`], adding the work it does to `counts`: the Hessian evaluations of
    /// the sampling (its marches and eq. 10 steps) and of the display trace, which are passed the
    /// counter; the error readout and the arm take none, as they evaluate no frame (they read
    /// the frames kept in the samples). The solution's [`SolveStats`] are this solve's share.
    pub fn solve_counted(
        &self,
        previous: Option<&Solution>,
        counts: &mut EvalCounts,
    ) -> Result<Solution, Error> {
        let c1 = *counts;
        let curve = self.curve();
        let sampling = sample_counted(&self.sample_spec(), true, counts)?;
        let c2 = *counts;
        let per_frame = match &sampling.exact {
            Some(exact) => frame_errors(curve, &sampling.velocity, exact, self.max_step()),
            None => Vec::new(),
        };
        let errors = if per_frame.is_empty() {
            let max_residual = sampling.velocity.iter().map(|s| s.residual).fold(0.0, f64::max);
            MethodErrors { max_residual, ..MethodErrors::default() }
        } else {
            summarize(&sampling.velocity, &per_frame)
        };
        let arm = arm_poses(self, &sampling.velocity, &sampling.linear);
        let reuse = previous.filter(|p| p.scene.trace_key() == self.trace_key());
        let components = match reuse {
            Some(p) => p.components.clone(),
            None => trace_scene_counted(curve, &self.bounds, self.start, counts)?,
        };
        let c4 = *counts;
        let eq10_steps = if self.method == Method::Exact { 0 } else { self.timing().frames() as u64 };
        let stats = SolveStats {
            compiles: c4.compiles - c1.compiles,
            // Each frame evaluates both surfaces' Hessians.
            sampling_hessians: (c2.hessians - c1.hessians) / 2,
            substeps: sampling.substeps as u64,
            eq10_steps,
            trace_hessians: (c4.hessians - c2.hessians) / 2,
            trace_reused: reuse.is_some(),
        };
        Ok(Solution {
            scene: self.clone(),
            sampling,
            frame_errors: per_frame,
            errors,
            arm,
            components,
            stats,
            kinematics: Default::default(),
        })
    }
}

/// Solve the arm for both sequences: targets are the samples, with the travel tangent k and
/// the curvature vector c (eq. 5) kept in each for the hand orientation.
fn arm_poses(scene: &Scene, velocity: &[Sample], linear: &[Sample]) -> ArmSequences {
    let targets = |seq: &[Sample]| -> Vec<Target> {
        seq.iter().map(|s| Target { p: s.p, k: s.k, c: s.c_or_zero() }).collect()
    };
    let (tv, tl) = (targets(velocity), targets(linear));
    let config = scene.arm.clone().unwrap_or_else(|| {
        let pts: Vec<_> = tv.iter().chain(&tl).map(|t| t.p).collect();
        ArmConfig::auto(&pts)
    });
    let velocity = solve_sequence(&config, &tv);
    let linear = solve_sequence(&config, &tl);
    ArmSequences { config, velocity, linear }
}

/// One point of the speed profile (eq. 6): time, v, v̇ and the arc length s(t) − s(0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedPoint {
    pub t: f64,
    pub v: f64,
    pub vdot: f64,
    pub s: f64,
}

impl Solution {
    /// The samples of `seq`.
    pub fn samples(&self, seq: Sequence) -> &[Sample] {
        match seq {
            Sequence::Velocity => &self.sampling.velocity,
            Sequence::Linear => &self.sampling.linear,
        }
    }

    /// The kinematics of `seq`, one per sample ([`crate::kinematics`]): computed on the first
    /// call (two frame evaluations per sample, for dc/ds) and kept.
    pub fn kinematics(&self, seq: Sequence) -> &[Kinematics] {
        let (i, speed) = match seq {
            Sequence::Velocity => (0, Some(&self.scene.speed)),
            Sequence::Linear => (1, None),
        };
        self.kinematics[i].get_or_init(|| {
            let dt = 1.0 / self.scene.fps;
            let curve = self.scene.curve();
            sequence_kinematics(curve, self.samples(seq), self.poses(seq), dt, speed, self.scene.max_step())
        })
    }

    /// The kinematics of `seq` for one pass over them (a writer's): the kept ones when
    /// [`Solution::kinematics`] made them or will be asked for them (the scene has `limits`, whose
    /// violations read them); otherwise computed as they are read and not kept, the same values
    /// without their memory (a 100,001-frame sequence's take 34 MB).
    pub fn kinematics_iter(&self, seq: Sequence) -> Box<dyn Iterator<Item = Kinematics> + '_> {
        let (i, speed) = match seq {
            Sequence::Velocity => (0, Some(&self.scene.speed)),
            Sequence::Linear => (1, None),
        };
        if self.kinematics[i].get().is_some() || self.scene.limits.is_some() {
            return Box::new(self.kinematics(seq).iter().copied());
        }
        let dt = 1.0 / self.scene.fps;
        let curve = self.scene.curve();
        Box::new(sequence_kinematics_iter(
            curve,
            self.samples(seq),
            self.poses(seq),
            dt,
            speed,
            self.scene.max_step(),
        ))
    }

    /// Every run of frames over a limit of the scene, the velocity sequence first; empty when
    /// the scene has no `limits`.
    pub fn violations(&self) -> Vec<SequenceViolation> {
        let Some(lim) = &self.scene.limits else { return Vec::new() };
        [Sequence::Velocity, Sequence::Linear]
            .into_iter()
            .flat_map(|sequence| {
                violations(lim, self.kinematics(sequence))
                    .into_iter()
                    .map(move |violation| SequenceViolation { sequence, violation })
            })
            .collect()
    }

    /// The arm's poses along `seq`.
    pub fn poses(&self, seq: Sequence) -> &[ArmPose] {
        match seq {
            Sequence::Velocity => &self.arm.velocity,
            Sequence::Linear => &self.arm.linear,
        }
    }

    /// The exact velocity samples: the reference sequence, or the velocity sequence itself when
    /// the method is exact.
    pub fn exact_samples(&self) -> &[Sample] {
        self.sampling.exact.as_deref().unwrap_or(&self.sampling.velocity)
    }

    /// The speed profile at `count` (2 to 10,000) evenly spaced times over [0, duration].
    pub fn speed_curve(&self, count: usize) -> Vec<SpeedPoint> {
        let sc = &self.scene;
        let n = count.clamp(2, 10_000);
        let s0 = sc.speed.s(0.0);
        (0..n)
            .map(|i| {
                let t = sc.duration * i as f64 / (n - 1) as f64;
                let e = sc.speed.eval(t);
                SpeedPoint { t, v: e.v, vdot: e.vdot, s: e.s - s0 }
            })
            .collect()
    }

    /// Mesh surface `which` over the scene's bounds at its resolution, from the compiled
    /// surfaces (no recompile). Cache it by [`Scene::mesh_key`].
    pub fn mesh(&self, mesher: &mut Mesher, which: Which) -> Result<Mesh, Error> {
        self.mesh_at(mesher, which, self.scene.resolution)
    }

    /// [`Solution::mesh`] at `resolution` cells per axis instead of the scene's (2..=256): the
    /// page's coarse meshes, drawn while the user drags (the wasm layer's `coarseMeshes`).
    pub fn mesh_at(&self, mesher: &mut Mesher, which: Which, resolution: u32) -> Result<Mesh, Error> {
        let s = match which {
            Which::G => &self.scene.curve().g,
            Which::Q => &self.scene.curve().q,
        };
        mesher.mesh(s, self.scene.bounds, resolution)
    }
}

#[cfg(test)]
mod tests;
