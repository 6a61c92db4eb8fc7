//! The JSON export, `velocurve sample`'s output: one line,
//! `{"version", "method", "length", "velocity": [{"t", "s", "p", "v", "residual", …}…],
//! "linear": [{"t", "s", "p", …}…], "singular_points": [{"p", "s", "sigma", "crossing",
//! "crossings"}…], "arm": {"config", "channels", "velocity": [pose…], "linear": [pose…]},
//! "violations": [{"sequence", "limit", "first_frame", "last_frame", "max"}…]}`, a pose being
//! `{"shoulder", "elbow", "wrist"}` (degrees, in `channels` order), `"reached"`, `"distance"`.
//!
//! Every sample also has its kinematics ([`Solution::kinematics_iter`], eqs. 7–8 and the jerk):
//! `"a_t"`, `"a_n"`, `"jerk"` (the vector d³p/dt³), `"axis_v"` (ṗ), `"axis_a"` (p̈),
//! `"joint_rate"` and `"joint_acc"` (deg/s, deg/s²: per joint, its channels in `channels`
//! order); `violations` is empty without `limits`.
//!
//! The document is streamed: each number is written as it is read from the solution, and the
//! kinematics are computed as they are written unless the solution keeps them, so the memory used
//! is the solution's, not the text's (162 MB for the 100,001-frame scene
//! `tests/fixtures/heavy-100001.json`) nor the kinematics' (68 MB there). The text is serde_json's compact form,
//! byte for byte: numbers in the shortest form that reads back to the same f64 (`1.0`, `1e-7`),
//! integers without a fraction, non-finite numbers as `null`, keys in the order above (checked
//! against a `serde_json::Value` built from the same solution in the tests).

use crate::ik::{ArmPose, EULER_CHANNELS};
use crate::kinematics::Kinematics;
use crate::sampler::Sample;
use crate::solve::{Sequence, Solution};
use serde_json::{json, Value};
use std::io::{self, Write};

/// Write `sol` as JSON (see the module docs) and a newline to `out`. Fails only when `out` does.
pub fn write(sol: &Solution, out: &mut impl Write) -> io::Result<()> {
    write!(out, "{{\"version\":1,\"method\":")?;
    value(out, &json!(sol.sampling.method.name()))?;
    field(out, "length", |o| num(o, sol.sampling.length))?;
    for (key, seq) in [("velocity", Sequence::Velocity), ("linear", Sequence::Linear)] {
        let with_v = seq == Sequence::Velocity;
        let samples = sol.samples(seq).iter().zip(sol.kinematics_iter(seq));
        field(out, key, |o| list(o, samples, |o, (s, k)| sample(o, s, &k, with_v)))?;
    }
    field(out, "singular_points", |o| {
        list(o, &sol.sampling.singular_points, |o, p| {
            value(
                o,
                &json!({"p": p.p.to_array(), "s": p.s, "sigma": p.sigma, "crossing": p.crossing,
                "crossings": p.crossings}),
            )
        })
    })?;
    out.write_all(b",\"arm\":{\"config\":")?;
    value(out, &sol.arm.config.to_json())?;
    field(out, "channels", |o| value(o, &json!(EULER_CHANNELS)))?;
    for (key, seq) in [("velocity", Sequence::Velocity), ("linear", Sequence::Linear)] {
        field(out, key, |o| list(o, sol.poses(seq), pose))?;
    }
    out.write_all(b"}")?;
    field(out, "violations", |o| {
        list(o, sol.violations(), |o, v| {
            let w = &v.violation;
            value(
                o,
                &json!({"sequence": v.sequence.name(), "limit": w.limit.name(),
                "first_frame": w.first_frame, "last_frame": w.last_frame, "max": w.max}),
            )
        })
    })?;
    out.write_all(b"}\n")
}

