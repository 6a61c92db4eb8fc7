//! The IK tests: FK round trips, limits, the flip guard, reach clamping, soft reach, the automatic
//! placement and degenerate inputs (the `arm` JSON tests are in `crate::scene::arm`).

use super::config::rest_axis;
use super::geom::angle;
use super::solver::{Rig, SWIVEL_RATE};
use super::*;
use glam::{DMat3, DQuat, DVec3};
use proptest::prelude::*;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};

#[path = "../../tests/common/mod.rs"]
mod common;
use common::Rng;

fn wide(mut cfg: ArmConfig) -> ArmConfig {
    cfg.limits = Limits { elbow: [0.0, 180.0], shoulder_cone: 180.0, wrist_cone: 180.0 };
    cfg
}

fn target(p: DVec3, k: DVec3) -> Target {
    Target { p, k, c: DVec3::ZERO }
}

fn quat_angle(q: DQuat) -> f64 {
    2.0 * q.xyz().length().atan2(q.w.abs())
}

/// Upper arm, forearm and hand directions measured from the joint positions.
fn dirs(p: &ArmPose) -> [DVec3; 3] {
    [p.elbow - p.shoulder, p.wrist - p.elbow, p.tip - p.wrist].map(|v| v.normalize_or_zero())
}

/// Every limit, measured on the positions (degrees, tolerance 1e-9°).
fn check_limits(cfg: &ArmConfig, p: &ArmPose) -> Result<(), String> {
    let [u, f, h] = dirs(p);
    let (flex, sh, wr) =
        (angle(u, f).to_degrees(), angle(u, rest_axis(cfg)).to_degrees(), angle(f, h).to_degrees());
    let [lo, hi] = cfg.limits.elbow;
    let tol = 1e-9;
    let all = [p.shoulder, p.elbow, p.wrist, p.tip];
    if !all.iter().all(|v| v.is_finite()) || !p.swivel.is_finite() || p.distance.is_nan() {
        return Err(format!("non-finite pose {p:?}"));
    }
    if flex < lo - tol || flex > hi + tol || (flex - p.elbow_flexion_deg).abs() > 1e-6 {
        return Err(format!("elbow {flex} (reported {}) outside [{lo}, {hi}]", p.elbow_flexion_deg));
    }
    if sh > cfg.limits.shoulder_cone + tol {
        return Err(format!("shoulder {sh} > {}", cfg.limits.shoulder_cone));
    }
    if wr > cfg.limits.wrist_cone + tol {
        return Err(format!("wrist {wr} > {}", cfg.limits.wrist_cone));
    }
    Ok(())
}

fn fk_error(cfg: &ArmConfig, p: &ArmPose) -> f64 {
    let f = fk(cfg, &p.rotations);
    [p.shoulder, p.elbow, p.wrist, p.tip].iter().zip(f).map(|(a, b)| a.distance(b)).fold(0.0, f64::max)
}

