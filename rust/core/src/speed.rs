//! Speed profiles v(t): the arc-length speed v = ds/dt and acceleration v̇ = d²s/dt² of eq. (6) of
//! the paper, interpolated through knots (tᵢ, vᵢ), together with the arc length s(t) = ∫₀ᵗ v(τ) dτ.
//!
//! Three interpolation methods ([`Interp`]):
//!
//! * `linear`: piecewise linear. v̇ is discontinuous at interior knots; at a knot we report the
//!   right-hand derivative, i.e. the slope of the segment starting there.
//! * `catmull-rom`: C¹ piecewise cubic Hermite on non-uniform knots with tangents
//!   mᵢ = (vᵢ₊₁ − vᵢ₋₁)/(tᵢ₊₁ − tᵢ₋₁) at interior knots and the secant slope of the adjacent
//!   segment at the two end knots.
//! * `kochanek-bartels`: cubic Hermite with the tension/continuity/bias tangents of Kochanek &
//!   Bartels (1984), in their non-uniform form expressed in dv/dt units. With Δ₋ = tᵢ − tᵢ₋₁,
//!   Δ₊ = tᵢ₊₁ − tᵢ, P₋ = vᵢ − vᵢ₋₁, P₊ = vᵢ₊₁ − vᵢ and the knot's own T, C, B:
//!   - outgoing tangent (start of segment i → i+1):
//!     [(1−T)(1+C)(1+B)/2 · P₋ + (1−T)(1−C)(1−B)/2 · P₊] · 2/(Δ₋+Δ₊),
//!   - incoming tangent (end of segment i−1 → i):
//!     [(1−T)(1−C)(1+B)/2 · P₋ + (1−T)(1+C)(1−B)/2 · P₊] · 2/(Δ₋+Δ₊),
//!   - at the end knots both are (1−T) · the secant slope of the adjacent segment.
//!
//!   With T = C = B = 0 this is exactly (bit for bit) `catmull-rom`; with C = 0 the two tangents
//!   agree and the curve is C¹. The T, C, B of knots are ignored by the other two methods.
//!
//! Conventions, for every method:
//!
//! * v(tᵢ) = vᵢ (the curve interpolates the knots) and v is continuous.
//! * Outside [t₀, tₙ₋₁], v holds its end value and v̇ = 0. v̇ is the right-hand derivative
//!   everywhere, so v̇(tₙ₋₁) = 0 and v̇(t₀) is the slope of the first segment.
//! * s(t) = ∫₀ᵗ v(τ) dτ, so s(0) = 0 and s'(t) = v(t). It is computed in closed form: each cubic
//!   (or linear) piece is integrated exactly, with the cumulative integrals at the knots
//!   precomputed. Outside the knot range s is linear with slope equal to the held speed. The knot
//!   range need not contain 0.
//! * A single knot is a constant speed. Negative speeds are allowed.
//! * Evaluation never allocates and never panics; a NaN time gives NaN.

use crate::Error;

/// The largest number of knots a [`SpeedProfile`] accepts.
pub const MAX_KNOTS: usize = 1000;

/// How a [`SpeedProfile`] interpolates between its knots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interp {
    /// Piecewise linear interpolation (C⁰).
    Linear,
    /// Non-uniform Catmull–Rom cubic Hermite interpolation (C¹).
    CatmullRom,
    /// Kochanek–Bartels (tension/continuity/bias) cubic Hermite interpolation.
    KochanekBartels,
}

impl Interp {
    /// Parse `"linear"`, `"catmull-rom"` or `"kochanek-bartels"` (exact spelling).
    pub fn parse(name: &str) -> Option<Interp> {
        match name {
            "linear" => Some(Interp::Linear),
            "catmull-rom" => Some(Interp::CatmullRom),
            "kochanek-bartels" => Some(Interp::KochanekBartels),
            _ => None,
        }
    }

    /// The name accepted by [`Interp::parse`].
    pub fn name(self) -> &'static str {
        match self {
            Interp::Linear => "linear",
            Interp::CatmullRom => "catmull-rom",
            Interp::KochanekBartels => "kochanek-bartels",
        }
    }
}

