//! The CSV export (`velocurve sample --format csv`, the page's "Export samples (CSV)"): one
//! header line, `sequence,n,t,s,v,x,y,z,residual`, then the velocity rows and the linear rows.
//! `sequence` is `velocity` or `linear`, `n` the frame (0…N), `t` = n/fps, `s` the target arc
//! length, `v` the speed (v(tₙ), eq. 6, for velocity; L/duration for linear), `x y z` the sample
//! and `residual` max(|g|/|∇g|, |q|/|∇q|) there (its distance off the curve, to first order).
//!
//! When the scene has `limits`, the kinematics follow on every row ([`Solution::kinematics`],
//! eqs. 7–8 and the jerk): `a_t,a_n,jerk_x…z,axis_vx…z,axis_ax…z`, then the joint angles, rates
//! and accelerations, 9 columns each (`shoulder_z_angle`, … `wrist_y_acc`: joint, BVH channel,
//! quantity). Without `limits` the CSV is the plain one of earlier versions.
//!
//! Numbers are Rust's `Display` of f64: the shortest form that reads back to the same f64. Rows
//! are written as they are read (streamed).

use crate::ik::EULER_CHANNELS;
use crate::kinematics::Kinematics;
use crate::solve::{Sequence, Solution};
use std::io::{self, Write};

/// Write `sol`'s samples as CSV (see the module docs) to `out`. Fails only when `out` does.
pub fn write(sol: &Solution, out: &mut impl Write) -> io::Result<()> {
    let with_kin = sol.scene.limits.is_some();
    out.write_all(b"sequence,n,t,s,v,x,y,z,residual")?;
    if with_kin {
        kinematics_header(out)?;
    }
    out.write_all(b"\n")?;
    for q in [Sequence::Velocity, Sequence::Linear] {
        let name = q.name();
        let kin = if with_kin { sol.kinematics(q) } else { &[] };
        for (n, smp) in sol.samples(q).iter().enumerate() {
            write!(
                out,
                "{name},{n},{},{},{},{},{},{},{}",
                smp.t, smp.s, smp.v, smp.p.x, smp.p.y, smp.p.z, smp.residual
            )?;
            if let Some(k) = kin.get(n) {
                kinematics_row(out, k)?;
            }
            out.write_all(b"\n")?;
        }
    }
    Ok(())
}

/// [`write()`] into a string (`Bundle.csv()` in the wasm layer).
pub fn to_string(sol: &Solution) -> String {
    let mut out = Vec::new();
    // Writing into a Vec cannot fail, and the text is ASCII.
    let _ = write(sol, &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// The columns added when the scene has `limits`.
fn kinematics_header(out: &mut impl Write) -> io::Result<()> {
    out.write_all(b",a_t,a_n,jerk_x,jerk_y,jerk_z,axis_vx,axis_vy,axis_vz,axis_ax,axis_ay,axis_az")?;
    for what in ["angle", "rate", "acc"] {
        for joint in ["shoulder", "elbow", "wrist"] {
            for ch in EULER_CHANNELS {
                write!(out, ",{joint}_{}_{what}", ch[..1].to_ascii_lowercase())?;
            }
        }
    }
    Ok(())
}

fn kinematics_row(out: &mut impl Write, k: &Kinematics) -> io::Result<()> {
    write!(out, ",{},{}", k.a_t, k.a_n)?;
    for v in [k.jerk, k.velocity, k.acceleration] {
        write!(out, ",{},{},{}", v.x, v.y, v.z)?;
    }
    for a in [&k.joint_angle, &k.joint_rate, &k.joint_acc] {
        for x in a {
            write!(out, ",{x}")?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Timing;
    use crate::scene::Scene;

    fn preset(name: &str) -> String {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/presets/");
        std::fs::read_to_string(format!("{dir}{name}.json")).unwrap()
    }

    /// The CSV writer: a header, then N + 1 velocity rows and N + 1 linear rows whose numbers are
    /// the samples' (parsed back).
    #[test]
    fn csv_rows_are_the_samples() {
        let sol = Scene::from_json_str(&preset("sphere-plane")).unwrap().solve().unwrap();
        let csv = to_string(&sol);
        let lines: Vec<&str> = csv.lines().collect();
        let n = sol.scene.timing().frames() + 1;
        assert_eq!(lines.len(), 1 + 2 * n);
        for (i, line) in lines[1..].iter().enumerate() {
            let (name, smp) = if i < n {
                ("velocity", &sol.sampling.velocity[i])
            } else {
                ("linear", &sol.sampling.linear[i - n])
            };
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!((f[0], f[1].parse::<usize>().unwrap()), (name, i % n));
            let x: Vec<f64> = f[2..].iter().map(|x| x.parse().unwrap()).collect();
            assert_eq!(x, vec![smp.t, smp.s, smp.v, smp.p.x, smp.p.y, smp.p.z, smp.residual]);
        }
        assert_eq!(Timing { fps: sol.scene.fps, duration: sol.scene.duration }, sol.scene.timing());
    }
}
