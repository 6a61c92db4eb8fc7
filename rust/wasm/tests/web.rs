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
