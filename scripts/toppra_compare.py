#!/usr/bin/env python3
"""Compare `velocurve fit` with toppra (the TOPP-RA authors' implementation, PyPI `toppra`).

    pip install toppra
    cargo build --release -p velocurve-cli
    python3 scripts/toppra_compare.py            # prints the table of README "## Feasible timing"

For each curve (Viviani's curve, an ellipse) and each model:
- path model: `speed`, `tangential_acceleration`, `normal_acceleration`;
- axis model: `axis_speed`, `axis_acceleration`;
it runs `velocurve fit` (one loop, rest to rest) and toppra on the same path and limits, and
prints both durations and their ratio (ours ≤ toppra × 1.002 is the target: we use the exact
arc length and curvature vector of g = q = 0, toppra a cubic spline through points of it).

toppra's input: 2001 points of the curve at equal arc length (the `linear` sequence of
`velocurve sample`, exact arc length), a cubic spline through them (`SplineInterpolator`) with
the arc length as its parameter, and 1001 grid points. Axis model: the spline in x, y, z with
`JointVelocityConstraint` and `JointAccelerationConstraint`. Path model (toppra has no norm
constraints): a one-axis path q(s) = s, so that q̇ = speed and q̈ = tangential acceleration
(`JointVelocityConstraint`, `JointAccelerationConstraint`), and the normal limit as a speed cap
√(a_n / κ(s)) (`JointVelocityConstraintVarying`) with κ = |q′ × q″| / |q′|³ of toppra's own xyz
spline.

Then our fitted scene is re-sampled at 500 fps and every limit is checked by finite differences
of the positions alone: speed |Δp|/h, acceleration vector Δ²p/h² per axis, tangential
acceleration by differences of the chord speeds, normal acceleration √(|Δ²p/h²|² − a_t²). The
"worst" column is the largest value / limit over all of them (≤ 1 + 1e-6 passes; the tangential
and normal estimates carry an O(h) decomposition error, so they pass at ≤ 1 + 1e-3).
"""

import json
import math
import os
import subprocess
import sys

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "velocurve")

CURVES = {
    # Viviani's curve with the cylinder's radius 0.98 instead of 1: sphere of radius 2 ∩ the
    # cylinder (x − 1)² + y² = 0.98², whose figure eight opens at the double point into two
    # loops; we fit the upper one. (The exact Viviani curve fits too, but re-sampling it at
    # 500 fps stops where a frame lands within ~1e-8 of the double point (2, 0, 0): "cannot
    # advance", a limitation of the sampler's crossing, not of the fit.)
    "Viviani (r = 0.98)": {
        "surfaces": {"g": "x^2 + y^2 + z^2 - 4", "q": "(x - 1)^2 + y^2 - 0.98^2"},
        "start": [0, 0, 2],
        "bounds": [[-2.3, -2.3, -2.3], [2.3, 2.3, 2.3]],
    },
    # An ellipse: the cylinder x²/4 + y² = 1 cut by the plane z = 0.3x.
    "ellipse": {
        "surfaces": {"g": "x^2/4 + y^2 - 1", "q": "z - 0.3*x"},
        "start": [2, 0, 0.6],
        "bounds": [[-2.5, -1.5, -1], [2.5, 1.5, 1]],
    },
}

MODELS = {
    "path": {"speed": 1.5, "tangential_acceleration": 2, "normal_acceleration": 1},
    "axis": {"axis_speed": [1, 0.8, 1], "axis_acceleration": [1.5, 1, 1]},
}


