//! The import-cycle check (run by `cargo test`, hence by `npm test`): the modules of every crate
//! under `rust/` (`rust/*/src`) may not depend on each other in a cycle.
//!
//! A dependency is a path in the code (a `use` declaration or a path in an expression or a type)
//! that names another module of the same crate: `crate::a::…`, `super::…`, `self::…`, a child
//! module declared with `mod`, or a name the module imported with `use` (followed through, so
//! `crate::Error` is a dependency on `error`, where `lib.rs` re-exports it from). Comments,
//! strings and `#[cfg(test)]` items (test modules, test-only imports) do not count: a test may use
//! anything. Method calls on types from other modules (`impl` blocks elsewhere) are not paths and
//! are not seen.
//!
//! Two graphs are checked per crate, and each must be acyclic:
//! - the top-level modules (`src/*.rs` and `src/*/`, a folder standing for everything in it);
//! - within every folder, its files and subfolders (not `mod.rs`, which is the folder's root as
//!   `lib.rs` is the crate's, declaring and re-exporting its children).
//!
//! A failure lists each cycle with, per edge, the first place that makes it:
//! `export -> solve (core/src/export/bvh/mod.rs:43: crate::solve::Sequence)`. The source is read
//! by `module_cycles/source.rs`.

#[path = "module_cycles/source.rs"]
mod source;

use source::{parse, tokenize, Parsed, Tok};
use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// A module path inside its crate: `[]` is the crate root, `["sampler", "march"]` is
/// `crate::sampler::march`.
type ModPath = Vec<String>;

/// One source file, tokenised, comments and literals removed.
struct File {
    module: ModPath,
    rel: String,
    toks: Vec<(usize, Tok)>,
}

/// A dependency of `from` on `to`, found at `at` (`src/x.rs:12: crate::y::z`).
#[derive(Clone, Debug)]
struct Dep {
    from: ModPath,
    to: ModPath,
    at: String,
}

/// Every `.rs` file under `src`, with its module path.
fn read_crate(src: &Path) -> Vec<File> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<PathBuf> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }
    let mut paths = Vec::new();
    walk(src, &mut paths);
    let crate_name = src.parent().and_then(Path::file_name).unwrap().to_string_lossy().to_string();
    paths
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(src).unwrap();
            let mut module: ModPath = rel.iter().map(|s| s.to_string_lossy().to_string()).collect();
            let last = module.pop().unwrap();
            let stem = last.trim_end_matches(".rs");
            if !(module.is_empty() && matches!(stem, "lib" | "main")) && stem != "mod" {
                module.push(stem.to_string());
            }
            let text = fs::read_to_string(&p).unwrap();
            File { module, rel: format!("{crate_name}/src/{}", rel.display()), toks: tokenize(&text) }
        })
        .collect()
}

/// The dependencies between the modules of the crate at `src`.
fn dependencies(src: &Path) -> (BTreeSet<ModPath>, Vec<Dep>) {
    let files = read_crate(src);
    let parsed: Vec<Parsed> = files.iter().map(|f| parse(&f.toks)).collect();
    // Only modules declared by their parent (and not only under #[cfg(test)]) are in the crate.
    let declared: BTreeSet<ModPath> = files
        .iter()
        .zip(&parsed)
        .flat_map(|(f, p)| {
            p.children.iter().map(|c| {
                let mut m = f.module.clone();
                m.push(c.clone());
                m
            })
        })
        .chain([vec![]])
        .collect();
    let modules: BTreeSet<ModPath> = files
        .iter()
        .map(|f| f.module.clone())
        .filter(|m| (1..=m.len()).all(|n| declared.contains(&m[..n])))
        .collect();
    let imports: BTreeMap<&ModPath, &BTreeMap<String, Vec<String>>> =
        files.iter().zip(&parsed).map(|(f, p)| (&f.module, &p.imports)).collect();

    let ctx = Ctx { modules: &modules, imports: &imports };
    let mut deps = Vec::new();
    for (f, p) in files.iter().zip(&parsed) {
        if !modules.contains(&f.module) {
            continue;
        }
        for w in &p.paths {
            let Some(abs) = ctx.absolute(&f.module, &w.segs) else { continue };
            let to = ctx.resolve(abs);
            if to != f.module {
                let at =
                    format!("{}:{}: {}", f.rel, w.line, w.segs.join("::") + if w.glob { "::*" } else { "" });
                deps.push(Dep { from: f.module.clone(), to, at });
            }
        }
    }
    (modules, deps)
}

