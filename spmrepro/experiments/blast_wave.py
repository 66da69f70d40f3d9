"""§6.1, Fig 11: the magnetised blast wave of [TP12] (physics §11.4) as an SPH-interpolated density map.

Map: rho(r) = sum_b m_b W(|r - x_b|, h_b) on the centres of an n x n grid over the periodic box (physics §11.7),
with the scene's kernel and every particle's own h, and periodic images.

Measures per run:
  mirror_asymmetry   max over the map of |rho(x, y) - rho(-x, y)| and |rho(x, y) - rho(x, -y)|, over max rho
                     (the set-up is symmetric under both reflections, so this is noise; physics §11.4)
  div_B_mean, div_B_max   of h |div B| / |B| over the particles (TP12: errors of 0.1-1 % with cleaning)
  disorder           spread of the nearest-neighbour distance d_1 in units of the local spacing sqrt(m/rho):
                     std(q)/mean(q) of q = d_1 / sqrt(m/rho) (0 on a perfect lattice), and the fraction of
                     particles with q < 1/2 (pairing, the signature of the tensile instability)
"""
from __future__ import annotations

import math

import numba
import numpy as np
from scipy.spatial import cKDTree

from ..kernels import get_kernel, shape


@numba.njit(cache=True)
def _interpolate(x, weight, h, kid, cnorm, support, lo, length, periodic, out):
    """Scatter weight_b W(|r - x_b|, h_b) onto the cell centres of the nx x ny grid `out` over the box (zeroed
    first); along a periodic axis with the periodic images, along a wall axis only the cells inside."""
    nx, ny = out.shape
    cell_x, cell_y = length[0] / nx, length[1] / ny
    out[:, :] = 0.0
    for b in range(x.shape[0]):
        reach = support * h[b]
        w0 = cnorm * weight[b] / (h[b] * h[b])
        fx = (x[b, 0] - lo[0]) / cell_x - 0.5
        fy = (x[b, 1] - lo[1]) / cell_y - 0.5
        i0, i1 = int(math.floor(fx - reach / cell_x)), int(math.ceil(fx + reach / cell_x))
        j0, j1 = int(math.floor(fy - reach / cell_y)), int(math.ceil(fy + reach / cell_y))
        for i in range(i0, i1 + 1):
            if not periodic[0] and (i < 0 or i >= nx):
                continue
            dx = (i - fx) * cell_x
            for j in range(j0, j1 + 1):
                if not periodic[1] and (j < 0 or j >= ny):
                    continue
                dy = (j - fy) * cell_y
                r = math.sqrt(dx * dx + dy * dy)
                if r < reach:
                    out[i % nx, j % ny] += w0 * shape(kid, r / h[b])


def sph_map(snap, values, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(grid x centres, grid y centres, A[i, j]) of the SPH interpolate A(r) = sum_b m_b A_b / rho_b W(r - x_b, h_b)
    (physics §11.7) of the per-particle `values` A_b, on a shape = (nx, ny) grid of cell centres over the box,
    with the scene's kernel and every particle's own h; A = rho gives the density sum_b m_b W. Near a wall the
    map lacks the mirror particles' share (it falls off within a kernel radius)."""
    kernel = get_kernel(snap.kernel)
    lo = np.array(snap.setting("box.lo"), float)
    length = np.array(snap.setting("box.hi"), float) - lo
    periodic = np.array([kind == "periodic" for kind in snap.setting("box.boundary")])
    weight = snap["m"] if values is None else snap["m"] * values / snap["rho"]
    out = np.empty(shape)
    _interpolate(np.ascontiguousarray(snap["x"]), np.ascontiguousarray(weight, dtype=float), snap["h"], kernel.kid,
                 kernel.norm(2), kernel.support, lo, length, periodic, out)
    centres = lambda axis: lo[axis] + (np.arange(shape[axis]) + 0.5) * length[axis] / shape[axis]  # noqa: E731
    return centres(0), centres(1), out


def density_map(snap, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(grid x centres, grid y centres, rho[i, j]) of the SPH-interpolated density on an n x n grid, i along x."""
    return sph_map(snap, None, (n, n))


def mirror_asymmetry(rho: np.ndarray) -> float:
    """max |rho - rho mirrored| over both axes, relative to max rho (grid centres symmetric about 0)."""
    return float(max(np.abs(rho - rho[::-1, :]).max(), np.abs(rho - rho[:, ::-1]).max()) / rho.max())


def disorder(snap) -> dict:
    lo = np.array(snap.setting("box.lo"), float)
    length = np.array(snap.setting("box.hi"), float) - lo
    tree = cKDTree(np.mod(snap["x"] - lo, length), boxsize=length)
    d, _ = tree.query(np.mod(snap["x"] - lo, length), k=2)
    q = d[:, 1] / np.sqrt(snap["m"] / snap["rho"])
    return {"nn_spread": float(q.std() / q.mean()), "paired_fraction": float(np.mean(q < 0.5)), "nn_mean": float(q.mean())}


def run_measures(snap, rho_map) -> dict:
    err = snap["div_B_error"]
    return {"mirror_asymmetry": mirror_asymmetry(rho_map), "div_B_mean": float(err.mean()),
            "div_B_max": float(err.max()), **disorder(snap), "rho_map_max": float(rho_map.max()),
            "rho_map_min": float(rho_map.min()), "t": snap.t}


def reduce(snapshots, n_grid: int | None = None):
    """Figure-data for Fig 11: one density map per run (n_grid = sqrt(particles) by default) and the measures."""
    runs, maps = [], []
    n = n_grid or int(round(math.sqrt(snapshots[0]["m"].size)))
    for snap in snapshots:
        gx, gy, rho = density_map(snap, n)
        maps.append(rho)
        runs.append({**snap.describe(), **run_measures(snap, rho)})
    arrays = {"x": gx, "y": gy, "rho_map": np.array(maps)}
    return {"kind": "blast_wave", "t": snapshots[0].t, "n_grid": n}, arrays, {"runs": runs}
