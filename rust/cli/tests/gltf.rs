//! `velocurve gltf` and `velocurve bvh --up` end to end: the file or standard output, the
//! options, and the exit codes (2 bad input, 1 output not written).

use std::process::{Command, Output};

const PRESET: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/presets/arm-24fps.json");

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_velocurve")).args(args).output().expect("spawn velocurve")
}

fn u32_at(b: &[u8], i: usize) -> usize {
    u32::from_le_bytes(b[i..i + 4].try_into().unwrap()) as usize
}

/// The JSON chunk of a GLB file.
fn json_chunk(b: &[u8]) -> serde_json::Value {
    assert_eq!(&b[0..4], b"glTF");
    assert_eq!(u32_at(b, 8), b.len(), "GLB length");
    serde_json::from_slice(&b[20..20 + u32_at(b, 12)]).unwrap()
}

#[test]
fn gltf_to_a_file_and_to_stdout() {
    let dir = std::env::temp_dir().join(format!("velocurve-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("arm.glb");
    let out = run(&["gltf", PRESET, "-o", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty() && out.stderr.is_empty());
    let bytes = std::fs::read(&file).unwrap();
    let stdout = run(&["gltf", PRESET]);
    assert!(stdout.status.success());
    assert_eq!(stdout.stdout, bytes, "stdout and -o write the same file");
    let v = json_chunk(&bytes);
    let names: Vec<&str> =
        v["animations"].as_array().unwrap().iter().map(|a| a["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["velocity", "linear"]);
    for n in ["shoulder", "elbow", "wrist", "hand", "curve", "surface_g", "surface_q"] {
        assert!(v["nodes"].as_array().unwrap().iter().any(|x| x["name"] == n), "node {n}");
    }
    assert_eq!(v["scenes"][0]["extras"]["velocurve"]["scene"]["fps"], 24.0);

    let bare = run(&["gltf", PRESET, "--no-surfaces"]);
    assert!(bare.status.success());
    let vb = json_chunk(&bare.stdout);
    assert!(!vb["nodes"].as_array().unwrap().iter().any(|x| x["name"] == "surface_g"));
    assert!(vb.get("extensionsRequired").is_none());
    assert!(bare.stdout.len() < bytes.len() / 5);
    eprintln!("arm-24fps.glb: {} bytes, {} without surfaces", bytes.len(), bare.stdout.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gltf_bad_input_and_unwritable_output() {
    for (args, want) in [
        (vec!["gltf"], "missing SCENE.json"),
        (vec!["gltf", PRESET, "--surfaces"], "unknown option '--surfaces'"),
        (vec!["gltf", PRESET, "-o"], "-o needs a file name"),
        (vec!["gltf", PRESET, PRESET], "give exactly one SCENE.json"),
        (vec!["gltf", "/nonexistent/scene.json"], "cannot read /nonexistent/scene.json"),
    ] {
        let out = run(&args);
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want) && err.lines().count() == 1, "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    }
    let out = run(&["gltf", PRESET, "-o", "/nonexistent/dir/out.glb"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .starts_with("velocurve: cannot write /nonexistent/dir/out.glb"));
}

#[test]
fn bvh_up_y_turns_the_offsets_and_root_positions() {
    let z = String::from_utf8(run(&["bvh", PRESET]).stdout).unwrap();
    let z2 = String::from_utf8(run(&["bvh", PRESET, "--up", "z"]).stdout).unwrap();
    let y = String::from_utf8(run(&["bvh", PRESET, "--up", "y", "--sequence", "linear"]).stdout).unwrap();
    assert_eq!(z, z2, "--up z is the default");
    let nums = |text: &str, line: usize| -> Vec<f64> {
        text.lines().nth(line).unwrap().split_whitespace().filter_map(|t| t.parse().ok()).collect()
    };
    // Line 7 is the elbow's OFFSET (rest_dir·L₀ = (0.42, 0, 0): unchanged by the turn); the first
    // frame (line 23) starts with the shoulder position: base (0, 0, 0.1) ↦ (0, 0.1, 0).
    assert_eq!(nums(&z, 7), nums(&y, 7));
    assert_eq!(nums(&z, 23)[..3], [0.0, 0.0, 0.1]);
    assert_eq!(nums(&y, 23)[..3], [0.0, 0.1, 0.0]);
    assert_eq!(z.lines().count(), y.lines().count());
    let out = run(&["bvh", PRESET, "--up", "x"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("--up needs z or y, got 'x'"));
}
