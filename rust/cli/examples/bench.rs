//! Native timings of the benchmark kernels (`velocurve_bench`, `rust/bench`), the same kernels the
//! browser benchmark runs as wasm. `npm run bench` runs this and the browser side in one go.
//!
//! ```sh
//! cargo run --release -p velocurve-cli --features bench --example bench                 # table
//! cargo run --release -p velocurve-cli --features bench --example bench -- --json       # JSON for bench/run.mjs
//! cargo run --release -p velocurve-cli --features bench --example bench -- --smoke      # tiny sizes, 1 repetition
//! cargo run --release -p velocurve-cli --features bench --example bench -- --kernel mesh_64 --reps 3   # profiling
//! ```
//! Method: one warm-up run, then the kernel is run `inner` times per repetition so that a
//! repetition lasts at least `--rep-ms` (default 20 ms), for as many repetitions as fit in
//! `--budget-ms` per kernel (at least 7, at most 41). The median repetition, divided by
//! `inner`, is the time of one run; divided by the kernel's count, the time per unit.

use std::time::Instant;
use velocurve_bench::{Bench, Sizes};

struct Opts {
    json: bool,
    smoke: bool,
    kernels: Vec<String>,
    reps: Option<usize>,
    inner: Option<usize>,
    rep_ms: f64,
    budget_ms: f64,
}

fn usage() -> ! {
    eprintln!(
        "usage: bench [--json] [--smoke] [--kernel NAME]... [--reps N] [--inner N] [--rep-ms MS] [--budget-ms MS]"
    );
    std::process::exit(2)
}

fn parse_args() -> Opts {
    let mut o = Opts {
        json: false,
        smoke: false,
        kernels: Vec::new(),
        reps: None,
        inner: None,
        rep_ms: 20.0,
        budget_ms: 1500.0,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> String {
            args.next().unwrap_or_else(|| {
                eprintln!("bench: {name} needs a value");
                usage()
            })
        };
        let number = |s: String| -> f64 {
            s.parse().ok().filter(|x: &f64| *x > 0.0).unwrap_or_else(|| {
                eprintln!("bench: expected a positive number, got '{s}'");
                usage()
            })
        };
        match a.as_str() {
            "--json" => o.json = true,
            "--smoke" => o.smoke = true,
            "--kernel" => o.kernels.extend(value("--kernel").split(',').map(str::to_string)),
            "--reps" => o.reps = Some(number(value("--reps")) as usize),
            "--inner" => o.inner = Some(number(value("--inner")) as usize),
            "--rep-ms" => o.rep_ms = number(value("--rep-ms")),
            "--budget-ms" => o.budget_ms = number(value("--budget-ms")),
            "-h" | "--help" => usage(),
            _ => {
                eprintln!("bench: unknown argument '{a}'");
                usage()
            }
        }
    }
    o
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let o = parse_args();
    let sizes = if o.smoke { Sizes::SMOKE } else { Sizes::FULL };
    let mut b = Bench::new(sizes).unwrap_or_else(|e| {
        eprintln!("bench: {e}");
        std::process::exit(1)
    });
    let mut rows = Vec::new();
    for k in b.kernels() {
        if !o.kernels.is_empty() && !o.kernels.iter().any(|n| n == k.name) {
            continue;
        }
        let run = |b: &mut Bench| -> f64 {
            b.run(k.name).unwrap_or_else(|e| {
                eprintln!("bench: {}: {e}", k.name);
                std::process::exit(1)
            })
        };
        // Warm-up, which also calibrates the repetition.
        let t = Instant::now();
        let checksum = run(&mut b);
        let once = ms_since(t).max(1e-6);
        let (inner, reps) = if o.smoke {
            (1, 1)
        } else {
            let inner = o.inner.unwrap_or_else(|| (o.rep_ms / once).ceil().max(1.0) as usize);
            let reps =
                o.reps.unwrap_or_else(|| ((o.budget_ms / (once * inner as f64)) as usize).clamp(7, 41));
            (inner, reps)
        };
        let mut times = Vec::with_capacity(reps);
        let mut sum = 0.0;
        for _ in 0..reps {
            let t = Instant::now();
            for _ in 0..inner {
                sum += run(&mut b);
            }
            times.push(ms_since(t) / inner as f64);
        }
        let min = times.iter().copied().fold(f64::INFINITY, f64::min);
        let med = median(&mut times);
        let ok = checksum.is_finite() && sum.is_finite() && med.is_finite();
        rows.push((k, inner, reps, med, min, checksum, ok));
    }
    if o.json {
        let kernels: Vec<serde_json::Value> = rows
            .iter()
            .map(|(k, inner, reps, med, min, checksum, ok)| {
                serde_json::json!({
                    "name": k.name, "unit": k.unit, "count": k.count, "size": k.size,
                    "inner": inner, "reps": reps, "median_ms": med, "min_ms": min,
                    "per_unit_us": med * 1e3 / k.count as f64, "checksum": checksum, "finite": ok,
                })
            })
            .collect();
        let out = serde_json::json!({ "target": "native", "smoke": o.smoke, "kernels": kernels });
        println!("{out}");
    } else {
        println!(
            "{:<14} {:>10} {:>12} {:>14} {:>7} {:>5}",
            "kernel", "unit", "median ms", "µs per unit", "inner", "reps"
        );
        for (k, inner, reps, med, _, _, _) in &rows {
            let per = med * 1e3 / k.count as f64;
            println!("{:<14} {:>10} {:>12.4} {:>14.4} {:>7} {:>5}", k.name, k.unit, med, per, inner, reps);
        }
    }
    if rows.iter().any(|r| !r.6) {
        eprintln!("bench: a kernel produced a non-finite result");
        std::process::exit(1);
    }
}
