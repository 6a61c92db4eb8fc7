//! The page's bundle: [`Bundle::pack`] hands out everything one solved scene draws as ONE plain
//! JS object, and its object literal (below) is the one list of the bundle's fields; the page's
//! JSDoc of the same object is web/src/compute/bundle.js. After rapier's `DebugRenderPipeline`:
//! one call fills flat buffers (through one reused scratch buffer), whose record layouts are
//! the enums of `layouts.rs`.
//!
//! The bundle, field by field (in this order; "xyz" = three numbers per point):
//!
//! - `scene`: the scene as solved, normalised (every key present), a plain object
//! - `count`: samples per sequence (N + 1)
//! - `length`: s(duration) − s(0), the signed arc length travelled
//! - `method`: `'exact'`, `'taylor'` or `'taylor-projected'`
//! - `meshKey`: what the meshes depend on, hex ([`crate::Velocurve::meshes`])
//! - `meshes`: `null`: the worker sets it to the [`Meshes::pack`] of the meshes and the coarse meshes
//!   when the page does not draw `meshKey`
//! - `traceKey`: what the traced components depend on, hex
//! - `trace`: `{components: Float64Array[] (xyz), closed: boolean[], active: 0}`, `null` when the page
//!   draws `traceKey` already
//! - `velocity`, `linear`: the two sequences, each `{positions, t, s, v, vdot, residual, frames, arm,
//!   chord}`: Float64Arrays of xyz per frame, the per-frame time, arc length, speed, v̇ (`null` for
//!   `linear`) and residual, the [`FrameField`] and [`ArmField`] records, and the chord length from each
//!   frame's point to the next
//! - `exact`: the exact velocity samples (xyz), `null` when the method is exact
//! - `speed`: [`SPEED_POINTS`] evenly spaced points of v(t), [`SpeedField`] records
//! - `errors`: Float64Array [max residual, max position error, max timing error]
//! - `frameErrors`: [`ErrorField`] records per velocity frame (empty for exact)
//! - `bounds`: Float64Array [xmin, ymin, zmin, xmax, ymax, zmax]
//! - `boundsAuto`: whether the box was fitted to the curve (`"bounds": "auto"`)
//! - `boundsClipped`: whether an automatic box stopped at its size limit
//! - `singular`: [`SingularField`] records of the singular points crossed
//! - `arm`: the arm in use (the scene's or the automatic placement), a plain object in the scene file's
//!   `arm` form
//! - `limits`: `{velocity, linear, violations}`: [`KinematicsField`] records per sequence and
//!   [`ViolationField`] records; `null` without `limits`
//! - `stats`: `[compiles, samplingHessians, substeps, eq10Steps, traceHessians, traceReused]`, an array
//!   of numbers
//! - `hasBvh`: `true` (the BVH export applies)
//!
//! The worker adds `calls` and `memory` (its own counts), then transfers every buffer.

use crate::convert::to_js;
use crate::{hex, Bundle, Meshes};
use crate::{ArmField, FrameField, Sequence, SurfaceId};
#[cfg(doc)]
use crate::{ErrorField, KinematicsField, SingularField, SpeedField, ViolationField};
use js_sys::{Array, Float32Array, Float64Array, Object, Reflect, Uint32Array};
use velocurve_core::sampler::{taylor_terms, Method as CoreMethod, Sample};
use velocurve_core::ArmPose;
use velocurve_core::{Sequence as CoreSequence, Solution};
use wasm_bindgen::prelude::*;

/// Points of the bundle's speed curve (`speed`), for the speed editor and the plots.
pub const SPEED_POINTS: usize = 401;

/// `o[key] = value` (setting a property of a fresh plain object cannot fail).
fn set(o: &Object, key: &str, value: impl Into<JsValue>) {
    let _ = Reflect::set(o, &JsValue::from_str(key), &value.into());
}

/// A plain object of `fields`, in their order.
fn object<const N: usize>(fields: [(&str, JsValue); N]) -> Object {
    let o = Object::new();
    for (k, v) in fields {
        set(&o, k, v);
    }
    o
}

/// The scratch buffer every flat array of one pack is written to, then copied out of.
#[derive(Default)]
struct Packer {
    buf: Vec<f64>,
}

impl Packer {
    /// A Float64Array of what `fill` writes.
    fn f64s(&mut self, fill: impl FnOnce(&mut Vec<f64>)) -> Float64Array {
        self.buf.clear();
        fill(&mut self.buf);
        Float64Array::from(&self.buf[..])
    }

    /// A Float64Array of `f` of each sample (one per-frame column).
    fn column(&mut self, samples: &[Sample], f: fn(&Sample) -> f64) -> JsValue {
        self.f64s(|v| v.extend(samples.iter().map(f))).into()
    }
}

/// xyz of every sample.
fn fill_positions(samples: &[Sample], out: &mut Vec<f64>) {
    out.extend(samples.iter().flat_map(|s| s.p.to_array()));
}

