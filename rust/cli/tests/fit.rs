//! `velocurve fit` end to end: the fitted scene re-sampled at 500 fps honours its limits when
//! checked by finite differences of the positions (independent of the core's kinematics), and
//! `sample` reports kinematics and violations; bad input exits 2 with one line.

use serde_json::{json, Value};
mod common;

fn run(args: &[&str], stdin: &str) -> std::process::Output {
    common::run(args, Some(stdin))
}

fn ok_json(args: &[&str], stdin: &str) -> Value {
    let out = run(args, stdin);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// An ellipse (cylinder x²/4 + y² = 1 cut by the plane z = 0.3x) with every second-order limit.
fn ellipse() -> Value {
    json!({"surfaces": {"g": "x^2/4 + y^2 - 1", "q": "z - 0.3*x"}, "start": [2, 0, 0.6],
        "speed": {"knots": [[0, 1], [1, 1]]}, "bounds": [[-2.5, -1.5, -1], [2.5, 1.5, 1]],
        "limits": {"speed": 1.5, "tangential_acceleration": 2, "normal_acceleration": 1,
                   "acceleration": 2.5, "axis_speed": [1, 0.8, 1], "axis_acceleration": [1.5, 1, 1]}})
}

fn points(samples: &[Value]) -> Vec<[f64; 3]> {
    samples
        .iter()
        .map(|s| {
            let p = s["p"].as_array().unwrap();
            [p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap()]
        })
        .collect()
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The largest |value| / limit over the finite differences of the positions at period `h`.
fn fd_ratios(p: &[[f64; 3]], h: f64, lim: &Value) -> Vec<(&'static str, f64)> {
    let d = |f: &dyn Fn(usize, usize) -> f64, n: usize| -> Vec<[f64; 3]> {
        (0..n).map(|i| [f(i, 0), f(i, 1), f(i, 2)]).collect()
    };
    let n = p.len();
    let vel = d(&|i, c| (p[i + 1][c] - p[i][c]) / h, n - 1);
    let acc = d(&|i, c| (p[i + 2][c] - 2.0 * p[i + 1][c] + p[i][c]) / (h * h), n - 2);
    let jerk =
        d(&|i, c| (p[i + 3][c] - 3.0 * p[i + 2][c] + 3.0 * p[i + 1][c] - p[i][c]) / (h * h * h), n - 3);
    let num = |k: &str| lim.get(k).and_then(Value::as_f64);
    let arr =
        |k: &str| lim.get(k).and_then(Value::as_array).map(|a| [0, 1, 2].map(|i| a[i].as_f64().unwrap()));
    let max = |xs: &[[f64; 3]], f: &dyn Fn(&[f64; 3]) -> f64| xs.iter().map(f).fold(0.0, f64::max);
    let mut out = Vec::new();
    if let Some(l) = num("speed") {
        out.push(("speed", max(&vel, &|v| norm(*v)) / l));
    }
    if let Some(l) = num("acceleration") {
        out.push(("acceleration", max(&acc, &|a| norm(*a)) / l));
    }
    if let Some(l) = num("jerk") {
        out.push(("jerk", max(&jerk, &|j| norm(*j)) / l));
    }
    if let Some(l) = arr("axis_speed") {
        out.push(("axis_speed", max(&vel, &|v| (0..3).map(|i| v[i].abs() / l[i]).fold(0.0, f64::max))));
    }
    if let Some(l) = arr("axis_acceleration") {
        out.push((
            "axis_acceleration",
            max(&acc, &|a| (0..3).map(|i| a[i].abs() / l[i]).fold(0.0, f64::max)),
        ));
    }
    out
}

/// Fit, re-sample at 500 fps, check by finite differences; return the fitted scene.
fn fit_and_check(scene: &Value, length: Option<f64>) -> Value {
    let text = scene.to_string();
    let len = length.map(|l| l.to_string());
    let mut args = vec!["fit", "-"];
    if let Some(l) = &len {
        args.extend(["--length", l.as_str()]);
    }
    let mut fitted = ok_json(&args, &text);
    fitted["fps"] = json!(500);
    let sampled = ok_json(&["sample", "-"], &fitted.to_string());
    let vel = sampled["velocity"].as_array().unwrap();
    let velocity_violations: Vec<&Value> =
        sampled["violations"].as_array().unwrap().iter().filter(|v| v["sequence"] == "velocity").collect();
    assert!(velocity_violations.is_empty(), "{velocity_violations:?}");
    let ratios = fd_ratios(&points(vel), 1.0 / 500.0, &scene["limits"]);
    for &(name, r) in &ratios {
        assert!(r <= 1.0 + 1e-6, "{name}: finite differences at 500 fps reach {r} of the limit");
    }
    // The fastest motion is on some limit (not every limit need be active).
    let top = ratios.iter().map(|r| r.1).fold(0.0, f64::max);
    assert!(top > 0.99, "no limit is reached ({ratios:?}): not the fastest motion?");
    fitted
}

/// Every number as an f64 (the fitted scene writes 2 as 2.0).
fn floats(v: &Value) -> Value {
    match v {
        Value::Number(n) => json!(n.as_f64().unwrap()),
        Value::Array(a) => Value::Array(a.iter().map(floats).collect()),
        Value::Object(m) => Value::Object(m.iter().map(|(k, x)| (k.clone(), floats(x))).collect()),
        other => other.clone(),
    }
}

#[test]
fn fitted_ellipse_honours_every_limit_at_500_fps() {
    let fitted = fit_and_check(&ellipse(), None);
    assert_eq!(fitted["speed"]["interp"], "linear");
    assert!(fitted["speed"]["knots"].as_array().unwrap().len() <= 1000);
    // Same surfaces, start and limits; a new speed and duration.
    for k in ["surfaces", "start", "limits", "bounds"] {
        assert_eq!(floats(&fitted[k]), floats(&ellipse()[k]), "{k}");
    }
}

#[test]
fn fitted_line_with_jerk_is_an_s_curve_at_500_fps() {
    let scene = json!({"surfaces": {"g": "y", "q": "z"}, "start": [0, 0, 0],
        "speed": {"knots": [[0, 1], [1, 1]]}, "bounds": [[-1, -1, -1], [4, 1, 1]],
        "limits": {"speed": 1, "tangential_acceleration": 2, "jerk": 10, "acceleration": 2}});
    let fitted = fit_and_check(&scene, Some(3.0));
    assert_eq!(fitted["speed"]["interp"], "kochanek-bartels");
    let d = fitted["duration"].as_f64().unwrap();
    assert!((d - 3.7).abs() < 3.7e-3, "duration {d}, the S-curve takes 3.7");
}

#[test]
fn sample_reports_kinematics_and_violations() {
    let mut scene = ellipse();
    scene["speed"] = json!({"knots": [[0, 0.5], [2, 1.8]]});
    let out = ok_json(&["sample", "-"], &scene.to_string());
    let v0 = &out["velocity"][10];
    for k in ["a_t", "a_n", "jerk", "axis_v", "axis_a", "joint_rate", "joint_acc"] {
        assert!(!v0[k].is_null(), "{k} missing");
    }
    assert!(out["linear"][3]["joint_rate"].is_array());
    let viol = out["violations"].as_array().unwrap();
    // v reaches 1.8 > 1.5: the speed limit is violated at the end of the velocity sequence.
    let speed = viol.iter().find(|v| v["sequence"] == "velocity" && v["limit"] == "speed").expect("speed");
    assert_eq!(speed["last_frame"].as_u64().unwrap() as usize, out["velocity"].as_array().unwrap().len() - 1);
    assert!((speed["max"].as_f64().unwrap() - 1.8).abs() < 1e-12);
    let csv = run(&["sample", "-", "--format", "csv"], &scene.to_string());
    let header = String::from_utf8(csv.stdout).unwrap().lines().next().unwrap().to_string();
    assert!(header.starts_with("sequence,n,t,s,v,x,y,z,residual,a_t,a_n,jerk_x"), "{header}");
    assert!(header.ends_with("wrist_y_acc"), "{header}");
}

fn bad(args: &[&str], stdin: &str) -> String {
    let out = run(args, stdin);
    assert_eq!(out.status.code(), Some(2), "stdout {}", String::from_utf8_lossy(&out.stdout));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "one line wanted, got {err:?}");
    err
}

#[test]
fn bad_fits_exit_2_with_one_line() {
    let mut no_limits = ellipse();
    no_limits.as_object_mut().unwrap().remove("limits");
    assert!(bad(&["fit", "-"], &no_limits.to_string()).starts_with("velocurve: limits: no limits given"));
    let line = json!({"surfaces": {"g": "y", "q": "z"}, "start": [0, 0, 0], "speed": {"knots": [[0, 1]]},
        "duration": 1, "limits": {"tangential_acceleration": 1}});
    assert!(bad(&["fit", "-"], &line.to_string()).starts_with("velocurve: length: "));
    let e = bad(&["fit", "-", "--length", "100"], &line.to_string());
    assert!(e.starts_with("velocurve: length: the curve leaves the box"), "{e}");
    assert!(bad(&["fit", "-", "--length", "abc"], &line.to_string()).contains("--length: expected a number"));
    assert!(bad(&["sample", "-", "--length", "1"], &line.to_string()).contains("unknown option '--length'"));
    let mut neg = ellipse();
    neg["limits"]["jerk"] = json!(-1);
    assert_eq!(bad(&["fit", "-"], &neg.to_string()), "velocurve: limits.jerk: must be positive, got -1\n");
}
