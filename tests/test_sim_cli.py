"""`spmrepro simulate`: a periodic box from YAML, outputs, checkpoint/resume, one-line input errors."""
import json

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from spmrepro.cli import cli

SCENE = {
    "name": "tiny-box",
    "kernel": "truncated-gaussian",
    "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["periodic", "periodic"]},
    "particles": {"lattice": [12, 12]},
    "physics": {"eos": {"kind": "adiabatic", "gamma": 1.4}, "stress": "riemann", "xi": 1.0,
                "cleaning": {"sigma": 0.3}},
    "initial": {"density": 1.0, "pressure": 1.0, "magnetic_field": {"beta": 0.5},
                "pressure_disc": {"radius": 0.2, "pressure": 5.0}},
    "run": {"t_end": 1.0, "max_steps": 12, "checkpoint_every": 4},
}


def write_scene(tmp_path, scene, name="scene.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(scene))
    return path


def simulate(*args):
    return CliRunner().invoke(cli, ["simulate", *map(str, args), "--no-progress"])


def test_simulate_writes_snapshot_summary_checkpoint(tmp_path):
    out = tmp_path / "out"
    result = simulate(write_scene(tmp_path, SCENE), "-o", out)
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] == 12 and summary["particles"] == 144
    with np.load(out / "snapshot.npz") as snap:
        assert snap["x"].shape == (144, 2)
        assert np.all(snap["rho"] > 0)
        assert len(snap["history_e_total"]) == 13  # initial state + 12 steps
    assert (out / "checkpoint.npz").is_file()


def test_simulate_prints_one_line_or_the_json_summary_and_writes_to_results_sim(tmp_path, monkeypatch):
    """Without -o a run goes to results/sim/<scene name> below the working directory; stdout is one
    readable line, or with --json the summary as one JSON object."""
    monkeypatch.chdir(tmp_path)
    scene = write_scene(tmp_path, SCENE)
    result = simulate(scene)
    assert result.exit_code == 0, result.output
    run_dir = tmp_path / "results" / "sim" / "tiny-box"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert (run_dir / "snapshot.npz").is_file()
    assert result.stdout.startswith("tiny-box: 12 steps to t = ") and result.stdout.count("\n") == 1
    assert result.stdout.endswith(" -> results/sim/tiny-box\n")
    result = simulate(scene, "--json")
    assert result.exit_code == 0, result.output
    again = json.loads((run_dir / "summary.json").read_text())
    assert json.loads(result.stdout) == {"output": "results/sim/tiny-box", "end": "max_steps", "steps": 12,
                                         "t": again["t"], "e_total": again["last"]["e_total"],
                                         "div_B_max": again["last"]["div_B_max"]}
    assert again["t"] == summary["t"]


def test_resume_continues_bit_for_bit(tmp_path):
    """Stopping at step 8 and resuming to 12 gives exactly the uninterrupted run."""
    straight = tmp_path / "straight"
    assert simulate(write_scene(tmp_path, SCENE), "-o", straight).exit_code == 0
    interrupted = tmp_path / "interrupted"
    first = dict(SCENE, run=dict(SCENE["run"], max_steps=8))
    assert simulate(write_scene(tmp_path, first, "first.yaml"), "-o", interrupted).exit_code == 0
    result = simulate(write_scene(tmp_path, SCENE), "-o", interrupted, "--resume")
    assert result.exit_code == 0, result.output
    with np.load(straight / "snapshot.npz") as a, np.load(interrupted / "snapshot.npz") as b:
        for key in ("x", "v", "B", "u", "psi", "h"):
            np.testing.assert_array_equal(a[key], b[key])
        history = sorted(k for k in a.files if k.startswith("history_"))
        assert history and history == sorted(k for k in b.files if k.startswith("history_"))
        for key in history:
            assert a[key].dtype == b[key].dtype, key
            np.testing.assert_array_equal(a[key], b[key])


def test_resume_refuses_a_different_scene(tmp_path):
    out = tmp_path / "out"
    assert simulate(write_scene(tmp_path, SCENE), "-o", out).exit_code == 0
    other = dict(SCENE, physics=dict(SCENE["physics"], xi=0.5))
    result = simulate(write_scene(tmp_path, other, "other.yaml"), "-o", out, "--resume")
    assert result.exit_code == 2
    assert "different scene config" in result.stderr


def test_resume_without_checkpoint(tmp_path):
    result = simulate(write_scene(tmp_path, SCENE), "-o", tmp_path / "none", "--resume")
    assert result.exit_code == 2 and "--resume: no checkpoint" in result.stderr


def _set(scene, path, value):
    scene = json.loads(json.dumps(scene))
    node = scene
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return scene


