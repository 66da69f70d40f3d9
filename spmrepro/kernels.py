"""SPH kernels, one implementation for the linear analysis and the particle engine.

Every kernel is written as W(r, h) = C_d h^-d f(s) with s = r/h (paper eqs 10-12). The shape f and
its first two derivatives are numba functions of an integer kernel id, so the particle loops call
them directly; the linear analysis calls the array versions below, which run the same code.

Kernels (names are the ones used everywhere: CLI, YAML, file names):
  gaussian            eq 10, exp(-s^2); summed out to s = 6 (tail weight e^-36 ~ 2e-16)
  truncated-gaussian  eq 10 cut at s = 3.1, not renormalised (neglected weight e^-9.61 = 6.7e-5 in 2D)
  cubic               W4, eq 11, support 2h
  quintic             W6, eq 12 with the s^2 coefficient of the middle branch corrected to -210
                      (the printed -120 makes W discontinuous at s = 1), support 3h
  wendland-c2         Wendland C2, (1 - s/2)^4 (1 + 2s), support 2h (extra)
  wendland-c4         Wendland C4, (1 - s/2)^6 (1 + 3s + 35 s^2/12), support 2h (extra)
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from .errors import InputError
from .tabulated_exp import exp

GAUSSIAN, TRUNCATED_GAUSSIAN, CUBIC, QUINTIC, WENDLAND_C2, WENDLAND_C4 = range(6)

GAUSSIAN_SUMMATION_RADIUS = 6.0
TRUNCATED_GAUSSIAN_RADIUS = 3.1


@numba.njit(cache=True, inline="always")
def support_radius(kid):
    """Support radius in units of h (for the full Gaussian: the summation radius)."""
    if kid == GAUSSIAN:
        return GAUSSIAN_SUMMATION_RADIUS
    if kid == TRUNCATED_GAUSSIAN:
        return TRUNCATED_GAUSSIAN_RADIUS
    if kid == QUINTIC:
        return 3.0
    return 2.0


@numba.njit(cache=True, inline="always")
def shape(kid, s):
    """Dimensionless kernel shape f(s), W = C_d h^-d f(r/h)."""
    if kid == GAUSSIAN or kid == TRUNCATED_GAUSSIAN:
        if s >= support_radius(kid):
            return 0.0
        return exp(-s * s)
    if kid == CUBIC:
        if s < 1.0:
            return 1.0 - 1.5 * s * s + 0.75 * s * s * s
        if s < 2.0:
            t = 2.0 - s
            return 0.25 * t * t * t
        return 0.0
    if kid == QUINTIC:
        if s >= 3.0:
            return 0.0
        t3 = 3.0 - s
        f = t3 ** 5
        if s < 2.0:
            t2 = 2.0 - s
            f -= 6.0 * t2 ** 5
        if s < 1.0:
            t1 = 1.0 - s
            f += 15.0 * t1 ** 5
        return f
    if kid == WENDLAND_C2:
        if s >= 2.0:
            return 0.0
        u = 1.0 - 0.5 * s
        return u ** 4 * (1.0 + 2.0 * s)
    if kid == WENDLAND_C4:
        if s >= 2.0:
            return 0.0
        u = 1.0 - 0.5 * s
        return u ** 6 * (1.0 + 3.0 * s + 35.0 / 12.0 * s * s)
    return math.nan


@numba.njit(cache=True, inline="always")
def shape_d1(kid, s):
    """df/ds."""
    if kid == GAUSSIAN or kid == TRUNCATED_GAUSSIAN:
        if s >= support_radius(kid):
            return 0.0
        return -2.0 * s * exp(-s * s)
    if kid == CUBIC:
        if s < 1.0:
            return -3.0 * s + 2.25 * s * s
        if s < 2.0:
            t = 2.0 - s
            return -0.75 * t * t
        return 0.0
    if kid == QUINTIC:
        if s >= 3.0:
            return 0.0
        t3 = 3.0 - s
        d = -5.0 * t3 ** 4
        if s < 2.0:
            t2 = 2.0 - s
            d += 30.0 * t2 ** 4
        if s < 1.0:
            t1 = 1.0 - s
            d -= 75.0 * t1 ** 4
        return d
    if kid == WENDLAND_C2:
        if s >= 2.0:
            return 0.0
        u = 1.0 - 0.5 * s
        return -5.0 * s * u ** 3
    if kid == WENDLAND_C4:
        if s >= 2.0:
            return 0.0
        u = 1.0 - 0.5 * s
        return -14.0 / 3.0 * s * u ** 5 * (1.0 + 2.5 * s)
    return math.nan


@numba.njit(cache=True, inline="always")
def shape_d2(kid, s):
    """d^2f/ds^2."""
    if kid == GAUSSIAN or kid == TRUNCATED_GAUSSIAN:
        if s >= support_radius(kid):
            return 0.0
        return (4.0 * s * s - 2.0) * exp(-s * s)
    if kid == CUBIC:
        if s < 1.0:
            return -3.0 + 4.5 * s
        if s < 2.0:
            return 1.5 * (2.0 - s)
        return 0.0
    if kid == QUINTIC:
        if s >= 3.0:
            return 0.0
        t3 = 3.0 - s
        d = 20.0 * t3 ** 3
        if s < 2.0:
            t2 = 2.0 - s
            d -= 120.0 * t2 ** 3
        if s < 1.0:
            t1 = 1.0 - s
            d += 300.0 * t1 ** 3
        return d
    if kid == WENDLAND_C2:
        if s >= 2.0:
            return 0.0
        u = 1.0 - 0.5 * s
        return u * u * (10.0 * s - 5.0)
    if kid == WENDLAND_C4:
        if s >= 2.0:
            return 0.0
        u = 1.0 - 0.5 * s
        return -14.0 / 3.0 * u ** 4 * (1.0 + 2.0 * s - 8.75 * s * s)
    return math.nan


@numba.njit(cache=True, inline="always")
def _gaussian_slope(s, cut):
    """(f(s), f'(s)) of the Gaussian cut at s = cut, written as selects (exp taken whatever s is), so
    that a loop over it vectorises."""
    e = exp(-s * s)
    outside = s >= cut
    return (0.0 if outside else e), (0.0 if outside else -2.0 * s * e)


@numba.njit(cache=True, inline="always")
def shape_slope_dh(kid, s, dim):
    """(f(s), f'(s), -(d f(s) + s f'(s))) together, the last the grad-h derivative's shape h^(d+1)/C_d dW/dh;
    the Gaussians' exp(-s^2) taken once (the density solve's sums)."""
    if kid == GAUSSIAN or kid == TRUNCATED_GAUSSIAN:
        f, d1 = _gaussian_slope(s, support_radius(kid))
    else:
        f = shape(kid, s)
        d1 = shape_d1(kid, s)
    return f, d1, -(dim * f + s * d1)


# The row functions below are inlined (numba IR) into the density solve and into every generated pair
# loop, and numba runs its untyped pipeline on an inline="always" callee again at every call site and
# for every callee that one inlines in turn. So they are written flat: one loop per kernel family, the
# Gaussians' (cut a loop-invariant select) vectorised, the compact kernels' through shape and shape_d1.
# Nesting shape_slope_dh in a kernel-id-specialised loop per Gaussian multiplies the compile time at every
# call site (bench/engine.py measures each benchmark effect set's compile time).


@numba.njit(cache=True, inline="always")
def shape_slope_dh_row(kid, r, inv_h, n, dim, f, d1, dh):
    """shape_slope_dh(kid, r[k] inv_h, dim) for k < n into f[k], d1[k], dh[k] (the density solve's rows:
    most of its time is the exp)."""
    if kid == GAUSSIAN or kid == TRUNCATED_GAUSSIAN:
        cut = support_radius(kid)
        for k in range(n):
            s = r[k] * inv_h
            fk, d1k = _gaussian_slope(s, cut)
            f[k] = fk
            d1[k] = d1k
            dh[k] = -(dim * fk + s * d1k)
    else:
        for k in range(n):
            s = r[k] * inv_h
            fk = shape(kid, s)
            d1k = shape_d1(kid, s)
            f[k] = fk
            d1[k] = d1k
            dh[k] = -(dim * fk + s * d1k)


@numba.njit(cache=True, inline="always")
def shape_d1_row(kid, r, inv_h, n, d1):
    """d1[k] = f'(r[k] inv_h) for k < n: the slopes of the gradient and pair loops (which need f' only)."""
    if kid == GAUSSIAN or kid == TRUNCATED_GAUSSIAN:
        cut = support_radius(kid)
        for k in range(n):
            d1[k] = _gaussian_slope(r[k] * inv_h, cut)[1]
    else:
        for k in range(n):
            d1[k] = shape_d1(kid, r[k] * inv_h)


@numba.njit(cache=True)
def _shape_array(kid, s, order):
    out = np.empty(s.size)
    flat = s.ravel()
    for i in range(flat.size):
        if order == 0:
            out[i] = shape(kid, flat[i])
        elif order == 1:
            out[i] = shape_d1(kid, flat[i])
        else:
            out[i] = shape_d2(kid, flat[i])
    return out.reshape(s.shape)


_NORMS = {
    GAUSSIAN: (1.0 / math.sqrt(math.pi), 1.0 / math.pi, math.pi ** -1.5),
    TRUNCATED_GAUSSIAN: (1.0 / math.sqrt(math.pi), 1.0 / math.pi, math.pi ** -1.5),
    CUBIC: (2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi),
    QUINTIC: (1.0 / 120.0, 7.0 / (478.0 * math.pi), 1.0 / (120.0 * math.pi)),
    WENDLAND_C2: (3.0 / 4.0, 7.0 / (4.0 * math.pi), 21.0 / (16.0 * math.pi)),
    WENDLAND_C4: (27.0 / 32.0, 9.0 / (4.0 * math.pi), 495.0 / (256.0 * math.pi)),
}


@dataclass(frozen=True)
class Kernel:
    """A kernel by name: W, dW/dr and d2W/dr2 in 1, 2 or 3 dimensions, on numpy arrays."""

    name: str
    kid: int

    @property
    def support(self) -> float:
        """Support radius in units of h (summation radius for the untruncated Gaussian)."""
        return float(support_radius(self.kid))

    def norm(self, dim: int) -> float:
        """C_d such that the integral of C_d h^-d f(r/h) over d-dimensional space is 1."""
        if dim not in (1, 2, 3):
            raise InputError(f"dim: must be 1, 2 or 3, got {dim!r}")
        return _NORMS[self.kid][dim - 1]

    def _radial(self, r, h, dim, order):
        s = np.atleast_1d(np.asarray(r, dtype=float) / h)
        values = self.norm(dim) / h ** (dim + order) * _shape_array(self.kid, np.ascontiguousarray(s), order)
        return float(values[0]) if np.ndim(r) == 0 else values

    def W(self, r, h=1.0, dim=2):
        """W(r, h)."""
        return self._radial(r, h, dim, 0)

    def dW(self, r, h=1.0, dim=2):
        """dW/dr."""
        return self._radial(r, h, dim, 1)

    def d2W(self, r, h=1.0, dim=2):
        """d2W/dr2."""
        return self._radial(r, h, dim, 2)


KERNELS = {
    "gaussian": Kernel("gaussian", GAUSSIAN),
    "truncated-gaussian": Kernel("truncated-gaussian", TRUNCATED_GAUSSIAN),
    "cubic": Kernel("cubic", CUBIC),
    "quintic": Kernel("quintic", QUINTIC),
    "wendland-c2": Kernel("wendland-c2", WENDLAND_C2),
    "wendland-c4": Kernel("wendland-c4", WENDLAND_C4),
}

PAPER_KERNELS = ("gaussian", "truncated-gaussian", "cubic", "quintic")


def get_kernel(name: str) -> Kernel:
    """The kernel called `name`; an InputError naming the choices otherwise."""
    try:
        return KERNELS[name]
    except (KeyError, TypeError):
        raise InputError(f"kernel: unknown kernel {name!r} (choose from {', '.join(KERNELS)})") from None
