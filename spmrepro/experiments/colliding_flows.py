"""§5.2, Fig 9: colliding isothermal flows along B against the exact two-shock solution (physics §11.2).

Gas at density rho_1 flows at +-u towards x = 0 (u = 3.75, c = 1). B is parallel to the shock normal, so the
exact solution is the hydrodynamic one: two isothermal shocks moving out at V with
    V (u + V) = c^2,  V = (sqrt(u^2 + 4 c^2) - u)/2 = 0.25,  rho_2 / rho_1 = ((u + V)/c)^2 = 16,
gas at rest between them, shocks at +-V t (+-0.05 at t = 0.2).

Measures per run (the analysis window is |x| < 1; the scene's periodic seam lies further out):
  plateau_mean, plateau_std   rho over the particles with |x| < 0.03 (physics §11.7)
  disturbance_x               outermost |x| < 1 where |rho/rho_1 - 1| > 5 % (settled particles scatter by
                              ~1e-3, the jump is 15)
  disturbance_x_left, _right  the same on each side (x < 0, x > 0): the two fronts are two samples of the
                              settled particles, so their difference measures the front's noise
  h_upstream                  median h of the upstream particles (0.5 < |x| < 1), the resolution scale
  ahead_deviation             the largest |rho/rho_1 - 1| more than AHEAD_H upstream h ahead of the exact shock
                              (|x| > V t + AHEAD_H h_upstream, |x| < 1): how large a disturbance runs ahead of
                              the shock's own profile. AHEAD_H = 4: a sharp slab at 16 raises an upstream
                              particle's density by 5 % out to 1.9 h (W_tG: 1/300 of its kernel's weight on the
                              slab), plus one upstream spacing (0.83 h, the granularity) and about one h of
                              shock width
  disturbance_speed           disturbance_x / t + u: the speed, relative to the inflowing gas, of the fastest
                              signal the collision sent upstream. The shock alone gives u + V = 4; [I15] finds
                              waves faster than u = 3.75 against the flow for xi = 1 at beta = 0.01, and the
                              linear analysis bounds their speed by the compressible mode's maximum (~ c_a/2).
  mean_spacing, settled_count the resolution: sqrt(box area / particles), particles.settled.count
  momentum_final, _max        |p(t) - p(0)| / (M u), at the end and the largest over the run (M the total
  momentum_y_final, _max      mass; _y: the y component alone). The box is periodic and no external force
                              acts, so momentum changes only by the xi term, which by construction does not
                              conserve it
"""
from __future__ import annotations

import math

import numpy as np

from .snapshot import momentum_injected, pad_rows, resolution

WINDOW = 1.0
PLATEAU_HALF_WIDTH = 0.03
DISTURBANCE_LEVEL = 0.05
AHEAD_H = 4.0


def shock_speed(u: float, c: float = 1.0) -> float:
    """Outward speed V of the isothermal shocks, V (u + V) = c^2."""
    return 0.5 * (math.sqrt(u * u + 4 * c * c) - u)


def exact_density(x, t, u, rho1=1.0, c=1.0):
    """rho_1 ((u + V)/c)^2 for |x| < V t, rho_1 outside."""
    V = shock_speed(u, c)
    return np.where(np.abs(np.asarray(x, float)) < V * t, rho1 * ((u + V) / c) ** 2, rho1)


def inflow(snap) -> tuple[float, float, float]:
    """(u, rho_1, c) of the resolved scene: the left state's x velocity (a side's velocity is the uniform one
    where the side leaves it out), the density, the sound speed."""
    left = snap.setting("initial.left.velocity", snap.setting("initial.velocity"))
    return (abs(float(left[0])), float(snap.setting("initial.density")),
            float(snap.setting("physics.eos.sound_speed")))


def run_measures(snap) -> dict:
    u, rho1, c = inflow(snap)
    x, rho = snap["x"][:, 0], snap["rho"]
    plateau = rho[np.abs(x) < PLATEAU_HALF_WIDTH]
    disturbed = (np.abs(x) < WINDOW) & (np.abs(rho / rho1 - 1.0) > DISTURBANCE_LEVEL)
    dist_x = float(np.abs(x[disturbed]).max()) if disturbed.any() else 0.0
    sides = {side: float(np.abs(x[disturbed & pick]).max()) if (disturbed & pick).any() else 0.0
             for side, pick in (("left", x < 0), ("right", x > 0))}
    V = shock_speed(u, c)
    B = snap["B"]
    b2 = float(np.median((B * B).sum(axis=1)))
    h_upstream = float(np.median(snap["h"][(np.abs(x) > 0.5 * WINDOW) & (np.abs(x) < WINDOW)]))
    ahead = (np.abs(x) > V * snap.t + AHEAD_H * h_upstream) & (np.abs(x) < WINDOW)
    return {
        "plateau_mean": float(plateau.mean()) if plateau.size else float("nan"),
        "plateau_std": float(plateau.std()) if plateau.size else float("nan"),
        "plateau_particles": int(plateau.size),
        "plateau_exact": rho1 * ((u + V) / c) ** 2,
        "shock_x_exact": V * snap.t,
        "disturbance_x": dist_x, "disturbance_x_left": sides["left"], "disturbance_x_right": sides["right"],
        "disturbance_speed": dist_x / snap.t + u,
        "shock_speed_upstream_frame": u + V,
        "alfven_speed": math.sqrt(b2 / (4 * math.pi * rho1)),
        "h_upstream": h_upstream,
        "ahead_deviation": float(np.abs(rho[ahead] / rho1 - 1.0).max()) if ahead.any() else 0.0,
        "inflow_speed": u, "inflow_density": rho1, "t": snap.t, **resolution(snap), **momentum_injected(snap, u),
    }


def reduce(snapshots):
    """Figure-data for Fig 9: every particle's (x, rho) in the window, per run, with the measures."""
    runs, xs, rhos = [], [], []
    for snap in snapshots:
        keep = np.abs(snap["x"][:, 0]) < WINDOW
        xs.append(snap["x"][keep, 0])
        rhos.append(snap["rho"][keep])
        runs.append({**snap.describe(), **run_measures(snap)})
    first = snapshots[0]
    u, rho1, c = inflow(first)
    x_exact = np.linspace(-WINDOW, WINDOW, 2001)
    arrays = {"x": pad_rows(xs), "rho": pad_rows(rhos), "x_exact": x_exact, "rho_exact": exact_density(x_exact, first.t, u, rho1, c)}
    spec = {"kind": "colliding_flows", "t": first.t, "inflow_speed": u, "window": WINDOW}
    return spec, arrays, {"runs": runs}