static MAX_FK_ERR: AtomicU64 = AtomicU64::new(0);

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]
    /// fk(solve(t).rotations) = joint positions and tip = p (within 1e-9) for reachable targets.
    #[test]
    fn fk_reproduces_pose_and_reaches_target(
        l in prop::array::uniform3(0.3f64..2.0), wdir in prop::array::uniform3(-1f64..1.0),
        frac in 0.01f64..0.99, k in prop::array::uniform3(-1f64..1.0), c in prop::array::uniform3(-2f64..2.0),
        mode in 0usize..3, pole in prop::array::uniform3(-1f64..1.0), base in prop::array::uniform3(-5f64..5.0),
        rest in prop::array::uniform3(-1f64..1.0), hand_dir in prop::array::uniform3(-1f64..1.0),
    ) {
        let (wdir, k, c) = (DVec3::from(wdir), DVec3::from(k), DVec3::from(c));
        prop_assume!(wdir.length() > 0.1 && k.length() > 0.1 && DVec3::from(pole).length() > 0.1);
        prop_assume!(DVec3::from(rest).length() > 0.1 && DVec3::from(hand_dir).length() > 0.1);
        let mut cfg = wide(ArmConfig::new(DVec3::from(base), [l[0], l[1], l[2] * 0.5]));
        cfg.pole = DVec3::from(pole);
        cfg.rest_dir = DVec3::from(rest);
        cfg.hand_dir = DVec3::from(hand_dir);
        cfg.hand = [HandMode::Tangent, HandMode::Fixed, HandMode::Frenet][mode];
        // The hand direction as documented, computed independently of the solver.
        let h = match cfg.hand {
            HandMode::Tangent => k.normalize(),
            HandMode::Fixed => cfg.hand_dir.normalize(),
            HandMode::Frenet => (k.normalize() + cfg.lengths[2] * c).normalize(),
        };
        prop_assume!(h.is_finite());
        let [l0, l1, l2] = cfg.lengths;
        let d = (l0 - l1).abs() + frac * (l0 + l1 - (l0 - l1).abs());
        let p = cfg.base + wdir.normalize() * d + l2 * h;
        let pose = solve(&cfg, &Target { p, k, c }, None);
        let err = fk_error(&cfg, &pose).max(pose.tip.distance(p));
        if err > f64::from_bits(MAX_FK_ERR.fetch_max(err.to_bits(), Ordering::Relaxed)) {
            eprintln!("max FK/tip error so far: {err:e}");
        }
        prop_assert!(err < 1e-9, "error {err}");
        prop_assert!(pose.reached && pose.distance < 1e-9);
        prop_assert!((pose.tip - pose.wrist).normalize().distance(h) < 1e-9);
        for j in 0..3 {
            let back = euler_to_quat(pose.euler_deg[j]);
            prop_assert!(quat_angle(back * pose.rotations[j].inverse()) < 1e-9);
        }
    }
}

#[test]
fn euler_is_rz_rx_ry_and_round_trips() {
    let mut rng = Rng(7);
    let mut cases: Vec<[f64; 3]> = (0..2000)
        .map(|_| [rng.range(-180.0, 180.0), rng.range(-90.0, 90.0), rng.range(-180.0, 180.0)])
        .collect();
    cases.extend([[30.0, 90.0, 20.0], [-75.0, -90.0, 110.0], [0.0, 0.0, 0.0], [180.0, 45.0, -180.0]]);
    for e in cases {
        let [z, x, y] = e.map(f64::to_radians);
        let m = DMat3::from_rotation_z(z) * DMat3::from_rotation_x(x) * DMat3::from_rotation_y(y);
        let q = euler_to_quat(e);
        assert!(quat_angle(q * DQuat::from_mat3(&m).inverse()) < 1e-12);
        let back = euler_to_quat(quat_to_euler(q));
        assert!(quat_angle(back * q.inverse()) < 1e-12, "{e:?} -> {:?}", quat_to_euler(q));
        if x.abs() < 89f64.to_radians() && z.abs() < PI - 1e-9 && y.abs() < PI - 1e-9 {
            let r = quat_to_euler(q);
            assert!((0..3).all(|i| (r[i] - e[i]).abs() < 1e-9), "{e:?} -> {r:?}");
        }
    }
}

#[test]
fn straight_rest_target_gives_identity_rotations() {
    let cfg = ArmConfig::new(DVec3::new(1.0, 2.0, 3.0), [1.0, 0.8, 0.3]);
    let pose = solve(&cfg, &target(cfg.base + DVec3::X * 2.1, DVec3::X), None);
    assert!(pose.reached && pose.elbow_flexion_deg.abs() < 1e-9 && pose.swivel.abs() < 1e-12);
    for q in pose.rotations {
        assert!(quat_angle(q) < 1e-9, "{q:?}");
    }
    // A straight arm keeps the pole-defined bend plane: bend axis = n × a = (−z) × x = −y.
    let pose = solve(&cfg, &target(cfg.base + DVec3::Y * 3.0, DVec3::Y), None);
    assert!(pose.elbow_flexion_deg.abs() < 1e-9);
    let b = pose.rotations[0] * Rig::new(&cfg).b0;
    assert!(b.distance(DVec3::X) < 1e-12, "{b}");
}

