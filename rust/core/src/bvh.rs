//! BVH (Biovision Hierarchy) export of the arm's motion (section 2.4 of the paper: the joint angles
//! θ_n = f⁻¹(p_n), one frame per target), and a reader that checks it.
//!
//! [`write()`] emits
//! ```text
//! HIERARCHY
//! ROOT shoulder                 OFFSET 0 0 0, CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
//!   JOINT elbow                 OFFSET rest_dir·L₀, CHANNELS 3 Zrotation Xrotation Yrotation
//!     JOINT wrist               OFFSET rest_dir·L₁, CHANNELS 3 Zrotation Xrotation Yrotation
//!       End Site                OFFSET rest_dir·L₂ (the hand tip)
//! MOTION
//! Frames: N
//! Frame Time: 1/fps
//! ```
//! and one line per pose: the shoulder position (= `base`) then [`ArmPose::euler_deg`] of the
//! shoulder, elbow and wrist, in degrees with 12 decimals.
//!
//! Semantics, for both [`write()`] and [`Bvh::fk`]: a joint's world transform is
//! parent · translate(OFFSET + position channels) · R(c₁)·R(c₂)·… over its rotation channels in
//! the listed order (here Rz·Rx·Ry). The root's OFFSET is 0, so readers that add the position
//! channels to the OFFSET and readers that replace it (three.js's BVHLoader) place it alike.
//! Invariant: `parse(write(cfg, poses, fps)).fk(i)` = `[shoulder, elbow, wrist, tip]` of `poses[i]`
//! within 1e-9 for scenes of moderate size (angles are written to 1e-12°).
//!
//! Axes ([`Up`]): by default ([`Up::Z`]) coordinates are the scene's own, which are z-up (the
//! page draws them so). three.js and Blender's BVH importer treat Y as up unless told otherwise,
//! so such a file shows lying on its back there. [`Up::Y`] writes the same motion turned by −90°
//! about x, (x, y, z) ↦ (x, z, −y) — glTF's convention too ([`crate::gltf`]) — offsets, root
//! positions and rotations alike (q ↦ r·q·r⁻¹, r = Rx(−90°)); the Euler angles are those of the
//! turned rotations. Invariant: `parse(write_up(cfg, poses, fps, Up::Y)).fk(i)` =
//! `Up::Y.point` of the joints of `poses[i]` within 1e-9.

use crate::ik::{quat_to_euler, ArmConfig, ArmPose, EULER_CHANNELS};
use crate::solve::{Sequence, Solution};
use crate::Error;
use glam::{DQuat, DVec3};

/// Which scene axis a file's "up" is: the coordinates as they are (z-up, [`Up::Z`]) or turned so
/// that the scene's z is the file's y ([`Up::Y`]: (x, y, z) ↦ (x, z, −y), a rotation by −90°
/// about x, so lengths, angles and handedness are kept).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Up {
    /// The scene's coordinates unchanged (z is up).
    #[default]
    Z,
    /// y-up: (x, y, z) ↦ (x, z, −y), as three.js, Blender's importers and glTF expect.
    Y,
}

impl Up {
    /// `"z"` or `"y"`.
    pub fn parse(s: &str) -> Option<Up> {
        match s {
            "z" | "Z" => Some(Up::Z),
            "y" | "Y" => Some(Up::Y),
            _ => None,
        }
    }

    /// A point or direction in the file's axes.
    pub fn point(self, v: DVec3) -> DVec3 {
        match self {
            Up::Z => v,
            Up::Y => DVec3::new(v.x, v.z, -v.y),
        }
    }

    /// A rotation in the file's axes: r·q·r⁻¹, whose axis is `point(axis of q)` and whose angle
    /// is q's.
    pub fn rotation(self, q: DQuat) -> DQuat {
        let v = self.point(DVec3::new(q.x, q.y, q.z));
        DQuat::from_xyzw(v.x, v.y, v.z, q.w)
    }
}

impl Solution {
    /// The arm's motion along `seq` as a BVH file in the axes `up` ([`Solution::bvh`] is
    /// `bvh_up(seq, Up::Z)`).
    pub fn bvh_up(&self, seq: Sequence, up: Up) -> String {
        write_up(&self.arm.config, self.poses(seq), self.scene.fps, up)
    }
}

