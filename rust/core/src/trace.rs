//! Whole-curve tracing for display: polylines with bounded chord error.
//!
//! From a point on the curve, step along the tangent (eq. 3) with a second-order predictor
//! p + h k + ½h² c (eq. 5) and project back with Gauss–Newton, choosing the step so that the
//! chord error of a circle of the local curvature, κh²/8, stays under the tolerance. The trace
//! stops when it comes back to its start (a closed component), leaves the scene bounds, or
//! reaches [`MAX_POINTS`]. For an open component it then traces the other way from the start.
//!
//! Near-singular passages (where the surfaces are nearly tangent and the curve turns tightly
//! beside a narrow gap) get the exact march's treatment (`sampler/march.rs`): the step is also
//! limited to ½ σ/|σ'| (σ = |∇g×∇q|/(|∇g||∇q|), σ' = dσ/ds from the frame) while
//! σ > [`SIGMA_CROSSING`]; a step is retried shorter when its tangent turned faster than the
//! start's curvature allows (κ·h²/8 > 4 tol for κ from the turn), when the projection moved the
//! predictor by more than a quarter of the step (another branch), or when eq. (3)'s k flipped
//! against the travel (the branch was left) although σ stayed above [`SIGMA_CROSSING`] at both
//! ends. So the trace follows the turn and only continues straight across a true crossing.
//!
//! [`trace_all`] finds every component inside the bounds: it seeds from grid cells where both
//! g and q change sign, projects each seed onto the curve, traces it unless it lies on a
//! component already found, and returns the polylines.

use crate::curve::Curve;
use crate::sampler::SIGMA_CROSSING;
use crate::surface::EvalCounts;
use crate::Error;
use glam::DVec3;

/// Most points of one traced component.
pub const MAX_POINTS: usize = 20_000;
/// Most components returned by [`trace_all`].
pub const MAX_COMPONENTS: usize = 64;

/// One traced component.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    pub points: Vec<DVec3>,
    /// True when the trace came back to its start.
    pub closed: bool,
}

fn inside(p: DVec3, b: &[DVec3; 2], margin: f64) -> bool {
    p.cmpge(b[0] - margin).all() && p.cmple(b[1] + margin).all()
}

/// Trace one direction from `p0` along `t0`. Returns the points (without `p0`) and whether
/// the trace closed; one frame (two Hessians, counted in `counts`) per point.
fn trace_dir(
    curve: &Curve,
    p0: DVec3,
    t0: DVec3,
    bounds: &[DVec3; 2],
    tol: f64,
    counts: &mut EvalCounts,
) -> (Vec<DVec3>, bool) {
    let diag = (bounds[1] - bounds[0]).length();
    let h_max = diag / 60.0;
    let mut pts = Vec::new();
    let mut p = p0;
    let mut t = t0;
    let mut travelled = 0.0;
    while pts.len() < MAX_POINTS {
        let f = curve.frame_counted(p, counts);
        let kappa = f.c.length();
        let mut h = if kappa > 0.0 { (8.0 * tol / kappa).sqrt().min(h_max) } else { h_max };
        // eq. (3)'s k at p is raw·t.
        let raw = if f.k.dot(t) >= 0.0 { 1.0 } else { -1.0 };
        if f.sigma > SIGMA_CROSSING && f.dsigma != 0.0 {
            h = h.min(0.5 * f.sigma / f.dsigma.abs());
        }
        h = h.max(diag * 1e-6);
        let c = if f.c.is_finite() { f.c } else { DVec3::ZERO };
        let mut next = None;
        for _ in 0..20 {
            let guess = p + h * t + 0.5 * h * h * c;
            if let Ok(pr) = curve.project(guess) {
                let (kr, sig_b) = curve.tangent(pr.p);
                let k = kr.normalize_or_zero();
                let d = pr.p - p;
                let dl = d.length();
                // The turn seen by the step, as a curvature: faster than the start's means the
                // step entered a tight turn.
                let turn = (k.dot(t).abs().min(1.0)).acos() / dl.max(1e-300);
                let flipped = k.dot(t) < 0.0 && raw > 0.0 || k.dot(t) > 0.0 && raw < 0.0;
                let jumped = flipped && f.sigma.min(sig_b) > SIGMA_CROSSING;
                let too_tight = turn * h * h / 8.0 > 4.0 * tol && h > diag * 1e-6;
                let off_seed = (pr.p - guess).length() > 0.25 * h;
                // Accept when the step went forward and the tangent turned < 45°.
                if dl > 0.0
                    && d.dot(t) > 0.5 * dl
                    && (k.dot(t).abs() > 0.7 || k == DVec3::ZERO)
                    && !jumped
                    && !too_tight
                    && !off_seed
                {
                    let kn = if k == DVec3::ZERO {
                        d / dl
                    } else if k.dot(t) >= 0.0 {
                        k
                    } else {
                        -k
                    };
                    next = Some((pr.p, kn, dl));
                    break;
                }
            }
            h *= 0.5;
        }
        let Some((pn, tn, dl)) = next else { return (pts, false) };
        travelled += dl;
        // Closed: back within one step of the start, heading the same way, after going away.
        if travelled > 3.0 * h && (pn - p0).length() < 1.5 * h.max(dl) && tn.dot(t0) > 0.5 {
            return (pts, true);
        }
        pts.push(pn);
        if !inside(pn, bounds, 0.0) {
            return (pts, false);
        }
        p = pn;
        t = tn;
    }
    (pts, false)
}

