"""Running a scene to its end time: progress, checkpoints, resume, and the output files.

Output directory layout:
  snapshot.npz    final particles (x, v, B in Gaussian units, rho, P, u, psi, h, omega, m,
                  h|div B|/|B|), per-step diagnostics as history_<name> arrays, and the scene YAML
  summary.json    scene name, parameters, steps, wall and CPU time (and the wall time of the step loop alone,
                  without engine set-up and numba compilation), first and last diagnostics, and why the run
                  ended ("end": t_end | v_max_below | max_steps; "finished" unless max_steps); a guard stop
                  writes it too, with "end": "stopped", its "message" and the last diagnostics recorded (and no
                  snapshot), so a sweep can record the run as blown up (the accuracy-cost atlas does)
  checkpoint.npz  engine state every run.checkpoint_every steps (written atomically: a crash or a
                  guard stop leaves the last good one); `resume=True` continues from it. A run that ends at
                  run.t_end with a last step shortened to land on t_end keeps the checkpoint from before that
                  step, so a resume with a longer t_end continues bit for bit as the longer run would
                  (and a resume with the same t_end retakes that one step, to the same bits)
  status.json     what the directory holds: {"state": "running" | "finished" | "stopped" | "failed", "message",
                  "step", "t", "config_digest"}; a run starting (or resuming) into the directory first removes
                  an earlier snapshot.npz and summary.json (and, starting afresh, the checkpoint), so the
                  files always describe one run

Before anything is computed: the checkpoint to resume is read and checked against the scene (a truncated,
foreign or mismatched file is an InputError naming it) and the output directory is made and test-written
(an unwritable output is an InputError), so neither is found only after the compute.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import time
import zipfile
from dataclasses import fields
from functools import lru_cache
from pathlib import Path

import numba
import numpy as np
import yaml

from ..config import atomic_path, files_digest
from ..errors import InputError
from . import guards
from .engine import Engine, GuardError, Rates
from .progress import Progress, compiling
from .scene import Scene
from .state import State, hl_to_gauss

CHECKPOINT = "checkpoint.npz"
SNAPSHOT = "snapshot.npz"
SUMMARY = "summary.json"
STATUS = "status.json"
DT_FLOOR = 1e-6     # stop when dt falls below this fraction of the first step's dt (item 12 of issue 10)
CLUMP_EVERY = 10    # steps between the tensile-instability (clumping) checks, see guards.clumping


def config_digest(cfg: dict) -> str:
    """Fingerprint of everything but the `run` section (so a resumed run may be extended)."""
    physics_only = {k: v for k, v in cfg.items() if k != "run"}
    return hashlib.sha256(yaml.safe_dump(physics_only, sort_keys=True).encode()).hexdigest()[:16]


ENGINE_SOURCE = ("sim/*.py", "kernels.py", "tabulated_exp.py")  # what a run's bits depend on besides its scene


@lru_cache(maxsize=1)
def engine_digest() -> str:
    """Fingerprint of the engine's source (ENGINE_SOURCE under the package) and of numba's and numpy's versions."""
    package = Path(__file__).resolve().parents[1]
    paths = sorted(p for pattern in ENGINE_SOURCE for p in package.glob(pattern))
    return files_digest(paths, f"numba {numba.__version__} numpy {np.__version__}", package)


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


def save_checkpoint(path: Path, engine: Engine, history: list[dict], digest: str, key: str) -> None:
    """State, the rates of the last evaluation (needed to continue bit for bit), history, config digest and
    the run's resume_key."""
    arrays = {f"state_{k}": a for k, a in engine.state.arrays().items()}
    arrays.update({f"rates_{f.name}": getattr(engine.rates, f.name) for f in fields(Rates)
                   if getattr(engine.rates, f.name) is not None})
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
        keys = [k[len("history_"):] for k in data.files if k.startswith("history_")]
        n = len(data[f"history_{keys[0]}"]) if keys else 0
        history = [{k: data[f"history_{k}"][i].item() for k in keys} for i in range(n)]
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


