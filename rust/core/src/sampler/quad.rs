//! Plane-section quadrature, the core of the exact march ([`super::march`]): the curve near a
//! point pa with travel tangent n is parametrised by σ = n·(x − pa); the arc length is
//! S(σ) = ∫₀^σ dσ'/|k·n| (eq. 3's k), integrated by Gauss–Legendre on curve points found by
//! Newton on g = q = 0, n·(x − pa) = σ ([`Curve::solve_on_plane`](crate::curve::Curve::solve_on_plane)).
//!
//! Every quadrature also reports what it saw between its nodes ([`Seen`]): the largest
//! curvature estimate |Δk|/|Δp| between consecutive nodes, the largest Newton correction of a
//! node relative to the node spacing, and the least σ. The march uses these to reject a substep
//! inside which the geometry changed (see the substep control in `march.rs`). They cost no
//! evaluation beyond the nodes themselves.
//!
//! These are functions of the curve alone; the march ([`super::march`]) calls them, and they know
//! nothing of it.

use crate::curve::Curve;
use glam::DVec3;

/// Gauss–Legendre nodes (positive half) and weights on [−1, 1], for 3, 4 and 6 points.
const GL3: [(f64, f64); 2] =
    [(0.0, 0.888_888_888_888_889), (0.774_596_669_241_483_4, 0.555_555_555_555_555_6)];
const GL4: [(f64, f64); 2] =
    [(0.339_981_043_584_856_3, 0.652_145_154_862_546_1), (0.861_136_311_594_052_6, 0.347_854_845_137_453_9)];
const GL6: [(f64, f64); 3] = [
    (0.238_619_186_083_196_9, 0.467_913_934_572_691),
    (0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (0.932_469_514_203_152, 0.171_324_492_379_170_4),
];

/// The Gauss–Legendre rule for a substep with κh = `kh`: the m-point rule's error on
/// S(σ) = ∫ dσ/|k·n| is about c_m (κh)^{2m} h, so 3 points suffice below κh = 0.003, 4 below
/// 0.06 and 6 up to the substep limit (0.3; accepted up to 0.45 when κ grows inside the
/// substep), each keeping the relative error under ~1e-15 (~1e-13 at 0.45).
fn rule(kh: f64) -> (&'static [(f64, f64)], bool) {
    if kh <= 0.003 {
        (&GL3, true)
    } else if kh <= 0.06 {
        (&GL4, false)
    } else {
        (&GL6, false)
    }
}

/// Points of the rule for κh = `kh`.
pub(super) fn rule_points(kh: f64) -> usize {
    let (half, has_centre) = rule(kh);
    2 * half.len() - usize::from(has_centre)
}

/// A solved quadrature node: its σ, the curve point and the unit tangent oriented along n.
#[derive(Clone, Copy, Debug)]
pub(super) struct Node {
    pub sigma: f64,
    pub p: DVec3,
    pub k: DVec3,
    /// ±1: eq. (3)'s raw k (∇g×∇q normalised) is `raw * k`.
    pub raw: f64,
    /// The singularity measure at `p`.
    pub sig: f64,
}

/// What a quadrature saw between its nodes (from the start point to the end node).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Seen {
    /// Largest |k_{i+1} − k_i| / |p_{i+1} − p_i| over consecutive nodes: the curvature inside
    /// the substep, which κ at its start does not see.
    pub kappa: f64,
    /// Points of the Gauss–Legendre rule used.
    pub points: usize,
    /// Largest |p_i − seed_i| / |p_i − p_{i−1}|: a node far from its second-order seed was
    /// found on another branch (Newton jumped a narrow gap).
    pub seed: f64,
    /// Least σ at the nodes.
    pub sigma: f64,
}

impl Seen {
    pub(super) fn new() -> Seen {
        Seen { kappa: 0.0, seed: 0.0, sigma: f64::INFINITY, points: 0 }
    }
    fn add(&mut self, prev: &Node, node: &Node, guess: DVec3) {
        let dp = (node.p - prev.p).length();
        // Spacings near rounding say nothing about the curve.
        if dp > 1e-11 * (1.0 + node.p.length()) {
            let kappa = (node.k - prev.k).length() / dp;
            self.kappa = self.kappa.max(kappa);
            self.seed = self.seed.max((node.p - guess).length() / dp);
        }
        self.sigma = self.sigma.min(node.sig);
    }
}

