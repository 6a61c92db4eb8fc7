//! The numbers a tape is evaluated on, and the built-in functions with their derivatives.
//!
//! [`Scalar`] is implemented by `f64` (value only), [`Jet1`] (value and gradient) and [`Jet2`]
//! (value, gradient and Hessian): forward-mode automatic differentiation, where every operation
//! applies the chain rule to second order, so the derivatives are exact to rounding. Each
//! function is described once, by its value and first and second derivatives ([`d_func1`],
//! [`d_func2`]); the `apply*` functions lift it to any [`Scalar`]. On `f64` they compute the
//! value alone, which is also how constants are folded ([`super::compile::fold`]).

/// Functions of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func1 {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Log10,
    Sqrt,
    Abs,
    Neg,
}

/// Functions of two arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func2 {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
}

/// Numbers the tape can be evaluated on: `f64`, [`Jet1`] (value and gradient) and [`Jet2`]
/// (value, gradient and Hessian).
pub trait Scalar: Copy {
    /// A constant (all derivatives zero).
    fn cst(v: f64) -> Self;
    /// The coordinate `i` (0, 1, 2) of the point `p`, with unit derivative in direction `i`.
    fn var(i: usize, p: [f64; 3]) -> Self;
    /// The value part.
    fn value(&self) -> f64;
    /// `f(a)` given `f(a)`, `f'(a)`, `f''(a)`.
    fn chain1(a: Self, f: f64, d1: f64, d2: f64) -> Self;
    /// `f(a, b)` given `f` and its first and second partial derivatives.
    fn chain2(a: Self, b: Self, f: f64, d: [f64; 2], dd: [f64; 3]) -> Self;
    /// `a + b` (cheaper than the generic chain rule).
    fn add(a: Self, b: Self) -> Self;
    /// `a - b`.
    fn sub(a: Self, b: Self) -> Self;
    /// `a + c` for a constant `c`, given the new value `v` = a.value() + c (or c − a with the
    /// sign flipped by the caller): the derivatives stay. Defaults to the chain rule.
    #[inline]
    fn shift(a: Self, v: f64) -> Self {
        Self::chain1(a, v, 1.0, 0.0)
    }
}

impl Scalar for f64 {
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn var(i: usize, p: [f64; 3]) -> Self {
        p[i]
    }
    #[inline]
    fn value(&self) -> f64 {
        *self
    }
    #[inline]
    fn chain1(_: Self, f: f64, _: f64, _: f64) -> Self {
        f
    }
    #[inline]
    fn chain2(_: Self, _: Self, f: f64, _: [f64; 2], _: [f64; 3]) -> Self {
        f
    }
    #[inline]
    fn add(a: Self, b: Self) -> Self {
        a + b
    }
    #[inline]
    fn sub(a: Self, b: Self) -> Self {
        a - b
    }
    #[inline]
    fn shift(_: Self, v: f64) -> Self {
        v
    }
}

/// A first-order jet: value `v` and gradient `g`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet1 {
    pub v: f64,
    pub g: [f64; 3],
}

impl Scalar for Jet1 {
    #[inline]
    fn cst(v: f64) -> Self {
        Jet1 { v, g: [0.0; 3] }
    }
    #[inline]
    fn var(i: usize, p: [f64; 3]) -> Self {
        let mut g = [0.0; 3];
        g[i] = 1.0;
        Jet1 { v: p[i], g }
    }
    #[inline]
    fn value(&self) -> f64 {
        self.v
    }
    #[inline]
    fn chain1(a: Self, f: f64, d1: f64, _: f64) -> Self {
        Jet1 { v: f, g: a.g.map(|x| d1 * x) }
    }
    #[inline]
    fn chain2(a: Self, b: Self, f: f64, d: [f64; 2], _: [f64; 3]) -> Self {
        let mut g = [0.0; 3];
        for i in 0..3 {
            g[i] = d[0] * a.g[i] + d[1] * b.g[i];
        }
        Jet1 { v: f, g }
    }
    #[inline]
    fn add(a: Self, b: Self) -> Self {
        Jet1 { v: a.v + b.v, g: [a.g[0] + b.g[0], a.g[1] + b.g[1], a.g[2] + b.g[2]] }
    }
    #[inline]
    fn sub(a: Self, b: Self) -> Self {
        Jet1 { v: a.v - b.v, g: [a.g[0] - b.g[0], a.g[1] - b.g[1], a.g[2] - b.g[2]] }
    }
    #[inline]
    fn shift(a: Self, v: f64) -> Self {
        Jet1 { v, ..a }
    }
}

/// A second-order jet: value `v`, gradient `g` and the Hessian's upper triangle
/// `h = [xx, xy, xz, yy, yz, zz]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet2 {
    pub v: f64,
    pub g: [f64; 3],
    pub h: [f64; 6],
}

