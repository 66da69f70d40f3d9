"""Classes 7, 10, 11, 12 and the particle half of 13 (conftest.CLASSES): runs that lose nothing, hard cases detected."""
import json
import shutil

import numpy as np
import pytest

from spmrepro.sim.run import read_status

from .conftest import Outcome, spmrepro
from .scenes import TINY, scene, write

WAVE = "config/scenes/isolated-wave.yaml"


def simulate(scene_file, *args):
    return spmrepro("simulate", scene_file, "--no-progress", "--threads", "1", *args)


def arrays(path):
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


# -- 7: one run per directory, its state readable ----------------------------------------------------------
@pytest.mark.stress_quick
def test_finished_run_says_so(tmp_path, record):
    out = tmp_path / "out"
    outcome = simulate(write(tmp_path, TINY), "-o", out)
    status = read_status(out)
    record(7, outcome, "a finished run", f"exit 0, status.json: {status['state']} ({status['message']})")
    assert outcome.exit_code == 0 and status["state"] == "finished" and status["step"] == 12


@pytest.mark.stress_quick
def test_guard_stop_over_a_finished_run(tmp_path, record):
    """A finished run, then a run stopped by a guard into the same directory: no stale snapshot or summary."""
    out = tmp_path / "out"
    assert simulate(write(tmp_path, TINY), "-o", out).exit_code == 0
    bad = scene(initial__pressure_disc__pressure=1e6, physics__xi=0.5)
    outcome = simulate(write(tmp_path, bad, "bad.yaml"), "-o", out)
    status = read_status(out)
    record(7, outcome, "guard stop into the directory of a finished run",
           f"exit {outcome.exit_code}; left {sorted(p.name for p in out.iterdir())}; status {status['state']}")
    assert outcome.exit_code == 3 and status["state"] == "stopped"
    summary = json.loads((out / "summary.json").read_text())   # this run's: it says it stopped, and why
    assert summary["end"] == "stopped" and summary["message"] == status["message"]
    assert not (out / "snapshot.npz").exists()
    assert not (out / "checkpoint.npz").exists()   # the old run's: this one stopped before its first


@pytest.mark.stress_quick
def test_crash_over_a_finished_run(tmp_path, record, monkeypatch):
    from spmrepro.sim.engine import Engine

    out = tmp_path / "out"
    assert simulate(write(tmp_path, TINY), "-o", out).exit_code == 0
    original = Engine.step

    def crashing(self, dt=None):
        if self.state.step == 6:
            raise RuntimeError("simulated crash")
        return original(self, dt)

    monkeypatch.setattr(Engine, "step", crashing)
    outcome = simulate(write(tmp_path, scene(physics__xi=0.5), "other.yaml"), "-o", out)
    status = read_status(out)
    record(7, outcome, "crash (an exception at step 6) into the directory of a finished run",
           f"exit {outcome.exit_code} (the traceback of an unexpected error); status.json {status['state']}: {status['message']}; "
           f"checkpoint at step {int(arrays(out / 'checkpoint.npz')['step'])}")
    assert status["state"] == "failed" and "simulated crash" in status["message"]
    assert not (out / "snapshot.npz").exists() and not (out / "summary.json").exists()
    assert int(arrays(out / "checkpoint.npz")["step"]) == 4   # this run's last good checkpoint


# -- 10: resume with a longer t_end ---------------------------------------------------------------------------
@pytest.mark.stress_quick
@pytest.mark.parametrize("t_short", [0.01, 0.02])
def test_resume_with_longer_t_end_is_bit_identical(tmp_path, record, t_short):
    long = scene(run={"t_end": 0.03, "checkpoint_every": 5})
    short = scene(run={"t_end": t_short, "checkpoint_every": 5})
    straight, resumed = tmp_path / "straight", tmp_path / "resumed"
    assert simulate(write(tmp_path, long, "long.yaml"), "-o", straight).exit_code == 0
    assert simulate(write(tmp_path, short, "short.yaml"), "-o", resumed).exit_code == 0
    outcome = simulate(write(tmp_path, long, "long.yaml"), "-o", resumed, "--resume")
    a, b = arrays(straight / "snapshot.npz"), arrays(resumed / "snapshot.npz")
    differ = [k for k in a if a[k].tobytes() != b[k].tobytes()]
    record(10, outcome, f"t_end {t_short} then --resume to 0.03, against a straight 0.03 run",
           f"exit {outcome.exit_code}; {len(a) - len(differ)} of {len(a)} snapshot arrays bit-identical")
    assert outcome.exit_code == 0 and not differ, differ


