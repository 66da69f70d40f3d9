"""§5.3, Fig 10: isothermal hydrostatic equilibrium under g_x = -g0 tanh(x/a) (physics §11.3).

c^2 d ln rho / dx = g_x gives rho_eq = rho_c cosh(x/a)^(-g0 a / c^2); for [I15]'s g0 = 2, a = 1, c = 1 that is
rho_c sech^2 x. rho_c follows from the mass between the walls at |x| = L: the scene's uniform start rho_0
over 2L, so rho_c = rho_0 2L / integral of cosh^(-n)(x/a) (rho_0 = tanh(2)/2 gives rho_c = 1 for L = 2).

The walls act on the particles that have a mirror ghost among their neighbours (`wall_layer`): [I15]
attributes the small deviation near x = +-2 to the boundary condition, and these particles are where it acts.
Measures per run: the median |rho/rho_eq - 1| over the particles outside the wall layer (the bulk) and over
those in it (beside the walls), the median residual (with its sign) at the centre (|x| < 0.25) and in the
low-density tails (|x| > 1, where rho_eq < 0.42 rho_c, outside the wall layer): [I15] finds xi = 1 low at the
centre and high in the tails, more so at beta = 0.01; the
resolution (mean_spacing, sqrt(box area / particles), and settled_count); the momentum gained since t = 0 in
units of M c (momentum_final, momentum_max, and the y component alone, momentum_y_final, momentum_y_max; see
colliding_flows). Gravity and the walls act along x, so only p_y isolates the xi term's share here; the drag
damps what it injects.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import quad

from ..kernels import get_kernel
from .snapshot import momentum_injected, pad_rows, resolution

CENTRE, TAIL = 0.25, 1.0


def profile_parameters(snap) -> dict:
    """g0, a, the index g0 a / c^2, the half width L and rho_c of the resolved scene."""
    g0 = float(snap.setting("physics.gravity.g0"))
    scale = float(snap.setting("physics.gravity.scale"))
    c = float(snap.setting("physics.eos.sound_speed"))
    lo, hi = snap.setting("box.lo"), snap.setting("box.hi")
    half = 0.5 * (float(hi[0]) - float(lo[0]))
    n = g0 * scale / (c * c)
    rho0 = float(snap.setting("initial.density"))
    integral = quad(lambda x: np.cosh(x / scale) ** -n, -half, half)[0]
    return {"g0": g0, "scale": scale, "index": n, "half_width": half, "rho_c": rho0 * 2 * half / integral}


def equilibrium_density(x, p):
    """rho_c cosh(x/a)^(-g0 a/c^2) (sech^2 x for the paper's parameters)."""
    return p["rho_c"] * np.cosh(np.asarray(x, float) / p["scale"]) ** -p["index"]


def wall_layer(snap) -> np.ndarray:
    """Whether each particle has a mirror ghost among its neighbours: some particle b's image about a wall
    x = +-L lies within R max(h_a, h_b) of it (the engine's gather-and-scatter criterion, R the kernel's
    support in units of h; physics §9), the y offset taken to its nearest periodic image."""
    x, h = snap["x"], snap["h"]
    lo, hi = (np.asarray(snap.setting(k), float) for k in ("box.lo", "box.hi"))
    reach = get_kernel(snap.kernel).support * h
    height = hi[1] - lo[1]
    layer = np.zeros(len(h), bool)
    for wall in (lo[0], hi[0]):
        near = np.abs(x[:, 0] - wall) < reach.max()
        image_x = 2.0 * wall - x[near, 0]
        dy = x[:, 1, None] - x[near, 1][None, :]
        dy -= height * np.round(dy / height)
        r2 = (x[:, 0, None] - image_x[None, :]) ** 2 + dy ** 2
        layer |= (r2 < np.maximum(reach[:, None], reach[near][None, :]) ** 2).any(axis=1)
    return layer


def run_measures(snap) -> dict:
    p = profile_parameters(snap)
    x = snap["x"][:, 0]
    residual = snap["rho"] / equilibrium_density(x, p) - 1.0
    ax = np.abs(x)
    walls = wall_layer(snap)
    return {
        "median_abs_residual_bulk": float(np.median(np.abs(residual[~walls]))),
        "median_abs_residual_walls": float(np.median(np.abs(residual[walls]))),
        "wall_layer_from": float(ax[walls].min()),
        "median_residual_centre": float(np.median(residual[ax < CENTRE])),
        "median_residual_tails": float(np.median(residual[(ax > TAIL) & ~walls])),
        "v_max": float(np.sqrt((snap["v"] ** 2).sum(axis=1)).max()),
        "x_extent": float(ax.max()), "rho_c": p["rho_c"], "t": snap.t, **resolution(snap),
        **momentum_injected(snap, float(snap.setting("physics.eos.sound_speed"))),
    }


def reduce(snapshots):
    """Figure-data for Fig 10: every particle's (x, rho, residual, 1 in the wall layer else 0), per run, and rho_eq."""
    runs, xs, rhos, res, walls = [], [], [], [], []
    for snap in snapshots:
        p = profile_parameters(snap)
        x = snap["x"][:, 0]
        xs.append(x)
        rhos.append(snap["rho"])
        res.append(snap["rho"] / equilibrium_density(x, p) - 1.0)
        walls.append(wall_layer(snap))
        runs.append({**snap.describe(), **run_measures(snap)})
    p = profile_parameters(snapshots[0])
    x_eq = np.linspace(-p["half_width"], p["half_width"], 801)
    arrays = {"x": pad_rows(xs), "rho": pad_rows(rhos), "residual": pad_rows(res), "wall_layer": pad_rows(walls), "x_eq": x_eq, "rho_eq": equilibrium_density(x_eq, p)}
    return {"kind": "hydrostatic", **p}, arrays, {"runs": runs}
