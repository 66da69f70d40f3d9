"""The run directory of `spmrepro simulate`: signals end a run resumably, a live run holds its directory, a start
cleans up what a killed writer left, and run.snapshot_every writes a snapshot series without changing a bit."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from spmrepro.sim import run
from spmrepro.sim.run import RunInterrupted, read_status, run_scene
from spmrepro.sim.scene import build_scene
from test_sim_cli import SCENE, simulate, write_scene

SPMREPRO = str(Path(sys.executable).parent / "spmrepro")
# ~1500 steps of 1-6 ms: long enough to be stepping when the signal comes, short enough to run again
LONG = dict(SCENE, run={"t_end": 1000.0, "max_steps": 1500, "checkpoint_every": 50, "snapshot_every": 500})
STARTUP = 300.0   # seconds to wait for the first checkpoint (a cold numba cache compiles for about a minute)


def _default_signal_dispositions():
    """In the child: SIGINT, SIGHUP and SIGTERM at their defaults, as in a run started from a terminal. A test
    runner started in the background or under nohup passes those signals on ignored, and a run keeps a signal
    its caller ignores."""
    for sig in (signal.SIGINT, signal.SIGHUP, signal.SIGTERM):
        signal.signal(sig, signal.SIG_DFL)


def start(scene_file, out, *args):
    return subprocess.Popen([SPMREPRO, "simulate", str(scene_file), "-o", str(out), "--no-progress", "--threads", "1",
                             *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_signal_dispositions)


def wait_until_stepping(proc, out):
    """Until the run has written its first checkpoint (a fresh start removes an old one): it is stepping."""
    deadline = time.monotonic() + STARTUP
    while not (out / "checkpoint.npz").exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, f"no checkpoint after {STARTUP} s"
        time.sleep(0.02)


def arrays(path):
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def assert_same_bits(a_path, b_path, but=()):
    """Every array of the two files the same, bit for bit (but the names in `but`)."""
    a, b = arrays(a_path), arrays(b_path)
    assert a.keys() == b.keys()
    differ = [k for k in a if k not in but and (a[k].dtype != b[k].dtype or a[k].tobytes() != b[k].tobytes())]
    assert not differ, f"{b_path}: {differ} differ from {a_path}"


def test_sigterm_ends_resumably_and_resume_gives_the_uninterrupted_bits(tmp_path):
    scene = write_scene(tmp_path, LONG)
    out, straight = tmp_path / "interrupted", tmp_path / "straight"
    proc = start(scene, out)
    wait_until_stepping(proc, out)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 143, stderr
    last = stderr.strip().splitlines()[-1]
    assert last.startswith(f"spmrepro: simulation interrupted: {out}: ended by SIGTERM at step ") and "--resume" in last
    assert "Traceback" not in stderr
    status = read_status(out)
    assert status["state"] == "interrupted" and status["signal"] == "SIGTERM"
    assert 0 < status["step"] < 1500
    # the checkpoint is of the step the signal came in: nothing is lost
    assert status["resume_from"] == {"checkpoint": "checkpoint.npz", "step": status["step"], "t": status["t"]}
    assert int(arrays(out / "checkpoint.npz")["step"]) == status["step"]
    assert not (out / "snapshot.npz").exists()

    resumed = subprocess.run([SPMREPRO, "simulate", str(scene), "-o", str(out), "--resume", "--no-progress",
                              "--threads", "1"], capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert read_status(out)["state"] == "finished"
    done = subprocess.run([SPMREPRO, "simulate", str(scene), "-o", str(straight), "--no-progress", "--threads", "1"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert_same_bits(straight / "snapshot.npz", out / "snapshot.npz")
    series = sorted(p.name for p in (straight / "snapshots").iterdir())
    assert series == ["snapshot_000000.npz", "snapshot_000500.npz", "snapshot_001000.npz", "snapshot_001500.npz"]
    assert sorted(p.name for p in (out / "snapshots").iterdir()) == series
    for name in series:
        assert_same_bits(straight / "snapshots" / name, out / "snapshots" / name)


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGHUP, 129)])
def test_sigint_and_sighup_exit_128_plus_n(tmp_path, sig, code):
    out = tmp_path / "out"
    proc = start(write_scene(tmp_path, LONG), out)
    wait_until_stepping(proc, out)
    proc.send_signal(sig)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == code, stderr
    status = read_status(out)
    assert status["state"] == "interrupted" and status["signal"] == sig.name
    assert status["resume_from"]["step"] == status["step"]


def _signalling_step(monkeypatch, at_step, times):
    """Engine.step that sends this process SIGTERM `times` times during step `at_step`."""
    from spmrepro.sim.engine import Engine

    original = Engine.step

    def step(self, dt=None):
        result = original(self, dt)
        if self.state.step == at_step:
            for _ in range(times):
                os.kill(os.getpid(), signal.SIGTERM)
        return result

    monkeypatch.setattr(Engine, "step", step)


def test_a_signal_in_the_loop_waits_for_the_step_and_checkpoints_it(tmp_path, monkeypatch):
    _signalling_step(monkeypatch, at_step=6, times=1)
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(RunInterrupted) as caught:
        run_scene(build_scene(SCENE), tmp_path)
    assert caught.value.exit_code == 143
    assert signal.getsignal(signal.SIGTERM) is before   # the caller's handler is back
    status = read_status(tmp_path)
    assert status["state"] == "interrupted" and status["step"] == 6
    assert status["resume_from"]["step"] == 6 and int(arrays(tmp_path / "checkpoint.npz")["step"]) == 6
    assert status["message"] == str(caught.value)


def test_a_second_signal_ends_the_run_at_once(tmp_path, monkeypatch):
    _signalling_step(monkeypatch, at_step=6, times=2)
    with pytest.raises(RunInterrupted):
        run_scene(build_scene(SCENE), tmp_path)
    status = read_status(tmp_path)
    assert status["state"] == "interrupted" and status["signal"] == "SIGTERM"
    assert status["resume_from"]["step"] == 4   # the last checkpoint on disk (every 4 steps)
    assert not any(p.name.startswith(".") for p in tmp_path.iterdir())   # no temporary file left


def test_a_signal_during_set_up_ends_at_once_with_nothing_to_resume(tmp_path, monkeypatch):
    def compiling(physics, make):
        os.kill(os.getpid(), signal.SIGTERM)
        return make()

    monkeypatch.setattr(run, "compiling", compiling)
    with pytest.raises(RunInterrupted):
        run_scene(build_scene(SCENE), tmp_path)
    status = read_status(tmp_path)
    assert status["state"] == "interrupted" and status["step"] == 0 and status["resume_from"] is None
    assert "no checkpoint to resume from" in status["message"]


def held_files(out):
    """The run directory's files but the atomic-write temporaries of the live run, which come and go as it
    writes a checkpoint."""
    return {p.name: p.read_bytes() for p in out.iterdir() if p.is_file() and not p.name.startswith(".")}


def test_a_live_run_holds_its_directory(tmp_path):
    """A second simulate into the directory of a live one is refused in one line, exit 2, touching nothing;
    once the holder is dead (SIGKILL: no handler runs) the directory is free again."""
    out = tmp_path / "out"
    first = start(write_scene(tmp_path, LONG), out)
    try:
        wait_until_stepping(first, out)
        before = held_files(out)
        other = dict(SCENE, physics=dict(SCENE["physics"], xi=0.5))
        second = subprocess.run([SPMREPRO, "simulate", str(write_scene(tmp_path, other, "other.yaml")), "-o", str(out),
                                 "--no-progress"], capture_output=True, text=True, timeout=120)
        assert first.poll() is None   # still running, so the check below saw a held directory
        assert second.returncode == 2
        assert second.stderr == (f"spmrepro: error: --output: {out} is held by a running spmrepro simulate "
                                 f"(pid {first.pid}); wait for it to end or choose another --output\n")
        after = held_files(out)
        assert after.keys() == before.keys() and after["status.json"] == before["status.json"]
        assert json.loads(after["status.json"])["state"] == "running"
        first.send_signal(signal.SIGKILL)
        first.communicate(timeout=60)
    finally:
        if first.poll() is None:
            first.kill()
            first.communicate()
    resumed = subprocess.run([SPMREPRO, "simulate", str(tmp_path / "scene.yaml"), "-o", str(out), "--resume",
                              "--no-progress", "--set", "run.max_steps=60"], capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert read_status(out)["state"] == "finished"


LEFTOVERS = [".checkpoint.12345.deadbeef.npz", ".snapshot.7.0badcafe.npz", ".summary.7.01234567.json",
             ".status.99.89abcdef.json", "snapshots/.snapshot_000010.5.abcdef01.npz"]
NOT_OURS = [".notes.1.abcdef01.txt", ".checkpoint.1.xyz.npz", ".checkpoint.12.deadbeef.json", "notes.txt",
            ".write-test.123", "snapshots/.other_000010.5.abcdef01.npz", "snapshots/keep.npz"]


def _litter(out):
    for name in LEFTOVERS + NOT_OURS:
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_bytes(b"partial")


@pytest.mark.parametrize("resume", [False, True])
def test_start_or_resume_removes_a_killed_writers_temporary_files(tmp_path, resume):
    scene = write_scene(tmp_path, SCENE)
    out = tmp_path / "out"
    if resume:
        assert simulate(scene, "-o", out, "--set", "run.max_steps=8").exit_code == 0
    _litter(out)
    result = simulate(scene, "-o", out, *(["--resume"] if resume else []))
    assert result.exit_code == 0, result.output
    assert not [name for name in LEFTOVERS if (out / name).exists()]
    assert all((out / name).exists() for name in NOT_OURS)


def test_a_held_directory_is_refused_before_anything_is_removed(tmp_path):
    scene = write_scene(tmp_path, SCENE)
    out = tmp_path / "out"
    assert simulate(scene, "-o", out).exit_code == 0
    _litter(out)
    with run.hold(out):
        result = simulate(scene, "-o", out)
    assert result.exit_code == 2 and result.stderr.count("\n") == 1 and f"{out} is held" in result.stderr
    assert all((out / name).exists() for name in LEFTOVERS + NOT_OURS + ["snapshot.npz", "checkpoint.npz"])
    assert read_status(out)["state"] == "finished"


def test_snapshot_series_changes_no_bit_and_resume_continues_it(tmp_path):
    scene = write_scene(tmp_path, SCENE)
    plain, series, resumed, ten = (tmp_path / name for name in ("plain", "series", "resumed", "ten"))
    assert simulate(scene, "-o", plain).exit_code == 0
    assert simulate(scene, "-o", series, "--set", "run.snapshot_every=5").exit_code == 0
    assert_same_bits(plain / "snapshot.npz", series / "snapshot.npz", but=("scene",))   # the text names the key
    assert_same_bits(plain / "checkpoint.npz", series / "checkpoint.npz", but=("scene",))   # it stores the scene too
    assert sorted(p.name for p in (series / "snapshots").iterdir()) == [
        "snapshot_000000.npz", "snapshot_000005.npz", "snapshot_000010.npz"]
    # a series member is the final snapshot of a run that stopped there
    assert simulate(scene, "-o", ten, "--set", "run.max_steps=10").exit_code == 0
    assert_same_bits(ten / "snapshot.npz", series / "snapshots" / "snapshot_000010.npz", but=("scene",))

    assert simulate(scene, "-o", resumed, "--set", "run.snapshot_every=5", "--set", "run.max_steps=8").exit_code == 0
    assert sorted(p.name for p in (resumed / "snapshots").iterdir()) == ["snapshot_000000.npz", "snapshot_000005.npz"]
    (resumed / "snapshots" / "snapshot_000099.npz").write_bytes(b"")   # past the checkpoint: not this run's
    assert simulate(scene, "-o", resumed, "--set", "run.snapshot_every=5", "--resume").exit_code == 0
    for name in ("snapshot_000000.npz", "snapshot_000005.npz"):   # written by the max_steps=8 start
        assert_same_bits(series / "snapshots" / name, resumed / "snapshots" / name, but=("scene",))
    assert_same_bits(series / "snapshots" / "snapshot_000010.npz", resumed / "snapshots" / "snapshot_000010.npz")
    assert not (resumed / "snapshots" / "snapshot_000099.npz").exists()
    # a fresh start replaces the series
    assert simulate(scene, "-o", resumed, "--set", "run.max_steps=3").exit_code == 0
    assert not (resumed / "snapshots").exists() or not any((resumed / "snapshots").iterdir())


@pytest.mark.parametrize("value, message", [
    ("0", "run.snapshot_every: must be >= 1, got 0"),
    ("-5", "run.snapshot_every: must be >= 1, got -5"),
    ("2.5", "run.snapshot_every: must be an integer or null, got 2.5"),
    ("often", "run.snapshot_every: must be an integer or null, got 'often'"),
    ("true", "run.snapshot_every: must be an integer or null, got True"),
])
def test_bad_snapshot_every_is_one_line(tmp_path, value, message):
    out = tmp_path / "out"
    result = simulate(write_scene(tmp_path, SCENE), "-o", out, "--set", f"run.snapshot_every={value}")
    assert result.exit_code == 2
    assert result.stderr == f"spmrepro: error: {message}\n"
    assert not out.exists()
