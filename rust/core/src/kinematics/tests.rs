use super::*;
use crate::ik::{solve, ArmConfig, Target};
use crate::scene::Scene;
use crate::speed::Knot;
use crate::surface::Surface;

fn curve(g: &str, q: &str, params: &[(&str, f64)]) -> Curve {
    Curve::new(Surface::parse(g, params).unwrap(), Surface::parse(q, params).unwrap())
}

/// Helix (a cos u, a sin u, b u) as x² + y² = a², x sin(z/b) − y cos(z/b) = 0: with
/// w = √(a² + b²), |c| = a/w² and dc/ds = (a sin u, −a cos u, 0)/w³ along increasing u.
#[test]
fn dc_ds_on_a_helix_matches_the_closed_form() {
    let (a, b) = (1.0, 0.25);
    let cv = curve("x^2 + y^2 - a^2", "x*sin(z/b) - y*cos(z/b)", &[("a", a), ("b", b)]);
    let w = (a * a + b * b).sqrt();
    let mut worst: f64 = 0.0;
    for j in 0..40 {
        let u = -3.0 + 0.15 * j as f64;
        let p = DVec3::new(a * u.cos(), a * u.sin(), b * u);
        let f = cv.frame(p);
        let ku = DVec3::new(-a * u.sin(), a * u.cos(), b) / w;
        let sign = f.k.dot(ku).signum();
        let n = sign * f.k;
        let want_c = DVec3::new(-a * u.cos(), -a * u.sin(), 0.0) / (w * w);
        assert!((f.c - want_c).length() < 1e-12, "c at u = {u}: wanted {want_c}, got {}", f.c);
        let got = dc_ds(&cv, p, n, f.c.length(), 0.5);
        let want = DVec3::new(a * u.sin(), -a * u.cos(), 0.0) / (w * w * w);
        let err = (got - want).length() / want.length();
        worst = worst.max(err);
        assert!(err < 1e-8, "dc/ds at u = {u}: wanted {want}, got {got} (relative error {err:e})");
    }
    eprintln!("helix dc/ds: worst relative error {worst:.2e}");
}

/// A circle of radius r (sphere ∩ plane): c = −(p − centre)/r², dc/ds = −k/r².
#[test]
fn dc_ds_on_a_circle() {
    let r = 0.8;
    let cv = curve("x^2 + y^2 + z^2 - 1", "z - 0.6", &[]);
    let mut worst: f64 = 0.0;
    for j in 0..24 {
        let th = 0.26 * j as f64;
        let p = DVec3::new(r * th.cos(), r * th.sin(), 0.6);
        let f = cv.frame(p);
        let got = dc_ds(&cv, p, f.k, f.c.length(), 0.5);
        let want = -f.k / (r * r);
        let err = (got - want).length() / want.length();
        worst = worst.max(err);
        assert!(err < 1e-8, "θ = {th}: wanted {want}, got {got}");
    }
    eprintln!("circle dc/ds: worst relative error {worst:.2e}");
}

/// v̈ is exact on cubic pieces: compare with a central difference of v̇ inside each piece.
#[test]
fn vddot_matches_differences_of_vdot() {
    let knots = vec![Knot::new(0.0, 0.2), Knot::new(0.7, 1.4), Knot::new(1.5, 0.9), Knot::new(3.0, 2.0)];
    for interp in [Interp::CatmullRom, Interp::KochanekBartels] {
        let mut ks = knots.clone();
        ks[1].tension = 0.3;
        ks[2].bias = -0.4;
        let sp = SpeedProfile::new(interp, ks).unwrap();
        for j in 0..60 {
            let t = 0.013 + 0.05 * j as f64;
            if sp.knots().iter().any(|k| (k.t - t).abs() < 1e-3) {
                continue;
            }
            let h = 1e-5;
            let want = (sp.vdot(t + h) - sp.vdot(t - h)) / (2.0 * h);
            let got = vddot(&sp, t);
            assert!((want - got).abs() < 1e-6, "{interp:?} t = {t}: wanted {want}, got {got}");
        }
        assert_eq!(vddot(&sp, 3.5), 0.0);
    }
    let lin = SpeedProfile::new(Interp::Linear, knots).unwrap();
    assert_eq!(vddot(&lin, 1.0), 0.0);
}

