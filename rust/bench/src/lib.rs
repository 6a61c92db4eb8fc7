//! # velocurve-bench
//!
//! Benchmark kernels: the work the page asks of the core, cut into pieces that can be timed.
//!
//! The same kernels run natively (`cargo run --release -p velocurve-cli --features bench
//! --example bench`, `rust/cli/examples/bench.rs`) and in the browser through the wasm layer
//! (`BenchKernels`, `rust/wasm/src/bench.rs`, feature `bench`), so the two measure the same code;
//! `bench/run.mjs` times both and a plain-JavaScript baseline in one run (see `bench/README.md`).
//! They live in this crate of their own, apart from the core they time: only those two builds,
//! each behind its `bench` feature, depend on it.
//!
//! Every kernel works on one scene, [`scene_json`]: the torus preset cut by a tilted plane,
//! 240 frames (60 fps, 4 s). [`Bench::run`] runs a kernel once and returns a checksum (a finite
//! number that depends on every result, so that nothing is optimised away and the layers can
//! be compared); [`Bench::kernels`] says how many units (points, samples, meshes, …) one run
//! handles, so that times can be given per unit.
//!
//! | kernel | one run |
//! |---|---|
//! | `expr_value` | g at every point of a lattice ([`Expr::eval`]) |
//! | `expr_jet2` | g, ∇g and the Hessian at the same points ([`Expr::eval_jet2`]) |
//! | `sample_exact` | the exact velocity sequence: arc length s(tₙ) per frame ([`Marcher`]) |
//! | `sample_linear` | the linear sequence: equal arc-length steps ([`Marcher`]) |
//! | `sample_taylor` | eq. (10) per frame, as [`velocurve_core::sampler`] does for `taylor` |
//! | `mesh_64`, `mesh_128` | one surface (g) meshed at 64³ / 128³ cells ([`Mesher`]) |
//! | `ik` | the arm solved for both sequences ([`solve_sequence`]) |
//! | `full_64`, `full_96` | a full recompute after a parameter change, as the page's worker does it: parse and validate the scene, sample both sequences, the method-error readout, the arm for both, both surfaces meshed, the curve traced (`trace_scene`) |
//! | `gltf` | the page's "Export glTF" of the paper's arm preset (`arm-24fps.json`, solved once beforehand): both surfaces meshed at its resolution (48), then the file written ([`gltf::write`]) |
//! | `fit_second` | [`topp::fit`] of a 10-unit loop ([`FIT_SCENE`]: an ellipse, cylinder ∩ tilted plane) with every second-order limit (speed, tangential, normal, \|p̈\|, per axis, joints) |
//! | `fit_jerk` | the same with `jerk` as well (the third-order method) |

use glam::DVec3;
use serde_json::json;
use velocurve_core::curve::Curve;
use velocurve_core::export::gltf::{self, GltfOptions};
use velocurve_core::expr::{Expr, Jet2};
use velocurve_core::ik::{solve_sequence, ArmConfig, Target};
use velocurve_core::mesh::Mesher;
use velocurve_core::sampler::{
    linear_targets, march_to, taylor, velocity_targets, FrameTarget, MarchState, Marcher, Sample,
};
use velocurve_core::scene::Scene;
use velocurve_core::solve::{Solution, Which};
use velocurve_core::surface::EvalCounts;
use velocurve_core::topp::{self, FitOptions};
use velocurve_core::Error;

/// The torus preset, the benchmark's scene.
const TORUS: &str = include_str!("../../../tests/fixtures/presets/torus-plane.json");
/// The paper's arm preset, the scene of the `gltf` kernel.
const ARM: &str = include_str!("../../../tests/fixtures/presets/arm-24fps.json");

