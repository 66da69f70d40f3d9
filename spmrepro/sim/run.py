"""Running a scene to its end time: the run directory, progress, checkpoints, resume, signals.

The run directory (`spmrepro simulate -o DIR`; N particles, units those of the scene: lengths L of the box,
masses M set by initial.density, times T set by the sound speed or pressure; B Gaussian, B^2/8 pi a pressure):

  snapshot.npz    the final state, written when the run ends normally (not after a guard stop or a signal):
                    x (N, 2) positions [L], inside the box along periodic axes
                    v (N, 2) velocity [L/T]
                    B (N, 2) magnetic field, Gaussian units (zero for a run without a field)
                    rho (N,) density [M/L^2]; P (N,) pressure [M/T^2]; u (N,) specific internal energy
                      [L^2/T^2] (isothermal runs: 0); h (N,) smoothing length [L]; omega (N,) the grad-h
                      factor (physics §4); m (N,) particle mass [M]; alpha (N,) the viscosity switch's
                      coefficient (only with physics.viscosity_switch)
                    psi (N,) divergence-cleaning field (physics §7), Heaviside-Lorentz units (B / sqrt(4 pi)
                      times a speed; 0 without cleaning)
                    div_B_error (N,) h |div B| / |B| (0 where B = 0)
                    t () time [T]; step () steps taken since t = 0
                    scene () the resolved scene as YAML text: the scene after --set with every default
                      filled in (spmrepro.sim.scene.resolve_scene)
                    config_digest () config_digest of the scene as given (after --set, before the defaults)
                    history_<name> (steps + 1,) one row per step from t = 0 (Engine.diagnostics): t, step,
                      dt (the next step's), momentum_x, momentum_y, mass, the energies e_kin, e_mag, e_th,
                      e_psi, e_total, v_max, div_B_mean, div_B_max, neighbours (mean count), density_iterations
                  (spmrepro.experiments.snapshot.load_snapshot reads it; `spmrepro draw` draws it)
  snapshots/      with run.snapshot_every = K: snapshot_<step, 6 digits>.npz at every step that is a multiple
                  of K (step 0 included), each laid out as snapshot.npz (history up to that step). A fresh
                  start removes the directory's earlier series; a resume keeps it up to the checkpoint's
                  step and continues it
  checkpoint.npz  the state to continue from, every run.checkpoint_every steps, at the end, and when a signal
                  ends the run: state_<array> (the particle arrays, the field as b = B / rho in Heaviside-Lorentz
                  units), rates_<name> (the last evaluation's rates, needed to continue bit for bit), t, step,
                  history_<name>, digest (config_digest), resume_key, scene (the resolved scene, YAML text).
                  Written atomically, so a crash or a guard stop leaves the last good one; `--resume` (resume=True)
                  continues from it. A run that ends at run.t_end with a last step shortened to land on t_end
                  keeps the checkpoint from before that step, so a resume with a longer t_end continues bit for
                  bit as the longer run would (and a resume with the same t_end retakes that one step, to the
                  same bits)
  summary.json    scene name, config_digest, particles, effects, steps, t, why the run ended ("end": t_end |
                  v_max_below | max_steps; "finished": false for max_steps), this process's wall and CPU
                  seconds (wall_seconds_this_process, cpu_seconds_this_process; a resumed run counts its own
                  part) and the wall seconds of its step loop alone, without engine set-up and numba
                  compilation (step_seconds_this_process), "first" and "last" diagnostics, the resolved "scene". A guard
                  stop writes it too, with "end": "stopped", its "message" and the last diagnostics recorded
                  (and no snapshot), so a sweep can record the run as blown up (the accuracy-cost atlas does)
  status.json     what the directory holds now: {"state", "message", "step", "t", "config_digest"} with state
                    "running"      the run is under way (or its process was killed by SIGKILL or a crash of
                                   the machine: then run.lock is not held, see below)
                    "finished"     it ended normally; message: summary["end"]
                    "stopped"      a guard stopped it (exit 3); message: what and where
                    "failed"       an unexpected error ended it; message: the error
                    "interrupted"  SIGTERM, SIGHUP or SIGINT ended it (exit 128 + N: 143, 129, 130); also
                                   "signal": "SIGTERM" | "SIGHUP" | "SIGINT" and "resume_from":
                                   {"checkpoint": "checkpoint.npz", "step", "t"} or null when there is no
                                   checkpoint of this run
  run.lock        held (flock) by the live run that owns the directory, and holding its pid while it runs;
                  the kernel releases it when that process ends, however it ends. A second run into a held
                  directory is refused (InputError: exit 2) before it changes anything in the directory
  .<name>.<pid>.<hex>.<suffix>   a temporary file of an atomic write (spmrepro.config.atomic_path) that a
                  killed process left; the next start or resume removes those of the files above

A start or resume into the directory, holding run.lock, first removes such temporary files, an earlier
snapshot.npz and summary.json and (starting afresh) the checkpoint and snapshot series, so the files always
describe one run.

Signals: inside the step loop a first SIGTERM, SIGHUP or SIGINT is kept until the step in progress ends; the
run then writes a checkpoint of that step (so a resume loses nothing and ends in the bits of an uninterrupted
run), status.json "interrupted", and raises RunInterrupted. A second signal, or a signal during set-up
(compilation included) or after the loop, ends the run at once, with the last checkpoint on disk as
resume_from.

Before anything is computed: the checkpoint to resume is read and checked against the scene (a truncated,
foreign or mismatched file is an InputError naming it) and the output directory is made and test-written
(an unwritable output is an InputError), so neither is found only after the compute.
"""
from __future__ import annotations

