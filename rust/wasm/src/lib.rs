//! wasm-bindgen layer over `velocurve-core`: one call per scene.
//!
//! ```js
//! const core = new Velocurve();
//! const b = core.solve(sceneJson);      // Bundle; throws an Error with .field on bad input
//! b.positions(Sequence.Velocity);       // Float64Array, x y z per frame
//! b.frames(Sequence.Linear);            // Float64Array, FrameField.Stride numbers per frame
//! if (b.meshKey !== drawnKey) core.meshes();   // Meshes, only when g, q, params, box or
//!                                               // resolution changed
//! ```
//! [`Velocurve::solve`] runs `Scene::solve` (reusing the previous trace when it can) and returns
//! a [`Bundle`] whose getters copy out every buffer the page draws. The layout of each flat
//! buffer is defined once, here, as a `#[wasm_bindgen]` enum of offsets ([`FrameField`],
//! [`ArmField`], [`SpeedField`], [`SingularField`]) that JavaScript imports by name, after
//! rapier's `DebugRenderBuffers`. No JSON text crosses the boundary but the scene going in:
//! the normalised scene and the arm configuration come out as plain JS objects ([`to_js`]),
//! errors as `Error` objects whose `field` property names the scene field (when there is one).
//! Call `free()` on handles that are no longer needed.
//!
//! # Kinematics, limits and the fastest timing (issue 12)
//! ```js
//! b.kinematics(Sequence.Velocity);   // Float64Array, KinematicsField.Stride numbers per frame
//! b.violations();                    // Float64Array, ViolationField.Stride numbers per run of
//!                                    // frames over a limit (both sequences; empty without limits)
//! const f = core.fit(sceneJson);     // Fitted; throws an Error with .field (limits, limits.jerk,
//! const f = core.fit(sceneJson, 12); //   length, …); the length defaults to one loop
//! f.scene();                         // the fitted scene, a plain object in the scene file's form
//! f.duration; f.length; f.jerk;      // seconds, arc length, whether jerk (third order) was fitted
//! f.phasePlane();                    // Float64Array, PhaseField.Stride numbers per grid point
//! ```
//! [`Bundle::kinematics`] is computed on its first call per sequence (two frame evaluations per
//! sample for dc/ds) and kept; `Velocurve.fit` is the slow call (tens of milliseconds for
//! second-order limits, up to about a second with `jerk`): run it in the worker. A fitted
//! scene is an ordinary scene: pass `JSON.stringify(f.scene())` to `solve`.
//!
//! `fit` and `Fitted` exist only with the cargo feature `fit`, and `Bundle.gltf` only with the
//! feature `gltf`, which the page's main module leaves out: measured (wasm-opt -O3, gzip -9)
//! 142,670 bytes before issue 12, 150,594 with the kinematics and violations getters (main
//! module), 167,621 with `fit` as well; the glTF writer adds ~13 KB more. `scripts/setup.sh`
//! builds the second module beside the first (`--out-dir ../../web/pkg-extra -- --features
//! fit,gltf`); the worker loads it on the first fit or glTF export. It has every export of the
//! main module too.

#[cfg(feature = "bench")]
mod bench;
mod convert;
#[cfg(feature = "fit")]
mod fitted;
mod layouts;

#[cfg(feature = "fit")]
pub use fitted::Fitted;
pub use layouts::*;

use convert::{js_error, to_js};
use js_sys::{Float32Array, Float64Array, Uint32Array, Uint8Array};
use std::rc::Rc;
#[cfg(feature = "gltf")]
use velocurve_core::export::GltfOptions;
use velocurve_core::export::{self, BvhOptions, Up};
use velocurve_core::sampler::taylor_terms;
use velocurve_core::sampler::Sample;
use velocurve_core::solve::Which;
use velocurve_core::{Mesh, Mesher, Scene, Sequence as CoreSequence, Solution};
use wasm_bindgen::prelude::*;

/// The handle: the last solution (so that a speed edit reuses its trace) and the last meshes
/// with their key.
#[wasm_bindgen]
pub struct Velocurve {
    last: Option<Rc<Solution>>,
    mesher: Mesher,
    meshes: Option<(u64, Rc<[Mesh; 2]>)>,
    coarse: Option<(u64, Rc<[Mesh; 2]>)>,
}

impl Default for Velocurve {
    fn default() -> Self {
        Self::new()
    }
}

fn hex(key: u64) -> String {
    format!("{key:016x}")
}

