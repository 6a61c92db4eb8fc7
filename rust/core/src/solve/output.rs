//! The writers of a [`Solution`]: one JSON form and one CSV form, used by `velocurve sample`
//! and by the page's exports alike.

use super::{Sequence, Solution};
use crate::ik::{ArmPose, EULER_CHANNELS};
use crate::kinematics::Kinematics;
use crate::sampler::Sample;
use serde_json::{json, Value};
use std::fmt::Write;

/// Per joint, its 3 channels.
fn per_joint(a: &[f64; 9]) -> Value {
    json!([[a[0], a[1], a[2]], [a[3], a[4], a[5]], [a[6], a[7], a[8]]])
}

fn sample_json(s: &Sample, k: &Kinematics, with_v: bool) -> Value {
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
}

/// The CSV columns added when the scene has `limits`.
fn kinematics_header() -> String {
    let mut h = String::from(",a_t,a_n,jerk_x,jerk_y,jerk_z,axis_vx,axis_vy,axis_vz,axis_ax,axis_ay,axis_az");
    for what in ["angle", "rate", "acc"] {
        for joint in ["shoulder", "elbow", "wrist"] {
            for ch in EULER_CHANNELS {
                let _ = write!(h, ",{joint}_{}_{what}", ch[..1].to_ascii_lowercase());
            }
        }
    }
    h
}

fn kinematics_csv(out: &mut String, k: &Kinematics) {
    let _ = write!(out, ",{},{}", k.a_t, k.a_n);
    for v in [k.jerk, k.velocity, k.acceleration] {
        let _ = write!(out, ",{},{},{}", v.x, v.y, v.z);
    }
    for a in [&k.joint_angle, &k.joint_rate, &k.joint_acc] {
        for x in a {
            let _ = write!(out, ",{x}");
        }
    }
}

fn pose_json(p: &ArmPose) -> Value {
    json!({
        "shoulder": p.euler_deg[0],
        "elbow": p.euler_deg[1],
        "wrist": p.euler_deg[2],
        "reached": p.reached,
        "distance": p.distance,
    })
}

impl Solution {
    /// The samples, singular points and arm angles as JSON (`velocurve sample`'s output):
    /// `{"version", "method", "length", "velocity": [{"t", "s", "p", "v", "residual"}…],
    /// "linear": [{"t", "s", "p"}…], "singular_points": [{"p", "s", "sigma", "crossing", "crossings"}…],
    /// "arm": {"config", "channels", "velocity": [pose…], "linear": [pose…]}}`, a pose being
    /// `{"shoulder", "elbow", "wrist"}` (degrees, in `channels` order), `"reached"`, `"distance"`.
    ///
    /// Every sample also has its kinematics ([`Solution::kinematics`]): `"a_t"`, `"a_n"`,
    /// `"jerk"` (the vector d³p/dt³), `"axis_v"` (ṗ), `"axis_a"` (p̈), `"joint_rate"` and
    /// `"joint_acc"` (deg/s, deg/s²: per joint, its channels in `channels` order); and the
    /// output ends with `"violations": [{"sequence", "limit", "first_frame", "last_frame",
    /// "max"}…]` (empty without `limits`).
    pub fn to_json(&self) -> Value {
        let seq = |q: Sequence, with_v: bool| -> Vec<Value> {
            self.samples(q).iter().zip(self.kinematics(q)).map(|(s, k)| sample_json(s, k, with_v)).collect()
        };
        let violations: Vec<Value> = self
            .violations()
            .iter()
            .map(|v| {
                json!({
                    "sequence": v.sequence.name(),
                    "limit": v.violation.limit.name(),
                    "first_frame": v.violation.first_frame,
                    "last_frame": v.violation.last_frame,
                    "max": v.violation.max,
                })
            })
            .collect();
        json!({
            "version": 1,
            "method": self.sampling.method.name(),
            "length": self.sampling.length,
            "velocity": seq(Sequence::Velocity, true),
            "linear": seq(Sequence::Linear, false),
            "singular_points": self
                .sampling
                .singular_points
                .iter()
                .map(|p| {
                    json!({"p": p.p.to_array(), "s": p.s, "sigma": p.sigma, "crossing": p.crossing, "crossings": p.crossings})
                })
                .collect::<Vec<_>>(),
            "arm": {
                "config": self.arm.config.to_json(),
                "channels": EULER_CHANNELS,
                "velocity": self.arm.velocity.iter().map(pose_json).collect::<Vec<_>>(),
                "linear": self.arm.linear.iter().map(pose_json).collect::<Vec<_>>(),
            },
            "violations": violations,
        })
    }

    /// Both sequences as CSV, the velocity rows first: `sequence,n,t,s,v,x,y,z,residual`
    /// (full f64 precision, shortest round-trip form). When the scene has `limits`, the
    /// kinematics follow: `a_t,a_n,jerk_x…z,axis_vx…z,axis_ax…z`, then the joint angles,
    /// rates and accelerations, 9 columns each (`shoulder_z_angle`, … `wrist_y_acc`: joint,
    /// BVH channel, quantity). Without `limits` the CSV is the plain one of earlier versions.
    pub fn to_csv(&self) -> String {
        let with_kin = self.scene.limits.is_some();
        let mut s = String::from("sequence,n,t,s,v,x,y,z,residual");
        if with_kin {
            s += &kinematics_header();
        }
        s.push('\n');
        for q in [Sequence::Velocity, Sequence::Linear] {
            let name = q.name();
            let kin = if with_kin { self.kinematics(q) } else { &[] };
            for (n, smp) in self.samples(q).iter().enumerate() {
                let _ = write!(
                    s,
                    "{name},{n},{},{},{},{},{},{},{}",
                    smp.t, smp.s, smp.v, smp.p.x, smp.p.y, smp.p.z, smp.residual
                );
                if let Some(k) = kin.get(n) {
                    kinematics_csv(&mut s, k);
                }
                s.push('\n');
            }
        }
        s
    }
}
