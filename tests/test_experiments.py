"""The experiment analyses (spmrepro.experiments) on states whose answer is known: a snapshot that *is* the
exact solution must measure as exact, to the accuracy of the sampling (stated per test)."""
import math

import numpy as np
import pytest

from spmrepro.experiments import blast_wave, colliding_flows, hydrostatic, isolated_wave
from spmrepro.experiments.snapshot import Snapshot
from spmrepro.sim.state import Box, lattice_positions


def snapshot(scene, x, v=None, rho=None, h=None, t=0.0):
    n = len(x)
    snap = Snapshot(x=np.asarray(x, float), v=np.zeros((n, 2)) if v is None else v, B=np.zeros((n, 2)),
                    rho=np.ones(n) if rho is None else rho, P=np.ones(n), u=np.zeros(n), psi=np.zeros(n),
                    h=np.full(n, 0.01) if h is None else h, m=np.full(n, 1.0 / n), div_B_error=np.zeros(n))
    snap.t, snap.steps, snap.scene, snap.path = t, 0, scene, "test"
    return snap


WAVE_SCENE = {"kernel": "cubic", "h_fact": 1.2, "box": {"lo": [-2.0, -0.08], "hi": [2.0, 0.08]},
              "particles": {"lattice": [400, 16]}, "physics": {"xi": 0.5},
              "initial": {"pulse": {"amplitude": 0.01, "width_h": 3, "centre": 0.0}}}


def test_exact_pulse_measures_as_exact():
    box = Box((-2.0, -0.08), (2.0, 0.08))
    x = lattice_positions(box, (400, 16))
    p = {"amplitude": 0.01, "width": 3 * 1.2 * 0.01}
    v = np.zeros_like(x)
    v[:, 0] = isolated_wave.exact_velocity(x[:, 0], 0.6, p["amplitude"], p["width"])
    m = isolated_wave.run_measures(snapshot(WAVE_SCENE, x, v, t=0.6))[0]
    assert m["l1_error"] < 1e-15
    assert m["reach_ahead"] == 0.0
    # parabola through three samples of a Gaussian of width 3.6 dx: peak position to a small fraction of dx,
    # height to (dx/w)^2-order relative error
    assert abs(m["peak_x"] - 0.6) < 0.05 * 0.01
    assert abs(m["peak_v"] / 0.005 - 1) < (0.01 / p["width"]) ** 2
    assert m["width"] == pytest.approx(0.036)
    # the half level comes from the parabola's height, the crossings are linear between columns: (dx/w)^2 order too
    assert m["fwhm_exact"] == pytest.approx(2 * 0.036 * math.sqrt(math.log(2)))
    assert abs(m["fwhm"] / m["fwhm_exact"] - 1) < (0.01 / p["width"]) ** 2


def test_pulse_running_ahead_is_measured():
    box = Box((-2.0, -0.08), (2.0, 0.08))
    x = lattice_positions(box, (400, 16))
    v = np.zeros_like(x)
    v[:, 0] = isolated_wave.exact_velocity(x[:, 0], 0.6, 0.01, 0.036)
    v[:, 0] += np.where(np.abs(x[:, 0] - 0.8) < 0.006, 0.001, 0.0)       # a precursor 0.2 ahead, 40 % of A/2
    m = isolated_wave.run_measures(snapshot(WAVE_SCENE, x, v, t=0.6))[0]
    # each of the two reach points is quantised to the column spacing dx = 0.01
    assert m["reach_ahead"] == pytest.approx(0.8 - (0.6 + 0.036 * math.sqrt(math.log(20))), abs=2 * 0.01)


