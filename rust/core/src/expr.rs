//! Expressions typed by the user: `x^2 + y^2 + z^2 - r^2`.
//!
//! Text is parsed once into a flat tape of operations ([`Expr`]); the tape is then evaluated
//! many times, either for its value alone ([`Expr::eval`]) or together with its exact gradient
//! and Hessian ([`Expr::eval_jet2`]) by forward-mode automatic differentiation on second-order
//! jets ([`Jet2`]). Constant sub-trees are folded at compile time.
//!
//! # Grammar
//! ```text
//! expr   := term (('+' | '-') term)*
//! term   := unary (('*' | '/') unary)*
//! unary  := ('-' | '+') unary | power
//! power  := atom ('^' unary)?            right-associative, binds tighter than unary minus
//! atom   := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//! Names are the variables `x y z`, the constants `pi` and `e`, parameters declared by the
//! scene, and the functions `sin cos tan asin acos atan atan2 sinh cosh tanh exp ln log10 sqrt
//! abs min max pow`. So `-x^2` is `-(x^2)` and `2^3^2` is `2^9`.
//!
//! # Why our own parser and differentiator
//! We looked at exmex (symbolic partial derivatives) and num-dual (hyper-dual numbers). We
//! write our own, about 500 lines, because:
//! - errors must name the column of the offending token (`unknown function 'sinn' at column 3`),
//!   which neither crate reports;
//! - meshing needs a value-only path and sampling a gradient-only path on the *same* compiled
//!   tape, evaluated without allocation: one generic evaluator over [`Scalar`] gives all three
//!   (value, gradient, gradient + Hessian) from one tape;
//! - num-dual pulls in nalgebra, which costs wasm size the page budget cannot afford.
//!
//! The derivatives are exact (to rounding): every operation applies the chain rule to second
//! order. Tests compare them with closed forms and with finite differences.

use std::fmt;

/// Longest expression accepted, in characters (a guard against hostile scenes).
pub const MAX_EXPR_LEN: usize = 2000;
/// Deepest nesting of parentheses, unary operators and powers accepted.
pub const MAX_DEPTH: usize = 64;

/// A parse error: the message and the 1-based column of the token that caused it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExprError {
    /// What went wrong, e.g. `unknown function 'sinn'`.
    pub message: String,
    /// 1-based column (in characters) where it went wrong; 0 when no column applies.
    pub column: usize,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.column > 0 {
            write!(f, "{} at column {}", self.message, self.column)
        } else {
            f.write_str(&self.message)
        }
    }
}

impl std::error::Error for ExprError {}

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

/// One instruction of the tape. Operands are indices of earlier instructions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Const(f64),
    /// Variable 0, 1, 2 = x, y, z.
    Var(u8),
    /// A named parameter, by index into [`Expr::params`].
    Param(u16),
    /// `a ^ n` with an integer constant `n`: evaluated by `powi`, exact for negative bases.
    PowI(u32, i32),
    F1(Func1, u32),
    F2(Func2, u32, u32),
}

/// A compiled expression: a tape of [`Op`]s, the result being the last one.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    ops: Vec<Op>,
    params: Vec<f64>,
    /// `live[i]`: op i contributes to the result (the constants that folding left behind do not).
    live: Vec<bool>,
    /// The tape compiled for the current parameter values: what [`Expr::eval_with`] runs.
    prog: Program,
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

#[inline]
fn apply1<T: Scalar>(f: Func1, a: T) -> T {
    let (v, d1, d2) = d_func1(f, a.value());
    T::chain1(a, v, d1, d2)
}

