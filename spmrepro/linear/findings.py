"""What the paper's stability and accuracy arguments become on other lattices (paper eqs 19-26, sec 3.1.1, 4.1.2).

For each lattice of `bravais.LATTICES`, field direction, kernel, h/dx and beta, with the sums computed once
(they depend on the lattice, kernel and h only: A is linear in xi and in c_a^2 at fixed sums, eqs 20-21):

  xi thresholds   On a sample of the first Brillouin zone (`zone_sample`: the n^d points of the reciprocal cell
                  folded into the zone, plus the high-symmetry points), the number of unstable eigenvalues of
                  -A at each k on a grid of xi in [0, 1]. A mode at k that is unstable at every grid xi is
                  one no xi cures (`incurable`); every other instability is curable. The stable window is
                  the longest run of grid xi with no curable instability anywhere in the sample, its ends
                  refined by bisection to XTOL; xi_min is its lower end when it reaches xi = 1 (the smallest
                  xi above which nothing curable is unstable), NaN otherwise. The same per high-symmetry
                  point gives that point's threshold, eq 26's (1 - beta)/2 where the sine sums vanish.
  growth rates    sqrt(-omega^2) (for complex omega^2, |Im sqrt(omega^2)|) in units c/dx, the e-folding rate
                  of an unstable mode.
  optimal xi      The xi in [xi_lo, 1] minimising the worst slow-mode error max |c_num/c_exact - 1| over the
                  directions of k at |k| = k_long whose angle to B0 is at most theta_max (as the square
                  lattice's accuracy atlas, spmrepro/atlas/linear.py): in 2D the angles -theta_max ... theta_max
                  from B0 at `n_theta` steps, in 3D also the azimuth about B0 at `n_phi` steps. A grid of
                  xi (step `xi_step`) then bounded Brent between the best node's neighbours to OPT_XTOL.
                  xi_lo is the stability threshold at the zone's high-symmetry points (eq 26's analogue).

Units: k in pi/dx, omega^2 in (c/dx)^2, growth in c/dx; rho0 = c = 1, c_a^2 = 2/beta.
"""
from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np

from .bravais import LATTICES, bravais_sums, get_lattice
from .dispersion import xi_min as xi_min_eq26
from .general import dispersion_from_sums, field_direction, lattice_matrix, stability_tolerance

XTOL = 1e-9          # bisection tolerance in xi
POINT_TOL = 1e-9     # |k - point| (pi/dx) below which a wavevector is named by its zone point
OPT_XTOL = 1e-5      # Brent's tolerance in xi for the optimal xi
SINE_FREE = 1e-12     # |s| / max|Psi| below which a zone point's sine sums vanish (2k a reciprocal vector)
UNSTABLE_PENALTY = 1e6  # what Brent sees for an unstable xi (inf would stop its parabolic steps)


