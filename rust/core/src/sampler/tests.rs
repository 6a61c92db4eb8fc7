use super::*;
use crate::speed::{Interp, Knot};
use crate::surface::Surface;

fn curve(g: &str, q: &str) -> Curve {
    Curve::new(Surface::parse(g, &[]).unwrap(), Surface::parse(q, &[]).unwrap())
}

fn ramp(v0: f64, v1: f64, d: f64) -> SpeedProfile {
    SpeedProfile::new(Interp::Linear, vec![Knot::new(0.0, v0), Knot::new(d, v1)]).unwrap()
}

/// Forward along `c` from `start` at speed `sp` for `d` s at `fps` by `m`, in steps of at most 0.5.
fn spec<'a>(c: &'a Curve, start: DVec3, sp: &'a SpeedProfile, fps: f64, d: f64, m: Method) -> SampleSpec<'a> {
    SampleSpec {
        curve: c,
        start,
        reverse: false,
        speed: sp,
        timing: Timing { fps, duration: d },
        method: m,
        max_step: 0.5,
    }
}

fn run(c: &Curve, start: DVec3, sp: &SpeedProfile, fps: f64, d: f64, m: Method) -> Sampling {
    sample(&spec(c, start, sp, fps, d, m), false).unwrap()
}

/// Sphere ∩ plane: the circle of radius 0.8; k at (0.8, 0, 0.6) is (0, −1, 0), so the point
/// at arc length s is at angle −s/0.8.
#[test]
fn exact_on_circle_matches_closed_form() {
    let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
    for fps in [24.0, 60.0] {
        let sp = ramp(1.0, 3.0, 10.0);
        let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, fps, 10.0, Method::Exact);
        assert_eq!(out.velocity.len(), (10.0 * fps) as usize + 1);
        let mut worst: f64 = 0.0;
        for smp in &out.velocity {
            let th = -smp.s / 0.8;
            let truth = DVec3::new(0.8 * th.cos(), 0.8 * th.sin(), 0.6);
            worst = worst.max((smp.p - truth).length());
            assert!(smp.residual <= 1e-12, "residual {}", smp.residual);
        }
        assert!(worst < 1e-10, "fps {fps}: max position error wanted < 1e-10, got {worst:e}");
        assert!((out.length - 20.0).abs() < 1e-12);
    }
}

#[test]
fn linear_samples_are_equally_spaced_on_the_circle() {
    let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
    let sp = ramp(0.5, 1.5, 2.0);
    let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, 24.0, 2.0, Method::Taylor);
    assert_eq!(out.linear.len(), 49);
    let chord = |a: DVec3, b: DVec3| (a - b).length();
    let d0 = chord(out.linear[0].p, out.linear[1].p);
    for w in out.linear.windows(2) {
        assert!((chord(w[0].p, w[1].p) - d0).abs() < 1e-12);
    }
    // Equal arc lengths 2/48 each: chord = 2 r sin(Δs / 2r).
    let ds: f64 = 2.0 / 48.0;
    assert!((d0 - 2.0 * 0.8 * (ds / 1.6).sin()).abs() < 1e-13);
}

/// Cylinder ∩ helicoid: the helix (cos u, sin u, c u), arc length s = u·sqrt(1 + c²).
#[test]
fn exact_on_helix_matches_closed_form() {
    let c = curve("x^2 + y^2 - 1", "x*sin(z/0.3) - y*cos(z/0.3)");
    let sp = ramp(0.5, 2.0, 6.0);
    let out = run(&c, DVec3::new(1.0, 0.0, 0.0), &sp, 24.0, 6.0, Method::Exact);
    let f = c.frame(DVec3::new(1.0, 0.0, 0.0));
    let sign = f.k.z.signum(); // travel direction along u
    let mut worst: f64 = 0.0;
    for smp in &out.velocity {
        let u = sign * smp.s / (1.0f64 + 0.09).sqrt();
        let truth = DVec3::new(u.cos(), u.sin(), 0.3 * u);
        worst = worst.max((smp.p - truth).length());
    }
    assert!(worst < 1e-10, "max position error wanted < 1e-10, got {worst:e}");
}

/// One eq. (10) step by hand on the circle from (0.8, 0, 0.6): k = (0, −1, 0),
/// c = (−1.25, 0, 0), v(0) = 0.5, v̇ = 0.5, T = 1/24.
#[test]
fn taylor_step_matches_hand_computation() {
    let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
    let sp = ramp(0.5, 1.5, 2.0);
    let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, 24.0, 2.0, Method::Taylor);
    let t = 1.0 / 24.0;
    let (v, a) = (0.5, 0.5);
    let k = DVec3::new(0.0, -1.0, 0.0);
    let cv = DVec3::new(-1.25, 0.0, 0.0);
    let want = DVec3::new(0.8, 0.0, 0.6) + v * t * k + 0.5 * (v * t) * (v * t) * cv + 0.5 * a * t * t * k;
    assert!((out.velocity[1].p - want).length() < 1e-15, "wanted {want}, got {}", out.velocity[1].p);
    // It drifts: after 2 s the point is off the circle by more than 1e-6.
    assert!(out.velocity.last().unwrap().residual > 1e-6);
}