/// A parsed BVH file.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// In file order (depth first), which is also the order of their channels in a frame.
    pub joints: Vec<BvhJoint>,
    pub frame_time: f64,
    /// One row per frame, every joint's channel values in order.
    pub frames: Vec<Vec<f64>>,
}

/// One ROOT or JOINT.
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJoint {
    pub name: String,
    /// Index into [`Bvh::joints`]; always less than the joint's own.
    pub parent: Option<usize>,
    pub offset: DVec3,
    /// Canonical names: Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation.
    pub channels: Vec<String>,
    pub end_site: Option<DVec3>,
}

const CHANNELS: [&str; 6] = ["Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"];

/// The BVH text for `poses` at `fps` frames per second (30 when fps is not a positive number).
/// Non-finite values are written as 0.
pub fn write(cfg: &ArmConfig, poses: &[ArmPose], fps: f64) -> String {
    write_up(cfg, poses, fps, Up::Z)
}

/// [`write()`] in the axes `up` (see [`Up`]).
pub fn write_up(cfg: &ArmConfig, poses: &[ArmPose], fps: f64, up: Up) -> String {
    let num = |x: f64| if x.is_finite() && x != 0.0 { format!("{x:.12}") } else { format!("{:.12}", 0.0) };
    let v3 = |v: DVec3| format!("{} {} {}", num(v.x), num(v.y), num(v.z));
    let [o0, o1, o2] = cfg.rest_offsets().map(|o| up.point(o));
    let rot = EULER_CHANNELS.join(" ");
    let fps = if fps.is_finite() && fps > 0.0 { fps } else { 30.0 };
    let mut out = vec![
        "HIERARCHY".to_string(),
        "ROOT shoulder".into(),
        "{".into(),
        format!("\tOFFSET {}", v3(DVec3::ZERO)),
        format!("\tCHANNELS 6 Xposition Yposition Zposition {rot}"),
        "\tJOINT elbow".into(),
        "\t{".into(),
        format!("\t\tOFFSET {}", v3(o0)),
        format!("\t\tCHANNELS 3 {rot}"),
        "\t\tJOINT wrist".into(),
        "\t\t{".into(),
        format!("\t\t\tOFFSET {}", v3(o1)),
        format!("\t\t\tCHANNELS 3 {rot}"),
        "\t\t\tEnd Site".into(),
        "\t\t\t{".into(),
        format!("\t\t\t\tOFFSET {}", v3(o2)),
        "\t\t\t}".into(),
        "\t\t}".into(),
        "\t}".into(),
        "}".into(),
        "MOTION".into(),
        format!("Frames: {}", poses.len()),
        format!("Frame Time: {}", 1.0 / fps),
    ];
    for p in poses {
        let s = up.point(p.shoulder);
        let mut vals = vec![s.x, s.y, s.z];
        match up {
            Up::Z => vals.extend(p.euler_deg.iter().flatten()),
            Up::Y => vals.extend(p.rotations.iter().flat_map(|&q| quat_to_euler(up.rotation(q)))),
        }
        out.push(vals.into_iter().map(num).collect::<Vec<_>>().join(" "));
    }
    out.push(String::new());
    out.join("\n")
}

