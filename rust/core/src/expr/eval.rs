//! Evaluation at one point: the compiled program run instruction by instruction on any
//! [`Scalar`], with a caller-owned register file so that nothing is allocated after the first
//! call.

use super::compile::Ins;
use super::jet::{apply1, apply2, apply2c, apply2c_rev, apply_powi, Jet1, Jet2, Scalar};
use super::Expr;

/// One instruction on scalars; `regs` holds the earlier instructions' results.
#[inline(always)]
pub(super) fn exec<T: Scalar>(ins: Ins, regs: &[T], p: [f64; 3]) -> T {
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

impl Expr {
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
}
