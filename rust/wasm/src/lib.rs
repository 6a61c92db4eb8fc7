//! wasm-bindgen layer over `velocurve-core`: one handle, [`Velocurve`], that owns a scene and
//! everything computed from it, and hands results to JavaScript as flat typed arrays
//! (copies; the handle keeps nothing borrowed). Errors become `JsError` with the core's
//! one-line message. Call `free()` when the handle is no longer needed.

#[cfg(feature = "bench")]
mod bench;
use js_sys::{Float32Array, Float64Array, Uint32Array};
use velocurve_core::curve::Curve;
use velocurve_core::sampler::{Method, MethodErrors, Sample, Sampling};
use velocurve_core::scene::ArmSequences;
use velocurve_core::trace::{trace_scene, Polyline};
use velocurve_core::{Mesh, Mesher, Scene};
use wasm_bindgen::prelude::*;

/// A scene and its samples, meshes and traced curve.
#[wasm_bindgen]
pub struct Velocurve {
    scene: Option<Scene>,
    curve: Option<Curve>,
    sampling: Option<Sampling>,
    errors: MethodErrors,
    arm: Option<ArmSequences>,
    mesher: Mesher,
    mesh: Mesh,
    polylines: Vec<Polyline>,
    active: usize,
}

impl Default for Velocurve {
    fn default() -> Self {
        Self::new()
    }
}

