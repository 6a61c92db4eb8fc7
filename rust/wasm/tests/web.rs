//! The exported API running inside headless Chromium (`wasm-pack test --headless --chrome`).
//! (They use JS types, so they are compiled for wasm32 only.)
#![cfg(target_arch = "wasm32")]

use velocurve_wasm::{ArmField, Bundle, FrameField, Sequence, SurfaceId, Velocurve};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const SCENE: &str = include_str!("../../../tests/fixtures/sphere-plane.json");

fn solve(h: &mut Velocurve, scene: &str) -> Bundle {
    h.solve(scene).map_err(|_| "solve failed").unwrap()
}

/// The fixture: sphere ∩ plane z = 0.6 (circle of radius 0.8), v = 0.5 + 0.5 t for 2 s at
/// 24 fps, stepped by eq. (10).
#[wasm_bindgen_test]
fn samples_the_fixture() {
    let mut h = Velocurve::new();
    let b = solve(&mut h, SCENE);
    assert_eq!(b.count(), 49);
    let p = b.positions(Sequence::Velocity).to_vec();
    assert_eq!(p.len(), 49 * 3);
    assert_eq!(&p[0..3], &[0.8, 0.0, 0.6]);
    // One eq. (10) step by hand: k = (0, -1, 0), c = (-1.25, 0, 0), v = v' = 0.5, T = 1/24.
    let t = 1.0 / 24.0;
    let y = -(0.5 * t + 0.5 * 0.5 * t * t);
    let x = 0.8 - 0.5 * (0.5 * t) * (0.5 * t) * 1.25;
    assert!((p[3] - x).abs() < 1e-15 && (p[4] - y).abs() < 1e-15, "got ({}, {})", p[3], p[4]);
    // Linear samples lie on the circle, the last at arc length s(2) = 2.
    let l = b.positions(Sequence::Linear).to_vec();
    let (lx, ly) = (l[48 * 3], l[48 * 3 + 1]);
    let th = -2.0f64 / 0.8;
    assert!((lx - 0.8 * th.cos()).abs() < 1e-10 && (ly - 0.8 * th.sin()).abs() < 1e-10);
    assert_eq!(b.length(), 2.0);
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
    let b = solve(&mut h, &SCENE.replacen('{', "{\"resolution\": 24, ", 1));
    let m = h.meshes().map_err(|_| "mesh failed").unwrap();
    assert_eq!(m.key(), b.mesh_key());
    assert!(m.indices(SurfaceId::G).length() > 300);
    assert_eq!(b.component_starts().length() - 1, 1);
    assert_eq!(b.component_closed().to_vec(), vec![1]);
}

/// The coarse meshes are the meshes of the same scene at half its resolution (rounded up), with
/// the same key; both stay cached side by side.
#[wasm_bindgen_test]
fn coarse_meshes_are_the_scene_at_half_resolution() {
    let at = |r: u32| SCENE.replacen('{', &format!("{{\"resolution\": {r}, "), 1);
    let mut h = Velocurve::new();
    let b = solve(&mut h, &at(25));
    let coarse = h.coarse_meshes().map_err(|_| "coarse failed").unwrap();
    let fine = h.meshes().map_err(|_| "mesh failed").unwrap();
    assert_eq!(coarse.key(), b.mesh_key());
    let mut other = Velocurve::new();
    solve(&mut other, &at(13));
    let half = other.meshes().map_err(|_| "mesh failed").unwrap();
    for w in [SurfaceId::G, SurfaceId::Q] {
        assert_eq!(coarse.positions(w).to_vec(), half.positions(w).to_vec());
        assert_eq!(coarse.indices(w).to_vec(), half.indices(w).to_vec());
        assert!(
            fine.indices(w).length() > 3 * coarse.indices(w).length(),
            "a quarter of the triangles or so"
        );
    }
    // Asked again for the same key: the cached coarse meshes, not the fine ones.
    let again = h.coarse_meshes().map_err(|_| "coarse failed").unwrap();
    assert_eq!(again.indices(SurfaceId::G).to_vec(), coarse.indices(SurfaceId::G).to_vec());
}

/// frameData at frame 0 of the fixture: p = (0.8, 0, 0.6), ∇g = 2p, ∇q = e_z, k = (0, −1, 0),
/// c = (−1.25, 0, 0), and the three eq. (10) terms with v = v̇ = 0.5, T = 1/24.
#[wasm_bindgen_test]
fn frame_data_holds_the_eq10_terms() {
    let mut h = Velocurve::new();
    let b = solve(&mut h, SCENE);
    let all = b.frames(Sequence::Velocity).to_vec();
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
    let b = solve(&mut h, SCENE);
    let poses = b.arm(Sequence::Velocity).to_vec();
    let p = b.positions(Sequence::Velocity).to_vec();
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
    let bvh = b.bvh(Sequence::Velocity);
    assert!(bvh.contains("Frames: 49\n"));
}

/// Two cylinders meet in two ellipses that touch at the singular points (±1, 0, 0): both are
/// traced and kept, the active one first.
#[wasm_bindgen_test]
fn crossing_cylinders_trace_both_ellipses() {
    let mut h = Velocurve::new();
    let b = solve(&mut h, include_str!("../../../tests/fixtures/presets/crossing-cylinders.json"));
    let starts = b.component_starts().to_vec();
    assert_eq!(starts.len() - 1, 2);
    let all = b.component_points().to_vec();
    let component = |i: usize| all[3 * starts[i] as usize..3 * starts[i + 1] as usize].to_vec();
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