import contextlib
import errno
import fcntl
import hashlib
import json
import math
import os
import re
import signal
import threading
import time
import zipfile
from dataclasses import fields
from pathlib import Path

import click
import numpy as np
import yaml

from ..config import atomic_path, atomic_target
from ..errors import InputError
from . import guards, sources
from .engine import Engine, GuardError, Rates
from .progress import Progress, compiling
from .scene import Scene
from .state import State, hl_to_gauss

CHECKPOINT = "checkpoint.npz"
SNAPSHOT = "snapshot.npz"
SUMMARY = "summary.json"
STATUS = "status.json"
LOCK = "run.lock"
SNAPSHOTS = "snapshots"                                  # the run.snapshot_every series, in this subdirectory
SERIES = re.compile(r"snapshot_(?P<step>[0-9]{6,})\.npz")  # its file names: snapshot_<step, 6 digits>.npz
DT_FLOOR = 1e-6     # stop when dt falls below this fraction of the first step's dt
CLUMP_EVERY = 10    # steps between the tensile-instability (clumping) checks, see guards.clumping


def config_digest(cfg: dict) -> str:
    """Fingerprint of everything but the `run` section (so a resumed run may be extended)."""
    physics_only = {k: v for k, v in cfg.items() if k != "run"}
    return hashlib.sha256(yaml.safe_dump(physics_only, sort_keys=True).encode()).hexdigest()[:16]


def engine_digest() -> str:
    """Fingerprint of the engine's source (sources.ENGINE) and of numba's and numpy's versions."""
    return sources.digest(sources.ENGINE)


def resume_key(scene: Scene) -> str:
    """What --resume-if-unchanged compares: the scene config, its initial state (settled positions come from a
    file the config only names) and the engine's source. A checkpoint that other code or another start
    wrote is not resumed: after an engine change the pipeline's rerun computes afresh."""
    h = hashlib.sha256((config_digest(scene.config) + engine_digest()).encode())
    for name, array in sorted(scene.state.arrays().items()):
        h.update(name.encode())
        h.update(np.ascontiguousarray(array).tobytes())
    return h.hexdigest()[:16]


def _atomic_savez(path: Path, **arrays) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as handle:
        np.savez(handle, **arrays)


def _history_arrays(history: list[dict]) -> dict[str, np.ndarray]:
    return {f"history_{k}": np.array([d[k] for d in history]) for k in history[0]} if history else {}


def save_checkpoint(path: Path, engine: Engine, history: list[dict], digest: str, key: str,
                    scene: dict | None = None) -> None:
    """State, the rates of the last evaluation (needed to continue bit for bit), history, config digest,
    the run's resume_key and (given) the resolved scene."""
    arrays = {f"state_{k}": a for k, a in engine.state.arrays().items()}
    arrays.update({f"rates_{f.name}": getattr(engine.rates, f.name) for f in fields(Rates)
                   if getattr(engine.rates, f.name) is not None})
    if scene is not None:
        arrays["scene"] = yaml.safe_dump(scene, sort_keys=False)
    _atomic_savez(path, **arrays, t=engine.state.t, step=engine.state.step, digest=digest, resume_key=key,
                  **_history_arrays(history))