/// The [`FrameField`] record of every sample at frame period `period`.
fn fill_frames(samples: &[Sample], period: f64, out: &mut Vec<f64>) {
    out.reserve(FrameField::Stride as usize * samples.len());
    for smp in samples {
        let f = &smp.frame;
        let k = smp.travel_k();
        let terms = taylor_terms(f, k, smp.v, smp.vdot, period);
        for v in [smp.p, f.grad_g, f.grad_q, k, f.c, terms[0], terms[1], terms[2]] {
            out.extend_from_slice(&v.to_array());
        }
        out.extend_from_slice(&[f.sigma, smp.v, smp.vdot, period, smp.t, smp.s, smp.residual]);
    }
}

/// The [`ArmField`] record of every pose.
fn fill_arm(poses: &[ArmPose], out: &mut Vec<f64>) {
    out.reserve(ArmField::Stride as usize * poses.len());
    for p in poses {
        for q in [p.shoulder, p.elbow, p.wrist, p.tip] {
            out.extend_from_slice(&q.to_array());
        }
        out.push(if p.reached { 1.0 } else { 0.0 });
        out.push(p.distance);
    }
}

/// `Math.hypot(x, y, z)` as V8 computes it (each term over the largest, summed with Kahan's
/// compensation), so that the chords are the very numbers the page computed before them.
fn hypot3(xyz: [f64; 3]) -> f64 {
    let abs = xyz.map(f64::abs);
    if abs.iter().any(|a| a.is_infinite()) {
        return f64::INFINITY;
    }
    if abs.iter().any(|a| a.is_nan()) {
        return f64::NAN;
    }
    let max = abs.into_iter().fold(0.0, f64::max);
    if max == 0.0 {
        return 0.0;
    }
    let (mut sum, mut compensation) = (0.0, 0.0);
    for a in abs {
        let n = a / max;
        let summand = n * n - compensation;
        let preliminary = sum + summand;
        compensation = (preliminary - sum) - summand;
        sum = preliminary;
    }
    sum.sqrt() * max
}

/// The chord length from each sample's point to the next (one fewer than the samples): what the
/// eye sees as the spacing of the markers.
fn fill_chords(samples: &[Sample], out: &mut Vec<f64>) {
    out.extend(samples.windows(2).map(|w| hypot3((w[1].p - w[0].p).to_array())));
}

/// The [`KinematicsField`] record of every frame of `seq`.
fn fill_kinematics(sol: &Solution, seq: CoreSequence, out: &mut Vec<f64>) {
    for k in sol.kinematics(seq) {
        for x in [k.velocity, k.acceleration, k.jerk] {
            out.extend_from_slice(&x.to_array());
        }
        out.extend_from_slice(&[k.a_t, k.a_n, k.acceleration.length(), k.jerk.length(), k.velocity.length()]);
        for a in [&k.joint_angle, &k.joint_rate, &k.joint_acc] {
            out.extend_from_slice(a);
        }
    }
}

/// The [`ViolationField`] record of every run of frames over a limit, both sequences.
fn fill_violations(sol: &Solution, out: &mut Vec<f64>) {
    for sv in sol.violations() {
        let seq = match sv.sequence {
            CoreSequence::Velocity => Sequence::Velocity,
            CoreSequence::Linear => Sequence::Linear,
        };
        let w = sv.violation;
        out.extend_from_slice(&[
            seq as u8 as f64,
            w.limit as u8 as f64,
            w.first_frame as f64,
            w.last_frame as f64,
            w.max,
            w.max_ratio,
        ]);
    }
}

/// One sequence's fields (see the table above).
fn sequence(p: &mut Packer, sol: &Solution, seq: CoreSequence) -> Object {
    let samples = sol.samples(seq);
    let period = 1.0 / sol.scene.fps;
    let vdot = match seq {
        CoreSequence::Velocity => p.column(samples, |s| s.vdot),
        CoreSequence::Linear => JsValue::NULL,
    };
    object([
        ("positions", p.f64s(|v| fill_positions(samples, v)).into()),
        ("t", p.column(samples, |s| s.t)),
        ("s", p.column(samples, |s| s.s)),
        ("v", p.column(samples, |s| s.v)),
        ("vdot", vdot),
        ("residual", p.column(samples, |s| s.residual)),
        ("frames", p.f64s(|v| fill_frames(samples, period, v)).into()),
        ("arm", p.f64s(|v| fill_arm(sol.poses(seq), v)).into()),
        ("chord", p.f64s(|v| fill_chords(samples, v)).into()),
    ])
}

/// The traced components: `{components, closed, active}`.
fn pack_trace(p: &mut Packer, sol: &Solution) -> Object {
    let components: Array = sol
        .components
        .iter()
        .map(|c| p.f64s(|v| v.extend(c.points.iter().flat_map(|q| q.to_array()))))
        .collect();
    let closed: Array = sol.components.iter().map(|c| JsValue::from_bool(c.closed)).collect();
    object([("components", components.into()), ("closed", closed.into()), ("active", 0.into())])
}