@pytest.mark.stress_quick
def test_resume_with_the_same_t_end_is_bit_identical(tmp_path, record):
    cfg = scene(run={"t_end": 0.02, "checkpoint_every": 5})
    out = tmp_path / "out"
    assert simulate(write(tmp_path, cfg), "-o", out).exit_code == 0
    first = arrays(out / "snapshot.npz")
    outcome = simulate(write(tmp_path, cfg), "-o", out, "--resume")
    again = arrays(out / "snapshot.npz")
    record(10, outcome, "--resume of a finished run with the same t_end",
           f"exit {outcome.exit_code}; snapshot bit-identical: {all(first[k].tobytes() == again[k].tobytes() for k in first)}")
    assert all(first[k].tobytes() == again[k].tobytes() for k in first)


# -- 11: xi below xi_min ----------------------------------------------------------------------------------------
@pytest.mark.stress_quick
@pytest.mark.parametrize("beta, xi", [(0.1, 0.3), (1e-4, 0.3)])
def test_tensile_instability_is_detected(tmp_path, record, beta, xi):
    """Quiet strip (pulse 1e-4) below xi_min: a warning at load, then exit 3 naming the clumps and where."""
    out = tmp_path / "out"
    outcome = simulate(WAVE, "-o", out, "--set", f"physics.xi={xi}", "--set", f"initial.magnetic_field.beta={beta}",
                       "--set", "initial.pulse.amplitude=1e-4")
    record(11, outcome, f"isolated-wave strip, beta = {beta:g}, xi = {xi:g}, pulse 1e-4",
           outcome.stderr.splitlines()[-1] if outcome.stderr else "")
    assert outcome.stderr.startswith("spmrepro: warning: physics.xi = 0.3 is below xi_min")
    assert outcome.exit_code == 3 and "tensile instability" in outcome.stderr
    status = read_status(out)
    assert status["state"] == "stopped" and "clumps" in status["message"] and "x = [" in status["message"]


@pytest.mark.stress_quick
@pytest.mark.parametrize("beta, xi", [(0.1, 0.45), (0.1, 0.5)])
def test_at_or_above_xi_min_stays_quiet(tmp_path, record, beta, xi):
    """Same strip at xi >= xi_min, to past the time the xi = 0.3 strip clumps (t ~ 0.10): no warning, exit 0,
    and the velocity stays at the pulse's scale (the pulse spreads as a sound wave, it does not grow)."""
    out = tmp_path / "out"
    outcome = simulate(WAVE, "-o", out, "--set", f"physics.xi={xi}", "--set", f"initial.magnetic_field.beta={beta}",
                       "--set", "initial.pulse.amplitude=1e-4", "--set", "run.t_end=0.15")
    v = arrays(out / "snapshot.npz")["history_v_max"] if outcome.exit_code == 0 else np.array([np.nan])
    record(11 if beta == 0.1 else 13, outcome, f"isolated-wave strip, beta = {beta:g}, xi = {xi:g}, t = 0.15",
           f"exit {outcome.exit_code}; max|v| {v[0]:.3g} -> {v[-1]:.3g}")
    assert outcome.exit_code == 0 and "warning" not in outcome.stderr
    assert v.max() < 2 * v[0]