def checkpoint_matches(path: Path, key: str) -> bool:
    """Whether `path` is a readable checkpoint of a run with this resume_key (same scene, start and engine)."""
    try:
        with np.load(path) as data:
            return str(data["resume_key"]) == key
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        return False


def load_checkpoint(path: Path, digest: str, like: State | None = None,
                    needs: tuple[str, ...] = ()) -> tuple[State, Rates, list[dict]]:
    """State, rates and history of the checkpoint at `path`; an InputError naming the file if it is missing,
    truncated, not a checkpoint, written by another scene config, or (`like`: the scene's initial state;
    `needs`: the optional rates its effects use) holds other arrays."""
    if not path.is_file():
        raise InputError(f"--resume: no checkpoint at {path}")
    try:
        state, rates, history = _read_checkpoint(path, digest)
    except InputError:
        raise
    except (OSError, KeyError, ValueError, TypeError, IndexError, EOFError, zipfile.BadZipFile) as err:
        problem = f"missing {err}" if isinstance(err, KeyError) else f"{type(err).__name__}: {err}"
        raise InputError(f"--resume: {path} is not a readable checkpoint of spmrepro simulate ({problem}); "
                         "start afresh without --resume") from None
    if like is not None:
        for key, a in like.arrays().items():
            b = state.arrays().get(key)
            if b is None or b.shape != a.shape or b.dtype != a.dtype:
                raise InputError(f"--resume: {path}: state_{key} has shape {None if b is None else b.shape}, "
                                 f"the scene needs {a.shape}; start afresh without --resume")
        for name in ("dv", "div_v", "vsig", "P", *needs):
            if getattr(rates, name) is None:
                raise InputError(f"--resume: {path}: rates_{name} is missing; start afresh without --resume")
        for f in fields(Rates):
            r = getattr(rates, f.name)
            if isinstance(r, np.ndarray) and r.shape[:1] != (like.n,):
                raise InputError(f"--resume: {path}: rates_{f.name} has shape {r.shape}, the scene has {like.n} "
                                 "particles; start afresh without --resume")
    return state, rates, history


def _read_checkpoint(path: Path, digest: str):
    with np.load(path) as data:
        if str(data["digest"]) != digest:
            raise InputError(f"--resume: checkpoint {path} was written by a different scene config")
        state = State(**{k[len("state_"):]: data[k] for k in data.files if k.startswith("state_")},
                      t=float(data["t"]), step=int(data["step"]))
        rates = Rates(**{f.name: data[f"rates_{f.name}"] if f"rates_{f.name}" in data.files else None
                         for f in fields(Rates)})
        for name in ("c_h", "neighbours"):
            setattr(rates, name, float(getattr(rates, name)))
        rates.density_iterations = int(rates.density_iterations)
        columns = {k[len("history_"):]: data[k].tolist() for k in data.files if k.startswith("history_")}
        history = [dict(zip(columns, row)) for row in zip(*columns.values())]
    return state, rates, history


def _json_safe(d: dict) -> dict:
    return {k: (v if not isinstance(v, float) or np.isfinite(v) else None) for k, v in d.items()}


def prepare_output(output: Path) -> None:
    """Make `output` and test-write a file in it, before any compute: an unwritable directory (read-only,
    below a regular file, a regular file itself) is an InputError naming it."""
    probe = output / f".write-test.{os.getpid()}"
    try:
        output.mkdir(parents=True, exist_ok=True)
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as err:
        raise InputError(f"--output: {output}: cannot write there ({err.strerror or err})") from None


def _cannot_write(output: Path, err: OSError) -> InputError:
    return InputError(f"--output: {output}: cannot write there ({err.strerror or err})")