def _write_status(output: Path, state: str, message: str, step: int, t: float, digest: str) -> None:
    with atomic_path(output / STATUS) as tmp:
        tmp.write_text(json.dumps({"state": state, "message": message, "step": int(step), "t": float(t),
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
    writing into `output`; returns the summary dict. A GuardError (unphysical state, collapsed time step,
    tensile clumping) leaves status.json saying so and the last good checkpoint. `key`: the scene's
    resume_key, if the caller has it already (it hashes the initial state)."""
    output = Path(output)
    digest = config_digest(scene.config)
    key = key or resume_key(scene)  # of the initial state: a resumed run keeps its first start's key
    history: list[dict] = []
    rates = None
    if resume:
        fx = scene.physics.effects
        needs = ("db", "div_B") * fx.magnetic + ("du",) * fx.adiabatic + ("dpsi",) * fx.cleaning
        scene.state, rates, history = load_checkpoint(output / CHECKPOINT, digest, like=scene.state, needs=needs)
    prepare_output(output)
    for name in (SNAPSHOT, SUMMARY) if resume else (SNAPSHOT, SUMMARY, CHECKPOINT):
        (output / name).unlink(missing_ok=True)   # an earlier run's files: the directory describes this run
    _write_status(output, "running", "", scene.state.step, scene.state.t, digest)
    try:
        summary = _run(scene, output, digest, key, history, rates, progress)
    except GuardError as err:
        _write_summary(output, _summary(scene, digest, history, "stopped", message=str(err)))
        _write_status(output, "stopped", str(err), scene.state.step, scene.state.t, digest)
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
            "scene": scene.config}


def _write_summary(output: Path, summary: dict) -> None:
    with atomic_path(output / SUMMARY) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")


def _run(scene: Scene, output: Path, digest: str, key: str, history: list[dict], rates, progress) -> dict:
    wall0, cpu0 = time.perf_counter(), time.process_time()
    engine = compiling(scene.physics, lambda: Engine(scene.state, scene.box, scene.physics, rates))
    if not history:
        history.append(engine.diagnostics())
    s, run = engine.state, scene.run
    first_step = s.step
    dt0 = history[0]["dt"]
    threshold = math.inf if run.v_max_below is None else run.v_max_below
    v_reached = any(d["v_max"] >= threshold for d in history)
    stop = "" if run.v_max_below is None else f" or max|v| < {run.v_max_below:g}"
    clipped = False

    def status():
        now = history[-1]
        return (f"t = {s.t:.5g} / {run.t_end:g}{stop} ({100 * s.t / run.t_end:.1f} %), step {s.step}, "
                f"dt = {now['dt']:.3g}, max|v| = {now['v_max']:.3g}")

    loop0 = time.perf_counter()
    with Progress(scene.name, progress) as bar:
        while (end := run.end_reason(s.t, s.step, history[-1]["v_max"], v_reached)) is None:
            clipped = run.t_end - s.t < engine.dt
            if clipped:  # the last step, shortened to land on t_end: keep the state a longer run continues from
                save_checkpoint(output / CHECKPOINT, engine, history, digest, key)
            engine.step(min(engine.dt, run.t_end - s.t))
            history.append(engine.diagnostics())
            v_reached = v_reached or history[-1]["v_max"] >= threshold
            if s.step % CLUMP_EVERY == 0:
                guards.check_clumping(s, engine.near_pair_separation())
            if not clipped:
                _check_dt(engine, dt0)
            if s.step % run.checkpoint_every == 0 and not clipped:
                save_checkpoint(output / CHECKPOINT, engine, history, digest, key)
            bar.update(s.t / run.t_end, status)
        bar.finish(f"finished ({end}): {status()}")
    loop = time.perf_counter() - loop0
    # An engine started from a checkpoint's rates has no neighbour rows until its first step; a resumed run
    # that took no step resumed a final state, checked before its checkpoint was written.
    if rates is None or s.step > first_step:
        guards.check_clumping(s, engine.near_pair_separation())
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    if not clipped:
        save_checkpoint(output / CHECKPOINT, engine, history, digest, key)
    r = engine.rates
    B = s.B
    _atomic_savez(output / SNAPSHOT, x=s.x, v=s.v, B=hl_to_gauss(B), rho=s.rho, P=r.P, u=s.u, psi=s.psi, h=s.h,
                  omega=s.omega, m=s.m, div_B_error=engine.div_B_error(), t=s.t, step=s.step,
                  scene=yaml.safe_dump(scene.config, sort_keys=False), **_history_arrays(history))
    summary = _summary(scene, digest, history, end, wall_seconds_this_session=wall, cpu_seconds_this_session=cpu,
                       step_seconds_this_session=loop)
    _write_summary(output, summary)
    return summary
