//! The BVH writer's round trips through the reader, its shape, and the reader's errors.

use super::*;
use crate::ik::{solve_sequence, HandMode, Limits, Target};
use glam::DQuat;

/// The BVH text of `poses` in the scene's axes.
fn write(cfg: &ArmConfig, poses: &[ArmPose], fps: f64) -> String {
    write_up(cfg, poses, fps, Up::Z)
}

/// The BVH text of `poses` in the axes `up`.
fn write_up(cfg: &ArmConfig, poses: &[ArmPose], fps: f64, up: Up) -> String {
    let mut out = Vec::new();
    write_poses(cfg, poses, fps, up, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

fn helix_targets(n: usize, center: DVec3) -> Vec<Target> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.03;
            let p = center + DVec3::new(t.cos(), t.sin(), 0.1 * t);
            let k = DVec3::new(-t.sin(), t.cos(), 0.1).normalize();
            Target { p, k, c: -DVec3::new(t.cos(), t.sin(), 0.0) / 1.01 }
        })
        .collect()
}

fn configs() -> Vec<ArmConfig> {
    let mut a = ArmConfig::new(DVec3::new(-2.0, 0.5, 0.3), [1.2, 1.0, 0.25]);
    a.hand = HandMode::Frenet;
    let mut b = ArmConfig::new(DVec3::new(3.0, -1.0, 4.0), [2.0, 1.5, 0.4]);
    b.rest_dir = DVec3::new(0.3, -0.8, 0.5);
    b.pole = DVec3::new(0.0, 5.0, 5.0);
    b.pole_is_point = true;
    b.limits = Limits { elbow: [10.0, 140.0], shoulder_cone: 100.0, wrist_cone: 60.0 };
    let c = ArmConfig::auto(&helix_targets(300, DVec3::ZERO).iter().map(|t| t.p).collect::<Vec<_>>());
    vec![a, b, c]
}

#[test]
fn round_trip_reproduces_every_pose() {
    let mut worst = 0.0f64;
    for cfg in configs() {
        let poses = solve_sequence(&cfg, &helix_targets(300, DVec3::new(0.0, 0.0, 0.5)));
        let text = write(&cfg, &poses, 24.0);
        let bvh = parse(&text).unwrap();
        let names: Vec<&str> = bvh.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["shoulder", "elbow", "wrist"]);
        assert_eq!(bvh.joints.iter().map(|j| j.parent).collect::<Vec<_>>(), [None, Some(0), Some(1)]);
        assert_eq!(bvh.joints[0].channels.len(), 6);
        assert_eq!(bvh.joints[2].channels, EULER_CHANNELS);
        assert!((bvh.frame_time - 1.0 / 24.0).abs() < 1e-15 && bvh.frames.len() == poses.len());
        let off = cfg.rest_offsets();
        assert!(
            bvh.joints[1].offset.distance(off[0]) < 1e-11
                && bvh.joints[2].end_site.unwrap().distance(off[2]) < 1e-11
        );
        for (i, pose) in poses.iter().enumerate() {
            let got = bvh.fk(i);
            let want = [pose.shoulder, pose.elbow, pose.wrist, pose.tip];
            let err = got.iter().zip(want).map(|(a, b)| a.distance(b)).fold(0.0, f64::max);
            worst = worst.max(err);
            assert!(got.len() == 4 && err < 1e-9, "frame {i}: {err}");
        }
    }
    eprintln!("BVH round trip: max position error {worst:e}");
}

#[test]
fn y_up_turns_the_motion_by_minus_90_degrees_about_x() {
    let mut worst = 0.0f64;
    for cfg in configs() {
        let poses = solve_sequence(&cfg, &helix_targets(200, DVec3::new(0.0, 0.0, 0.5)));
        let bvh = parse(&write_up(&cfg, &poses, 24.0, Up::Y)).unwrap();
        let off = cfg.rest_offsets();
        // Independently of Up::point: the turned offset is Rx(−90°)·offset.
        let r = DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2);
        assert!(bvh.joints[1].offset.distance(r * off[0]) < 1e-11, "{:?}", bvh.joints[1].offset);
        for (i, pose) in poses.iter().enumerate() {
            let want = [pose.shoulder, pose.elbow, pose.wrist, pose.tip].map(|p| r * p);
            let err = bvh.fk(i).iter().zip(want).map(|(a, b)| a.distance(b)).fold(0.0, f64::max);
            worst = worst.max(err);
            assert!(err < 1e-9, "frame {i}: {err}");
        }
    }
    assert_eq!(Up::parse("y"), Some(Up::Y));
    assert_eq!(Up::parse("x"), None);
    eprintln!("BVH y-up round trip: max position error {worst:e}");
}