@contextlib.contextmanager
def hold(output: Path):
    """Hold the run directory `output` (made if missing) while the block runs: an exclusive flock on
    output/LOCK, which holds the holder's pid. The kernel drops the lock when its process ends, however it
    ends, so a killed run leaves nothing to clean up. A directory another live run holds is an InputError
    naming it and the holder, with nothing in the directory changed."""
    try:
        output.mkdir(parents=True, exist_ok=True)
        fd = os.open(output / LOCK, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError as err:
        raise _cannot_write(output, err) from None
    held = False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip()
            raise InputError(f"--output: {output} is held by a running spmrepro simulate"
                             f"{f' (pid {holder})' if holder.isdigit() else ''}; wait for it to end or "
                             "choose another --output") from None
        except OSError as err:
            if err.errno not in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS):
                raise _cannot_write(output, err) from None
            click.echo(f"spmrepro: warning: --output: {output}: the file system has no locks "
                       f"({err.strerror}); nothing stops a second run into this directory", err=True)
        held = True
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        if held:
            os.ftruncate(fd, 0)
        os.close(fd)


def _own_file(directory: Path, name: str) -> bool:
    """Whether `name` in the run directory `directory` is one of the files a run writes there."""
    if directory.name == SNAPSHOTS:
        return SERIES.fullmatch(name) is not None
    return name in (CHECKPOINT, SNAPSHOT, SUMMARY, STATUS)


def _clear(output: Path, resume: bool, step: int) -> None:
    """Make the directory describe this run alone: remove temporary files a killed writer left
    (atomic_path's, of this run's own file names), an earlier snapshot.npz and summary.json, and the
    snapshot series past `step` (all of it, and the checkpoint, unless resuming). Only under `hold`."""
    series = output / SNAPSHOTS
    for directory in (output, series):
        if directory.is_dir():
            for path in directory.iterdir():
                target = atomic_target(path.name)
                if target is not None and _own_file(directory, target) and path.is_file():
                    path.unlink(missing_ok=True)
    for name in (SNAPSHOT, SUMMARY) if resume else (SNAPSHOT, SUMMARY, CHECKPOINT):
        (output / name).unlink(missing_ok=True)
    if series.is_dir():
        for path in series.iterdir():
            match = SERIES.fullmatch(path.name)
            if match and (not resume or int(match["step"]) > step):
                path.unlink(missing_ok=True)


def checkpoint_on_disk(output: Path) -> dict | None:
    """status.json's resume_from: {"checkpoint": CHECKPOINT, "step", "t"} of output's checkpoint, or None."""
    try:
        with np.load(Path(output) / CHECKPOINT) as data:
            return {"checkpoint": CHECKPOINT, "step": int(data["step"]), "t": float(data["t"])}
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        return None


