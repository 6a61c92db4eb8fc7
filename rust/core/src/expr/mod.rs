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
//! write our own because:
//! - errors must name the column of the offending token (`unknown function 'sinn' at column 3`),
//!   which neither crate reports;
//! - meshing needs a value-only path and sampling a gradient-only path on the *same* compiled
//!   tape, evaluated without allocation: one generic evaluator over [`Scalar`] gives all three
//!   (value, gradient, gradient + Hessian) from one tape;
//! - num-dual pulls in nalgebra, which costs wasm size the page budget cannot afford.
//!
//! The derivatives are exact (to rounding): every operation applies the chain rule to second
//! order. Tests compare them with closed forms and with finite differences.
//!
//! # Layout
//! One concept per file:
//! - `parse`: tokenizer and parser, text to a tape of [`Op`]s;
//! - `compile`: the tape, constant folding (one folder, used by the parser and the compiler)
//!   and the compiler from tape to program, for points and for grid rows;
//! - `jet`: the numbers a program runs on ([`Scalar`]: `f64`, [`Jet1`], [`Jet2`]) and the
//!   built-in functions with their first and second derivatives;
//! - `eval`: evaluation at one point;
//! - `batch`: evaluation of grid rows and lists of points, [`LANES`] at a time;
//! - `interval`: interval bounds of a grid row, for the rows a mesher may skip;
//! - `tests`.

mod batch;
mod compile;
mod eval;
mod interval;
mod jet;
mod parse;
#[cfg(test)]
mod tests;

use std::fmt;

pub use batch::{Batch, Grid, LANES};
pub use compile::Op;
use compile::Program;
pub use jet::{Func1, Func2, Jet1, Jet2, Scalar};
pub use parse::is_function;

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

/// A compiled expression: a tape of [`Op`]s, the result being the last one.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// The tape as parsed: constant sub-expressions folded, every op used by a later one.
    ops: Vec<Op>,
    params: Vec<f64>,
    /// The tape compiled for the current parameter values: what [`Expr::eval_with`] runs.
    prog: Program,
}

impl Expr {
    /// Parse `text`. `params` lists the parameter names the text may use, with their values.
    pub fn parse(text: &str, params: &[(&str, f64)]) -> Result<Expr, ExprError> {
        let ops = parse::parse(text, params)?;
        let mut e = Expr { ops, params: params.iter().map(|&(_, v)| v).collect(), prog: Program::default() };
        e.compile();
        Ok(e)
    }

    fn compile(&mut self) {
        let mut prog = std::mem::take(&mut self.prog);
        prog.compile(&self.ops, &self.params, &mut Vec::new());
        self.prog = prog;
    }

    /// Set the value of parameter `i` (its index in the list given to [`Expr::parse`]).
    pub fn set_param(&mut self, i: usize, value: f64) {
        if let Some(p) = self.params.get_mut(i) {
            *p = value;
            self.compile();
        }
    }

    /// Number of ops on the tape, after constant folding: a sub-expression of numbers alone is
    /// one op. Parameters stay on the tape (they can change); the program that runs per point
    /// also folds them, so it may hold fewer instructions.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Never true for a parsed expression.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// True when the expression does not depend on `x`, `y` or `z` at all.
    pub fn is_constant(&self) -> bool {
        !self.ops.iter().any(|o| matches!(o, Op::Var(_)))
    }
}
