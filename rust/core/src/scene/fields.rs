//! Reading the fields of the scene file: the JSON helpers shared by every part of the parser
//! (`mod.rs`, `speed_field.rs`, `limits_field.rs`, `arm.rs`). Each returns an [`Error`] that
//! carries the field's path as data ([`Error::at`]); the message says what was expected and what
//! was found.
//!
//! Found values are rendered in one of two ways, kept because tests pin both: [`short`] (the JSON
//! text, clipped to 40 characters: `[0,0]`) for the top-level fields, [`show`] (items spaced and
//! clipped: `[1, -2, 0.3]`) for the `arm` object.

use crate::Error;
use glam::DVec3;
use serde_json::{Map, Value};

/// "a number", "an array", …: the kind of a JSON value.
pub(crate) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// The JSON text of `v`, clipped to 40 characters (then "…").
pub(crate) fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s
    }
}

/// A short one-line rendering of `v`: arrays with ", " between at most 8 items and 3 levels deep,
/// objects as their key count, strings clipped to 40 characters, the whole to 120.
pub(crate) fn show(v: &Value) -> String {
    fn go(v: &Value, depth: usize) -> String {
        match v {
            Value::Array(a) if depth < 3 => {
                let items: Vec<String> = a.iter().take(8).map(|x| go(x, depth + 1)).collect();
                format!("[{}{}]", items.join(", "), if a.len() > 8 { ", …" } else { "" })
            }
            Value::Array(_) => "[…]".into(),
            Value::Object(m) => format!("an object with {} keys", m.len()),
            Value::String(s) => format!("{:?}", clip(s, 40)),
            other => other.to_string(),
        }
    }
    clip(&go(v, 0), 120)
}

/// The first `n` characters of `s`, then "…" if there were more.
pub(crate) fn clip(s: &str, n: usize) -> String {
    match s.char_indices().nth(n) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}

/// A finite number.
pub(crate) fn number(v: &Value, field: &str) -> Result<f64, Error> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(Error::at(field, format!("expected a number, got {}", short(v)))),
    }
}

/// An array of numbers (any length), or `None`.
pub(crate) fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(Value::as_f64).collect()
}

/// `[x, y, z]` of finite numbers; the message names the coordinate's problem (`start`, `bounds`).
pub(crate) fn vec3(v: &Value, field: &str) -> Result<DVec3, Error> {
    let a = v.as_array().filter(|a| a.len() == 3);
    let Some(a) = a else {
        return Err(Error::at(field, format!("expected [x, y, z], got {}", short(v))));
    };
    Ok(DVec3::new(number(&a[0], field)?, number(&a[1], field)?, number(&a[2], field)?))
}

/// `[x, y, z]` of finite numbers, with the `arm` object's wording: any problem is
/// "expected 3 finite numbers [x, y, z], got …" ([`show`]).
pub(crate) fn point3(v: &Value, field: &str) -> Result<DVec3, Error> {
    match numbers(v).as_deref() {
        Some(&[x, y, z]) if x.is_finite() && y.is_finite() && z.is_finite() => Ok(DVec3::new(x, y, z)),
        _ => Err(Error::at(field, format!("expected 3 finite numbers [x, y, z], got {}", show(v)))),
    }
}

/// A JSON object ("expected an object, got an array" otherwise).
pub(crate) fn object<'a>(v: &'a Value, field: &str) -> Result<&'a Map<String, Value>, Error> {
    v.as_object().ok_or_else(|| Error::at(field, format!("expected an object, got {}", type_name(v))))
}

/// Every key of `m` is in `allowed`; the first that is not is an error at `field`, with a
/// "did you mean '…'?" hint when an allowed key is within edit distance 2 ([`close`]).
pub(crate) fn check_keys(m: &Map<String, Value>, field: &str, allowed: &[&str]) -> Result<(), Error> {
    for k in m.keys() {
        if !allowed.contains(&k.as_str()) {
            let mut msg = format!("unknown key '{}'", k.chars().take(40).collect::<String>());
            if let Some(best) = allowed.iter().find(|a| close(a, k)) {
                msg += &format!(" (did you mean '{best}'?)");
            }
            return Err(Error::at(field, msg));
        }
    }
    Ok(())
}

/// Edit distance ≤ 2 between short keys, for "did you mean" hints.
pub(crate) fn close(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    if a.len().abs_diff(b.len()) > 2 || b.len() > 40 {
        return false;
    }
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let sub = prev[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            cur[j] = sub.min(prev[j] + 1).min(cur[j - 1] + 1);
        }
        prev = cur;
    }
    prev[b.len()] <= 2
}

/// An expression's text (`surfaces.g`, `surfaces.q`). Its length limit
/// ([`crate::expr::MAX_EXPR_LEN`]) and grammar are checked once, when it is compiled at the end
/// of parsing ([`crate::Scene::curve`]).
pub(crate) fn expr_text(v: Option<&Value>, field: &str) -> Result<String, Error> {
    match v {
        None => Err(Error::at(field, "missing (an expression in x, y, z is required)")),
        Some(Value::String(s)) => Ok(s.clone()),
        Some(v) => Err(Error::at(field, format!("expected a string, got {}", type_name(v)))),
    }
}