/// The crate's modules and what each imports, to resolve paths with.
struct Ctx<'a> {
    modules: &'a BTreeSet<ModPath>,
    imports: &'a BTreeMap<&'a ModPath, &'a BTreeMap<String, Vec<String>>>,
}

impl Ctx<'_> {
    /// A path written in module `m`, made absolute (without `crate`); None when it names
    /// nothing of this crate (`std::fmt`, `glam::DVec3`, `Vec::new`).
    fn absolute(&self, m: &ModPath, segs: &[String]) -> Option<Vec<String>> {
        let mut segs = segs.to_vec();
        for _ in 0..16 {
            match segs.first().map(String::as_str) {
                Some("crate") => return Some(segs[1..].to_vec()),
                Some("super") | Some("self") => {
                    let mut base = m.clone();
                    let mut k = 0;
                    while let Some(s) = segs.get(k) {
                        match s.as_str() {
                            "super" => {
                                base.pop()?;
                            }
                            "self" => {}
                            _ => break,
                        }
                        k += 1;
                    }
                    base.extend_from_slice(&segs[k..]);
                    return Some(base);
                }
                Some(first) => {
                    let child = [m.clone(), vec![first.to_string()]].concat();
                    if self.modules.contains(&child) {
                        return Some([m.clone(), segs].concat());
                    }
                    // A name the module imported (`use crate::sampler;` … `sampler::sample`).
                    let target = self.imports.get(m)?.get(first)?;
                    if target.first() == segs.first() {
                        return None;
                    }
                    segs = [target.clone(), segs[1..].to_vec()].concat();
                }
                None => return None,
            }
        }
        None
    }

    /// The module that defines what the absolute path `abs` names, following re-exports
    /// (`crate::Error` is `error::Error`, re-exported by `lib.rs`).
    fn resolve(&self, mut abs: Vec<String>) -> ModPath {
        for _ in 0..16 {
            let n = (0..=abs.len()).rev().find(|&n| self.modules.contains(&abs[..n])).unwrap_or(0);
            let m: ModPath = abs[..n].to_vec();
            let Some(name) = abs.get(n) else { return m };
            let Some(target) = self.imports.get(&m).and_then(|t| t.get(name)) else { return m };
            let Some(next) = self.absolute(&m, target) else { return m };
            abs = [next, abs[n + 1..].to_vec()].concat();
        }
        abs
    }
}

/// The cycles (strongly connected components of more than one node) of a graph, each with its
/// edges.
fn cycles(edges: &BTreeMap<(String, String), String>) -> Vec<Vec<String>> {
    let nodes: BTreeSet<&String> = edges.keys().flat_map(|(a, b)| [a, b]).collect();
    let reach = |from: &String| -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(n) = stack.pop() {
            for ((a, b), _) in edges.range((n.clone(), String::new())..) {
                if *a != n {
                    break;
                }
                if seen.insert(b.clone()) {
                    stack.push(b.clone());
                }
            }
        }
        seen
    };
    let reachable: BTreeMap<&String, BTreeSet<String>> = nodes.iter().map(|n| (*n, reach(n))).collect();
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for n in &nodes {
        if done.contains(*n) || !reachable[n].contains(*n) {
            continue;
        }
        let scc: BTreeSet<String> =
            reachable[n].iter().filter(|m| reachable[m].contains(*n)).cloned().collect();
        let mut lines: Vec<String> = edges
            .iter()
            .filter(|((a, b), _)| scc.contains(a) && scc.contains(b))
            .map(|((a, b), at)| format!("{a} -> {b} ({at})"))
            .collect();
        lines.insert(0, format!("cycle among {{{}}}:", scc.iter().cloned().collect::<Vec<_>>().join(", ")));
        done.extend(scc);
        out.push(lines);
    }
    out
}

