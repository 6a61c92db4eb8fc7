//! An implicit surface f(x, y, z) = 0 given by a compiled [`Expr`](crate::expr::Expr), with
//! scratch registers so that evaluation never allocates after the first call.

use crate::expr::{Expr, ExprError, Jet1, Jet2};
use glam::{DMat3, DVec3};
use std::cell::RefCell;

/// Work done on surfaces, counted by whoever does it and passed down explicitly: compilations of
/// text ([`Surface::parse`], counted by the scene parser, `Scene::from_value_counted`) and
/// Hessian evaluations ([`Surface::jet`], two per curve frame, counted by
/// [`crate::curve::Curve::frame_counted`]). The pipeline passes one through the solve
/// (`Scene::solve_counted`: the sampler, its marches, the display trace) for its statistics
/// ([`crate::solve::SolveStats`]); the tests read the same counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EvalCounts {
    pub compiles: u64,
    pub hessians: u64,
}

impl EvalCounts {
    /// Add `other`'s counts to these.
    pub fn add(&mut self, other: EvalCounts) {
        self.compiles += other.compiles;
        self.hessians += other.hessians;
    }
}

/// Value, gradient and Hessian of a surface function at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    /// f(p)
    pub value: f64,
    /// ∇f(p) (the paper's G1 or Q1)
    pub grad: DVec3,
    /// The Hessian (the paper's G2 or Q2); symmetric.
    pub hess: DMat3,
}

/// An implicit surface f = 0.
#[derive(Debug)]
pub struct Surface {
    expr: Expr,
    r0: RefCell<Vec<f64>>,
    r1: RefCell<Vec<Jet1>>,
    r2: RefCell<Vec<Jet2>>,
}

impl Clone for Surface {
    fn clone(&self) -> Self {
        Surface::new(self.expr.clone())
    }
}

impl Surface {
    /// Wrap a compiled expression.
    pub fn new(expr: Expr) -> Surface {
        let n = expr.len();
        Surface {
            expr,
            r0: RefCell::new(Vec::with_capacity(n)),
            r1: RefCell::new(Vec::with_capacity(n)),
            r2: RefCell::new(Vec::with_capacity(n)),
        }
    }

    /// Parse `text` with the given parameters: one compilation.
    pub fn parse(text: &str, params: &[(&str, f64)]) -> Result<Surface, ExprError> {
        Ok(Surface::new(Expr::parse(text, params)?))
    }

    /// The compiled expression.
    pub fn expr(&self) -> &Expr {
        &self.expr
    }

    /// Set parameter `i` without reparsing.
    pub fn set_param(&mut self, i: usize, value: f64) {
        self.expr.set_param(i, value);
    }

    /// f(p).
    #[inline]
    pub fn value(&self, p: DVec3) -> f64 {
        self.expr.eval(p.to_array(), &mut self.r0.borrow_mut())
    }

    /// f(p) and ∇f(p).
    #[inline]
    pub fn grad(&self, p: DVec3) -> (f64, DVec3) {
        let j = self.expr.eval_jet1(p.to_array(), &mut self.r1.borrow_mut());
        (j.v, DVec3::from_array(j.g))
    }

    /// f(p), ∇f(p) and the Hessian of f at p: one Hessian evaluation.
    #[inline]
    pub fn jet(&self, p: DVec3) -> Jet {
        let j = self.expr.eval_jet2(p.to_array(), &mut self.r2.borrow_mut());
        let h = j.hessian();
        Jet {
            value: j.v,
            grad: DVec3::from_array(j.g),
            hess: DMat3::from_cols_array_2d(&h), // symmetric, so rows = columns
        }
    }
}