#[test]
fn output_is_in_the_shape_three_js_reads() {
    let cfg = ArmConfig::new(DVec3::new(0.0, 1.0, 0.0), [1.0, 1.0, 0.2]);
    let poses = solve_sequence(&cfg, &helix_targets(5, DVec3::new(0.8, 1.0, 0.0)));
    let text = write(&cfg, &poses, 30.0);
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    for want in
        ["HIERARCHY", "ROOT shoulder", "JOINT elbow", "JOINT wrist", "End Site", "MOTION", "Frames: 5"]
    {
        assert!(lines.contains(&want), "{want}");
    }
    assert!(lines.contains(&"CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"));
    assert_eq!(lines.iter().filter(|l| **l == "CHANNELS 3 Zrotation Xrotation Yrotation").count(), 2);
    assert!(lines.contains(&"Frame Time: 0.03333333333333333"));
    assert_eq!(lines.iter().filter(|l| l.starts_with("OFFSET")).count(), 4);
    let frames = &lines[lines.len() - 5..];
    for f in frames {
        let vals: Vec<&str> = f.split(' ').collect();
        assert_eq!(vals.len(), 12);
        assert!(vals.iter().all(|v| v.split_once('.').is_some_and(|(_, d)| d.len() >= 6)));
    }
    assert!(frames[0].starts_with("0.000000000000 1.000000000000 0.000000000000 "));
    assert!(write(&cfg, &[], f64::NAN).contains("Frames: 0\nFrame Time: 0.03333333333333333\n"));
}

#[test]
fn reads_other_files() {
    let text = "HIERARCHY\nROOT hips\n{\n  OFFSET 1 2 3\n  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n  JOINT a { OFFSET 0 1 0 CHANNELS 1 zrotation End Site { OFFSET 1 0 0 } }\n  JOINT b\n  {\n    OFFSET 0 0 2\n  }\n}\nMOTION\nFrames: 3\nFrame Time: 0.5\n\n10 0 0 0 0 90 90\n0 0 0 90 0 0 0\n0 0 0 90 0 90 0\n";
    let bvh = parse(text).unwrap();
    assert_eq!(bvh.joints.len(), 3);
    assert_eq!(bvh.joints[1].channels, ["Zrotation"]);
    assert_eq!(bvh.joints[2].parent, Some(0));
    let close =
        |a: &[DVec3], b: &[DVec3]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.distance(*y) < 1e-12);
    // Frame 0: root at (11, 2, 3), turned 90° about z: a at root + (−1, 0, 0); a's own 90° about z
    // turns its end site (1, 0, 0) by 180° in total, b at root + (0, 0, 2).
    let f0 = [
        DVec3::new(11.0, 2.0, 3.0),
        DVec3::new(10.0, 2.0, 3.0),
        DVec3::new(11.0, 2.0, 5.0),
        DVec3::new(9.0, 2.0, 3.0),
    ];
    assert!(close(&bvh.fk(0), &f0), "{:?}", bvh.fk(0));
    // Frame 1: 90° about x maps (0, 1, 0) to (0, 0, 1) and (0, 0, 2) to (0, −2, 0).
    let f1 = [
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(1.0, 2.0, 4.0),
        DVec3::new(1.0, 0.0, 3.0),
        DVec3::new(2.0, 2.0, 4.0),
    ];
    assert!(close(&bvh.fk(1), &f1), "{:?}", bvh.fk(1));
    // Frame 2: R = Rx(90°)·Rz(90°) in the listed order: (0, 1, 0) ↦ (−1, 0, 0), (1, 0, 0) ↦ (0, 0, 1).
    let f2 = [
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(0.0, 2.0, 3.0),
        DVec3::new(1.0, 0.0, 3.0),
        DVec3::new(0.0, 2.0, 4.0),
    ];
    assert!(close(&bvh.fk(2), &f2) && close(&bvh.fk(9), &f2), "{:?}", bvh.fk(2));
    let rest = Bvh { frames: vec![], ..bvh };
    assert!(close(&rest.fk(0)[..1], &[DVec3::new(1.0, 2.0, 3.0)]));
}

