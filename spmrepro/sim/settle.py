"""Settled random particles (physics §10), made once per scene key and reused by every run that shares it.

1. nx*ny positions uniform at random in the scene's box, numpy.random.default_rng(seed).
2. Equal masses at rho0 = 1 (the run rescales the masses to its own density; the positions do not
   depend on it), the scene's kernel, h_fact and boundary kinds; isothermal c = 1, B = 0, the GSPM
   Riemann stress, and damping v <- v / (1 + 0.05) after every step.
3. Stop when rms(rho/rho0 - 1) < 1e-3 and max|v| < 1e-4 c ("converged"), or, once the rms is below
   1e-3, when it has fallen by less than 5 % over the last 500 steps ("plateau": the glass keeps
   rattling at max|v| ~ 3e-4 c long after its density has settled). Not settled after 20000 steps
   is an error.

A long box is filled with copies of a settled periodic patch (physics §10, see `settle`).

The file (.npz) holds the positions `x`, the `key` (JSON: box, boundary kinds, count, kernel, h_fact,
seed and the settling parameters above), and the diagnostics (rms density error, max speed, steps, why
it stopped, per-step histories, the patch's own); the same inputs give the same bytes. Wall and CPU time
and the thread count go in the JSON beside it (FILE with suffix .json) only, so they cannot break that.
"""
from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path

import numpy as np

from ..config import atomic_path
from ..errors import InputError
from .effects import Drag, Isothermal
from .engine import Engine, Physics
from .progress import Progress, compiling
from .scene import build_scene, settled_key, settled_spec
from .state import PERIODIC, WALL, Box, particle_state

SETTLING = {"stress": "riemann", "damping": 0.05, "rms_tolerance": 1e-3, "speed_tolerance": 1e-4,
            "plateau_steps": 500, "plateau_gain": 0.05, "max_steps": 20000, "tiling": "nearly square periodic patch"}


def settle_key(cfg: dict) -> dict:
    """The key of the settled positions `cfg` needs; an InputError if it uses a lattice."""
    key = settled_key(cfg)
    if key is None:
        raise InputError("particles: settling needs particles.settled, the scene uses particles.lattice")
    return dict(key, settling=SETTLING)


def random_positions(cfg: dict) -> np.ndarray:
    """Uniform random positions filling the scene's box, reproducible from particles.settled.seed."""
    box = settle_key(cfg)["box"]
    (nx, ny), seed = settled_spec(cfg)
    return _uniform(np.random.default_rng(seed), nx * ny, np.array(box["lo"]), np.array(box["hi"]))


def _uniform(rng, n, lo, hi):
    return lo + rng.random((n, 2)) * (hi - lo)


def tiles(count, length) -> tuple[int, int]:
    """Copies of a periodic patch per axis (physics §10): the divisor of the particle count on that
    axis nearest to length / shortest length, so the patch is about square."""
    side = min(length)
    return tuple(min((d for d in range(1, n + 1) if n % d == 0), key=lambda d: (abs(d - L / side), d))
                 for n, L in zip(count, length))


def _rms(rho) -> float:
    return float(np.sqrt(np.mean((rho - 1.0) ** 2)))


def _relax(x, box: Box, physics: Physics, label: str, progress) -> tuple[np.ndarray, np.ndarray, dict]:
    """Step 2-3 from positions x: (positions, velocities, diagnostics) once converged or at the plateau."""
    state = particle_state(x, box, 1.0, physics.h_fact)
    engine = compiling(physics, lambda: Engine(state, box, physics))
    rms_tol, v_tol, window = SETTLING["rms_tolerance"], SETTLING["speed_tolerance"], SETTLING["plateau_steps"]
    rms_history, v_history = [_rms(state.rho)], [0.0]

    def status():
        return (f"step {state.step}, rms(rho/rho0 - 1) = {rms_history[-1]:.2e} (target {rms_tol:g}), "
                f"max|v| = {v_history[-1]:.2e} (target {v_tol:g})")

    end = None
    with Progress(label, progress, eta=False) as bar:
        while end is None:
            rms, v_max = rms_history[-1], v_history[-1]
            if rms < rms_tol and v_max < v_tol:
                end = "converged"
            elif (rms < rms_tol and state.step >= window
                  and rms > (1.0 - SETTLING["plateau_gain"]) * rms_history[state.step - window]):
                end = "plateau"
            elif state.step >= SETTLING["max_steps"]:
                raise InputError(f"settle: not settled after {state.step} steps: rms(rho/rho0 - 1) = {rms:.3g}, "
                                 f"max|v| = {v_max:.3g} (targets {rms_tol:g}, {v_tol:g})")
            else:
                engine.step()
                rms_history.append(_rms(state.rho))
                v_history.append(float(np.sqrt((state.v * state.v).sum(axis=1)).max()))
                bar.update(math.log(rms_history[0] / rms_history[-1]) / math.log(rms_history[0] / rms_tol), status)
        bar.finish(f"settled ({end}): {status()}")
    return state.x, state.v, {"particles": int(state.n), "steps": int(state.step), "end": end,
                              "rms_density_error": rms_history[-1], "max_speed": v_history[-1],
                              "initial_rms_density_error": rms_history[0],
                              "history_rms": rms_history, "history_v_max": v_history}


