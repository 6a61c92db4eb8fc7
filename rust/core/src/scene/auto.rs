//! `"bounds": "auto"`: a box fitted to the curve the motion runs on.
//!
//! The box must hold the part of the curve the scene is about — the start's component, or, when
//! that component is open and unbounded (a helix), the stretch the motion covers — with both
//! surfaces drawn around it. [`auto_bounds`]:
//! 1. traces the start's component ([`trace_component`]) in a trial box, a cube around the
//!    projected start with half-size max(the motion's reach, 0.5), where the reach is the
//!    largest |s(tₙ) − s(0)| of the velocity sequence (the linear sequence stays within it);
//! 2. accepts the trace when it closed (the box is then the whole component's), or when it
//!    covers the horizon H = max(reach, [`AUTO_HORIZON`]·max(0.5, |p₀|∞)) in both directions
//!    from the start without closing, or when it ends inside the box (the curve itself ends,
//!    e.g. at the edge of a square root's domain) — then the component is taken as open and the
//!    box is that of the stretch within the reach of the start; otherwise the trial box is
//!    doubled about the trace and step 1 is repeated, at most [`AUTO_GROWTHS`] times and never
//!    beyond [`AUTO_MAX_HALF`]. (So a closed component longer than 2H shows only the motion's
//!    stretch; every closed preset and the issue's typed scenes are far shorter.)
//! 3. adds the other closed components of the curve that lie within [`AUTO_NEIGHBOURS`] times
//!    that box's largest half-extent of its centre ([`trace_all`]), so that the whole curve is in
//!    view when it is near (a torus cut by a plane: both circles, whichever the start is on);
//! 4. gives every axis of that bounding box at least half the largest half-extent (so that a
//!    plane curve still shows both surfaces) and adds a margin of [`AUTO_MARGIN`] of the
//!    half-extents.
//!
//! When the limit stops the growth, the box is the last trial box and [`AutoBox::clipped`] is
//! set: the curve (or the motion) leaves the box, which the page says.

use crate::curve::Curve;
use crate::sampler::{velocity_targets, Timing};
use crate::speed::SpeedProfile;
use crate::trace::{trace_all, trace_component, TRACE_GRID, TRACE_TOL};
use crate::Error;
use glam::DVec3;

/// Most doublings of the trial box.
pub const AUTO_GROWTHS: usize = 12;
/// Largest half-size of an automatic box, in scene units (the box limit is 1e6 across).
pub const AUTO_MAX_HALF: f64 = 1e5;
/// How far (in units of the start's scale max(0.5, |p₀|∞)) a component is followed to find
/// out whether it closes.
pub const AUTO_HORIZON: f64 = 10.0;
/// Other closed components are added when they lie within this many times the start
/// component's largest half-extent of its centre.
pub const AUTO_NEIGHBOURS: f64 = 3.0;
/// Margin added around the curve, as a fraction of each half-extent.
pub const AUTO_MARGIN: f64 = 0.15;

/// How an automatic box was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AutoBox {
    /// The start's component is closed and lies inside.
    pub closed: bool,
    /// The growth limit stopped the fit: the curve or the motion leaves the box.
    pub clipped: bool,
}

/// The largest |s(tₙ) − s(0)| of the velocity sequence.
pub fn reach(speed: &SpeedProfile, timing: Timing) -> f64 {
    velocity_targets(speed, timing).iter().map(|t| t.s.abs()).fold(0.0, f64::max)
}

fn bbox(points: &[DVec3]) -> [DVec3; 2] {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    [lo, hi]
}

fn inside(p: DVec3, b: &[DVec3; 2]) -> bool {
    p.cmpge(b[0]).all() && p.cmple(b[1]).all()
}

/// Points of an open trace (in order, `start_at` the index of the start) within arc length
/// `reach` of the start, and whether each direction covered it.
fn within_reach(points: &[DVec3], start_at: usize, reach: f64) -> (Vec<DVec3>, [bool; 2]) {
    let mut out = vec![points[start_at]];
    let mut covered = [false; 2];
    for (dir, cov) in covered.iter_mut().enumerate() {
        let mut len = 0.0;
        let mut i = start_at;
        loop {
            let next = if dir == 0 { i.checked_sub(1) } else { Some(i + 1).filter(|&j| j < points.len()) };
            let Some(j) = next else { break };
            len += (points[j] - points[i]).length();
            out.push(points[j]);
            i = j;
            if len >= reach {
                *cov = true;
                break;
            }
        }
    }
    (out, covered)
}

