//! Singular and near-singular points met by the exact march: locating a crossing (bisection)
//! or the narrowest point of a near-singular passage (golden-section search), both on plane
//! sections and with gradients only, and merging what the marches met into one list
//! ([`merge`]).

use super::quad::{arc, Seen};
use super::{Marcher, SingularPoint};
use glam::DVec3;

impl<'a> Marcher<'a> {
    /// The substep from `pa` (travel tangent `n`, plane offset up to `t_end`) ends with the
    /// sign of k_raw·n flipped: bisect on that sign along the plane sections and return the
    /// point of least σ met, its σ and its plane offset. A true crossing gives σ ≈ 0 there; a
    /// substep that jumped a narrow gap onto another branch gives σ ≥ the passage's σ_min.
    pub(super) fn locate_crossing(&self, pa: DVec3, n: DVec3, t_end: f64, sign_a: f64) -> (DVec3, f64, f64) {
        let (mut lo, mut hi) = (0.0, t_end * 1.05);
        let mut best = (pa, f64::INFINITY, 0.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let guess = pa + mid * n;
            match self.curve.solve_on_plane(guess, pa, n, mid) {
                Some((p, k, sig)) => {
                    if sig < best.1 {
                        best = (p, sig, mid);
                    }
                    if (k.dot(n) >= 0.0) == (sign_a > 0.0) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                None => hi = mid,
            }
            if hi - lo < 1e-13 {
                break;
            }
        }
        best
    }

    /// σ has a minimum inside the accepted substep from `pa` (travel tangent `n`, curvature
    /// vector `c`) to plane offset `t_end`: golden-section search of σ over the plane sections.
    /// Returns the point, its σ and its plane offset.
    pub(super) fn locate_passage(&self, pa: DVec3, n: DVec3, c: DVec3, t_end: f64) -> (DVec3, f64, f64) {
        const G: f64 = 0.618_033_988_749_894_9;
        let eval = |t: f64| {
            let guess = pa + t * n + 0.5 * t * t * c;
            self.curve.solve_on_plane(guess, pa, n, t).map_or((pa, f64::INFINITY), |(p, _, s)| (p, s))
        };
        let (mut a, mut b) = (0.0, t_end);
        let mut x1 = b - G * (b - a);
        let mut x2 = a + G * (b - a);
        let (mut f1, mut f2) = (eval(x1), eval(x2));
        for _ in 0..80 {
            if b - a <= 1e-12 * t_end.abs() {
                break;
            }
            if f1.1 <= f2.1 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - G * (b - a);
                f1 = eval(x1);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + G * (b - a);
                f2 = eval(x2);
            }
        }
        if f1.1 <= f2.1 {
            (f1.0, f1.1, x1)
        } else {
            (f2.0, f2.1, x2)
        }
    }

    /// Record a singular point (`crossing`: the crossing rule was applied) or a near-singular
    /// passage at plane offset `t` from `pa`, with its arc length from the start.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn record(
        &mut self,
        (p, sigma, t): (DVec3, f64, f64),
        pa: DVec3,
        n: DVec3,
        c: DVec3,
        s_at_a: f64,
        dir: f64,
        crossing: bool,
    ) {
        let ds = arc(self.curve, pa, n, c, 0.3 / t.abs(), t, &mut Seen::default()).map_or(t, |(s, _)| s);
        self.singular.push(SingularPoint {
            p,
            s: s_at_a + dir * ds,
            sigma: sigma.max(0.0),
            crossing,
            crossings: 1,
        });
    }
}

/// Merge the singular points met by several sequences' marches (`seqs`, each in the order met):
/// points closer than `tol` are one point, listed once with the least σ, the arc length where
/// it was first met, `crossing` if the crossing rule was applied there by any march, and
/// `crossings` = the most times one sequence met it. Sorted by |s|.
pub fn merge(seqs: &[&[SingularPoint]], tol: f64) -> Vec<SingularPoint> {
    let mut out: Vec<SingularPoint> = Vec::new();
    for seq in seqs {
        let mut count = vec![0usize; out.len()];
        for ev in seq.iter() {
            match out.iter().position(|q| (q.p - ev.p).length() <= tol) {
                Some(i) => {
                    let q = &mut out[i];
                    if ev.sigma < q.sigma {
                        q.sigma = ev.sigma;
                        q.p = ev.p;
                    }
                    q.crossing |= ev.crossing;
                    count[i] += 1;
                }
                None => {
                    out.push(SingularPoint { crossings: 0, ..*ev });
                    count.push(1);
                }
            }
        }
        for (q, c) in out.iter_mut().zip(count) {
            q.crossings = q.crossings.max(c);
        }
    }
    out.sort_by(|a, b| a.s.abs().total_cmp(&b.s.abs()));
    out
}