def settle(cfg: dict, progress: bool | None = None) -> tuple[np.ndarray, dict]:
    """Steps 1-3 for the scene `cfg` (validated whole first); returns (positions, diagnostics).

    A box longer than it is wide (the colliding-flow strip is 36 : 1) is filled with copies of a settled
    periodic patch about as long as the box is wide (physics §10): relaxing it whole would take
    thousands of steps per e-fold of its longest density modes, overdamped by the per-step damping.
    Along a wall axis the tiled box is then relaxed once more with the walls.
    """
    scene = build_scene(cfg, random_positions(cfg))
    key = settle_key(cfg)
    box = scene.box
    physics = Physics(kernel=scene.physics.kernel, eos=Isothermal(1.0), stress=SETTLING["stress"], magnetic=False,
                      h_fact=scene.physics.h_fact, drag=Drag(SETTLING["damping"] / (1.0 + SETTLING["damping"])))
    (nx, ny), seed = settled_spec(cfg)
    rng = np.random.default_rng(seed)
    lo, length = np.array(box.lo), box.length
    k = tiles((nx, ny), length)
    if k == (1, 1):
        x, _, diagnostics = _relax(_uniform(rng, nx * ny, lo, lo + length), box, physics, f"settle {scene.name}",
                                   progress)
        return x.copy(), dict(diagnostics, key=key)
    patch_box = Box(box.lo, tuple(lo + length / k), (PERIODIC, PERIODIC))
    patch_n = (nx // k[0]) * (ny // k[1])
    label = f"settle {scene.name} (periodic patch {nx // k[0]} x {ny // k[1]}, tiled {k[0]} x {k[1]})"
    xp, vp, patch = _relax(_uniform(rng, patch_n, lo, lo + length / k), patch_box, physics, label, progress)
    shifts = np.array([(i, j) for i in range(k[0]) for j in range(k[1])]) * (length / k)
    x = (xp[None, :, :] + shifts[:, None, :]).reshape(-1, 2)
    patch = {name: patch[name] for name in ("particles", "steps", "end", "rms_density_error", "max_speed",
                                             "initial_rms_density_error")}
    if WALL in box.boundary:
        x, _, diagnostics = _relax(x, box, physics, f"settle {scene.name} (tiled, with walls)", progress)
    else:  # the tiled periodic patch is itself a settled periodic box: measure it, do not evolve it
        state = particle_state(x, box, 1.0, physics.h_fact)
        Engine(state, box, physics)
        diagnostics = {"particles": int(state.n), "steps": 0, "end": patch["end"],
                       "rms_density_error": _rms(state.rho), "max_speed": patch["max_speed"],
                       "initial_rms_density_error": _rms(state.rho),
                       "history_rms": [_rms(state.rho)], "history_v_max": [patch["max_speed"]]}
    return x.copy(), dict(diagnostics, key=key, patch=dict(patch, tiles=list(k)))


def _write_npz(path: Path, arrays: dict) -> None:
    """np.savez, but with fixed zip timestamps so the same arrays give the same bytes; atomic."""
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_STORED) as archive:
        for name, value in arrays.items():
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            with archive.open(info, "w", force_zip64=True) as handle:
                np.lib.format.write_array(handle, np.asanyarray(value), allow_pickle=False)


def write_settled(path, x: np.ndarray, diagnostics: dict, wall_seconds: float, cpu_seconds: float,
                  threads: int) -> dict:
    """The positions file and the JSON beside it; returns the JSON's content."""
    path = Path(path)
    d = diagnostics
    scalars = ("rms_density_error", "max_speed", "steps", "end", "initial_rms_density_error")
    _write_npz(path, {"x": x, "key": json.dumps(d["key"], sort_keys=True), **{k: d[k] for k in scalars},
                      "patch": json.dumps(d.get("patch"), sort_keys=True),
                      "history_rms": np.array(d["history_rms"]), "history_v_max": np.array(d["history_v_max"])})
    summary = {"file": path.name, "particles": int(x.shape[0]), **{k: d[k] for k in scalars},
               "patch": d.get("patch"), "wall_seconds": wall_seconds, "cpu_seconds": cpu_seconds,
               "threads": threads, "key": d["key"]}
    with atomic_path(path.with_suffix(".json")) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def read_settled(path, cfg: dict, remake: str) -> np.ndarray:
    """The positions in `path` if its key matches the scene `cfg`; else an InputError naming the mismatch
    and `remake`, the command that writes the right file."""
    key = json.loads(json.dumps(settle_key(cfg)))
    if path is None:
        raise InputError(f"particles.settled: needs the settled positions: pass --particles FILE; make it with: {remake}")
    path = Path(path)
    if not path.is_file():
        raise InputError(f"--particles: file not found: {path}; make it with: {remake}")
    try:
        with np.load(path) as data:
            stored = json.loads(str(data["key"]))
            x = data["x"]
    except (OSError, ValueError, KeyError, zipfile.BadZipFile):
        raise InputError(f"--particles: {path} is not a settled-particles file; make one with: {remake}") from None
    for field in key:
        if stored.get(field) != key[field]:
            raise InputError(f"--particles: {path} was settled for {field} = {json.dumps(stored.get(field))}, "
                             f"the scene needs {json.dumps(key[field])}; make the right file with: {remake}")
    return x