fn flat(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Float64Array {
    let v: Vec<f64> = samples.iter().map(f).collect();
    Float64Array::from(&v[..])
}

/// One per-frame value of `samples` by name.
fn column(samples: &[Sample], name: &str) -> Result<Float64Array, JsError> {
    let f: fn(&Sample) -> f64 = match name {
        "t" => |s| s.t,
        "s" => |s| s.s,
        "v" => |s| s.v,
        "vdot" => |s| s.vdot,
        "residual" => |s| s.residual,
        _ => return Err(JsError::new(&format!("unknown column '{name}'"))),
    };
    Ok(flat(samples, f))
}

fn positions(samples: &[Sample]) -> Float64Array {
    let v: Vec<f64> = samples.iter().flat_map(|s| s.p.to_array()).collect();
    Float64Array::from(&v[..])
}

#[wasm_bindgen]
impl Velocurve {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Velocurve {
        // A panic is a bug: in debug builds, report it on the console with its message.
        #[cfg(debug_assertions)]
        console_error_panic_hook::set_once();
        Velocurve {
            scene: None,
            curve: None,
            sampling: None,
            errors: MethodErrors::default(),
            arm: None,
            mesher: Mesher::default(),
            mesh: Mesh::default(),
            polylines: Vec::new(),
            active: 0,
        }
    }

    /// Validate and load a scene (JSON text), then sample both sequences. On error the
    /// previous scene stays loaded and the error's message names the field.
    #[wasm_bindgen(js_name = setScene)]
    pub fn set_scene(&mut self, json: &str) -> Result<(), JsError> {
        let scene = Scene::from_json_str(json).map_err(|e| JsError::new(&e.to_string()))?;
        let curve = scene.curve().map_err(|e| JsError::new(&e.to_string()))?;
        let sampling = scene.sample_with(&curve, scene.method).map_err(|e| JsError::new(&e.to_string()))?;
        self.errors = scene.method_errors(&curve, &sampling).map_err(|e| JsError::new(&e.to_string()))?;
        self.arm = Some(scene.arm_poses(&curve, &sampling));
        self.scene = Some(scene);
        self.curve = Some(curve);
        self.sampling = Some(sampling);
        self.polylines.clear();
        Ok(())
    }

    /// The loaded scene in normalised JSON (every key present).
    #[wasm_bindgen(js_name = sceneJson)]
    pub fn scene_json(&self) -> String {
        self.scene.as_ref().map(|s| s.to_json().to_string()).unwrap_or_default()
    }

    fn sampling(&self) -> Result<&Sampling, JsError> {
        self.sampling.as_ref().ok_or_else(|| JsError::new("no scene loaded"))
    }

    /// Number of samples per sequence (N + 1).
    #[wasm_bindgen(js_name = sampleCount)]
    pub fn sample_count(&self) -> usize {
        self.sampling.as_ref().map_or(0, |s| s.velocity.len())
    }

    /// s(duration), the signed arc length travelled.
    pub fn length(&self) -> f64 {
        self.sampling.as_ref().map_or(0.0, |s| s.length)
    }

    /// Velocity samples: x, y, z per frame.
    #[wasm_bindgen(js_name = velocityPositions)]
    pub fn velocity_positions(&self) -> Result<Float64Array, JsError> {
        Ok(positions(&self.sampling()?.velocity))
    }

    /// Linear (equal arc-length) samples: x, y, z per frame.
    #[wasm_bindgen(js_name = linearPositions)]
    pub fn linear_positions(&self) -> Result<Float64Array, JsError> {
        Ok(positions(&self.sampling()?.linear))
    }

    /// Per-frame values of the velocity sequence: `t`, `s`, `v`, `vdot` or `residual`.
    #[wasm_bindgen(js_name = velocityColumn)]
    pub fn velocity_column(&self, name: &str) -> Result<Float64Array, JsError> {
        column(&self.sampling()?.velocity, name)
    }

    /// Per-frame values of the linear sequence: `t`, `s`, `v`, `vdot` (0) or `residual`.
    #[wasm_bindgen(js_name = linearColumn)]
    pub fn linear_column(&self, name: &str) -> Result<Float64Array, JsError> {
        column(&self.sampling()?.linear, name)
    }

    /// The chosen method's errors against the exact method:
    /// `[max residual, max position error, max timing error]` (zeros for `exact` itself, but
    /// its residual).
    pub fn errors(&self) -> Float64Array {
        let e = &self.errors;
        Float64Array::from(&[e.max_residual, e.max_position_error, e.max_timing_error][..])
    }

    /// Singular points crossed, as x, y, z triples.
    #[wasm_bindgen(js_name = singularPoints)]
    pub fn singular_points(&self) -> Float64Array {
        let v: Vec<f64> = self
            .sampling
            .as_ref()
            .map_or(Vec::new(), |s| s.singular_points.iter().flat_map(|p| p.p.to_array()).collect());
        Float64Array::from(&v[..])
    }

    /// The frame at sample `n` of `sequence` ("velocity" or "linear"), for the overlays:
    /// `[p, ∇g, ∇q, k, c, vT·k, ½(vT)²·c, ½v̇T²·k]` as 8 xyz triples (k is the travel tangent),
    /// then `σ, v, v̇, T, t, s, residual`. The three vector terms are those of eq. (10).
    #[wasm_bindgen(js_name = frameData)]
    pub fn frame_data(&self, sequence: &str, n: usize) -> Result<Float64Array, JsError> {
        let v = self.frame_vec(sequence, n).map_err(|e| JsError::new(&e))?;
        Ok(Float64Array::from(&v[..]))
    }

    /// `frameData` for every frame of `sequence`, concatenated (31 numbers per frame).
    #[wasm_bindgen(js_name = frameDataAll)]
    pub fn frame_data_all(&self, sequence: &str) -> Result<Float64Array, JsError> {
        let n = self.sample_count();
        let mut out = Vec::with_capacity(31 * n);
        for i in 0..n {
            out.extend(self.frame_vec(sequence, i).map_err(|e| JsError::new(&e))?);
        }
        Ok(Float64Array::from(&out[..]))
    }

    /// The speed profile sampled at `count` (≥ 2) evenly spaced times over [0, duration]:
    /// `t, v, v̇, s` per time, for the editor's plots.
    #[wasm_bindgen(js_name = speedCurve)]
    pub fn speed_curve(&self, count: usize) -> Float64Array {
        let Some(scene) = &self.scene else { return Float64Array::new_with_length(0) };
        let n = count.clamp(2, 10_000);
        let s0 = scene.speed.s(0.0);
        let mut out = Vec::with_capacity(4 * n);
        for i in 0..n {
            let t = scene.duration * i as f64 / (n - 1) as f64;
            let e = scene.speed.eval(t);
            out.extend_from_slice(&[t, e.v, e.vdot, e.s - s0]);
        }
        Float64Array::from(&out[..])
    }

    /// Mesh surface `which` (0 = g, 1 = q) over the scene bounds at `resolution` cells per
    /// axis; read the result with `meshPositions`, `meshNormals`, `meshIndices`.
    #[wasm_bindgen(js_name = meshSurface)]
    pub fn mesh_surface(&mut self, which: u32, resolution: u32) -> Result<(), JsError> {
        let (Some(scene), Some(curve)) = (&self.scene, &self.curve) else {
            return Err(JsError::new("no scene loaded"));
        };
        let s = if which == 0 { &curve.g } else { &curve.q };
        self.mesh = self.mesher.mesh(s, scene.bounds, resolution).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(())
    }

    #[wasm_bindgen(js_name = meshPositions)]
    pub fn mesh_positions(&self) -> Float32Array {
        Float32Array::from(&self.mesh.positions[..])
    }

    #[wasm_bindgen(js_name = meshNormals)]
    pub fn mesh_normals(&self) -> Float32Array {
        Float32Array::from(&self.mesh.normals[..])
    }

    #[wasm_bindgen(js_name = meshIndices)]
    pub fn mesh_indices(&self) -> Uint32Array {
        Uint32Array::from(&self.mesh.indices[..])
    }

    /// Trace every component of the curve inside the bounds, and the one through the start;
    /// returns the number of components. The active one (through the start) is
    /// `activeComponent()`.
    #[wasm_bindgen(js_name = traceCurve)]
    pub fn trace_curve(&mut self) -> Result<usize, JsError> {
        let (Some(scene), Some(curve)) = (&self.scene, &self.curve) else {
            return Err(JsError::new("no scene loaded"));
        };
        let all = trace_scene(curve, &scene.bounds, scene.start).map_err(|e| JsError::new(&e.to_string()))?;
        self.active = 0;
        self.polylines = all;
        Ok(self.polylines.len())
    }

    #[wasm_bindgen(js_name = activeComponent)]
    pub fn active_component(&self) -> usize {
        self.active
    }

    /// Points of component `i` as x, y, z triples.
    #[wasm_bindgen(js_name = componentPoints)]
    pub fn component_points(&self, i: usize) -> Float64Array {
        let v: Vec<f64> = self
            .polylines
            .get(i)
            .map_or(Vec::new(), |p| p.points.iter().flat_map(|q| q.to_array()).collect());
        Float64Array::from(&v[..])
    }

    /// Whether component `i` is closed.
    #[wasm_bindgen(js_name = componentClosed)]
    pub fn component_closed(&self, i: usize) -> bool {
        self.polylines.get(i).is_some_and(|p| p.closed)
    }

    fn arm_seq(&self, sequence: &str) -> Result<(&ArmSequences, &[velocurve_core::ArmPose]), JsError> {
        let arm = self.arm.as_ref().ok_or_else(|| JsError::new("no scene loaded"))?;
        match sequence {
            "velocity" => Ok((arm, &arm.velocity)),
            "linear" => Ok((arm, &arm.linear)),
            _ => Err(JsError::new(&format!("unknown sequence '{sequence}'"))),
        }
    }

    /// The arm's pose per frame of `sequence`: 14 numbers each, shoulder, elbow, wrist and hand
    /// tip (xyz), then reached (1 or 0) and the distance from the tip to the target.
    #[wasm_bindgen(js_name = armPoses)]
    pub fn arm_poses(&self, sequence: &str) -> Result<Float64Array, JsError> {
        let (_, poses) = self.arm_seq(sequence)?;
        let mut v = Vec::with_capacity(14 * poses.len());
        for p in poses {
            for q in [p.shoulder, p.elbow, p.wrist, p.tip] {
                v.extend_from_slice(&q.to_array());
            }
            v.push(if p.reached { 1.0 } else { 0.0 });
            v.push(p.distance);
        }
        Ok(Float64Array::from(&v[..]))
    }

    /// The arm's motion for `sequence` as a BVH file (the same text as `velocurve bvh`).
    pub fn bvh(&self, sequence: &str) -> Result<String, JsError> {
        let (arm, poses) = self.arm_seq(sequence)?;
        let fps = self.scene.as_ref().map_or(24.0, |s| s.fps);
        Ok(velocurve_core::bvh::write(&arm.config, poses, fps))
    }

    /// The arm configuration in use (the scene's `arm`, or the automatic placement), as JSON.
    #[wasm_bindgen(js_name = armJson)]
    pub fn arm_json(&self) -> String {
        self.arm.as_ref().map(|a| a.config.to_json().to_string()).unwrap_or_default()
    }

    /// The method in use: "exact", "taylor" or "taylor-projected".
    pub fn method(&self) -> String {
        self.sampling.as_ref().map_or(Method::Exact, |s| s.method).name().to_string()
    }
}

impl Velocurve {
    /// The 31 numbers of `frameData` (see there).
    fn frame_vec(&self, sequence: &str, n: usize) -> Result<Vec<f64>, String> {
        let (Some(scene), Some(curve), Some(sm)) = (&self.scene, &self.curve, &self.sampling) else {
            return Err("no scene loaded".into());
        };
        let seq = match sequence {
            "velocity" => &sm.velocity,
            "linear" => &sm.linear,
            _ => return Err(format!("unknown sequence '{sequence}'")),
        };
        let smp = seq.get(n).ok_or_else(|| format!("frame {n} is out of range"))?;
        let f = curve.frame(smp.p);
        let k = if f.k.dot(smp.k) >= 0.0 { f.k } else { -f.k };
        let t = 1.0 / scene.fps;
        let vt = smp.v * t;
        let terms = [vt * k, 0.5 * vt * vt * f.c, 0.5 * smp.vdot * t * t * k];
        let mut out = Vec::with_capacity(31);
        for v in [smp.p, f.grad_g, f.grad_q, k, f.c, terms[0], terms[1], terms[2]] {
            out.extend_from_slice(&v.to_array());
        }
        out.extend_from_slice(&[f.sigma, smp.v, smp.vdot, t, smp.t, smp.s, smp.residual]);
        Ok(out)
    }
}
