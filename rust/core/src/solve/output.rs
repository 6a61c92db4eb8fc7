//! The writers of a [`Solution`]: one JSON form and one CSV form, used by `velocurve sample`
//! and by the page's exports alike.

use super::Solution;
use crate::ik::{ArmPose, EULER_CHANNELS};
use crate::sampler::Sample;
use serde_json::{json, Value};
use std::fmt::Write;

fn sample_json(s: &Sample, with_v: bool) -> Value {
    let mut o = json!({"t": s.t, "s": s.s, "p": s.p.to_array()});
    if with_v {
        o["v"] = json!(s.v);
        o["residual"] = json!(s.residual);
    }
    o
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
    pub fn to_json(&self) -> Value {
        json!({
            "version": 1,
            "method": self.sampling.method.name(),
            "length": self.sampling.length,
            "velocity": self.sampling.velocity.iter().map(|s| sample_json(s, true)).collect::<Vec<_>>(),
            "linear": self.sampling.linear.iter().map(|s| sample_json(s, false)).collect::<Vec<_>>(),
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
        })
    }

    /// Both sequences as CSV, the velocity rows first: `sequence,n,t,s,v,x,y,z,residual`
    /// (full f64 precision, shortest round-trip form).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("sequence,n,t,s,v,x,y,z,residual\n");
        for (name, seq) in [("velocity", &self.sampling.velocity), ("linear", &self.sampling.linear)] {
            for (n, smp) in seq.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "{name},{n},{},{},{},{},{},{},{}",
                    smp.t, smp.s, smp.v, smp.p.x, smp.p.y, smp.p.z, smp.residual
                );
            }
        }
        s
    }
}
