"""The artificial stress's viscosity switch (terms/viscosity_switch.py, physics §5.4): it still captures
the Sod shock, it dissipates a smooth pulse less than constant alpha, alpha stays within its bounds, and
a run with it resumes and threads bit for bit."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from spmrepro.atlas.pulse import relative_l1, run_overrides
from spmrepro.config import read_yaml
from spmrepro.errors import InputError
from spmrepro.experiments.shock_tube import ShockTube, exact_solution, hydro_physics, phase_runs, star_state
from spmrepro.experiments.snapshot import load_snapshot
from spmrepro.sim.run import run_scene
from spmrepro.sim.scene import apply_overrides, build_scene, read_scene_yaml
from spmrepro.sim.terms.viscosity_switch import ViscositySwitch

ROOT = Path(__file__).resolve().parents[1]
SWITCH = ViscositySwitch()


def test_the_switch_captures_the_sod_shock_with_an_l1_error_no_worse():
    """The density L1 error with the switch over that with constant alpha = 1, paired at each of four lattice
    phases. The paired ratio varies over the phases with a standard deviation of 0.01 to 0.02 (100, 200 and
    400 columns: `python bench/viscosity_switch.py`), so the mean of four has a standard error of at most
    0.01: "no worse" is a mean ratio below 1 + 2 x 0.01."""
    constant, switch = (np.array([e for e, _ in phase_runs(hydro_physics(**s))])
                        for s in ({}, {"viscosity_switch": SWITCH}))
    assert np.mean(switch / constant) <= 1.02, (switch, constant)


def test_the_switched_shock_sits_where_the_exact_one_does():
    """Captured: the density jump to the unshocked gas is within two smoothing lengths of the exact shock
    (a captured shock is spread over the kernel's width), and the plateau behind it within 5 % of the
    Rankine-Hugoniot density (the post-shock ringing of an SPH shock, a few per cent, averages out over it)."""
    engine = ShockTube(columns=200).run(hydro_physics(viscosity_switch=SWITCH))
    s, h = engine.state, 1.2 / 200
    x, rho = s.x[:, 0], s.rho
    x_exact = np.linspace(0.0, 0.5, 20001)
    rho_exact = exact_solution(x_exact, s.t)[0]
    shock = x_exact[np.flatnonzero(rho_exact > 0.125)[-1]]
    plateau = rho_exact[np.searchsorted(x_exact, shock) - 10]
    half = 0.5 * (plateau + 0.125)
    order = np.argsort(x)
    crossing = x[order][np.flatnonzero((rho[order] > half) & (x[order] > 0.0))[-1]]
    assert abs(crossing - shock) < 2 * h
    behind = (x > shock - 0.1) & (x < shock - 3 * h)
    assert abs(rho[behind].mean() / plateau - 1) < 0.05
    assert star_state()[0] == pytest.approx(0.30313, abs=1e-5)  # the exact solution's star pressure (Toro)


def test_alpha_stays_between_its_floor_and_alpha_max():
    """The rate relaxes alpha to alpha_min and drives it towards alpha_max, never past either."""
    engine = ShockTube(columns=100).setup(hydro_physics(viscosity_switch=SWITCH))
    peak = 0.0
    while engine.state.t < 0.2:
        engine.step()
        alpha = engine.state.alpha
        assert alpha.min() >= SWITCH.alpha_min * (1 - 1e-12) and alpha.max() <= SWITCH.alpha_max
        peak = max(peak, float(alpha.max()))
    assert peak > 0.5  # the shock raised it well above the floor (~0.9 expected: terms/viscosity_switch.py)


def pulse_scene(columns, switch):
    """The atlas's pulse run (kernel truncated-gaussian, h = 1.2 dx, xi = 1/2, beta = 0.1), artificial stress
    with or without the switch (the atlas's treatments artificial-switch and artificial)."""
    spec = read_yaml(ROOT / "config" / "config.yaml")["accuracy_cost"]["pulse"]
    run = {"kernel": "truncated-gaussian", "h_over_dx": 1.2, "xi": 0.5,
           "stress": "artificial-switch" if switch else "artificial", "beta": 0.1, "columns": columns}
    return apply_overrides(read_scene_yaml(ROOT / spec["scene"]), run_overrides(spec, run))


@pytest.fixture(scope="module")
def pulse_runs(tmp_path_factory):
    """The accuracy-cost atlas's fixed-width pulse (atlas/pulse.py) at 80 columns, constant alpha and switched."""
    out = {}
    for switch in (False, True):
        directory = tmp_path_factory.mktemp("switch" if switch else "constant")
        run_scene(build_scene(pulse_scene(80, switch)), directory, progress=False)
        out[switch] = load_snapshot(directory / "snapshot.npz")
    return out


def test_the_switch_dissipates_a_smooth_pulse_less(pulse_runs):
    """Away from shocks alpha decays to 0.1, so the pulse's relative L1 error, dominated at this
    resolution by the viscosity's damping of its peak, falls at least by half (the claim the switch makes)."""
    constant, switch = (relative_l1(pulse_runs[s]) for s in (False, True))
    assert switch < 0.5 * constant, (switch, constant)


def test_a_switched_snapshot_holds_alpha(pulse_runs):
    alpha = pulse_runs[True]["alpha"]
    assert alpha.shape == pulse_runs[True]["rho"].shape and 0.1 <= alpha.min() < alpha.max() <= 2.0
    assert "alpha" not in pulse_runs[False]


SCENE = {
    "name": "switch",
    "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["wall", "periodic"]},
    "particles": {"lattice": [20, 16]},
    "physics": {"eos": {"kind": "adiabatic", "gamma": 1.4}, "stress": "artificial", "xi": 0.5,
                "viscosity_switch": {}},
    "initial": {"density": 1.0, "pressure": 1.0, "magnetic_field": {"B": [2.0, 1.0]},
                "pressure_disc": {"radius": 0.2, "pressure": 20.0}},
    "run": {"t_end": 1.0, "max_steps": 10, "checkpoint_every": 5},
}


def simulate(tmp_path, scene, out, *args, threads=1):
    path = tmp_path / f"{out}.yaml"
    path.write_text(yaml.safe_dump(scene))
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    subprocess.run([sys.executable, "-c", "from spmrepro.cli import main; main()", "simulate", str(path), "-o", str(tmp_path / out),
                    "--threads", str(threads), "--no-progress", *args], env=env, check=True, capture_output=True)
    with np.load(tmp_path / out / "snapshot.npz") as data:
        return {k: data[k] for k in data.files}


def test_a_switched_run_resumes_and_threads_bit_for_bit(tmp_path):
    straight = simulate(tmp_path, SCENE, "straight")
    two = simulate(tmp_path, SCENE, "straight2", threads=2)
    simulate(tmp_path, dict(SCENE, run=dict(SCENE["run"], max_steps=5)), "resumed")
    resumed = simulate(tmp_path, SCENE, "resumed", "--resume")
    for other in (two, resumed):
        assert other.keys() == straight.keys()
        for key in ("x", "v", "B", "u", "alpha", "h", "history_e_total"):
            assert other[key].tobytes() == straight[key].tobytes(), key


def test_the_switch_needs_the_artificial_stress():
    cfg = dict(SCENE, physics=dict(SCENE["physics"], stress="riemann"))
    with pytest.raises(InputError, match=r"^physics\.viscosity_switch: needs physics\.stress: artificial, not 'riemann'$"):
        build_scene(cfg)
    with pytest.raises(InputError, match=r"physics\.viscosity_switch\.decai: unknown key \(did you mean "
                                         r"physics\.viscosity_switch\.decay\?\)"):
        build_scene(dict(SCENE, physics=dict(SCENE["physics"], viscosity_switch={"decai": 0.2})))