/// Read a BVH file with one ROOT. Errors are one line, `line N: …`, about no scene field
/// ([`Error::new`]).
pub fn parse(text: &str) -> Result<Bvh, Error> {
    let mut p = Parser {
        toks: text
            .lines()
            .enumerate()
            .flat_map(|(i, l)| l.split_whitespace().map(move |t| (i + 1, t)))
            .collect(),
        at: 0,
        last_line: text.lines().count().max(1),
    };
    p.expect("HIERARCHY")?;
    p.expect("ROOT")?;
    let mut joints = vec![p.joint(None)?];
    let mut has_offset = vec![false];
    let mut stack = vec![0usize];
    while let Some(&top) = stack.last() {
        let (ln, t) = p.next("OFFSET, CHANNELS, JOINT, End Site or }")?;
        match t {
            "OFFSET" if has_offset[top] => {
                return Err(Error::new(format!("line {ln}: second OFFSET in joint '{}'", joints[top].name)))
            }
            "OFFSET" => {
                joints[top].offset = p.vec3()?;
                has_offset[top] = true;
            }
            "CHANNELS" if !joints[top].channels.is_empty() => {
                return Err(Error::new(format!("line {ln}: second CHANNELS in joint '{}'", joints[top].name)))
            }
            "CHANNELS" => {
                let (ln, n) = p.count()?;
                if n > 6 {
                    return Err(Error::new(format!("line {ln}: at most 6 channels per joint, got {n}")));
                }
                for _ in 0..n {
                    let (ln, c) = p.next("a channel name")?;
                    let canon = CHANNELS.iter().find(|k| k.eq_ignore_ascii_case(c));
                    joints[top].channels.push(
                        canon
                            .ok_or_else(|| Error::new(format!("line {ln}: unknown channel '{c}'")))?
                            .to_string(),
                    );
                }
            }
            "JOINT" => {
                joints.push(p.joint(Some(top))?);
                has_offset.push(false);
                stack.push(joints.len() - 1);
            }
            "End" => {
                p.expect("Site")?;
                p.expect("{")?;
                p.expect("OFFSET")?;
                let o = p.vec3()?;
                p.expect("}")?;
                if joints[top].end_site.replace(o).is_some() {
                    return Err(Error::new(format!(
                        "line {ln}: second End Site in joint '{}'",
                        joints[top].name
                    )));
                }
            }
            "}" if !has_offset[top] => {
                return Err(Error::new(format!("line {ln}: joint '{}' has no OFFSET", joints[top].name)))
            }
            "}" => {
                stack.pop();
            }
            _ => {
                return Err(Error::new(format!(
                    "line {ln}: unexpected '{t}' in joint '{}'",
                    joints[top].name
                )))
            }
        }
    }
    match p.next("MOTION")? {
        (_, "MOTION") => {}
        (ln, "ROOT") => return Err(Error::new(format!("line {ln}: only one ROOT is supported"))),
        (ln, t) => return Err(Error::new(format!("line {ln}: expected 'MOTION', got '{t}'"))),
    }
    p.expect("Frames:")?;
    let (_, n) = p.count()?;
    p.expect("Frame")?;
    p.expect("Time:")?;
    let (time_line, t) = p.next("the frame time")?;
    let frame_time = match t.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => x,
        _ => {
            return Err(Error::new(format!(
                "line {time_line}: Frame Time must be a positive number, got '{t}'"
            )))
        }
    };
    let width: usize = joints.iter().map(|j| j.channels.len()).sum();
    let mut frames: Vec<Vec<f64>> = Vec::new();
    let rest = &p.toks[p.at..];
    if width == 0 {
        if let Some((ln, t)) = rest.first() {
            return Err(Error::new(format!("line {ln}: no channels, yet a value '{t}'")));
        }
        if n > p.last_line - time_line {
            return Err(Error::new(format!(
                "line {}: expected {n} frames, got {}",
                p.last_line,
                p.last_line - time_line
            )));
        }
        frames.resize(n, Vec::new());
    }
    for row in rest.chunk_by(|a, b| a.0 == b.0) {
        let ln = row[0].0;
        if frames.len() == n {
            return Err(Error::new(format!("line {ln}: more frame lines than 'Frames: {n}'")));
        }
        if row.len() != width {
            return Err(Error::new(format!("line {ln}: expected {width} values, got {}", row.len())));
        }
        let vals = row.iter().map(|(_, t)| match t.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(Error::new(format!("line {ln}: '{t}' is not a finite number"))),
        });
        frames.push(vals.collect::<Result<_, _>>()?);
    }
    if frames.len() < n {
        return Err(Error::new(format!("line {}: expected {n} frames, got {}", p.last_line, frames.len())));
    }
    Ok(Bvh { joints, frame_time, frames })
}

