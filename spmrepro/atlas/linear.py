"""Linear accuracy of one configuration: the worst phase-velocity error of the slow and fast modes.

For a kernel, h/dx, xi and beta the dispersion relation (paper eq 19, spmrepro/linear/dispersion.py)
gives c_num(k, theta) for both magnetosonic modes, B0 along x. The measure of a region R of wavevectors
is the worst relative phase error over it,

    e_mode(R) = max_{(k, theta) in R} |c_num / c_exact - 1|,

with R one of
  long      |k| = k_long (the long-wavelength limit, k_long = 1e-3 pi/dx as in Figs 1-3), all theta
  k<=K      k_long <= |k| <= K pi/dx, all theta (the bands K = 0.25 and 0.5: wavelengths >= 8 dx, >= 4 dx)
theta runs over [0, theta_max] (the lattice and eq 19 are symmetric under kx -> -kx, ky -> -ky, and the
two quadrants are mirror images). theta_max < 90 degrees: the exact slow speed vanishes at 90 degrees, and a
scheme whose slow speed keeps a finite error there (xi = 1, Fig 2) has a ratio that diverges as
theta -> 90 degrees, so the worst over [0, 90) would be a property of the angle grid, not of the scheme.
With theta_max fixed (85 degrees in the config) the measure converges as the grid is refined.
If omega^2 < 0 anywhere in R for that mode (the tensile/pairing instability, eq 26) the configuration is
*unstable* there: the error is NaN and `unstable` is True, never a number.
"""
from __future__ import annotations

import math

import numpy as np

from ..kernels import get_kernel
from ..linear.dispersion import dispersion

MODES = ("slow", "fast")


def region_names(bands) -> list[str]:
    return ["long"] + [f"k<={band:g}" for band in bands]


def polar_points(k_max, k_long, n_k, n_theta, theta_max_deg):
    """kx, ky (units of pi/dx) on a polar grid: n_k radii in [k_long, k_max], n_theta angles in [0, theta_max]."""
    theta = np.radians(np.linspace(0.0, theta_max_deg, n_theta))
    k = np.array([k_long]) if k_max is None else np.linspace(k_long, k_max, n_k)
    kk, tt = np.meshgrid(k, theta, indexing="ij")
    return kk * np.cos(tt), kk * np.sin(tt)


def worst_errors(kernel, h_over_dx, beta, xi, k_long=1e-3, bands=(0.25, 0.5), n_k=60, n_theta=86,
                 theta_max=85.0) -> dict:
    """{(mode, region): (worst |c_num/c_exact - 1|, unstable)} for one configuration (see module doc)."""
    out = {}
    for region, k_max in zip(region_names(bands), [None, *bands]):
        kx, ky = polar_points(k_max, k_long, n_k, n_theta, theta_max)
        d = dispersion(kernel, h_over_dx, beta, xi, kx, ky)
        for name in MODES:
            mode = getattr(d, name)
            if not mode.stable.all():
                out[(name, region)] = (float("nan"), True)
            else:
                out[(name, region)] = (float(np.nanmax(np.abs(mode.ratio - 1.0))), False)
    return out


def lattice_neighbours(kernel, h_over_dx) -> int:
    """Neighbours per particle on the square lattice: the other lattice points within the kernel's
    support radius R h (R = 2, 3, 3.1 or the full Gaussian's summation radius 6; spmrepro/kernels.py)."""
    radius = get_kernel(kernel).support * h_over_dx
    n = int(math.floor(radius))
    i = np.arange(-n, n + 1)
    r2 = i[:, None] ** 2 + i[None, :] ** 2
    return int((r2 < radius ** 2).sum() - 1)


def linear_rows(spec: dict) -> list[dict]:
    """One row per (kernel, h, xi, beta, mode, region) of the config section `accuracy_cost.linear`."""
    rows = []
    for kernel in spec["kernels"]:
        for h in spec["h_over_dx"]:
            for xi in spec["xi"]:
                for beta in spec["beta"]:
                    errors = worst_errors(kernel, h, beta, xi, spec["k_long"], spec["bands"],
                                          spec["n_k"], spec["n_theta"], spec["theta_max"])
                    for (mode, region), (err, unstable) in errors.items():
                        rows.append({"kernel": kernel, "h_over_dx": float(h), "xi": float(xi), "beta": float(beta),
                                     "mode": mode, "region": region, "error": err, "unstable": unstable,
                                     "lattice_neighbours": lattice_neighbours(kernel, h)})
    return rows
