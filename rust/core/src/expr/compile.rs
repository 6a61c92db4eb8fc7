//! The tape and its compiler.
//!
//! The parser writes a tape of [`Op`]s: numbers folded, parameters kept by name, so that they
//! can change without reparsing. Before evaluation the tape is compiled for the current
//! parameter values into a [`Program`] of [`Ins`]s: parameters, and everything computed from
//! constants alone, are folded into the instructions that use them, so that only what depends
//! on x, y or z runs per point. One compiler, [`split`], does this both for points (every
//! variable varies) and for grid rows (`batch::RowPlan`: x varies, while y and z are fixed per
//! row and what depends on them alone runs once per row).
//!
//! Constants are folded in one place, [`fold`], called by the parser and by the compiler: an
//! op whose operands are all known is evaluated on `f64` by the functions that evaluate the
//! tape (`jet::apply1`, `apply2`, `apply_powi`), so a folded constant is the value evaluation
//! would have computed, bit for bit.

use super::jet::{apply1, apply2, apply_powi, Func1, Func2};

/// One instruction of the tape. Operands are indices of earlier instructions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Const(f64),
    /// Variable 0, 1, 2 = x, y, z.
    Var(u8),
    /// A named parameter, by its index in the list given to [`Expr::parse`](super::Expr::parse).
    Param(u16),
    /// `a ^ n` with an integer constant `n`: evaluated by `powi`, exact for negative bases.
    PowI(u32, i32),
    F1(Func1, u32),
    F2(Func2, u32, u32),
}

/// The value of `op` when it is known without a point: a number, or a function whose operands
/// are all known (`known(i)`: the value of operand `i`, if known). `None` for variables,
/// parameters (the compiler knows their values, the parser does not) and anything computed
/// from them. The only constant folder: used by the parser and by [`split`].
pub(super) fn fold(op: Op, known: impl Fn(u32) -> Option<f64>) -> Option<f64> {
    match op {
        Op::Const(c) => Some(c),
        Op::Var(_) | Op::Param(_) => None,
        Op::PowI(a, n) => Some(apply_powi(known(a)?, n)),
        Op::F1(f, a) => Some(apply1(f, known(a)?)),
        Op::F2(f, a, b) => Some(apply2(f, known(a)?, known(b)?)),
    }
}

/// One instruction of a [`Program`]: like [`Op`], but constants (numbers, parameters, and
/// everything computed from them alone) are folded into the instructions that use them.
/// Operands are indices of earlier instructions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Ins {
    Var(u8),
    PowI(u32, i32),
    F1(Func1, u32),
    F2(Func2, u32, u32),
    /// `f(a, c)` with a constant second argument.
    F2C(Func2, u32, f64),
    /// `f(c, b)` with a constant first argument.
    FC2(Func2, f64, u32),
}

/// The tape specialised for given parameter values: only the instructions that depend on a
/// variable remain. Evaluates to exactly what the tape gives, bit for bit, except for the sign
/// of zero derivatives.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Program {
    pub(super) ins: Vec<Ins>,
    /// The value when no variable is used (then `ins` is empty).
    pub(super) constant: Option<f64>,
}

/// Where the value of an op of the tape lives while compiling: a constant, a register of the
/// lanes (or of the point program), or a register of a row's uniform part.
#[derive(Clone, Copy, Debug)]
pub(super) enum Slot {
    C(f64),
    R(u32),
    U(u32),
}

impl Default for Slot {
    /// Before anything is compiled: no value.
    fn default() -> Self {
        Slot::C(f64::NAN)
    }
}

impl Program {
    /// Compile `ops` for the parameter values `params`. `slots` is scratch.
    pub(super) fn compile(&mut self, ops: &[Op], params: &[f64], slots: &mut Vec<Slot>) {
        // No variable is uniform, so nothing goes to the uniform part (and nothing allocates).
        let (mut uni, mut patches) = (Vec::new(), Vec::new());
        let result = split(ops, params, [false; 3], &mut uni, &mut self.ins, &mut patches, slots);
        self.constant = match result {
            Slot::C(c) => Some(c),
            Slot::R(_) | Slot::U(_) => None,
        };
        if self.constant.is_some() {
            self.ins.clear();
        }
    }
}

