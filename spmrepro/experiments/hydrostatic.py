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

import math
from typing import NamedTuple

import numpy as np
from scipy.integrate import quad

from ..kernels import get_kernel
from ..sim.neighbours import make_ghosts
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
    """Whether each particle has a mirror ghost among its neighbours: the image of some particle b about a wall
    lies within R max(h_a, h_b) of it (the engine's gather-and-scatter criterion, R the kernel's support in
    units of h; physics §9). The images are the engine's own (`make_ghosts`), corners included."""
    x, h = snap["x"], snap["h"]
    reach = get_kernel(snap.kernel).support * h
    ghosts = make_ghosts(x, snap.box, float(reach.max()))
    mirror = ghosts.flip[:, 0] != 0
    image, parent = ghosts.x[mirror], ghosts.parent[mirror]
    r2 = ((x[:, None, :] - image[None, :, :]) ** 2).sum(axis=2)
    return (r2 < np.maximum(reach[:, None], reach[parent][None, :]) ** 2).any(axis=1)


class Profile(NamedTuple):
    """One run's density profile against rho_eq: each particle's x, residual rho/rho_eq - 1 and wall-layer flag."""

    params: dict
    x: np.ndarray
    residual: np.ndarray
    walls: np.ndarray


def profile(snap) -> Profile:
    p = profile_parameters(snap)
    x = snap["x"][:, 0]
    return Profile(p, x, snap["rho"] / equilibrium_density(x, p) - 1.0, wall_layer(snap))


def run_measures(snap, prof: Profile | None = None) -> dict:
    """The run's measures (module docstring); `prof`: its `profile`, if already computed."""
    p, x, residual, walls = prof or profile(snap)
    ax = np.abs(x)
    return {
        "median_abs_residual_bulk": float(np.median(np.abs(residual[~walls]))),
        "median_abs_residual_walls": float(np.median(np.abs(residual[walls]))) if walls.any() else math.nan,
        "wall_layer_from": float(ax[walls].min()) if walls.any() else math.nan,
        "median_residual_centre": float(np.median(residual[ax < CENTRE])),
        "median_residual_tails": float(np.median(residual[(ax > TAIL) & ~walls])),
        "v_max": float(np.sqrt((snap["v"] ** 2).sum(axis=1)).max()),
        "x_extent": float(ax.max()), "rho_c": p["rho_c"], "t": snap.t, **resolution(snap),
        **momentum_injected(snap, float(snap.setting("physics.eos.sound_speed"))),
    }


def reduce(snapshots):
    """Figure-data for Fig 10: every particle's (x, rho, residual, 1 in the wall layer else 0), per run, and rho_eq."""
    runs, xs, rhos, res, walls = [], [], [], [], []
    profiles = [profile(snap) for snap in snapshots]
    for snap, prof in zip(snapshots, profiles):
        xs.append(prof.x)
        rhos.append(snap["rho"])
        res.append(prof.residual)
        walls.append(prof.walls)
        runs.append({**snap.describe(), **run_measures(snap, prof)})
    p = profiles[0].params
    x_eq = np.linspace(-p["half_width"], p["half_width"], 801)
    arrays = {"x": pad_rows(xs), "rho": pad_rows(rhos), "residual": pad_rows(res), "wall_layer": pad_rows(walls), "x_eq": x_eq, "rho_eq": equilibrium_density(x_eq, p)}
    return {"kind": "hydrostatic", **p}, arrays, {"runs": runs}