/// Two cylinders x²+y²=1, x²+z²=1 meet in two ellipses (y = z and y = −z) crossing at
/// (±1, 0, 0), where σ = 0. The march stays on the incoming branch and reports both.
#[test]
fn crossing_continues_on_the_incoming_branch() {
    let c = curve("x^2 + y^2 - 1", "x^2 + z^2 - 1");
    let sp = ramp(1.0, 1.0, 9.0);
    let r2 = std::f64::consts::FRAC_1_SQRT_2;
    let out = run(&c, DVec3::new(0.0, r2, r2), &sp, 24.0, 9.0, Method::Exact);
    for smp in out.velocity.iter().chain(&out.linear) {
        assert!((smp.p.y - smp.p.z).abs() < 1e-9, "left the branch y = z at {}", smp.p);
        assert!(smp.residual < 1e-12);
    }
    assert!(out.singular_points.len() >= 2, "{:?}", out.singular_points);
    for sp in &out.singular_points {
        assert!((sp.p.x.abs() - 1.0).abs() < 1e-6 && sp.p.y.abs() < 1e-6, "{:?}", sp);
    }
}

/// Viviani's curve crosses itself at (2, 0, 0), where the sphere and the cylinder touch.
#[test]
fn viviani_passes_its_crossing() {
    let c = curve("x^2 + y^2 + z^2 - 4", "(x - 1)^2 + y^2 - 1");
    let sp = ramp(1.0, 1.0, 8.0);
    let out = run(&c, DVec3::new(1.0, 1.0, 2f64.sqrt()), &sp, 24.0, 8.0, Method::Exact);
    let ds = 1.0 / 24.0;
    for w in out.velocity.windows(2) {
        let chord = (w[1].p - w[0].p).length();
        assert!(chord <= ds && chord > 0.99 * ds, "chord {chord} for arc {ds} at {}", w[0].p);
        assert!(w[1].residual < 1e-12);
    }
    assert!(
        out.singular_points.iter().any(|s| (s.p - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-5),
        "{:?}",
        out.singular_points
    );
}

#[test]
fn negative_speed_moves_backwards_and_reverse_flips() {
    let c = curve("x^2 + y^2 + z^2 - 1", "z - 0.6");
    let sp = SpeedProfile::new(Interp::Linear, vec![Knot::new(0.0, 1.0), Knot::new(2.0, -1.0)]).unwrap();
    let out = run(&c, DVec3::new(0.8, 0.0, 0.6), &sp, 24.0, 2.0, Method::Exact);
    // s(2) = 0: back at the start.
    assert!((out.velocity.last().unwrap().p - DVec3::new(0.8, 0.0, 0.6)).length() < 1e-12);
    let sp = ramp(1.0, 1.0, 1.0);
    let mut s = spec(&c, DVec3::new(0.8, 0.0, 0.6), &sp, 24.0, 1.0, Method::Exact);
    s.reverse = true;
    let rev = sample(&s, false).unwrap();
    s.reverse = false;
    let fwd = sample(&s, false).unwrap();
    let (a, b) = (rev.velocity.last().unwrap().p, fwd.velocity.last().unwrap().p);
    assert!((a.y + b.y).abs() < 1e-12 && (a.x - b.x).abs() < 1e-12);
}

/// The error of sampling `g = q = 0` from `start` for 1 s.
fn sample_err(g: &str, q: &str, start: DVec3) -> String {
    let c = curve(g, q);
    let sp = ramp(1.0, 1.0, 1.0);
    sample(&spec(&c, start, &sp, 24.0, 1.0, Method::Exact), false).unwrap_err().to_string()
}

#[test]
fn tangent_surfaces_give_a_clear_error() {
    // Sphere touching the plane z = 1 at a single point.
    let e = sample_err("x^2 + y^2 + z^2 - 1", "z - 1", DVec3::new(0.0, 0.0, 1.0));
    assert!(e.contains("singular point of g=q=0"), "{e}");
    let e = sample_err("x^2 + y^2 + z^2 - 1", "z - 0.6", DVec3::new(0.0, 0.0, 0.6));
    assert!(e.starts_with("start: point (0, 0, 0.6) is not near the curve g=q=0: residual"), "{e}");
}

mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Random sphere ∩ tilted plane (a circle of radius ρ in closed form) and random
        /// ramps: every exact sample is on the curve (residual ≤ 1e-12) and within 1e-10 of
        /// the point at arc length s(tₙ).
        #[test]
        fn exact_samples_on_random_circles(
            r in 0.5f64..2.0, frac in -0.8f64..0.8, th in 0.0f64..3.1, ph in 0.0f64..6.2,
            v0 in 0.2f64..3.0, v1 in 0.2f64..3.0, fps in prop::sample::select(vec![24.0, 30.0, 60.0]),
        ) {
            let n = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            let d = frac * r;
            let rho = (r * r - d * d).sqrt();
            let u = n.any_orthonormal_vector();
            let w = n.cross(u);
            let g = format!("x^2 + y^2 + z^2 - {r}^2");
            let q = format!("{} * x + {} * y + {} * z - {d}", n.x, n.y, n.z);
            let c = curve(&g, &q);
            let start = d * n + rho * u;
            let sp = ramp(v0, v1, 3.0);
            let out = run(&c, start, &sp, fps, 3.0, Method::Exact);
            // Direction of travel at the start: k = ±w.
            let sign = c.frame(start).k.dot(w).signum();
            for smp in &out.velocity {
                let a = sign * smp.s / rho;
                let truth = d * n + rho * (a.cos() * u + a.sin() * w);
                let err = (smp.p - truth).length();
                prop_assert!(err < 1e-10, "position error {err:e} at s = {}", smp.s);
                prop_assert!(smp.residual <= 1e-12, "residual {:e}", smp.residual);
            }
        }

        /// Random ellipsoids ∩ planes (no closed form): residual ≤ 1e-12, and consecutive
        /// samples are a chord shorter than, but close to, the arc between them.
        #[test]
        fn exact_samples_on_random_ellipses(
            a in 0.6f64..2.0, b in 0.6f64..2.0, cz in 0.6f64..2.0, h in -0.5f64..0.5, v in 0.3f64..2.0,
        ) {
            let c = curve(&format!("(x/{a})^2 + (y/{b})^2 + (z/{cz})^2 - 1"), &format!("z - {h}*{cz}"));
            let start = DVec3::new(a * (1.0 - h * h).sqrt(), 0.0, h * cz);
            let sp = ramp(v, v, 2.0);
            let out = run(&c, start, &sp, 24.0, 2.0, Method::Exact);
            let ds = v / 24.0;
            // Largest curvature |c| (eq. 5) along the samples, with a margin for between them.
            let kmax = 1.2 * out.velocity.iter().map(|s| c.frame(s.p).c.length()).fold(0.0, f64::max);
            for w in out.velocity.windows(2) {
                prop_assert!(w[1].residual <= 1e-12);
                let chord = (w[1].p - w[0].p).length();
                prop_assert!(chord <= ds * (1.0 + 1e-12), "chord {chord} > arc {ds}");
                prop_assert!(chord >= ds * (1.0 - kmax * kmax * ds * ds / 24.0) - 1e-12, "chord {chord} too short");
            }
        }
    }
}