def velocurve(args, scene):
    out = subprocess.run([BIN] + args, input=json.dumps(scene), capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"velocurve {' '.join(args)}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def path_points(fitted, n=2000):
    """n + 1 points at equal arc length over the fitted loop (the linear sequence)."""
    scene = dict(fitted)
    scene["fps"] = n / fitted["duration"]
    out = velocurve(["sample", "-"], scene)
    lin = out["linear"]
    assert len(lin) == n + 1, len(lin)
    return np.array([s["s"] for s in lin]), np.array([s["p"] for s in lin]), out["length"]


def toppra_duration(ss, pts, limits):
    length = ss[-1]
    grid = np.linspace(0, length, 1001)
    xyz = ta.SplineInterpolator(ss, pts)
    if "axis_speed" in limits:
        v = np.array(limits["axis_speed"], dtype=float)
        a = np.array(limits["axis_acceleration"], dtype=float)
        cons = [
            constraint.JointVelocityConstraint(np.stack([-v, v], axis=1)),
            constraint.JointAccelerationConstraint(np.stack([-a, a], axis=1)),
        ]
        path = xyz
    else:
        v, at, an = limits["speed"], limits["tangential_acceleration"], limits["normal_acceleration"]

        def cap(s):
            d1, d2 = xyz(s, 1), xyz(s, 2)
            kappa = np.linalg.norm(np.cross(d1, d2)) / np.linalg.norm(d1) ** 3
            vmax = min(v, math.sqrt(an / kappa)) if kappa > 0 else v
            return np.array([[-vmax, vmax]])

        cons = [
            constraint.JointVelocityConstraint(np.array([[-v, v]])),
            constraint.JointAccelerationConstraint(np.array([[-at, at]])),
            constraint.JointVelocityConstraintVarying(cap),
        ]
        path = ta.SplineInterpolator(ss, ss[:, None])
    instance = algo.TOPPRA(cons, path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    traj = instance.compute_trajectory(0, 0)
    if traj is None:
        sys.exit("toppra found no parameterisation")
    return traj.duration


def worst_ratio(fitted, limits, fps=500):
    """The largest value / limit over finite differences of the positions at `fps`."""
    scene = dict(fitted)
    scene["fps"] = fps
    out = velocurve(["sample", "-"], scene)
    bad = [v for v in out["violations"] if v["sequence"] == "velocity"]
    p = np.array([s["p"] for s in out["velocity"]])
    h = 1.0 / fps
    vel = np.diff(p, axis=0) / h
    acc = (p[2:] - 2 * p[1:-1] + p[:-2]) / h**2
    speed = np.linalg.norm(vel, axis=1)
    ratios = {}
    if "speed" in limits:
        ratios["speed"] = speed.max() / limits["speed"]
    if "tangential_acceleration" in limits:
        at = np.diff(speed) / h
        ratios["tangential"] = np.abs(at).max() / limits["tangential_acceleration"]
        an = np.sqrt(np.maximum(np.sum(acc**2, axis=1) - at**2, 0))
        ratios["normal"] = an.max() / limits["normal_acceleration"]
    if "axis_speed" in limits:
        ratios["axis speed"] = (np.abs(vel) / np.array(limits["axis_speed"])).max()
        ratios["axis acceleration"] = (np.abs(acc) / np.array(limits["axis_acceleration"])).max()
    return ratios, bad


def main():
    if not os.path.exists(BIN):
        sys.exit(f"{BIN} not found: run cargo build --release -p velocurve-cli")
    rows = []
    ok = True
    for cname, curve in CURVES.items():
        for mname, limits in MODELS.items():
            scene = dict(curve, speed={"knots": [[0, 1], [1, 1]]}, limits=limits)
            fitted = velocurve(["fit", "-"], scene)
            ours = fitted["duration"]
            ss, pts, length = path_points(fitted)
            theirs = toppra_duration(ss, pts, limits)
            ratios, bad = worst_ratio(fitted, limits)
            worst_name, worst = max(ratios.items(), key=lambda kv: kv[1])
            tol = 1e-3 if worst_name in ("tangential", "normal") else 1e-6
            passed = ours <= theirs * 1.002 and worst <= 1 + tol and not bad
            ok &= passed
            rows.append((cname, mname, length, ours, theirs, ours / theirs, worst_name, worst, passed))
    print("| curve | model | length | velocurve fit (s) | toppra (s) | ratio | worst limit at 500 fps (finite differences) | |")
    print("|---|---|---|---|---|---|---|---|")
    for c, m, length, ours, theirs, r, wn, w, passed in rows:
        mark = "ok" if passed else "FAILED"
        print(f"| {c} | {m} | {length:.4f} | {ours:.4f} | {theirs:.4f} | {r:.5f} | {wn} {w:.7f} | {mark} |")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