#[test]
fn parse_errors_name_the_line() {
    let good = write(&ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.2]), &[], 30.0) + "0 0 0 0 0 0 0 0 0 0 0 0\n";
    let good = good.replace("Frames: 0", "Frames: 1");
    assert!(parse(&good).is_ok());
    let cases = [
        (good.replace("HIERARCHY", "HIERARCH"), "line 1: expected 'HIERARCHY', got 'HIERARCH'"),
        (
            good.replace("\tOFFSET 0.000000000000 0.000000000000 0.000000000000", "\tOFFSET 0 x 0"),
            "line 4: 'x' is not a finite number",
        ),
        (good.replace("CHANNELS 6", "CHANNELS 7"), "line 5: at most 6 channels per joint, got 7"),
        (good.replace("CHANNELS 6 Xposition", "CHANNELS 6 Wposition"), "line 5: unknown channel 'Wposition'"),
        (good.replace("CHANNELS 3", "CHANNELS x"), "line 9: expected a count, got 'x'"),
        (
            good.replace("\t\tJOINT wrist", "\t\tJOINTS wrist"),
            "line 10: unexpected 'JOINTS' in joint 'elbow'",
        ),
        (
            good.replace("Frame Time: 0.03333333333333333", "Frame Time: 0"),
            "line 23: Frame Time must be a positive number, got '0'",
        ),
        (good.replace("Frames: 1", "Frames: 2"), "line 24: expected 2 frames, got 1"),
        (
            good.replace("0 0 0 0 0 0 0 0 0 0 0 0", "0 0 0 0 0 0 0 0 0 0 0"),
            "line 24: expected 12 values, got 11",
        ),
        (
            good.replace("0 0 0 0 0 0 0 0 0 0 0 0", "0 0 0 0 0 0 0 0 0 0 0 nan"),
            "line 24: 'nan' is not a finite number",
        ),
        (good.clone() + "1 1 1 1 1 1 1 1 1 1 1 1\n", "line 25: more frame lines than 'Frames: 1'"),
        (good.replace("MOTION", "ROOT"), "line 21: only one ROOT is supported"),
        (
            good[..good.find("MOTION").unwrap()].to_string(),
            "line 20: unexpected end of file, expected MOTION",
        ),
        (good.replace("\t\t\t\tOFFSET", "\t\t\t\tOFFSETS"), "line 16: expected 'OFFSET', got 'OFFSETS'"),
        (String::new(), "line 1: unexpected end of file, expected 'HIERARCHY'"),
    ];
    for (text, want) in cases {
        let e = parse(&text).unwrap_err();
        assert_eq!(e.field(), None);
        assert_eq!(e.to_string(), want);
    }
    let no_offset = "HIERARCHY\nROOT r\n{\n}\nMOTION\nFrames: 0\nFrame Time: 1\n";
    assert_eq!(parse(no_offset).unwrap_err().to_string(), "line 4: joint 'r' has no OFFSET");
    // Mutations of a valid file never panic and always give a one-line `line N:` error.
    let mut seed = 0x1234_5678_u64;
    let toks: Vec<&str> = good.split(' ').collect();
    for _ in 0..3000 {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let i = (seed >> 33) as usize % toks.len();
        let garbage = ["", "{", "}", "JOINT", "End", "-1e999", "99999999999999999999", "\n", "MOTION"]
            [(seed >> 20) as usize % 9];
        let text = [&toks[..i], &[garbage], &toks[(i + (seed >> 60) as usize % 2).min(toks.len())..]]
            .concat()
            .join(" ");
        if let Err(e) = parse(&text) {
            let e = e.to_string();
            assert!(e.starts_with("line ") && !e.contains('\n'), "{e}");
        }
        let cut = (seed >> 7) as usize % good.len();
        let _ = parse(&good[..cut]);
    }
}
