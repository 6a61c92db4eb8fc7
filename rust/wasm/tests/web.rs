//! The exported API running inside headless Chromium (`wasm-pack test --headless --chrome`).
//! (They use JS types, so they are compiled for wasm32 only.)
#![cfg(target_arch = "wasm32")]

use js_sys::{Array, Float32Array, Float64Array, Object, Reflect, Uint32Array};
use velocurve_wasm::{ArmField, Bundle, FrameField, Sequence, Velocurve, SPEED_POINTS};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const SCENE: &str = include_str!("../../../tests/fixtures/sphere-plane.json");

fn solve(h: &mut Velocurve, scene: &str) -> Bundle {
    h.solve(scene).map_err(|_| "solve failed").unwrap()
}

/// The value at `path` (keys and indices joined by dots, e.g. `"velocity.positions"`) of `v`.
fn get(v: &JsValue, path: &str) -> JsValue {
    path.split('.').fold(v.clone(), |o, k| Reflect::get(&o, &k.into()).unwrap())
}

/// The Float64Array at `path` of `v`, copied out.
fn f64s(v: &JsValue, path: &str) -> Vec<f64> {
    get(v, path).dyn_into::<Float64Array>().unwrap_or_else(|_| panic!("{path}: not a Float64Array")).to_vec()
}

/// The Uint32Array at `path` of `v`, copied out.
fn u32s(v: &JsValue, path: &str) -> Vec<u32> {
    get(v, path).dyn_into::<Uint32Array>().unwrap_or_else(|_| panic!("{path}: not a Uint32Array")).to_vec()
}

/// The whole bundle of `b`, with its trace.
fn pack(b: &Bundle) -> JsValue {
    b.pack(None).into()
}

/// The keys of the plain object `v`, in order.
fn keys(v: &JsValue) -> Vec<String> {
    Object::keys(v.unchecked_ref::<Object>()).iter().map(|k| k.as_string().unwrap()).collect()
}

/// The fixture: sphere ∩ plane z = 0.6 (circle of radius 0.8), v = 0.5 + 0.5 t for 2 s at
/// 24 fps, stepped by eq. (10).
#[wasm_bindgen_test]
fn samples_the_fixture() {
    let mut h = Velocurve::new();
    let b = pack(&solve(&mut h, SCENE));
    assert_eq!(get(&b, "count").as_f64(), Some(49.0));
    let p = f64s(&b, "velocity.positions");
    assert_eq!(p.len(), 49 * 3);
    assert_eq!(&p[0..3], &[0.8, 0.0, 0.6]);
    // One eq. (10) step by hand: k = (0, -1, 0), c = (-1.25, 0, 0), v = v' = 0.5, T = 1/24.
    let t = 1.0 / 24.0;
    let y = -(0.5 * t + 0.5 * 0.5 * t * t);
    let x = 0.8 - 0.5 * (0.5 * t) * (0.5 * t) * 1.25;
    assert!((p[3] - x).abs() < 1e-15 && (p[4] - y).abs() < 1e-15, "got ({}, {})", p[3], p[4]);
    // Linear samples lie on the circle, the last at arc length s(2) = 2.
    let l = f64s(&b, "linear.positions");
    let (lx, ly) = (l[48 * 3], l[48 * 3 + 1]);
    let th = -2.0f64 / 0.8;
    assert!((lx - 0.8 * th.cos()).abs() < 1e-10 && (ly - 0.8 * th.sin()).abs() < 1e-10);
    assert_eq!(get(&b, "length").as_f64(), Some(2.0));
}

#[wasm_bindgen_test]
fn bad_scene_keeps_the_previous_one() {
    let mut h = Velocurve::new();
    solve(&mut h, SCENE);
    let err = h.solve(&SCENE.replace("z - 0.6", "z - sinn(0.6)")).err().expect("an error");
    // The error names its field as data, not only in the text.
    let field = js_sys::Reflect::get(&err, &"field".into()).unwrap();
    assert_eq!(field.as_string().as_deref(), Some("surfaces.q"));
    let message = js_sys::Reflect::get(&err, &"message".into()).unwrap().as_string().unwrap();
    assert!(message.starts_with("surfaces.q: unknown function 'sinn'"), "{message}");
    // The previous solution stays: meshes still come from it.
    assert!(h.meshes().is_ok());
}