#[inline]
fn apply2<T: Scalar>(f: Func2, a: T, b: T) -> T {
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
fn ipow(mut x: f64, n: i32) -> f64 {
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

#[inline(always)]
fn apply_powi<T: Scalar>(a: T, n: i32) -> T {
    let x = a.value();
    let v = ipow(x, n);
    let nf = n as f64;
    let d1 = if n == 0 { 0.0 } else { nf * ipow(x, n - 1) };
    let d2 = if n == 0 || n == 1 { 0.0 } else { nf * (nf - 1.0) * ipow(x, n - 2) };
    T::chain1(a, v, d1, d2)
}

// ---------------------------------------------------------------- compiled program

/// One instruction of a [`Program`]: like [`Op`], but constants (numbers, parameters, the
/// variables held fixed, and everything computed from them alone) are folded into the
/// instructions that use them. Operands are indices of earlier instructions.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Ins {
    Var(u8),
    PowI(u32, i32),
    F1(Func1, u32),
    F2(Func2, u32, u32),
    /// `f(a, c)` with a constant second argument.
    F2C(Func2, u32, f64),
    /// `f(c, b)` with a constant first argument.
    FC2(Func2, f64, u32),
}

/// The tape specialised for given parameter values (and optionally fixed variables): only the
/// instructions that depend on a free variable remain. Evaluates to exactly what the tape
/// gives, bit for bit, except for the sign of zero derivatives.
#[derive(Clone, Debug, Default, PartialEq)]
struct Program {
    ins: Vec<Ins>,
    /// The value when no free variable is used (then `ins` is empty).
    constant: Option<f64>,
}

/// Where the value of an op of the tape lives while compiling: nowhere (dead), a constant, a
/// register of the lanes (or of the scalar program), or a register of a row's uniform part.
#[derive(Clone, Copy, Debug, Default)]
enum Slot {
    #[default]
    Dead,
    C(f64),
    R(u32),
    U(u32),
}

impl Program {
    /// Compile `ops` (with `live` marks) for the parameter values `params`, treating the
    /// variables with `fixed[i] = Some(v)` as the constant v. `slots` is scratch.
    fn compile(
        &mut self,
        ops: &[Op],
        live: &[bool],
        params: &[f64],
        fixed: [Option<f64>; 3],
        slots: &mut Vec<Slot>,
    ) {
        self.ins.clear();
        slots.clear();
        for (op, &alive) in ops.iter().zip(live) {
            if !alive {
                slots.push(Slot::Dead);
                continue;
            }
            let slot = |i: u32| slots[i as usize];
            let mut emit = |ins: Ins| {
                self.ins.push(ins);
                Slot::R(self.ins.len() as u32 - 1)
            };
            let s = match *op {
                Op::Const(c) => Slot::C(c),
                Op::Param(i) => Slot::C(params[i as usize]),
                Op::Var(v) => match fixed[v as usize] {
                    Some(c) => Slot::C(c),
                    None => emit(Ins::Var(v)),
                },
                Op::PowI(a, n) => match slot(a) {
                    Slot::C(x) => Slot::C(apply_powi(x, n)),
                    Slot::R(r) => emit(Ins::PowI(r, n)),
                    _ => Slot::Dead,
                },
                Op::F1(f, a) => match slot(a) {
                    Slot::C(x) => Slot::C(apply1(f, x)),
                    Slot::R(r) => emit(Ins::F1(f, r)),
                    _ => Slot::Dead,
                },
                Op::F2(f, a, b) => match (slot(a), slot(b)) {
                    (Slot::C(x), Slot::C(y)) => Slot::C(apply2(f, x, y)),
                    (Slot::R(r), Slot::C(c)) => emit(Ins::F2C(f, r, c)),
                    (Slot::C(c), Slot::R(r)) => emit(with_constant_first(f, c, r)),
                    (Slot::R(ra), Slot::R(rb)) => emit(Ins::F2(f, ra, rb)),
                    _ => Slot::Dead,
                },
            };
            slots.push(s);
        }
        self.constant = match slots.last() {
            Some(Slot::C(c)) => Some(*c),
            _ => None,
        };
        if self.constant.is_some() {
            self.ins.clear();
        }
    }
}

/// The instruction for `f(c, r)`: `c + r` and `c·r` are turned around (IEEE addition and
/// multiplication commute exactly, derivatives included), so that fewer kinds of instruction
/// occur.
fn with_constant_first(f: Func2, c: f64, r: u32) -> Ins {
    match f {
        Func2::Add | Func2::Mul => Ins::F2C(f, r, c),
        _ => Ins::FC2(f, c, r),
    }
}

/// `f(a, c)` for a constant `c`.
#[inline(always)]
fn apply2c<T: Scalar>(f: Func2, a: T, c: f64) -> T {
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
fn apply2c_rev<T: Scalar>(f: Func2, c: f64, b: T) -> T {
    match f {
        Func2::Add => T::shift(b, c + b.value()),
        Func2::Sub => T::chain1(b, c - b.value(), -1.0, 0.0),
        _ => {
            let (v, d, dd) = d_func2(f, c, b.value());
            T::chain1(b, v, d[1], dd[2])
        }
    }
}

/// One instruction on scalars; `regs` holds the earlier instructions' results.
#[inline(always)]
fn exec<T: Scalar>(ins: Ins, regs: &[T], p: [f64; 3]) -> T {
    match ins {
        Ins::Var(i) => T::var(i as usize, p),
        Ins::PowI(a, 2) => apply_powi(regs[a as usize], 2),
        Ins::PowI(a, n) => apply_powi(regs[a as usize], n),
        Ins::F1(f, a) => apply1(f, regs[a as usize]),
        Ins::F2(f, a, b) => apply2(f, regs[a as usize], regs[b as usize]),
        Ins::F2C(f, a, c) => apply2c(f, regs[a as usize], c),
        Ins::FC2(f, c, b) => apply2c_rev(f, c, regs[b as usize]),
    }
}

/// Points per chunk of the batch evaluators: the register file is `LANES` values per
/// instruction (a few KB for `f64`), so it stays in the L1 cache.
pub const LANES: usize = 64;

/// The rarer instructions of the lanes, one lane at a time and not inlined into the lane loops
/// (so that each of the 15 functions' derivatives is compiled once, not once per loop: code
/// size is part of the page's budget).
#[inline(never)]
fn lane_slow<T: Scalar>(ins: Ins, a: T, b: T) -> T {
    match ins {
        Ins::PowI(_, m) => apply_powi(a, m),
        Ins::F1(f, _) => apply1(f, a),
        Ins::F2(f, _, _) => apply2(f, a, b),
        Ins::F2C(f, _, c) => apply2c(f, a, c),
        Ins::FC2(f, c, _) => apply2c_rev(f, c, a),
        Ins::Var(_) => a,
    }
}

/// `out[i] = f(a[i])` over the lanes.
#[inline(always)]
fn lanes1<T: Copy>(out: &mut [T], a: &[T], f: impl Fn(T) -> T) {
    for (o, &x) in out.iter_mut().zip(a) {
        *o = f(x);
    }
}

/// `out[i] = f(a[i], b[i])` over the lanes.
#[inline(always)]
fn lanes2<T: Copy>(out: &mut [T], a: &[T], b: &[T], f: impl Fn(T, T) -> T) {
    for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
        *o = f(x, y);
    }
}

/// The tape split for evaluation along grid rows (x varies, y and z are fixed per row): `uni`
/// is what depends on y and z alone (evaluated once per row, on scalars), `lanes` what depends
/// on x, with the operands it takes from `uni` written into its constants per row (`patches`).
#[derive(Clone, Debug, Default)]
struct RowPlan {
    uni: Program,
    lanes: Program,
    /// (instruction of `lanes`, register of `uni`).
    patches: Vec<(u32, u32)>,
    result: Slot,
}

impl RowPlan {
    fn compile(&mut self, ops: &[Op], live: &[bool], params: &[f64], slots: &mut Vec<Slot>) {
        let (uni, lanes) = (&mut self.uni.ins, &mut self.lanes.ins);
        uni.clear();
        lanes.clear();
        self.patches.clear();
        slots.clear();
        let push = |list: &mut Vec<Ins>, ins: Ins| {
            list.push(ins);
            list.len() as u32 - 1
        };
        for (op, &alive) in ops.iter().zip(live) {
            if !alive {
                slots.push(Slot::Dead);
                continue;
            }
            let slot = |i: u32| slots[i as usize];
            let s = match *op {
                Op::Const(c) => Slot::C(c),
                Op::Param(i) => Slot::C(params[i as usize]),
                Op::Var(0) => Slot::R(push(lanes, Ins::Var(0))),
                Op::Var(v) => Slot::U(push(uni, Ins::Var(v))),
                Op::PowI(a, n) => match slot(a) {
                    Slot::C(x) => Slot::C(apply_powi(x, n)),
                    Slot::U(u) => Slot::U(push(uni, Ins::PowI(u, n))),
                    Slot::R(r) => Slot::R(push(lanes, Ins::PowI(r, n))),
                    Slot::Dead => Slot::Dead,
                },
                Op::F1(f, a) => match slot(a) {
                    Slot::C(x) => Slot::C(apply1(f, x)),
                    Slot::U(u) => Slot::U(push(uni, Ins::F1(f, u))),
                    Slot::R(r) => Slot::R(push(lanes, Ins::F1(f, r))),
                    Slot::Dead => Slot::Dead,
                },
                Op::F2(f, a, b) => match (slot(a), slot(b)) {
                    (Slot::C(x), Slot::C(y)) => Slot::C(apply2(f, x, y)),
                    (Slot::U(u), Slot::C(c)) => Slot::U(push(uni, Ins::F2C(f, u, c))),
                    (Slot::C(c), Slot::U(u)) => Slot::U(push(uni, Ins::FC2(f, c, u))),
                    (Slot::U(u), Slot::U(w)) => Slot::U(push(uni, Ins::F2(f, u, w))),
                    (Slot::R(r), Slot::C(c)) => Slot::R(push(lanes, Ins::F2C(f, r, c))),
                    (Slot::C(c), Slot::R(r)) => Slot::R(push(lanes, with_constant_first(f, c, r))),
                    (Slot::R(r), Slot::R(w)) => Slot::R(push(lanes, Ins::F2(f, r, w))),
                    (Slot::R(r), Slot::U(u)) => {
                        let i = push(lanes, Ins::F2C(f, r, 0.0));
                        self.patches.push((i, u));
                        Slot::R(i)
                    }
                    (Slot::U(u), Slot::R(r)) => {
                        let i = push(lanes, with_constant_first(f, 0.0, r));
                        self.patches.push((i, u));
                        Slot::R(i)
                    }
                    _ => Slot::Dead,
                },
            };
            slots.push(s);
        }
        self.result = slots.last().copied().unwrap_or_default();
    }
}

/// Scratch space of the batch evaluators ([`Expr::grid`], [`Expr::eval_points`]): the
/// register files and the row plan. Reuse one per thread of work; nothing is allocated after
/// the first call of a given size.
#[derive(Clone, Debug, Default)]
pub struct Batch<T> {
    regs: Vec<T>,
    plan: RowPlan,
    uni: Vec<f64>,
    row: Vec<f64>,
    slots: Vec<Slot>,
    intervals: Vec<[f64; 2]>,
}

/// Run `prog` on `count` points, up to [`LANES`] at once: each instruction is decoded once per
/// chunk and applied to every lane, so the dispatch cost of the interpreter is shared by the
/// lanes and the lane loops of `f64` compile to straight (often vectorised) arithmetic.
/// `var(v, i)` is variable v at point i. The result is the last instruction.
fn run_lanes<T: Scalar>(prog: &Program, var: impl Fn(u8, usize) -> T, out: &mut [T], regs: &mut Vec<T>) {
    if let Some(c) = prog.constant {
        out.fill(T::cst(c));
        return;
    }
    let need = prog.ins.len() * LANES;
    if regs.len() < need {
        regs.resize(need, T::cst(0.0));
    }
    for (chunk, out) in out.chunks_mut(LANES).enumerate() {
        let n = out.len();
        let base = chunk * LANES;
        for (k, ins) in prog.ins.iter().enumerate() {
            let (done, rest) = regs.split_at_mut(k * LANES);
            let o = &mut rest[..n];
            let reg = |a: u32| &done[a as usize * LANES..a as usize * LANES + n];
            match *ins {
                Ins::Var(v) => {
                    for (j, o) in o.iter_mut().enumerate() {
                        *o = var(v, base + j);
                    }
                }
                // The common instructions, inlined into their lane loops.
                Ins::PowI(a, 2) => lanes1(o, reg(a), |x| apply_powi(x, 2)),
                Ins::F1(Func1::Sqrt, a) => lanes1(o, reg(a), |x| apply1(Func1::Sqrt, x)),
                Ins::F2(Func2::Add, a, b) => lanes2(o, reg(a), reg(b), T::add),
                Ins::F2(Func2::Sub, a, b) => lanes2(o, reg(a), reg(b), T::sub),
                Ins::F2(Func2::Mul, a, b) => lanes2(o, reg(a), reg(b), |x, y| apply2(Func2::Mul, x, y)),
                Ins::F2C(Func2::Add, a, c) => lanes1(o, reg(a), |x| apply2c(Func2::Add, x, c)),
                Ins::F2C(Func2::Sub, a, c) => lanes1(o, reg(a), |x| apply2c(Func2::Sub, x, c)),
                Ins::F2C(Func2::Mul, a, c) => lanes1(o, reg(a), |x| apply2c(Func2::Mul, x, c)),
                Ins::FC2(Func2::Sub, c, b) => lanes1(o, reg(b), |x| apply2c_rev(Func2::Sub, c, x)),
                // The rest, one call per lane.
                Ins::PowI(a, _) | Ins::F1(_, a) | Ins::F2C(_, a, _) | Ins::FC2(_, _, a) => {
                    lanes1(o, reg(a), |x| lane_slow(*ins, x, x))
                }
                Ins::F2(_, a, b) => lanes2(o, reg(a), reg(b), |x, y| lane_slow(*ins, x, y)),
            }
        }
        let last = (prog.ins.len() - 1) * LANES;
        out.copy_from_slice(&regs[last..last + n]);
    }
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

/// A regular grid, evaluated one row (x varies; y, z fixed) at a time: see [`Expr::grid`].
pub struct Grid<'a> {
    origin: [f64; 3],
    step: [f64; 3],
    nx: usize,
    batch: &'a mut Batch<f64>,
    /// The row whose uniform part is in `batch.uni` and patched into the lanes.
    current: Option<(usize, usize)>,
}

impl Grid<'_> {
    /// Evaluate the part of row (j, k) that depends only on y and z, and patch it in.
    fn set_row(&mut self, j: usize, k: usize) {
        if self.current == Some((j, k)) {
            return;
        }
        self.current = Some((j, k));
        let y = self.origin[1] + self.step[1] * j as f64;
        let z = self.origin[2] + self.step[2] * k as f64;
        let Batch { plan, uni, .. } = &mut *self.batch;
        for (i, &ins) in plan.uni.ins.iter().enumerate() {
            let (done, rest) = uni.split_at_mut(i);
            rest[0] = exec(ins, done, [0.0, y, z]);
        }
        for &(i, u) in &plan.patches {
            if let Ins::F2C(_, _, c) | Ins::FC2(_, c, _) = &mut plan.lanes.ins[i as usize] {
                *c = uni[u as usize];
            }
        }
    }

    /// The values of row (j, k): f(origin + step·(i, j, k)) for i < nx, the same numbers, bit for
    /// bit, as [`Expr::eval`] at each point (the point computed in that order).
    pub fn values(&mut self, j: usize, k: usize) -> &[f64] {
        self.set_row(j, k);
        let (x0, dx) = (self.origin[0], self.step[0]);
        let Batch { regs, plan, uni, row, .. } = &mut *self.batch;
        match plan.result {
            Slot::R(_) => run_lanes(&plan.lanes, |_, i| x0 + dx * i as f64, row, regs),
            Slot::U(u) => row.fill(uni[u as usize]),
            Slot::C(c) => row.fill(c),
            Slot::Dead => row.fill(f64::NAN),
        }
        row
    }

    /// Bounds lo ≤ v ≤ hi on every value [`Grid::values`] gives for row (j, k), none of them
    /// NaN, by interval arithmetic over the row's x range. Rigorous for the computed values (see
    /// [`interval2`]); `None` when the expression uses an operation without such bounds here
    /// (anything but + − × ÷, sqrt, |·|, min, max and integer powers) or NaN may occur.
    pub fn bounds(&mut self, j: usize, k: usize) -> Option<[f64; 2]> {
        self.set_row(j, k);
        let x = [self.origin[0], self.origin[0] + self.step[0] * (self.nx.max(1) - 1) as f64];
        let x = [x[0].min(x[1]), x[0].max(x[1])];
        let Batch { plan, uni, intervals, .. } = &mut *self.batch;
        let r = match plan.result {
            Slot::U(u) => [uni[u as usize]; 2],
            Slot::C(c) => [c; 2],
            Slot::Dead => return None,
            Slot::R(_) => {
                intervals.clear();
                for &ins in &plan.lanes.ins {
                    let at = |i: u32| intervals[i as usize];
                    let r = match ins {
                        Ins::Var(_) => x,
                        Ins::F2(f, a, b) => interval2(f, at(a), at(b))?,
                        Ins::PowI(a, _) | Ins::F1(_, a) | Ins::F2C(_, a, _) | Ins::FC2(_, _, a) => {
                            interval1(ins, at(a))?
                        }
                    };
                    intervals.push(r);
                }
                *intervals.last()?
            }
        };
        (!r[0].is_nan() && !r[1].is_nan()).then_some(r)
    }
}

