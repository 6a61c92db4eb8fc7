//! Third-order (jerk-limited) timing: a greedy over constant-jerk time steps with a braking
//! check.
//!
//! The state is (s, v = ṡ, a = s̈) and the control s⃛, constant over each step of length dt
//! (≈ the second-order fit's duration / [`STEPS`], so the result fits in 1000 knots). At a
//! state, the limits give (`Bounds`): a cap on v (speed, normal, axis and joint speeds), an
//! interval of a (tangential, |p̈| = √(a² + v⁴κ²), axis and joint accelerations) and an interval
//! of s⃛ (|jerk| with jerk = s⃛k + w, w = 3vac + v³dc/ds: s⃛ ∈ −w·k ± √(J² − |w|² + (w·k)²)).
//!
//! A state is *safe* when the braking manoeuvre from it stays within every limit and comes to
//! rest (v = a = 0) by the end of the path: s⃛ as low as allowed until a reaches its lowest
//! bound, a held there, then — from the moment a²/(2v) reaches the jerk bound — the release
//! s⃛ = a²/(2v), which brings v and a to zero together. Each step takes the largest s⃛ whose
//! next state is safe: the upper bound if that is safe, else a bisection between the braking
//! s⃛ (safe by construction) and it. The braking manoeuvre aims a hair inside the acceleration
//! bounds of both ends of its step, and every step is checked inside too (at grid spacing in s,
//! at the peak of v, s⃛ against its bounds there). When the braking manoeuvre itself releases,
//! the motion stops: at the end of the path that is the last step; before it (rare: where a
//! limit forces rest) the motion moves off again from rest. On a straight line this is the
//! 7-segment S-curve, up to the steps' quantisation of the switching times and the margin
//! below (tests: ≤ 1.2e-4 relative on the closed form).
//!
//! Geometry between grid points is interpolated: k and c by cubic Hermite (with c and dc/ds as
//! their derivatives), the rest linearly. The motion is then checked with the stored profile
//! itself (the `kochanek-bartels` knots) at every step's midpoint and end.

use super::path::{PathGrid, PathPoint};
use super::{knots::kb_knots, second, state, worst_ratios, Motion, PhasePlane};
use crate::curve::fmt_num;
use crate::kinematics::vddot;
use crate::motion_limits::Limits;
use crate::speed::{Interp, SpeedProfile, MAX_KNOTS};
use crate::Error;
use glam::DVec3;

/// Target number of time steps (knots − 1 ≤ 999 with room for the partial steps).
pub const STEPS: usize = 900;
/// A stop this close to the end (relative) ends the motion; the speeds are then scaled by
/// L/s_end to land exactly (and checked like the rest).
const END_GAP: f64 = 1e-6;
/// The relative margin inside every limit the greedy keeps (1e-4 for speed, tangential and
/// jerk limits, ten times that for the geometry-dependent ones; see the comment in `fit`).
pub const JERK_MARGIN: f64 = 1e-4;
/// Bisection iterations on s⃛ per step.
const BISECTIONS: usize = 28;

/// Motion state along the path.
#[derive(Clone, Copy, Debug)]
struct St {
    s: f64,
    v: f64,
    a: f64,
}

fn advance(st: St, j: f64, dt: f64) -> St {
    St {
        s: st.s + dt * (st.v + dt * (st.a / 2.0 + dt * j / 6.0)),
        v: st.v + dt * (st.a + dt * j / 2.0),
        a: st.a + j * dt,
    }
}

/// The limits evaluated at states, on the interpolated geometry.
struct Bounds<'a> {
    pts: &'a [PathPoint],
    ds: f64,
    lim: Limits,
    /// Whether joint limits are set (else the joint derivatives are not interpolated).
    joints: bool,
}

enum Brake {
    Step(f64),
    Release { j: f64, tau: f64 },
    Fail,
}