/// Sweep the tip along the line (x, y_off, −1.5), x ∈ [−1, 1], hand fixed along −z, so the
/// wrist runs along (x, y_off, −1.2) and crosses the shoulder→pole axis (0, 0, −t) when
/// y_off = 0. Per frame, δ = the shoulder→wrist axis' angular step; returns the maxima of
/// [joint rotation / δ, joint rotation (rad), bend-direction turn / δ, bend turn (rad)].
fn sweep(y_off: f64, guard: bool) -> [f64; 4] {
    let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.3]);
    cfg.hand = HandMode::Fixed;
    cfg.hand_dir = -DVec3::Z;
    let b0 = Rig::new(&cfg).b0;
    let targets: Vec<Target> =
        (0..=2000).map(|i| target(DVec3::new(-1.0 + 0.001 * i as f64, y_off, -1.5), DVec3::X)).collect();
    let poses: Vec<ArmPose> = if guard {
        solve_sequence(&cfg, &targets)
    } else {
        targets.iter().map(|t| solve(&cfg, t, None)).collect()
    };
    let axis = |p: &ArmPose| (p.wrist - p.shoulder).normalize();
    let bend = |p: &ArmPose| axis(p).cross(p.rotations[0] * b0).normalize();
    let mut max = [0.0f64; 4];
    for w in poses.windows(2) {
        assert!(w[1].reached && check_limits(&cfg, &w[1]).is_ok());
        let delta = angle(axis(&w[0]), axis(&w[1]));
        let joint =
            (0..3).map(|j| quat_angle(w[1].rotations[j] * w[0].rotations[j].inverse())).fold(0.0, f64::max);
        let turn = angle(bend(&w[0]), bend(&w[1]));
        for (m, x) in max.iter_mut().zip([joint / delta, joint, turn / delta, turn]) {
            *m = m.max(x);
        }
    }
    max
}

#[test]
fn pole_sweep_never_flips_and_rotations_stay_bounded() {
    for y_off in [0.0, 1e-4, 0.01, 0.05] {
        let [rot, rot_abs, turn, turn_abs] = sweep(y_off, true);
        eprintln!(
            "pole sweep y_off {y_off}: max joint rotation {rot:.3}·δ ({rot_abs:.2e} rad), \
             bend turn {turn:.3}·δ ({turn_abs:.2e} rad)"
        );
        // The swivel turns at most 4δ and the axis moves δ: the bend direction turns ≤ 5δ.
        assert!(turn <= SWIVEL_RATE + 1.0 + 1e-6, "bend turned {turn}·δ");
        // A joint: the axis' δ plus the swivel's 4δ plus the change of the shoulder angle α.
        assert!(rot <= 6.0, "joint rotated {rot}·δ");
    }
    // Without the previous frame the elbow flips to the other side at the crossing.
    for y_off in [0.0, 1e-4] {
        let [.., flip] = sweep(y_off, false);
        eprintln!("pole sweep y_off {y_off} without prev: bend turn {flip:.3} rad in one frame");
        assert!(flip > 1.0, "no flip without the guard: {flip}");
    }
}

#[test]
fn far_and_near_targets_are_clamped_with_closed_form_distance() {
    let mut rng = Rng(3);
    for i in 0..200 {
        let dir = rng.unit();
        let mut cfg = ArmConfig::new(DVec3::new(0.5, -1.0, 2.0), [1.0, 0.8, 0.3]);
        if i % 2 == 0 {
            cfg.hand = HandMode::Fixed;
            cfg.hand_dir = dir * 2.0;
        }
        let dist = rng.range(2.2, 10.0);
        let pose = solve(&cfg, &target(cfg.base + dir * dist, dir), None);
        assert!(!pose.reached);
        assert!((pose.distance - (dist - 2.1)).abs() < 1e-12, "{} vs {}", pose.distance, dist - 2.1);
        assert!(pose.tip.distance(cfg.base + dir * 2.1) < 1e-12);
    }
    // Near: the default elbow max 150° gives min reach d = 2·sin 15° for equal segments; the
    // hand along the line puts the tip at d + 0.3 along it.
    let dmin = 2.0 * 15f64.to_radians().sin();
    for i in 0..200 {
        let dir = rng.unit();
        let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.3]);
        cfg.hand = HandMode::Fixed;
        cfg.hand_dir = dir;
        let dist = if i == 0 { 0.3 } else { rng.range(0.3, dmin + 0.3 - 1e-3) };
        let pose = solve(&cfg, &target(dir * dist, DVec3::ZERO), None);
        assert!(!pose.reached && check_limits(&cfg, &pose).is_ok());
        assert!((pose.distance - (dmin + 0.3 - dist)).abs() < 1e-12, "{i} {dist} {}", pose.distance);
        assert!((pose.elbow_flexion_deg - 150.0).abs() < 1e-9);
    }
}