#[wasm_bindgen]
impl Bundle {
    /// The page's whole bundle (the fields in this module's docs), the traced components left
    /// out (`trace: null`) when `drawnTraceKey` is this bundle's `traceKey`.
    pub fn pack(&self, drawn_trace_key: Option<String>) -> Object {
        let sol = &*self.sol;
        let scene = &sol.scene;
        let mut p = Packer::default();
        let trace_key = hex(scene.trace_key());
        let trace = match drawn_trace_key {
            Some(k) if k == trace_key => JsValue::NULL,
            _ => pack_trace(&mut p, sol).into(),
        };
        let method = sol.sampling.method;
        let exact = match method {
            CoreMethod::Exact => JsValue::NULL,
            _ => p.f64s(|v| fill_positions(sol.exact_samples(), v)).into(),
        };
        let e = &sol.errors;
        let [lo, hi] = scene.bounds;
        let s = sol.stats;
        let stats = [
            s.compiles as f64,
            s.sampling_hessians as f64,
            s.substeps as f64,
            s.eq10_steps as f64,
            s.trace_hessians as f64,
            f64::from(u8::from(s.trace_reused)),
        ];
        let limits = match scene.limits {
            None => JsValue::NULL,
            Some(_) => object([
                ("velocity", p.f64s(|v| fill_kinematics(sol, CoreSequence::Velocity, v)).into()),
                ("linear", p.f64s(|v| fill_kinematics(sol, CoreSequence::Linear, v)).into()),
                ("violations", p.f64s(|v| fill_violations(sol, v)).into()),
            ])
            .into(),
        };
        let speed = sol.speed_curve(SPEED_POINTS);
        let singular = &sol.sampling.singular_points;
        object([
            ("scene", to_js(&scene.to_json())),
            ("count", (sol.sampling.velocity.len() as f64).into()),
            ("length", sol.sampling.length.into()),
            ("method", method_name(method).into()),
            ("meshKey", hex(scene.mesh_key()).into()),
            ("meshes", JsValue::NULL),
            ("traceKey", trace_key.into()),
            ("trace", trace),
            ("velocity", sequence(&mut p, sol, CoreSequence::Velocity).into()),
            ("linear", sequence(&mut p, sol, CoreSequence::Linear).into()),
            ("exact", exact),
            ("speed", p.f64s(|v| v.extend(speed.iter().flat_map(|q| [q.t, q.v, q.vdot, q.s]))).into()),
            (
                "errors",
                Float64Array::from(&[e.max_residual, e.max_position_error, e.max_timing_error][..]).into(),
            ),
            (
                "frameErrors",
                p.f64s(|v| v.extend(sol.frame_errors.iter().flat_map(|e| [e.position, e.timing]))).into(),
            ),
            ("bounds", Float64Array::from(&[lo.x, lo.y, lo.z, hi.x, hi.y, hi.z][..]).into()),
            ("boundsAuto", scene.auto_bounds.is_some().into()),
            ("boundsClipped", scene.auto_bounds.is_some_and(|a| a.clipped).into()),
            (
                "singular",
                p.f64s(|v| {
                    v.extend(singular.iter().flat_map(|q| {
                        [
                            q.p.x,
                            q.p.y,
                            q.p.z,
                            q.s,
                            q.sigma,
                            f64::from(u8::from(q.crossing)),
                            q.crossings as f64,
                        ]
                    }))
                })
                .into(),
            ),
            ("arm", to_js(&sol.arm.config.to_json())),
            ("limits", limits),
            ("stats", stats.into_iter().map(JsValue::from_f64).collect::<Array>().into()),
            ("hasBvh", JsValue::TRUE),
        ])
    }
}

/// The scene file's name of a method.
fn method_name(m: CoreMethod) -> &'static str {
    match m {
        CoreMethod::Exact => "exact",
        CoreMethod::Taylor => "taylor",
        CoreMethod::TaylorProjected => "taylor-projected",
    }
}

#[wasm_bindgen]
impl Meshes {
    /// Both meshes, g then q, each `{positions, normals, indices}` (Float32Array xyz per vertex,
    /// Float32Array unit normals, Uint32Array triangle vertex indices). Frees the handle.
    pub fn pack(self) -> Array {
        [SurfaceId::G, SurfaceId::Q]
            .into_iter()
            .map(|w| {
                let m = &self.meshes[w as usize];
                JsValue::from(object([
                    ("positions", Float32Array::from(&m.positions[..]).into()),
                    ("normals", Float32Array::from(&m.normals[..]).into()),
                    ("indices", Uint32Array::from(&m.indices[..]).into()),
                ]))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::hypot3;

    /// The chord's hypot is √(x² + y² + z²), exact where that is, and 0 / ∞ / NaN at the edges.
    #[test]
    fn hypot3_is_the_euclidean_length() {
        assert_eq!(hypot3([3.0, 4.0, 12.0]), 13.0);
        assert_eq!(hypot3([0.0, -2.0, 0.0]), 2.0);
        assert_eq!(hypot3([0.0, 0.0, 0.0]), 0.0);
        assert_eq!(hypot3([1.0, f64::NEG_INFINITY, f64::NAN]), f64::INFINITY);
        assert!(hypot3([1.0, f64::NAN, 0.0]).is_nan());
        assert_eq!(hypot3([1e300, 1e300, 0.0]), 1e300 * 2f64.sqrt());
    }
}
