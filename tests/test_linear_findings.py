"""The lattice findings (spmrepro.linear.findings) against independent routes: eq 26 and the square lattice's
own stability scan, direct solves of the dispersion relation, the accuracy atlas; the table, figure and claims
made from a small run of the job."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from spmrepro.atlas.linear import worst_errors
from spmrepro.checks import claims as claims_module
from spmrepro.linear import LATTICES, lattice_dispersion, lattice_matrix, xi_min
from spmrepro.linear import findings as F
from spmrepro.linear.bravais import bravais_sums
from spmrepro.linear.scans import load_scan, save_scan, stability_scan

NODES = np.linspace(0.0, 1.0, 17)


def _points_thresholds(name, kernel, h, beta, field=None):
    lat = LATTICES[name]
    k = np.array([p for n, p in lat.points.items() if n != "Gamma"])
    scheme = F.make_scheme(name, kernel, h, k)
    return k, F.thresholds(F.make_pencil(scheme, F.field_direction(field, lat.dim), beta), NODES)


@pytest.mark.parametrize("kernel", ["gaussian", "truncated-gaussian", "cubic", "quintic"])
@pytest.mark.parametrize("beta", [0.1, 0.01])
def test_square_x_point_threshold_is_eq26_and_the_stability_scan(kernel, beta):
    """At X = (pi/dx, 0) the threshold above which only incurable modes stay unstable is eq 26's (1 - beta)/2,
    and the square lattice's own root finder (scans.stability_scan, brentq to 1e-13) gives the same number:
    within the bisection's tolerance 1e-9."""
    _, th = _points_thresholds("square", kernel, 1.2, beta)
    scan = stability_scan({"kernels": [kernel], "h_over_dx": [1.2], "beta": [beta], "dxi": 0.01, "n_grid": 4})
    assert th.raise_xi[0] == pytest.approx(float(xi_min(beta)), abs=2 * F.XTOL)
    assert th.raise_xi[0] == pytest.approx(float(scan["xi_min"][0, 0, 0]), abs=2 * F.XTOL)


def test_pencil_is_the_matrix_at_any_xi():
    """A(xi) = a0 + xi da reproduces lattice_matrix at xi (eqs 20-21 are linear in xi), with a variable h too."""
    rng = np.random.default_rng(1)
    k = rng.uniform(-1, 1, (20, 3))
    for h_mode in ("constant", "variable"):
        scheme = F.make_scheme("fcc", "quintic", 1.2, k, h_mode=h_mode)
        pencil = F.make_pencil(scheme, np.array([1, 1, 1]) / math.sqrt(3), 0.1)
        for xi in (0.0, 0.3, 0.5, 1.0):
            direct = lattice_matrix(scheme.sums, np.array([1, 1, 1]) / math.sqrt(3), 0.1, xi,
                                    grad_h=scheme.grad_h)
            assert np.abs(pencil.at(xi) - direct).max() < 1e-13 * np.abs(direct).max()


@pytest.mark.parametrize("name,point,incurable", [("sc", "X", True), ("sc", "M", True), ("fcc", "X", True),
                                                  ("fcc", "L", True), ("hexagonal", "M", False)])
def test_zone_point_instability_is_the_direct_solve(name, point, incurable):
    """The smallest omega^2 the thresholds report at a zone point is that of a direct lattice_dispersion
    call (to 1e-12) (W_tG, h = 1.2 dx, beta = 0.1, B0 along x). A point reported incurable is unstable at every
    xi of a finer grid than the thresholds'; hexagonal M (Psi with one negative eigenvalue) is unstable above
    (1 - beta)/2 and at xi = 0, stable just below (1 - beta)/2: its `lower_xi`."""
    lat = LATTICES[name]
    k, th = _points_thresholds(name, "truncated-gaussian", 1.2, 0.1)
    j = [n for n in lat.points if n != "Gamma"].index(point)
    for node in (0, 8, 16):
        res = lattice_dispersion(name, "truncated-gaussian", 1.2, 0.1, NODES[node], k[j])
        assert th.omega2_min[node, j] == pytest.approx(res.omega2.min(), rel=1e-12, abs=1e-14)
    stable = [all(m.stable for m in lattice_dispersion(name, "truncated-gaussian", 1.2, 0.1, xi, k[j]).modes.values())
              for xi in np.linspace(0, 1, 101)]
    if incurable:
        assert th.incurable[j] >= 1 and not any(stable)
    else:
        assert th.incurable[j] == 0 and th.lower_xi[j] == pytest.approx(0.45, abs=2 * F.XTOL)
        assert any(stable) and not stable[0] and not any(stable[46:])


def test_perpendicular_wave_is_unstable_above_the_threshold():
    """For k perpendicular to B0 along x, s_x = 0 and the x polarisation decouples with omega^2 =
    2 (P0 - c_a^2 (1/2 - xi)) Psi^xx (eq 20): where Psi^xx < 0 it is unstable exactly above (1 - beta)/2,
    which the thresholds report as that wavevector's `lower_xi`."""
    k = np.array([[0.0, 0.9]])
    sums, _ = bravais_sums("square", "truncated-gaussian", 1.2, k)
    assert sums.Psi[0, 0, 0].real < 0
    th = F.thresholds(F.make_pencil(F.make_scheme("square", "truncated-gaussian", 1.2, k), np.array([1.0, 0.0]), 0.1),
                      NODES)
    assert th.lower_xi[0] == pytest.approx(0.45, abs=2 * F.XTOL) and math.isnan(th.raise_xi[0])
    assert math.isnan(th.window[0])