impl Expr {
    /// Parse `text`. `params` lists the parameter names the text may use, with their values.
    pub fn parse(text: &str, params: &[(&str, f64)]) -> Result<Expr, ExprError> {
        let chars = text.chars().count();
        if chars > MAX_EXPR_LEN {
            return Err(ExprError {
                message: format!("expression is {chars} characters long, the limit is {MAX_EXPR_LEN}"),
                column: 0,
            });
        }
        let tokens = tokenize(text)?;
        let mut p = Parser { tokens, pos: 0, ops: Vec::new(), params, depth: 0 };
        if p.peek().kind == Tok::End {
            return Err(ExprError { message: "empty expression".into(), column: 0 });
        }
        p.expr()?;
        let t = p.peek();
        if t.kind != Tok::End {
            return Err(ExprError { message: format!("unexpected {}", t.kind.describe()), column: t.col });
        }
        let ops = p.ops;
        let mut live = vec![false; ops.len()];
        live[ops.len() - 1] = true;
        for i in (0..ops.len()).rev() {
            if !live[i] {
                continue;
            }
            match ops[i] {
                Op::PowI(a, _) | Op::F1(_, a) => live[a as usize] = true,
                Op::F2(_, a, b) => {
                    live[a as usize] = true;
                    live[b as usize] = true;
                }
                _ => {}
            }
        }
        let mut e =
            Expr { ops, params: params.iter().map(|&(_, v)| v).collect(), live, prog: Program::default() };
        e.compile();
        Ok(e)
    }