/// Trace the component through `start` (projected onto the curve first).
pub fn trace_component(
    curve: &Curve,
    start: DVec3,
    bounds: &[DVec3; 2],
    tol: f64,
) -> Result<Polyline, Error> {
    component(curve, start, bounds, tol, &mut EvalCounts::default())
}

/// [`trace_component`], counting its frames' Hessian evaluations in `counts`.
fn component(
    curve: &Curve,
    start: DVec3,
    bounds: &[DVec3; 2],
    tol: f64,
    counts: &mut EvalCounts,
) -> Result<Polyline, Error> {
    let p0 = curve.project(start)?.p;
    let (k, sigma) = curve.tangent(p0);
    if !(sigma > 1e-9) {
        return Err(Error::new("cannot trace from a singular point"));
    }
    let t0 = k.normalize();
    let (fwd, closed) = trace_dir(curve, p0, t0, bounds, tol, counts);
    if closed {
        let mut points = vec![p0];
        points.extend(fwd);
        return Ok(Polyline { points, closed: true });
    }
    let (back, _) = trace_dir(curve, p0, -t0, bounds, tol, counts);
    let mut points: Vec<DVec3> = back.into_iter().rev().collect();
    points.push(p0);
    points.extend(fwd);
    Ok(Polyline { points, closed: false })
}

/// Chord tolerance of the display trace, relative to the box diagonal ([`trace_scene`]).
pub const TRACE_TOL: f64 = 2e-5;
/// Seed lattice of the display trace ([`trace_scene`]).
pub const TRACE_GRID: u32 = 20;

/// The display trace of a scene's curve: the component through `start` first (index 0, the
/// active one), then every other component inside `bounds`, with chord tolerance
/// [`TRACE_TOL`] × the box diagonal.
pub fn trace_scene(curve: &Curve, bounds: &[DVec3; 2], start: DVec3) -> Result<Vec<Polyline>, Error> {
    trace_scene_counted(curve, bounds, start, &mut EvalCounts::default())
}

/// [`trace_scene`], adding the Hessian evaluations of its frames (two per traced point) to
/// `counts`.
pub fn trace_scene_counted(
    curve: &Curve,
    bounds: &[DVec3; 2],
    start: DVec3,
    counts: &mut EvalCounts,
) -> Result<Vec<Polyline>, Error> {
    let tol = TRACE_TOL * (bounds[1] - bounds[0]).length();
    let active = component(curve, start, bounds, tol, counts)?;
    Ok(all(curve, bounds, TRACE_GRID, tol, vec![active], counts))
}

/// Every component of the curve inside `bounds`, seeded from a `grid`³ lattice of cells, after
/// the components already `known` (returned first, unchanged): a seed within a cell of a
/// component found so far is not traced again, so each component is traced once. Components
/// that only touch one another, as at a crossing, are still found from their other cells.
pub fn trace_all(
    curve: &Curve,
    bounds: &[DVec3; 2],
    grid: u32,
    tol: f64,
    known: Vec<Polyline>,
) -> Vec<Polyline> {
    all(curve, bounds, grid, tol, known, &mut EvalCounts::default())
}

