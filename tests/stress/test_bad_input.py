"""Classes 1-6 and 14 of the stress suite: bad scenes, outputs, checkpoints and options end in one line
naming the key, file or option, exit 2, no traceback, nothing written, nothing lost."""
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from .conftest import assert_bad_input, spmrepro, tree
from .scenes import TINY, scene, write

pytestmark = pytest.mark.stress_quick


def simulate(scene_file, *args, cwd=None):
    return spmrepro("simulate", scene_file, "--no-progress", "--threads", "1", *args, cwd=cwd)


def check_bad(tmp_path, record, item, cfg_or_text, names, *args, case=None):
    """Write the scene, run it into tmp_path/out, check the one-line exit 2 and that nothing was written."""
    if isinstance(cfg_or_text, str):
        path = tmp_path / "scene.yaml"
        path.write_text(cfg_or_text)
    else:
        path = write(tmp_path, cfg_or_text)
    before = tree(tmp_path)
    outcome = simulate(path, "-o", tmp_path / "out", *args)
    record(item, outcome, case)
    assert_bad_input(outcome, names, before, tmp_path)


# -- 1: NaN or inf in vectors --------------------------------------------------------------------------------
@pytest.mark.parametrize("key, value", [
    ("initial__velocity", [float("nan"), 0.0]),
    ("initial__velocity", [0.0, float("inf")]),
    ("initial__magnetic_field", {"B": [float("nan"), 1.0]}),
    ("initial__magnetic_field", {"B": [float("-inf"), 0.0]}),
    ("box__lo", [float("nan"), -0.5]),
    ("box__hi", [float("inf"), 0.5]),
    ("initial__pressure_disc__centre", [float("nan"), 0.0]),
], ids=["v-nan", "v-inf", "B-nan", "B-minus-inf", "box-lo-nan", "box-hi-inf", "disc-centre-nan"])
def test_nonfinite_vector(tmp_path, record, key, value):
    where = key.replace("__", r"\.").replace(r"magnetic_field", r"magnetic_field(\.B)?")
    check_bad(tmp_path, record, 1, scene(**{key: value}), where, case=f"{key.replace('__', '.')} = {value}")


def test_nonfinite_left_velocity_from_yaml_text(tmp_path, record):
    text = write(tmp_path, TINY).read_text().replace("  density: 1.0\n", "  density: 1.0\n  left: {velocity: [.nan, 0]}\n", 1)
    check_bad(tmp_path, record, 1, text, r"initial\.left\.velocity", case="initial.left.velocity: [.nan, 0] (YAML)")


def test_nonfinite_set_override(tmp_path, record):
    check_bad(tmp_path, record, 1, TINY, r"initial\.velocity", "--set", "initial.velocity=[.inf, 0]",
              case="--set initial.velocity=[.inf, 0]")


# -- 2: unwritable output, found before the run --------------------------------------------------------------
def test_output_below_a_regular_file(tmp_path, record):
    path = write(tmp_path, TINY)
    (tmp_path / "file").write_text("x")
    before = tree(tmp_path)
    outcome = simulate(path, "-o", tmp_path / "file" / "out")
    record(2, outcome, "-o below a regular file")
    assert_bad_input(outcome, r"--output: .*file/out", before, tmp_path)


def test_output_is_a_regular_file(tmp_path, record):
    path = write(tmp_path, TINY)
    (tmp_path / "out").write_text("x")
    before = tree(tmp_path)
    outcome = simulate(path, "-o", tmp_path / "out")
    record(2, outcome, "-o is a regular file")
    assert_bad_input(outcome, r"--output.*out.* is a file", before, tmp_path)


def test_output_on_a_read_only_filesystem(tmp_path, record):
    """/proc refuses new directories (as root too): the stand-in for a read-only filesystem."""
    path = write(tmp_path, TINY)
    before = tree(tmp_path)
    outcome = simulate(path, "-o", "/proc/spmrepro-stress-out")
    record(2, outcome, "-o on a read-only filesystem (/proc)")
    assert_bad_input(outcome, r"--output: /proc/spmrepro-stress-out", before, tmp_path)