#[wasm_bindgen_test]
fn meshes_and_traces() {
    let mut h = Velocurve::new();
    let b = pack(&solve(&mut h, &SCENE.replacen('{', "{\"resolution\": 24, ", 1)));
    let m = h.meshes().map_err(|_| "mesh failed").unwrap();
    assert_eq!(Some(m.key()), get(&b, "meshKey").as_string());
    let m: JsValue = m.pack().into();
    assert!(u32s(&m, "0.indices").len() > 300);
    assert!(get(&m, "1.normals").is_instance_of::<Float32Array>());
    assert_eq!(get(&b, "trace.components").unchecked_into::<Array>().length(), 1);
    assert_eq!(get(&b, "trace.closed.0").as_bool(), Some(true));
}

/// The coarse meshes are the meshes of the same scene at half its resolution (rounded up), with
/// the same key; both stay cached side by side.
#[wasm_bindgen_test]
fn coarse_meshes_are_the_scene_at_half_resolution() {
    let at = |r: u32| SCENE.replacen('{', &format!("{{\"resolution\": {r}, "), 1);
    let mut h = Velocurve::new();
    let b = pack(&solve(&mut h, &at(25)));
    let coarse = h.coarse_meshes().map_err(|_| "coarse failed").unwrap();
    assert_eq!(Some(coarse.key()), get(&b, "meshKey").as_string());
    let coarse: JsValue = coarse.pack().into();
    let fine: JsValue = h.meshes().map_err(|_| "mesh failed").unwrap().pack().into();
    let mut other = Velocurve::new();
    solve(&mut other, &at(13));
    let half: JsValue = other.meshes().map_err(|_| "mesh failed").unwrap().pack().into();
    let f32s = |v: &JsValue, path: &str| get(v, path).unchecked_into::<Float32Array>().to_vec();
    for w in ["0", "1"] {
        let (positions, indices) = (format!("{w}.positions"), format!("{w}.indices"));
        assert_eq!(f32s(&coarse, &positions), f32s(&half, &positions));
        assert_eq!(u32s(&coarse, &indices), u32s(&half, &indices));
        assert!(
            u32s(&fine, &indices).len() > 3 * u32s(&coarse, &indices).len(),
            "a quarter of the triangles or so"
        );
    }
    // Asked again for the same key: the cached coarse meshes, not the fine ones.
    let again: JsValue = h.coarse_meshes().map_err(|_| "coarse failed").unwrap().pack().into();
    assert_eq!(u32s(&again, "0.indices"), u32s(&coarse, "0.indices"));
}

/// frameData at frame 0 of the fixture: p = (0.8, 0, 0.6), ∇g = 2p, ∇q = e_z, k = (0, −1, 0),
/// c = (−1.25, 0, 0), and the three eq. (10) terms with v = v̇ = 0.5, T = 1/24.
#[wasm_bindgen_test]
fn frame_data_holds_the_eq10_terms() {
    let mut h = Velocurve::new();
    let b = pack(&solve(&mut h, SCENE));
    let all = f64s(&b, "velocity.frames");
    let stride = FrameField::Stride as usize;
    assert_eq!((stride, all.len()), (31, 49 * 31));
    let f = &all[..stride];
    let t = 1.0 / 24.0;
    let want = [
        0.8,
        0.0,
        0.6, // p
        1.6,
        0.0,
        1.2, // ∇g
        0.0,
        0.0,
        1.0, // ∇q
        0.0,
        -1.0,
        0.0, // k
        -1.25,
        0.0,
        0.0, // c
        0.0,
        -0.5 * t,
        0.0, // vT k
        -0.5 * (0.5 * t) * (0.5 * t) * 1.25,
        0.0,
        0.0, // ½ (vT)² c
        0.0,
        -0.5 * 0.5 * t * t,
        0.0, // ½ v̇ T² k
    ];
    for (i, (a, b)) in f.iter().zip(want).enumerate() {
        assert!((a - b).abs() < 1e-14, "component {i}: wanted {b}, got {a}");
    }
    // σ = |∇g × ∇q| / (|∇g| |∇q|) = 1.6 / 2: the sine of the angle between the normals.
    assert!((f[24] - 0.8).abs() < 1e-15, "σ wanted 0.8, got {}", f[24]);
    assert_eq!(FrameField::Sigma as usize, 24);
}