/// A knot (t, v) of a speed profile, with Kochanek–Bartels tension, continuity and bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knot {
    /// Time.
    pub t: f64,
    /// Speed v = ds/dt at `t`.
    pub v: f64,
    /// Kochanek–Bartels tension T (only used by [`Interp::KochanekBartels`]).
    pub tension: f64,
    /// Kochanek–Bartels continuity C (only used by [`Interp::KochanekBartels`]).
    pub continuity: f64,
    /// Kochanek–Bartels bias B (only used by [`Interp::KochanekBartels`]).
    pub bias: f64,
}

impl Knot {
    /// A knot with T = C = B = 0.
    pub fn new(t: f64, v: f64) -> Knot {
        Knot { t, v, tension: 0.0, continuity: 0.0, bias: 0.0 }
    }
}

/// The speed profile at one time, in the notation of eq. (6) of the paper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedSample {
    /// v = ds/dt.
    pub v: f64,
    /// v̇ = dv/dt = d²s/dt² (right-hand derivative at knots).
    pub vdot: f64,
    /// s = ∫₀ᵗ v(τ) dτ.
    pub s: f64,
}

/// A speed profile v(t) interpolated through knots; see the module documentation.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedProfile {
    interp: Interp,
    knots: Vec<Knot>,
    /// Per knot, the (incoming, outgoing) tangent dv/dt.
    tangents: Vec<(f64, f64)>,
    /// `cum[i]` = ∫ from t₀ to tᵢ of v.
    cum: Vec<f64>,
    /// ∫ from t₀ to 0 of v, so that s(t) = ∫_{t₀}^t v − `f0`.
    f0: f64,
}

/// One polynomial piece between knots, in the local variable u = (t − t0)/h ∈ [0, 1).
struct Piece {
    t0: f64,
    h: f64,
    /// v(u) = c[0] + c[1] u + c[2] u² + c[3] u³.
    c: [f64; 4],
}

impl Piece {
    fn u(&self, t: f64) -> f64 {
        (t - self.t0) / self.h
    }
    fn v(&self, u: f64) -> f64 {
        let c = &self.c;
        c[0] + u * (c[1] + u * (c[2] + u * c[3]))
    }
    fn vdot(&self, u: f64) -> f64 {
        let c = &self.c;
        (c[1] + u * (2.0 * c[2] + u * 3.0 * c[3])) / self.h
    }
    /// ∫ from t0 to t0 + u h of v.
    fn integral(&self, u: f64) -> f64 {
        let c = &self.c;
        self.h * u * (c[0] + u * (c[1] / 2.0 + u * (c[2] / 3.0 + u * c[3] / 4.0)))
    }
}

/// v · dt for a held speed, with 0 · ∞ taken as 0.
fn hold(v: f64, dt: f64) -> f64 {
    if v == 0.0 {
        0.0
    } else {
        v * dt
    }
}

/// The (incoming, outgoing) tangents dv/dt at knot `i`; see the module documentation.
fn knot_tangents(interp: Interp, k: &[Knot], i: usize) -> (f64, f64) {
    let n = k.len();
    if n < 2 {
        return (0.0, 0.0);
    }
    let secant = |j: usize| (k[j + 1].v - k[j].v) / (k[j + 1].t - k[j].t);
    let scale = if interp == Interp::KochanekBartels { 1.0 - k[i].tension } else { 1.0 };
    // Δ₋, Δ₊, P₋, P₊ at an interior knot (0 < i < n − 1).
    let diffs = || (k[i].t - k[i - 1].t, k[i + 1].t - k[i].t, k[i].v - k[i - 1].v, k[i + 1].v - k[i].v);
    match interp {
        Interp::Linear => (secant(i.saturating_sub(1)), secant(i.min(n - 2))),
        _ if i == 0 || i == n - 1 => {
            let m = scale * secant(i.min(n - 2));
            (m, m)
        }
        // = (vᵢ₊₁ − vᵢ₋₁)/(tᵢ₊₁ − tᵢ₋₁), written so that KB(0, 0, 0) reproduces it bit for bit.
        Interp::CatmullRom => {
            let (dm, dp, pm, pp) = diffs();
            let m = (pm + pp) / (dm + dp);
            (m, m)
        }
        Interp::KochanekBartels => {
            let (dm, dp, pm, pp) = diffs();
            let (c, b) = (k[i].continuity, k[i].bias);
            let out = (scale * (1.0 + c) * (1.0 + b) / 2.0 * pm + scale * (1.0 - c) * (1.0 - b) / 2.0 * pp)
                * 2.0
                / (dm + dp);
            let inc = (scale * (1.0 - c) * (1.0 + b) / 2.0 * pm + scale * (1.0 + c) * (1.0 - b) / 2.0 * pp)
                * 2.0
                / (dm + dp);
            (inc, out)
        }
    }
}

