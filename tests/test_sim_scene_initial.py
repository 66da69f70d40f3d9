"""Scene keys for the paper's experiments: piecewise states, the pulse, the stop condition, `--set`.

Physics §11.1 (pulse), §11.2 (colliding flows: a left and a right state), §11.3 (stop when max|v| < 1e-3).
"""
import json

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from spmrepro.cli import cli
from spmrepro.errors import InputError
from spmrepro.sim.run import config_digest
from spmrepro.sim.scene import apply_overrides, build_scene, resolve_scene
from spmrepro.sim.state import hl_to_gauss

BASE = {
    "name": "strip",
    "box": {"lo": [-1.0, -0.05], "hi": [1.0, 0.05]},
    "particles": {"lattice": [40, 2]},
    "physics": {"eos": {"kind": "isothermal"}, "stress": "central"},
    "initial": {"magnetic_field": {"beta": 0.1}},
    "run": {"t_end": 0.1},
}


def with_initial(**initial):
    return dict(BASE, initial=dict(BASE["initial"], **initial))


def test_left_and_right_states_split_at_the_interface():
    cfg = with_initial(interface=0.3, left={"velocity": [3.75, 0.0]}, right={"velocity": [-3.75, 0.0]})
    s = build_scene(cfg).state
    left = s.x[:, 0] < 0.3
    assert left.sum() == 2 * 26  # 26 lattice columns (x = -0.975 + 0.05 i) below 0.3, 2 rows
    assert np.all(s.v[left] == [3.75, 0.0]) and np.all(s.v[~left] == [-3.75, 0.0])
    # the common field (beta = 0.1 at P = 1) on both sides
    np.testing.assert_allclose(hl_to_gauss(s.B[:, 0]), np.sqrt(80 * np.pi), rtol=1e-14)


def test_a_side_overrides_pressure_and_field_of_an_adiabatic_gas():
    cfg = dict(BASE, physics={"eos": {"kind": "adiabatic", "gamma": 1.4}, "stress": "central"},
               initial={"pressure": 2.0, "magnetic_field": {"B": [1.0, 0.0]},
                        "right": {"pressure": 0.5, "magnetic_field": {"beta": 0.25}}})
    s = build_scene(cfg).state
    right = s.x[:, 0] >= 0.0
    np.testing.assert_allclose(s.u[~right], 2.0 / 0.4, rtol=1e-15)
    np.testing.assert_allclose(s.u[right], 0.5 / 0.4, rtol=1e-15)
    np.testing.assert_allclose(hl_to_gauss(s.B[~right, 0]), 1.0, rtol=1e-14)
    # beta refers to the side's own pressure: B = sqrt(8 pi 0.5 / 0.25)
    np.testing.assert_allclose(hl_to_gauss(s.B[right, 0]), np.sqrt(16 * np.pi), rtol=1e-14)
    assert np.all(s.v == 0)


@pytest.mark.parametrize("pulse,width", [
    ({"amplitude": 0.01, "width_h": 3}, 3 * 1.2 * 0.05),  # w = 3 h0, h0 = h_fact dx (physics §11.1)
    ({"amplitude": -0.02, "width": 0.2, "centre": 0.25}, 0.2),
])
def test_pulse_is_the_gaussian_of_the_formula(pulse, width):
    s = build_scene(with_initial(pulse=pulse)).state
    expected = pulse["amplitude"] * np.exp(-((s.x[:, 0] - pulse.get("centre", 0.0)) / width) ** 2)
    np.testing.assert_allclose(s.v[:, 0], expected, rtol=1e-14, atol=0)
    assert np.all(s.v[:, 1] == 0)