@pytest.mark.parametrize("where", ["below-a-file", "a-directory"])
def test_settle_output_checked_before_settling(tmp_path, record, where):
    """`spmrepro settle` refuses an output it cannot write before it relaxes anything (the settling runs
    thousands of steps)."""
    cfg = scene(particles={"settled": {"count": [8, 8], "seed": 7}})
    path = write(tmp_path, cfg)
    (tmp_path / "file").write_text("x")
    (tmp_path / "dir").mkdir()
    target = tmp_path / "file" / "settled.npz" if where == "below-a-file" else tmp_path / "dir"
    before = tree(tmp_path)
    outcome = spmrepro("settle", path, "-o", target, "--no-progress", "--threads", "1")
    record(2, outcome, f"settle -o {where.replace('-', ' ')}")
    assert_bad_input(outcome, r"--output'?(: | / '-o': ).*(file|dir)", before, tmp_path)


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only directory anyway")
def test_output_in_a_read_only_directory(tmp_path, record):
    path = write(tmp_path, TINY)
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    before = tree(tmp_path)
    try:
        outcome = simulate(path, "-o", locked / "out")
    finally:
        locked.chmod(0o755)
    record(2, outcome, "-o in a read-only directory")
    assert_bad_input(outcome, r"--output: .*locked/out", before, tmp_path)


# -- 3: too large for memory ---------------------------------------------------------------------------------
@pytest.mark.parametrize("lattice", [[100_000, 100_000], [40_000, 40_000]])
def test_lattice_too_large_for_memory(tmp_path, record, lattice):
    check_bad(tmp_path, record, 3, scene(particles__lattice=lattice), r"particles: .* GiB",
              case=f"particles.lattice = {lattice}")


def test_gaussian_kernel_needs_more_memory(tmp_path, record):
    """The estimate follows the kernel's support (Gaussian: 6 h, about 3.7x the neighbours)."""
    from spmrepro.sim.scene import build_scene

    check_bad(tmp_path, record, 3, scene(kernel="gaussian", particles__lattice=[25_000, 25_000]), r"particles: .* GiB",
              case="gaussian kernel, 25000^2")


# -- 4: the name is one directory name -----------------------------------------------------------------------
@pytest.mark.parametrize("name", ["../escape", "/tmp/absolute", "a/b", "..", ".hidden", "", "x\\y"])
def test_name_is_not_a_path(tmp_path, record, name):
    work = tmp_path / "work"
    work.mkdir()
    path = write(work, scene(name=name))
    before = tree(tmp_path)
    outcome = simulate(path, cwd=work)   # default output: results/sim/<name>
    record(4, outcome, f"name: {name!r}")
    assert_bad_input(outcome, r"^spmrepro: error: name:", before, tmp_path)


def test_default_name_from_an_odd_file_stem(tmp_path, record):
    work = tmp_path / "work"
    work.mkdir()
    path = write(work, {k: v for k, v in TINY.items() if k != "name"}, name="my scene.yaml")
    before = tree(tmp_path)
    outcome = simulate(path, cwd=work)
    record(4, outcome, "no name, file 'my scene.yaml'")
    assert_bad_input(outcome, r"name:", before, tmp_path)


# -- 5: duplicate keys, a disc outside the box ----------------------------------------------------------------
def test_duplicate_top_level_key(tmp_path, record):
    text = write(tmp_path, TINY).read_text() + "kernel: cubic\n"
    check_bad(tmp_path, record, 5, text, r"line \d+.*duplicate key 'kernel'", case="kernel given twice")


def test_duplicate_nested_key(tmp_path, record):
    text = write(tmp_path, TINY).read_text().replace("  xi: 1.0\n", "  xi: 1.0\n  xi: 0.3\n")
    check_bad(tmp_path, record, 5, text, r"duplicate key 'xi'", case="physics.xi given twice")


def test_duplicate_key_in_pipeline_config(tmp_path, record):
    from spmrepro.config import load_config
    from spmrepro.errors import InputError

    path = tmp_path / "config.yaml"
    path.write_text(Path("config/config.yaml").read_text() + "results_dir: elsewhere\n")
    with pytest.raises(InputError) as err:
        load_config(path)
    from .conftest import Outcome
    record(5, Outcome(2, f"spmrepro: error: {err.value}"), "results_dir given twice in a pipeline config")
    assert "duplicate key 'results_dir'" in str(err.value)