impl Bvh {
    /// World positions of every joint (in [`Bvh::joints`] order), then of every End Site (in the
    /// order of their joints), at `frame`: world = parent · translate(OFFSET + positions) · R(c₁)·R(c₂)·…
    /// A frame past the end uses the last one; without frames every channel is 0 (the rest pose).
    pub fn fk(&self, frame: usize) -> Vec<DVec3> {
        let vals: &[f64] = self.frames.get(frame).or(self.frames.last()).map_or(&[], |f| f.as_slice());
        let mut world: Vec<(DVec3, DQuat)> = Vec::with_capacity(self.joints.len());
        let mut at = 0;
        for j in &self.joints {
            let (mut t, mut q) = (j.offset, DQuat::IDENTITY);
            for c in &j.channels {
                let x = vals.get(at).copied().unwrap_or(0.0);
                at += 1;
                match c.as_str() {
                    "Xposition" => t.x += x,
                    "Yposition" => t.y += x,
                    "Zposition" => t.z += x,
                    "Xrotation" => q *= DQuat::from_rotation_x(x.to_radians()),
                    "Yrotation" => q *= DQuat::from_rotation_y(x.to_radians()),
                    "Zrotation" => q *= DQuat::from_rotation_z(x.to_radians()),
                    _ => {}
                }
            }
            let (pp, pq) =
                j.parent.and_then(|i| world.get(i).copied()).unwrap_or((DVec3::ZERO, DQuat::IDENTITY));
            world.push((pp + pq * t, (pq * q).normalize()));
        }
        let mut out: Vec<DVec3> = world.iter().map(|w| w.0).collect();
        out.extend(self.joints.iter().zip(&world).filter_map(|(j, (p, q))| j.end_site.map(|e| *p + *q * e)));
        out
    }
}

/// Whitespace tokens with their line numbers.
struct Parser<'a> {
    toks: Vec<(usize, &'a str)>,
    at: usize,
    last_line: usize,
}

impl<'a> Parser<'a> {
    fn next(&mut self, what: &str) -> Result<(usize, &'a str), Error> {
        let t = self.toks.get(self.at).copied();
        self.at += 1;
        t.ok_or_else(|| {
            Error::new(format!("line {}: unexpected end of file, expected {what}", self.last_line))
        })
    }

    fn expect(&mut self, word: &str) -> Result<(), Error> {
        match self.next(&format!("'{word}'"))? {
            (_, t) if t == word => Ok(()),
            (ln, t) => Err(Error::new(format!("line {ln}: expected '{word}', got '{t}'"))),
        }
    }

    fn vec3(&mut self) -> Result<DVec3, Error> {
        let mut v = [0.0; 3];
        for x in &mut v {
            let (ln, t) = self.next("a number")?;
            *x = t
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| Error::new(format!("line {ln}: '{t}' is not a finite number")))?;
        }
        Ok(DVec3::from(v))
    }

    fn count(&mut self) -> Result<(usize, usize), Error> {
        let (ln, t) = self.next("a count")?;
        t.parse().map(|n| (ln, n)).map_err(|_| Error::new(format!("line {ln}: expected a count, got '{t}'")))
    }

    /// A joint's name and opening brace.
    fn joint(&mut self, parent: Option<usize>) -> Result<BvhJoint, Error> {
        let (ln, name) = self.next("a joint name")?;
        if name == "{" {
            return Err(Error::new(format!("line {ln}: joint without a name")));
        }
        self.expect("{")?;
        Ok(BvhJoint {
            name: name.to_string(),
            parent,
            offset: DVec3::ZERO,
            channels: Vec::new(),
            end_site: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::{solve_sequence, ArmConfig, HandMode, Limits, Target};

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
        let close = |a: &[DVec3], b: &[DVec3]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.distance(*y) < 1e-12)
        };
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
        let good =
            write(&ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.2]), &[], 30.0) + "0 0 0 0 0 0 0 0 0 0 0 0\n";
        let good = good.replace("Frames: 0", "Frames: 1");
        assert!(parse(&good).is_ok());
        let cases = [
            (good.replace("HIERARCHY", "HIERARCH"), "line 1: expected 'HIERARCHY', got 'HIERARCH'"),
            (
                good.replace("\tOFFSET 0.000000000000 0.000000000000 0.000000000000", "\tOFFSET 0 x 0"),
                "line 4: 'x' is not a finite number",
            ),
            (good.replace("CHANNELS 6", "CHANNELS 7"), "line 5: at most 6 channels per joint, got 7"),
            (
                good.replace("CHANNELS 6 Xposition", "CHANNELS 6 Wposition"),
                "line 5: unknown channel 'Wposition'",
            ),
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
}