def test_beta_can_refer_to_another_pressure():
    """Physics §11.3: beta refers to the central P = 1 of the equilibrium, not the initial rho0 = 0.482."""
    cfg = dict(BASE, initial={"density": 0.482, "magnetic_field": {"beta": 0.01, "pressure": 1.0}})
    s = build_scene(cfg).state
    np.testing.assert_allclose(hl_to_gauss(s.B[:, 0]), np.sqrt(800 * np.pi), rtol=1e-14)
    with pytest.raises(InputError, match="initial.magnetic_field.pressure: only used with beta"):
        build_scene(dict(BASE, initial={"magnetic_field": {"B": [1, 0], "pressure": 1.0}}))


def test_pulse_adds_to_a_piecewise_velocity():
    cfg = with_initial(left={"velocity": [1.0, 0.5]}, pulse={"amplitude": 0.01, "width": 0.1})
    s = build_scene(cfg).state
    left = s.x[:, 0] < 0
    bump = 0.01 * np.exp(-(s.x[:, 0] / 0.1) ** 2)
    np.testing.assert_allclose(s.v[:, 0], np.where(left, 1.0, 0.0) + bump, rtol=1e-14, atol=0)
    np.testing.assert_array_equal(s.v[:, 1], np.where(left, 0.5, 0.0))


def _set(cfg, path, value):
    cfg = json.loads(json.dumps(cfg))
    node = cfg
    for key in path[:-1]:
        node = node.setdefault(key, {})
    node[path[-1]] = value
    return cfg


@pytest.mark.parametrize("path,value,message", [
    (("initial", "left"), {"density": 4.0}, "initial.left.density: not supported: particles have equal masses"),
    (("initial", "left"), {"velocity": "fast"}, "initial.left.velocity: must be a list of two numbers, got 'fast'"),
    (("initial", "right"), {"pressure": 2.0}, "initial.right.pressure: not used with an isothermal eos"),
    (("initial", "right"), {"colour": 1}, "initial.right.colour: unknown key"),
    (("initial", "right"), [1, 2], "initial.right: must be a mapping or false, got [1, 2]"),
    (("initial", "left"), {"magnetic_field": {"B": [1, 0], "beta": 1}},
     "initial.left.magnetic_field: give exactly one of B (Gaussian units) or beta"),
    (("initial", "left"), {"magnetic_field": {"beta": 0}}, "initial.left.magnetic_field.beta: must be > 0, got 0"),
    (("initial", "interface"), "middle", "initial.interface: must be a number, got 'middle'"),
    (("initial", "interface"), 0.5, "initial.interface: needs initial.left or initial.right"),
    (("initial", "pulse"), {"amplitude": 0.01}, "initial.pulse: give exactly one of width_h"),
    (("initial", "pulse"), {"amplitude": 0.01, "width_h": 3, "width": 0.1}, "initial.pulse: give exactly one of"),
    (("initial", "pulse"), {"amplitude": 0.01, "width_h": -3}, "initial.pulse.width_h: must be > 0, got -3"),
    (("initial", "pulse"), {"amplitude": 0.01, "width": 0}, "initial.pulse.width: must be > 0, got 0"),
    (("initial", "pulse"), {"width": 0.1}, "initial.pulse.amplitude: missing required key"),
    (("initial", "pulse"), {"amplitude": 0.01, "width": 0.1, "centre": [0, 0]},
     "initial.pulse.centre: must be a number, got [0, 0]"),
    (("initial", "pulse"), {"amplitude": 0.01, "width": 0.1, "shape": "box"}, "initial.pulse.shape: unknown key"),
    (("run", "stop_when"), {"v_max_below": -1e-3}, "run.stop_when.v_max_below: must be > 0, got -0.001"),
    (("run", "stop_when"), {"after": 1.0}, "run.stop_when.v_max_below: missing required key"),
    (("run", "stop_when"), {"v_max_below": 1e-3, "after": "late"}, "run.stop_when.after: must be a number"),
    (("run", "stop_when"), 0.001, "run.stop_when: must be a mapping or false, got 0.001"),
])
def test_bad_new_keys_are_one_line_errors(path, value, message):
    with pytest.raises(InputError) as err:
        build_scene(_set(BASE, path, value))
    assert message in str(err.value) and "\n" not in str(err.value)