@pytest.mark.stress_quick
@pytest.mark.parametrize("xi", [0.5, 1.0])
def test_beta_1e_4_stable(tmp_path, record, xi):
    """beta = 1e-4 (v_A = 141 c) with the Riemann stress on a coarser strip (100 x 4, dx = 0.04) to t = 0.01
    (~25 Alfven crossings of h): exit 0, no warning (xi_min = 0.49995), max|v| does not grow."""
    out = tmp_path / "out"
    outcome = simulate(WAVE, "-o", out, "--set", f"physics.xi={xi}", "--set", "initial.magnetic_field.beta=1e-4",
                       "--set", "initial.pulse.amplitude=1e-4", "--set", "physics.stress=riemann",
                       "--set", "particles.lattice=[100, 4]", "--set", "run.t_end=0.01")
    v = arrays(out / "snapshot.npz")["history_v_max"] if outcome.exit_code == 0 else np.array([np.nan])
    record(13, outcome, f"beta = 1e-4, xi = {xi:g}, riemann strip 100 x 4, t = 0.01",
           f"exit {outcome.exit_code}; {len(v) - 1} steps, max|v| {v[0]:.3g} -> {v[-1]:.3g} (max {v.max():.3g})")
    assert outcome.exit_code == 0 and "warning" not in outcome.stderr
    assert v.max() <= v[0] * (1 + 1e-6)


@pytest.mark.stress_full
@pytest.mark.xfail(strict=True, reason="found by this suite: the central stress (no dissipation) at beta = 1e-4 lets "
                                       "lattice noise grow from 1e-4 to ~2 by t = 0.15 at xi = 1 (not yet explained)")
def test_beta_1e_4_central_stress(tmp_path, record):
    out = tmp_path / "out"
    outcome = simulate(WAVE, "-o", out, "--set", "initial.magnetic_field.beta=1e-4",
                       "--set", "initial.pulse.amplitude=1e-4", "--set", "run.t_end=0.15")
    v = arrays(out / "snapshot.npz")["history_v_max"] if outcome.exit_code == 0 else np.array([np.nan])
    record(13, outcome, "beta = 1e-4, xi = 1, central stress, isolated-wave strip, t = 0.15 (known failure)",
           f"exit {outcome.exit_code}; max|v| {v[0]:.3g} -> {v[-1]:.3g}")
    assert outcome.exit_code == 0 and v.max() < 2 * v[0]


# -- 12: huge contrast, collapsing time step --------------------------------------------------------------------
@pytest.mark.stress_quick
@pytest.mark.parametrize("pressure", [1e6, 1e9])
def test_huge_pressure_contrast(tmp_path, record, pressure):
    out = tmp_path / "out"
    outcome = simulate(write(tmp_path, scene(initial__pressure_disc__pressure=pressure)), "-o", out)
    status = read_status(out)
    record(12, outcome, f"pressure disc {pressure:g} in P = 1 (tiny box)")
    assert outcome.exit_code == 3 and outcome.stderr.count("\n") == 1 and "step" in outcome.stderr
    assert status["state"] == "stopped" and status["message"].startswith("step 1")


@pytest.mark.stress_quick
def test_collapsing_time_step(tmp_path, record, monkeypatch):
    """The engine's dt forced down by 1e7 after step 5 (as a runaway signal speed would): the run stops."""
    from spmrepro.sim.engine import Engine

    original = Engine.timestep

    def collapsing(self, rates):
        dt = original(self, rates)
        return dt * 1e-7 if self.state.step >= 5 else dt

    monkeypatch.setattr(Engine, "timestep", collapsing)
    out = tmp_path / "out"
    outcome = simulate(write(tmp_path, TINY), "-o", out)
    record(12, outcome, "time step collapsing by 1e7 at step 5")
    assert outcome.exit_code == 3 and "time step collapsed" in outcome.stderr and "particle" in outcome.stderr
    assert read_status(out)["state"] == "stopped"


# -- 13: particle hard cases ---------------------------------------------------------------------------------
BLAST = "config/scenes/blast-wave.yaml"