/// The benchmark scene: the torus preset (`tests/fixtures/presets/torus-plane.json`: R = 1,
/// tube radius r, cut by a tilted plane) at `fps` for `duration` s, meshes at 64³, the arm
/// placed automatically.
pub fn scene_json(fps: f64, duration: f64, r: f64) -> String {
    let mut v: serde_json::Value = serde_json::from_str(TORUS).expect("the torus preset is JSON");
    v["fps"] = json!(fps);
    v["duration"] = json!(duration);
    v["params"]["r"] = json!(r);
    v["resolution"] = json!(64);
    // The arm placed automatically, as the page does for a scene without one.
    v.as_object_mut().expect("an object").remove("arm");
    v.to_string()
}

/// The fit kernels' scene: the cylinder x²/4 + y² = 1 cut by the plane z = 0.3x, a loop of
/// arc length 10.005, with every second-order limit ([`fit_scene`] adds `jerk`).
pub const FIT_SCENE: &str = r#"{"surfaces": {"g": "x^2/4 + y^2 - 1", "q": "z - 0.3*x"}, "start": [2, 0, 0.6],
 "speed": {"knots": [[0, 1], [1, 1]]}, "bounds": [[-2.5, -1.5, -1], [2.5, 1.5, 1]],
 "limits": {"speed": 1.5, "tangential_acceleration": 2, "normal_acceleration": 1, "acceleration": 2.5,
  "axis_speed": [1, 0.8, 1], "axis_acceleration": [1.5, 1, 1], "joint_speed": 120, "joint_acceleration": 600}}"#;

/// [`FIT_SCENE`], with `"jerk": 10` when `jerk`.
pub fn fit_scene(jerk: bool) -> Result<Scene, Error> {
    let mut v: serde_json::Value = serde_json::from_str(FIT_SCENE).expect("the fit scene is JSON");
    if jerk {
        v["limits"]["jerk"] = json!(10);
    }
    Scene::from_value(&v)
}

/// Problem sizes of one benchmark run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sizes {
    /// Cells per axis of the lattice whose centres the expression kernels evaluate (lattice³
    /// points).
    pub lattice: usize,
    /// Resolutions of the two `mesh_*` kernels.
    pub mesh: [u32; 2],
    /// Resolutions of the two `full_*` kernels.
    pub full: [u32; 2],
    /// Frames per second and duration of the sequences (fps · duration frames).
    pub fps: f64,
    pub duration: f64,
    /// Grid intervals and jerk time steps of the fit kernels ([`FitOptions`]).
    pub fit: FitOptions,
}

impl Sizes {
    /// The sizes of the real benchmark.
    pub const FULL: Sizes = Sizes {
        lattice: 47,
        mesh: [64, 128],
        full: [64, 96],
        fps: 60.0,
        duration: 4.0,
        fit: FitOptions { intervals: topp::DEFAULT_INTERVALS, steps: topp::jerk::STEPS },
    };
    /// Tiny sizes for the smoke test (every kernel runs, in milliseconds).
    pub const SMOKE: Sizes = Sizes {
        lattice: 8,
        mesh: [8, 12],
        full: [8, 10],
        fps: 10.0,
        duration: 1.0,
        fit: FitOptions { intervals: 40, steps: 40 },
    };
}

/// One kernel: its name, the unit it is timed per and how many units one run handles.
#[derive(Clone, Debug, PartialEq)]
pub struct KernelInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub count: usize,
    /// The problem size: points, frames per sequence, or mesh resolution (smaller in smoke
    /// runs than the name says).
    pub size: u32,
}

/// The prepared state of every kernel (scene, curve, targets, buffers).
pub struct Bench {
    sizes: Sizes,
    scene: Scene,
    curve: Curve,
    /// The scene text with r = 0.40 and r = 0.41: a "parameter change" per full recompute.
    variants: [String; 2],
    flip: usize,
    points: Vec<[f64; 3]>,
    regs0: Vec<f64>,
    regs2: Vec<Jet2>,
    mesher: Mesher,
    start: MarchState,
    /// The targets of the velocity and linear sequences, as the sampler makes them.
    vel_targets: Vec<FrameTarget>,
    lin_targets: Vec<FrameTarget>,
    arm: ArmConfig,
    ik_targets: [Vec<Target>; 2],
    /// The arm preset solved, for the `gltf` kernel.
    export: Solution,
    /// [`FIT_SCENE`] without and with `jerk`.
    fit_scenes: [Scene; 2],
}