class RunInterrupted(KeyboardInterrupt):
    """A run ended by SIGTERM, SIGHUP or SIGINT (signal number `signum`). run_scene records where it ended
    (`message`, `resume_from`: status.json's) before it lets this through; `exit_code` is 128 + signum."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.name = signal.Signals(signum).name
        self.resume_from = None
        self.message = f"ended by {self.name} before the run started"

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    def record(self, step: int, t: float, resume_from: dict | None) -> None:
        self.resume_from = resume_from
        then = (f"resume from {CHECKPOINT} (step {resume_from['step']}, t = {resume_from['t']:.6g}) with --resume"
                if resume_from else "no checkpoint to resume from: start afresh")
        self.message = f"ended by {self.name} at step {step}, t = {t:.6g}; {then}"

    def __str__(self) -> str:
        return self.message


class _Signals:
    """SIGTERM, SIGHUP and SIGINT end the run while this is entered (a signal the caller ignores, as under
    nohup, stays ignored). While `deferring` (the step loop) the first one is only noted in `pending`, and
    the loop ends at the end of the step in progress (`end`); otherwise, or at a second signal, the run
    ends at once with RunInterrupted. Outside the main thread Python cannot handle signals: nothing is
    installed."""

    def __init__(self):
        self.pending: int | None = None
        self.deferring = False
        self.ended = False
        self._previous = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
                if signal.getsignal(sig) is not signal.SIG_IGN:
                    self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc):
        for sig, handler in self._previous.items():
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)
        return False

    def _handle(self, signum, frame):
        if self.ended:   # the run is already ending: let it write its status
            return
        if self.deferring and self.pending is None:
            self.pending = signum
            return
        self.end(signum)

    def end(self, signum: int):
        self.ended = True
        raise RunInterrupted(signum)


def _write_status(output: Path, state: str, message: str, step: int, t: float, digest: str, **extra) -> None:
    with atomic_path(output / STATUS) as tmp:
        tmp.write_text(json.dumps({"state": state, **extra, "message": message, "step": int(step), "t": float(t),
                                   "config_digest": digest}, indent=2) + "\n")


def read_status(output) -> dict | None:
    """The status.json of a run directory (None if there is none)."""
    path = Path(output) / STATUS
    return json.loads(path.read_text()) if path.is_file() else None


def _check_dt(engine: Engine, dt0: float) -> None:
    """Stop when the time step collapses below DT_FLOOR of the first one (or is not finite): the run could not
    reach t_end, and a collapse means a particle with a runaway signal speed or acceleration."""
    dt, s = engine.dt, engine.state
    if math.isfinite(dt) and dt > DT_FLOOR * dt0:
        return
    r = engine.rates
    with np.errstate(divide="ignore", invalid="ignore"):
        a = int(np.nanargmin(s.h / r.vsig)) if np.isfinite(s.h / r.vsig).any() else 0
    raise GuardError(f"step {s.step}, t = {s.t:.6g}: time step collapsed to dt = {dt:.3g}, below {DT_FLOOR:g} of "
                     f"the first step's {dt0:.3g}; smallest h/v_signal at particle {a} at x = "
                     f"({s.x[a, 0]:.4g}, {s.x[a, 1]:.4g}), v_signal = {r.vsig[a]:.3g}")


def run_scene(scene: Scene, output: Path, resume: bool = False, progress: bool | None = None,
              key: str | None = None) -> dict:
    """Run `scene` to its end (run.t_end, run.stop_when or run.max_steps: summary["end"] says which)
    writing into `output`, which it holds (LOCK) for the whole run; returns the summary dict.

    A GuardError (unphysical state, collapsed time step, tensile clumping) leaves status.json saying so and the
    last good checkpoint. SIGTERM, SIGHUP or SIGINT end the run with RunInterrupted (status.json "interrupted",
    see the module docstring); the handlers are this call's only, the caller's come back afterwards. A held
    directory, like any bad input, is an InputError before anything in it changes. `key`: the scene's
    resume_key, if the caller has it already (it hashes the initial state)."""
    output = Path(output)
    digest = config_digest(scene.config)
    key = key or resume_key(scene)  # of the initial state: a resumed run keeps its first start's key
    history: list[dict] = []
    rates = None
    if resume:   # read before the lock: a bad checkpoint is bad input, and changes nothing (written atomically)
        fx = scene.physics.effects
        needs = (("db", "div_B") * fx.magnetic + ("du",) * fx.adiabatic + ("dpsi",) * fx.cleaning
                 + ("dalpha",) * fx.viscosity_switch)
        scene.state, rates, history = load_checkpoint(output / CHECKPOINT, digest, like=scene.state, needs=needs)
    with _Signals() as signals, hold(output):
        cleared = False   # whether what the directory holds is this run's (its checkpoint, if any)
        try:
            prepare_output(output)
            _clear(output, resume, scene.state.step)
            cleared = True
            _write_status(output, "running", "", scene.state.step, scene.state.t, digest)
            summary = _run(scene, output, digest, key, history, rates, progress, signals)
        except GuardError as err:
            _write_summary(output, _summary(scene, digest, history, "stopped", message=str(err)))
            _write_status(output, "stopped", str(err), scene.state.step, scene.state.t, digest)
            raise
        except RunInterrupted as err:
            err.record(scene.state.step, scene.state.t, checkpoint_on_disk(output) if cleared or resume else None)
            _write_status(output, "interrupted", err.message, scene.state.step, scene.state.t, digest,
                          signal=err.name, resume_from=err.resume_from)
            raise
        except InputError:
            raise
        except BaseException as err:
            message = "interrupted" if isinstance(err, KeyboardInterrupt) else f"{type(err).__name__}: {err}"
            _write_status(output, "failed", message, scene.state.step, scene.state.t, digest)
            raise
        _write_status(output, "finished", summary["end"], summary["steps"], summary["t"], digest)
    return summary


def _summary(scene: Scene, digest: str, history: list[dict], end: str, **extra) -> dict:
    """summary.json's content; "finished" unless the run hit run.max_steps or a guard stopped it."""
    s = scene.state
    return {"name": scene.name, "config_digest": digest, "particles": int(s.n),
            "effects": scene.physics.effects.describe(), "steps": int(s.step), "t": float(s.t), "end": end,
            "finished": end not in ("max_steps", "stopped"), **extra,
            "first": _json_safe(history[0]) if history else None, "last": _json_safe(history[-1]) if history else None,
            "scene": scene.resolved}