    fn compile(&mut self) {
        let mut prog = std::mem::take(&mut self.prog);
        prog.compile(&self.ops, &self.live, &self.params, [None; 3], &mut Vec::new());
        self.prog = prog;
    }

    /// Set the value of parameter `i` (its index in the list given to [`Expr::parse`]).
    pub fn set_param(&mut self, i: usize, value: f64) {
        if let Some(p) = self.params.get_mut(i) {
            *p = value;
            self.compile();
        }
    }

    /// Number of tape instructions (after constant folding).
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Never true for a parsed expression.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluate on any [`Scalar`], using `regs` as the register file (resized once, then reused).
    ///
    /// Runs the tape compiled for the current parameters: constants and everything computed
    /// from parameters alone are folded, so only the instructions that depend on x, y or z run.
    pub fn eval_with<T: Scalar>(&self, p: [f64; 3], regs: &mut Vec<T>) -> T {
        let ins = &self.prog.ins;
        if let Some(c) = self.prog.constant {
            return T::cst(c);
        }
        if regs.len() < ins.len() {
            regs.resize(ins.len(), T::cst(0.0));
        }
        let regs = &mut regs[..ins.len()];
        for (k, &i) in ins.iter().enumerate() {
            let (done, rest) = regs.split_at_mut(k);
            rest[0] = exec(i, done, p);
        }
        regs[ins.len() - 1]
    }