impl<'a> Bounds<'a> {
    fn geo(&self, s: f64) -> PathPoint {
        let n = self.pts.len() - 1;
        let x = (s / self.ds).clamp(0.0, n as f64);
        let i = (x.floor() as usize).min(n - 1);
        let f = x - i as f64;
        let (a, b) = (&self.pts[i], &self.pts[i + 1]);
        // Cubic Hermite on [0, 1] with derivatives scaled by ds.
        let herm = |p0: DVec3, m0: DVec3, p1: DVec3, m1: DVec3| {
            let (f2, f3) = (f * f, f * f * f);
            p0 * (2.0 * f3 - 3.0 * f2 + 1.0)
                + m0 * (self.ds * (f3 - 2.0 * f2 + f))
                + p1 * (-2.0 * f3 + 3.0 * f2)
                + m1 * (self.ds * (f3 - f2))
        };
        let lerp = |x: f64, y: f64| x + f * (y - x);
        let mut g = *a;
        g.s = s;
        g.k = herm(a.k, a.c, b.k, b.c);
        g.c = herm(a.c, a.dc, b.c, b.dc);
        g.dc = a.dc.lerp(b.dc, f);
        if self.joints {
            for j in 0..9 {
                g.dtheta[j] = lerp(a.dtheta[j], b.dtheta[j]);
                g.ddtheta[j] = lerp(a.ddtheta[j], b.ddtheta[j]);
            }
        }
        g
    }

    /// (cap on v, [a_lo, a_hi]) at (s, v); the interval is empty when v is too fast there.
    fn accel(&self, g: &PathPoint, v: f64) -> (f64, f64, f64) {
        let l = &self.lim;
        let kappa = g.c.length();
        let mut cap = f64::INFINITY;
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let v2 = v * v;
        let mut bound = |k: f64, c: f64, a: f64| {
            // |x k + v² c| ≤ a.
            if k.abs() > 1e-14 {
                let (p, q) = ((-a - v2 * c) / k, (a - v2 * c) / k);
                lo = lo.max(p.min(q));
                hi = hi.min(p.max(q));
            } else if (v2 * c).abs() > a {
                lo = f64::INFINITY;
            }
        };
        if let Some(a) = l.tangential_acceleration {
            bound(1.0, 0.0, a);
        }
        if let Some(a) = l.axis_acceleration {
            for j in 0..3 {
                bound(g.k[j], g.c[j], a[j]);
            }
        }
        if let Some(a) = l.joint_acceleration {
            for j in 0..9 {
                bound(g.dtheta[j], g.ddtheta[j], a);
            }
        }
        if let Some(a) = l.acceleration {
            let r = a * a - v2 * v2 * kappa * kappa;
            let m = if r >= 0.0 { r.sqrt() } else { f64::NEG_INFINITY };
            lo = lo.max(-m);
            hi = hi.min(m);
        }
        if let Some(jm) = l.jerk {
            // The jerk's part across k, |3va c + v³ dc⊥| ≤ J, is a quadratic condition on a.
            let d = g.dc - g.dc.dot(g.k) * g.k;
            let (qa, qb, qc) = (
                9.0 * v2 * g.c.length_squared(),
                6.0 * v2 * v2 * g.c.dot(d),
                v2 * v2 * v2 * d.length_squared() - jm * jm,
            );
            if qa > 1e-300 {
                let disc = qb * qb - 4.0 * qa * qc;
                if disc >= 0.0 {
                    let r = disc.sqrt();
                    lo = lo.max((-qb - r) / (2.0 * qa));
                    hi = hi.min((-qb + r) / (2.0 * qa));
                } else {
                    lo = f64::INFINITY;
                }
            } else if qc > 0.0 {
                lo = f64::INFINITY;
            }
        }
        if let Some(v) = l.speed {
            cap = cap.min(v);
        }
        if let Some(a) = l.normal_acceleration {
            cap = cap.min((a / kappa).sqrt());
        }
        if let Some(vs) = l.axis_speed {
            for j in 0..3 {
                cap = cap.min(vs[j] / g.k[j].abs());
            }
        }
        if let Some(w) = l.joint_speed {
            for d in g.dtheta {
                cap = cap.min(w / d.abs());
            }
        }
        (cap, lo, hi)
    }

    /// [s⃛_lo, s⃛_hi] at the state, empty when the jerk's part across k alone is over the limit.
    fn jerk(&self, g: &PathPoint, st: St) -> (f64, f64) {
        let j = self.lim.jerk.unwrap_or(f64::INFINITY);
        let w = 3.0 * st.v * st.a * g.c + st.v * st.v * st.v * g.dc;
        let wk = w.dot(g.k);
        let r = j * j - w.length_squared() + wk * wk;
        if !(r >= 0.0) {
            return (f64::INFINITY, f64::NEG_INFINITY);
        }
        let m = r.sqrt();
        (-wk - m, -wk + m)
    }