#[wasm_bindgen]
impl Velocurve {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Velocurve {
        // A panic is a bug: in debug builds, report it on the console with its message.
        #[cfg(debug_assertions)]
        console_error_panic_hook::set_once();
        Velocurve { last: None, mesher: Mesher::default(), meshes: None, coarse: None }
    }

    /// Validate and solve a scene (JSON text): samples, errors, arm, trace. On error the
    /// previous solution stays and the thrown `Error` has the message and, when the problem is
    /// one field, `field` (e.g. `"fps"`, `"speed.knots[2]"`).
    pub fn solve(&mut self, json: &str) -> Result<Bundle, JsValue> {
        let scene = Scene::from_json_str(json).map_err(|e| js_error(&e))?;
        let sol = Rc::new(scene.solve_reusing(self.last.as_deref()).map_err(|e| js_error(&e))?);
        self.last = Some(sol.clone());
        Ok(Bundle { sol })
    }

    /// The fastest rest-to-rest timing within the scene's `limits` over arc length `length`
    /// (default: one loop of the start's closed component): `velocurve fit`. Throws an `Error`
    /// with `field` (`limits`, `limits.jerk`, `length`, …) on bad input. Only with the `fit`
    /// feature (see the module docs).
    #[cfg(feature = "fit")]
    pub fn fit(&mut self, json: &str, length: Option<f64>) -> Result<Fitted, JsValue> {
        let scene = Scene::from_json_str(json).map_err(|e| js_error(&e))?;
        let fit = scene.fit(length).map_err(|e| js_error(&e))?;
        Ok(Fitted { fit })
    }

    /// Both surfaces of the last solution, meshed over its box at its resolution; cached by
    /// `Scene::mesh_key`, so calling it again for an unchanged key costs nothing.
    pub fn meshes(&mut self) -> Result<Meshes, JsError> {
        let sol = self.last.as_ref().ok_or_else(|| JsError::new("no scene solved"))?;
        cached(&mut self.meshes, &mut self.mesher, sol, sol.scene.resolution)
    }

    /// Both surfaces of the last solution at [`coarse_resolution`] of its resolution: what the
    /// page draws while the scene changes in quick succession (a slider drag), where a frame's
    /// cost in software WebGL is the surfaces' triangles (a quarter of them here). Cached by
    /// `Scene::mesh_key` as [`Velocurve::meshes`] is.
    #[wasm_bindgen(js_name = coarseMeshes)]
    pub fn coarse_meshes(&mut self) -> Result<Meshes, JsError> {
        let sol = self.last.as_ref().ok_or_else(|| JsError::new("no scene solved"))?;
        cached(&mut self.coarse, &mut self.mesher, sol, coarse_resolution(sol.scene.resolution))
    }
}

/// g and q of `sol` meshed at `resolution`, from `slot` when it holds them for the scene's mesh
/// key (then at no cost), else meshed and kept there.
fn cached(
    slot: &mut Option<(u64, Rc<[Mesh; 2]>)>,
    mesher: &mut Mesher,
    sol: &Solution,
    resolution: u32,
) -> Result<Meshes, JsError> {
    let key = sol.scene.mesh_key();
    if let Some((k, m)) = slot {
        if *k == key {
            return Ok(Meshes { key, meshes: m.clone() });
        }
    }
    let mut one = |which| sol.mesh_at(mesher, which, resolution).map_err(|e| JsError::new(&e.to_string()));
    let meshes = Rc::new([one(Which::G)?, one(Which::Q)?]);
    *slot = Some((key, meshes.clone()));
    Ok(Meshes { key, meshes })
}

/// The resolution of the coarse meshes ([`Velocurve::coarse_meshes`]) for a scene's
/// `resolution`: half of it, rounded up, and at least 2 (the same mesh below 4).
pub fn coarse_resolution(resolution: u32) -> u32 {
    resolution.div_ceil(2).max(2)
}

#[cfg(test)]
mod tests {
    #[test]
    fn coarse_resolution_halves_rounding_up() {
        let got: Vec<u32> = [2, 3, 4, 5, 47, 48, 256].map(super::coarse_resolution).to_vec();
        assert_eq!(got, [2, 2, 2, 3, 24, 24, 128]);
    }
}

/// Everything computed for one scene ([`Solution`]), read through typed-array getters.
#[wasm_bindgen]
pub struct Bundle {
    sol: Rc<Solution>,
}