    /// The regular grid origin + (i, j, k)·step with `nx` points per row, evaluated one row
    /// (every i at fixed j, k) at a time by [`Grid::values`], with rigorous bounds per row from
    /// [`Grid::bounds`]. The tape is split once for the whole grid: what depends only on y, z
    /// and the parameters runs once per row, on scalars, and what depends on x runs in batches
    /// of [`LANES`] points; the values are the same, bit for bit, as [`Expr::eval`] gives. This
    /// is what meshing spends its time on.
    pub fn grid<'a>(
        &self,
        origin: [f64; 3],
        step: [f64; 3],
        nx: usize,
        batch: &'a mut Batch<f64>,
    ) -> Grid<'a> {
        let Batch { plan, uni, row, slots, .. } = &mut *batch;
        plan.compile(&self.ops, &self.live, &self.params, slots);
        row.resize(nx, 0.0);
        uni.resize(plan.uni.ins.len(), 0.0);
        Grid { origin, step, nx, batch, current: None }
    }

    /// [`Expr::eval_with`] at many points (values, or jets with `T` = [`Jet1`], [`Jet2`]), in
    /// batches of [`LANES`] points: the same numbers, faster.
    pub fn eval_points<T: Scalar>(&self, points: &[[f64; 3]], out: &mut [T], batch: &mut Batch<T>) {
        assert_eq!(points.len(), out.len(), "eval_points: one output per point");
        run_lanes(&self.prog, |v, i| T::var(v as usize, points[i]), out, &mut batch.regs);
    }

    /// The value at `p`.
    pub fn eval(&self, p: [f64; 3], regs: &mut Vec<f64>) -> f64 {
        self.eval_with(p, regs)
    }

    /// Value and exact gradient at `p`.
    pub fn eval_jet1(&self, p: [f64; 3], regs: &mut Vec<Jet1>) -> Jet1 {
        self.eval_with(p, regs)
    }

    /// Value, exact gradient and exact Hessian at `p`.
    pub fn eval_jet2(&self, p: [f64; 3], regs: &mut Vec<Jet2>) -> Jet2 {
        self.eval_with(p, regs)
    }

    /// True when the expression does not depend on `x`, `y` or `z` at all.
    pub fn is_constant(&self) -> bool {
        !self.ops.iter().any(|o| matches!(o, Op::Var(_)))
    }
}

// ---------------------------------------------------------------- tokenizer

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Sym(char),
    End,
}

impl Tok {
    fn describe(&self) -> String {
        match self {
            Tok::Num(v) => format!("number {v}"),
            Tok::Name(n) => format!("name '{n}'"),
            Tok::Sym(c) => format!("'{c}'"),
            Tok::End => "end of expression".into(),
        }
    }
}

#[derive(Clone, Debug)]
struct Token {
    kind: Tok,
    col: usize,
}

fn tokenize(text: &str) -> Result<Vec<Token>, ExprError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let s: String = chars[start..i].iter().collect();
            let v: f64 = s
                .parse()
                .map_err(|_| ExprError { message: format!("malformed number '{s}'"), column: col })?;
            if !v.is_finite() {
                return Err(ExprError { message: format!("number '{s}' is too large"), column: col });
            }
            out.push(Token { kind: Tok::Num(v), col });
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push(Token { kind: Tok::Name(chars[start..i].iter().collect()), col });
        } else if "+-*/^(),".contains(c) {
            out.push(Token { kind: Tok::Sym(c), col });
            i += 1;
        } else {
            return Err(ExprError { message: format!("unexpected character '{c}'"), column: col });
        }
    }
    out.push(Token { kind: Tok::End, col: chars.len() + 1 });
    Ok(out)
}

// ---------------------------------------------------------------- parser

struct Parser<'a> {
    tokens: Vec<Token>,
    pos: usize,
    ops: Vec<Op>,
    params: &'a [(&'a str, f64)],
    depth: usize,
}

/// True when `name` is one of the built-in functions.
pub fn is_function(name: &str) -> bool {
    lookup_func(name).is_some()
}

/// Functions by name, with their arity.
fn lookup_func(name: &str) -> Option<(usize, Result<Func1, Func2>)> {
    use Func1::*;
    use Func2::*;
    let f = match name {
        "sin" => (1, Ok(Sin)),
        "cos" => (1, Ok(Cos)),
        "tan" => (1, Ok(Tan)),
        "asin" => (1, Ok(Asin)),
        "acos" => (1, Ok(Acos)),
        "atan" => (1, Ok(Atan)),
        "sinh" => (1, Ok(Sinh)),
        "cosh" => (1, Ok(Cosh)),
        "tanh" => (1, Ok(Tanh)),
        "exp" => (1, Ok(Exp)),
        "ln" => (1, Ok(Ln)),
        "log10" => (1, Ok(Log10)),
        "sqrt" => (1, Ok(Sqrt)),
        "abs" => (1, Ok(Abs)),
        "atan2" => (2, Err(Atan2)),
        "min" => (2, Err(Min)),
        "max" => (2, Err(Max)),
        "pow" => (2, Err(Pow)),
        _ => return None,
    };
    Some(f)
}

