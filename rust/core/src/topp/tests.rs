use super::*;
use serde_json::json;

fn scene(v: serde_json::Value) -> Scene {
    Scene::from_value(&v).unwrap()
}

/// The circle of radius 0.8 (unit sphere ∩ z = 0.6) with only normal and tangential limits:
/// accelerate at a_t to v = √(a_n r), cruise, brake — duration L/v + v/a_t.
fn circle(a_n: f64, a_t: f64, extra: serde_json::Value) -> Scene {
    let mut lim = json!({"normal_acceleration": a_n, "tangential_acceleration": a_t, "speed": 100});
    for (k, v) in extra.as_object().unwrap() {
        lim[k] = v.clone();
    }
    scene(json!({"surfaces": {"g": "x^2 + y^2 + z^2 - 1", "q": "z - 0.6"}, "start": [0.8, 0, 0.6],
        "speed": {"knots": [[0, 1], [1, 1]]}, "limits": lim}))
}

#[test]
fn circle_duration_matches_the_closed_form() {
    let r = 0.8;
    for (a_n, a_t) in [(1.0, 2.0), (2.5, 0.7), (0.3, 5.0)] {
        let sc = circle(a_n, a_t, json!({}));
        let fit = sc.fit(None).unwrap();
        let l = 2.0 * std::f64::consts::PI * r;
        assert!((fit.length - l).abs() < 1e-9, "loop length: wanted {l}, got {}", fit.length);
        let v = (a_n * r).sqrt();
        let want = l / v + v / a_t;
        let rel = (fit.duration - want).abs() / want;
        eprintln!(
            "circle a_n {a_n} a_t {a_t}: duration {} vs {want}: relative error {rel:.2e}",
            fit.duration
        );
        assert!(rel < 1e-4, "a_n {a_n}, a_t {a_t}: wanted {want}, got {}", fit.duration);
        assert!(!fit.jerk && fit.margins.is_empty(), "{:?}", fit.margins);
        assert_eq!(fit.scene.speed.interp(), Interp::Linear);
        assert_eq!(fit.scene.speed.knots().len(), MAX_KNOTS);
        // The fitted scene samples without a violation and with the length asked for.
        let sol = fit.scene.solve().unwrap();
        assert!(sol.violations().is_empty(), "{:?}", sol.violations());
        assert!((sol.sampling.length - l).abs() < 1e-9);
    }
}

/// A straight line (plane ∩ plane) with speed v, tangential acceleration a and jerk j: the
/// 7-segment S-curve takes L/v + v/a + a/j when v ≥ a²/j and L ≥ v(v/a + a/j).
#[test]
fn line_duration_is_the_s_curve() {
    for (l, v, a, j) in [(3.0, 1.0, 2.0, 10.0), (5.0, 1.5, 1.0, 3.0), (2.0, 0.5, 1.0, 2.0)] {
        let sc = scene(json!({"surfaces": {"g": "y", "q": "z"}, "start": [0, 0, 0],
            "speed": {"knots": [[0, 1], [1, 1]]}, "bounds": [[-1, -1, -1], [l + 1.0, 1, 1]],
            "limits": {"speed": v, "tangential_acceleration": a, "jerk": j}}));
        assert!(v >= a * a / j && l >= v * (v / a + a / j));
        let fit = sc.fit(Some(l)).unwrap();
        let want = l / v + v / a + a / j;
        let rel = (fit.duration - want).abs() / want;
        eprintln!(
            "line L {l} v {v} a {a} j {j}: duration {} vs {want}: relative error {rel:.2e}",
            fit.duration
        );
        assert!(rel < 1e-3, "wanted {want}, got {}", fit.duration);
        assert!(fit.jerk);
        assert!(fit.scene.speed.knots().len() <= MAX_KNOTS);
        let sol = fit.scene.solve().unwrap();
        assert!(sol.violations().is_empty(), "{:?}", sol.violations());
        assert!((sol.sampling.length - l).abs() < 1e-9 * l);
    }
}

#[test]
fn bad_fits_are_one_line_errors_with_their_field() {
    let field = |sc: &Scene, len: Option<f64>| {
        let Err(e) = sc.fit(len) else { panic!("fit succeeded for {:?}, length {len:?}", sc.limits) };
        assert!(!e.to_string().contains('\n'));
        (e.field().unwrap_or("").to_string(), e.to_string())
    };
    let mut sc = circle(1.0, 1.0, json!({}));
    sc.limits = None;
    assert_eq!(field(&sc, None).0, "limits");
    sc.limits = Some(Limits::default());
    assert!(field(&sc, None).1.starts_with("limits: no limits given"));
    // Only a speed limit: nothing bounds the acceleration.
    sc.limits = Some(Limits { speed: Some(1.0), ..Limits::default() });
    assert_eq!(field(&sc, None).0, "limits");
    sc.limits = Some(Limits { tangential_acceleration: Some(1.0), ..Limits::default() });
    assert!(field(&sc, Some(-1.0)).1.starts_with("length: must be a positive number"));
    // An open curve (a line) leaving the box, and no length for it.
    let line = scene(json!({"surfaces": {"g": "y", "q": "z"}, "start": [0, 0, 0],
        "speed": {"knots": [[0, 1]]}, "duration": 1, "limits": {"tangential_acceleration": 1}}));
    let (f, msg) = field(&line, None);
    assert_eq!(f, "length", "{msg}");
    let (f, msg) = field(&line, Some(10.0));
    assert!(f == "length" && msg.contains("leaves the box"), "{msg}");
}
