//! A C¹ piecewise cubic v(t) through knots (tᵢ, vᵢ) with chosen slopes mᵢ = v̇(tᵢ), written as
//! a `kochanek-bartels` profile ([`crate::speed`]): with continuity C = 0 a knot's incoming and
//! outgoing tangents agree, and tension T and bias B set it.
//!
//! At an interior knot, with Δ₋, Δ₊ the neighbouring intervals and P₋ = vᵢ − vᵢ₋₁,
//! P₊ = vᵢ₊₁ − vᵢ, the tangent is (1 − T)·[(1 + B)P₋ + (1 − B)P₊]/(Δ₋ + Δ₊). Writing
//! α = P₋ + P₊, β = P₋ − P₊ and S = m(Δ₋ + Δ₊), it equals m when (1 − T)(α + Bβ) = S:
//! B = 0, T = 1 − S/α when |α| ≥ |β|, else T = 0, B = (S − α)/β. At the end knots the tangent is
//! (1 − T)·secant, so T = 1 − m/secant. Only α = β = 0 with m ≠ 0 (vᵢ₋₁ = vᵢ = vᵢ₊₁ and a
//! non-zero slope) cannot be written; the slope is then 0, which [`kb_knots`] reports so the
//! caller's check sees it.
//!
//! Between the knots the profile is then the cubic Hermite interpolant of (vᵢ, mᵢ), which
//! reproduces a quadratic v(t) (constant jerk) exactly, as the jerk fit produces.

use crate::speed::Knot;

/// Kochanek–Bartels knots whose tangents are `m` (see the module docs), and the largest
/// error |tangent − m| left by the cases that cannot be written.
pub fn kb_knots(t: &[f64], v: &[f64], m: &[f64]) -> (Vec<Knot>, f64) {
    let n = t.len();
    let mut out: Vec<Knot> = (0..n).map(|i| Knot::new(t[i], v[i])).collect();
    let mut err: f64 = 0.0;
    if n < 2 {
        return (out, err);
    }
    for i in 0..n {
        if i == 0 || i == n - 1 {
            let j = if i == 0 { 0 } else { n - 2 };
            let secant = (v[j + 1] - v[j]) / (t[j + 1] - t[j]);
            if secant != 0.0 {
                out[i].tension = 1.0 - m[i] / secant;
            } else {
                err = err.max(m[i].abs());
            }
            continue;
        }
        let (dm, dp) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        let (pm, pp) = (v[i] - v[i - 1], v[i + 1] - v[i]);
        let (alpha, beta, s) = (pm + pp, pm - pp, m[i] * (dm + dp));
        if alpha.abs() >= beta.abs() && alpha != 0.0 {
            out[i].tension = 1.0 - s / alpha;
        } else if beta != 0.0 {
            out[i].bias = (s - alpha) / beta;
        } else {
            err = err.max(m[i].abs());
        }
    }
    (out, err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speed::{Interp, SpeedProfile};

    /// A piecewise quadratic v(t) (an S-curve's speed) comes back exactly, slopes included.
    #[test]
    fn quadratic_pieces_are_reproduced() {
        // Jerk +2 on [0, 1], 0 on [1, 2], −2 on [2, 3], then −1 on [3, 4.5], +3 on [4.5, 5].
        let jerks = [(2.0, 1.0), (0.0, 1.0), (-2.0, 1.0), (-1.0, 1.5), (3.0, 0.5)];
        let (mut t, mut v, mut a) = (vec![0.0], vec![0.1], vec![0.0]);
        for (j, d) in jerks {
            let (t0, v0, a0) = (t[t.len() - 1], v[v.len() - 1], a[a.len() - 1]);
            t.push(t0 + d);
            v.push(v0 + a0 * d + 0.5 * j * d * d);
            a.push(a0 + j * d);
        }
        let (knots, err) = kb_knots(&t, &v, &a);
        assert_eq!(err, 0.0);
        let p = SpeedProfile::new(Interp::KochanekBartels, knots).unwrap();
        let mut k = 0;
        let (mut tt, mut vv, mut aa) = (t[0], v[0], a[0]);
        for step in 0..500 {
            let time = step as f64 * 0.01;
            while k + 1 < t.len() - 1 && time >= t[k + 1] {
                k += 1;
                (tt, vv, aa) = (t[k], v[k], a[k]);
            }
            let (j, dt) = (jerks[k].0, time - tt);
            let want_v = vv + aa * dt + 0.5 * j * dt * dt;
            let want_a = aa + j * dt;
            let e = p.eval(time);
            assert!((e.v - want_v).abs() < 1e-12, "v({time}): wanted {want_v}, got {}", e.v);
            assert!((e.vdot - want_a).abs() < 1e-11, "v̇({time}): wanted {want_a}, got {}", e.vdot);
        }
    }
}