/// A finite checksum of a point (NaN would make every later sum NaN; keep it visible instead).
fn sum3(p: DVec3) -> f64 {
    p.x + 2.0 * p.y + 3.0 * p.z
}

impl Bench {
    /// Prepare every kernel for the given sizes.
    pub fn new(sizes: Sizes) -> Result<Bench, Error> {
        let variants = [0.40, 0.41].map(|r| scene_json(sizes.fps, sizes.duration, r));
        let scene = Scene::from_json_str(&variants[0])?;
        let curve = scene.curve().clone();

        // Cell centres of an n³ lattice over the bounds (never on the z axis, where the torus'
        // sqrt(x² + y²) has no derivative).
        let n = sizes.lattice.max(1);
        let (lo, hi) = (scene.bounds[0], scene.bounds[1]);
        let step = (hi - lo) / n as f64;
        let mut points = Vec::with_capacity(n * n * n);
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    let c = DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5);
                    points.push((lo + step * c).to_array());
                }
            }
        }

        let mut m = Marcher::new(&curve, scene.max_step());
        let start = m.start(scene.start, scene.reverse)?;
        let vel_targets = velocity_targets(&scene.speed, scene.timing());
        let length = scene.speed.s(scene.duration) - scene.speed.s(0.0);
        let lin_targets = linear_targets(scene.timing(), length);

        let solution = scene.solve()?;
        let targets = |seq: &[Sample]| -> Vec<Target> {
            seq.iter().map(|s| Target { p: s.p, k: s.k, c: s.c_or_zero() }).collect()
        };
        let ik_targets = [targets(&solution.sampling.velocity), targets(&solution.sampling.linear)];

        Ok(Bench {
            sizes,
            scene,
            curve,
            variants,
            flip: 0,
            points,
            regs0: Vec::new(),
            regs2: Vec::new(),
            mesher: Mesher::default(),
            start,
            vel_targets,
            lin_targets,
            arm: solution.arm.config.clone(),
            ik_targets,
            export: Scene::from_json_str(ARM)?.solve()?,
            fit_scenes: [fit_scene(false)?, fit_scene(true)?],
        })
    }

    /// The kernels in run order, with their units per run.
    pub fn kernels(&self) -> Vec<KernelInfo> {
        let pts = self.points.len();
        let frames = self.vel_targets.len();
        let k = |name, unit, count, size| KernelInfo { name, unit, count, size };
        let [m0, m1] = self.sizes.mesh;
        let [f0, f1] = self.sizes.full;
        vec![
            k("expr_value", "point", pts, pts as u32),
            k("expr_jet2", "point", pts, pts as u32),
            k("sample_exact", "sample", frames, frames as u32),
            k("sample_linear", "sample", frames, frames as u32),
            k("sample_taylor", "sample", frames, frames as u32),
            k("mesh_64", "mesh", 1, m0),
            k("mesh_128", "mesh", 1, m1),
            k("ik", "frame", 2 * frames, frames as u32),
            k("full_64", "recompute", 1, f0),
            k("full_96", "recompute", 1, f1),
            k("gltf", "export", 1, self.export.scene.resolution),
            k("fit_second", "fit", 1, self.sizes.fit.intervals as u32),
            k("fit_jerk", "fit", 1, self.sizes.fit.steps as u32),
        ]
    }

    /// The scene, sizes, start and arc-length targets, as JSON, for the JavaScript baseline
    /// (which must do the same work): `{"scene", "lattice", "maxStep", "start", "startTangent",
    /// "velTargets", "velSpeeds" (v, v̇ per frame), "linTargets", "kernels": [{"name", "unit",
    /// "count", "size"}]}`.
    pub fn spec_json(&self) -> String {
        let list = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x.to_string()).collect::<Vec<_>>().join(",");
        let kernels: Vec<String> = self
            .kernels()
            .iter()
            .map(|k| {
                format!(
                    r#"{{"name":"{}","unit":"{}","count":{},"size":{}}}"#,
                    k.name, k.unit, k.count, k.size
                )
            })
            .collect();
        format!(
            r#"{{"scene":{},"lattice":{},"maxStep":{},"start":[{}],"startTangent":[{}],"velTargets":[{}],"velSpeeds":[{}],"linTargets":[{}],"kernels":[{}]}}"#,
            self.variants[0],
            self.sizes.lattice,
            self.scene.max_step(),
            list(&mut self.start.p.to_array().into_iter()),
            list(&mut self.start.t.to_array().into_iter()),
            list(&mut self.vel_targets.iter().map(|t| t.s)),
            list(&mut self.vel_targets.iter().flat_map(|t| [t.v, t.vdot])),
            list(&mut self.lin_targets.iter().map(|t| t.s)),
            kernels.join(",")
        )
    }

    /// Run kernel `name` once; returns its checksum.
    pub fn run(&mut self, name: &str) -> Result<f64, Error> {
        match name {
            "expr_value" => Ok(self.expr_value()),
            "expr_jet2" => Ok(self.expr_jet2()),
            "sample_exact" => self.sample_exact(),
            "sample_linear" => self.sample_linear(),
            "sample_taylor" => self.sample_taylor(),
            "mesh_64" => self.mesh(self.sizes.mesh[0]),
            "mesh_128" => self.mesh(self.sizes.mesh[1]),
            "ik" => Ok(self.ik()),
            "full_64" => self.full(self.sizes.full[0]),
            "full_96" => self.full(self.sizes.full[1]),
            "gltf" => self.gltf(),
            "fit_second" => self.fit(0),
            "fit_jerk" => self.fit(1),
            _ => Err(Error::new(format!("unknown kernel '{name}'"))),
        }
    }

    fn expr_value(&mut self) -> f64 {
        let e: &Expr = self.curve.g.expr();
        let mut sum = 0.0;
        for p in &self.points {
            sum += e.eval(*p, &mut self.regs0);
        }
        sum
    }

    fn expr_jet2(&mut self) -> f64 {
        let e: &Expr = self.curve.g.expr();
        let mut sum = 0.0;
        for p in &self.points {
            let j = e.eval_jet2(*p, &mut self.regs2);
            sum += j.v + j.g[0] + j.g[1] + j.g[2] + j.h.iter().sum::<f64>();
        }
        sum
    }

    /// The sampler's exact march ([`march_to`]) from the start through `targets`.
    fn march(&self, targets: &[FrameTarget], what: &str) -> Result<Vec<Sample>, Error> {
        let mut m = Marcher::new(&self.curve, self.scene.max_step());
        march_to(&mut m, self.start, targets, what)
    }

    fn checksum(samples: &[Sample]) -> f64 {
        samples.iter().map(|s| sum3(s.p) + s.residual).sum()
    }

    fn sample_exact(&self) -> Result<f64, Error> {
        Ok(Self::checksum(&self.march(&self.vel_targets, "velocity")?))
    }

    fn sample_linear(&self) -> Result<f64, Error> {
        Ok(Self::checksum(&self.march(&self.lin_targets, "linear")?))
    }

    /// Positions of the exact velocity samples, x, y, z per frame (a cross-check for the
    /// JavaScript baseline, which implements the same march).
    pub fn exact_positions(&self) -> Result<Vec<f64>, Error> {
        Ok(self.march(&self.vel_targets, "velocity")?.iter().flat_map(|s| s.p.to_array()).collect())
    }

    /// eq. (10) per frame: the sampler's `taylor` method ([`taylor`]).
    fn sample_taylor(&self) -> Result<f64, Error> {
        let mut counts = EvalCounts::default();
        Ok(Self::checksum(&taylor(
            &self.curve,
            self.start,
            &self.vel_targets,
            self.scene.fps,
            false,
            &mut counts,
        )?))
    }

    fn mesh(&mut self, resolution: u32) -> Result<f64, Error> {
        let m = self.mesher.mesh(&self.curve.g, self.scene.bounds, resolution)?;
        Ok(m.positions.len() as f64
            + m.indices.len() as f64
            + m.normals.iter().map(|&x| x as f64).sum::<f64>())
    }

    fn ik(&self) -> f64 {
        let mut sum = 0.0;
        for t in &self.ik_targets {
            for pose in solve_sequence(&self.arm, t) {
                sum += sum3(pose.tip) + sum3(pose.elbow);
            }
        }
        sum
    }

    /// Fit [`FIT_SCENE`] (`which` 1: with jerk); the checksum is the duration plus the knots.
    fn fit(&self, which: usize) -> Result<f64, Error> {
        let f = topp::fit(&self.fit_scenes[which], None, &self.sizes.fit)?;
        Ok(f.duration + f.scene.speed.knots().iter().map(|k| k.t + k.v).sum::<f64>())
    }

    /// Vertex and triangle counts of the g mesh at the first mesh resolution (a cross-check for
    /// the JavaScript mesher, which implements the same algorithm).
    pub fn mesh_counts(&mut self) -> Result<(usize, usize), Error> {
        let m = self.mesher.mesh(&self.curve.g, self.scene.bounds, self.sizes.mesh[0])?;
        Ok((m.positions.len() / 3, m.indices.len() / 3))
    }

    /// The arm preset's glTF file with surfaces, as `Bundle.gltf` makes it (meshes included).
    fn gltf(&mut self) -> Result<f64, Error> {
        let bytes = gltf::to_bytes(&self.export, &GltfOptions::default(), &mut self.mesher)?;
        Ok(bytes.len() as f64 + bytes.iter().step_by(97).map(|&b| b as f64).sum::<f64>())
    }

    /// A full recompute after a parameter change, as the page's worker does it: `solve`
    /// (validate, compile, sample, errors, arm, trace), then both meshes.
    fn full(&mut self, resolution: u32) -> Result<f64, Error> {
        self.flip ^= 1;
        let mut v: serde_json::Value = serde_json::from_str(&self.variants[self.flip]).expect("JSON");
        v["resolution"] = json!(resolution);
        let solution = Scene::from_value(&v)?.solve()?;
        let mut sum = solution.errors.max_residual;
        for which in [Which::G, Which::Q] {
            let m = solution.mesh(&mut self.mesher, which)?;
            sum += (m.positions.len() + m.indices.len()) as f64;
        }
        sum += solution.components.iter().map(|pl| pl.points.len()).sum::<usize>() as f64;
        sum += solution.arm.velocity.iter().chain(&solution.arm.linear).map(|p| sum3(p.tip)).sum::<f64>();
        Ok(sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kernel runs at the smoke sizes and gives a finite checksum.
    #[test]
    fn every_kernel_runs_and_is_finite() {
        let mut b = Bench::new(Sizes::SMOKE).unwrap();
        for k in b.kernels() {
            let c = b.run(k.name).unwrap();
            assert!(c.is_finite(), "{}: checksum {c}", k.name);
            assert!(k.count > 0);
        }
        assert!(b.run("nope").is_err());
        let spec: serde_json::Value = serde_json::from_str(&b.spec_json()).unwrap();
        assert_eq!(spec["velTargets"].as_array().unwrap().len(), 11);
        assert_eq!(spec["velSpeeds"].as_array().unwrap().len(), 22);
        assert_eq!(spec["scene"]["params"]["r"], 0.4);
        assert_eq!(spec["kernels"][5]["name"], "mesh_64");
    }
}