@pytest.mark.parametrize("kernel,beta", [("quintic", 0.1), ("gaussian", 0.01), ("cubic", 0.1)])
def test_long_wave_error_is_the_atlas_measure(kernel, beta):
    """On the square lattice with B0 along x the worst slow-mode error over [-85, 85] degrees at |k| = 1e-3 is
    the accuracy atlas's over [0, 85] (the map is even in theta), at every xi; the optimal xi is no worse than
    the atlas at any xi of a 0.01 grid of [xi_lo, 1]. The two routes' sums agree to 1e-14 of max|A|
    (test_linear_lattices.py), which moves |c_num/c - 1| by far less than the tolerance 1e-9."""
    b = np.array([1.0, 0.0])
    dirs = F.long_wave_directions(2, b, 86, 1, 85.0)
    wave = F.make_scheme("square", kernel, 1.2, 1e-3 * dirs)
    for xi in (0.5, 0.75, 1.0):
        ours = F.worst_slow_error(wave, b, beta, xi)
        atlas, unstable = worst_errors(kernel, 1.2, beta, xi, k_long=1e-3, bands=(), n_theta=86, theta_max=85.0)[("slow", "long")]
        assert (math.isinf(ours) and unstable) or ours == pytest.approx(atlas, rel=0, abs=1e-9)
    xi_lo = float(xi_min(beta))
    xi_opt, err, _, _ = F.optimal_xi(wave, b, beta, xi_lo, 0.1)
    grid = [worst_errors(kernel, 1.2, beta, xi, k_long=1e-3, bands=(), n_theta=86, theta_max=85.0)[("slow", "long")]
            for xi in np.linspace(xi_lo, 1.0, int(round((1.0 - xi_lo) / 0.01)) + 1)]
    best = min(e for e, unstable in grid if not unstable)
    assert xi_lo <= xi_opt <= 1.0 and err <= best * (1 + 1e-6) + 1e-9


@pytest.mark.parametrize("name", list(LATTICES))
def test_zone_sample_covers_the_zone(name):
    """n^d points up to inversion (weights add up to n^d), all in the closed first zone, the zone points
    appended with weight 0; the point group maps the reciprocal vectors to themselves."""
    lat = LATTICES[name]
    n = 6
    k, weight = F.zone_sample(lat, n)
    assert weight.sum() == n ** lat.dim
    assert lat.in_first_zone(k).all()
    assert np.array_equal(weight[-(len(lat.points) - 1):], np.zeros(len(lat.points) - 1))
    group = F.point_group(lat)
    assert len(group) == {"square": 8, "hexagonal": 12, "sc": 48, "bcc": 48, "fcc": 48}[name]


def test_point_names():
    """A zone point by name up to a reciprocal vector; its images under the point group primed."""
    fcc = LATTICES["fcc"]
    L = fcc.points["L"]
    assert F.point_name(fcc, L) == "L"
    assert F.point_name(fcc, L + fcc.reciprocal[0]) == "L"
    assert F.point_name(fcc, L * np.array([1, -1, 1])) == "L'"
    assert F.point_name(fcc, 0.3 * L) == ""


SMALL = {"lattices": {"square": [[1, 0]], "hexagonal": [[1, 0], [1, 1]], "sc": [[1, 0, 0]]},
         "kernels": ["truncated-gaussian", "quintic"], "h_over_dx": [1.2], "beta": [0.1], "n_xi": 17, "n_zone": [12, 6],
         "k_long": 1e-3, "n_theta": 18, "n_phi": 4, "theta_max": 85.0, "xi_step": 0.1,
         "maps": {"lattices": ["square", "sc"], "kernel": "gaussian", "h_over_dx": 1.2, "beta": 0.1, "xi": [1.0, 0.5],
                  "n_grid": 20, "theta": [0.0, 0.05], "k_min": 0.002, "n_k": 30}}


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("lattices") / "lattices.npz"
    save_scan(path, "lattices", SMALL, F.lattice_findings(SMALL))
    return load_scan(path)


def test_small_run_rows_and_claims(small_run):
    """One row per (lattice, field, kernel, h, beta), in the order of LATTICES; the zone-point thresholds
    where they exist are eq 26's; the claims rows state only their values."""
    assert list(small_run["lattice"]) == ["square"] * 2 + ["hexagonal"] * 4 + ["sc"] * 2
    finite = np.isfinite(small_run["xi_min_points"])
    assert finite.any()
    assert np.abs(small_run["xi_min_points"][finite] - 0.45).max() <= 2 * F.XTOL
    rows = claims_module.lattice_claims(small_run)
    assert [r["verdict"] for r in rows] == ["agrees", "not stated", "not stated", "not stated"]
    from test_checks import unmatched_numbers

    for r in rows:
        assert unmatched_numbers(r["ours"], r["values"]) == [], r["id"]
    assert claims_module.covered_sections(rows) == "3.1.1, 4.1.2"
    assert "| lattices-optimal-xi | 4.1.2 / other lattices |" in claims_module.to_markdown(rows, ["lattices.npz"])