/// The arm reaches every sample of the fixture, and the BVH has N + 1 frames.
#[wasm_bindgen_test]
fn arm_follows_the_samples() {
    let mut h = Velocurve::new();
    let handle = solve(&mut h, SCENE);
    let b = pack(&handle);
    let poses = f64s(&b, "velocity.arm");
    let p = f64s(&b, "velocity.positions");
    assert_eq!((ArmField::Stride as usize, ArmField::Tip as usize, ArmField::Reached as usize), (14, 9, 12));
    assert_eq!(poses.len(), 49 * 14);
    for n in 0..49 {
        let tip = &poses[14 * n + 9..14 * n + 12];
        let d =
            ((tip[0] - p[3 * n]).powi(2) + (tip[1] - p[3 * n + 1]).powi(2) + (tip[2] - p[3 * n + 2]).powi(2))
                .sqrt();
        assert!(d < 1e-9, "frame {n}: tip {d} from the target");
        assert_eq!(poses[14 * n + 12], 1.0, "frame {n} unreached");
    }
    let bvh = handle.bvh(Sequence::Velocity);
    assert!(bvh.contains("Frames: 49\n"));
}

/// Two cylinders meet in two ellipses that touch at the singular points (±1, 0, 0): both are
/// traced and kept, the active one first.
#[wasm_bindgen_test]
fn crossing_cylinders_trace_both_ellipses() {
    let mut h = Velocurve::new();
    let b = pack(&solve(&mut h, include_str!("../../../tests/fixtures/presets/crossing-cylinders.json")));
    assert_eq!(get(&b, "trace.components").unchecked_into::<Array>().length(), 2);
    let component = |i: usize| f64s(&b, &format!("trace.components.{i}"));
    for i in 0..2 {
        let p = component(i);
        // Each ellipse lies in one of the planes y = z and y = −z.
        let sign = if (p[1] - p[2]).abs() < 1e-6 { 1.0 } else { -1.0 };
        for q in p.chunks(3) {
            assert!((q[1] - sign * q[2]).abs() < 1e-6, "component {i} leaves its plane at {q:?}");
        }
    }
    let (a, b) = (component(0), component(1));
    assert!(((a[1] - a[2]).abs() < 1e-6) != ((b[1] - b[2]).abs() < 1e-6), "the same ellipse twice");
}

/// The bundle's fields, in order (the list of src/pack.rs); per sequence the same nine; the
/// per-frame columns are the frame records' (t, s, v, v̇, residual), the chords the distances
/// between successive positions; the trace is left out for the page that draws it already, and
/// the limits' records are there only for a scene with limits.
#[wasm_bindgen_test]
fn pack_holds_the_bundle_fields() {
    let mut h = Velocurve::new();
    let handle = solve(&mut h, SCENE);
    let b = pack(&handle);
    let want = "scene count length method meshKey meshes traceKey trace velocity linear exact speed \
                errors frameErrors bounds boundsAuto boundsClipped singular arm limits stats hasBvh";
    assert_eq!(keys(&b), want.split_whitespace().collect::<Vec<_>>());
    let sequence = "positions t s v vdot residual frames arm chord";
    for seq in ["velocity", "linear"] {
        assert_eq!(keys(&get(&b, seq)), sequence.split_whitespace().collect::<Vec<_>>());
    }
    assert!(get(&b, "linear.vdot").is_null() && get(&b, "meshes").is_null() && get(&b, "limits").is_null());
    let (frames, stride) = (f64s(&b, "velocity.frames"), FrameField::Stride as usize);
    for (column, field) in [
        ("t", FrameField::Time),
        ("s", FrameField::S),
        ("v", FrameField::V),
        ("vdot", FrameField::Vdot),
        ("residual", FrameField::Residual),
    ] {
        let want: Vec<f64> = frames.chunks(stride).map(|f| f[field as usize]).collect();
        assert_eq!(f64s(&b, &format!("velocity.{column}")), want, "column {column}");
    }
    let p = f64s(&b, "velocity.positions");
    let chord = f64s(&b, "velocity.chord");
    assert_eq!(chord.len(), 48);
    for (n, c) in chord.iter().enumerate() {
        let d = (0..3).map(|i| (p[3 * n + 3 + i] - p[3 * n + i]).powi(2)).sum::<f64>().sqrt();
        assert!((c - d).abs() < 1e-15, "chord {n}: {c} vs {d}");
    }
    assert_eq!(f64s(&b, "speed").len(), 4 * SPEED_POINTS);
    assert_eq!(get(&b, "method").as_string().as_deref(), Some("taylor"));
    let drawn = get(&b, "traceKey").as_string();
    assert!(get(&JsValue::from(handle.pack(drawn)), "trace").is_null(), "the trace the page draws");
    let limited = SCENE.replacen('{', "{\"limits\": {\"speed\": 0.8}, ", 1);
    let b = pack(&solve(&mut h, &limited));
    assert_eq!(keys(&get(&b, "limits")), ["velocity", "linear", "violations"]);
    assert!(!f64s(&b, "limits.violations").is_empty(), "v reaches 1 > 0.8");
}