impl SpeedProfile {
    /// Build a profile. Knot times must be strictly increasing and every t, v, T, C, B finite;
    /// there must be between 1 and [`MAX_KNOTS`] knots.
    ///
    /// Errors carry the scene-file field they concern: `speed.knots` for the knot count,
    /// `speed.knots[i]` for a problem with knot i (a non-finite value; a time not after the
    /// previous knot's, where i is the later knot). Their messages stand on their own, naming the
    /// knots (`knot 2: t is not finite (NaN)`, `knot times must be strictly increasing: knot 2 has
    /// t = 0.7 after knot 1 with t = 0.9`), as the profile is also built outside scene files.
    pub fn new(interp: Interp, knots: Vec<Knot>) -> Result<SpeedProfile, Error> {
        if knots.is_empty() {
            return Err(Error::at("speed.knots", "needs at least one knot"));
        }
        if knots.len() > MAX_KNOTS {
            return Err(Error::at(
                "speed.knots",
                format!("too many knots: {} (the limit is {MAX_KNOTS})", knots.len()),
            ));
        }
        for (i, k) in knots.iter().enumerate() {
            let values = [
                ("t", k.t),
                ("v", k.v),
                ("tension", k.tension),
                ("continuity", k.continuity),
                ("bias", k.bias),
            ];
            if let Some((name, x)) = values.iter().find(|(_, x)| !x.is_finite()) {
                return Err(Error::at(
                    &format!("speed.knots[{i}]"),
                    format!("knot {i}: {name} is not finite ({x})"),
                ));
            }
        }
        for (i, w) in knots.windows(2).enumerate() {
            if w[1].t <= w[0].t {
                return Err(Error::at(
                    &format!("speed.knots[{}]", i + 1),
                    format!(
                        "knot times must be strictly increasing: knot {} has t = {} after knot {i} with t = {}",
                        i + 1,
                        w[1].t,
                        w[0].t
                    ),
                ));
            }
        }
        let tangents = (0..knots.len()).map(|i| knot_tangents(interp, &knots, i)).collect();
        let mut p = SpeedProfile { interp, knots, tangents, cum: Vec::new(), f0: 0.0 };
        let mut cum = Vec::with_capacity(p.knots.len());
        cum.push(0.0);
        for i in 0..p.knots.len() - 1 {
            cum.push(cum[i] + p.piece(i).integral(1.0));
        }
        p.cum = cum;
        p.f0 = p.eval(0.0).s;
        Ok(p)
    }

    /// The interpolation method.
    pub fn interp(&self) -> Interp {
        self.interp
    }

    /// The knots, in increasing time.
    pub fn knots(&self) -> &[Knot] {
        &self.knots
    }

    /// The first and last knot times.
    pub fn t_range(&self) -> (f64, f64) {
        (self.knots[0].t, self.knots[self.knots.len() - 1].t)
    }

    /// The speed v(t) = ds/dt of eq. (6) of the paper.
    pub fn v(&self, t: f64) -> f64 {
        self.eval(t).v
    }

