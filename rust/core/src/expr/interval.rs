//! Interval arithmetic on compiled instructions, for the rows a mesher may skip
//! ([`Grid::bounds`](super::Grid::bounds)): bounds that hold for the *computed* floating-point
//! values, not only for the exact ones, and only for the operations where that is cheap to
//! guarantee.

use super::compile::Ins;
use super::jet::{ipow, Func1, Func2};

/// `[lo, hi]` of what `ins` computes when variable x ranges over `x` (every variable
/// instruction is x), or `None` (see [`interval2`]). `intervals` is scratch.
pub(super) fn bounds(ins: &[Ins], x: [f64; 2], intervals: &mut Vec<[f64; 2]>) -> Option<[f64; 2]> {
    intervals.clear();
    for &ins in ins {
        let at = |i: u32| intervals[i as usize];
        let r = match ins {
            Ins::Var(_) => x,
            Ins::F2(f, a, b) => interval2(f, at(a), at(b))?,
            Ins::PowI(a, _) | Ins::F1(_, a) | Ins::F2C(_, a, _) | Ins::FC2(_, _, a) => interval1(ins, at(a))?,
        };
        intervals.push(r);
    }
    intervals.last().copied()
}

/// `[lo, hi]` of `f(a, b)` over intervals, for the operations whose bounds are rigorous for the
/// floating-point results: IEEE +, −, ×, ÷ and sqrt round correctly, rounding is monotone, so
/// the computed value at any point of the box lies between the computed values at the corners
/// that bound it. `None` for anything else (transcendental functions, ÷ by an interval that
/// holds 0) and whenever NaN may occur.
fn interval2(f: Func2, a: [f64; 2], b: [f64; 2]) -> Option<[f64; 2]> {
    let corners = |g: fn(f64, f64) -> f64| {
        let v = [g(a[0], b[0]), g(a[0], b[1]), g(a[1], b[0]), g(a[1], b[1])];
        [v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max)]
    };
    let r = match f {
        Func2::Add => [a[0] + b[0], a[1] + b[1]],
        Func2::Sub => [a[0] - b[1], a[1] - b[0]],
        Func2::Mul => corners(|x, y| x * y),
        Func2::Div if b[0] > 0.0 || b[1] < 0.0 => corners(|x, y| x / y),
        Func2::Min => [a[0].min(b[0]), a[1].min(b[1])],
        Func2::Max => [a[0].max(b[0]), a[1].max(b[1])],
        _ => return None,
    };
    (!r[0].is_nan() && !r[1].is_nan()).then_some(r)
}

/// `[lo, hi]` of a one-argument instruction over an interval (see [`interval2`]).
fn interval1(ins: Ins, a: [f64; 2]) -> Option<[f64; 2]> {
    let r = match ins {
        Ins::F1(Func1::Neg, _) => [-a[1], -a[0]],
        Ins::F1(Func1::Sqrt, _) if a[0] >= 0.0 => [a[0].sqrt(), a[1].sqrt()],
        Ins::F1(Func1::Abs, _) => {
            if a[0] >= 0.0 {
                a
            } else if a[1] <= 0.0 {
                [-a[1], -a[0]]
            } else {
                [0.0, (-a[0]).max(a[1])]
            }
        }
        // x^n by repeated multiplication: monotone in |x|, odd in x for odd n.
        Ins::PowI(_, 0) => [1.0, 1.0],
        Ins::PowI(_, n) if n > 0 && n % 2 == 1 => [ipow(a[0], n), ipow(a[1], n)],
        Ins::PowI(_, n) if n > 0 => {
            if a[0] >= 0.0 {
                [ipow(a[0], n), ipow(a[1], n)]
            } else if a[1] <= 0.0 {
                [ipow(a[1], n), ipow(a[0], n)]
            } else {
                [0.0, ipow(a[0], n).max(ipow(a[1], n))]
            }
        }
        Ins::F2C(f, _, c) => return interval2(f, a, [c, c]),
        Ins::FC2(f, c, _) => return interval2(f, [c, c], a),
        _ => return None,
    };
    (!r[0].is_nan() && !r[1].is_nan()).then_some(r)
}
