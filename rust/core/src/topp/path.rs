//! The path as the fit sees it: the geometry at evenly spaced arc lengths from the start,
//! found by the exact march ([`Marcher`]), with the joint angles' derivatives along s when
//! joint limits are asked for.

use crate::curve::{fmt_num, fmt_point, Curve};
use crate::ik::{solve_sequence, ArmConfig, Target};
use crate::kinematics::{dc_ds, joint_rates};
use crate::sampler::Marcher;
use crate::scene::Scene;
use crate::trace::{trace_component, TRACE_TOL};
use crate::Error;
use glam::DVec3;

/// The geometry at one arc length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    pub s: f64,
    pub p: DVec3,
    /// Unit travel tangent k = dp/ds.
    pub k: DVec3,
    /// Curvature vector c = d²p/ds² (eq. 5).
    pub c: DVec3,
    /// dc/ds along travel (zero unless jerk is limited).
    pub dc: DVec3,
    /// dθ/ds and d²θ/ds² of the 9 joint channels, degrees per unit (zero without joint limits).
    pub dtheta: [f64; 9],
    pub ddtheta: [f64; 9],
}

/// The path from the scene's start over `length`, sampled at `count` + 1 evenly spaced arc
/// lengths, plus the arm used for the joint derivatives.
pub struct PathGrid {
    pub points: Vec<PathPoint>,
    pub length: f64,
    /// The arm the joint derivatives were computed with (`None` without joint limits).
    pub arm: Option<ArmConfig>,
}

/// The arc length of one full loop of the start's component, or an error asking for a length
/// when the component is open (it leaves the box).
pub fn loop_length(scene: &Scene) -> Result<f64, Error> {
    let curve = scene.curve();
    let diag = (scene.bounds[1] - scene.bounds[0]).length();
    let line = trace_component(curve, scene.start, &scene.bounds, TRACE_TOL * diag)?;
    if !line.closed {
        return Err(Error::at(
            "length",
            "the start's component of the curve is open (it leaves the box): give the arc length to travel (--length)",
        ));
    }
    let pts = &line.points;
    let mut approx: f64 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
    approx += (pts[0] - pts[pts.len() - 1]).length();
    // The polyline is shorter than the curve by its chord errors; march that far, then close the
    // remaining gap to the start with the plane-section arc length.
    let mut m = Marcher::new(curve, scene.max_step());
    let st0 = m.start(scene.start, scene.reverse)?;
    let mut st = st0;
    m.advance(&mut st, approx, 0.0)?;
    let gap = m.arc_between(st.p, st.t, st.frame.c, st0.p);
    Ok(approx + gap)
}

/// March `length` from the scene's start in `count` equal steps; `jerk` computes dc/ds,
/// `joints` the joint derivatives (with the scene's arm, or one placed automatically for the
/// points). Errors when the curve leaves the box before `length` (field `length`).
pub fn grid(scene: &Scene, length: f64, count: usize, jerk: bool, joints: bool) -> Result<PathGrid, Error> {
    let curve: &Curve = scene.curve();
    let mut m = Marcher::new(curve, scene.max_step());
    let mut st = m.start(scene.start, scene.reverse)?;
    let ds = length / count as f64;
    let b = scene.bounds;
    let margin = 1e-9 * (b[1] - b[0]).length();
    let mut points = Vec::with_capacity(count + 1);
    for i in 0..=count {
        let s = length * i as f64 / count as f64;
        if i > 0 {
            m.advance(&mut st, ds, s - ds).map_err(|e| e.context(format!("at arc length {}", fmt_num(s))))?;
        }
        if !(st.p.cmpge(b[0] - margin).all() && st.p.cmple(b[1] + margin).all()) {
            return Err(Error::at(
                "length",
                format!(
                    "the curve leaves the box at {} after arc length {} of the {} asked for; give a shorter length",
                    fmt_point(st.p),
                    fmt_num(s),
                    fmt_num(length)
                ),
            ));
        }
        let c = if st.frame.c.is_finite() { st.frame.c } else { DVec3::ZERO };
        let dc = if jerk { dc_ds(curve, st.p, st.t, c.length(), scene.max_step()) } else { DVec3::ZERO };
        points.push(PathPoint { s, p: st.p, k: st.t, c, dc, dtheta: [0.0; 9], ddtheta: [0.0; 9] });
    }
    let mut arm = None;
    if joints {
        let cfg = scene.arm.clone().unwrap_or_else(|| {
            let pts: Vec<DVec3> = points.iter().map(|p| p.p).collect();
            ArmConfig::auto(&pts)
        });
        let targets: Vec<Target> = points.iter().map(|p| Target { p: p.p, k: p.k, c: p.c }).collect();
        let poses = solve_sequence(&cfg, &targets);
        // Differences over s, exactly as the kinematics difference over frames (ds for dt).
        for (pt, (_, d1, d2)) in points.iter_mut().zip(joint_rates(&poses, ds)) {
            pt.dtheta = d1;
            pt.ddtheta = d2;
        }
        arm = Some(cfg);
    }
    Ok(PathGrid { points, length, arm })
}