fn preset(name: &str) -> crate::Scene {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/presets/");
    crate::Scene::from_json_str(&std::fs::read_to_string(format!("{dir}{name}.json")).unwrap()).unwrap()
}

fn sample_scene(sc: &crate::Scene, method: Method) -> Result<Sampling, Error> {
    sample(&SampleSpec { method, ..sc.sample_spec() }, false)
}

/// Issue #11: each singular point is listed once, with the number of times a sequence crosses
/// it. Viviani's preset crosses its double point (2, 0, 0) twice in 6 s; the crossing
/// cylinders' preset (about 3.9 of the ellipse y = z, 7.64 long, from (0, 1, 1)) crosses
/// (1, 0, 0) once, at arc length 1.91. The same list for exact and for taylor (whose linear sequence finds them).
#[test]
fn singular_points_listed_once_with_their_crossings() {
    let viv = preset("viviani");
    let cyl = preset("crossing-cylinders");
    for (sc, method) in [(&viv, Method::Exact), (&viv, Method::Taylor), (&cyl, Method::Exact)] {
        let out = sample_scene(sc, method).unwrap();
        let sp = &out.singular_points;
        for (i, a) in sp.iter().enumerate() {
            for b in &sp[i + 1..] {
                assert!((a.p - b.p).length() > 1e-3, "{method:?}: listed twice: {sp:?}");
            }
        }
        if std::ptr::eq(sc, &viv) {
            assert_eq!(sp.len(), 1, "{method:?}: {sp:?}");
            assert!((sp[0].p - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-6, "{sp:?}");
            assert_eq!(sp[0].crossings, 2, "{method:?}: {sp:?}");
            assert!(sp[0].crossing && sp[0].sigma <= SIGMA_CROSSING);
        } else {
            assert_eq!(sp.len(), 1, "{sp:?}");
            assert!((sp[0].p - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-6, "{sp:?}");
            assert_eq!(sp[0].crossings, 1, "{sp:?}");
            assert!(sp[0].crossing);
        }
    }
    // Crossed by the velocity sequence there and back (v = 1.5 − t/2: out to s = 2.25 past the
    // crossing at 1.91, then back to 0): twice.
    let c = curve("x^2 + y^2 - 1", "x^2 + z^2 - 1");
    let r2 = std::f64::consts::FRAC_1_SQRT_2;
    let sp = SpeedProfile::new(Interp::Linear, vec![Knot::new(0.0, 1.5), Knot::new(6.0, -1.5)]).unwrap();
    let out = run(&c, DVec3::new(0.0, r2, r2), &sp, 24.0, 6.0, Method::Exact);
    assert_eq!(out.singular_points.len(), 1, "{:?}", out.singular_points);
    assert_eq!(out.singular_points[0].crossings, 2, "{:?}", out.singular_points);
}
