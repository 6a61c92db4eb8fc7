use super::*;
use crate::sampler::compare;
use crate::surface::EvalCounts;
use glam::DVec3;

fn preset(name: &str) -> String {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/presets/");
    std::fs::read_to_string(format!("{dir}{name}.json")).unwrap()
}

const PRESETS: [&str; 7] =
    ["arm-24fps", "crossing-cylinders", "ellipsoid-plane", "helix", "sphere-plane", "torus-plane", "viviani"];

fn with_method(text: &str, method: &str) -> Scene {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["method"] = serde_json::json!(method);
    Scene::from_value(&v).unwrap()
}

/// Per recompute (parse + solve) g and q are compiled once each, and the Hessians are
/// evaluated once at the start, once per accepted substep and once per eq. (10) step — never
/// again per sample (the arm, the error readout and the writers use the kept frames).
#[test]
fn counted_work_per_recompute() {
    for name in PRESETS {
        let text = preset(name);
        for method in ["exact", "taylor", "taylor-projected"] {
            let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
            v["method"] = serde_json::json!(method);
            // One counter through the recompute, parse and solve.
            let mut counts = EvalCounts::default();
            let before = counts;
            let scene = Scene::from_value_counted(&v, &mut counts).unwrap();
            let sol = match scene.solve_counted(None, &mut counts) {
                Ok(s) => s,
                // eq. (10) may stop at a singular point (crossing cylinders): not this test's concern.
                Err(e) if method != "exact" => {
                    assert!(e.to_string().contains("singular point"), "{name} {method}: {e}");
                    continue;
                }
                Err(e) => panic!("{name}: {e}"),
            };
            let after = counts;
            assert_eq!(after.compiles - before.compiles, 2, "{name} {method}: compiles per recompute");
            let st = sol.stats;
            assert_eq!(
                st.sampling_hessians,
                1 + st.substeps + st.eq10_steps,
                "{name} {method}: Hessians while sampling, {st:?}"
            );
            assert!(st.substeps > 0 && !st.trace_reused);
            let total = (after.hessians - before.hessians) / 2;
            assert_eq!(total, st.sampling_hessians + st.trace_hessians, "{name} {method}: {st:?}");
        }
    }
}

/// Each kept frame is the frame at its sample (bit for bit), the arm is the IK of those
/// targets, and the error readout equals a comparison with a separately sampled exact run.
#[test]
fn solution_matches_independent_recomputation() {
    for name in ["viviani", "torus-plane", "arm-24fps"] {
        for method in ["exact", "taylor-projected"] {
            let scene = with_method(&preset(name), method);
            let sol = scene.solve().unwrap();
            let curve = scene.curve();
            for smp in sol
                .sampling
                .velocity
                .iter()
                .chain(&sol.sampling.linear)
                .chain(sol.sampling.exact.iter().flatten())
            {
                assert_eq!(smp.frame, curve.frame(smp.p), "{name} {method}: kept frame at {}", smp.p);
            }
            let targets = |seq: &[Sample]| -> Vec<Target> {
                seq.iter()
                    .map(|s| {
                        let c = curve.frame(s.p).c;
                        Target { p: s.p, k: s.k, c: if c.is_finite() { c } else { DVec3::ZERO } }
                    })
                    .collect()
            };
            assert_eq!(sol.arm.velocity, solve_sequence(&sol.arm.config, &targets(&sol.sampling.velocity)));
            assert_eq!(sol.arm.linear, solve_sequence(&sol.arm.config, &targets(&sol.sampling.linear)));
            if method != "exact" {
                let exact = with_method(&preset(name), "exact").solve().unwrap();
                assert_eq!(sol.sampling.exact.as_deref(), Some(&exact.sampling.velocity[..]));
                assert_eq!(
                    sol.sampling.linear, exact.sampling.linear,
                    "the linear sequence does not depend on the method"
                );
                let want = compare(curve, &sol.sampling.velocity, &exact.sampling.velocity, scene.max_step());
                assert_eq!(sol.errors, want);
                assert!(sol.errors.max_timing_error > 0.0);
            } else {
                assert!(sol.sampling.exact.is_none());
                let r = sol.sampling.velocity.iter().map(|s| s.residual).fold(0.0, f64::max);
                assert_eq!(sol.errors, MethodErrors { max_residual: r, ..MethodErrors::default() });
            }
        }
    }
}

/// The trace is reused exactly when g, q, params, bounds and start are unchanged; mesh keys
/// follow g, q, params, bounds and resolution only.
#[test]
fn keys_and_trace_reuse() {
    let text = preset("torus-plane");
    let base = Scene::from_json_str(&text).unwrap();
    let first = base.solve().unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["speed"]["knots"][0][1] = serde_json::json!(0.123);
    v["resolution"] = serde_json::json!(20);
    let speed_edit = Scene::from_value(&v).unwrap();
    assert_eq!(speed_edit.trace_key(), base.trace_key());
    assert_ne!(speed_edit.mesh_key(), base.mesh_key());
    let again = speed_edit.solve_reusing(Some(&first)).unwrap();
    assert!(again.stats.trace_reused && again.stats.trace_hessians == 0);
    assert_eq!(again.components, first.components);
    assert_eq!(again.components, speed_edit.solve().unwrap().components);

    v["params"]["r"] = serde_json::json!(0.45);
    let param_edit = Scene::from_value(&v).unwrap();
    assert_ne!(param_edit.trace_key(), base.trace_key());
    assert_ne!(param_edit.mesh_key(), speed_edit.mesh_key());
    let fresh = param_edit.solve_reusing(Some(&again)).unwrap();
    assert!(!fresh.stats.trace_reused);
    assert_ne!(fresh.components, first.components);
    let mut v2: serde_json::Value = serde_json::from_str(&text).unwrap();
    v2["method"] = serde_json::json!("taylor");
    assert_eq!(Scene::from_value(&v2).unwrap().mesh_key(), base.mesh_key());
}
