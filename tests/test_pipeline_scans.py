"""Linear jobs: data files carry their parameters and hold exactly what the solver returns."""
import json

import numpy as np
import pytest
from click.testing import CliRunner

from spmrepro.cli import cli
from spmrepro.errors import InputError
from spmrepro.linear import dispersion
from spmrepro.linear.scans import compressible_phase_velocity, grid_axis, load_scan, run_job, save_scan

ANGLE = {"kind": "angle", "kernels": ["gaussian", "cubic"], "panels": [{"beta": 0.1, "h_over_dx": 1.2}],
         "xi": 1.0, "k": 1e-3, "n_theta": 5}
MAP = {"kind": "map", "kernel": "gaussian", "h_over_dx": 1.2, "beta": 0.1, "xi": [1.0, 0.5], "n_grid": 8}
BETA = {"kind": "beta", "kernel": "gaussian", "h_over_dx": 1.2, "xi": 1.0, "theta": 0.0, "beta_min": 0.01,
        "beta_max": 0.1, "n_beta": 3, "k_min": 0.05, "n_k": 20}


def test_data_file_carries_its_parameters(tmp_path):
    path = tmp_path / "angle.npz"
    save_scan(path, "angle", ANGLE, run_job("angle", ANGLE))
    scan = load_scan(path)
    assert scan.name == "angle" and scan.spec == ANGLE
    assert scan["fast_phase_velocity"].shape == (1, 2, 5)


def test_angle_scan_matches_direct_solver_calls():
    arrays = run_job("angle", ANGLE)
    theta = arrays["theta"][2]
    res = dispersion("cubic", 1.2, 0.1, 1.0, np.array([1e-3 * np.cos(theta)]), np.array([1e-3 * np.sin(theta)]))
    assert arrays["slow_omega2"][0, 1, 2] == pytest.approx(res.slow.omega2[0], rel=1e-12)
    assert arrays["fast_omega2"][0, 1, 2] == pytest.approx(res.fast.omega2[0], rel=1e-12)
    assert arrays["theta"][-1] == pytest.approx(np.pi / 2)


def test_map_grid_has_nodes_on_the_axes_and_matches_solver():
    axis = grid_axis(8)
    assert len(axis) == 9 and axis[4] == 0.0 and axis[0] == -1.0 and axis[-1] == 1.0 and np.allclose(axis, -axis[::-1])
    arrays = run_job("map", MAP)
    assert arrays["slow_ratio"].shape == (2, 9, 9)
    assert np.isnan(arrays["slow_ratio"][:, 4, 4]).all() and np.isfinite(arrays["fast_ratio"][:, 5, 4]).all()
    res = dispersion("gaussian", 1.2, 0.1, 0.5, np.array([axis[5]]), np.array([axis[2]]))
    assert arrays["slow_omega2"][1, 5, 2] == pytest.approx(res.slow.omega2[0], rel=1e-12)


def test_compressible_selection():
    fv, sv = np.array([3.0, 2.0, 1.0]), np.array([1.0, 0.5, 0.2])
    fc, sc = np.array([True, False, True]), np.array([False, True, True])
    out = compressible_phase_velocity(fv, fc, sv, sc)
    assert out[0] == 3.0 and out[1] == 0.5 and np.isnan(out[2])


def test_beta_scan_maximum_refines_the_stored_line():
    """The refined maximum is at least the best sample, lies between its neighbours, and is the solver's
    compressible speed there."""
    from spmrepro.linear.extrema import compressible_velocity

    arrays = run_job("beta", BETA)
    cv, k = arrays["compressible_phase_velocity"], arrays["k"]
    vmax, kmax = arrays["max_compressible_phase_velocity"], arrays["k_at_max"]
    assert np.all(vmax >= np.nanmax(cv, axis=1)) and np.allclose(vmax, np.nanmax(cv, axis=1), rtol=1e-2)
    for m, beta in enumerate(arrays["beta"]):
        i = int(np.nanargmax(cv[m]))
        assert k[max(i - 1, 0)] <= kmax[m] <= k[min(i + 1, len(k) - 1)]
        params = {"kernel": "gaussian", "h_over_dx": 1.2, "beta": beta, "xi": 1.0}
        assert compressible_velocity(params, kmax[m], 0.0)[0] == pytest.approx(vmax[m], rel=1e-14)
    assert np.allclose(arrays["alfven_speed"], np.sqrt(2 / arrays["beta"]))


def test_stability_scan_finds_eq26_threshold():
    spec = {"kind": "stability", "kernels": ["quintic"], "h_over_dx": [1.2], "beta": [0.1], "dxi": 0.01, "n_grid": 6}
    arrays = run_job("stability", spec)
    assert arrays["xi_min"][0, 0, 0] == pytest.approx(0.45, abs=1e-9)
    assert arrays["unstable_fraction_below"][0, 0, 0] > 0


def test_bad_job_is_input_error():
    with pytest.raises(InputError, match="linear.x.n_grid: 7 is not a multiple of 2"):
        run_job("x", {**MAP, "n_grid": 7})


def test_scan_cli_writes_file_and_rejects_bad_json(tmp_path):
    out = tmp_path / "m.npz"
    result = CliRunner().invoke(cli, ["pipeline", "scan", "m", "--spec", json.dumps(MAP), "--output", str(out)])
    assert result.exit_code == 0, result.output
    assert load_scan(out).spec == MAP
    bad = tmp_path / "bad.npz"
    result = CliRunner().invoke(cli, ["pipeline", "scan", "m", "--spec", "{kind: map", "--output", str(bad)])
    assert result.exit_code == 2 and "--spec: not valid JSON" in result.output and not bad.exists()
    result = CliRunner().invoke(cli, ["pipeline", "scan", "m", "--spec", json.dumps({**MAP, "kernel": "foo"}),
                                      "--output", str(bad)])
    assert result.exit_code == 2 and "linear.m.kernel: 'foo'" in result.output and not bad.exists()


def test_load_scan_rejects_foreign_file(tmp_path):
    other = tmp_path / "other.npz"
    np.savez(other, x=np.arange(3))
    with pytest.raises(InputError, match="is not a spmrepro scan file"):
        load_scan(other)
    with pytest.raises(InputError, match="file not found"):
        load_scan(tmp_path / "none.npz")
