//! What each input limit costs at its maximum (the README's Reliability section).
//!
//! ```sh
//! cargo run --release -p velocurve-cli --example limits
//! ```

use std::time::Instant;
use velocurve_core::expr::{MAX_DEPTH, MAX_EXPR_LEN};
use velocurve_core::mesh::MAX_RESOLUTION;
use velocurve_core::scene::{MAX_FRAMES, MAX_PARAMS};
use velocurve_core::speed::MAX_KNOTS;
use velocurve_core::{Expr, Mesher, Scene};

fn time<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t0 = Instant::now();
    let r = f();
    (r, t0.elapsed().as_secs_f64() * 1e3)
}

fn scene(extra: &str, g: &str, knots: &str) -> String {
    format!(
        r#"{{"surfaces": {{"g": "{g}", "q": "z - 0.6"}}, "start": [0.8, 0, 0.6],
            "speed": {{"interp": "catmull-rom", "knots": {knots}}}{extra}}}"#
    )
}

fn main() {
    println!("| limit | value | cost at the limit |");
    println!("|---|---|---|");
    // Expression length: a long sum of terms, parsed then evaluated with its Hessian.
    let long = {
        let mut s = String::from("x^2 + y^2 + z^2 - 1");
        while s.len() + 12 < MAX_EXPR_LEN {
            s += " + 0*sin(x*y)";
        }
        s
    };
    let (e, t_parse) = time(|| Expr::parse(&long, &[]).unwrap());
    let (_, t_eval) = time(|| {
        let mut r = Vec::new();
        for i in 0..1000 {
            std::hint::black_box(e.eval_jet2([0.1 * i as f64, 0.2, 0.3], &mut r));
        }
    });
    println!(
        "| expression length | {MAX_EXPR_LEN} characters | parse {t_parse:.2} ms; value + gradient + Hessian {:.1} µs per point ({} tape ops) |",
        t_eval,
        e.len()
    );
    let deep = "(".repeat(MAX_DEPTH / 2 - 1) + "x" + &")".repeat(MAX_DEPTH / 2 - 1) + " + y^2 + z^2 - 1";
    let (_, t) = time(|| Expr::parse(&deep, &[]).unwrap());
    println!("| nesting depth | {MAX_DEPTH} levels | parse {t:.3} ms |");
    let params: Vec<String> = (0..MAX_PARAMS).map(|i| format!("\"p{i}\": {i}")).collect();
    let ps = format!(", \"params\": {{{}}}", params.join(", "));
    let (_, t) =
        time(|| Scene::from_json_str(&scene(&ps, "x^2 + y^2 + z^2 - 1", "[[0, 1], [2, 1]]")).unwrap());
    println!("| params | {MAX_PARAMS} | validate {t:.2} ms |");
    let knots: Vec<String> =
        (0..MAX_KNOTS).map(|i| format!("[{}, {}]", i as f64 * 0.002, 1.0 + (i % 7) as f64 * 0.1)).collect();
    let ks = format!("[{}]", knots.join(", "));
    let (s, t) = time(|| Scene::from_json_str(&scene("", "x^2 + y^2 + z^2 - 1", &ks)).unwrap());
    let (_, t2) = time(|| s.solve().unwrap());
    println!("| knots | {MAX_KNOTS} | validate {t:.2} ms; solve {} frames {t2:.1} ms |", s.timing().frames());
    let frames = format!(", \"fps\": 100, \"duration\": {}", MAX_FRAMES / 100);
    let (s, _) = time(|| {
        Scene::from_json_str(&scene(&frames, "x^2 + y^2 + z^2 - 1", "[[0, 0.02], [1000, 0.02]]")).unwrap()
    });
    let (out, t) = time(|| s.solve().unwrap());
    println!(
        "| frames per sequence | {MAX_FRAMES} | solve (exact + linear sampling, arm, trace) {t:.0} ms ({} samples each), output JSON ≈ {} MB |",
        out.sampling.velocity.len(),
        out.sampling.velocity.len() * 190 / 1_000_000
    );
    let s = Scene::from_json_str(&scene("", "x^2 + y^2 + z^2 - 1", "[[0, 1], [2, 1]]")).unwrap();
    let c = s.curve();
    let (m, t) = time(|| Mesher::default().mesh(&c.g, s.bounds, MAX_RESOLUTION).unwrap());
    println!(
        "| mesh resolution | {MAX_RESOLUTION} cells per axis | {t:.0} ms for one sphere, {} triangles, grid {} MB |",
        m.indices.len() / 3,
        (MAX_RESOLUTION as usize + 1).pow(3) * 4 / 1_000_000
    );
    let big = format!("{{\"pad\": \"{}\"}}", "x".repeat(velocurve_core::scene::MAX_SCENE_BYTES));
    let (r, t) = time(|| Scene::from_json_str(&big));
    println!(
        "| scene file size | {} bytes | rejected in {t:.3} ms: {} |",
        velocurve_core::scene::MAX_SCENE_BYTES,
        r.unwrap_err()
    );
}