impl Parser<'_> {
    fn peek(&self) -> &Token {
        &self.tokens[self.pos]
    }

    fn next(&mut self) -> Token {
        let t = self.tokens[self.pos].clone();
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }

    fn is_sym(&self, c: char) -> bool {
        self.peek().kind == Tok::Sym(c)
    }

    fn expect(&mut self, c: char) -> Result<(), ExprError> {
        if self.is_sym(c) {
            self.next();
            Ok(())
        } else {
            Err(ExprError { message: format!("expected '{c}'"), column: self.peek().col })
        }
    }

    fn enter(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ExprError {
                message: format!("expression nests deeper than the limit of {MAX_DEPTH}"),
                column: self.peek().col,
            });
        }
        Ok(())
    }

    fn konst(&self, i: u32) -> Option<f64> {
        match self.ops[i as usize] {
            Op::Const(c) => Some(c),
            _ => None,
        }
    }

    /// Push an op, folding it to a constant when all operands are constants.
    fn push(&mut self, op: Op) -> u32 {
        let folded = match op {
            Op::F1(f, a) => self.konst(a).map(|x| d_func1(f, x).0),
            Op::F2(f, a, b) => match (self.konst(a), self.konst(b)) {
                (Some(x), Some(y)) => Some(d_func2(f, x, y).0),
                _ => None,
            },
            Op::PowI(a, n) => self.konst(a).map(|x| ipow(x, n)),
            _ => None,
        };
        let op = match folded {
            Some(v) => {
                // Folding consumed the operands only if they are the last ops; keep it simple:
                // the dead constants stay on the tape (they cost one copy each).
                Op::Const(v)
            }
            None => op,
        };
        self.ops.push(op);
        (self.ops.len() - 1) as u32
    }

    fn expr(&mut self) -> Result<u32, ExprError> {
        self.enter()?;
        let mut a = self.term()?;
        loop {
            let f = if self.is_sym('+') {
                Func2::Add
            } else if self.is_sym('-') {
                Func2::Sub
            } else {
                break;
            };
            self.next();
            let b = self.term()?;
            a = self.push(Op::F2(f, a, b));
        }
        self.depth -= 1;
        Ok(a)
    }

    fn term(&mut self) -> Result<u32, ExprError> {
        let mut a = self.unary()?;
        loop {
            let f = if self.is_sym('*') {
                Func2::Mul
            } else if self.is_sym('/') {
                Func2::Div
            } else {
                break;
            };
            self.next();
            let b = self.unary()?;
            a = self.push(Op::F2(f, a, b));
        }
        Ok(a)
    }

    fn unary(&mut self) -> Result<u32, ExprError> {
        self.enter()?;
        let r = if self.is_sym('-') {
            self.next();
            let a = self.unary()?;
            self.push(Op::F1(Func1::Neg, a))
        } else if self.is_sym('+') {
            self.next();
            self.unary()?
        } else {
            self.power()?
        };
        self.depth -= 1;
        Ok(r)
    }

    fn power(&mut self) -> Result<u32, ExprError> {
        let a = self.atom()?;
        if !self.is_sym('^') {
            return Ok(a);
        }
        self.next();
        let b = self.unary()?;
        Ok(self.make_pow(a, b))
    }

    fn make_pow(&mut self, a: u32, b: u32) -> u32 {
        match self.konst(b) {
            Some(n) if n.fract() == 0.0 && n.abs() <= 1024.0 => self.push(Op::PowI(a, n as i32)),
            _ => self.push(Op::F2(Func2::Pow, a, b)),
        }
    }

    fn atom(&mut self) -> Result<u32, ExprError> {
        let t = self.next();
        match t.kind {
            Tok::Num(v) => Ok(self.push(Op::Const(v))),
            Tok::Sym('(') => {
                let a = self.expr()?;
                self.expect(')')?;
                Ok(a)
            }
            Tok::Name(name) => {
                if self.is_sym('(') {
                    let Some((arity, f)) = lookup_func(&name) else {
                        return Err(ExprError {
                            message: format!("unknown function '{name}'"),
                            column: t.col,
                        });
                    };
                    self.next();
                    let mut args = Vec::with_capacity(2);
                    args.push(self.expr()?);
                    while self.is_sym(',') {
                        self.next();
                        args.push(self.expr()?);
                    }
                    if args.len() != arity {
                        return Err(ExprError {
                            message: format!(
                                "function '{name}' takes {arity} argument{}, got {}",
                                if arity == 1 { "" } else { "s" },
                                args.len()
                            ),
                            column: t.col,
                        });
                    }
                    self.expect(')')?;
                    Ok(match f {
                        Ok(f1) => self.push(Op::F1(f1, args[0])),
                        Err(Func2::Pow) => self.make_pow(args[0], args[1]),
                        Err(f2) => self.push(Op::F2(f2, args[0], args[1])),
                    })
                } else {
                    match name.as_str() {
                        "x" => Ok(self.push(Op::Var(0))),
                        "y" => Ok(self.push(Op::Var(1))),
                        "z" => Ok(self.push(Op::Var(2))),
                        "pi" => Ok(self.push(Op::Const(std::f64::consts::PI))),
                        "e" => Ok(self.push(Op::Const(std::f64::consts::E))),
                        _ => {
                            if let Some(i) = self.params.iter().position(|(n, _)| *n == name) {
                                Ok(self.push(Op::Param(i as u16)))
                            } else if lookup_func(&name).is_some() {
                                Err(ExprError {
                                    message: format!("function '{name}' needs '(' after it"),
                                    column: t.col + name.chars().count(),
                                })
                            } else {
                                Err(ExprError {
                                    message: format!(
                                        "unknown variable '{name}' (declare it under \"params\")"
                                    ),
                                    column: 0,
                                })
                            }
                        }
                    }
                }
            }
            Tok::End => Err(ExprError { message: "unexpected end of expression".into(), column: t.col }),
            Tok::Sym(c) => Err(ExprError { message: format!("unexpected '{c}'"), column: t.col }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn val(s: &str, p: [f64; 3]) -> f64 {
        Expr::parse(s, &[("r", 2.0)]).unwrap().eval(p, &mut Vec::new())
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(val("-x^2", [3.0, 0.0, 0.0]), -9.0);
        assert_eq!(val("2^3^2", [0.0; 3]), 512.0);
        assert_eq!(val("1 - 2 - 3", [0.0; 3]), -4.0);
        assert_eq!(val("8 / 4 / 2", [0.0; 3]), 1.0);
        assert_eq!(val("2 * 3 + 4 * 5", [0.0; 3]), 26.0);
        assert_eq!(val("2^-1", [0.0; 3]), 0.5);
        assert_eq!(val("(1 + 2) * 3", [0.0; 3]), 9.0);
        assert!((val("r^2 + pi - pi + e - e", [0.0; 3]) - 4.0).abs() < 1e-15);
        assert_eq!(val("1e-3 * 1000 + .5 + 2.5E1", [0.0; 3]), 26.5);
        assert_eq!(val("atan2(y, x)", [0.0, 1.0, 0.0]), std::f64::consts::FRAC_PI_2);
        assert_eq!(val("min(x, y) + max(x, z) + pow(2, 10)", [1.0, 2.0, 3.0]), 1024.0 + 4.0);
    }

    #[test]
    fn error_messages_name_the_column() {
        let e = Expr::parse("x+sinn(x)", &[]).unwrap_err();
        assert_eq!(e.to_string(), "unknown function 'sinn' at column 3");
        let e = Expr::parse("sin(x + (y)", &[]).unwrap_err();
        assert_eq!(e.to_string(), "expected ')' at column 12");
        let e = Expr::parse("x + w", &[]).unwrap_err();
        assert_eq!(e.to_string(), "unknown variable 'w' (declare it under \"params\")");
        assert_eq!(
            Expr::parse("x +", &[]).unwrap_err().to_string(),
            "unexpected end of expression at column 4"
        );
        assert_eq!(
            Expr::parse("x $ y", &[]).unwrap_err().to_string(),
            "unexpected character '$' at column 3"
        );
        assert_eq!(Expr::parse("   ", &[]).unwrap_err().to_string(), "empty expression");
        assert!(Expr::parse("atan2(x)", &[]).unwrap_err().message.contains("takes 2 arguments, got 1"));
        assert!(Expr::parse("x y", &[]).unwrap_err().to_string().contains("unexpected name 'y' at column 3"));
    }

    #[test]
    fn limits_are_enforced() {
        let long = "x+".repeat(1000) + "x";
        assert!(Expr::parse(&long, &[]).unwrap_err().message.contains("limit is 2000"));
        let deep = "(".repeat(100) + "x" + &")".repeat(100);
        assert!(Expr::parse(&deep, &[]).unwrap_err().message.contains("deeper than the limit"));
        let minus = "-".repeat(200) + "x";
        assert!(Expr::parse(&minus, &[]).is_err());
    }

    /// Gradient and Hessian against central finite differences of the value, for every function.
    #[test]
    fn derivatives_match_finite_differences() {
        let cases = [
            "x^2*y + sin(x*z) - cos(y)^3",
            "tan(0.3*x) + asin(0.2*y) + acos(0.3*z) + atan(x*y)",
            "sinh(x) * cosh(y) + tanh(z*x) + exp(x - y)",
            "ln(2 + x^2) + log10(3 + y*z) + sqrt(4 + x*y*z) + abs(x - 5)",
            "atan2(y + 0.1, x + 2) + x / (3 + y^2) + pow(1.5 + x^2, 0.7 + z)",
            "x^-2 + y^3 * z^(1/2 + 1/2) - (x*y)^2 + max(x, 2*y) + min(z, -x)",
            "r * x^2 + y^2 - z^2/r",
        ];
        let p = [0.37, -0.61, 0.83];
        for s in cases {
            let ex = Expr::parse(s, &[("r", 1.7)]).unwrap();
            let j = ex.eval_jet2(p, &mut Vec::new());
            let f = |q: [f64; 3]| ex.eval(q, &mut Vec::new());
            assert!((j.v - f(p)).abs() < 1e-14, "{s}: value");
            let h = 1e-5;
            for i in 0..3 {
                let mut a = p;
                let mut b = p;
                a[i] += h;
                b[i] -= h;
                let fd = (f(a) - f(b)) / (2.0 * h);
                assert!(
                    (j.g[i] - fd).abs() < 1e-8 * (1.0 + fd.abs()),
                    "{s}: d/d{i} wanted {fd} got {}",
                    j.g[i]
                );
                let j1 = ex.eval_jet1(p, &mut Vec::new());
                assert_eq!(j1.g[i], j.g[i], "{s}: Jet1 and Jet2 gradients differ");
            }
            let hm = j.hessian();
            let h = 1e-4;
            for i in 0..3 {
                for k in 0..3 {
                    let mut pp = p;
                    let mut pm = p;
                    let mut mp = p;
                    let mut mm = p;
                    pp[i] += h;
                    pp[k] += h;
                    pm[i] += h;
                    pm[k] -= h;
                    mp[i] -= h;
                    mp[k] += h;
                    mm[i] -= h;
                    mm[k] -= h;
                    let fd = (f(pp) - f(pm) - f(mp) + f(mm)) / (4.0 * h * h);
                    assert!(
                        (hm[i][k] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{s}: d2/d{i}d{k} wanted {fd} got {}",
                        hm[i][k]
                    );
                }
            }
        }
    }

    #[test]
    fn closed_form_derivatives() {
        // g = x^2 + y^2 + z^2 - r^2: gradient 2p, Hessian 2I.
        let ex = Expr::parse("x^2 + y^2 + z^2 - r^2", &[("r", 1.0)]).unwrap();
        let j = ex.eval_jet2([0.8, 0.0, 0.6], &mut Vec::new());
        assert!(j.v.abs() < 1e-15);
        assert_eq!(j.g, [1.6, 0.0, 1.2]);
        assert_eq!(j.h, [2.0, 0.0, 0.0, 2.0, 0.0, 2.0]);
    }

    #[test]
    fn params_can_change_without_reparsing() {
        let mut ex = Expr::parse("x - r", &[("r", 1.0)]).unwrap();
        assert_eq!(ex.eval([3.0, 0.0, 0.0], &mut Vec::new()), 2.0);
        ex.set_param(0, 2.5);
        assert_eq!(ex.eval([3.0, 0.0, 0.0], &mut Vec::new()), 0.5);
        assert!(!ex.is_constant());
        assert!(Expr::parse("r + 1", &[("r", 1.0)]).unwrap().is_constant());
    }

    const BATCH_CASES: [&str; 10] = [
        "(sqrt(x^2 + y^2) - R)^2 + z^2 - r^2",
        "z - 0.3*x - 0.1",
        "x^2*y + sin(x*z) - cos(y)^3 + x^-3 + 2^x",
        "tan(0.3*x) + asin(0.2*y) + acos(0.3*z) + atan(x*y) + sinh(x) * cosh(y) + tanh(z*x)",
        "ln(2 + x^2) + log10(3 + y*z) + sqrt(4 + x*y*z) + abs(x - 5) + exp(x - y)",
        "atan2(y + 0.1, x + 2) + x / (3 + y^2) + pow(1.5 + x^2, 0.7 + z) + 1/x - r/y",
        "max(x, 2*y) + min(z, -x) + min(R, x) + max(y, r) + r - x + (R*r)^2 * y",
        "y^2 + z - R",
        "sqrt(x)",
        "x*y + z*x - y/x + atan2(z, x) + min(y, x) + pow(y + 2, x) + (z - y)^3 * x",
    ];

    /// The grid evaluator gives exactly the single-point values, including NaN outside the
    /// domain, and its bounds hold every value.
    #[test]
    fn grids_match_single_points_bit_for_bit() {
        let mut bounded = 0;
        for s in
            BATCH_CASES.iter().chain(&["x^3 - y*x + z", "-x^2 + 1/(y + 3) - abs(x - z) + max(x, y) - x*x*x"])
        {
            let ex = Expr::parse(s, &[("R", 1.0), ("r", 0.4)]).unwrap();
            let mut batch = Batch::default();
            let (o, st) = ([-1.5, -1.2, -0.75], [3.0 / 150.0, 0.6, 0.5]);
            let mut grid = ex.grid(o, st, 151, &mut batch);
            for k in 0..4 {
                for j in 0..5 {
                    let b = grid.bounds(j, k);
                    let row = grid.values(j, k).to_vec();
                    assert_eq!(row.len(), 151);
                    for (i, v) in row.iter().enumerate() {
                        let p = [o[0] + st[0] * i as f64, o[1] + st[1] * j as f64, o[2] + st[2] * k as f64];
                        let w = ex.eval(p, &mut Vec::new());
                        assert!(
                            v.to_bits() == w.to_bits() || (v.is_nan() && w.is_nan()),
                            "{s} at {p:?}: {v} vs {w}"
                        );
                        if let Some([lo, hi]) = b {
                            assert!(lo <= *v && *v <= hi, "{s} at {p:?}: {v} outside [{lo}, {hi}]");
                        }
                    }
                    bounded += usize::from(b.is_some());
                }
            }
        }
        assert!(bounded > 100, "bounds were given for {bounded} rows");
    }

    /// The batch evaluator of jets gives the single-point jets.
    #[test]
    fn batches_of_jets_match_single_points() {
        for s in BATCH_CASES {
            let ex = Expr::parse(s, &[("R", 1.0), ("r", 0.4)]).unwrap();
            let pts: Vec<[f64; 3]> = (0..150)
                .map(|i| [0.37 + 0.01 * i as f64, -0.61 + 0.003 * i as f64, 0.83 - 0.002 * i as f64])
                .collect();
            let mut j1 = vec![Jet1::default(); pts.len()];
            let mut j2 = vec![Jet2::default(); pts.len()];
            ex.eval_points(&pts, &mut j1, &mut Batch::default());
            ex.eval_points(&pts, &mut j2, &mut Batch::default());
            let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
            for (i, p) in pts.iter().enumerate() {
                let a = ex.eval_jet1(*p, &mut Vec::new());
                let b = ex.eval_jet2(*p, &mut Vec::new());
                assert!(same(a.v, j1[i].v) && (0..3).all(|k| same(a.g[k], j1[i].g[k])), "{s}: jet1 at {i}");
                assert!(same(b.v, j2[i].v) && (0..6).all(|k| same(b.h[k], j2[i].h[k])), "{s}: jet2 at {i}");
            }
        }
    }

    /// Changing a parameter recompiles: the folded constants follow.
    #[test]
    fn folded_parameters_follow_set_param() {
        let mut ex = Expr::parse("x + r^2 + sin(r)", &[("r", 1.0)]).unwrap();
        ex.set_param(0, 2.0);
        assert_eq!(ex.eval([1.0, 0.0, 0.0], &mut Vec::new()), 1.0 + 4.0 + 2f64.sin());
        let mut batch = Batch::default();
        let mut grid = ex.grid([0.0; 3], [1.0; 3], 3, &mut batch);
        assert_eq!(grid.values(0, 0), [0.0, 1.0, 2.0].map(|x| x + 4.0 + 2f64.sin()));
    }

    #[test]
    fn constants_are_folded() {
        let ex = Expr::parse("x * (2 * 3 + sin(0))", &[]).unwrap();
        assert_eq!(ex.eval([1.0, 0.0, 0.0], &mut Vec::new()), 6.0);
    }
}
