//! Reading Rust source for the cycle check: comments and literals blanked out, tokens, the
//! items under `#[cfg(test)]` dropped, and what is left read for its `use` trees, `mod`
//! declarations and paths.

use std::collections::{BTreeMap, BTreeSet};

#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    Ident(String),
    /// `::`
    Sep,
    Punct(char),
}

/// Blank out comments, string and character literals (newlines kept, so lines still count).
fn strip(src: &str) -> Vec<char> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::with_capacity(c.len());
    let blank = |out: &mut Vec<char>, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let prev_ident = i > 0 && ident(c[i - 1]);
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.extend([' ', ' ']);
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.extend([' ', ' ']);
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if !prev_ident && (c[i] == 'r' || (c[i] == 'b' && c.get(i + 1) == Some(&'r'))) && {
            let j = if c[i] == 'b' { i + 2 } else { i + 1 };
            let hashes = c[j..].iter().take_while(|&&h| h == '#').count();
            c.get(j + hashes) == Some(&'"')
        } {
            // A raw string r#"…"#: ends at a quote followed by as many hashes.
            let j = if c[i] == 'b' { i + 2 } else { i + 1 };
            let hashes = c[j..].iter().take_while(|&&h| h == '#').count();
            let mut k = j + hashes + 1;
            while k < c.len()
                && !(c[k] == '"' && c[k + 1..].iter().take(hashes).filter(|&&h| h == '#').count() == hashes)
            {
                k += 1;
            }
            let end = (k + 1 + hashes).min(c.len());
            for &ch in &c[i..end] {
                blank(&mut out, ch);
            }
            i = end;
        } else if c[i] == '"' {
            blank(&mut out, c[i]);
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    blank(&mut out, c[i]);
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            if i < c.len() {
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '\'' && (c.get(i + 1) == Some(&'\\') || c.get(i + 2) == Some(&'\'')) {
            // A character literal ('x', '\n', '\u{..}'); a lifetime ('a) has no closing quote.
            let mut k = i + 1;
            if c[k] == '\\' {
                k += 2;
            }
            while k < c.len() && c[k] != '\'' {
                k += 1;
            }
            for &ch in &c[i..=k.min(c.len() - 1)] {
                blank(&mut out, ch);
            }
            i = k + 1;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

pub fn tokenize(src: &str) -> Vec<(usize, Tok)> {
    let c = strip(src);
    let mut toks = Vec::new();
    let (mut i, mut line) = (0, 1);
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            // A raw identifier r#name is the name.
            toks.push((line, Tok::Ident(word.trim_start_matches("r#").to_string())));
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            toks.push((line, Tok::Sep));
            i += 2;
        } else {
            toks.push((line, Tok::Punct(ch)));
            i += 1;
        }
    }
    remove_test_items(toks)
}

/// Drop every item under `#[cfg(test)]` (its attribute, any further attributes, and the item up
/// to its `;` or its closing brace).
fn remove_test_items(toks: Vec<(usize, Tok)>) -> Vec<(usize, Tok)> {
    let is = |i: usize, want: &[&str]| {
        want.iter().enumerate().all(|(k, w)| match toks.get(i + k).map(|t| &t.1) {
            Some(Tok::Ident(s)) => s == w,
            Some(Tok::Punct(p)) => w.len() == 1 && w.starts_with(*p),
            _ => false,
        })
    };
    let mut out = Vec::with_capacity(toks.len());
    let mut i = 0;
    while i < toks.len() {
        if !is(i, &["#", "[", "cfg", "(", "test", ")", "]"]) {
            out.push(toks[i].clone());
            i += 1;
            continue;
        }
        i += 7;
        let mut depth = 0i32;
        while i < toks.len() {
            match toks[i].1 {
                Tok::Punct('(') | Tok::Punct('[') => depth += 1,
                Tok::Punct(')') | Tok::Punct(']') => depth -= 1,
                Tok::Punct(';') if depth == 0 => break,
                Tok::Punct('{') if depth == 0 => {
                    let mut braces = 0;
                    while i < toks.len() {
                        match toks[i].1 {
                            Tok::Punct('{') => braces += 1,
                            Tok::Punct('}') => braces -= 1,
                            _ => {}
                        }
                        if braces == 0 {
                            break;
                        }
                        i += 1;
                    }
                    break;
                }
                _ => {}
            }
            i += 1;
        }
        i += 1;
    }
    out
}

/// A path as written: its segments (`crate`, `super`, `self` included) and where.
pub struct Written {
    pub segs: Vec<String>,
    pub line: usize,
    pub glob: bool,
}

/// The paths of a `use` tree starting at `toks[i]`; returns the index after it and appends
/// (path, name it binds) pairs.
fn use_tree(
    toks: &[(usize, Tok)],
    mut i: usize,
    prefix: &[String],
    out: &mut Vec<(Written, Option<String>)>,
) -> usize {
    let mut segs = prefix.to_vec();
    let line = toks.get(i).map_or(0, |t| t.0);
    loop {
        match toks.get(i).map(|t| &t.1) {
            Some(Tok::Sep) => i += 1,
            Some(Tok::Ident(s)) if s == "as" => {
                let alias = match toks.get(i + 1).map(|t| &t.1) {
                    Some(Tok::Ident(a)) => Some(a.clone()),
                    _ => None,
                };
                if let Some((_, name)) = out.last_mut() {
                    *name = alias.filter(|a| a != "_");
                }
                return i + 2;
            }
            Some(Tok::Ident(s)) => {
                segs.push(s.clone());
                i += 1;
                if toks.get(i).map(|t| &t.1) != Some(&Tok::Sep) {
                    let (name, path) = if s == "self" {
                        segs.pop();
                        (segs.last().cloned(), segs.clone())
                    } else {
                        (Some(s.clone()), segs.clone())
                    };
                    out.push((Written { segs: path, line, glob: false }, name));
                    if let Some(Tok::Ident(a)) = toks.get(i).map(|t| &t.1) {
                        if a == "as" {
                            continue;
                        }
                    }
                    return i;
                }
            }
            Some(Tok::Punct('*')) => {
                out.push((Written { segs: segs.clone(), line, glob: true }, None));
                return i + 1;
            }
            Some(Tok::Punct('{')) => {
                i += 1;
                while !matches!(toks.get(i).map(|t| &t.1), Some(Tok::Punct('}')) | None) {
                    i = use_tree(toks, i, &segs, out);
                    if toks.get(i).map(|t| &t.1) == Some(&Tok::Punct(',')) {
                        i += 1;
                    }
                }
                return i + 1;
            }
            _ => return i,
        }
    }
}

/// What one file says: its `use` imports (name → path), the modules it declares, and every path.
pub struct Parsed {
    pub imports: BTreeMap<String, Vec<String>>,
    pub children: BTreeSet<String>,
    pub paths: Vec<Written>,
}

pub fn parse(t: &[(usize, Tok)]) -> Parsed {
    let mut p = Parsed { imports: BTreeMap::new(), children: BTreeSet::new(), paths: Vec::new() };
    let mut i = 0;
    while i < t.len() {
        match &t[i].1 {
            Tok::Ident(s) if s == "mod" => {
                if let (Some(Tok::Ident(name)), Some(Tok::Punct(';'))) =
                    (t.get(i + 1).map(|x| &x.1), t.get(i + 2).map(|x| &x.1))
                {
                    p.children.insert(name.clone());
                }
                i += 1;
            }
            Tok::Ident(s) if s == "use" => {
                let mut found = Vec::new();
                i = use_tree(t, i + 1, &[], &mut found);
                for (w, name) in found {
                    if let Some(n) = name {
                        p.imports.insert(n, w.segs.clone());
                    }
                    p.paths.push(w);
                }
            }
            Tok::Ident(first) if t.get(i + 1).map(|x| &x.1) == Some(&Tok::Sep) => {
                let prev_sep = i > 0 && t[i - 1].1 == Tok::Sep;
                let mut segs = vec![first.clone()];
                let line = t[i].0;
                i += 1;
                while t.get(i).map(|x| &x.1) == Some(&Tok::Sep) {
                    match t.get(i + 1).map(|x| &x.1) {
                        Some(Tok::Ident(s)) => segs.push(s.clone()),
                        _ => break,
                    }
                    i += 2;
                }
                if !prev_sep {
                    p.paths.push(Written { segs, line, glob: false });
                }
            }
            _ => i += 1,
        }
    }
    p
}