@pytest.mark.parametrize("centre", [[2.0, 0.0], [0.0, -0.75], [0.5001, 0.5001]])
def test_pressure_disc_outside_the_box(tmp_path, record, centre):
    check_bad(tmp_path, record, 5, scene(initial__pressure_disc__centre=centre), r"initial\.pressure_disc\.centre",
              case=f"pressure_disc.centre = {centre}")


def test_pressure_disc_holding_no_particle(tmp_path, record):
    check_bad(tmp_path, record, 5, scene(initial__pressure_disc__radius=1e-4, initial__pressure_disc__centre=[0.01, 0.01]),
              r"initial\.pressure_disc\.radius", case="pressure_disc.radius 1e-4 between particles")


# -- 6: damaged checkpoints on --resume ------------------------------------------------------------------------
@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished tiny run: its directory and scene file."""
    root = tmp_path_factory.mktemp("finished")
    path = write(root, TINY)
    outcome = simulate(path, "-o", root / "out")
    assert outcome.exit_code == 0, outcome.stderr
    return root / "out", path


def damaged_copy(tmp_path, finished, damage):
    out, path = finished
    target = tmp_path / "out"
    shutil.copytree(out, target)
    damage(target / "checkpoint.npz", out)
    return target, path


def _truncate(p, _):
    p.write_bytes(p.read_bytes()[: p.stat().st_size // 2])


def _empty(p, _):
    p.write_bytes(b"")


def _text(p, _):
    p.write_text("not a checkpoint\n")


def _foreign_npz(p, _):
    np.savez(p, a=np.arange(3))


def _snapshot_as_checkpoint(p, out):
    shutil.copy(out / "snapshot.npz", p)


def _wrong_shapes(p, _):
    with np.load(p) as data:
        arrays = {k: data[k] for k in data.files}
    arrays = {k: (v[:-1] if k.startswith(("state_", "rates_")) and v.ndim else v) for k, v in arrays.items()}
    np.savez(p, **arrays)


def _missing_rates(p, _):
    with np.load(p) as data:
        arrays = {k: data[k] for k in data.files if k != "rates_dv"}
    np.savez(p, **arrays)


def _directory(p, _):
    p.unlink()
    p.mkdir()


@pytest.mark.parametrize("damage", [_truncate, _empty, _text, _foreign_npz, _snapshot_as_checkpoint, _wrong_shapes,
                                    _missing_rates, _directory], ids=lambda f: f.__name__.strip("_"))
def test_damaged_checkpoint(tmp_path, record, finished, damage):
    target, path = damaged_copy(tmp_path, finished, damage)
    before = tree(tmp_path)
    outcome = simulate(path, "-o", target, "--resume")
    record(6, outcome, f"--resume from a checkpoint: {damage.__name__.strip('_').replace('_', ' ')}")
    assert_bad_input(outcome, r"--resume: .*checkpoint", before, tmp_path)


def test_damaged_checkpoint_with_resume_if_unchanged_starts_afresh(tmp_path, record, finished):
    """The pipeline's rerun: a checkpoint it cannot read is not its run's, so the job starts afresh."""
    target, path = damaged_copy(tmp_path, finished, _truncate)
    outcome = simulate(path, "-o", target, "--resume-if-unchanged")
    record(6, outcome, "--resume-if-unchanged with a truncated checkpoint", "exit 0: started afresh")
    assert outcome.exit_code == 0, outcome.stderr


# -- 14: an option out of range, refused before anything is computed --------------------------------------
@pytest.mark.parametrize("command", ["simulate", "settle"])
@pytest.mark.parametrize("threads", [0, 999])
def test_threads_out_of_range(tmp_path, record, command, threads):
    import numba

    cfg = scene(particles={"settled": {"count": [8, 8], "seed": 7}}) if command == "settle" else TINY
    path = write(tmp_path, cfg)
    before = tree(tmp_path)
    outcome = spmrepro(command, path, "-o", tmp_path / "out", "--no-progress", "--threads", threads)
    record(14, outcome, f"{command} --threads {threads}")
    assert_bad_input(outcome, rf"--threads: {threads} is not in 1\.\.{numba.config.NUMBA_NUM_THREADS}", before, tmp_path)
