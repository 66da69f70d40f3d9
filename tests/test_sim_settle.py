"""Settled random particles (physics §10): deterministic file, rms density error < 1e-3, key checks.

One small glass (8 x 8 in a walled, y-periodic square box, so not tiled) is settled twice, on 1 and
on 2 numba threads (~2000 steps each: slow), once into the default output and once into -o with --json.
The key checks use a file of unsettled random positions with the right key.
"""
import json
import os
from pathlib import Path

import numba
import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from spmrepro.cli import cli
from spmrepro.errors import InputError
from spmrepro.sim.engine import Engine
from spmrepro.sim.scene import build_scene
from spmrepro.sim.settle import SETTLING, random_positions, read_settled, settle_key, write_settled

SCENE = {
    "name": "glass",
    "box": {"lo": [0.0, 0.0], "hi": [0.5, 0.5], "boundary": ["wall", "periodic"]},
    "particles": {"settled": {"count": [8, 8], "seed": 7}},
    "physics": {"eos": {"kind": "isothermal"}, "gravity": {"g0": 2.0, "scale": 1.0}},
    "initial": {"density": 0.48, "magnetic_field": {"beta": 0.1}},
    "run": {"t_end": 0.01},
}


def invoke(*args):
    return CliRunner().invoke(cli, [*map(str, args)])


def write(path, cfg):
    path.write_text(yaml.safe_dump(cfg))
    return path


@pytest.fixture(scope="module")
def glass(tmp_path_factory):
    """The same glass settled on 1 and on 2 threads: (scene file, [file_1thread, file_2threads]). The first
    goes to settle's default output below the working directory, results/sim/<scene name>/settled.npz, and
    prints one readable line; the second to -o, printing the JSON summary."""
    tmp = tmp_path_factory.mktemp("glass")
    scene = write(tmp / "glass.yaml", SCENE)
    threads, cwd = numba.get_num_threads(), Path.cwd()
    here = tmp / "here"
    here.mkdir()
    try:
        os.chdir(here)
        first = invoke("settle", scene, "--threads", 1, "--no-progress")
        default = here / "results" / "sim" / "glass" / "settled.npz"
        assert first.exit_code == 0, first.output
        assert first.stdout.startswith("64 particles settled in ") and first.stdout.count("\n") == 1
        assert first.stdout.endswith(" -> results/sim/glass/settled.npz\n") and default.with_suffix(".json").is_file()
        second = tmp / "glass-2.npz"
        result = invoke("settle", scene, "-o", second, "--threads", 2, "--no-progress", "--json")
        assert result.exit_code == 0, result.output
        summary = json.loads(result.stdout)
        assert summary["output"] == str(second) and summary["particles"] == 64
        assert summary["rms_density_error"] == json.loads(second.with_suffix(".json").read_text())["rms_density_error"]
    finally:
        os.chdir(cwd)
        numba.set_num_threads(threads)
    return scene, [default, second]


@pytest.fixture(scope="module")
def keyed(tmp_path_factory):
    """A positions file with SCENE's key holding the random start (not settled): for the key checks."""
    path = tmp_path_factory.mktemp("keyed") / "random.npz"
    x = random_positions(SCENE)
    write_settled(path, x, {"key": settle_key(SCENE), "rms_density_error": 0.5, "max_speed": 0.0, "steps": 0,
                            "end": "none", "initial_rms_density_error": 0.5, "history_rms": [0.5],
                            "history_v_max": [0.0]}, wall_seconds=0.0, cpu_seconds=0.0, threads=1)
    return path


@pytest.mark.slow
def test_settling_twice_on_one_and_two_threads_gives_the_same_bytes(glass):
    _, (one, two) = glass
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has one thread here")
    assert one.read_bytes() == two.read_bytes()


@pytest.mark.slow
def test_settled_density_error_is_below_1e_3(glass):
    """rms(rho/rho0 - 1) < 1e-3 (physics §10), recomputed by the engine for the run's own density."""
    scene_file, (one, _) = glass
    side = json.loads(one.with_suffix(".json").read_text())
    assert side["rms_density_error"] < SETTLING["rms_tolerance"] and side["end"] in ("converged", "plateau")
    assert side["initial_rms_density_error"] > 0.3  # the random start is far from uniform
    assert side["particles"] == 64 and side["wall_seconds"] > 0 and side["steps"] >= 1 and side["patch"] is None
    cfg = yaml.safe_load(scene_file.read_text())
    scene = build_scene(cfg, read_settled(one, cfg, "remake"))
    Engine(scene.state, scene.box, scene.physics)  # the density solve at the settled positions
    rms = np.sqrt(np.mean((scene.state.rho / 0.48 - 1.0) ** 2))
    assert rms < 1e-3
    # masses rescale with rho0, positions do not; the two density solves start from different h and stop
    # at the h tolerance (1e-4 relative), measured 4e-7 apart
    assert rms == pytest.approx(side["rms_density_error"], abs=2e-5)
    assert np.all((scene.state.x[:, 0] >= 0) & (scene.state.x[:, 0] <= 0.5))