def test_small_run_tables_and_figure(small_run, tmp_path):
    from spmrepro.figures import lattices as figure
    from spmrepro.figures import style
    from spmrepro.linear.findings_table import CONFIG_COLUMNS, write_tables

    outputs = [tmp_path / f"lattices.{ext}" for ext in ("md", "csv", "json")]
    write_tables(small_run, outputs)
    assert outputs[0].read_text().startswith("# The linear analysis beyond the square lattice")
    assert outputs[1].read_text().splitlines()[0].split(",") == list(CONFIG_COLUMNS)
    payload = json.loads(outputs[2].read_text())
    assert len(payload["configurations"]) == 8 and payload["spec"] == SMALL
    style.save(figure.plot([small_run]), [tmp_path / "lattices.png"])
    assert (tmp_path / "lattices.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("change,expected", [
    ({"lattices": {"square": [[1, 0, 0]]}}, "lattices.lattices.square: the field [1, 0, 0] needs 2 components"),
    ({"lattices": {"honeycomb": [[1, 0]]}}, "lattices.lattices"),
    ({"n_xi": 2}, "lattices.n_xi"),
])
def test_scan_cli_bad_spec_is_one_line(change, expected, tmp_path):
    spec = {**SMALL, **change}
    out = tmp_path / "x.npz"
    proc = subprocess.run([sys.executable, "-m", "spmrepro.cli", "pipeline", "lattices", "scan", "--spec",
                           json.dumps(spec), "-o", str(out)], capture_output=True, text=True)
    assert proc.returncode == 2 and not out.exists()
    assert proc.stderr.startswith("spmrepro: error: ") and expected in proc.stderr and proc.stderr.count("\n") == 1


@pytest.mark.parametrize("name", ["square", "sc", "bcc", "fcc"])
@pytest.mark.parametrize("field", ["axis", "diagonal"])
def test_sine_free_points_follow_the_inertia_of_psi(name, field):
    """Where every sine sum vanishes (2k a reciprocal vector: square X, M; sc X, M, R; bcc H, P; fcc X),
    A = 2 T0 Psi, and -T0 is positive definite exactly for xi > (1 - beta)/2 (T0's eigenvalue along B0 is
    -P0 + c_a^2 (1/2 - xi), the others -P0 - c_a^2/2). By Sylvester's law of inertia -2 T0 Psi then has as
    many negative eigenvalues as Psi, whatever the field: those no xi above eq 26's threshold cures; where Psi
    is positive definite the point is stable exactly above (1 - beta)/2 and has one unstable mode below."""
    lat = LATTICES[name]
    b = np.eye(lat.dim)[0] if field == "axis" else np.ones(lat.dim) / math.sqrt(lat.dim)
    names = [n for n in lat.points if n != "Gamma"]
    k = np.array([lat.points[n] for n in names])
    sums, _ = bravais_sums(lat, "truncated-gaussian", 1.2, k)
    sine_free = np.abs(sums.psi).max(axis=-1) < 1e-12
    assert sine_free.any()
    pencil = F.make_pencil(F.make_scheme(name, "truncated-gaussian", 1.2, k), b, 0.1)
    th = F.thresholds(pencil, NODES)
    for j in np.flatnonzero(sine_free):
        negative = int((np.linalg.eigvalsh(sums.Psi[j].real) < 0).sum())
        for xi in (0.46, 0.7, 1.0):
            assert F.eigen_stability(pencil, xi, [j])[0][0] == negative, names[j]
        if negative == 0:
            assert th.raise_xi[j] == pytest.approx(0.45, abs=2 * F.XTOL) and th.incurable[j] == 0, names[j]
            assert F.eigen_stability(pencil, 0.44, [j])[0][0] == 1, names[j]


def test_square_row_of_the_figure_is_fig5(small_run):
    """The figure's square row is Fig 5: on the nodes of the map job (n_grid + 1 over [-1, 1]^2) the slow
    ratio and its stability equal the square lattice's own solver (dispersion, as for map_standard)."""
    from spmrepro.linear import dispersion

    axis = small_run["map_square_axis"]
    assert np.array_equal(axis, np.linspace(-1.0, 1.0, SMALL["maps"]["n_grid"] + 1))
    for i, xi in enumerate(SMALL["maps"]["xi"]):
        square = dispersion("gaussian", 1.2, 0.1, xi, axis, axis, grid=True).slow
        ours = small_run["map_square_ratio"][i]
        assert np.array_equal(small_run["map_square_stable"][i], square.stable)
        both = np.isfinite(ours) & np.isfinite(square.ratio)
        assert np.array_equal(np.isfinite(ours), np.isfinite(square.ratio))
        assert np.abs(ours[both] - square.ratio[both]).max() < 1e-10