/// The jerk of the exact samples against differences of the closed-form helix motion p(t).
#[test]
fn sequence_jerk_matches_the_closed_form_motion() {
    let (a, b) = (1.0f64, 0.25);
    let w = (a * a + b * b).sqrt();
    let text = r#"{"surfaces": {"g": "x^2 + y^2 - 1", "q": "x*sin(z/0.25) - y*cos(z/0.25)"},
        "start": [1, 0, 0], "speed": {"interp": "catmull-rom", "knots": [[0, 0.3], [1, 1.2], [2, 0.6]]},
        "fps": 10, "duration": 2, "bounds": [[-2, -2, -2], [2, 2, 2]]}"#;
    let scene = Scene::from_json_str(text).unwrap();
    let sol = scene.solve().unwrap();
    let kin = sol.kinematics(crate::Sequence::Velocity);
    let sp = &scene.speed;
    // Travel direction of the scene: the sign of u along the first step.
    let dir = sol.sampling.velocity[1].p.z.signum();
    let pos = |t: f64| {
        let u = dir * sp.s(t) / w;
        DVec3::new(a * u.cos(), a * u.sin(), b * u)
    };
    for (smp, kn) in sol.sampling.velocity.iter().zip(kin).skip(1).take(18) {
        if sp.knots().iter().any(|k| (k.t - smp.t).abs() < 0.02) {
            continue;
        }
        let (t, h) = (smp.t, 1e-3);
        let d1 = (pos(t + h) - pos(t - h)) / (2.0 * h);
        let d2 = (pos(t + h) - 2.0 * pos(t) + pos(t - h)) / (h * h);
        let d3 =
            (pos(t + 2.0 * h) - 2.0 * pos(t + h) + 2.0 * pos(t - h) - pos(t - 2.0 * h)) / (2.0 * h * h * h);
        assert!((kn.velocity - d1).length() < 1e-5, "t = {t}: velocity {} vs {d1}", kn.velocity);
        assert!((kn.acceleration - d2).length() < 1e-5, "t = {t}: acceleration {} vs {d2}", kn.acceleration);
        assert!((kn.jerk - d3).length() < 1e-4 * (1.0 + d3.length()), "t = {t}: jerk {} vs {d3}", kn.jerk);
        assert!((kn.a_n - smp.v * smp.v * a / (w * w)).abs() < 1e-12);
        assert!((kn.acceleration.length_squared() - kn.a_t.powi(2) - kn.a_n.powi(2)).abs() < 1e-12);
    }
}

/// Joint rates are exact for angles quadratic in time (central differences), and wraps of
/// ±360° between frames are removed.
#[test]
fn joint_rates_by_differences() {
    let cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.2]);
    let base = solve(&cfg, &Target { p: DVec3::new(1.0, 0.5, 0.2), k: DVec3::X, c: DVec3::ZERO }, None);
    let dt = 0.1;
    let theta = |t: f64| 170.0 + 30.0 * t + 20.0 * t * t;
    let poses: Vec<ArmPose> = (0..12)
        .map(|n| {
            let mut p = base;
            let th = theta(n as f64 * dt);
            // Wrapped into (−180, 180], as Euler angles come out.
            p.euler_deg[1][2] = th - 360.0 * ((th + 180.0) / 360.0).floor();
            p
        })
        .collect();
    let r = joint_rates(&poses, dt);
    for (n, (angle, rate, acc)) in r.iter().enumerate().skip(1).take(10) {
        let t = n as f64 * dt;
        assert!((angle[5] - theta(t)).abs() < 1e-9, "unwrapped angle at {t}: {}", angle[5]);
        assert!((rate[5] - (30.0 + 40.0 * t)).abs() < 1e-9, "rate at {t}: {}", rate[5]);
        assert!((acc[5] - 40.0).abs() < 1e-7, "acc at {t}: {}", acc[5]);
        assert_eq!(rate[0], 0.0);
    }
    // One-sided at the ends: the mean rate over the first period.
    assert!((r[0].1[5] - (theta(dt) - theta(0.0)) / dt).abs() < 1e-9);
}