#[test]
fn limits_hold_on_random_targets() {
    let mut rng = Rng(11);
    let (mut reached, mut total) = (0, 0);
    for case in 0..300 {
        let mut cfg = ArmConfig::new(rng.unit() * rng.range(0.0, 3.0), [0.0; 3].map(|_| rng.range(0.1, 2.0)));
        let lo = if rng.next() < 0.3 { 0.0 } else { rng.range(0.0, 60.0) };
        cfg.limits = Limits {
            elbow: [lo, rng.range(lo, 180.0)],
            shoulder_cone: if rng.next() < 0.2 { 180.0 } else { rng.range(0.0, 180.0) },
            wrist_cone: rng.range(0.0, 180.0),
        };
        cfg.pole_is_point = case % 5 == 0;
        cfg.pole = rng.unit() * rng.range(0.5, 4.0);
        cfg.hand = [HandMode::Tangent, HandMode::Fixed, HandMode::Frenet][case % 3];
        cfg.hand_dir = rng.unit();
        cfg.rest_dir = rng.unit();
        cfg.soft = if case % 4 == 0 { rng.range(0.0, 0.5) } else { 0.0 };
        let reach = cfg.lengths.iter().sum::<f64>();
        let mut prev: Option<ArmPose> = None;
        let mut p = cfg.base + rng.unit() * reach;
        for step in 0..20 {
            p = if case % 2 == 0 {
                p + rng.unit() * 0.05 * reach
            } else {
                cfg.base + rng.unit() * rng.range(0.0, 1.5) * reach
            };
            let k = if step % 7 == 3 { DVec3::ZERO } else { rng.unit() };
            let t = Target { p, k, c: rng.unit() * rng.range(0.0, 3.0) };
            let pose = solve(&cfg, &t, prev.as_ref());
            if let Err(e) = check_limits(&cfg, &pose) {
                panic!("case {case} step {step}: {e}\n{cfg:?}\n{t:?}");
            }
            assert!(fk_error(&cfg, &pose) < 1e-9);
            assert!((pose.distance - pose.tip.distance(p)).abs() < 1e-12);
            assert_eq!(pose.reached, pose.distance <= 1e-9 * reach);
            reached += pose.reached as usize;
            total += 1;
            prev = Some(pose);
        }
    }
    eprintln!("limits: {reached} of {total} random targets reached");
    assert!(reached > 100 && reached < total);
}

#[test]
fn soft_reach_has_no_pop() {
    let run = |soft: f64| {
        let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.2]);
        cfg.hand = HandMode::Fixed;
        cfg.hand_dir = DVec3::X;
        cfg.soft = soft;
        let xs: Vec<f64> = (0..=12000).map(|i| 1.4 + 1e-4 * i as f64).collect();
        let poses = solve_sequence(
            &cfg,
            &xs.iter().map(|&x| target(DVec3::new(x, 0.0, 0.0), DVec3::X)).collect::<Vec<_>>(),
        );
        let rate = poses
            .windows(2)
            .map(|w| (w[1].elbow_flexion_deg - w[0].elbow_flexion_deg).abs().to_radians() / 1e-4)
            .fold(0.0, f64::max);
        (xs, poses, rate)
    };
    let (_, _, hard) = run(0.0);
    let (xs, poses, soft) = run(0.2);
    eprintln!("max |dφ/dd|: hard {hard:.1} rad/unit, soft 0.2 {soft:.3} rad/unit");
    // d_soft = 1.6: dφ/dd there = d/(L₀L₁ sin φ) = 1.6/0.96 ≈ 1.67, and it only decreases beyond.
    assert!(soft < 1.7 && hard > 50.0);
    for (x, p) in xs.iter().zip(&poses) {
        let wrist = x - 0.2;
        assert_eq!(p.reached, wrist <= 1.6, "x {x}");
        assert!(p.elbow_flexion_deg > 0.0 && p.wrist.x < 2.0);
    }
}