/// Compile `ops` for the parameter values `params`, folding constants ([`fold`]). An
/// instruction that depends on a variable `v` with `uniform[v] == false` goes to `lanes`; one
/// that depends only on variables with `uniform[v] == true` goes to `uni`. A `lanes`
/// instruction that takes an operand from `uni` holds it as the constant of an `F2C` or `FC2`
/// (0 here), to be written in once `uni` is evaluated: `patches` lists (instruction of `lanes`,
/// register of `uni`). Returns where the result lives. `slots` is scratch.
pub(super) fn split(
    ops: &[Op],
    params: &[f64],
    uniform: [bool; 3],
    uni: &mut Vec<Ins>,
    lanes: &mut Vec<Ins>,
    patches: &mut Vec<(u32, u32)>,
    slots: &mut Vec<Slot>,
) -> Slot {
    uni.clear();
    lanes.clear();
    patches.clear();
    slots.clear();
    let push = |list: &mut Vec<Ins>, ins: Ins| {
        list.push(ins);
        list.len() as u32 - 1
    };
    for &op in ops.iter() {
        let slot = |i: u32| slots[i as usize];
        let known = |i: u32| match slots[i as usize] {
            Slot::C(c) => Some(c),
            Slot::R(_) | Slot::U(_) => None,
        };
        let s = match op {
            Op::Param(i) => Slot::C(params[i as usize]),
            Op::Var(v) if uniform[v as usize] => Slot::U(push(uni, Ins::Var(v))),
            Op::Var(v) => Slot::R(push(lanes, Ins::Var(v))),
            _ => match fold(op, known) {
                Some(c) => Slot::C(c),
                // Not folded: an operand depends on a variable.
                None => match op {
                    Op::PowI(a, n) => match slot(a) {
                        Slot::U(u) => Slot::U(push(uni, Ins::PowI(u, n))),
                        Slot::R(r) => Slot::R(push(lanes, Ins::PowI(r, n))),
                        Slot::C(_) => unreachable!("a constant operand is folded"),
                    },
                    Op::F1(f, a) => match slot(a) {
                        Slot::U(u) => Slot::U(push(uni, Ins::F1(f, u))),
                        Slot::R(r) => Slot::R(push(lanes, Ins::F1(f, r))),
                        Slot::C(_) => unreachable!("a constant operand is folded"),
                    },
                    Op::F2(f, a, b) => match (slot(a), slot(b)) {
                        (Slot::U(u), Slot::C(c)) => Slot::U(push(uni, Ins::F2C(f, u, c))),
                        (Slot::C(c), Slot::U(u)) => Slot::U(push(uni, constant_first(f, c, u))),
                        (Slot::U(u), Slot::U(w)) => Slot::U(push(uni, Ins::F2(f, u, w))),
                        (Slot::R(r), Slot::C(c)) => Slot::R(push(lanes, Ins::F2C(f, r, c))),
                        (Slot::C(c), Slot::R(r)) => Slot::R(push(lanes, constant_first(f, c, r))),
                        (Slot::R(r), Slot::R(w)) => Slot::R(push(lanes, Ins::F2(f, r, w))),
                        (Slot::R(r), Slot::U(u)) => {
                            let i = push(lanes, Ins::F2C(f, r, 0.0));
                            patches.push((i, u));
                            Slot::R(i)
                        }
                        (Slot::U(u), Slot::R(r)) => {
                            let i = push(lanes, constant_first(f, 0.0, r));
                            patches.push((i, u));
                            Slot::R(i)
                        }
                        (Slot::C(_), Slot::C(_)) => unreachable!("constant operands are folded"),
                    },
                    Op::Const(_) | Op::Var(_) | Op::Param(_) => unreachable!("handled above"),
                },
            },
        };
        slots.push(s);
    }
    slots.last().copied().unwrap_or_default()
}

/// The instruction for `f(c, r)`: `c + r` and `c·r` are turned around (IEEE addition and
/// multiplication commute exactly, derivatives included), so that fewer kinds of instruction
/// occur.
fn constant_first(f: Func2, c: f64, r: u32) -> Ins {
    match f {
        Func2::Add | Func2::Mul => Ins::F2C(f, r, c),
        _ => Ins::FC2(f, c, r),
    }
}