@pytest.mark.parametrize("path,value,message", [
    (("kernel",), "spline", "kernel: 'spline' is not one of gaussian, truncated-gaussian, cubic"),
    (("physics", "stress"), "magic", "physics.stress: 'magic' is not one of"),
    (("particles", "lattice"), [-4, 8], "particles.lattice: must be a list of two positive integers, got [-4, 8]"),
    (("physics", "xi"), 1.5, "physics.xi: must be <= 1.0"),
    (("run", "t_end"), -1, "run.t_end: must be > 0"),
    (("initial", "density"), "dense", "initial.density: must be a number"),
    (("physics", "colour"), "blue", "physics.colour: unknown key"),
    (("physics", "stres"), "central", "physics.stres: unknown key (did you mean physics.stress?)"),
    (("initial", "magnetic_field", "bta"), 0.1, "initial.magnetic_field.bta: unknown key (did you mean "
     "initial.magnetic_field.beta?)"),
    (("physics", "stress"), "riemman", "physics.stress: 'riemman' is not one of central, artificial, riemann "
     "(did you mean riemann?)"),
    (("physics", "eos"), {"kind": "polytropic"}, "physics.eos.kind: 'polytropic' is not one of"),
])
def test_bad_scene_is_one_line_and_no_output(tmp_path, path, value, message):
    out = tmp_path / "out"
    result = simulate(write_scene(tmp_path, _set(SCENE, path, value)), "-o", out)
    assert result.exit_code == 2
    assert result.stderr.strip().count("\n") == 0 and message in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_malformed_yaml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("physics: {xi: [1\n")
    result = simulate(bad, "-o", tmp_path / "out")
    assert result.exit_code == 2 and "malformed YAML" in result.stderr and result.stderr.count("\n") == 1
    result = simulate(tmp_path / "missing.yaml", "-o", tmp_path / "out")
    assert result.exit_code == 2 and "file not found" in result.stderr
    assert not (tmp_path / "out").exists()


def test_guard_stop_is_one_line_exit_3_and_keeps_last_checkpoint(tmp_path, monkeypatch):
    from spmrepro.sim.engine import Engine, GuardError

    original = Engine.guard

    def failing_guard(self):
        original(self)
        if self.state.step == 6:
            raise GuardError(f"step 6, t = {self.state.t:.6g}: particle 3: density = -1 is not positive")

    monkeypatch.setattr(Engine, "guard", failing_guard)
    out = tmp_path / "out"
    result = simulate(write_scene(tmp_path, SCENE), "-o", out)
    assert result.exit_code == 3
    assert result.stderr.count("\n") == 1 and "step 6" in result.stderr and "particle 3" in result.stderr
    with np.load(out / "checkpoint.npz") as ckpt:
        assert int(ckpt["step"]) == 4  # the last good checkpoint (every 4 steps), not the bad state
    assert not (out / "snapshot.npz").exists()


def test_scene_plane_wave_and_beta_field():
    from spmrepro.sim.scene import build_scene
    from spmrepro.sim.state import hl_to_gauss

    cfg = dict(SCENE, physics={"eos": {"kind": "isothermal"}, "stress": "central"},
               initial={"magnetic_field": {"beta": 0.1}, "plane_wave": {"amplitude": 1e-3, "wavevector": [1, 0]}})
    scene = build_scene(cfg)
    s = scene.state
    np.testing.assert_allclose(s.v[:, 0], 1e-3 * np.sin(2 * np.pi * s.x[:, 0]), rtol=0, atol=1e-15)
    assert np.all(s.v[:, 1] == 0)
    # beta = 8 pi P / B^2 (Gaussian) with P = c^2 rho = 1: B = sqrt(80 pi) = 15.853 (physics §1)
    assert hl_to_gauss(s.b[0, 0] * 1.0) == pytest.approx(np.sqrt(80 * np.pi), rel=1e-12)


def test_resume_if_unchanged_continues_a_killed_run_and_restarts_a_changed_one(tmp_path):
    """What the pipeline's simulate rule relies on after a killed job: the same scene resumes from its
    checkpoint (and ends in the bits of an uninterrupted run); a changed scene starts afresh."""
    scene = write_scene(tmp_path, SCENE)
    whole, part = tmp_path / "whole", tmp_path / "part"
    assert simulate(scene, "-o", whole).exit_code == 0
    assert simulate(scene, "-o", part, "--set", "run.max_steps=8").exit_code == 0   # "killed" after step 8
    (part / "snapshot.npz").unlink()
    result = simulate(scene, "-o", part, "--resume-if-unchanged")
    assert result.exit_code == 0, result.output
    assert "resuming from" in result.output
    with np.load(whole / "snapshot.npz") as a, np.load(part / "snapshot.npz") as b:
        assert all(np.array_equal(a[k], b[k]) for k in ("x", "v", "B", "rho", "u", "psi"))
    changed = simulate(scene, "-o", part, "--resume-if-unchanged", "--set", "physics.xi=0.5")
    assert changed.exit_code == 0, changed.output
    assert "resuming" not in changed.output
    assert json.loads((part / "summary.json").read_text())["steps"] == 12


def test_resume_if_unchanged_does_not_resume_another_engines_checkpoint(tmp_path, monkeypatch):
    """After an engine change the pipeline reruns its simulate jobs (the engine's source is their input); a
    finished run's checkpoint sits at its end, so resuming it would hand back the old engine's result. A
    checkpoint written by other engine source (run.engine_digest) is not resumed: the run starts afresh."""
    from spmrepro.sim import run

    scene = write_scene(tmp_path, SCENE)
    out = tmp_path / "run"
    assert simulate(scene, "-o", out, "--set", "run.max_steps=8").exit_code == 0
    monkeypatch.setattr(run, "engine_digest", lambda: "another engine")
    result = simulate(scene, "-o", out, "--resume-if-unchanged")
    assert result.exit_code == 0, result.output
    assert "resuming" not in result.output
    assert json.loads((out / "summary.json").read_text())["steps"] == 12