def test_the_run_starts_from_the_file_positions(keyed, tmp_path):
    one = keyed
    cfg = dict(SCENE, run={"t_end": 1.0, "max_steps": 1})
    out = tmp_path / "run"
    result = invoke("simulate", write(tmp_path / "s.yaml", cfg), "-o", out, "--particles", one, "--no-progress")
    assert result.exit_code == 0, result.output
    with np.load(one) as settled, np.load(out / "snapshot.npz") as snap:
        assert snap["x"].shape == settled["x"].shape
        assert np.abs(snap["x"] - settled["x"]).max() < 0.1 * 0.5 / 8  # one step later: a fraction of a spacing
        np.testing.assert_allclose(snap["m"], 0.48 * 0.25 / 64, rtol=1e-14)


@pytest.mark.parametrize("path,value,field", [
    (("particles", "settled", "count"), [8, 7], "count = [8, 8], the scene needs [8, 7]"),
    (("particles", "settled", "seed"), 8, "seed = 7, the scene needs 8"),
    (("h_fact",), 1.3, "h_fact = 1.2, the scene needs 1.3"),
    (("kernel",), "quintic", 'kernel = "truncated-gaussian", the scene needs "quintic"'),
    (("box", "boundary"), ["periodic", "periodic"], "box = "),
])
def test_a_file_for_another_key_is_refused_with_the_command_that_makes_the_right_one(keyed, tmp_path, path, value,
                                                                                   field):
    one = keyed
    cfg = json.loads(json.dumps(SCENE))
    node = cfg
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    scene = write(tmp_path / "other.yaml", cfg)
    result = invoke("simulate", scene, "-o", tmp_path / "out", "--particles", one)
    assert result.exit_code == 2 and result.stderr.count("\n") == 1
    assert field in result.stderr and f"make the right file with: spmrepro settle {scene} -o {one}" in result.stderr
    assert not (tmp_path / "out").exists()


def test_set_reaches_settle_and_the_remake_command(tmp_path):
    scene = write(tmp_path / "s.yaml", SCENE)
    result = invoke("simulate", scene, "-o", tmp_path / "out", "--set", "particles.settled.seed=9")
    assert result.exit_code == 2
    assert f"make it with: spmrepro settle {scene} -o FILE --set particles.settled.seed=9" in result.stderr
    result = invoke("settle", scene, "--output", tmp_path / "g.npz", "--set", "particles.settled.count=[0, 3]")
    assert result.exit_code == 2 and "particles.settled.count: must be a list of two positive integers" in result.stderr
    assert not (tmp_path / "g.npz").exists() and not (tmp_path / "g.json").exists()


@pytest.mark.parametrize("particles,message", [
    ({"settled": {"count": [4, 0], "seed": 1}}, "particles.settled.count: must be a list of two positive integers, got [4, 0]"),
    ({"settled": {"count": [4, 4], "seed": -1}}, "particles.settled.seed: must be >= 0, got -1"),
    ({"settled": {"count": [4, 4], "seed": 1.5}}, "particles.settled.seed: must be an integer, got 1.5"),
    ({"settled": {"count": [4, 4]}}, "particles.settled.seed: missing required key"),
    ({"settled": {"count": 16, "seed": 1}}, "particles.settled.count: must be a list of two positive integers, got 16"),
    ({"settled": {"count": [4, 4], "seed": 1, "steps": 9}}, "particles.settled.steps: unknown key"),
    ({"settled": [4, 4]}, "particles.settled: must be a mapping, got [4, 4]"),
    ({"lattice": [4, 4], "settled": {"count": [4, 4], "seed": 1}}, "particles: give exactly one of lattice or settled"),
    ({}, "particles: give exactly one of lattice or settled"),
])
def test_bad_settled_keys_are_one_line_errors(particles, message):
    with pytest.raises(InputError) as err:
        build_scene(dict(SCENE, particles=particles), np.zeros((16, 2)))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_settle_refuses_a_lattice_scene_and_simulate_a_file_for_one(tmp_path, keyed):
    one = keyed
    scene = write(tmp_path / "lattice.yaml", dict(SCENE, particles={"lattice": [8, 8]}))
    result = invoke("settle", scene, "--output", tmp_path / "g.npz")
    assert result.exit_code == 2 and "settling needs particles.settled" in result.stderr
    result = invoke("simulate", scene, "-o", tmp_path / "out", "--particles", one)
    assert result.exit_code == 2 and "the scene uses particles.lattice" in result.stderr


def test_long_boxes_are_tiled_with_nearly_square_patches():
    from spmrepro.sim.settle import tiles

    assert tiles((900, 25), (4.5, 0.125)) == (36, 1)  # colliding flows: 25 x 25 patches
    assert tiles((200, 25), (4.0, 0.5)) == (8, 1)  # hydrostatic
    assert tiles((64, 64), (1.0, 1.0)) == (1, 1)
    assert tiles((7, 3), (3.0, 1.0)) == (1, 1)  # 7 columns cannot be split into 3 equal patches