def _write_summary(output: Path, summary: dict) -> None:
    with atomic_path(output / SUMMARY) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")


def _snapshot_arrays(scene: Scene, engine: Engine, history: list[dict]) -> dict:
    """What snapshot.npz and the snapshots/ series hold (the module docstring lists it)."""
    s, r = engine.state, engine.rates
    return dict(x=s.x, v=s.v, B=hl_to_gauss(s.B), rho=s.rho, P=r.P, u=s.u, psi=s.psi, h=s.h, omega=s.omega, m=s.m,
                **({} if s.alpha is None else {"alpha": s.alpha}),
                div_B_error=engine.div_B_error(), t=s.t, step=s.step,
                scene=yaml.safe_dump(scene.resolved, sort_keys=False), config_digest=config_digest(scene.config),
                **_history_arrays(history))


def _run(scene: Scene, output: Path, digest: str, key: str, history: list[dict], rates, progress,
         signals: _Signals) -> dict:
    wall0, cpu0 = time.perf_counter(), time.process_time()
    engine = compiling(scene.physics, lambda: Engine(scene.state, scene.box, scene.physics, rates))
    if not history:
        history.append(engine.diagnostics())
    s, run = engine.state, scene.run
    first_step = s.step
    saved = s.step if rates is not None else None   # the step of the checkpoint on disk (resumed: the one read)
    dt0 = history[0]["dt"]
    threshold = math.inf if run.v_max_below is None else run.v_max_below
    v_reached = any(d["v_max"] >= threshold for d in history)
    stop = "" if run.v_max_below is None else f" or max|v| < {run.v_max_below:g}"
    clipped = False

    def status():
        now = history[-1]
        return (f"t = {s.t:.5g} / {run.t_end:g}{stop} ({100 * s.t / run.t_end:.1f} %), step {s.step}, "
                f"dt = {now['dt']:.3g}, max|v| = {now['v_max']:.3g}")

    def checkpoint():
        nonlocal saved
        save_checkpoint(output / CHECKPOINT, engine, history, digest, key, scene.resolved)
        saved = s.step

    def snapshot_due():
        series = output / SNAPSHOTS / f"snapshot_{s.step:06d}.npz"
        if run.snapshot_every is not None and s.step % run.snapshot_every == 0 and not series.exists():
            _atomic_savez(series, **_snapshot_arrays(scene, engine, history))

    snapshot_due()
    loop0 = time.perf_counter()
    with Progress(scene.name, progress) as bar:
        signals.deferring = True
        while (end := run.end_reason(s.t, s.step, history[-1]["v_max"], v_reached)) is None:
            if signals.pending is not None:   # a signal during the last step: end here, resumable from here
                if saved != s.step:
                    checkpoint()
                signals.end(signals.pending)
            clipped = run.t_end - s.t < engine.dt
            if clipped:  # the last step, shortened to land on t_end: keep the state a longer run continues from
                checkpoint()
            engine.step(min(engine.dt, run.t_end - s.t))
            history.append(engine.diagnostics())
            v_reached = v_reached or history[-1]["v_max"] >= threshold
            if s.step % CLUMP_EVERY == 0:
                guards.check_clumping(s, engine.near_pair_separation())
            if not clipped:
                _check_dt(engine, dt0)
            if s.step % run.checkpoint_every == 0 and not clipped:
                checkpoint()
            snapshot_due()
            bar.update(s.t / run.t_end, status)
        signals.deferring = False
        bar.finish(f"finished ({end}): {status()}")
    loop = time.perf_counter() - loop0
    # An engine started from a checkpoint's rates has no neighbour rows until its first step; a resumed run
    # that took no step resumed a final state, checked before its checkpoint was written.
    if rates is None or s.step > first_step:
        guards.check_clumping(s, engine.near_pair_separation())
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    if not clipped:
        checkpoint()
    _atomic_savez(output / SNAPSHOT, **_snapshot_arrays(scene, engine, history))
    summary = _summary(scene, digest, history, end, wall_seconds_this_process=wall, cpu_seconds_this_process=cpu,
                       step_seconds_this_process=loop)
    _write_summary(output, summary)
    return summary
