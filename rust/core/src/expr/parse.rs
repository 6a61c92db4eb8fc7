//! Tokenizer and recursive-descent parser: text to a tape of [`Op`]s (grammar in the
//! [module docs](super)). Errors name the 1-based column of the offending token. Constant
//! sub-expressions are folded while parsing ([`fold`]), so the tape holds only ops that
//! contribute to the result.

use super::compile::{fold, Op};
use super::jet::{Func1, Func2};
use super::{ExprError, MAX_DEPTH, MAX_EXPR_LEN};

/// Parse `text` into a tape whose last op is the result. `params` lists the parameter names
/// the text may use (their values are not read here).
pub(super) fn parse(text: &str, params: &[(&str, f64)]) -> Result<Vec<Op>, ExprError> {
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
    Ok(p.ops)
}

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Sym(char),
    End,
}

impl Tok {
    /// How an error message names it.
    fn describe(&self) -> String {
        match self {
            Tok::Num(v) => format!("number {v}"),
            Tok::Name(n) => format!("name '{n}'"),
            Tok::Sym(c) => format!("'{c}'"),
            Tok::End => "end of expression".into(),
        }
    }
}

/// A token and its 1-based column.
#[derive(Clone, Debug)]
struct Token {
    kind: Tok,
    col: usize,
}

/// The tokens of `text`, ending with [`Tok::End`] one column past the last character.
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

/// Recursive descent over the tokens, one method per rule of the grammar; `ops` is the tape
/// written so far, `depth` the current nesting (at most [`MAX_DEPTH`]).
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

    /// Push an op and return its index. When its operands are all constants, their value
    /// ([`fold`]) replaces the op and its operands: a constant operand is a single op (by
    /// induction), and the operands of an op are the last ones pushed.
    fn push(&mut self, op: Op) -> u32 {
        let op = match fold(op, |i| self.konst(i)) {
            Some(v) => {
                let operands = match op {
                    Op::PowI(a, _) | Op::F1(_, a) => Some((a, 1)),
                    Op::F2(_, a, _) => Some((a, 2)),
                    Op::Const(_) | Op::Var(_) | Op::Param(_) => None,
                };
                if let Some((first, count)) = operands {
                    debug_assert_eq!(self.ops.len() - first as usize, count, "operands are the last ops");
                    self.ops.truncate(first as usize);
                }
                Op::Const(v)
            }
            None => op,
        };
        self.ops.push(op);
        (self.ops.len() - 1) as u32
    }

    /// A left-associative chain `operand (op operand)*`, `op` one of the symbols of `ops`.
    fn chain(
        &mut self,
        ops: [(char, Func2); 2],
        operand: fn(&mut Self) -> Result<u32, ExprError>,
    ) -> Result<u32, ExprError> {
        let mut a = operand(self)?;
        while let Some(&(_, f)) = ops.iter().find(|(c, _)| self.is_sym(*c)) {
            self.next();
            let b = operand(self)?;
            a = self.push(Op::F2(f, a, b));
        }
        Ok(a)
    }

    fn expr(&mut self) -> Result<u32, ExprError> {
        self.enter()?;
        let a = self.chain([('+', Func2::Add), ('-', Func2::Sub)], Self::term)?;
        self.depth -= 1;
        Ok(a)
    }

    fn term(&mut self) -> Result<u32, ExprError> {
        self.chain([('*', Func2::Mul), ('/', Func2::Div)], Self::unary)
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
            Some(n) if n.fract() == 0.0 && n.abs() <= 1024.0 => {
                // The exponent (a single op, the last one) becomes part of the instruction.
                self.ops.truncate(b as usize);
                self.push(Op::PowI(a, n as i32))
            }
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