/// [`trace_all`], counting its frames' Hessian evaluations in `counts`.
fn all(
    curve: &Curve,
    bounds: &[DVec3; 2],
    grid: u32,
    tol: f64,
    known: Vec<Polyline>,
    counts: &mut EvalCounts,
) -> Vec<Polyline> {
    let n = grid.clamp(2, 64) as usize;
    let step = (bounds[1] - bounds[0]) / n as f64;
    let m = n + 1;
    let mut gv = vec![0.0; m * m * m];
    let mut qv = vec![0.0; m * m * m];
    for z in 0..m {
        for y in 0..m {
            for x in 0..m {
                let p = bounds[0] + step * DVec3::new(x as f64, y as f64, z as f64);
                let i = (z * m + y) * m + x;
                gv[i] = curve.g.value(p);
                qv[i] = curve.q.value(p);
            }
        }
    }
    let cell = step.length();
    let mut out = known;
    let changes = |v: &[f64], x: usize, y: usize, z: usize| {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for dz in 0..2 {
            for dy in 0..2 {
                for dx in 0..2 {
                    let a = v[((z + dz) * m + y + dy) * m + x + dx];
                    lo = lo.min(a);
                    hi = hi.max(a);
                }
            }
        }
        lo <= 0.0 && hi >= 0.0
    };
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                if out.len() >= MAX_COMPONENTS {
                    return out;
                }
                if !changes(&gv, x, y, z) || !changes(&qv, x, y, z) {
                    continue;
                }
                let centre = bounds[0] + step * DVec3::new(x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5);
                let Ok(pr) = curve.project(centre) else { continue };
                if !inside(pr.p, bounds, 0.0) || (pr.p - centre).length() > cell {
                    continue;
                }
                let near = out.iter().any(|pl| pl.points.iter().any(|q| (*q - pr.p).length() < cell));
                if near {
                    continue;
                }
                if let Ok(pl) = component(curve, pr.p, bounds, tol, counts) {
                    if pl.points.len() >= 2 {
                        out.push(pl);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::Surface;

    fn curve(g: &str, q: &str) -> Curve {
        Curve::new(Surface::parse(g, &[]).unwrap(), Surface::parse(q, &[]).unwrap())
    }

    #[test]
    fn circle_closes_with_bounded_chord_error() {
        let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
        let b = [DVec3::splat(-1.5), DVec3::splat(1.5)];
        let pl = trace_component(&c, DVec3::new(0.8, 0.0, 0.6), &b, 1e-4).unwrap();
        assert!(pl.closed);
        for w in pl.points.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            let err = 0.8 - (mid - DVec3::new(0.0, 0.0, 0.6)).length();
            assert!(err < 1.5e-4, "chord error {err}");
        }
        let len: f64 = pl.points.windows(2).map(|w| (w[1] - w[0]).length()).sum::<f64>()
            + (pl.points[0] - *pl.points.last().unwrap()).length();
        assert!((len - 2.0 * std::f64::consts::PI * 0.8).abs() < 1e-3, "length {len}");
    }

    #[test]
    fn finds_both_components_and_open_curves() {
        // Sphere ∩ (z² = 0.25): two circles z = ±0.5.
        let c = curve("x^2 + y^2 + z^2 - 1", "z^2 - 0.25");
        let b = [DVec3::splat(-1.5), DVec3::splat(1.5)];
        let all = trace_all(&c, &b, 16, 1e-4, Vec::new());
        assert_eq!(all.len(), 2, "{} components", all.len());
        assert!(all.iter().all(|p| p.closed));
        // A line (two planes) is open and leaves the box at both ends.
        let c = curve("x - 0.2", "y + 0.1");
        let pl = trace_component(&c, DVec3::new(0.2, -0.1, 0.0), &b, 1e-4).unwrap();
        assert!(!pl.closed);
        assert!(pl.points.first().unwrap().z <= -1.5 && pl.points.last().unwrap().z >= 1.5);
    }
}
