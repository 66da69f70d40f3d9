"""Running a scene to its end time: progress, checkpoints, resume, and the output files.

Output directory layout:
  snapshot.npz    final particles (x, v, B in Gaussian units, rho, P, u, psi, h, omega, m,
                  h|div B|/|B|), per-step diagnostics as history_<name> arrays, and the scene YAML
  summary.json    scene name, parameters, steps, wall and CPU time (and the wall time of the step loop alone,
                  without engine set-up and numba compilation), first and last diagnostics, and why the run
                  ended ("end": t_end | v_max_below | max_steps; "finished" unless max_steps)
  checkpoint.npz  engine state every run.checkpoint_every steps (written atomically: a crash or a
                  guard stop leaves the last good one); `resume=True` continues from it
"""
from __future__ import annotations

import hashlib
import json
import math
import time
import zipfile
from dataclasses import fields
from pathlib import Path

import numpy as np
import yaml

from ..config import atomic_path
from ..errors import InputError
from .engine import Engine, Rates
from .progress import Progress, compiling
from .scene import Scene
from .state import State, hl_to_gauss

CHECKPOINT = "checkpoint.npz"
SNAPSHOT = "snapshot.npz"
SUMMARY = "summary.json"


def config_digest(cfg: dict) -> str:
    """Fingerprint of everything but the `run` section (so a resumed run may be extended)."""
    physics_only = {k: v for k, v in cfg.items() if k != "run"}
    return hashlib.sha256(yaml.safe_dump(physics_only, sort_keys=True).encode()).hexdigest()[:16]


def _atomic_savez(path: Path, **arrays) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as handle:
        np.savez(handle, **arrays)


def _history_arrays(history: list[dict]) -> dict[str, np.ndarray]:
    return {f"history_{k}": np.array([d[k] for d in history]) for k in history[0]} if history else {}


def save_checkpoint(path: Path, engine: Engine, history: list[dict], digest: str) -> None:
    """State, the rates of the last evaluation (needed to continue bit for bit), history, config digest."""
    arrays = {f"state_{k}": a for k, a in engine.state.arrays().items()}
    arrays.update({f"rates_{f.name}": getattr(engine.rates, f.name) for f in fields(Rates)
                   if getattr(engine.rates, f.name) is not None})
    _atomic_savez(path, **arrays, t=engine.state.t, step=engine.state.step, digest=digest,
                  **_history_arrays(history))


def checkpoint_matches(path: Path, digest: str) -> bool:
    """Whether `path` is a readable checkpoint written by a scene config with this digest."""
    try:
        with np.load(path) as data:
            return str(data["digest"]) == digest
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return False


def load_checkpoint(path: Path, digest: str) -> tuple[State, Rates, list[dict]]:
    if not path.is_file():
        raise InputError(f"--resume: no checkpoint at {path}")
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


def run_scene(scene: Scene, output: Path, resume: bool = False, progress: bool | None = None) -> dict:
    """Run `scene` to its end (run.t_end, run.stop_when or run.max_steps: summary["end"] says which)
    writing into `output`; returns the summary dict."""
    output = Path(output)
    digest = config_digest(scene.config)
    history: list[dict] = []
    rates = None
    if resume:
        scene.state, rates, history = load_checkpoint(output / CHECKPOINT, digest)
    output.mkdir(parents=True, exist_ok=True)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    engine = compiling(scene.physics, lambda: Engine(scene.state, scene.box, scene.physics, rates))
    if not history:
        history.append(engine.diagnostics())
    s, run = engine.state, scene.run
    threshold = math.inf if run.v_max_below is None else run.v_max_below
    v_reached = any(d["v_max"] >= threshold for d in history)
    stop = "" if run.v_max_below is None else f" or max|v| < {run.v_max_below:g}"

    def status():
        now = history[-1]
        return (f"t = {s.t:.5g} / {run.t_end:g}{stop} ({100 * s.t / run.t_end:.1f} %), step {s.step}, "
                f"dt = {now['dt']:.3g}, max|v| = {now['v_max']:.3g}")

    loop0 = time.perf_counter()
    with Progress(scene.name, progress) as bar:
        while (end := run.end_reason(s.t, s.step, history[-1]["v_max"], v_reached)) is None:
            engine.step(min(engine.dt, run.t_end - s.t))
            history.append(engine.diagnostics())
            v_reached = v_reached or history[-1]["v_max"] >= threshold
            if s.step % run.checkpoint_every == 0:
                save_checkpoint(output / CHECKPOINT, engine, history, digest)
            bar.update(s.t / run.t_end, status)
        bar.finish(f"finished ({end}): {status()}")
    wall, cpu, loop = time.perf_counter() - wall0, time.process_time() - cpu0, time.perf_counter() - loop0
    save_checkpoint(output / CHECKPOINT, engine, history, digest)
    r = engine.rates
    B = s.B
    _atomic_savez(output / SNAPSHOT, x=s.x, v=s.v, B=hl_to_gauss(B), rho=s.rho, P=r.P, u=s.u, psi=s.psi, h=s.h,
                  omega=s.omega, m=s.m, div_B_error=engine.div_B_error(), t=s.t, step=s.step,
                  scene=yaml.safe_dump(scene.config, sort_keys=False), **_history_arrays(history))
    summary = {
        "name": scene.name,
        "config_digest": digest,
        "particles": int(s.n),
        "effects": engine.effects.describe(),
        "steps": int(s.step),
        "t": float(s.t),
        "end": end,
        "finished": end != "max_steps",
        "wall_seconds_this_session": wall,
        "cpu_seconds_this_session": cpu,
        "step_seconds_this_session": loop,
        "first": _json_safe(history[0]),
        "last": _json_safe(history[-1]),
        "scene": scene.config,
    }
    with atomic_path(output / SUMMARY) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")
    return summary