@pytest.mark.stress_full
@pytest.mark.parametrize("xi", [1.0, 0.5])
def test_blast_wave_128(tmp_path, record, xi):
    """The blast wave (beta = 0.02, P 100 in 1) at 128^2 to t = 0.03. Bound on the total-energy error:
    no term of the scheme creates energy (Riemann dissipation moves kinetic into thermal energy, Dedner
    damping and the xi term's div B part only remove it, physics §6-7), so E may rise only by the leapfrog's
    own second-order error, < 1e-3 E0; and the non-conservative div B terms act only where the blast has
    bent the field, so E may fall by at most the magnetic energy of the disturbed particles (|v| > 1e-3 v_max)."""
    out = tmp_path / "out"
    outcome = simulate(BLAST, "-o", out, "--set", "particles.lattice=[128, 128]", "--set", f"physics.xi={xi}",
                       "--threads", "2")
    snap = arrays(out / "snapshot.npz")
    e = snap["history_e_total"]
    speed = np.hypot(snap["v"][:, 0], snap["v"][:, 1])
    disturbed = speed > 1e-3 * speed.max()
    B2 = (snap["B"] ** 2).sum(axis=1) / (4 * np.pi)     # Gaussian -> Heaviside-Lorentz
    e_mag_disturbed = 0.5 * float((snap["m"] * B2 / snap["rho"])[disturbed].sum())
    rise, fall = (e.max() - e[0]) / e[0], (e[0] - e[-1]) / e[0]
    record(13, outcome, f"blast wave 128^2, xi = {xi:g}",
           f"exit {outcome.exit_code}; min rho {snap['rho'].min():.3g}, min u {snap['u'].min():.3g}; "
           f"E rise {rise:.2e} E0 (bound 1e-3), fall {fall:.2e} E0 (bound {e_mag_disturbed / e[0]:.2e})")
    assert outcome.exit_code == 0, outcome.stderr
    assert snap["rho"].min() > 0 and snap["u"].min() > 0
    assert rise < 1e-3 and fall < e_mag_disturbed / e[0]


COLLIDE = {
    "name": "colliding-beta-1e-3", "kernel": "truncated-gaussian", "h_fact": 1.2,
    "box": {"lo": [-2.25, -0.0625], "hi": [2.25, 0.0625], "boundary": ["periodic", "periodic"]},
    "particles": {"lattice": [288, 8]},
    "physics": {"eos": {"kind": "isothermal", "sound_speed": 1.0}, "stress": "riemann", "xi": 1.0,
                "cleaning": {"sigma": 0.3}},
    "initial": {"density": 1.0, "magnetic_field": {"beta": 1e-3},
                "left": {"velocity": [3.75, 0.0]}, "right": {"velocity": [-3.75, 0.0]}},
    "run": {"t_end": 0.05, "checkpoint_every": 500},
}


@pytest.mark.stress_full
def test_colliding_flows_beta_1e_3(tmp_path, record):
    """Colliding flows (v = +-3.75 c, field along the flow) at beta = 1e-3, a lattice 288 x 8, to t = 0.05: exit 0
    (no guard: positive density, no clumping, steady dt) and a compressed layer bounded by the jump: a field along
    the flow leaves the isothermal shock as in hydrodynamics, sqrt(X) - 1/sqrt(X) = v/c, X = 14.6; the layer may
    not overshoot it by more than half (noise), and must be compressed at least twofold (the layer has formed)."""
    out = tmp_path / "out"
    outcome = simulate(write(tmp_path, COLLIDE), "-o", out, "--threads", "2")
    snap = arrays(out / "snapshot.npz")
    v = 3.75
    jump = ((v + np.sqrt(v * v + 4.0)) / 2.0) ** 2
    record(13, outcome, "colliding flows, beta = 1e-3, 288 x 8 lattice, t = 0.05",
           f"exit {outcome.exit_code}; max rho {snap['rho'].max():.3g} (isothermal jump {jump:.3g}), "
           f"min rho {snap['rho'].min():.3g}")
    assert outcome.exit_code == 0, outcome.stderr
    assert snap["rho"].min() > 0 and 2.0 < snap["rho"].max() < 1.5 * jump
