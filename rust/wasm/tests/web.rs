//! The exported API running inside headless Chromium (`wasm-pack test --headless --chrome`).
//! (They use JS types, so they are compiled for wasm32 only.)
#![cfg(target_arch = "wasm32")]

use velocurve_wasm::Velocurve;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const SCENE: &str = include_str!("../../../tests/fixtures/sphere-plane.json");

/// The fixture: sphere ∩ plane z = 0.6 (circle of radius 0.8), v = 0.5 + 0.5 t for 2 s at
/// 24 fps, stepped by eq. (10).
#[wasm_bindgen_test]
fn samples_the_fixture() {
    let mut h = Velocurve::new();
    h.set_scene(SCENE).map_err(|_| "setScene failed").unwrap();
    assert_eq!(h.sample_count(), 49);
    let p = h.velocity_positions().unwrap().to_vec();
    assert_eq!(p.len(), 49 * 3);
    assert_eq!(&p[0..3], &[0.8, 0.0, 0.6]);
    // One eq. (10) step by hand: k = (0, -1, 0), c = (-1.25, 0, 0), v = v' = 0.5, T = 1/24.
    let t = 1.0 / 24.0;
    let y = -(0.5 * t + 0.5 * 0.5 * t * t);
    let x = 0.8 - 0.5 * (0.5 * t) * (0.5 * t) * 1.25;
    assert!((p[3] - x).abs() < 1e-15 && (p[4] - y).abs() < 1e-15, "got ({}, {})", p[3], p[4]);
    // Linear samples lie on the circle, the last at arc length s(2) = 2.
    let l = h.linear_positions().unwrap().to_vec();
    let (lx, ly) = (l[48 * 3], l[48 * 3 + 1]);
    let th = -2.0f64 / 0.8;
    assert!((lx - 0.8 * th.cos()).abs() < 1e-10 && (ly - 0.8 * th.sin()).abs() < 1e-10);
    assert_eq!(h.length(), 2.0);
}

#[wasm_bindgen_test]
fn bad_scene_keeps_the_previous_one() {
    let mut h = Velocurve::new();
    h.set_scene(SCENE).map_err(|_| "setScene failed").unwrap();
    assert!(h.set_scene(&SCENE.replace("z - 0.6", "z - sinn(0.6)")).is_err());
    assert_eq!(h.sample_count(), 49);
}

#[wasm_bindgen_test]
fn meshes_and_traces() {
    let mut h = Velocurve::new();
    h.set_scene(SCENE).map_err(|_| "setScene failed").unwrap();
    h.mesh_surface(0, 24).map_err(|_| "mesh failed").unwrap();
    assert!(h.mesh_indices().length() > 300);
    assert_eq!(h.trace_curve().map_err(|_| "trace failed").unwrap(), 1);
    assert!(h.component_closed(0));
}

/// frameData at frame 0 of the fixture: p = (0.8, 0, 0.6), ∇g = 2p, ∇q = e_z, k = (0, −1, 0),
/// c = (−1.25, 0, 0), and the three eq. (10) terms with v = v̇ = 0.5, T = 1/24.
#[wasm_bindgen_test]
fn frame_data_holds_the_eq10_terms() {
    let mut h = Velocurve::new();
    h.set_scene(SCENE).map_err(|_| "setScene failed").unwrap();
    let f = h.frame_data("velocity", 0).map_err(|_| "frameData failed").unwrap().to_vec();
    assert_eq!(f.len(), 31);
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
    assert!(h.frame_data("velocity", 49).is_err());
}

/// The arm reaches every sample of the fixture, and the BVH has N + 1 frames.
#[wasm_bindgen_test]
fn arm_follows_the_samples() {
    let mut h = Velocurve::new();
    h.set_scene(SCENE).map_err(|_| "setScene failed").unwrap();
    let poses = h.arm_poses("velocity").map_err(|_| "armPoses failed").unwrap().to_vec();
    let p = h.velocity_positions().unwrap().to_vec();
    assert_eq!(poses.len(), 49 * 14);
    for n in 0..49 {
        let tip = &poses[14 * n + 9..14 * n + 12];
        let d =
            ((tip[0] - p[3 * n]).powi(2) + (tip[1] - p[3 * n + 1]).powi(2) + (tip[2] - p[3 * n + 2]).powi(2))
                .sqrt();
        assert!(d < 1e-9, "frame {n}: tip {d} from the target");
        assert_eq!(poses[14 * n + 12], 1.0, "frame {n} unreached");
    }
    let bvh = h.bvh("velocity").map_err(|_| "bvh failed").unwrap();
    assert!(bvh.contains("Frames: 49\n"));
}

/// Two cylinders meet in two ellipses that touch at the singular points (±1, 0, 0): both are
/// traced and kept, the active one first.
#[wasm_bindgen_test]
fn crossing_cylinders_trace_both_ellipses() {
    let mut h = Velocurve::new();
    h.set_scene(include_str!("../../../tests/fixtures/presets/crossing-cylinders.json"))
        .map_err(|_| "setScene failed")
        .unwrap();
    assert_eq!(h.trace_curve().map_err(|_| "trace failed").unwrap(), 2);
    for i in 0..2 {
        let p = h.component_points(i).to_vec();
        // Each ellipse lies in one of the planes y = z and y = −z.
        let sign = if (p[1] - p[2]).abs() < 1e-6 { 1.0 } else { -1.0 };
        for q in p.chunks(3) {
            assert!((q[1] - sign * q[2]).abs() < 1e-6, "component {i} leaves its plane at {q:?}");
        }
    }
    let (a, b) = (h.component_points(0).to_vec(), h.component_points(1).to_vec());
    assert!(((a[1] - a[2]).abs() < 1e-6) != ((b[1] - b[2]).abs() < 1e-6), "the same ellipse twice");
}
