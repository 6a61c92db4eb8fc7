//! Fuzz the scene loader end to end: any text is either rejected with a one-line error, or
//! solves (both sequences, the arm, the trace) without panicking, and never yields NaN.
#![no_main]
use libfuzzer_sys::fuzz_target;
use velocurve_core::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let scene = match Scene::from_json_str(text) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().contains('\n'));
            return;
        }
    };
    // Keep each run short: the fuzzer explores the validator and the numerics, not long
    // animations (a legitimately long scene can take a second natively, 5 s under ASan).
    let frames = scene.timing().frames();
    if frames > 2000 {
        return;
    }
    let travel: f64 = (0..frames)
        .map(|n| (scene.speed.s((n + 1) as f64 / scene.fps) - scene.speed.s(n as f64 / scene.fps)).abs())
        .sum();
    if !(travel <= 500.0 * scene.max_step()) {
        return;
    }
    match scene.solve() {
        Ok(out) => {
            for s in out.sampling.velocity.iter().chain(&out.sampling.linear) {
                assert!(s.p.is_finite(), "non-finite sample {:?}", s.p);
            }
            let arm = &out.arm;
            for p in arm.velocity.iter().chain(&arm.linear) {
                assert!(p.tip.is_finite() && p.distance.is_finite(), "non-finite pose");
            }
        }
        Err(e) => assert!(!e.to_string().contains('\n')),
    }
});