    /// The acceleration v̇(t) = dv/dt = d²s/dt² of eq. (6) of the paper (right-hand derivative at
    /// knots; 0 outside the knot range and at the last knot).
    pub fn vdot(&self, t: f64) -> f64 {
        self.eval(t).vdot
    }

    /// The arc length s(t) = ∫₀ᵗ v(τ) dτ (eq. (6) of the paper: s'(t) = v(t), s(0) = 0).
    pub fn s(&self, t: f64) -> f64 {
        self.eval(t).s
    }

    /// v, v̇ and s at `t` together.
    pub fn eval(&self, t: f64) -> SpeedSample {
        if t.is_nan() {
            return SpeedSample { v: f64::NAN, vdot: f64::NAN, s: f64::NAN };
        }
        let (first, last) = (self.knots[0], self.knots[self.knots.len() - 1]);
        if t < first.t {
            return SpeedSample { v: first.v, vdot: 0.0, s: hold(first.v, t - first.t) - self.f0 };
        }
        if t >= last.t {
            let s = self.cum[self.cum.len() - 1] + hold(last.v, t - last.t) - self.f0;
            return SpeedSample { v: last.v, vdot: 0.0, s };
        }
        // t₀ ≤ t < tₙ₋₁, so at least one knot time is ≤ t and segment i has tᵢ ≤ t < tᵢ₊₁.
        let i = self.knots.partition_point(|k| k.t <= t).saturating_sub(1);
        let piece = self.piece(i);
        let u = piece.u(t);
        SpeedSample { v: piece.v(u), vdot: piece.vdot(u), s: self.cum[i] + piece.integral(u) - self.f0 }
    }

