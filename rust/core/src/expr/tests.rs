//! Tests of parsing, folding, derivatives and the batch evaluators against the point evaluator.

use super::*;

fn val(s: &str, p: [f64; 3]) -> f64 {
    Expr::parse(s, &[("r", 2.0)]).unwrap().eval(p, &mut Vec::new())
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(val("-x^2", [3.0, 0.0, 0.0]), -9.0);
    assert_eq!(val("2^3^2", [0.0; 3]), 512.0);
    assert_eq!(val("1 - 2 - 3", [0.0; 3]), -4.0);
    assert_eq!(val("8 / 4 / 2", [0.0; 3]), 1.0);
    assert_eq!(val("2 * 3 + 4 * 5", [0.0; 3]), 26.0);
    assert_eq!(val("2^-1", [0.0; 3]), 0.5);
    assert_eq!(val("(1 + 2) * 3", [0.0; 3]), 9.0);
    assert!((val("r^2 + pi - pi + e - e", [0.0; 3]) - 4.0).abs() < 1e-15);
    assert_eq!(val("1e-3 * 1000 + .5 + 2.5E1", [0.0; 3]), 26.5);
    assert_eq!(val("atan2(y, x)", [0.0, 1.0, 0.0]), std::f64::consts::FRAC_PI_2);
    assert_eq!(val("min(x, y) + max(x, z) + pow(2, 10)", [1.0, 2.0, 3.0]), 1024.0 + 4.0);
}

#[test]
fn error_messages_name_the_column() {
    let e = Expr::parse("x+sinn(x)", &[]).unwrap_err();
    assert_eq!(e.to_string(), "unknown function 'sinn' at column 3");
    let e = Expr::parse("sin(x + (y)", &[]).unwrap_err();
    assert_eq!(e.to_string(), "expected ')' at column 12");
    let e = Expr::parse("x + w", &[]).unwrap_err();
    assert_eq!(e.to_string(), "unknown variable 'w' (declare it under \"params\")");
    assert_eq!(Expr::parse("x +", &[]).unwrap_err().to_string(), "unexpected end of expression at column 4");
    assert_eq!(Expr::parse("x $ y", &[]).unwrap_err().to_string(), "unexpected character '$' at column 3");
    assert_eq!(Expr::parse("   ", &[]).unwrap_err().to_string(), "empty expression");
    assert!(Expr::parse("atan2(x)", &[]).unwrap_err().message.contains("takes 2 arguments, got 1"));
    assert!(Expr::parse("x y", &[]).unwrap_err().to_string().contains("unexpected name 'y' at column 3"));
}

#[test]
fn limits_are_enforced() {
    let long = "x+".repeat(1000) + "x";
    assert!(Expr::parse(&long, &[]).unwrap_err().message.contains("limit is 2000"));
    let deep = "(".repeat(100) + "x" + &")".repeat(100);
    assert!(Expr::parse(&deep, &[]).unwrap_err().message.contains("deeper than the limit"));
    let minus = "-".repeat(200) + "x";
    assert!(Expr::parse(&minus, &[]).is_err());
}

