//! A reader of BVH files with one ROOT ([`parse`]) and their forward kinematics ([`Bvh::fk`]):
//! what checks the writer ([`super::write_poses`]) in the tests, and reads other programs'
//! files. The semantics are the writer's (see [`super`]): a joint's world transform is
//! parent · translate(OFFSET + position channels) · R(c₁)·R(c₂)·… over its rotation channels in
//! the listed order.

use crate::Error;
use glam::{DQuat, DVec3};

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