    /// The polynomial on segment i → i+1 (requires i + 1 < number of knots).
    fn piece(&self, i: usize) -> Piece {
        let (k0, k1) = (self.knots[i], self.knots[i + 1]);
        let h = k1.t - k0.t;
        let dv = k1.v - k0.v;
        let c = match self.interp {
            Interp::Linear => [k0.v, dv, 0.0, 0.0],
            Interp::CatmullRom | Interp::KochanekBartels => {
                // Cubic Hermite with end slopes m0, m1 (scaled to u): power-basis coefficients.
                let m0 = self.tangents[i].1 * h;
                let m1 = self.tangents[i + 1].0 * h;
                [k0.v, m0, 3.0 * dv - 2.0 * m0 - m1, m0 + m1 - 2.0 * dv]
            }
        };
        Piece { t0: k0.t, h, c }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KINDS: [Interp; 3] = [Interp::Linear, Interp::CatmullRom, Interp::KochanekBartels];

    fn knot(t: f64, v: f64, tension: f64, continuity: f64, bias: f64) -> Knot {
        Knot { t, v, tension, continuity, bias }
    }

    /// Non-uniform knots starting after 0, with non-zero T, C, B.
    fn knots_a() -> Vec<Knot> {
        vec![
            knot(0.5, 1.0, 0.3, -0.2, 0.1),
            knot(0.9, 3.0, -0.4, 0.5, -0.3),
            knot(2.0, -0.5, 0.2, -0.6, 0.7),
            knot(2.3, 2.0, 0.0, 0.3, -0.5),
            knot(4.0, 2.5, 0.6, 0.1, 0.2),
        ]
    }

    /// Non-uniform knots whose range contains 0.
    fn knots_b() -> Vec<Knot> {
        vec![knot(-1.0, 2.0, 0.1, 0.4, -0.2), knot(0.3, 0.5, -0.3, -0.1, 0.6), knot(1.2, 1.5, 0.5, 0.2, 0.0)]
    }

    fn profiles() -> Vec<SpeedProfile> {
        let mut out = Vec::new();
        for kind in KINDS {
            for knots in [knots_a(), knots_b(), vec![knot(0.25, 1.5, 0.2, 0.3, 0.4)]] {
                out.push(SpeedProfile::new(kind, knots).unwrap());
            }
        }
        out
    }

    fn near_knot(p: &SpeedProfile, t: f64, eps: f64) -> bool {
        p.knots().iter().any(|k| (k.t - t).abs() < eps)
    }

    /// ∫ₐᵇ v by composite Simpson on each stretch between knots (independent of the closed form).
    fn quad(p: &SpeedProfile, a: f64, b: f64) -> f64 {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let mut pts = vec![lo];
        pts.extend(p.knots().iter().map(|k| k.t).filter(|&t| t > lo && t < hi));
        pts.push(hi);
        let mut sum = 0.0;
        for w in pts.windows(2) {
            let n = 200;
            let h = (w[1] - w[0]) / n as f64;
            let mut acc = p.v(w[0]) + p.v(w[1]);
            for j in 1..n {
                acc += if j % 2 == 1 { 4.0 } else { 2.0 } * p.v(w[0] + j as f64 * h);
            }
            sum += acc * h / 3.0;
        }
        if a <= b {
            sum
        } else {
            -sum
        }
    }

    #[test]
    fn s_matches_quadrature() {
        let ts = [-2.7, -1.0, -0.4, 0.0, 0.2, 0.5, 0.7, 0.9, 1.55, 2.0, 2.15, 3.1, 4.0, 5.7];
        for p in profiles() {
            for t in ts {
                let (want, got) = (quad(&p, 0.0, t), p.s(t));
                assert!((want - got).abs() < 1e-10, "{:?} s({t}): wanted {want}, got {got}", p.interp());
            }
            assert_eq!(p.s(0.0), 0.0);
        }
    }

    #[test]
    fn vdot_matches_finite_differences() {
        let h = 1e-6;
        for p in profiles() {
            for j in 0..=130 {
                let t = -1.5 + j as f64 * 0.05 + 0.0123;
                if near_knot(&p, t, 1e-3) {
                    continue;
                }
                let want = (p.v(t + h) - p.v(t - h)) / (2.0 * h);
                let got = p.vdot(t);
                assert!((want - got).abs() < 1e-7, "{:?} vdot({t}): wanted {want}, got {got}", p.interp());
                assert_eq!(p.eval(t), SpeedSample { v: p.v(t), vdot: got, s: p.s(t) });
            }
        }
    }

    #[test]
    fn v_continuous_and_interpolates_knots() {
        for p in profiles() {
            for k in p.knots() {
                assert_eq!(p.v(k.t), k.v, "{:?} at knot t = {}", p.interp(), k.t);
                for t in [k.t - 1e-9, k.t + 1e-9] {
                    let got = p.v(t);
                    assert!((got - k.v).abs() < 1e-7, "{:?} v({t}): wanted {}, got {got}", p.interp(), k.v);
                }
            }
        }
    }

    #[test]
    fn c1_at_interior_knots() {
        let mut kb_c0 = knots_a();
        for k in &mut kb_c0 {
            k.continuity = 0.0;
        }
        let cases = [
            SpeedProfile::new(Interp::CatmullRom, knots_a()).unwrap(),
            SpeedProfile::new(Interp::CatmullRom, knots_b()).unwrap(),
            SpeedProfile::new(Interp::KochanekBartels, kb_c0).unwrap(),
        ];
        for p in cases {
            let n = p.knots().len();
            for k in &p.knots()[1..n - 1] {
                let (l, r) = (p.vdot(k.t - 1e-9), p.vdot(k.t + 1e-9));
                assert!((l - r).abs() < 1e-6, "{:?} vdot at t = {}: left {l}, right {r}", p.interp(), k.t);
            }
        }
        // With C ≠ 0 the derivative jumps: the test above is not vacuous.
        let p = SpeedProfile::new(Interp::KochanekBartels, knots_a()).unwrap();
        let t = p.knots()[1].t;
        assert!((p.vdot(t - 1e-9) - p.vdot(t + 1e-9)).abs() > 1e-3);
    }

    #[test]
    fn catmull_rom_tangents() {
        let p = SpeedProfile::new(Interp::CatmullRom, knots_a()).unwrap();
        let k = p.knots();
        for i in 1..k.len() - 1 {
            let want = (k[i + 1].v - k[i - 1].v) / (k[i + 1].t - k[i - 1].t);
            let got = p.vdot(k[i].t);
            assert!((want - got).abs() < 1e-12, "vdot at knot {i}: wanted {want}, got {got}");
        }
        let want = (k[1].v - k[0].v) / (k[1].t - k[0].t);
        assert!((p.vdot(k[0].t) - want).abs() < 1e-12, "end tangent: wanted {want}, got {}", p.vdot(k[0].t));
        // Kochanek–Bartels end tangent is (1 − T) · secant.
        let q = SpeedProfile::new(Interp::KochanekBartels, knots_a()).unwrap();
        let want = (1.0 - k[0].tension) * want;
        assert!((q.vdot(k[0].t) - want).abs() < 1e-12, "KB end: wanted {want}, got {}", q.vdot(k[0].t));
    }

    #[test]
    fn kochanek_bartels_tangents() {
        let p = SpeedProfile::new(Interp::KochanekBartels, knots_a()).unwrap();
        let k = p.knots();
        for i in 1..k.len() - 1 {
            let Knot { tension: t, continuity: c, bias: b, .. } = k[i];
            let (pm, pp) = (k[i].v - k[i - 1].v, k[i + 1].v - k[i].v);
            let w = 2.0 / (k[i + 1].t - k[i - 1].t);
            let out = w * (1.0 - t) / 2.0 * ((1.0 + c) * (1.0 + b) * pm + (1.0 - c) * (1.0 - b) * pp);
            let inc = w * (1.0 - t) / 2.0 * ((1.0 - c) * (1.0 + b) * pm + (1.0 + c) * (1.0 - b) * pp);
            // One-sided differences of v, so these check the Hermite pieces as well as the tangents.
            let h = 1e-7;
            let right = (p.v(k[i].t + h) - k[i].v) / h;
            let left = (k[i].v - p.v(k[i].t - h)) / h;
            assert!((out - right).abs() < 1e-5, "outgoing at knot {i}: wanted {out}, got {right}");
            assert!((inc - left).abs() < 1e-5, "incoming at knot {i}: wanted {inc}, got {left}");
        }
        let n = k.len();
        let want = (1.0 - k[n - 1].tension) * (k[n - 1].v - k[n - 2].v) / (k[n - 1].t - k[n - 2].t);
        let got = (k[n - 1].v - p.v(k[n - 1].t - 1e-7)) / 1e-7;
        assert!((want - got).abs() < 1e-5, "end tangent: wanted {want}, got {got}");
    }

    #[test]
    fn kb_zero_tcb_is_catmull_rom() {
        for knots in [knots_a(), knots_b()] {
            let plain: Vec<Knot> = knots.iter().map(|k| Knot::new(k.t, k.v)).collect();
            let cr = SpeedProfile::new(Interp::CatmullRom, knots).unwrap();
            let kb = SpeedProfile::new(Interp::KochanekBartels, plain).unwrap();
            for j in 0..=140 {
                let t = -1.5 + j as f64 * 0.05;
                assert_eq!(kb.eval(t), cr.eval(t), "t = {t}");
            }
        }
    }

    #[test]
    fn linear_right_hand_derivative_and_holds() {
        let p = SpeedProfile::new(Interp::Linear, knots_a()).unwrap();
        let k = p.knots();
        for i in 0..k.len() - 1 {
            let want = (k[i + 1].v - k[i].v) / (k[i + 1].t - k[i].t);
            assert_eq!(p.vdot(k[i].t), want, "vdot at knot {i}");
        }
        for w in k.windows(2) {
            for f in [0.25, 0.5, 0.9] {
                let (want, got) = (w[0].v + f * (w[1].v - w[0].v), p.v(w[0].t + f * (w[1].t - w[0].t)));
                assert!((want - got).abs() < 1e-12, "v between knots: wanted {want}, got {got}");
            }
        }
        let (t0, t1) = p.t_range();
        assert_eq!((t0, t1), (0.5, 4.0));
        for t in [t1, t1 + 0.1, 1e300, f64::INFINITY, t0 - 0.1, -1e300, f64::NEG_INFINITY] {
            assert_eq!(p.vdot(t), 0.0, "vdot({t})");
        }
        assert_eq!(p.v(t0 - 3.0), k[0].v);
        assert_eq!(p.v(t1 + 3.0), k[k.len() - 1].v);
    }

    #[test]
    fn special_inputs() {
        let c = SpeedProfile::new(Interp::CatmullRom, vec![Knot::new(0.5, 2.0)]).unwrap();
        assert_eq!(c.eval(3.0), SpeedSample { v: 2.0, vdot: 0.0, s: 6.0 });
        assert_eq!(c.s(-1.0), -2.0);
        for p in profiles() {
            let e = p.eval(f64::NAN);
            assert!(e.v.is_nan() && e.vdot.is_nan() && e.s.is_nan());
            let _ = (p.eval(f64::INFINITY), p.eval(f64::NEG_INFINITY), p.eval(f64::MAX), p.eval(-f64::MAX));
        }
        let z = SpeedProfile::new(Interp::Linear, vec![Knot::new(0.0, 0.0), Knot::new(1.0, 0.0)]).unwrap();
        assert_eq!(z.s(f64::INFINITY), 0.0);
        for kind in KINDS {
            assert_eq!(Interp::parse(kind.name()), Some(kind));
        }
        assert_eq!(Interp::parse("Linear"), None);
    }

    #[test]
    fn error_messages() {
        let err = |knots: Vec<Knot>| {
            SpeedProfile::new(Interp::KochanekBartels, knots).unwrap_err().message().to_string()
        };
        assert_eq!(err(vec![]), "needs at least one knot");
        let many = (0..=MAX_KNOTS).map(|i| Knot::new(i as f64, 1.0)).collect();
        assert_eq!(err(many), "too many knots: 1001 (the limit is 1000)");
        let ok = (0..MAX_KNOTS).map(|i| Knot::new(i as f64, 1.0)).collect();
        assert!(SpeedProfile::new(Interp::Linear, ok).is_ok());
        let bad = |f: fn(&mut Knot)| {
            let mut ks = knots_a();
            f(&mut ks[2]);
            err(ks)
        };
        assert_eq!(bad(|k| k.t = f64::NAN), "knot 2: t is not finite (NaN)");
        assert_eq!(bad(|k| k.v = f64::INFINITY), "knot 2: v is not finite (inf)");
        assert_eq!(bad(|k| k.tension = f64::NAN), "knot 2: tension is not finite (NaN)");
        assert_eq!(bad(|k| k.continuity = f64::NEG_INFINITY), "knot 2: continuity is not finite (-inf)");
        assert_eq!(bad(|k| k.bias = f64::NAN), "knot 2: bias is not finite (NaN)");
        assert_eq!(
            bad(|k| k.t = 0.9),
            "knot times must be strictly increasing: knot 2 has t = 0.9 after knot 1 with t = 0.9"
        );
        assert_eq!(
            bad(|k| k.t = 0.7),
            "knot times must be strictly increasing: knot 2 has t = 0.7 after knot 1 with t = 0.9"
        );
        // The field: the knot list, or the one knot at fault.
        let field = |knots: Vec<Knot>| {
            SpeedProfile::new(Interp::Linear, knots).unwrap_err().field().map(String::from)
        };
        assert_eq!(field(vec![]).as_deref(), Some("speed.knots"));
        let mut ks = knots_a();
        ks[3].v = f64::NAN;
        assert_eq!(field(ks).as_deref(), Some("speed.knots[3]"));
        let mut ks = knots_a();
        ks[2].t = 0.7;
        let e = SpeedProfile::new(Interp::Linear, ks).unwrap_err();
        assert_eq!(e.field(), Some("speed.knots[2]"));
        assert!(e.to_string().starts_with("speed.knots[2]: knot times must be strictly increasing"));
    }
}