/// Gradient and Hessian against central finite differences of the value, for every function.
#[test]
fn derivatives_match_finite_differences() {
    let cases = [
        "x^2*y + sin(x*z) - cos(y)^3",
        "tan(0.3*x) + asin(0.2*y) + acos(0.3*z) + atan(x*y)",
        "sinh(x) * cosh(y) + tanh(z*x) + exp(x - y)",
        "ln(2 + x^2) + log10(3 + y*z) + sqrt(4 + x*y*z) + abs(x - 5)",
        "atan2(y + 0.1, x + 2) + x / (3 + y^2) + pow(1.5 + x^2, 0.7 + z)",
        "x^-2 + y^3 * z^(1/2 + 1/2) - (x*y)^2 + max(x, 2*y) + min(z, -x)",
        "r * x^2 + y^2 - z^2/r",
    ];
    let p = [0.37, -0.61, 0.83];
    for s in cases {
        let ex = Expr::parse(s, &[("r", 1.7)]).unwrap();
        let j = ex.eval_jet2(p, &mut Vec::new());
        let f = |q: [f64; 3]| ex.eval(q, &mut Vec::new());
        assert!((j.v - f(p)).abs() < 1e-14, "{s}: value");
        let h = 1e-5;
        for i in 0..3 {
            let mut a = p;
            let mut b = p;
            a[i] += h;
            b[i] -= h;
            let fd = (f(a) - f(b)) / (2.0 * h);
            assert!((j.g[i] - fd).abs() < 1e-8 * (1.0 + fd.abs()), "{s}: d/d{i} wanted {fd} got {}", j.g[i]);
            let j1 = ex.eval_jet1(p, &mut Vec::new());
            assert_eq!(j1.g[i], j.g[i], "{s}: Jet1 and Jet2 gradients differ");
        }
        let hm = j.hessian();
        let h = 1e-4;
        for i in 0..3 {
            for k in 0..3 {
                let mut pp = p;
                let mut pm = p;
                let mut mp = p;
                let mut mm = p;
                pp[i] += h;
                pp[k] += h;
                pm[i] += h;
                pm[k] -= h;
                mp[i] -= h;
                mp[k] += h;
                mm[i] -= h;
                mm[k] -= h;
                let fd = (f(pp) - f(pm) - f(mp) + f(mm)) / (4.0 * h * h);
                assert!(
                    (hm[i][k] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                    "{s}: d2/d{i}d{k} wanted {fd} got {}",
                    hm[i][k]
                );
            }
        }
    }
}

#[test]
fn closed_form_derivatives() {
    // g = x^2 + y^2 + z^2 - r^2: gradient 2p, Hessian 2I.
    let ex = Expr::parse("x^2 + y^2 + z^2 - r^2", &[("r", 1.0)]).unwrap();
    let j = ex.eval_jet2([0.8, 0.0, 0.6], &mut Vec::new());
    assert!(j.v.abs() < 1e-15);
    assert_eq!(j.g, [1.6, 0.0, 1.2]);
    assert_eq!(j.h, [2.0, 0.0, 0.0, 2.0, 0.0, 2.0]);
}

#[test]
fn params_can_change_without_reparsing() {
    let mut ex = Expr::parse("x - r", &[("r", 1.0)]).unwrap();
    assert_eq!(ex.eval([3.0, 0.0, 0.0], &mut Vec::new()), 2.0);
    ex.set_param(0, 2.5);
    assert_eq!(ex.eval([3.0, 0.0, 0.0], &mut Vec::new()), 0.5);
    assert!(!ex.is_constant());
    assert!(Expr::parse("r + 1", &[("r", 1.0)]).unwrap().is_constant());
}

const BATCH_CASES: [&str; 10] = [
    "(sqrt(x^2 + y^2) - R)^2 + z^2 - r^2",
    "z - 0.3*x - 0.1",
    "x^2*y + sin(x*z) - cos(y)^3 + x^-3 + 2^x",
    "tan(0.3*x) + asin(0.2*y) + acos(0.3*z) + atan(x*y) + sinh(x) * cosh(y) + tanh(z*x)",
    "ln(2 + x^2) + log10(3 + y*z) + sqrt(4 + x*y*z) + abs(x - 5) + exp(x - y)",
    "atan2(y + 0.1, x + 2) + x / (3 + y^2) + pow(1.5 + x^2, 0.7 + z) + 1/x - r/y",
    "max(x, 2*y) + min(z, -x) + min(R, x) + max(y, r) + r - x + (R*r)^2 * y",
    "y^2 + z - R",
    "sqrt(x)",
    "x*y + z*x - y/x + atan2(z, x) + min(y, x) + pow(y + 2, x) + (z - y)^3 * x",
];

/// The grid evaluator gives exactly the single-point values, including NaN outside the
/// domain, and its bounds hold every value.
#[test]
fn grids_match_single_points_bit_for_bit() {
    let mut bounded = 0;
    for s in BATCH_CASES.iter().chain(&["x^3 - y*x + z", "-x^2 + 1/(y + 3) - abs(x - z) + max(x, y) - x*x*x"])
    {
        let ex = Expr::parse(s, &[("R", 1.0), ("r", 0.4)]).unwrap();
        let mut batch = Batch::default();
        let (o, st) = ([-1.5, -1.2, -0.75], [3.0 / 150.0, 0.6, 0.5]);
        let mut grid = ex.grid(o, st, 151, &mut batch);
        for k in 0..4 {
            for j in 0..5 {
                let b = grid.bounds(j, k);
                let row = grid.values(j, k).to_vec();
                assert_eq!(row.len(), 151);
                for (i, v) in row.iter().enumerate() {
                    let p = [o[0] + st[0] * i as f64, o[1] + st[1] * j as f64, o[2] + st[2] * k as f64];
                    let w = ex.eval(p, &mut Vec::new());
                    assert!(
                        v.to_bits() == w.to_bits() || (v.is_nan() && w.is_nan()),
                        "{s} at {p:?}: {v} vs {w}"
                    );
                    if let Some([lo, hi]) = b {
                        assert!(lo <= *v && *v <= hi, "{s} at {p:?}: {v} outside [{lo}, {hi}]");
                    }
                }
                bounded += usize::from(b.is_some());
            }
        }
    }
    assert!(bounded > 100, "bounds were given for {bounded} rows");
}

/// The batch evaluator of jets gives the single-point jets.
#[test]
fn batches_of_jets_match_single_points() {
    for s in BATCH_CASES {
        let ex = Expr::parse(s, &[("R", 1.0), ("r", 0.4)]).unwrap();
        let pts: Vec<[f64; 3]> = (0..150)
            .map(|i| [0.37 + 0.01 * i as f64, -0.61 + 0.003 * i as f64, 0.83 - 0.002 * i as f64])
            .collect();
        let mut j1 = vec![Jet1::default(); pts.len()];
        let mut j2 = vec![Jet2::default(); pts.len()];
        ex.eval_points(&pts, &mut j1, &mut Batch::default());
        ex.eval_points(&pts, &mut j2, &mut Batch::default());
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        for (i, p) in pts.iter().enumerate() {
            let a = ex.eval_jet1(*p, &mut Vec::new());
            let b = ex.eval_jet2(*p, &mut Vec::new());
            assert!(same(a.v, j1[i].v) && (0..3).all(|k| same(a.g[k], j1[i].g[k])), "{s}: jet1 at {i}");
            assert!(same(b.v, j2[i].v) && (0..6).all(|k| same(b.h[k], j2[i].h[k])), "{s}: jet2 at {i}");
        }
    }
}

/// Changing a parameter recompiles: the folded constants follow.
#[test]
fn folded_parameters_follow_set_param() {
    let mut ex = Expr::parse("x + r^2 + sin(r)", &[("r", 1.0)]).unwrap();
    ex.set_param(0, 2.0);
    assert_eq!(ex.eval([1.0, 0.0, 0.0], &mut Vec::new()), 1.0 + 4.0 + 2f64.sin());
    let mut batch = Batch::default();
    let mut grid = ex.grid([0.0; 3], [1.0; 3], 3, &mut batch);
    assert_eq!(grid.values(0, 0), [0.0, 1.0, 2.0].map(|x| x + 4.0 + 2f64.sin()));
}

#[test]
fn constants_are_folded() {
    let ex = Expr::parse("x * (2 * 3 + sin(0))", &[]).unwrap();
    assert_eq!(ex.eval([1.0, 0.0, 0.0], &mut Vec::new()), 6.0);
}
