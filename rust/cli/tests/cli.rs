//! The `velocurve` binary end to end: output shape and values, CSV, validation, and bad input
//! (exit code 2, one line on stderr naming the field).

mod common;
use common::run;
use std::process::{Command, Stdio};

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/sphere-plane.json");

#[test]
fn sample_prints_both_sequences() {
    let out = run(&["sample", FIXTURE], None);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["version"], 1);
    assert_eq!(v["method"], "taylor");
    // s(2) = ∫₀² (0.5 + 0.5 t) dt = 2.
    assert_eq!(v["length"].as_f64().unwrap(), 2.0);
    let vel = v["velocity"].as_array().unwrap();
    let lin = v["linear"].as_array().unwrap();
    assert_eq!((vel.len(), lin.len()), (49, 49));
    assert_eq!(vel[0]["p"], serde_json::json!([0.8, 0.0, 0.6]));
    assert_eq!(vel[0]["v"].as_f64().unwrap(), 0.5);
    // The last linear sample is at arc length 2 on the circle of radius 0.8: angle −2.5.
    let p: Vec<f64> = lin[48]["p"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let th = -2.0f64 / 0.8;
    assert!((p[0] - 0.8 * th.cos()).abs() < 1e-12 && (p[1] - 0.8 * th.sin()).abs() < 1e-12, "{p:?}");
    assert_eq!(v["singular_points"], serde_json::json!([]));
}

#[test]
fn csv_and_stdin() {
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    let out = run(&["sample", "-", "--format", "csv"], Some(&text));
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[0], "sequence,n,t,s,v,x,y,z,residual");
    assert_eq!(lines.len(), 1 + 2 * 49);
    assert!(lines[1].starts_with("velocity,0,0,0,0.5,0.8,0,0.6,"));
}

#[test]
fn validate_and_help() {
    let out = run(&["validate", FIXTURE], None);
    assert!(out.status.success());
    assert_eq!(String::from_utf8(out.stdout).unwrap(), "ok\n");
    let out = run(&["--help"], None);
    assert!(out.status.success());
    assert!(String::from_utf8(out.stdout).unwrap().contains("velocurve sample SCENE.json"));
}

fn bad(args: &[&str], stdin: Option<&str>) -> String {
    let out = run(args, stdin);
    assert_eq!(out.status.code(), Some(2), "stdout {}", String::from_utf8_lossy(&out.stdout));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "one line wanted, got {err:?}");
    assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"));
    err
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let e = bad(
        &["sample", "-"],
        Some(
            r#"{"surfaces": {"g": "x+sinn(x)", "q": "z"}, "start": [0,0,0], "speed": {"knots": [[0,1],[1,1]]}}"#,
        ),
    );
    assert_eq!(e, "velocurve: surfaces.g: unknown function 'sinn' at column 3\n");
    let e = bad(&["sample", "/nonexistent/scene.json"], None);
    assert!(e.starts_with("velocurve: cannot read /nonexistent/scene.json"), "{e}");
    let e = bad(&["frobnicate"], None);
    assert!(e.contains("unknown command 'frobnicate'"));
    let e = bad(&["sample", FIXTURE, "--format", "xml"], None);
    assert!(e.contains("--format: unknown format 'xml'"));
    let e = bad(
        &["sample", "-"],
        Some(
            r#"{"surfaces": {"g": "x^2+y^2+z^2-1", "q": "z-0.6"}, "start": [0,0,0.6], "speed": {"knots": [[0,1],[1,1]]}}"#,
        ),
    );
    assert!(e.contains("start: point (0, 0, 0.6) is not near the curve g=q=0"), "{e}");
}

/// The corpus of bad scenes in tests/fixtures/bad/: each must exit 2 with one line on stderr
/// that starts with the field named in expect.json. A run longer than 5 s counts as a hang
/// (a watchdog, not a benchmark: the README's Reliability table reports the measured times).
#[test]
fn bad_corpus() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/bad");
    let expect: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/expect.json")).unwrap()).unwrap();
    let expect = expect.as_object().unwrap();
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        if name == "expect.json" || !name.ends_with(".json") {
            continue;
        }
        let field =
            expect.get(&name).and_then(|v| v.as_str()).unwrap_or_else(|| panic!("{name} not in expect.json"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_velocurve"))
            .args(["sample", path.to_str().unwrap()])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = std::time::Instant::now();
        while child.try_wait().unwrap().is_none() {
            if t0.elapsed().as_secs() >= 5 {
                child.kill().unwrap();
                panic!("{name}: velocurve hung (killed after 5 s)");
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{name}: exit code; stderr {err:?}");
        assert!(out.stdout.is_empty(), "{name}: printed to stdout");
        assert_eq!(err.lines().count(), 1, "{name}: one line wanted, got {err:?}");
        let want = format!("velocurve: {field}");
        assert!(err.starts_with(&want), "{name}: wanted a message starting {want:?}, got {err:?}");
        seen += 1;
    }
    assert!(seen >= 40, "only {seen} bad scenes");
}

/// `velocurve bvh`: the file parses, has N + 1 frames at 1/fps, and its End Site (the hand tip,
/// by forward kinematics of the file itself) follows the velocity samples within 1e-5.
#[test]
fn bvh_end_site_follows_the_velocity_samples() {
    let out = run(&["bvh", FIXTURE], None);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let bvh = velocurve_core::export::bvh::parse(&text).unwrap();
    assert_eq!(bvh.frames.len(), 49);
    assert!((bvh.frame_time - 1.0 / 24.0).abs() < 1e-12);
    let samples = run(&["sample", FIXTURE], None);
    let v: serde_json::Value = serde_json::from_slice(&samples.stdout).unwrap();
    let vel = v["velocity"].as_array().unwrap();
    let arm = v["arm"]["velocity"].as_array().unwrap();
    for (n, s) in vel.iter().enumerate() {
        let p: Vec<f64> = s["p"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let tip = *bvh.fk(n).last().unwrap();
        assert_eq!(arm[n]["reached"], true, "frame {n} unreached");
        let d = (tip - velocurve_core::glam::DVec3::new(p[0], p[1], p[2])).length();
        assert!(d < 1e-5, "frame {n}: End Site {tip} is {d} from the sample {p:?}");
    }
    let lin = run(&["bvh", FIXTURE, "--sequence", "linear"], None);
    assert!(lin.status.success());
    assert_ne!(lin.stdout, text.as_bytes());
}

/// Output that cannot be written exits 1 (the scene was fine), as the help text says.
#[cfg(target_os = "linux")]
#[test]
fn unwritable_output_exits_1() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    let out = Command::new(env!("CARGO_BIN_EXE_velocurve"))
        .args(["sample", FIXTURE])
        .stdout(full)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}
