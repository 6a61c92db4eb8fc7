//! Evaluation at many points: grid rows for meshing ([`Expr::grid`], [`Grid`]) and lists of
//! points for normals ([`Expr::eval_points`]). The interpreter runs each instruction on up to
//! [`LANES`] points at once, so that decoding is shared and the `f64` lane loops compile to
//! straight (often vectorised) arithmetic. Results are the same, bit for bit, as
//! [`Expr::eval_with`] at each point.

use super::compile::{split, Ins, Op, Program, Slot};
use super::eval::exec;
use super::interval;
use super::jet::{apply1, apply2, apply2c, apply2c_rev, apply_powi, Func1, Func2, Scalar};
use super::Expr;

/// Points per chunk of the batch evaluators: the register file is `LANES` values per
/// instruction (512 bytes for `f64`), small enough to stay in the L1 cache.
pub const LANES: usize = 64;

/// The rarer instructions of the lanes, one lane at a time and not inlined into the lane loops
/// (so that the derivatives of every built-in function are compiled once per [`Scalar`], not
/// once per loop: code size is part of the page's budget).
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
    /// Split `ops` for the parameter values `params`: y and z are uniform ([`split`]).
    fn compile(&mut self, ops: &[Op], params: &[f64], slots: &mut Vec<Slot>) {
        let (uni, lanes) = (&mut self.uni.ins, &mut self.lanes.ins);
        self.result = split(ops, params, [false, true, true], uni, lanes, &mut self.patches, slots);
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

/// Run `prog` on `out.len()` points, up to [`LANES`] at once: each instruction is decoded once
/// per chunk and applied to every lane, so the dispatch cost of the interpreter is shared by
/// the lanes and the lane loops of `f64` compile to straight (often vectorised) arithmetic.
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
        }
        row
    }

    /// Bounds lo ≤ v ≤ hi on every value [`Grid::values`] gives for row (j, k), none of them
    /// NaN, by interval arithmetic over the row's x range. Rigorous for the computed values (see
    /// `expr/interval.rs`); `None` when the expression uses an operation without such
    /// bounds here (anything but + − × ÷, sqrt, |·|, min, max and integer powers) or NaN may
    /// occur.
    pub fn bounds(&mut self, j: usize, k: usize) -> Option<[f64; 2]> {
        self.set_row(j, k);
        let x = [self.origin[0], self.origin[0] + self.step[0] * (self.nx.max(1) - 1) as f64];
        let x = [x[0].min(x[1]), x[0].max(x[1])];
        let Batch { plan, uni, intervals, .. } = &mut *self.batch;
        let r = match plan.result {
            Slot::U(u) => [uni[u as usize]; 2],
            Slot::C(c) => [c; 2],
            Slot::R(_) => interval::bounds(&plan.lanes.ins, x, intervals)?,
        };
        (!r[0].is_nan() && !r[1].is_nan()).then_some(r)
    }
}

impl Expr {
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
        plan.compile(&self.ops, &self.params, slots);
        row.resize(nx, 0.0);
        uni.resize(plan.uni.ins.len(), 0.0);
        Grid { origin, step, nx, batch, current: None }
    }

    /// [`Expr::eval_with`] at many points (values, or jets with `T` = [`Jet1`](super::Jet1),
    /// [`Jet2`](super::Jet2)), in batches of [`LANES`] points: the same numbers, faster.
    pub fn eval_points<T: Scalar>(&self, points: &[[f64; 3]], out: &mut [T], batch: &mut Batch<T>) {
        assert_eq!(points.len(), out.len(), "eval_points: one output per point");
        run_lanes(&self.prog, |v, i| T::var(v as usize, points[i]), out, &mut batch.regs);
    }
}