    /// The s⃛ admissible over a whole step of `dt` from `st`: the bounds at the start intersected
    /// with those at the end each bound leads to, a hair inside.
    fn jerk_range(&self, st: St, dt: f64) -> (f64, f64) {
        let (jl, jh) = self.jerk(&self.geo(st.s), st);
        if !(jl <= jh) || !jh.is_finite() {
            return (jl, jh);
        }
        let at = |j: f64| {
            let e = advance(st, j, dt);
            self.jerk(&self.geo(e.s), St { v: e.v.max(0.0), ..e })
        };
        let (lo, hi) = (jl.max(at(jl).0), jh.min(at(jh).1));
        let m = 1e-6 * (hi - lo).abs();
        (lo + m, hi - m)
    }

    /// Whether the state is within every limit (tolerances: 1e-12 relative on v, 1e-9 on a).
    fn feasible(&self, st: St) -> bool {
        let g = self.geo(st.s);
        let (cap, lo, hi) = self.accel(&g, st.v);
        let tol = 1e-9 * (1.0 + st.a.abs());
        let (jl, jh) = self.jerk(&g, st);
        st.v >= -1e-12 && st.v <= cap * (1.0 + 1e-12) && st.a >= lo - tol && st.a <= hi + tol && jl <= jh
    }

    /// The braking manoeuvre's control at `st` (see the module docs).
    fn brake(&self, st: St, dt: f64) -> Brake {
        let g = self.geo(st.s);
        let (_, lo, hi) = self.accel(&g, st.v);
        if st.v <= 0.0 {
            return Brake::Release { j: 0.0, tau: 0.0 };
        }
        let (jl0, jh0) = self.jerk(&g, st);
        if lo > hi || jl0 > jh0 {
            return Brake::Fail;
        }
        if st.a < 0.0 && st.a * st.a >= 2.0 * jh0 * st.v {
            let j = st.a * st.a / (2.0 * st.v);
            if j > jh0 * (1.0 + 1e-9) {
                return Brake::Fail;
            }
            return Brake::Release { j, tau: -st.a / j };
        }
        // Aim at the lowest a of the step's end as well as its start (a bound that rises along
        // the step must not be crossed), a hair inside the interval.
        let aim = |lo: f64, hi: f64| lo + 1e-4 * (hi - lo).min(1.0 + lo.abs());
        let (jl, jh) = self.jerk_range(st, dt);
        if jl > jh {
            return Brake::Fail;
        }
        let j0 = ((aim(lo, hi) - st.a) / dt).clamp(jl, jh);
        let end = advance(st, j0, dt);
        let (_, lo1, hi1) = self.accel(&self.geo(end.s), end.v.max(0.0));
        let target = if lo1 <= hi1 { aim(lo, hi).max(aim(lo1, hi1)) } else { aim(lo, hi) };
        Brake::Step(((target - st.a) / dt).clamp(jl, jh))
    }

    /// Whether braking from `st` keeps every limit and rests by `end`.
    fn safe(&self, st: St, dt: f64, end: f64) -> bool {
        let mut st = st;
        for _ in 0..100_000 {
            if !self.feasible(st) || st.s > end * (1.0 + 1e-12) {
                return false;
            }
            match self.brake(st, dt) {
                Brake::Fail => return false,
                Brake::Release { j, tau } => {
                    let fin = advance(st, j, tau);
                    return fin.s <= end * (1.0 + 1e-12) && self.segment(st, j, tau);
                }
                Brake::Step(j) => {
                    let nxt = advance(st, j, dt);
                    let d = if self.releases(nxt) { self.release_time(st, j, dt) } else { dt };
                    if !self.segment(st, j, d) {
                        return false;
                    }
                    st = advance(st, j, d);
                }
            }
        }
        false
    }

    /// Whether the states inside the step from `st` (s⃛ = j for `d`) are within the limits, s⃛
    /// included, at spacings of at most one grid interval in s and at the peak of v (the end
    /// state is checked by the caller).
    fn segment(&self, st: St, j: f64, d: f64) -> bool {
        let ds = (advance(st, j, d).s - st.s).abs();
        let m = ((ds / self.ds).ceil() as usize).clamp(1, 256);
        let jerk_ok = |x: St| {
            let (jl, jh) = self.jerk(&self.geo(x.s), x);
            let tol = 1e-6 * (1.0 + j.abs());
            j >= jl - tol && j <= jh + tol
        };
        let inside = |f: f64| {
            let x = advance(st, j, f);
            self.feasible(x) && jerk_ok(x)
        };
        let peak = if j != 0.0 { -st.a / j } else { -1.0 };
        jerk_ok(st)
            && (peak <= 0.0 || peak >= d || inside(peak))
            && (1..m).all(|k| inside(d * k as f64 / m as f64))
    }