#[test]
fn auto_reaches_every_point() {
    let mut rng = Rng(5);
    let helix: Vec<DVec3> = (0..500)
        .map(|i| {
            let t = i as f64 * 0.05;
            DVec3::new(t.cos() * 3.0, t.sin() * 3.0, 0.2 * t) + DVec3::new(10.0, -4.0, 7.0)
        })
        .collect();
    let cloud: Vec<DVec3> = (0..500).map(|_| rng.unit() * rng.range(0.0, 0.01)).collect();
    for pts in [helix, cloud, vec![DVec3::ONE], vec![DVec3::ONE; 3]] {
        let cfg = ArmConfig::auto(&pts);
        assert!(ArmConfig::from_json(&cfg.to_json()).as_ref() == Ok(&cfg));
        let n = pts.len();
        let targets: Vec<Target> = (0..n)
            .map(|i| {
                let k = (pts[(i + 1).min(n - 1)] - pts[i.saturating_sub(1)]).normalize_or_zero();
                target(pts[i], k)
            })
            .collect();
        for pose in solve_sequence(&cfg, &targets) {
            assert!(pose.reached, "{pose:?}");
        }
        for p in &pts {
            assert!(solve(&cfg, &target(*p, rng.unit()), None).reached);
        }
    }
    assert!(ArmConfig::auto(&[]).lengths[0] > 0.0);
}

#[test]
fn degenerate_inputs_stay_finite() {
    let mut cfg = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 0.5]);
    cfg.limits.elbow = [0.0, 180.0];
    let bad = DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 0.0);
    let junk = ArmPose { rotations: [bad; 3], ..solve(&cfg, &target(DVec3::X, DVec3::X), None) };
    for t in [
        target(DVec3::ZERO, DVec3::ZERO),
        target(DVec3::ZERO, DVec3::X),
        target(DVec3::new(0.5, 0.0, 0.0), DVec3::X),
        target(DVec3::new(0.0, 0.0, -1.0), DVec3::ZERO),
        target(DVec3::splat(f64::NAN), DVec3::X),
        Target { p: DVec3::X, k: DVec3::splat(f64::INFINITY), c: DVec3::splat(f64::NAN) },
    ] {
        for prev in [None, Some(&junk)] {
            for mode in [HandMode::Tangent, HandMode::Frenet] {
                let pose = solve(&ArmConfig { hand: mode, ..cfg.clone() }, &t, prev);
                check_limits(&cfg, &pose).unwrap();
                assert!(pose.rotations.iter().all(|q| q.is_finite()) && fk_error(&cfg, &pose) < 1e-9);
            }
        }
    }
    assert!(fk(&cfg, &[bad, DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0), DQuat::IDENTITY])
        .iter()
        .all(|v| v.is_finite()));
    let mut broken = cfg.clone();
    broken.lengths = [0.0, f64::NAN, -1.0];
    broken.pole = DVec3::ZERO;
    broken.rest_dir = DVec3::splat(f64::NAN);
    broken.limits = Limits { elbow: [f64::NAN, -5.0], shoulder_cone: f64::NAN, wrist_cone: 400.0 };
    let pose = solve(&broken, &target(DVec3::ONE, DVec3::X), None);
    assert!(pose.tip.is_finite() && pose.distance.is_finite() && !pose.reached);
}

/// `cargo test --release -- --ignored --nocapture ik_timing`
#[test]
#[ignore]
fn ik_timing() {
    let pts: Vec<DVec3> = (0..1000)
        .map(|i| {
            let t = i as f64 * 0.01;
            DVec3::new((3.0 * t).cos(), (2.0 * t).sin(), (5.0 * t).sin() * 0.5)
        })
        .collect();
    let targets: Vec<Target> =
        pts.windows(2).map(|w| Target { p: w[0], k: (w[1] - w[0]).normalize(), c: DVec3::ZERO }).collect();
    for (name, mut cfg) in [("auto", ArmConfig::auto(&pts)), ("limited", ArmConfig::auto(&pts))] {
        if name == "limited" {
            cfg.limits = Limits { elbow: [20.0, 120.0], shoulder_cone: 40.0, wrist_cone: 30.0 };
        }
        let reps = 300;
        let start = std::time::Instant::now();
        let mut acc = 0.0;
        for _ in 0..reps {
            acc += solve_sequence(&cfg, &targets).iter().map(|p| p.distance).sum::<f64>();
        }
        let ns = start.elapsed().as_nanos() as f64 / (reps * targets.len()) as f64;
        eprintln!("IK {name}: {ns:.0} ns per frame (checksum {acc:.3})");
    }
}