def zone_sample(lattice, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(k (m, d), weight (m,)), k in units pi/dx: the n^d points sum_i (j_i/n) b_i of the reciprocal cell
    folded into the first Brillouin zone (a uniform sample of it), one of each pair +-k (omega^2(k) =
    omega^2(-k): A is even in k), weight 2 for a pair and 1 for a point that is its own partner; then the
    lattice's high-symmetry points other than Gamma, weight 0."""
    lat = get_lattice(lattice)
    j = np.array(list(itertools.product(range(n), repeat=lat.dim)))
    partner = (-j) % n
    keep = np.array([tuple(a) <= tuple(b) for a, b in zip(j, partner)])
    weight = np.where((j == partner).all(axis=1), 1.0, 2.0)[keep]
    k = lat.reduce_to_first_zone(j[keep] / n @ lat.reciprocal)
    points = [p for name, p in lat.points.items() if name != "Gamma"]
    return np.concatenate([k, np.array(points, float)]), np.concatenate([weight, np.zeros(len(points))])


def point_group(lattice) -> np.ndarray:
    """The lattice's point group (m, d, d): the signed permutations of the axes and, in 2D, the rotations by
    multiples of 30 degrees with and without a reflection, that map its reciprocal vectors onto themselves."""
    lat = get_lattice(lattice)
    if LATTICES.get(lat.name) is lat:
        return _named_point_group(lat.name)
    return _point_group(lat)


@functools.lru_cache(maxsize=None)
def _named_point_group(name):
    return _point_group(LATTICES[name])


def _point_group(lat):
    d = lat.dim
    candidates = [np.diag(signs) @ np.eye(d)[list(perm)] for perm in itertools.permutations(range(d))
                  for signs in itertools.product((1, -1), repeat=d)]
    if d == 2:
        for m in range(12):
            c, s = math.cos(m * math.pi / 6), math.sin(m * math.pi / 6)
            rot = np.array([[c, -s], [s, c]])
            candidates += [rot, rot @ np.diag([1, -1])]
    shell = lat._reciprocal_shell()
    norms = np.linalg.norm(shell, axis=1)
    shell = shell[norms <= norms.min() * (1 + 1e-9)]  # the shortest reciprocal vectors: they span the lattice
    keep = []
    for r in candidates:
        image = shell @ r.T
        mapped = np.all(np.min(np.linalg.norm(image[:, None] - shell[None], axis=-1), axis=1) < 1e-9)
        if mapped and not any(np.allclose(r, q, atol=1e-12) for q in keep):
            keep.append(r)
    return np.array(keep)


def point_name(lattice, k) -> str:
    """The high-symmetry point k is up to a reciprocal vector ('X'), or one it maps to under the lattice's
    point group, which the field direction need not share ("X'"); '' if neither."""
    lat = get_lattice(lattice)
    folded = lat.reduce_to_first_zone(k)
    for name, p in lat.points.items():
        if np.linalg.norm(lat.reduce_to_first_zone(folded - p)) < POINT_TOL:
            return name
    for name, p in lat.points.items():
        for r in point_group(lat):
            if np.linalg.norm(lat.reduce_to_first_zone(folded - r @ p)) < POINT_TOL:
                return name + "'"
    return ""


@dataclass(frozen=True)
class Scheme:
    """The sums at k for one (lattice, kernel, h) and the solver options that do not change them."""

    lattice: str
    k: np.ndarray
    sums: object
    grad_h: object
    formulation: str = "standard"
    xi_form: str = "symmetric"


def make_scheme(lattice, kernel, h_over_dx, k, formulation="standard", h_mode="constant", xi_form="symmetric",
                norm="sph") -> Scheme:
    lat = get_lattice(lattice)
    sums, grad_h = bravais_sums(lat, kernel, h_over_dx, k, norm=norm, grad_h=h_mode == "variable")
    return Scheme(lat.name, np.asarray(k, float), sums, grad_h, formulation, xi_form)


@dataclass(frozen=True)
class Pencil:
    """A(xi) = a0 + xi da at every k of a scheme for one field direction and beta: eqs 20-21 are linear in
    xi (T0 and, with a variable h, the h-kernel's T0 are), so two matrices give A at any xi."""

    a0: np.ndarray
    da: np.ndarray

    def at(self, xi, rows=slice(None)):
        """A at the wavevectors `rows`, xi a number or one per row."""
        xi = np.asarray(xi, float)
        return self.a0[rows] + (xi[..., None, None] if xi.ndim else xi) * self.da[rows]


def make_pencil(scheme: Scheme, b_hat, beta) -> Pencil:
    a = [lattice_matrix(scheme.sums, b_hat, beta, xi, scheme.formulation, grad_h=scheme.grad_h,
                        xi_form=scheme.xi_form) for xi in (0.0, 1.0)]
    return Pencil(a[0], a[1] - a[0])


def eigen_stability(pencil: Pencil, xi, rows=slice(None)):
    """(number of unstable eigenvalues of -A, largest growth rate, smallest Re omega^2) at each k of
    `rows`; unstable as in `general.lattice_dispersion` (not real, or negative, to 64 ulp of A's scale)."""
    a = pencil.at(xi, rows)
    lam = np.linalg.eigvals(-a).astype(complex)
    tol = stability_tolerance(a)[..., None]
    unstable = (np.abs(lam.imag) > tol) | (lam.real < -tol)
    growth = np.where(unstable, np.abs(np.sqrt(lam).imag), 0.0)
    return unstable.sum(axis=-1), growth.max(axis=-1), lam.real.min(axis=-1)


def _bisect_columns(pencil, cols, lo, hi, allowed, xtol=XTOL):
    """Per wavevector cols[i], the xi in [lo_i, hi_i] where 'more unstable modes than allowed_i' changes
    from its value at lo_i to its value at hi_i (they differ), to xtol; returns the end on the stable side."""
    lo, hi = np.array(lo, float), np.array(hi, float)
    lo_bad = eigen_stability(pencil, lo, cols)[0] > allowed
    while np.any(hi - lo > xtol):
        mid = 0.5 * (lo + hi)
        same = (eigen_stability(pencil, mid, cols)[0] > allowed) == lo_bad
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return np.where(lo_bad, hi, lo)


@dataclass(frozen=True)
class Thresholds:
    """The xi thresholds over a set of wavevectors (module docstring), on the grid `nodes`:

    incurable (k)      modes unstable at every node (no xi cures them);
    raise_xi (k)       the xi above which k has no other unstable mode (NaN: k has a curable instability at
                       xi = 1; 0: none at any node);
    lower_xi (k)       for k with a curable instability at xi = 1, the xi above which it is unstable (NaN else);
    xi_min             max raise_xi: the smallest xi above which no instability that raising xi cures is left;
    window             [xi_min, min lower_xi]: the xi with nothing curable unstable anywhere (NaN, NaN: none);
    worst_raise, worst_lower: the index (into the set) of the k that sets each end (-1: none);
    growth, omega2_min (node, k): largest growth rate and smallest Re omega^2 at each node."""

    nodes: np.ndarray
    incurable: np.ndarray
    raise_xi: np.ndarray
    lower_xi: np.ndarray
    xi_min: float
    window: tuple
    worst_raise: int
    worst_lower: int
    growth: np.ndarray
    omega2_min: np.ndarray


def thresholds(pencil: Pencil, nodes, columns=None, xtol=XTOL) -> Thresholds:
    """The xi thresholds at the wavevectors `columns` of the pencil (default: all), module docstring."""
    nodes = np.asarray(nodes, float)
    cols = np.arange(pencil.a0.shape[0]) if columns is None else np.asarray(columns)
    counts, growth, omega2 = map(np.array, zip(*(eigen_stability(pencil, xi, cols) for xi in nodes)))
    incurable = counts.min(axis=0)
    excess = counts > incurable
    top = excess[-1]
    raise_xi = np.where(top, np.nan, 0.0)
    lower_xi = np.full(len(cols), np.nan)
    below = np.flatnonzero(~top & excess.any(axis=0))
    if below.size:
        last = np.array([np.flatnonzero(excess[:, j])[-1] for j in below])
        raise_xi[below] = _bisect_columns(pencil, cols[below], nodes[last], nodes[last + 1], incurable[below], xtol)
    above = np.flatnonzero(top)
    if above.size:
        # the first node of the run of curable instability that reaches xi = 1 (a stable node precedes it)
        first = np.array([len(nodes) - np.flatnonzero(~excess[::-1, j])[0] for j in above])
        lower_xi[above] = _bisect_columns(pencil, cols[above], nodes[first - 1], nodes[first], incurable[above], xtol)
    finite = np.isfinite(raise_xi)
    xi_min = float(raise_xi[finite].max()) if finite.any() else np.nan
    worst_raise = int(np.nanargmax(np.where(finite, raise_xi, -1.0))) if finite.any() else -1
    worst_lower = int(np.nanargmin(lower_xi)) if above.size else -1
    ceiling = float(np.nanmin(lower_xi)) if above.size else 1.0
    window = (xi_min, ceiling) if np.isfinite(xi_min) and xi_min <= ceiling else (np.nan, np.nan)
    return Thresholds(nodes, incurable, raise_xi, lower_xi, xi_min, window, worst_raise, worst_lower, growth, omega2)


# -- long-wavelength accuracy ------------------------------------------------------------------------------

def long_wave_directions(dim, b_hat, n_theta, n_phi, theta_max_deg):
    """Unit k (m, dim) at angles up to theta_max from B0 (module docstring): 2D at 2 n_theta - 1 angles of
    [-theta_max, theta_max] (n_theta on each side, B0 included); 3D at n_theta polar angles of [0, theta_max] times n_phi azimuths about B0
    (the polar angle 0 once). Inversion symmetry (omega(k) = omega(-k)) covers the other half."""
    b_hat = np.asarray(b_hat, float)
    if dim == 2:
        theta = np.radians(np.linspace(-theta_max_deg, theta_max_deg, 2 * n_theta - 1))
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        normal = np.array([-b_hat[1], b_hat[0]])
        return c * b_hat + s * normal
    e1 = np.cross(b_hat, np.eye(3)[int(np.argmin(np.abs(b_hat)))])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(b_hat, e1)
    theta = np.radians(np.linspace(0.0, theta_max_deg, n_theta))[1:]
    phi = 2 * np.pi * np.arange(n_phi) / n_phi
    tt, pp = np.meshgrid(theta, phi, indexing="ij")
    dirs = (np.cos(tt)[..., None] * b_hat + np.sin(tt)[..., None]
            * (np.cos(pp)[..., None] * e1 + np.sin(pp)[..., None] * e2)).reshape(-1, 3)
    return np.concatenate([b_hat[None], dirs])


def worst_slow_error(scheme: Scheme, b_hat, beta, xi) -> float:
    """max over scheme.k of |c_s,num/c_s - 1|; inf if the slow mode is unstable at any of them."""
    params = dict(beta=float(beta), xi=float(xi), formulation=scheme.formulation, xi_form=scheme.xi_form)
    slow = dispersion_from_sums(scheme.lattice, scheme.k, scheme.sums, scheme.grad_h, b_hat, params).slow
    if not slow.stable.all():
        return math.inf
    return float(np.max(np.abs(slow.ratio - 1.0)))


def optimal_xi(scheme: Scheme, b_hat, beta, xi_lo, xi_step):
    """(xi_opt, its worst error, the grid of xi, the worst error on it): the grid on [xi_lo, 1] at spacing
    about xi_step, then bounded Brent between the best node's neighbours (to OPT_XTOL)."""
    from scipy.optimize import minimize_scalar

    grid = np.linspace(xi_lo, 1.0, max(2, int(round((1.0 - xi_lo) / xi_step)) + 1))
    errors = np.array([worst_slow_error(scheme, b_hat, beta, xi) for xi in grid])
    if not np.isfinite(errors).any():
        return np.nan, np.inf, grid, errors
    i = int(np.argmin(errors))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    res = minimize_scalar(lambda xi: min(worst_slow_error(scheme, b_hat, beta, xi), UNSTABLE_PENALTY), bounds=(a, b),
                          method="bounded", options={"xatol": OPT_XTOL})
    if res.fun <= errors[i]:
        return float(res.x), float(res.fun), grid, errors
    return float(grid[i]), float(errors[i]), grid, errors


# -- the job -----------------------------------------------------------------------------------------------

def field_label(field) -> str:
    return "(" + ",".join(f"{c:g}" for c in field) + ")"


def _fastest(th: Thresholds, mask, node):
    """(largest growth rate at the xi grid's `node` over the wavevectors `mask`, its index; 0, -1 if none)."""
    if not mask.any():
        return 0.0, -1
    g = np.where(mask, th.growth[node], 0.0)
    return float(g.max()), int(np.argmax(g))


def _where(lat, k, j):
    """The zone point k[j] is, else its components (pi/dx) as text; '' for j = -1."""
    if j < 0:
        return ""
    return point_name(lat, k[j]) or "(" + ", ".join(f"{c:.3f}" for c in k[j]) + ")"


def lattice_findings(spec: dict, progress: bool = False) -> dict:
    """The job `lattices`: per (lattice, field, kernel, h, beta) the xi thresholds over the zone sample and
    at its high-symmetry points, the instabilities no xi cures, the optimal xi (rows `<column>`, one per
    configuration, and `point_<column>`, one per zone point); and the Fig 5, 6 analogues (`lattice_maps`)."""
    nodes = np.linspace(0.0, 1.0, spec["n_xi"])
    half, one = int(np.argmin(np.abs(nodes - 0.5))), len(nodes) - 1
    rows, point_rows = [], []
    for name in [n for n in LATTICES if n in spec["lattices"]]:
        fields = spec["lattices"][name]
        lat = get_lattice(name)
        k, weight = zone_sample(lat, spec["n_zone"][lat.dim - 2])
        weight = weight / weight.sum()
        point_names = [p for p in lat.points if p != "Gamma"]
        n_grid = len(k) - len(point_names)
        for kernel in spec["kernels"]:
            for h in spec["h_over_dx"]:
                zone = make_scheme(lat, kernel, h, k)
                s_points = zone.sums.psi.imag[n_grid:]
                sine_free = np.abs(s_points).max(axis=-1) <= SINE_FREE * np.abs(zone.sums.Psi.real[n_grid:]).max(axis=(-1, -2))
                psi_negative = (np.linalg.eigvalsh(zone.sums.Psi.real[n_grid:]) < 0).sum(axis=-1)
                for field in fields:
                    b_hat = field_direction(field, lat.dim)
                    dirs = long_wave_directions(lat.dim, b_hat, spec["n_theta"], spec["n_phi"], spec["theta_max"])
                    wave = make_scheme(lat, kernel, h, spec["k_long"] * dirs)
                    for beta in spec["beta"]:
                        th = thresholds(make_pencil(zone, b_hat, beta), nodes)
                        label = dict(lattice=name, field=field_label(field), kernel=kernel, h_over_dx=float(h),
                                     beta=float(beta))
                        for p, pname in enumerate(point_names):
                            j = n_grid + p
                            point_rows.append(dict(
                                **label, point=pname, sine_free=int(sine_free[p]), psi_negative=int(psi_negative[p]),
                                raise_xi=float(th.raise_xi[j]), lower_xi=float(th.lower_xi[j]),
                                incurable=int(th.incurable[j]), omega2_xi0=float(th.omega2_min[0, j]),
                                omega2_half=float(th.omega2_min[half, j]), omega2_one=float(th.omega2_min[one, j]),
                                growth_half=float(th.growth[half, j])))
                        at_points = th.raise_xi[n_grid:]
                        xi_points = float(np.nanmax(at_points)) if np.isfinite(at_points).any() else np.nan
                        incurable = th.incurable > 0
                        caused = np.isfinite(th.lower_xi)
                        g_half, j_half = _fastest(th, incurable, half)
                        g_caused, j_caused = _fastest(th, caused, one)
                        xi_lo = xi_points if np.isfinite(xi_points) else float(xi_min_eq26(beta))
                        xi_opt, err_opt, _, _ = optimal_xi(wave, b_hat, beta, xi_lo, spec["xi_step"])
                        rows.append(dict(
                            **label, xi_min_eq26=float(xi_min_eq26(beta)), xi_min_points=xi_points,
                            xi_min_zone=th.xi_min, xi_min_where=_where(lat, k, th.worst_raise),
                            window_lo=th.window[0], window_hi=th.window[1],
                            lower_xi=float(np.nanmin(th.lower_xi)) if caused.any() else np.nan,
                            lower_where=_where(lat, k, th.worst_lower),
                            lower_fraction=float(weight @ caused), lower_growth_one=g_caused,
                            lower_growth_where=_where(lat, k, j_caused),
                            incurable_fraction=float(weight @ incurable), incurable_growth_half=g_half,
                            incurable_growth_best=float(np.where(incurable, th.growth, 0.0).max(axis=1).min()),
                            incurable_omega2_half=float(th.omega2_min[half][incurable].min()) if incurable.any() else np.nan,
                            incurable_where=_where(lat, k, j_half),
                            xi_lo=xi_lo, xi_opt=xi_opt, error_opt=err_opt,
                            error_half=worst_slow_error(wave, b_hat, beta, 0.5) if xi_lo <= 0.5 else np.nan,
                            error_one=worst_slow_error(wave, b_hat, beta, 1.0)))
    out = _columns(rows, "")
    out.update(_columns(point_rows, "point_"))
    out["xi_nodes"] = nodes
    out.update(lattice_maps(spec["maps"]))
    return out


def _padded(k):
    return np.concatenate([k, np.full(3 - len(k), np.nan)])


def _columns(rows, prefix) -> dict:
    return {f"{prefix}{key}": np.array([r[key] for r in rows]) for key in rows[0]}


# -- the Fig 5 and Fig 6 analogues -------------------------------------------------------------------------

def plane_extent(lattice) -> float:
    """Half-width (pi/dx) of the square that holds the first zone's section by the plane k_z = 0: the largest
    |k_x| or |k_y| of the high-symmetry points in that plane, which lie on the section's outline (square 1,
    hexagonal |K|, sc 1, bcc |H|, fcc |X|)."""
    lat = get_lattice(lattice)
    return float(max(np.abs(p[:2]).max() for p in lat.points.values() if lat.dim == 2 or p[2] == 0))


def lattice_maps(spec: dict) -> dict:
    """Per lattice of spec['lattices'] (B0 along x, the paper's Fig 5 parameters of `spec`): the slow mode's
    c_num/c over the plane k_z = 0 on an n_grid + 1 square grid of half-width `plane_extent` (NaN outside the
    first zone and where unstable), and Fig 6's phase velocities along theta = spec['theta'] from B0 in that
    plane, |k| from k_min to the zone boundary along x, per xi."""
    out = {}
    for name in spec["lattices"]:
        lat = get_lattice(name)
        extent = plane_extent(lat)
        axis = np.linspace(-extent, extent, spec["n_grid"] + 1)
        kx, ky = np.meshgrid(axis, axis, indexing="ij")
        k = np.stack([kx, ky] + [np.zeros_like(kx)] * (lat.dim - 2), axis=-1)
        inside = lat.in_first_zone(k)
        scheme = make_scheme(lat, spec["kernel"], spec["h_over_dx"], k)
        along = max(abs(p[0]) for p in lat.points.values() if np.allclose(p[1:], 0))
        kk = np.linspace(spec["k_min"], along, spec["n_k"])
        ratio, stable, lines = [], [], []
        for xi in spec["xi"]:
            params = dict(beta=spec["beta"], xi=float(xi), formulation="standard", xi_form="symmetric")
            slow = dispersion_from_sums(lat.name, k, scheme.sums, None, np.eye(lat.dim)[0], params).slow
            ratio.append(np.where(inside, slow.ratio, np.nan))
            stable.append(slow.stable | ~inside)
            per_theta = []
            for theta in spec["theta"]:
                ray = np.stack([kk * math.cos(theta), kk * math.sin(theta)] + [np.zeros_like(kk)] * (lat.dim - 2), -1)
                res = dispersion_from_sums(lat.name, ray, make_scheme(lat, spec["kernel"], spec["h_over_dx"], ray).sums,
                                           None, np.eye(lat.dim)[0], params)
                per_theta.append(np.stack([res.fast.phase_velocity, res.slow.phase_velocity,
                                           res.alfven.phase_velocity if res.alfven else np.full_like(kk, np.nan)]))
            lines.append(per_theta)
        out.update({f"map_{name}_axis": axis, f"map_{name}_ratio": np.array(ratio), f"map_{name}_stable": np.array(stable),
                    f"map_{name}_inside": inside, f"line_{name}_k": kk, f"line_{name}_velocity": np.array(lines)})
    return out