    /// Whether the release condition a²/(2v) ≥ s⃛_hi (or v ≤ 0) holds at `st`.
    fn releases(&self, st: St) -> bool {
        if st.v <= 0.0 {
            return true;
        }
        let (_, jh) = self.jerk(&self.geo(st.s), st);
        st.a < 0.0 && st.a * st.a >= 2.0 * jh * st.v
    }

    /// The first time within (0, dt] at which the release condition holds under s⃛ = j.
    fn release_time(&self, st: St, j: f64, dt: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, dt);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if self.releases(advance(st, j, mid)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }
}

/// The greedy forward pass: steps (s⃛, duration).
fn greedy(b: &Bounds, dt: f64, end: f64) -> Result<Vec<(f64, f64)>, Error> {
    let mut st = St { s: 0.0, v: 0.0, a: 0.0 };
    let mut steps = Vec::new();
    let mut j_prev = 0.0;
    let ok = |st: St, j: f64| b.segment(st, j, dt) && b.safe(advance(st, j, dt), dt, end);
    for _ in 0..4 * MAX_KNOTS {
        let (jl, jh) = b.jerk_range(st, dt);
        if jh.is_finite() && jl <= jh && ok(st, jh) {
            steps.push((jh, dt));
            st = advance(st, jh, dt);
            j_prev = jh;
            continue;
        }
        let jb = match b.brake(st, dt) {
            // At rest: done at the end; at the start, or after a stop on the way, staying is
            // safe, so move off.
            Brake::Release { tau: 0.0, .. } => {
                if !steps.is_empty() && st.s >= end * (1.0 - END_GAP) {
                    return Ok(steps);
                }
                jl.max(0.0)
            }
            Brake::Release { j, tau } => {
                // Braking releases to rest: at the end of the path the motion is done; before
                // it, stop here and move off again.
                steps.push((j, tau));
                st = advance(st, j, tau);
                (st.v, st.a) = (0.0, 0.0);
                if st.s >= end * (1.0 - END_GAP) {
                    return Ok(steps);
                }
                continue;
            }
            Brake::Fail => {
                return Err(Error::at(
                    "limits",
                    format!("the jerk fit found no admissible motion at arc length {}", fmt_num(st.s)),
                ))
            }
            Brake::Step(j) => j,
        };
        let (mut lo, mut hi) = (jb, if jh.is_finite() { jh } else { jb.abs().max(1.0) * 1e6 });
        if !ok(st, lo) {
            // Braking must release within this step: end the step there.
            let tau = b.release_time(st, lo, dt);
            let tau = if tau > 1e-9 * dt { tau } else { dt };
            steps.push((lo, tau));
            st = advance(st, lo, tau);
            continue;
        }
        if j_prev > lo && j_prev < hi {
            if ok(st, j_prev) {
                lo = j_prev;
            } else {
                hi = j_prev;
            }
        }
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if ok(st, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        steps.push((lo, dt));
        st = advance(st, lo, dt);
        j_prev = lo;
    }
    Err(Error::at("limits", "the jerk fit did not come to rest within its step budget"))
}

/// The jerk-limited fit: time steps from the second-order duration, the greedy, the knots, and
/// the check at step midpoints and ends against `lim`.
pub(super) fn fit(
    grid: &PathGrid,
    eff: &Limits,
    lim: &Limits,
    target: usize,
) -> Result<(Motion, PhasePlane), Error> {
    let nodes: Vec<PathPoint> = grid.points.iter().step_by(2).copied().collect();
    let second_lim = Limits { jerk: None, ..*eff };
    let prof = second::solve(&nodes, &second_lim)?;
    let t2 = prof.t[prof.t.len() - 1];
    let joints = eff.joint_speed.is_some() || eff.joint_acceleration.is_some();
    // The greedy works inside every limit: its own checks (at step ends, at grid spacing inside
    // steps) and the final check differ by about δ²·(the limit's second derivative along s) —
    // 1e-5 relative, measured, where a curvature-dependent cap is tracked. JERK_MARGIN for the
    // limits that do not depend on the geometry's variation (speed, tangential, jerk), ten times
    // that for the others.
    let mut inner = *eff;
    for kind in crate::motion_limits::LimitKind::ALL {
        use crate::motion_limits::LimitKind::{Jerk, Speed, TangentialAcceleration};
        let m = if matches!(kind, Speed | TangentialAcceleration | Jerk) {
            JERK_MARGIN
        } else {
            10.0 * JERK_MARGIN
        };
        inner = inner.scaled(kind, 1.0 - m);
    }
    let b = Bounds { pts: &grid.points, ds: grid.points[1].s - grid.points[0].s, lim: inner, joints };
    let end = grid.length;
    let mut dt = 1.1 * t2 / target as f64;
    let mut steps = greedy(&b, dt, end)?;
    if steps.len() >= MAX_KNOTS {
        dt *= steps.len() as f64 / (target as f64 * 0.95);
        steps = greedy(&b, dt, end)?;
        if steps.len() >= MAX_KNOTS {
            return Err(Error::at("limits", "the jerk fit needs more than 1000 knots"));
        }
    }
    // Knots at the step boundaries.
    let (mut t, mut v, mut a, mut s) = (vec![0.0], vec![0.0], vec![0.0], 0.0);
    let mut st = St { s: 0.0, v: 0.0, a: 0.0 };
    for &(j, d) in &steps {
        st = advance(st, j, d);
        t.push(t[t.len() - 1] + d);
        v.push(st.v.max(0.0));
        a.push(st.a);
        s = st.s;
    }
    let n = v.len() - 1;
    // Land exactly at the end of the path: scale ṡ and s̈ by L / s_end (≈ 1; the check sees it).
    let f = if s > 0.0 { end / s } else { 1.0 };
    v.iter_mut().for_each(|x| *x *= f);
    a.iter_mut().for_each(|x| *x *= f);
    (v[n], a[n]) = (0.0, 0.0);
    // A slope kb_knots cannot write (flat v with a non-zero slope) shows in the check below.
    let (knots, _) = kb_knots(&t, &v, &a);
    let speed = SpeedProfile::new(Interp::KochanekBartels, knots)?;
    let duration = t[n];
    let check = b_check(&b, &speed, &t);
    let worst = worst_ratios(lim, check.into_iter());
    let sdot = nodes.iter().map(|p| speed_at_s(&speed, p.s, duration)).collect();
    let phase = PhasePlane {
        s: nodes.iter().map(|p| p.s).collect(),
        sdot_max: prof.mvc.iter().map(|u| u.sqrt()).collect(),
        sdot_controllable: prof.controllable.iter().map(|u| u.sqrt()).collect(),
        sdot: Vec::new(),
    };
    Ok((Motion { speed, duration, sdot, worst }, phase))
}

/// The stored profile's states at every step's start, at quarter steps (at most one grid
/// interval apart) and at the peak of v (where v̇, linear on a step, crosses 0).
fn b_check(b: &Bounds, speed: &SpeedProfile, t: &[f64]) -> Vec<crate::Kinematics> {
    let mut out = Vec::with_capacity(5 * t.len());
    for w in t.windows(2) {
        let (a0, a1) = (speed.vdot(w[0]), speed.vdot(w[1] - 1e-12 * (w[1] - w[0])));
        let peak = if (a0 > 0.0) != (a1 > 0.0) { a0 / (a0 - a1) } else { 0.0 };
        // Quarter steps, or closer on long steps (the final release): at most one grid interval.
        let ds = (speed.s(w[1]) - speed.s(w[0])).abs();
        let m = ((ds / b.ds).ceil() as usize).clamp(4, 256);
        for f in (0..m).map(|i| i as f64 / m as f64).chain([peak]) {
            let tt = w[0] + f * (w[1] - w[0]);
            let e = speed.eval(tt);
            let g = b.geo(e.s);
            out.push(state(&g, e.v * e.v, e.vdot, vddot(speed, tt)));
        }
    }
    out
}

/// ṡ where the profile reaches arc length `s` (bisection on the monotone s(t)).
fn speed_at_s(speed: &SpeedProfile, s: f64, duration: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, duration);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if speed.s(mid) < s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    speed.v(0.5 * (lo + hi))
}
