//! The README's Accuracy table: every method at 24 and 60 fps on curves with known
//! parametrisations, against the truth.
//!
//! ```sh
//! cargo run --release -p velocurve-cli --example accuracy
//! ```
//! For each curve p(u) the true arc length s(u) = ∫|p'| du is computed by composite 16-point
//! Gauss–Legendre (exact to rounding for these smooth integrands) and inverted by Newton, so the
//! truth at frame n is p(u(s(tₙ))) with s(t) = ∫₀ᵗ v, v = 1 + 0.2 t, over 10 s.
//! - position error: |pₙ − p(u(s(tₙ)))|;
//! - residual: max(|g|/|∇g|, |q|/|∇q|) at pₙ;
//! - timing error: |s(u*) − s(tₙ)| where p(u*) is the curve point nearest pₙ.

use velocurve_core::glam::DVec3;
use velocurve_core::sampler::{sample, Method, SampleSpec, Timing};
use velocurve_core::{Curve, Interp, Knot, SpeedProfile, Surface};

struct Known {
    name: &'static str,
    g: &'static str,
    q: &'static str,
    p: fn(f64) -> DVec3,
    dp: fn(f64) -> DVec3,
    u0: f64,
}

const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_8, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

/// ∫_a^b |p'(u)| du, composite 16-point Gauss–Legendre on panels of width ≤ 0.05.
fn arc(k: &Known, a: f64, b: f64) -> f64 {
    let panels = ((b - a).abs() / 0.05).ceil().max(1.0) as usize;
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for i in 0..panels {
        let m = a + h * (i as f64 + 0.5);
        for &(x, w) in &GL16 {
            sum += w * ((k.dp)(m + 0.5 * h * x).length() + (k.dp)(m - 0.5 * h * x).length());
        }
    }
    0.5 * h * sum
}

/// u with signed arc length `s` from u0 along direction `dir` (±1).
fn u_of_s(k: &Known, s: f64, dir: f64) -> f64 {
    let mut u = k.u0 + dir * s / (k.dp)(k.u0).length();
    for _ in 0..60 {
        let f = dir * arc(k, k.u0, u) - s;
        let d = f / ((k.dp)(u).length() * dir);
        u -= d;
        if d.abs() < 1e-15 {
            break;
        }
    }
    u
}

/// Parameter of the curve point nearest `x`: a coarse search over u ± 1, then Newton on
/// (p(u) − x)·p'(u) = 0.
fn nearest(k: &Known, x: DVec3, guess: f64) -> f64 {
    let mut u = guess;
    let mut best = ((k.p)(u) - x).length();
    for i in -200..=200 {
        let w = guess + i as f64 * 0.005;
        let d = ((k.p)(w) - x).length();
        if d < best {
            best = d;
            u = w;
        }
    }
    let coarse = u;
    for _ in 0..50 {
        let h = 1e-6;
        let f = |u: f64| ((k.p)(u) - x).dot((k.dp)(u));
        let d = f(u) / ((f(u + h) - f(u - h)) / (2.0 * h));
        u -= d;
        if d.abs() < 1e-15 {
            break;
        }
    }
    // Far off the curve Newton may wander; the grid point is then the answer (to 0.005).
    if (u - coarse).abs() > 0.01 || !u.is_finite() {
        coarse
    } else {
        u
    }
}

fn main() {
    let curves = [
        Known {
            name: "circle (sphere ∩ plane, r = 0.8)",
            g: "x^2 + y^2 + z^2 - 1",
            q: "z - 0.6",
            p: |u| DVec3::new(0.8 * u.cos(), 0.8 * u.sin(), 0.6),
            dp: |u| DVec3::new(-0.8 * u.sin(), 0.8 * u.cos(), 0.0),
            u0: 0.0,
        },
        Known {
            name: "helix (cylinder ∩ helicoid, pitch 0.3)",
            g: "x^2 + y^2 - 1",
            q: "x*sin(z/0.3) - y*cos(z/0.3)",
            p: |u| DVec3::new(u.cos(), u.sin(), 0.3 * u),
            dp: |u| DVec3::new(-u.sin(), u.cos(), 0.3),
            u0: 0.0,
        },
        Known {
            name: "Viviani (sphere r = 2 ∩ cylinder)",
            g: "x^2 + y^2 + z^2 - 4",
            q: "(x - 1)^2 + y^2 - 1",
            p: |u| DVec3::new(1.0 + u.cos(), u.sin(), 2.0 * (0.5 * u).sin()),
            dp: |u| DVec3::new(-u.sin(), u.cos(), (0.5 * u).cos()),
            u0: std::f64::consts::FRAC_PI_2,
        },
    ];
    let speed = SpeedProfile::new(Interp::Linear, vec![Knot::new(0.0, 1.0), Knot::new(10.0, 3.0)])
        .expect("valid profile");
    println!("Speed v = 1 + 0.2 t for 10 s (arc length 20). Errors are maxima over all frames.\n");
    println!("| curve | method | fps | max position error | max residual | max timing error |");
    println!("|---|---|---|---|---|---|");
    for k in &curves {
        let curve = Curve::new(Surface::parse(k.g, &[]).unwrap(), Surface::parse(k.q, &[]).unwrap());
        let start = (k.p)(k.u0);
        let dir = curve.frame(start).k.dot((k.dp)(k.u0)).signum();
        for method in [Method::Taylor, Method::TaylorProjected, Method::Exact] {
            for fps in [24.0, 60.0] {
                let spec = SampleSpec {
                    curve: &curve,
                    start,
                    reverse: false,
                    speed: &speed,
                    timing: Timing { fps, duration: 10.0 },
                    method,
                    max_step: 0.5,
                };
                let out = match sample(&spec, false) {
                    Ok(o) => o,
                    Err(e) => {
                        println!("| {} | {} | {fps} | error: {e} | | |", k.name, method.name());
                        continue;
                    }
                };
                let (mut ep, mut er, mut et) = (0.0f64, 0.0f64, 0.0f64);
                for smp in &out.velocity {
                    let u = u_of_s(k, smp.s, dir);
                    ep = ep.max((smp.p - (k.p)(u)).length());
                    er = er.max(smp.residual);
                    let us = nearest(k, smp.p, u);
                    et = et.max((dir * arc(k, k.u0, us) - smp.s).abs());
                }
                println!("| {} | {} | {fps} | {ep:.1e} | {er:.1e} | {et:.1e} |", k.name, method.name());
            }
        }
    }
}
