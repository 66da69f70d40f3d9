"""What a user sees in a log: status lines with simulated time, step, dt, ETA; the compile notice."""
import json

import yaml
from click.testing import CliRunner

from spmrepro.cli import cli
from spmrepro.sim import progress

SCENE = {
    "name": "logged",
    "box": {"lo": [-0.5, -0.05], "hi": [0.5, 0.05]},
    "particles": {"lattice": [20, 2]},
    "physics": {"eos": {"kind": "isothermal"}, "stress": "central"},
    "initial": {"pulse": {"amplitude": 0.01, "width_h": 3}},
    "run": {"t_end": 0.05},
}


def test_a_log_gets_status_lines_and_a_closing_line(tmp_path, monkeypatch):
    monkeypatch.setattr(progress, "LOG_INTERVAL", 0.0)  # a line after every step instead of every 10 s
    scene = tmp_path / "s.yaml"
    scene.write_text(yaml.safe_dump(SCENE))
    result = CliRunner().invoke(cli, ["simulate", str(scene), "-o", str(tmp_path / "out"), "--no-progress"])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    lines = [line for line in result.stderr.splitlines() if line.startswith("logged: ")]
    assert len(lines) == summary["steps"] + 1
    assert lines[0].startswith("logged: t = ") and " / 0.05 (" in lines[0] and ", step 1, dt = " in lines[0]
    assert ", ETA " in lines[0]
    assert lines[-1].startswith("logged: finished (t_end): t = 0.05 / 0.05 (100.0 %)") and ", wall " in lines[-1]


def test_stop_condition_is_named_in_the_status(tmp_path, monkeypatch):
    monkeypatch.setattr(progress, "LOG_INTERVAL", 0.0)
    scene = tmp_path / "s.yaml"
    scene.write_text(yaml.safe_dump(dict(SCENE, run={"t_end": 0.02, "stop_when": {"v_max_below": 1e-4}})))
    result = CliRunner().invoke(cli, ["simulate", str(scene), "-o", str(tmp_path / "out"), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert "t = " in result.stderr and " / 0.02 or max|v| < 0.0001 (" in result.stderr


def test_compile_notice_only_without_a_cache(tmp_path, monkeypatch):
    from spmrepro.sim.engine import Engine, Physics
    from spmrepro.sim.scene import build_scene

    scene = build_scene(SCENE)
    Engine(scene.state, scene.box, scene.physics)  # compiles or loads this effect set's pair loop
    assert progress.compile_notice(scene.physics) is None
    monkeypatch.setenv("SPMREPRO_PAIRLOOP_DIR", str(tmp_path))  # an environment without generated loops
    notice = progress.compile_notice(scene.physics)
    assert notice.startswith("numba: compiling the particle kernels of 'central-hydro-isothermal' for the first")
    assert f"about {progress._duration(progress._measured_compile_seconds())} on 2 cores" in notice


def test_eta_extrapolates_from_the_session_start(monkeypatch):
    clock = iter([100.0, 130.0])
    monkeypatch.setattr(progress.time, "perf_counter", lambda: next(clock))
    bar = progress.Progress("x", show=False)
    bar.start_fraction = 0.25
    assert bar.eta(0.5) == "1 min 00 s"  # 30 s for the quarter from 0.25 to 0.5, half still to go