/// The top-level graph and one graph per folder, as "a -> b" edges with the first place of each.
fn graphs(modules: &BTreeSet<ModPath>, deps: &[Dep]) -> BTreeMap<String, BTreeMap<(String, String), String>> {
    let mut out: BTreeMap<String, BTreeMap<(String, String), String>> = BTreeMap::new();
    let folders: BTreeSet<ModPath> = modules
        .iter()
        .filter(|m| modules.iter().any(|c| c.len() > m.len() && c.starts_with(m)))
        .cloned()
        .collect();
    for folder in &folders {
        let name = if folder.is_empty() { "crate".to_string() } else { folder.join("::") };
        let graph = out.entry(name).or_default();
        for d in deps {
            let inside = |m: &ModPath| m.len() > folder.len() && m.starts_with(folder);
            if inside(&d.from) && inside(&d.to) {
                let (a, b) = (&d.from[folder.len()], &d.to[folder.len()]);
                if a != b {
                    graph.entry((a.clone(), b.clone())).or_insert_with(|| d.at.clone());
                }
            }
        }
    }
    out
}

/// Every crate's `src` under `rust/`.
fn crate_sources() -> Vec<PathBuf> {
    let rust = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let mut v: Vec<PathBuf> =
        fs::read_dir(rust).unwrap().map(|e| e.unwrap().path().join("src")).filter(|p| p.is_dir()).collect();
    v.sort();
    v
}

#[test]
fn no_module_cycles() {
    let mut failures = Vec::new();
    for src in crate_sources() {
        let (modules, deps) = dependencies(&src);
        for (folder, edges) in graphs(&modules, &deps) {
            for c in cycles(&edges) {
                failures.push(format!("{} ({folder}): {}", src.display(), c.join("\n    ")));
            }
        }
    }
    assert!(failures.is_empty(), "module dependency cycles:\n  {}", failures.join("\n  "));
}

/// The checker itself on a small made-up crate: it sees `use`, inline paths, `super::`, re-exports
/// through `lib.rs`, ignores comments, strings and tests, and finds the cycle it should.
#[test]
fn the_checker_finds_what_it_should() {
    let dir = std::env::temp_dir().join(format!("velocurve-cycles-{}", std::process::id()));
    let src = dir.join("fake").join("src");
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(src.join("f")).unwrap();
    let write = |p: &str, s: &str| fs::write(src.join(p), s).unwrap();
    write("lib.rs", "pub mod a; pub mod b; pub mod c; pub mod f; pub use b::Thing;\n");
    // a -> b (through the re-export in lib.rs), b -> c (inline path), c -> a (use tree with self).
    write("a.rs", "use crate::{Thing as T, f::{self}};\n// crate::c::x in a comment\n");
    write("b.rs", "pub struct Thing;\nfn g() { let _ = crate::c::h(); let _ = \"crate::a::x\"; }\n");
    write(
        "c.rs",
        "use crate::a::{self as aa};\npub fn h() {}\n#[cfg(test)]\nmod tests { use crate::b::Thing; }\n",
    );
    // In folder f: x -> y and y -> x only in a test module: no cycle there.
    write("f/mod.rs", "mod x; mod y; pub use y::Y;\n#[cfg(test)]\nmod tests;\n");
    write("f/x.rs", "use super::Y;\nfn r() -> &'static str { 'x'; r#\"super::y\"# }\n");
    write("f/y.rs", "pub struct Y;\n#[cfg(test)]\nuse super::x::r;\n");
    write("f/tests.rs", "use super::x::*;\nuse crate::a::*;\n");
    let (modules, deps) = dependencies(&src);
    let g = graphs(&modules, &deps);
    let top: Vec<String> = g["crate"].keys().map(|(a, b)| format!("{a}->{b}")).collect();
    assert_eq!(top, ["a->b", "a->f", "b->c", "c->a"]);
    let f: Vec<String> = g["f"].keys().map(|(a, b)| format!("{a}->{b}")).collect();
    assert_eq!(f, ["x->y"]);
    let found = cycles(&g["crate"]);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0][0], "cycle among {a, b, c}:");
    assert!(found[0][1].starts_with("a -> b (fake/src/a.rs:1: crate::Thing)"), "{}", found[0][1]);
    assert!(cycles(&g["f"]).is_empty());
    fs::remove_dir_all(&dir).unwrap();
}

/// For a reader: `cargo test -p velocurve-core --test module_cycles -- --ignored --nocapture`
/// prints every crate's module graphs.
#[test]
#[ignore]
fn print_graphs() {
    for src in crate_sources() {
        let (modules, deps) = dependencies(&src);
        for (folder, edges) in graphs(&modules, &deps) {
            println!("{} ({folder}):", src.display());
            for ((a, b), at) in edges {
                println!("    {a} -> {b}    {at}");
            }
        }
    }
}