/// One substep's result: the end point, the unit k there (eq. 3, raw sign) and what was seen.
#[derive(Clone, Copy, Debug)]
pub(super) struct Substep {
    pub p: DVec3,
    pub k: DVec3,
    pub seen: Seen,
}

/// S(σ) = ∫₀^σ dσ'/|k·n| by Gauss–Legendre (see [`rule`]). The nodes are solved in order
/// along the curve, each seeded by a second-order step from the previous one
/// (p + τk + ½τ²c, τ = Δσ/|k·n|), so that Newton needs two iterations. Returns S and the last
/// node (σ, point, k oriented along n), which seeds the end point.
///
/// `rate` (≥ κ = |c|) picks the rule: the substep's limiting rate, 0.3/h for a substep limited
/// by the near-singularity rule (`march.rs`), κ otherwise.
pub(super) fn arc(
    curve: &Curve,
    pa: DVec3,
    n: DVec3,
    c: DVec3,
    rate: f64,
    sigma: f64,
    seen: &mut Seen,
) -> Option<(f64, Node)> {
    let (half, has_centre) = rule(sigma.abs() * rate.max(c.length()));
    seen.points = rule_points(sigma.abs() * rate.max(c.length()));
    let mut sum = 0.0;
    let mut prev = Node { sigma: 0.0, p: pa, k: n, raw: 1.0, sig: f64::INFINITY };
    // Nodes in increasing x: the negative half reversed, the centre, the positive half.
    let neg = half.iter().rev().filter(|(x, _)| *x > 0.0).map(|&(x, w)| (-x, w));
    let pos = half.iter().filter(|(x, _)| *x > 0.0 || has_centre).copied();
    for (x, w) in neg.chain(pos) {
        let node = next_node(curve, &prev, pa, n, c, 0.5 * sigma * (1.0 + x), seen)?;
        sum += w / node.k.dot(n);
        prev = node;
    }
    Some((0.5 * sigma * sum, prev))
}

/// The curve point on the plane n·(x − pa) = σ, seeded from the node `prev`.
pub(super) fn next_node(
    curve: &Curve,
    prev: &Node,
    pa: DVec3,
    n: DVec3,
    c: DVec3,
    sigma: f64,
    seen: &mut Seen,
) -> Option<Node> {
    let tau = (sigma - prev.sigma) / prev.k.dot(n);
    let guess = prev.p + tau * prev.k + 0.5 * tau * tau * c;
    let (p, k, sig) = curve.solve_on_plane(guess, pa, n, sigma)?;
    let raw = if k.dot(n) >= 0.0 { 1.0 } else { -1.0 };
    let k = raw * k;
    let node = Node { sigma, p, k, raw, sig };
    seen.add(prev, &node, guess);
    (k.dot(n) > 0.2).then_some(node)
}

/// One substep of arc length `h` from `pa` along the unit tangent `n`; `c` is the
/// curvature vector at `pa`, `rate` picks the quadrature rule ([`arc`]). Returns the
/// end point, the unit k (eq. 3, raw sign) there and what the last quadrature saw.
pub(super) fn substep(curve: &Curve, pa: DVec3, n: DVec3, c: DVec3, rate: f64, h: f64) -> Option<Substep> {
    let kappa2 = c.length_squared();
    let mut sigma = h - kappa2 * h * h * h / 6.0;
    for _ in 0..6 {
        let mut seen = Seen::new();
        let (s, last) = arc(curve, pa, n, c, rate, sigma, &mut seen)?;
        let end = next_node(curve, &last, pa, n, c, sigma, &mut seen)?;
        let kn = end.k.dot(n);
        // f = dS/dσ = 1/(k·n), f' = −(c·n)/(k·n)³ (c at the end approximated by c at pa).
        let f = 1.0 / kn;
        let fp = -c.dot(n) / (kn * kn * kn);
        let r = h - s;
        // Solve r = f δ + ½ f' δ² for the small root δ.
        let d0 = r / f;
        let d = d0 - 0.5 * fp * d0 * d0 / f;
        if d.abs() <= 1e-5 * h {
            let fin = if d == 0.0 {
                end
            } else {
                // The last correction is tiny: its node spacing says nothing about the curve.
                next_node(curve, &end, pa, n, c, sigma + d, &mut Seen::new())?
            };
            // Return k with the raw sign of eq. (3), as the caller tracks orientation.
            return Some(Substep { p: fin.p, k: fin.raw * fin.k, seen });
        }
        sigma += d;
    }
    None
}