def test_two_shock_solution():
    assert colliding_flows.shock_speed(3.75) == pytest.approx(0.25, rel=1e-14)
    u, V = 3.75, 0.25
    assert ((u + V) / 1.0) ** 2 == 16.0
    scene = {"initial": {"density": 1.0, "left": {"velocity": [3.75, 0.0]}, "right": {"velocity": [-3.75, 0.0]}},
             "physics": {"eos": {"kind": "isothermal", "sound_speed": 1.0}}}
    x = np.stack([np.linspace(-1.5, 1.5, 30001), np.zeros(30001)], axis=1)
    rho = colliding_flows.exact_density(x[:, 0], 0.2, 3.75)
    m = colliding_flows.run_measures(snapshot(scene, x, rho=rho, t=0.2))
    assert m["plateau_mean"] == 16.0 and m["plateau_std"] == 0.0
    spacing = 3.0 / 30000
    assert abs(m["disturbance_x"] - 0.05) <= spacing
    assert abs(m["disturbance_x_left"] - 0.05) <= spacing and abs(m["disturbance_x_right"] - 0.05) <= spacing
    assert m["disturbance_x"] == max(m["disturbance_x_left"], m["disturbance_x_right"])
    assert abs(m["disturbance_speed"] - 4.0) <= spacing / 0.2
    assert m["ahead_deviation"] == 0.0 and m["inflow_density"] == 1.0


def test_a_dip_ahead_of_the_shock_is_measured_beyond_four_h_only():
    """ahead_deviation: the largest |rho/rho_1 - 1| more than AHEAD_H upstream h (h = 0.01) ahead of the exact
    shock at 0.05; a dip inside that reach is the shock's own and does not count."""
    scene = {"initial": {"density": 1.0, "left": {"velocity": [3.75, 0.0]}, "right": {"velocity": [-3.75, 0.0]}},
             "physics": {"eos": {"kind": "isothermal", "sound_speed": 1.0}}}
    x = np.stack([np.linspace(-1.5, 1.5, 30001), np.zeros(30001)], axis=1)
    rho = colliding_flows.exact_density(x[:, 0], 0.2, 3.75)
    rho[np.abs(x[:, 0] - 0.08) < 0.002] = 0.7                 # 3 h ahead: inside AHEAD_H = 4 h
    rho[np.abs(x[:, 0] + 0.12) < 0.002] = 0.9                 # 7 h ahead, on the other side
    m = colliding_flows.run_measures(snapshot(scene, x, rho=rho, t=0.2))
    assert colliding_flows.AHEAD_H == 4.0
    assert m["ahead_deviation"] == pytest.approx(0.1, rel=1e-12)
    assert m["disturbance_x"] == pytest.approx(0.122, abs=1e-4)


def test_hydrostatic_profile_is_sech2_for_the_paper_set_up():
    scene = {"box": {"lo": [-2.0, -0.25], "hi": [2.0, 0.25], "boundary": ["wall", "periodic"]},
             "initial": {"density": math.tanh(2) / 2},
             "physics": {"gravity": {"g0": 2.0, "scale": 1.0}, "eos": {"kind": "isothermal", "sound_speed": 1.0}}}
    x = np.stack([np.linspace(-1.99, 1.99, 4001), np.zeros(4001)], axis=1)
    snap = snapshot(scene, x, rho=1.0 / np.cosh(x[:, 0]) ** 2)
    p = hydrostatic.profile_parameters(snap)
    assert p["rho_c"] == pytest.approx(1.0, rel=1e-10)           # quad's tolerance
    m = hydrostatic.run_measures(snap)
    assert m["median_abs_residual_bulk"] < 1e-9 and m["median_abs_residual_walls"] < 1e-9
    assert m["median_residual_centre"] < 1e-9 and abs(m["median_residual_tails"]) < 1e-9