/// `b` grown to hold the closed components within [`AUTO_NEIGHBOURS`] half-extents (step 3).
fn with_neighbours(curve: &Curve, b: [DVec3; 2]) -> [DVec3; 2] {
    let c = 0.5 * (b[0] + b[1]);
    let r = (0.5 * (b[1] - b[0])).max_element().max(1e-3) * AUTO_NEIGHBOURS;
    let search = [c - DVec3::splat(r), c + DVec3::splat(r)];
    let tol = TRACE_TOL * (search[1] - search[0]).length();
    let mut out = b;
    for pl in trace_all(curve, &search, TRACE_GRID, tol, Vec::new()) {
        if pl.closed && pl.points.iter().all(|p| inside(*p, &search)) {
            let nb = bbox(&pl.points);
            out = [out[0].min(nb[0]), out[1].max(nb[1])];
        }
    }
    out
}

/// The automatic box of a scene (see the module docs): `start` near the curve, `reach` ≥ 0.
pub fn auto_bounds(curve: &Curve, start: DVec3, reach: f64) -> Result<([DVec3; 2], AutoBox), Error> {
    let p0 = curve.project(start).map_err(|e| Error::at("start", e))?.p;
    let reach = if reach.is_finite() { reach } else { 0.0 };
    let horizon = reach.max(AUTO_HORIZON * p0.abs().max_element().max(0.5));
    let mut half = DVec3::splat(reach.max(0.5 * p0.abs().max_element()).clamp(0.5, AUTO_MAX_HALF));
    let mut centre = p0;
    let mut result = None;
    for _ in 0..=AUTO_GROWTHS {
        let trial = [centre - half, centre + half];
        let tol = TRACE_TOL * (trial[1] - trial[0]).length();
        let pl = trace_component(curve, p0, &trial, tol).map_err(|e| Error::at("start", e))?;
        let pts = &pl.points;
        if pl.closed {
            result = Some((bbox(pts), AutoBox { closed: true, clipped: false }));
            break;
        }
        let start_at = pts.iter().position(|p| *p == p0).unwrap_or(0);
        let (_, covered) = within_reach(pts, start_at, horizon);
        let ends_inside = [pts.first(), pts.last()].iter().all(|p| p.is_some_and(|p| inside(*p, &trial)));
        if (covered[0] && covered[1]) || ends_inside {
            let (near, _) = within_reach(pts, start_at, reach);
            result = Some((bbox(&near), AutoBox { closed: false, clipped: false }));
            break;
        }
        let b = bbox(pts);
        let next_half = (0.5 * (b[1] - b[0])).max(half) * 2.0;
        if next_half.max_element() > AUTO_MAX_HALF {
            result = Some((trial, AutoBox { closed: false, clipped: true }));
            break;
        }
        centre = 0.5 * (b[0] + b[1]);
        half = next_half;
    }
    let (b, info) =
        result.unwrap_or(([centre - half, centre + half], AutoBox { closed: false, clipped: true }));
    if info.clipped {
        return Ok((b, info));
    }
    let b = with_neighbours(curve, b);
    let c = 0.5 * (b[0] + b[1]);
    let h = 0.5 * (b[1] - b[0]);
    let floor = 0.5 * h.max_element().max(1e-3);
    let h = h.max(DVec3::splat(floor)) * (1.0 + AUTO_MARGIN);
    Ok(([c - h, c + h], info))
}

#[cfg(test)]
mod tests {
    use crate::Scene;
    use glam::DVec3;

