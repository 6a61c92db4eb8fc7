//! BVH (Biovision Hierarchy) export of the arm's motion (section 2.4 of the paper: the joint
//! angles θ_n = f⁻¹(p_n), one frame per target), and a reader that checks it ([`parse`]).
//!
//! [`write()`] (a solution's sequence) and [`write_poses`] (any poses) emit
//! ```text
//! HIERARCHY
//! ROOT shoulder     OFFSET 0 0 0, CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
//!   JOINT elbow     OFFSET rest_dir·L₀, CHANNELS 3 Zrotation Xrotation Yrotation
//!     JOINT wrist   OFFSET rest_dir·L₁, CHANNELS 3 Zrotation Xrotation Yrotation
//!       End Site    OFFSET rest_dir·L₂ (the hand tip)
//! MOTION
//! Frames: N
//! Frame Time: 1/fps
//! ```
//! and one line per pose: the shoulder position (= `base`) then [`ArmPose::euler_deg`] of the
//! shoulder, elbow and wrist, in degrees with 12 decimals.
//!
//! Semantics, for both the writer and [`Bvh::fk`]: a joint's world transform is
//! parent · translate(OFFSET + position channels) · R(c₁)·R(c₂)·… over its rotation channels in
//! the listed order (here Rz·Rx·Ry). The root's OFFSET is 0, so readers that add the position
//! channels to the OFFSET and readers that replace it (three.js's BVHLoader) place it alike.
//! Invariant: `parse(write_poses(cfg, poses, fps, Up::Z)).fk(i)` = `[shoulder, elbow, wrist,
//! tip]` of `poses[i]` within 1e-9 for scenes of moderate size (angles are written to 1e-12°).
//!
//! Axes ([`Up`]): by default ([`Up::Z`]) coordinates are the scene's own, which are z-up (the
//! page draws them so). three.js and Blender's BVH importer treat Y as up unless told otherwise,
//! so such a file shows lying on its back there. [`Up::Y`] writes the same motion turned by −90°
//! about x, (x, y, z) ↦ (x, z, −y) — glTF's convention too ([`super::gltf`]) — offsets, root
//! positions and rotations alike (q ↦ r·q·r⁻¹, r = Rx(−90°)); the Euler angles are those of the
//! turned rotations. Invariant: `parse(write_poses(cfg, poses, fps, Up::Y)).fk(i)` =
//! `Up::Y.point` of the joints of `poses[i]` within 1e-9.
//!
//! The text is streamed, one line at a time.

mod reader;
#[cfg(test)]
mod tests;

pub use reader::{parse, Bvh, BvhJoint};

use super::Up;
use crate::ik::{quat_to_euler, ArmConfig, ArmPose, EULER_CHANNELS};
use crate::solve::{Sequence, Solution};
use glam::DVec3;
use std::io::{self, Write};

/// What [`write()`] writes: which sequence's motion, in which axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BvhOptions {
    /// Default: the velocity sequence.
    pub sequence: Sequence,
    /// Default: [`Up::Z`], the scene's own axes.
    pub up: Up,
}

impl Default for BvhOptions {
    fn default() -> Self {
        BvhOptions { sequence: Sequence::Velocity, up: Up::Z }
    }
}

/// The arm's motion along `options.sequence` of `sol`, as BVH in the axes `options.up`
/// (`velocurve bvh`). Fails only when `out` does.
pub fn write(sol: &Solution, options: &BvhOptions, out: &mut impl Write) -> io::Result<()> {
    write_poses(&sol.arm.config, sol.poses(options.sequence), sol.scene.fps, options.up, out)
}

/// [`write()`] into a string (`Bundle.bvh` and `Bundle.bvhWith` in the wasm layer).
pub fn to_string(sol: &Solution, options: &BvhOptions) -> String {
    let mut out = Vec::new();
    // Writing into a Vec cannot fail, and the text is ASCII.
    let _ = write(sol, options, &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// A number with 12 decimals; 0 (`0.000000000000`, never `-0.…`) when it is zero or not finite.
fn num(out: &mut impl Write, x: f64) -> io::Result<()> {
    if x.is_finite() && x != 0.0 {
        write!(out, "{x:.12}")
    } else {
        out.write_all(b"0.000000000000")
    }
}

fn offset(out: &mut impl Write, indent: &str, v: DVec3) -> io::Result<()> {
    write!(out, "{indent}OFFSET ")?;
    num(out, v.x)?;
    out.write_all(b" ")?;
    num(out, v.y)?;
    out.write_all(b" ")?;
    num(out, v.z)?;
    out.write_all(b"\n")
}

/// The BVH text for `poses` of the arm `cfg` at `fps` frames per second (30 when fps is not a
/// positive number) in the axes `up`. Non-finite values are written as 0.
pub fn write_poses(
    cfg: &ArmConfig,
    poses: &[ArmPose],
    fps: f64,
    up: Up,
    out: &mut impl Write,
) -> io::Result<()> {
    let [o0, o1, o2] = cfg.rest_offsets().map(|o| up.point(o));
    let rot = EULER_CHANNELS.join(" ");
    let fps = if fps.is_finite() && fps > 0.0 { fps } else { 30.0 };
    out.write_all(b"HIERARCHY\nROOT shoulder\n{\n")?;
    offset(out, "\t", DVec3::ZERO)?;
    write!(out, "\tCHANNELS 6 Xposition Yposition Zposition {rot}\n\tJOINT elbow\n\t{{\n")?;
    offset(out, "\t\t", o0)?;
    write!(out, "\t\tCHANNELS 3 {rot}\n\t\tJOINT wrist\n\t\t{{\n")?;
    offset(out, "\t\t\t", o1)?;
    write!(out, "\t\t\tCHANNELS 3 {rot}\n\t\t\tEnd Site\n\t\t\t{{\n")?;
    offset(out, "\t\t\t\t", o2)?;
    out.write_all(b"\t\t\t}\n\t\t}\n\t}\n}\nMOTION\n")?;
    writeln!(out, "Frames: {}\nFrame Time: {}", poses.len(), 1.0 / fps)?;
    for p in poses {
        let s = up.point(p.shoulder);
        let angles = match up {
            Up::Z => p.euler_deg,
            Up::Y => p.rotations.map(|q| quat_to_euler(up.rotation(q))),
        };
        for (i, x) in [s.x, s.y, s.z].into_iter().chain(angles.into_iter().flatten()).enumerate() {
            if i > 0 {
                out.write_all(b" ")?;
            }
            num(out, x)?;
        }
        out.write_all(b"\n")?;
    }
    Ok(())
}