def test_wall_layer_is_the_particles_with_a_mirror_ghost_neighbour():
    """On a line with uniform h the nearest image is that of the particle beside the wall, at 2.01 for the wall
    at 2: a particle is in the layer iff 2.01 - |x| < R h (truncated Gaussian: R = 3.1), whatever the others' h."""
    scene = {"kernel": "truncated-gaussian",
             "box": {"lo": [-2.0, -0.25], "hi": [2.0, 0.25], "boundary": ["wall", "periodic"]}}
    x = np.stack([np.linspace(-1.99, 1.99, 399), np.zeros(399)], axis=1)
    h = np.full(399, 0.05)
    layer = hydrostatic.wall_layer(snapshot(scene, x, h=h))
    assert np.array_equal(layer, 2.01 - np.abs(x[:, 0]) < 3.1 * 0.05)
    h[0] = 0.2                                   # the larger h of a pair decides: the partner's reach is x < -1.39
    layer = hydrostatic.wall_layer(snapshot(scene, x, h=h))
    assert np.array_equal(layer[:200], x[:200, 0] + 2.0 < 3.1 * 0.2 - 0.01 + 1e-12) and layer[0]


def test_blast_map_of_a_uniform_lattice():
    n = 64
    box = Box((-0.5, -0.5), (0.5, 0.5))
    x = lattice_positions(box, (n, n))
    scene = {"kernel": "truncated-gaussian", "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5]}}
    snap = snapshot(scene, x, h=np.full(n * n, 1.2 / n))
    gx, gy, rho = blast_wave.density_map(snap, n)
    # grid points on the particles: the lattice sum of W at h = 1.2 dx, 1 - 2.9e-5 for the truncated Gaussian
    assert np.abs(rho - 1).max() < 1e-4
    assert blast_wave.mirror_asymmetry(rho) < 1e-13
    d = blast_wave.disorder(snap)
    assert d["nn_spread"] < 1e-12 and d["paired_fraction"] == 0.0 and d["nn_mean"] == pytest.approx(1.0)


def _save_and_plot(tmp_path, name, reduced, number):
    """The analyse step's file format and the figure module that reads it (what the pipeline runs)."""
    from spmrepro.experiments.snapshot import measures_array
    from spmrepro.figures import figure_module, style
    from spmrepro.linear.scans import load_scan, save_scan

    spec, arrays, measures = reduced
    save_scan(tmp_path / f"{name}.npz", name, spec, {**arrays, "measures": measures_array(measures)})
    fig = figure_module(number).plot([load_scan(tmp_path / f"{name}.npz")])
    out = tmp_path / f"fig{number:02d}.png"
    style.save(fig, [out])
    return out


def test_fig08_from_exact_runs(tmp_path):
    box = Box((-2.0, -0.08), (2.0, 0.08))
    x = lattice_positions(box, (400, 16))
    snaps = []
    for xi in (1.0, 0.5):
        for kernel in ("truncated-gaussian", "cubic", "quintic"):
            v = np.zeros_like(x)
            v[:, 0] = isolated_wave.exact_velocity(x[:, 0], 0.6, 0.01, 0.036)
            scene = {**WAVE_SCENE, "kernel": kernel, "physics": {"xi": xi},
                     "initial": {**WAVE_SCENE["initial"], "magnetic_field": {"beta": 0.1}}}
            snaps.append(snapshot(scene, x, v, t=0.6))
    assert _save_and_plot(tmp_path, "isolated_wave", isolated_wave.reduce(snaps), 8).stat().st_size > 10_000


def test_fig09_fig10_fig11_from_synthetic_runs(tmp_path):
    xs = np.stack([np.linspace(-2.2, 2.2, 4001), np.zeros(4001)], axis=1)
    flows, hydro = [], []
    for beta in (0.1, 0.01):
        for xi in (1.0, 0.5):
            scene = {"initial": {"left": {"velocity": [3.75, 0]}, "magnetic_field": {"beta": beta}}, "physics": {"xi": xi}}
            flows.append(snapshot(scene, xs, rho=colliding_flows.exact_density(xs[:, 0], 0.2, 3.75), t=0.2))
            hscene = {"box": {"lo": [-2.0, -0.25], "hi": [2.0, 0.25], "boundary": ["wall", "periodic"]}, "initial": {"density": math.tanh(2) / 2,
                      "magnetic_field": {"beta": beta}}, "physics": {"xi": xi, "gravity": {"g0": 2.0, "scale": 1.0}}}
            hx = xs[np.abs(xs[:, 0]) < 2]
            hydro.append(snapshot(hscene, hx, rho=1 / np.cosh(hx[:, 0]) ** 2, t=3.0))
    assert _save_and_plot(tmp_path, "colliding_flows", colliding_flows.reduce(flows), 9).stat().st_size > 10_000
    assert _save_and_plot(tmp_path, "hydrostatic", hydrostatic.reduce(hydro), 10).stat().st_size > 10_000
    n = 32
    lat = lattice_positions(Box((-0.5, -0.5), (0.5, 0.5)), (n, n))
    blasts = [snapshot({"kernel": "truncated-gaussian", "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5]}, "physics": {"xi": xi}},
                       lat, h=np.full(n * n, 1.2 / n), t=0.03) for xi in (1.0, 0.5)]
    assert _save_and_plot(tmp_path, "blast_wave", blast_wave.reduce(blasts), 11).stat().st_size > 5_000


def test_experiment_reference_numbers_come_from_code_not_from_the_file(tmp_path):
    """The stored file holds values only: a missing, non-numeric or changed value is a miss; the set of
    numbers checked and their tolerance come from spmrepro.checks.experiment_reference."""
    from spmrepro.checks import experiment_reference as xref
    from spmrepro.experiments.snapshot import measures_array
    from spmrepro.linear.scans import load_scan, save_scan

    box = Box((-2.0, -0.08), (2.0, 0.08))
    x = lattice_positions(box, (400, 16))
    v = np.zeros_like(x)
    v[:, 0] = isolated_wave.exact_velocity(x[:, 0], 0.6, 0.01, 0.036)
    spec, arrays, measures = isolated_wave.reduce([snapshot(WAVE_SCENE, x, v, t=0.6)])
    save_scan(tmp_path / "isolated_wave.npz", "isolated_wave", spec, {**arrays, "measures": measures_array(measures)})
    scans = {"isolated_wave": load_scan(tmp_path / "isolated_wave.npz")}
    stored = xref.build(scans)
    assert len(stored["values"]) == len(xref.MEASURES["isolated_wave"])
    assert xref.check(stored, scans) == ([], len(stored["values"]))
    first = next(iter(stored["values"]))
    tampered = {**stored, "values": {k: v for k, v in stored["values"].items() if k != first}}
    assert [m["tolerance"] for m in xref.check(tampered, scans)[0]] == ["value missing from the file"]
    for bad in ("1.0", None, True):
        assert len(xref.check({**stored, "values": {**stored["values"], first: bad}}, scans)[0]) == 1
    moved = {**stored, "values": {**stored["values"], first: stored["values"][first] * (1 + 100 * xref.RTOL_ROUNDOFF) + 1}}
    assert len(xref.check(moved, scans)[0]) == 1
    assert len(xref.check({**stored, "rtol": 1.0, "values": moved["values"]}, scans)[0]) == 1   # a tolerance in the file is ignored


def test_experiment_reference_key_is_the_configured_end_not_the_time_reached():
    """A run that stops when it has relaxed (v_max_below) ends at a time round-off moves: its stored
    numbers are found under the same key whatever that time, and a run configured to end elsewhere (the
    CI-sized one) gets a key of its own."""
    from spmrepro.checks import experiment_reference as xref

    def key(t, t_end):
        scene = {**WAVE_SCENE, "run": {"t_end": t_end, "stop_when": {"v_max_below": 1e-3}}}
        return xref._run_key(snapshot(scene, np.zeros((4, 2)), t=t).describe())

    assert key(17.1657130135, 20.0) == key(17.1657130141, 20.0)
    assert key(3.0, 3.0) != key(17.1657130135, 20.0)