# -- the stop condition (physics §11.3: stop when max|v| < 1e-3) --------------------------------------------
def simulate(*args):
    return CliRunner().invoke(cli, ["simulate", *map(str, args), "--no-progress"])


def write(tmp_path, cfg, name="scene.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_a_damped_wave_stops_when_v_max_falls_below_the_threshold(tmp_path):
    """A standing wave of amplitude 1e-2 under a drag of 20 % per step falls below 1e-3 after ~11 steps."""
    cfg = with_initial(plane_wave={"amplitude": 0.01, "wavevector": [1, 0]})
    cfg = dict(cfg, physics=dict(cfg["physics"], drag=0.2), run={"t_end": 10.0, "stop_when": {"v_max_below": 1e-3}})
    out = tmp_path / "out"
    result = simulate(write(tmp_path, cfg), "-o", out)
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["end"] == "v_max_below" and summary["finished"]
    assert summary["last"]["v_max"] < 1e-3 <= json.loads(json.dumps(summary))["first"]["v_max"]
    assert 5 < summary["steps"] < 30 and summary["t"] < 10.0
    with np.load(out / "snapshot.npz") as snap:
        assert np.all(snap["history_v_max"][:-1] >= 1e-3)  # it stopped at the first step below


def test_a_gas_at_rest_is_not_relaxed_at_t0_and_runs_to_the_cap(tmp_path):
    cfg = dict(BASE, run={"t_end": 0.002, "stop_when": {"v_max_below": 1e-3}})
    out = tmp_path / "out"
    assert simulate(write(tmp_path, cfg), "-o", out).exit_code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["end"] == "t_end" and summary["t"] == pytest.approx(0.002) and summary["steps"] > 0


def test_stop_condition_waits_for_after_and_max_steps_is_reported(tmp_path):
    cfg = with_initial(plane_wave={"amplitude": 0.01, "wavevector": [1, 0]})
    cfg = dict(cfg, physics=dict(cfg["physics"], drag=0.2),
               run={"t_end": 10.0, "max_steps": 40, "stop_when": {"v_max_below": 1e-3, "after": 9.0}})
    out = tmp_path / "out"
    assert simulate(write(tmp_path, cfg), "-o", out).exit_code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["end"] == "max_steps" and not summary["finished"] and summary["steps"] == 40


# -- --set --------------------------------------------------------------------------------------------
def test_set_overrides_become_part_of_the_config_and_digest(tmp_path):
    cfg = apply_overrides(BASE, ["physics.xi=0.5", "initial.magnetic_field.beta=0.01", "kernel=cubic",
                                 "physics.cleaning.sigma=0.3", "run.stop_when={v_max_below: 1e-3}"])
    assert cfg["physics"]["xi"] == 0.5 and cfg["kernel"] == "cubic"
    assert cfg["initial"]["magnetic_field"] == {"beta": 0.01}
    assert cfg["physics"]["cleaning"] == {"sigma": 0.3}
    assert cfg["run"]["stop_when"] == {"v_max_below": 1e-3}
    assert BASE["physics"] == {"eos": {"kind": "isothermal"}, "stress": "central"}  # not mutated
    scene = build_scene(cfg)
    assert scene.physics.xi == 0.5 and scene.physics.kernel.name == "cubic" and scene.run.v_max_below == 1e-3
    assert config_digest(cfg) != config_digest(BASE)
    out = tmp_path / "out"
    result = simulate(write(tmp_path, dict(BASE, run={"t_end": 1.0, "max_steps": 1})), "-o", out,
                      "--set", "physics.xi=0.5", "--set", "kernel=cubic")
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scene"]["physics"]["xi"] == 0.5 and summary["scene"]["kernel"] == "cubic"
    # the run stores the resolved scene (every default filled in); its digest is the scene's as given
    given = apply_overrides(dict(BASE, run={"t_end": 1.0, "max_steps": 1}), ["physics.xi=0.5", "kernel=cubic"])
    assert summary["scene"] == resolve_scene(given) and summary["scene"]["run"]["courant"] == 0.3
    assert summary["config_digest"] == config_digest(given)
    with np.load(out / "snapshot.npz") as snap, np.load(out / "checkpoint.npz") as checkpoint:
        assert yaml.safe_load(str(snap["scene"])) == summary["scene"] == yaml.safe_load(str(checkpoint["scene"]))
        assert str(snap["config_digest"]) == str(checkpoint["digest"]) == config_digest(given)


@pytest.mark.parametrize("assignment,message", [
    ("physics.xii=0.5", "--set physics.xii: physics.xii is not a scene key (did you mean physics.xi?)"),
    ("initial.magnetic_feld.beta=0.01", "--set initial.magnetic_feld.beta: initial.magnetic_feld is not a scene key "
     "(did you mean initial.magnetic_field?)"),
    ("physics.xi.value=0.5", "--set physics.xi.value: physics.xi.value is not a scene key"),
    ("colour=red", "--set colour: colour is not a scene key"),
    ("physics.xi", "--set physics.xi: expected KEY=VALUE"),
    ("=0.5", "--set =0.5: expected KEY=VALUE"),
    ("physics.xi=[1", "--set physics.xi: malformed YAML value '[1'"),
    ("physics.xi=1.5", "physics.xi: must be <= 1.0, got 1.5"),
    ("kernel=spline", "kernel: 'spline' is not one of gaussian, truncated-gaussian, cubic"),
    ("initial.magnetic_field.B=[1, 0]", "initial.magnetic_field: give exactly one of B"),
])
def test_bad_set_is_one_line_exit_2_and_no_output(tmp_path, assignment, message):
    out = tmp_path / "out"
    result = simulate(write(tmp_path, BASE), "-o", out, "--set", assignment)
    assert result.exit_code == 2
    assert message in result.stderr and result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert not out.exists()


def test_exponent_numbers_without_a_dot_are_floats(tmp_path):
    """YAML 1.1 reads 1e-3 as a string; scene files and --set read it as the number (YAML 1.2)."""
    from spmrepro.sim.scene import read_scene_yaml

    path = tmp_path / "s.yaml"
    path.write_text("run: {t_end: 2e-1, stop_when: {v_max_below: 1e-3}}\n")
    assert read_scene_yaml(path)["run"] == {"t_end": 0.2, "stop_when": {"v_max_below": 0.001}}
    assert apply_overrides({}, ["run.t_end=5E-2"])["run"]["t_end"] == 0.05


@pytest.mark.parametrize("name", ["isolated-wave", "colliding-flows", "hydrostatic", "blast-wave"])
def test_experiment_scenes_build(name):
    """The four experiment scenes (physics §11.5) are valid; settled ones with their random start."""
    from spmrepro.sim.scene import read_scene_yaml
    from spmrepro.sim.settle import random_positions

    cfg = read_scene_yaml(f"config/scenes/{name}.yaml")
    scene = build_scene(cfg, random_positions(cfg) if "settled" in cfg["particles"] else None)
    s = scene.state
    if name == "hydrostatic":
        # the mass between the walls is that of rho_eq = sech^2 x: 2 tanh(2) times the height 0.5
        assert s.m.sum() == pytest.approx(np.tanh(2.0), rel=1e-14)
        np.testing.assert_allclose(hl_to_gauss(s.B[:, 0]), np.sqrt(80 * np.pi), rtol=1e-12)  # beta 0.1 at P = 1
    if name == "blast-wave":
        np.testing.assert_allclose(s.B[:, 0], 10.0, rtol=1e-14)  # B_HL = 10 (physics §11.4)
        assert s.n == 512 * 512