/// Index pairs of the Hessian's upper triangle, in the order of [`Jet2::h`].
const HIDX: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

impl Jet2 {
    /// The full symmetric Hessian as rows.
    pub fn hessian(&self) -> [[f64; 3]; 3] {
        let h = &self.h;
        [[h[0], h[1], h[2]], [h[1], h[3], h[4]], [h[2], h[4], h[5]]]
    }
}

impl Scalar for Jet2 {
    #[inline]
    fn cst(v: f64) -> Self {
        Jet2 { v, ..Default::default() }
    }
    #[inline]
    fn var(i: usize, p: [f64; 3]) -> Self {
        let mut g = [0.0; 3];
        g[i] = 1.0;
        Jet2 { v: p[i], g, h: [0.0; 6] }
    }
    #[inline]
    fn value(&self) -> f64 {
        self.v
    }
    #[inline]
    fn chain1(a: Self, f: f64, d1: f64, d2: f64) -> Self {
        let mut h = [0.0; 6];
        for (k, &(i, j)) in HIDX.iter().enumerate() {
            h[k] = d1 * a.h[k] + d2 * a.g[i] * a.g[j];
        }
        Jet2 { v: f, g: a.g.map(|x| d1 * x), h }
    }
    #[inline]
    fn chain2(a: Self, b: Self, f: f64, d: [f64; 2], dd: [f64; 3]) -> Self {
        let mut g = [0.0; 3];
        for i in 0..3 {
            g[i] = d[0] * a.g[i] + d[1] * b.g[i];
        }
        let mut h = [0.0; 6];
        for (k, &(i, j)) in HIDX.iter().enumerate() {
            h[k] = d[0] * a.h[k]
                + d[1] * b.h[k]
                + dd[0] * a.g[i] * a.g[j]
                + dd[1] * (a.g[i] * b.g[j] + b.g[i] * a.g[j])
                + dd[2] * b.g[i] * b.g[j];
        }
        Jet2 { v: f, g, h }
    }
    #[inline]
    fn add(a: Self, b: Self) -> Self {
        let mut r = a;
        r.v += b.v;
        for i in 0..3 {
            r.g[i] += b.g[i];
        }
        for i in 0..6 {
            r.h[i] += b.h[i];
        }
        r
    }
    #[inline]
    fn sub(a: Self, b: Self) -> Self {
        let mut r = a;
        r.v -= b.v;
        for i in 0..3 {
            r.g[i] -= b.g[i];
        }
        for i in 0..6 {
            r.h[i] -= b.h[i];
        }
        r
    }
    #[inline]
    fn shift(a: Self, v: f64) -> Self {
        Jet2 { v, ..a }
    }
}

/// `f, f', f''` of a one-argument function at `a`.
#[inline]
fn d_func1(f: Func1, a: f64) -> (f64, f64, f64) {
    match f {
        Func1::Neg => (-a, -1.0, 0.0),
        Func1::Sin => {
            let (s, c) = a.sin_cos();
            (s, c, -s)
        }
        Func1::Cos => {
            let (s, c) = a.sin_cos();
            (c, -s, -c)
        }
        Func1::Tan => {
            let t = a.tan();
            let d = 1.0 + t * t;
            (t, d, 2.0 * t * d)
        }
        Func1::Asin => {
            let w = 1.0 - a * a;
            (a.asin(), 1.0 / w.sqrt(), a / (w * w.sqrt()))
        }
        Func1::Acos => {
            let w = 1.0 - a * a;
            (a.acos(), -1.0 / w.sqrt(), -a / (w * w.sqrt()))
        }
        Func1::Atan => {
            let w = 1.0 + a * a;
            (a.atan(), 1.0 / w, -2.0 * a / (w * w))
        }
        Func1::Sinh => (a.sinh(), a.cosh(), a.sinh()),
        Func1::Cosh => (a.cosh(), a.sinh(), a.cosh()),
        Func1::Tanh => {
            let t = a.tanh();
            let d = 1.0 - t * t;
            (t, d, -2.0 * t * d)
        }
        Func1::Exp => {
            let e = a.exp();
            (e, e, e)
        }
        Func1::Ln => (a.ln(), 1.0 / a, -1.0 / (a * a)),
        Func1::Log10 => {
            let k = std::f64::consts::LN_10;
            (a.log10(), 1.0 / (a * k), -1.0 / (a * a * k))
        }
        Func1::Sqrt => {
            let s = a.sqrt();
            (s, 0.5 / s, -0.25 / (s * a))
        }
        Func1::Abs => (a.abs(), if a < 0.0 { -1.0 } else { 1.0 }, 0.0),
    }
}

