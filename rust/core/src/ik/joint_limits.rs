//! Joint-limit enforcement (section 2.4 of the paper's arm, step 5 of the solve order in
//! [`crate::ik`]): the elbow-limited and soft reach, the shoulder cone ∠(u, r) ≤ `shoulder_cone`
//! and the wrist cone ∠(h, f) ≤ `wrist_cone`. No pose leaves these limits.

use super::geom::{angle, clamp_cone, perp_unit, reach_range, wrap};
use super::solver::{Arm, ArmPose, Rig};
use glam::DVec3;
use std::f64::consts::PI;

/// Most fixed-point passes for a hand that does not fit the wrist cone.
const WRIST_PASSES: usize = 24;

impl Rig {
    /// Soft clamp then hard clamp of the wrist distance into the reach.
    pub(super) fn reach(&self, d: f64) -> f64 {
        let [dmin, dmax] = self.reach;
        let ds = dmax * (1.0 - self.soft);
        let w = dmax - ds;
        let d = if self.soft > 0.0 && d > ds && w > 0.0 { ds + w * (1.0 - (-(d - ds) / w).exp()) } else { d };
        d.clamp(dmin, dmax)
    }

    /// The arm and hand for tip target p: h = h_want when that fits the wrist cone; else the fixed
    /// point h = clamp(h_want, f(p − L₂h)) (Anderson-accelerated, warm-started from the previous
    /// hand); if that does not settle, the straight hand (h = f, a two-bone solve with fore
    /// L₁ + L₂) when it gets closer to p.
    pub(super) fn solve_hand(&self, p: DVec3, h_want: DVec3, prev: Option<&ArmPose>) -> (Arm, DVec3) {
        let step = |h: DVec3| {
            let arm = self.solve_arm(p - self.l[2] * h, prev, h_want);
            (clamp_cone(h_want, arm.f, self.wrist_cone, arm.b.cross(arm.f)), arm)
        };
        let (g0, arm0) = step(h_want);
        if g0 == h_want {
            return (arm0, h_want);
        }
        let mut h = prev.and_then(|q| (q.tip - q.wrist).try_normalize()).unwrap_or(h_want);
        let (mut gh, mut arm) = if h == h_want { (g0, arm0) } else { step(h) };
        let mut best = (f64::INFINITY, h, arm);
        let mut last: Option<(DVec3, DVec3)> = None;
        let mut stalled = 0;
        for _ in 0..WRIST_PASSES {
            let r = gh - h;
            stalled = if r.length() < 0.5 * best.0 { 0 } else { stalled + 1 };
            if r.length() < best.0 {
                best = (r.length(), h, arm);
            }
            if r.length() <= 1e-15 || stalled == 4 {
                break;
            }
            let next = match last {
                Some((h0, g0)) => {
                    let dr = r - (g0 - h0);
                    let den = dr.length_squared();
                    if den > 0.0 {
                        gh - r.dot(dr) / den * (gh - g0)
                    } else {
                        gh
                    }
                }
                None => gh,
            };
            last = Some((h, gh));
            h = next.try_normalize().unwrap_or(gh);
            (gh, arm) = step(h);
        }
        let (res, h, arm) = best;
        let h = clamp_cone(h, arm.f, self.wrist_cone, arm.b.cross(arm.f));
        if res > 1e-12 {
            let tip = |a: &Arm, h: DVec3| self.s + self.l[0] * a.u + self.l[1] * a.f + self.l[2] * h;
            let [l0, l1, l2] = self.l;
            let straight =
                Rig { l: [l0, l1 + l2, 0.0], reach: reach_range([l0, l1 + l2, 0.0], self.phi), ..*self };
            let s_arm = straight.solve_arm(p, prev, h_want);
            if tip(&s_arm, s_arm.f).distance(p) < tip(&arm, h).distance(p) {
                return (s_arm, s_arm.f);
            }
        }
        (arm, h)
    }

    /// The arm for wrist target `wt` when the pole's upper arm u = a·cos α + n·sin α (axis a, bend
    /// direction n, (cos α, sin α) = `cs`, flexion φ) leaves the shoulder cone: first the
    /// smallest swivel turn about a that brings u onto the cone; if none does, u is clamped onto
    /// the cone (toward its best swivel) and the forearm is aimed at `wt` within the elbow range.
    pub(super) fn fit_shoulder_cone(
        &self,
        wt: DVec3,
        a: DVec3,
        mut n: DVec3,
        cs: (f64, f64),
        phi: f64,
    ) -> Arm {
        let (ca, sa) = cs;
        let l0 = self.l[0];
        // Turn the swivel ψ about a: u·r = A + B·cos(ψ − ψr) must reach cos(cone).
        let m = a.cross(n);
        let (cn, cm) = (n.dot(self.r), m.dot(self.r));
        let (big_a, big_b, cos_c) = (ca * a.dot(self.r), sa * cn.hypot(cm), self.shoulder_cone.cos());
        let psi_r = cm.atan2(cn);
        if big_b > 1e-12 && big_a + big_b >= cos_c {
            let spread = (((cos_c - big_a) / big_b).clamp(-1.0, 1.0).acos() - 1e-12).max(0.0);
            let (lo, hi) = (wrap(psi_r - spread), wrap(psi_r + spread));
            let psi = if lo.abs() <= hi.abs() { lo } else { hi };
            let nn = n * psi.cos() + m * psi.sin();
            let u = a * ca + nn * sa;
            if angle(u, self.r) <= self.shoulder_cone {
                return Arm::new(u, nn.cross(a), phi);
            }
        }
        // Infeasible: the upper arm closest to r, clamped onto the cone; aim the forearm at wt.
        if big_b > 1e-12 {
            n = n * psi_r.cos() + m * psi_r.sin();
        }
        let side = perp_unit(a * ca + n * sa, self.r).unwrap_or(self.n0);
        let u = clamp_cone(a * ca + n * sa, self.r, self.shoulder_cone, side);
        let g = wt - (self.s + l0 * u);
        let b_pref = n.cross(a);
        let (b, phi) = match u.cross(g).try_normalize() {
            Some(b) if u.cross(g).length() > 1e-12 * g.length() => (b, angle(u, g)),
            _ if g.dot(u) < 0.0 => (b_pref, PI),
            _ => (b_pref, 0.0),
        };
        Arm::new(u, b, phi.clamp(self.phi[0], self.phi[1]))
    }
}
