"""The linear prediction of a pulse along B0 on a lattice (the isolated wave of the paper's §5.1, Fig 8).

A velocity pulse v_x(x, 0) = A exp(-(x/w)^2), uniform in y, at rest in position, on a periodic 2D lattice
whose first primitive vector a1 = (a, 0) lies along x (a row of particles along B0) is a sum of lattice modes
with k_y = 0. The particles' x coordinates form a grid of spacing a/m, where m is the number of rows after
which the rows' offset along x repeats (a2 = (f a, .) with m f an integer): m = 1 on the square lattice, m = 2
on the hexagonal one (rows offset by a/2). A periodic box of `columns` particles per row holds m columns per
period a, N = m columns in all, and the discrete Fourier transform over these N columns is exact for the
lattice: its wavenumbers k_x = 2 pi n / (columns a), |k_x| <= pi m / a, are distinct Bloch waves, since the
reciprocal vectors with G_y = 0 are the multiples of (2 pi m / a, 0) (for the hexagonal lattice 2 b1 + b2 =
(4 pi / a, 0)).

Along B0 = x the matrix A(k) at k = (k_x, 0) is diagonal when the lattice is symmetric under y -> -y (the
square lattice, and the hexagonal one with bonds along x): s_y and Psi_xy are odd in y and vanish. Each mode
is then the compressible branch alone and v_x(k, t) = v_x(k, 0) cos(omega(k) t) with omega^2(k) of eq 19
(eq 20 at constant h, eq V10 at variable h; physical units: omega^2 = (c/dx)^2 times the solver's, dx^2 the
area per particle). An unstable mode (omega^2 < 0) grows as cosh.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .bravais import get_lattice
from .dispersion import dispersion
from .general import lattice_dispersion

MAX_ROW_PERIOD = 12


def row_columns(lattice) -> tuple[float, int]:
    """(a, m) of a 2D lattice with a1 along x: the row spacing a (units of dx) and the number m of columns of
    distinct x per spacing a (the rows after which the offset a2_x / a repeats)."""
    lat = get_lattice(lattice)
    a1, a2 = (lat.primitive[0], lat.primitive[1]) if lat.dim == 2 else (None, None)
    if a1 is None or a1[1] != 0.0 or not a1[0] > 0:
        raise InputError(f"lattice: the pulse needs a 2D lattice with its first primitive vector along +x, got "
                         f"{lat.name!r}")
    a = float(a1[0])
    offset = float(a2[0]) / a % 1.0
    for m in range(1, MAX_ROW_PERIOD + 1):
        if abs(m * offset - round(m * offset)) < 1e-9:
            return a, m
    raise InputError(f"lattice: the rows of {lat.name!r} do not repeat their x offset within {MAX_ROW_PERIOD} rows")


def pulse(kernel, h_over_dx, beta, xi, columns, dx, amplitude, width, t, h_mode="constant", xi_form="symmetric",
          sound_speed=1.0, lattice="square"):
    """(x, v_x) at time t of the pulse A exp(-(x/width)^2) on `lattice` (a name or a bravais.Lattice), x the
    m columns centres of the periodic box (-columns a/2, columns a/2) of `columns` particles per row, spacing
    a / m (`row_columns`; on the square lattice the columns of spacing dx), in the units of dx, width and t
    (dx^2 the area per particle, c = sound_speed)."""
    a, m = row_columns(lattice)
    n = m * columns
    spacing = dx * a / m
    x = (np.arange(n) + 0.5 - n / 2) * spacing
    v0 = amplitude * np.exp(-(x / width) ** 2)
    k = 2.0 * np.arange(n // 2 + 1) / n * (dx / spacing)  # units of pi/dx
    k_safe = np.where(k == 0, 1.0, k)
    if get_lattice(lattice).name == "square":
        res = dispersion(kernel, h_over_dx, beta, xi, k_safe, 0.0 * k, h_mode=h_mode, xi_form=xi_form)
    else:
        res = lattice_dispersion(lattice, kernel, h_over_dx, beta, xi, np.stack([k_safe, 0.0 * k], axis=-1),
                                 h_mode=h_mode, xi_form=xi_form)
    omega2 = np.where(res.fast.compressible, res.fast.omega2, res.slow.omega2) * (sound_speed / dx) ** 2
    omega2[0] = 0.0
    growth = np.cos(np.sqrt(omega2.astype(complex)) * t).real
    return x, np.fft.irfft(np.fft.rfft(v0) * growth, n=n)