/// [`write()`] into a string (the same text, final newline included).
pub fn to_string(sol: &Solution) -> String {
    let mut out = Vec::new();
    // Writing into a Vec cannot fail, and the text is UTF-8 (serde_json's and ours).
    let _ = write(sol, &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// A small value in serde_json's compact form.
fn value(out: &mut impl Write, v: &Value) -> io::Result<()> {
    serde_json::to_writer(out, v).map_err(io::Error::from)
}

/// A number as serde_json writes it: the shortest form that reads back to `x`, `null` when not
/// finite (as `json!(x)` would be).
fn num(out: &mut impl Write, x: f64) -> io::Result<()> {
    serde_json::to_writer(out, &x).map_err(io::Error::from)
}

/// `,"name":` and the value `write_value` writes: a key of an object after its first.
fn field<W: Write>(
    out: &mut W,
    name: &str,
    write_value: impl FnOnce(&mut W) -> io::Result<()>,
) -> io::Result<()> {
    out.write_all(b",\"")?;
    out.write_all(name.as_bytes())?;
    out.write_all(b"\":")?;
    write_value(out)
}

/// `[…]`: each of `items` written by `item`, separated by commas.
fn list<W: Write, T>(
    out: &mut W,
    items: impl IntoIterator<Item = T>,
    mut item: impl FnMut(&mut W, T) -> io::Result<()>,
) -> io::Result<()> {
    out.write_all(b"[")?;
    for (i, x) in items.into_iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        item(out, x)?;
    }
    out.write_all(b"]")
}

/// `[x,y,z]`.
fn nums(out: &mut impl Write, xs: &[f64]) -> io::Result<()> {
    list(out, xs, |o, &x| num(o, x))
}

/// Per joint, its 3 channels: `[[…],[…],[…]]`.
fn per_joint(out: &mut impl Write, a: &[f64; 9]) -> io::Result<()> {
    list(out, a.chunks_exact(3), |o, c| nums(o, c))
}

fn sample(out: &mut impl Write, s: &Sample, k: &Kinematics, with_v: bool) -> io::Result<()> {
    out.write_all(b"{\"t\":")?;
    num(out, s.t)?;
    field(out, "s", |o| num(o, s.s))?;
    field(out, "p", |o| nums(o, &s.p.to_array()))?;
    if with_v {
        field(out, "v", |o| num(o, s.v))?;
        field(out, "residual", |o| num(o, s.residual))?;
    }
    field(out, "a_t", |o| num(o, k.a_t))?;
    field(out, "a_n", |o| num(o, k.a_n))?;
    field(out, "jerk", |o| nums(o, &k.jerk.to_array()))?;
    field(out, "axis_v", |o| nums(o, &k.velocity.to_array()))?;
    field(out, "axis_a", |o| nums(o, &k.acceleration.to_array()))?;
    field(out, "joint_rate", |o| per_joint(o, &k.joint_rate))?;
    field(out, "joint_acc", |o| per_joint(o, &k.joint_acc))?;
    out.write_all(b"}")
}

fn pose(out: &mut impl Write, p: &ArmPose) -> io::Result<()> {
    out.write_all(b"{\"shoulder\":")?;
    nums(out, &p.euler_deg[0])?;
    field(out, "elbow", |o| nums(o, &p.euler_deg[1]))?;
    field(out, "wrist", |o| nums(o, &p.euler_deg[2]))?;
    out.write_all(if p.reached { b",\"reached\":true" } else { b",\"reached\":false" })?;
    field(out, "distance", |o| num(o, p.distance))?;
    out.write_all(b"}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// The writer before it streamed (`serde_json::Value`s, then `to_string`): the reference the
    /// streamed text must equal byte for byte.
    fn reference(sol: &Solution) -> String {
        let per_joint = |a: &[f64; 9]| json!([[a[0], a[1], a[2]], [a[3], a[4], a[5]], [a[6], a[7], a[8]]]);
        let sample_json = |s: &Sample, k: &Kinematics, with_v: bool| {
            let mut o = json!({"t": s.t, "s": s.s, "p": s.p.to_array()});
            if with_v {
                o["v"] = json!(s.v);
                o["residual"] = json!(s.residual);
            }
            o["a_t"] = json!(k.a_t);
            o["a_n"] = json!(k.a_n);
            o["jerk"] = json!(k.jerk.to_array());
            o["axis_v"] = json!(k.velocity.to_array());
            o["axis_a"] = json!(k.acceleration.to_array());
            o["joint_rate"] = per_joint(&k.joint_rate);
            o["joint_acc"] = per_joint(&k.joint_acc);
            o
        };
        let pose_json = |p: &ArmPose| {
            json!({"shoulder": p.euler_deg[0], "elbow": p.euler_deg[1], "wrist": p.euler_deg[2],
                "reached": p.reached, "distance": p.distance})
        };
        let seq = |q: Sequence, with_v: bool| -> Vec<Value> {
            sol.samples(q).iter().zip(sol.kinematics(q)).map(|(s, k)| sample_json(s, k, with_v)).collect()
        };
        let violations: Vec<Value> = sol
            .violations()
            .iter()
            .map(|v| {
                json!({"sequence": v.sequence.name(), "limit": v.violation.limit.name(),
                    "first_frame": v.violation.first_frame, "last_frame": v.violation.last_frame,
                    "max": v.violation.max})
            })
            .collect();
        let singular: Vec<Value> = sol
            .sampling
            .singular_points
            .iter()
            .map(|p| {
                json!({"p": p.p.to_array(), "s": p.s, "sigma": p.sigma, "crossing": p.crossing,
                    "crossings": p.crossings})
            })
            .collect();
        let v = json!({
            "version": 1,
            "method": sol.sampling.method.name(),
            "length": sol.sampling.length,
            "velocity": seq(Sequence::Velocity, true),
            "linear": seq(Sequence::Linear, false),
            "singular_points": singular,
            "arm": {
                "config": sol.arm.config.to_json(),
                "channels": EULER_CHANNELS,
                "velocity": sol.arm.velocity.iter().map(pose_json).collect::<Vec<_>>(),
                "linear": sol.arm.linear.iter().map(pose_json).collect::<Vec<_>>(),
            },
            "violations": violations,
        });
        format!("{v}\n")
    }

    /// Every preset, with and without limits (violations, kinematics) and with each method:
    /// the streamed text is the `Value`'s, byte for byte.
    #[test]
    fn streamed_text_is_serde_json_s() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/presets/");
        let mut compared = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
            for (method, limits) in [("exact", None), ("taylor", Some(json!({"speed": 0.3, "jerk": 2})))] {
                let mut v: Value = serde_json::from_str(&text).unwrap();
                v["method"] = json!(method);
                if let Some(l) = limits {
                    v["limits"] = l;
                }
                // eq. (10) may stop at a singular point (crossing cylinders): not this test's concern.
                let Ok(sol) = Scene::from_value(&v).unwrap().solve() else { continue };
                let (got, want) = (to_string(&sol), reference(&sol));
                assert!(got == want, "{}: streamed JSON differs from serde_json's", v["surfaces"]);
                compared += 1;
            }
        }
        assert!(compared >= 13, "{compared}");
    }
}