/// `f`, `[f_a, f_b]`, `[f_aa, f_ab, f_bb]` of a two-argument function at `(a, b)`.
#[inline]
fn d_func2(f: Func2, a: f64, b: f64) -> (f64, [f64; 2], [f64; 3]) {
    match f {
        Func2::Add => (a + b, [1.0, 1.0], [0.0; 3]),
        Func2::Sub => (a - b, [1.0, -1.0], [0.0; 3]),
        Func2::Mul => (a * b, [b, a], [0.0, 1.0, 0.0]),
        Func2::Div => {
            let r = 1.0 / b;
            let q = a * r;
            (q, [r, -q * r], [0.0, -r * r, 2.0 * q * r * r])
        }
        Func2::Pow => {
            // a^b = exp(b ln a), for a > 0 (NaN otherwise, reported by the caller).
            let v = a.powf(b);
            let la = a.ln();
            let fa = b * v / a;
            let fb = v * la;
            let faa = b * (b - 1.0) * v / (a * a);
            let fab = v / a * (1.0 + b * la);
            let fbb = v * la * la;
            (v, [fa, fb], [faa, fab, fbb])
        }
        Func2::Atan2 => {
            // atan2(y = a, x = b)
            let r2 = a * a + b * b;
            let r4 = r2 * r2;
            (a.atan2(b), [b / r2, -a / r2], [-2.0 * a * b / r4, (a * a - b * b) / r4, 2.0 * a * b / r4])
        }
        Func2::Min => {
            if a <= b {
                (a, [1.0, 0.0], [0.0; 3])
            } else {
                (b, [0.0, 1.0], [0.0; 3])
            }
        }
        Func2::Max => {
            if a >= b {
                (a, [1.0, 0.0], [0.0; 3])
            } else {
                (b, [0.0, 1.0], [0.0; 3])
            }
        }
    }
}

/// `f(a)` on any [`Scalar`].
#[inline]
pub(super) fn apply1<T: Scalar>(f: Func1, a: T) -> T {
    let (v, d1, d2) = d_func1(f, a.value());
    T::chain1(a, v, d1, d2)
}

/// `f(a, b)` on any [`Scalar`].
#[inline]
pub(super) fn apply2<T: Scalar>(f: Func2, a: T, b: T) -> T {
    match f {
        Func2::Add => T::add(a, b),
        Func2::Sub => T::sub(a, b),
        _ => {
            let (v, d, dd) = d_func2(f, a.value(), b.value());
            T::chain2(a, b, v, d, dd)
        }
    }
}

/// `x^n` by binary powering: bit for bit what `f64::powi` computes (compiler-rt's `__powidf2`),
/// but inlined, so that small constant `n` become a few multiplications and unused derivatives
/// cost nothing.
#[inline(always)]
pub(super) fn ipow(mut x: f64, n: i32) -> f64 {
    let mut m = n.unsigned_abs();
    let mut r = 1.0;
    loop {
        if m & 1 != 0 {
            r *= x;
        }
        m >>= 1;
        if m == 0 {
            break;
        }
        x *= x;
    }
    if n < 0 {
        1.0 / r
    } else {
        r
    }
}

/// `a^n` on any [`Scalar`], by [`ipow`] for the value and the derivatives.
#[inline(always)]
pub(super) fn apply_powi<T: Scalar>(a: T, n: i32) -> T {
    let x = a.value();
    let v = ipow(x, n);
    let nf = n as f64;
    let d1 = if n == 0 { 0.0 } else { nf * ipow(x, n - 1) };
    let d2 = if n == 0 || n == 1 { 0.0 } else { nf * (nf - 1.0) * ipow(x, n - 2) };
    T::chain1(a, v, d1, d2)
}

/// `f(a, c)` for a constant `c`.
#[inline(always)]
pub(super) fn apply2c<T: Scalar>(f: Func2, a: T, c: f64) -> T {
    match f {
        Func2::Add => T::shift(a, a.value() + c),
        Func2::Sub => T::shift(a, a.value() - c),
        _ => {
            let (v, d, dd) = d_func2(f, a.value(), c);
            T::chain1(a, v, d[0], dd[0])
        }
    }
}

/// `f(c, b)` for a constant `c`.
#[inline(always)]
pub(super) fn apply2c_rev<T: Scalar>(f: Func2, c: f64, b: T) -> T {
    match f {
        Func2::Add => T::shift(b, c + b.value()),
        Func2::Sub => T::chain1(b, c - b.value(), -1.0, 0.0),
        _ => {
            let (v, d, dd) = d_func2(f, c, b.value());
            T::chain1(b, v, d[1], dd[2])
        }
    }
}