    fn scene(g: &str, q: &str, start: [f64; 3], speed: &str) -> Scene {
        let text = format!(
            r#"{{"surfaces": {{"g": "{g}", "q": "{q}"}}, "start": {start:?}, "speed": {speed},
                "bounds": "auto"}}"#
        );
        Scene::from_json_str(&text).unwrap()
    }

    fn contains(b: &[DVec3; 2], lo: [f64; 3], hi: [f64; 3]) -> bool {
        b[0].cmple(DVec3::from(lo)).all() && b[1].cmpge(DVec3::from(hi)).all()
    }

    /// Viviani's curve lies in [0, 2] × [−1, 1] × [−2, 2] (closed form: x = 1 + cos u,
    /// y = sin u, z = 2 sin(u/2)); the box holds it, snugly.
    #[test]
    fn viviani_box_holds_the_curve() {
        let s = scene(
            "x^2 + y^2 + z^2 - 4",
            "(x - 1)^2 + y^2 - 1",
            [1.0, 1.0, 2f64.sqrt()],
            r#"{"knots": [[0, 1], [2, 1]]}"#,
        );
        let info = s.auto_bounds.unwrap();
        assert!(info.closed && !info.clipped, "{info:?}");
        assert!(contains(&s.bounds, [0.0, -1.0, -2.0], [2.0, 1.0, 2.0]), "{:?}", s.bounds);
        let size = s.bounds[1] - s.bounds[0];
        assert!(size.cmple(DVec3::new(2.0, 2.0, 4.0) * 1.3).all(), "too loose: {size}");
        assert_eq!(s.to_json()["bounds"], "auto");
        assert_eq!(Scene::from_value(&s.to_json()).unwrap().bounds, s.bounds);
    }

    /// Torus (R = 1, r = 0.5) cut by z = 0.3: two circles of radii 1 ± 0.4. Whichever the
    /// start is on, the box holds both (the outer one, radius 1.4) and gives z room for both
    /// surfaces.
    #[test]
    fn torus_section_box_holds_both_circles() {
        for start in [[1.4, 0.0, 0.3], [0.6, 0.0, 0.3]] {
            let g = "(sqrt(x^2+y^2)-1)^2 + z^2 - 0.25";
            let s = scene(g, "z - 0.3", start, r#"{"knots": [[0, 1], [2, 1]]}"#);
            assert!(s.auto_bounds.unwrap().closed);
            let b = s.bounds;
            assert!(contains(&b, [-1.4, -1.4, 0.3], [1.4, 1.4, 0.3]), "start {start:?}: {b:?}");
            assert!(b[1].z - b[0].z >= 1.4, "z room for the surfaces: {b:?}");
        }
    }

    /// A helix is open and unbounded: the box holds the stretch the motion covers (every
    /// sample of both sequences), not more than a margin beyond it along the axis.
    #[test]
    fn helix_box_holds_the_motion() {
        let s =
            scene("x^2 + y^2 - 1", "x*sin(z) - y*cos(z)", [1.0, 0.0, 0.0], r#"{"knots": [[0, 1], [4, 2]]}"#);
        let info = s.auto_bounds.unwrap();
        assert!(!info.closed && !info.clipped, "{info:?}");
        let sol = s.solve().unwrap();
        let (mut zlo, mut zhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for smp in sol.sampling.velocity.iter().chain(&sol.sampling.linear) {
            assert!(
                contains(&s.bounds, smp.p.to_array(), smp.p.to_array()),
                "{} outside {:?}",
                smp.p,
                s.bounds
            );
            zlo = zlo.min(smp.p.z);
            zhi = zhi.max(smp.p.z);
        }
        // s(4) = 6 along a helix of pitch 1: Δz = 6/√2 ≈ 4.24; a trace covers it both ways.
        let dz = s.bounds[1].z - s.bounds[0].z;
        assert!(dz <= 2.0 * (zhi - zlo) * 1.3 + 0.5, "box z {dz} for samples spanning {}", zhi - zlo);
    }

    /// The ellipse x²/9 + y²/4 + z² = 1 ∩ x + y + z = 1: the traced component lies in the box.
    #[test]
    fn ellipse_box_holds_the_trace() {
        let s = scene(
            "x^2/9 + y^2/4 + z^2 - 1",
            "x + y + z - 1",
            [1.0, 0.0, 0.0],
            r#"{"knots": [[0, 1], [2, 1]]}"#,
        );
        assert!(s.auto_bounds.unwrap().closed);
        let sol = s.solve().unwrap();
        for p in &sol.components[0].points {
            assert!(contains(&s.bounds, p.to_array(), p.to_array()), "{p} outside {:?}", s.bounds);
        }
    }

    /// A straight line with a reach past the limit: the box stops growing and says so.
    #[test]
    fn unbounded_reach_is_clipped() {
        let s = scene("x", "y", [0.0, 0.0, 0.0], r#"{"knots": [[0, 1e6], [1, 1e6]]}"#);
        assert!(s.auto_bounds.unwrap().clipped);
        assert!((s.bounds[1] - s.bounds[0]).max_element() <= 2.0 * super::AUTO_MAX_HALF * 1.001);
    }
}