fn positions(samples: &[Sample]) -> Float64Array {
    let v: Vec<f64> = samples.iter().flat_map(|s| s.p.to_array()).collect();
    Float64Array::from(&v[..])
}

/// The [`FrameField`] record of one sample at frame period `period`.
fn frame_record(smp: &Sample, period: f64, out: &mut Vec<f64>) {
    let f = &smp.frame;
    let k = smp.travel_k();
    let terms = taylor_terms(f, k, smp.v, smp.vdot, period);
    for v in [smp.p, f.grad_g, f.grad_q, k, f.c, terms[0], terms[1], terms[2]] {
        out.extend_from_slice(&v.to_array());
    }
    out.extend_from_slice(&[f.sigma, smp.v, smp.vdot, period, smp.t, smp.s, smp.residual]);
}

#[wasm_bindgen]
impl Bundle {
    /// Samples per sequence (N + 1).
    #[wasm_bindgen(getter)]
    pub fn count(&self) -> usize {
        self.sol.sampling.velocity.len()
    }

    /// s(duration) − s(0), the signed arc length travelled.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> f64 {
        self.sol.sampling.length
    }

    #[wasm_bindgen(getter)]
    pub fn method(&self) -> Method {
        self.sol.sampling.method.into()
    }

    #[wasm_bindgen(getter)]
    pub fn fps(&self) -> f64 {
        self.sol.scene.fps
    }

    #[wasm_bindgen(getter)]
    pub fn duration(&self) -> f64 {
        self.sol.scene.duration
    }

    /// What the meshes depend on (compare with the drawn meshes' key).
    #[wasm_bindgen(getter, js_name = meshKey)]
    pub fn mesh_key(&self) -> String {
        hex(self.sol.scene.mesh_key())
    }

    /// What the traced components depend on.
    #[wasm_bindgen(getter, js_name = traceKey)]
    pub fn trace_key(&self) -> String {
        hex(self.sol.scene.trace_key())
    }

    /// The scene as solved, normalised (every key present), as a plain object.
    pub fn scene(&self) -> JsValue {
        to_js(&self.sol.scene.to_json())
    }

    /// The arm in use (the scene's, or the automatic placement), as a plain object in the
    /// scene file's `arm` form.
    #[wasm_bindgen(js_name = armConfig)]
    pub fn arm_config(&self) -> JsValue {
        to_js(&self.sol.arm.config.to_json())
    }

    /// The box [xmin, ymin, zmin, xmax, ymax, zmax].
    pub fn bounds(&self) -> Float64Array {
        let [lo, hi] = self.sol.scene.bounds;
        Float64Array::from(&[lo.x, lo.y, lo.z, hi.x, hi.y, hi.z][..])
    }

    /// Positions of `seq`'s samples, x y z per frame.
    pub fn positions(&self, seq: Sequence) -> Float64Array {
        positions(self.sol.samples(seq.into()))
    }

    /// Positions of the exact velocity samples, the reference when the method is not exact
    /// (equal to `positions(Velocity)` when it is).
    #[wasm_bindgen(js_name = exactPositions)]
    pub fn exact_positions(&self) -> Float64Array {
        positions(self.sol.exact_samples())
    }

    /// Every frame of `seq` in the [`FrameField`] layout.
    pub fn frames(&self, seq: Sequence) -> Float64Array {
        let samples = self.sol.samples(seq.into());
        let period = 1.0 / self.sol.scene.fps;
        let mut out = Vec::with_capacity(FrameField::Stride as usize * samples.len());
        for smp in samples {
            frame_record(smp, period, &mut out);
        }
        Float64Array::from(&out[..])
    }

    /// The arm's pose per frame of `seq` in the [`ArmField`] layout.
    pub fn arm(&self, seq: Sequence) -> Float64Array {
        let poses = self.sol.poses(seq.into());
        let mut v = Vec::with_capacity(ArmField::Stride as usize * poses.len());
        for p in poses {
            for q in [p.shoulder, p.elbow, p.wrist, p.tip] {
                v.extend_from_slice(&q.to_array());
            }
            v.push(if p.reached { 1.0 } else { 0.0 });
            v.push(p.distance);
        }
        Float64Array::from(&v[..])
    }

    /// The speed profile at `count` (2 to 10,000) evenly spaced times, [`SpeedField`] layout.
    #[wasm_bindgen(js_name = speedCurve)]
    pub fn speed_curve(&self, count: usize) -> Float64Array {
        let v: Vec<f64> = self.sol.speed_curve(count).iter().flat_map(|p| [p.t, p.v, p.vdot, p.s]).collect();
        Float64Array::from(&v[..])
    }

    /// Largest residual of the method's samples (distance off the curve).
    #[wasm_bindgen(getter, js_name = maxResidual)]
    pub fn max_residual(&self) -> f64 {
        self.sol.errors.max_residual
    }

    /// Largest |p_method − p_exact| (0 for exact).
    #[wasm_bindgen(getter, js_name = maxPositionError)]
    pub fn max_position_error(&self) -> f64 {
        self.sol.errors.max_position_error
    }

    /// Largest timing error, as arc length (0 for exact).
    #[wasm_bindgen(getter, js_name = maxTimingError)]
    pub fn max_timing_error(&self) -> f64 {
        self.sol.errors.max_timing_error
    }

    /// The method's errors against exact per frame, [`ErrorField`] layout (empty for exact).
    #[wasm_bindgen(js_name = frameErrors)]
    pub fn frame_errors(&self) -> Float64Array {
        let v: Vec<f64> = self.sol.frame_errors.iter().flat_map(|e| [e.position, e.timing]).collect();
        Float64Array::from(&v[..])
    }

    /// Whether the box was fitted to the curve (`"bounds": "auto"`).
    #[wasm_bindgen(getter, js_name = boundsAuto)]
    pub fn bounds_auto(&self) -> bool {
        self.sol.scene.auto_bounds.is_some()
    }

    /// Whether an automatic box stopped at its size limit (the curve or the motion leaves it).
    #[wasm_bindgen(getter, js_name = boundsClipped)]
    pub fn bounds_clipped(&self) -> bool {
        self.sol.scene.auto_bounds.is_some_and(|a| a.clipped)
    }

    /// Singular points crossed, [`SingularField`] layout.
    #[wasm_bindgen(js_name = singularPoints)]
    pub fn singular_points(&self) -> Float64Array {
        let v: Vec<f64> = self
            .sol
            .sampling
            .singular_points
            .iter()
            .flat_map(|p| {
                [p.p.x, p.p.y, p.p.z, p.s, p.sigma, f64::from(u8::from(p.crossing)), p.crossings as f64]
            })
            .collect();
        Float64Array::from(&v[..])
    }

    /// Every traced component's points, x y z, one after the other; component i is points
    /// `componentStarts()[i] .. componentStarts()[i + 1]`. Component 0 passes through the start.
    #[wasm_bindgen(js_name = componentPoints)]
    pub fn component_points(&self) -> Float64Array {
        let v: Vec<f64> =
            self.sol.components.iter().flat_map(|c| c.points.iter().flat_map(|p| p.to_array())).collect();
        Float64Array::from(&v[..])
    }

    /// Point offsets of the components (one more than their number).
    #[wasm_bindgen(js_name = componentStarts)]
    pub fn component_starts(&self) -> Uint32Array {
        let mut v = vec![0u32];
        for c in &self.sol.components {
            v.push(v[v.len() - 1] + c.points.len() as u32);
        }
        Uint32Array::from(&v[..])
    }

    /// 1 where a component is closed.
    #[wasm_bindgen(js_name = componentClosed)]
    pub fn component_closed(&self) -> Uint8Array {
        let v: Vec<u8> = self.sol.components.iter().map(|c| u8::from(c.closed)).collect();
        Uint8Array::from(&v[..])
    }

    /// The arm's motion along `seq` as a BVH file (the text of `velocurve bvh`).
    pub fn bvh(&self, seq: Sequence) -> String {
        export::bvh::to_string(&self.sol, &BvhOptions { sequence: seq.into(), up: Up::Z })
    }

    /// The arm's motion along `seq` as BVH with options `{up: 'z' | 'y'}` (default `'z'`, the
    /// scene's axes; `'y'`: (x, y, z) ↦ (x, z, −y), the text of `velocurve bvh --up y`).
    #[wasm_bindgen(js_name = bvhWith)]
    pub fn bvh_with(&self, seq: Sequence, options: JsValue) -> Result<String, JsError> {
        let up = match js_sys::Reflect::get(&options, &"up".into()).ok().and_then(|v| v.as_string()) {
            None => Up::Z,
            Some(s) => {
                Up::parse(&s).ok_or_else(|| JsError::new(&format!("up: expected 'z' or 'y', got '{s}'")))?
            }
        };
        Ok(export::bvh::to_string(&self.sol, &BvhOptions { sequence: seq.into(), up }))
    }

    /// The scene as binary glTF 2.0 (the bytes of `velocurve gltf`), options `{surfaces: bool}`
    /// (default true: both surfaces meshed at the scene's resolution, which is most of the time
    /// and size). Only with the feature `gltf` (the page's second module).
    #[cfg(feature = "gltf")]
    pub fn gltf(&self, options: JsValue) -> Result<Uint8Array, JsError> {
        let surfaces = js_sys::Reflect::get(&options, &"surfaces".into()).ok().and_then(|v| v.as_bool());
        let options = GltfOptions { surfaces: surfaces.unwrap_or(true) };
        let bytes = export::gltf::to_bytes(&self.sol, &options, &mut Mesher::default())
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Uint8Array::from(&bytes[..]))
    }

    /// Both sequences as CSV (the text of `velocurve sample --format csv`).
    pub fn csv(&self) -> String {
        export::csv::to_string(&self.sol)
    }

    /// The kinematics of `seq`'s frames in the [`KinematicsField`] layout (computed on the
    /// first call per sequence).
    pub fn kinematics(&self, seq: Sequence) -> Float64Array {
        let kin = self.sol.kinematics(seq.into());
        let mut v = Vec::with_capacity(KinematicsField::Stride as usize * kin.len());
        for k in kin {
            for x in [k.velocity, k.acceleration, k.jerk] {
                v.extend_from_slice(&x.to_array());
            }
            v.extend_from_slice(&[
                k.a_t,
                k.a_n,
                k.acceleration.length(),
                k.jerk.length(),
                k.velocity.length(),
            ]);
            for a in [&k.joint_angle, &k.joint_rate, &k.joint_acc] {
                v.extend_from_slice(a);
            }
        }
        Float64Array::from(&v[..])
    }

    /// Every run of frames over a limit of the scene, both sequences, [`ViolationField`]
    /// layout; empty when the scene has no `limits`.
    pub fn violations(&self) -> Float64Array {
        let v: Vec<f64> = self
            .sol
            .violations()
            .iter()
            .flat_map(|sv| {
                let seq = match sv.sequence {
                    CoreSequence::Velocity => Sequence::Velocity,
                    CoreSequence::Linear => Sequence::Linear,
                };
                let w = sv.violation;
                [
                    seq as u8 as f64,
                    w.limit as u8 as f64,
                    w.first_frame as f64,
                    w.last_frame as f64,
                    w.max,
                    w.max_ratio,
                ]
            })
            .collect();
        Float64Array::from(&v[..])
    }

    /// Whether the scene has `limits`.
    #[wasm_bindgen(getter, js_name = hasLimits)]
    pub fn has_limits(&self) -> bool {
        self.sol.scene.limits.is_some()
    }

    /// Counted work of the solve (see `SolveStats`): expressions compiled, Hessian evaluations
    /// while sampling, accepted substeps, eq. (10) steps, and whether the trace was reused —
    /// `[compiles, samplingHessians, substeps, eq10Steps, traceHessians, traceReused]`.
    pub fn stats(&self) -> Float64Array {
        let s = self.sol.stats;
        let v = [
            s.compiles as f64,
            s.sampling_hessians as f64,
            s.substeps as f64,
            s.eq10_steps as f64,
            s.trace_hessians as f64,
            f64::from(u8::from(s.trace_reused)),
        ];
        Float64Array::from(&v[..])
    }
}

/// Both surface meshes of a solution (g then q).
#[wasm_bindgen]
pub struct Meshes {
    key: u64,
    meshes: Rc<[Mesh; 2]>,
}

#[wasm_bindgen]
impl Meshes {
    /// The `Bundle.meshKey` these meshes belong to.
    #[wasm_bindgen(getter)]
    pub fn key(&self) -> String {
        hex(self.key)
    }

    /// Vertex positions, x y z per vertex.
    pub fn positions(&self, which: SurfaceId) -> Float32Array {
        Float32Array::from(&self.meshes[which as usize].positions[..])
    }

    /// Unit normals, one per vertex.
    pub fn normals(&self, which: SurfaceId) -> Float32Array {
        Float32Array::from(&self.meshes[which as usize].normals[..])
    }

    /// Triangle vertex indices.
    pub fn indices(&self, which: SurfaceId) -> Uint32Array {
        Uint32Array::from(&self.meshes[which as usize].indices[..])
    }
}
