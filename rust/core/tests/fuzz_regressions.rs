//! Inputs found by fuzzing (scripts/fuzz.sh), kept as regression tests.

use velocurve_core::Scene;

/// Found 2026-12-14 by the `scene` target (a 5 s timeout): the torus-like g has sqrt(x + y³),
/// whose domain ends at x + y³ = 0; the march used to crawl toward (1, −1, 0.4) in ever smaller
/// substeps (200,000 of them) instead of saying the curve ends.
#[test]
fn curve_ending_at_the_edge_of_sqrt_domain_fails_fast() {
    let text = r#"{
  "version": 1,
  "surfaces": { "g": "(sqrt(x^1 + y^3) - R)^2 + z^2 - r^2", "q": "z - 0.3*x - 0.1" },
  "params": { "R": 0, "r": 0.4 },
  "start": [1, 0, 0.4],
  "reverse": false,
  "speed": {
    "interp": "kochanek-bartels",
    "knots": [[1, 0.8, 0, 0, 0], [2, 2.2, 0.3, 0, 0], [4, 0.8, 0, 0, 0]]
  },
  "fps": 49,
  "duration": 4,
  "method": "exact",
  "bounds": [[-1.5, -1.5, -0.75], [1.5, 1.5, 0.75]],
  "resolution": 64
}"#;
    let scene = Scene::from_json_str(text).unwrap();
    let err = scene.solve().unwrap_err().to_string();
    assert!(err.contains("cannot advance along the curve"), "{err}");
    assert!(err.starts_with("frame "), "{err}");
}
