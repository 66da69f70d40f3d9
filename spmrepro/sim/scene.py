"""Scene configs: one YAML file per particle run, turned into (Box, State, Physics, RunSettings).

Every key a scene may name, with its type, default, unit and meaning, is in the one schema
`spmrepro/sim/scene.schema.yaml` (package data; docs/reference/scene.md is generated from it by
`python -m spmrepro.scenedoc`). `resolve_scene` checks a parsed scene against it and returns the
resolved scene, every default filled in; what a schema cannot say (one key excluding another, a disc
inside the box) is checked here below, each rule with its own message. Every problem is an InputError
whose message names the key path and the bad value, raised before anything is written. Numbers like 1e-3
are floats (YAML 1.2). B is in Gaussian units, converted to HL inside.

`apply_overrides(cfg, ["physics.xi=0.5", ...])` is the command line's `--set`: the key path must be one
the schema declares, the value is parsed as YAML, and the result is validated like the file.
"""
from __future__ import annotations

import copy
import functools
import importlib.resources
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from ..config import FloatLoader, check_against, read_yaml, unknown_key, with_defaults
from ..errors import InputError
from ..kernels import get_kernel
from .effects import Adiabatic, Cleaning, Drag, Isothermal, TanhGravity
from .engine import Physics
from .state import BOUNDARY_KINDS, Box, State, gauss_to_hl, lattice_positions, particle_state
from .terms import STRESS_KINDS
from .terms.viscosity_switch import ViscositySwitch

SCHEMA_FILE = importlib.resources.files(__package__) / "scene.schema.yaml"
DEFAULT_NAME = "scene"   # the name of a scene given as a dict without one (a file's default is its stem)


def load_schema() -> dict:
    """The scene schema (JSON Schema 2020-12 in YAML, shipped inside the package); the choices of
    physics.stress are the stress treatments the pair-loop terms declare (terms.STRESS_KINDS)."""
    schema = yaml.safe_load(SCHEMA_FILE.read_text())
    schema["properties"]["physics"]["properties"]["stress"]["enum"] = list(STRESS_KINDS)
    return schema


@functools.cache
def _schema() -> dict:
    """load_schema(), read once (not to be changed)."""
    return load_schema()


@dataclass(frozen=True)
class RunSettings:
    """When a run ends: t_end, max_steps, or (if v_max_below is set) the relaxed state, see `end_reason`."""

    t_end: float
    max_steps: int = 1_000_000
    checkpoint_every: int = 100
    snapshot_every: int | None = None
    v_max_below: float | None = None
    stop_after: float = 0.0

    def end_reason(self, t: float, step: int, v_max: float, v_max_reached: bool) -> str | None:
        """'t_end', 'v_max_below' or 'max_steps' if the run should stop now, else None.

        `v_max_reached`: whether max|v| has been >= v_max_below at some step so far, so a gas that
        starts at rest does not count as relaxed at t = 0.
        """
        if t >= self.t_end * (1 - 1e-12):
            return "t_end"
        if (self.v_max_below is not None and v_max_reached and v_max < self.v_max_below
                and t >= self.stop_after):
            return "v_max_below"
        if step >= self.max_steps:
            return "max_steps"
        return None


@dataclass
class Scene:
    """A validated scene: `config` as given (after --set; the run's config digest is taken from it) and
    `resolved`, the same with every default filled in (what a run stores and what readers of its files use)."""

    name: str
    box: Box
    state: State
    physics: Physics
    run: RunSettings
    config: dict
    resolved: dict


def read_scene_yaml(path) -> dict:
    """Parse a scene file; missing or malformed files are one-line InputErrors."""
    data = read_yaml(path, what="scene", loader=FloatLoader)
    data.setdefault("name", Path(path).stem)
    return data


def apply_overrides(cfg: dict, assignments=()) -> dict:
    """A copy of `cfg` with each 'key.path=value' set (value parsed as YAML; the schema must declare the path).

    A path through a value that is not a mapping (e.g. `physics.cleaning.sigma` when cleaning is
    false) replaces that value by a mapping. The result still has to pass `build_scene`.
    """
    out = copy.deepcopy(cfg)
    for text in assignments:
        path_text, sep, value_text = text.partition("=")
        if not sep or not path_text:
            raise InputError(f"--set {text}: expected KEY=VALUE, e.g. physics.xi=0.5")
        path = path_text.split(".")
        problem = unknown_key(_schema(), path)
        if problem:
            raise InputError(f"--set {path_text}: {problem}")
        try:
            value = yaml.load(value_text, Loader=FloatLoader)
        except yaml.YAMLError:
            raise InputError(f"--set {path_text}: malformed YAML value {value_text!r}") from None
        target = out
        for key in path[:-1]:
            if not isinstance(target.get(key), dict):
                target[key] = {}
            target = target[key]
        target[path[-1]] = value
    return out


# -- validation: the schema, then the rules between keys ------------------------------------------------
def _at(cfg, dotted):
    """The value at a dotted key path of a parsed scene, or None where a section on the way is not a mapping."""
    node = cfg
    for key in dotted.split("."):
        node = node.get(key) if isinstance(node, dict) else None
    return node


def _on(section) -> bool:
    """Whether an optional section (a mapping, or false/null/absent for off) is switched on."""
    return isinstance(section, dict)


def _first_nonfinite(node, path=()):
    """(key path, value) of the first non-finite number in `node`, the list holding it named whole."""
    if isinstance(node, dict):
        for key, value in node.items():
            found = _first_nonfinite(value, (*path, str(key)))
            if found:
                return found
    elif isinstance(node, (list, tuple)):
        if any(isinstance(c, float) and not math.isfinite(c) for c in node):
            return path, node
    elif isinstance(node, float) and not math.isfinite(node):
        return path, node
    return None


def _check_field(field, where):
    if not _on(field):
        return
    if ("B" in field) == ("beta" in field):
        raise InputError(f"{where}magnetic_field: give exactly one of B (Gaussian units) or beta")
    if "B" in field and "pressure" in field:
        raise InputError(f"{where}magnetic_field.pressure: only used with beta")


def _check_rules(cfg: dict, r: dict) -> None:
    """What the schema cannot say; `cfg` as given, `r` resolved."""
    eos = r["physics"]["eos"]
    given_eos = _at(cfg, "physics.eos") or {}
    if eos["kind"] == "isothermal" and "gamma" in given_eos:
        raise InputError("physics.eos.gamma: not used with kind: isothermal")
    if eos["kind"] == "adiabatic" and "sound_speed" in given_eos:
        raise InputError("physics.eos.sound_speed: not used with kind: adiabatic (set initial.pressure)")
    parts = r["particles"] or {}
    if ("lattice" in parts) == ("settled" in parts):
        raise InputError("particles: give exactly one of lattice or settled")
    if "lattice_kind" in parts and "settled" in parts:
        raise InputError("particles.lattice_kind: only used with particles.lattice")
    init = r["initial"]
    for where, section in [("initial.", init)] + [(f"initial.{s}.", init[s]) for s in ("left", "right") if _on(init[s])]:
        if eos["kind"] == "isothermal" and "pressure" in section:
            raise InputError(f"{where}pressure: not used with an isothermal eos (P = c^2 rho); "
                             "set physics.eos.sound_speed")
        _check_field(section.get("magnetic_field"), where)
    if "interface" in init and not (_on(init["left"]) or _on(init["right"])):
        raise InputError("initial.interface: needs initial.left or initial.right")
    if _on(init["pressure_disc"]):
        if eos["kind"] != "adiabatic":
            raise InputError("initial.pressure_disc: needs an adiabatic eos")
        centre, lo, hi = init["pressure_disc"]["centre"], r["box"]["lo"], r["box"]["hi"]
        if not all(a <= c <= b for c, a, b in zip(centre, lo, hi)):
            raise InputError(f"initial.pressure_disc.centre: {[float(c) for c in centre]} is outside the box "
                             f"[{lo[0]:g}, {hi[0]:g}] x [{lo[1]:g}, {hi[1]:g}]")
    if _on(init["plane_wave"]) and not any(init["plane_wave"]["wavevector"]):
        raise InputError("initial.plane_wave.wavevector: must not be zero")
    if _on(init["pulse"]) and ("width_h" in init["pulse"]) == ("width" in init["pulse"]):
        raise InputError("initial.pulse: give exactly one of width_h (in units of the initial h) or width")


def fill_defaults(cfg: dict) -> dict:
    """A copy of a scene with the schema's defaults filled in where it leaves a key out, unchecked (for
    reading a stored scene; `resolve_scene` checks one first)."""
    return with_defaults(cfg, _schema())


def resolve_scene(cfg: dict) -> dict:
    """Check a parsed scene (after --set) against the schema and the rules between its keys; return the
    resolved scene: a copy with every default filled in, `name` included."""
    if not isinstance(cfg, dict):
        raise InputError(f"scene: must be a mapping, got {cfg!r}")
    if _on(cfg.get("physics")) and "dissipation" in cfg["physics"]:
        raise InputError("physics.dissipation: not a scene key; the stress treatment is physics.stress "
                         f"({', '.join(STRESS_KINDS[:-1])} or {STRESS_KINDS[-1]})")
    for side in ("left", "right"):
        if _on(_at(cfg, f"initial.{side}")) and "density" in cfg["initial"][side]:
            raise InputError(f"initial.{side}.density: not supported: particles have equal masses and one "
                             "spacing, so both sides share initial.density")
    check_against(cfg, _schema())
    found = _first_nonfinite(cfg)
    if found:
        raise InputError(f"{'.'.join(found[0])}: must be finite, got {found[1]!r}")
    resolved = fill_defaults(cfg)
    resolved["name"] = scene_name(cfg)
    _check_rules(cfg, resolved)
    return resolved


def _names_a_field(initial) -> bool:
    """Whether the initial state (or one side of it) names a magnetic field: without one the run is
    hydrodynamics and its pair loop has no magnetic term."""
    return any(_on(section) and _on(section.get("magnetic_field"))
               for section in (initial, initial["left"], initial["right"]))


def _physics(r: dict) -> Physics:
    ph, eos = r["physics"], r["physics"]["eos"]
    return Physics(
        kernel=get_kernel(r["kernel"]),
        magnetic=_names_a_field(r["initial"]),
        eos=Isothermal(eos["sound_speed"]) if eos["kind"] == "isothermal" else Adiabatic(eos["gamma"]),
        stress=ph["stress"],
        xi=ph["xi"],
        xi_form=ph["xi_form"],
        h_fact=r["h_fact"],
        variable_h=r["variable_h"],
        density_tolerance=ph["density_tolerance"],
        second_order=ph["second_order"],
        cleaning=Cleaning(ph["cleaning"]["sigma"]) if _on(ph["cleaning"]) else None,
        gravity=TanhGravity(ph["gravity"]["g0"], ph["gravity"]["scale"]) if _on(ph["gravity"]) else None,
        drag=None if ph["drag"] is False or ph["drag"] is None else Drag(ph["drag"]),
        alpha=tuple(float(a) for a in ph["alpha"]),
        viscosity_switch=ViscositySwitch(**ph["viscosity_switch"]) if _on(ph["viscosity_switch"]) else None,
        courant=r["run"]["courant"],
        force_factor=r["run"]["force_factor"],
    )


def _box(r: dict) -> Box:
    box = r["box"]
    return Box(tuple(map(float, box["lo"])), tuple(map(float, box["hi"])),
               tuple(BOUNDARY_KINDS[k] for k in box["boundary"]))


def _run_settings(run: dict) -> RunSettings:
    stop = run["stop_when"]
    return RunSettings(t_end=run["t_end"], max_steps=run["max_steps"], checkpoint_every=run["checkpoint_every"],
                       snapshot_every=run["snapshot_every"],
                       v_max_below=stop["v_max_below"] if _on(stop) else None,
                       stop_after=stop["after"] if _on(stop) else 0.0)


def _gas(section, physics: Physics, rho0, base=None):
    """(velocity, pressure, B in Gaussian units) of a uniform gas section; unset keys fall back to `base`."""
    base = base or ((0.0, 0.0), 1.0 if physics.eos.adiabatic else physics.eos.sound_speed ** 2 * rho0, (0.0, 0.0))
    pressure = section.get("pressure", base[1]) if physics.eos.adiabatic else base[1]
    velocity = tuple(section.get("velocity", base[0]))
    B_gauss = base[2]
    field = section.get("magnetic_field")
    if _on(field):
        if "B" in field:
            B_gauss = tuple(field["B"])
        else:
            reference = field.get("pressure", pressure)
            B_gauss = (math.sqrt(8.0 * math.pi * reference / field["beta"]), 0.0)
    return velocity, pressure, B_gauss


def _set_gas(state: State, rows, gas, physics: Physics, rho0) -> None:
    velocity, pressure, B_gauss = gas
    state.v[rows] = velocity
    state.b[rows] = gauss_to_hl(B_gauss) / rho0
    state.u[rows] = pressure / ((physics.eos.gamma - 1.0) * rho0) if physics.eos.adiabatic else 0.0


def settled_spec(cfg) -> tuple[tuple[int, int], int] | None:
    """(count, seed) of `particles.settled` of the scene `cfg` (checked whole), or None for a lattice."""
    settled = resolve_scene(cfg)["particles"].get("settled")
    return None if settled is None else (tuple(settled["count"]), settled["seed"])


def settled_key(cfg) -> dict | None:
    """What settled positions depend on (physics §10): box with its boundary kinds, count, kernel, h_fact, seed."""
    r = resolve_scene(cfg)
    settled = r["particles"].get("settled")
    if settled is None:
        return None
    box = _box(r)
    names = {kind: name for name, kind in BOUNDARY_KINDS.items()}
    return {"box": {"lo": list(box.lo), "hi": list(box.hi), "boundary": [names[k] for k in box.boundary]},
            "count": list(settled["count"]), "kernel": get_kernel(r["kernel"]).name, "h_fact": float(r["h_fact"]),
            "seed": settled["seed"]}


def _positions(r: dict, box: Box, physics: Physics, positions) -> np.ndarray:
    settled = r["particles"].get("settled")
    if settled is None:
        if positions is not None:
            raise InputError("--particles: the scene puts its particles on a lattice (particles.lattice)")
        nx, ny = r["particles"]["lattice"]
        _check_memory(nx * ny, physics)
        return lattice_positions(box, (nx, ny), r["particles"].get("lattice_kind", "square"))
    if positions is None:
        raise InputError("particles.settled: needs the settled positions: pass --particles FILE "
                         "(made by: spmrepro settle SCENE.yaml --output FILE)")
    nx, ny = settled["count"]
    _check_memory(nx * ny, physics)
    if np.shape(positions) != (nx * ny, 2):
        raise InputError(f"--particles: {np.shape(positions)[0]} positions, particles.settled.count needs {nx * ny}")
    return np.array(positions, dtype=float)


def _initial_state(r: dict, box: Box, physics: Physics, positions=None) -> State:
    """The initial state of the resolved scene `r` (physics §11: uniform gas, sides, disc, plane wave, pulse)."""
    x = _positions(r, box, physics, positions)
    init = r["initial"]
    rho0 = init["density"]
    uniform = _gas(init, physics, rho0)
    state = particle_state(x, box, rho0, physics.h_fact)
    h0 = float(state.h[0])
    _set_gas(state, slice(None), uniform, physics, rho0)
    for side in ("left", "right"):
        if _on(init[side]):
            rows = state.x[:, 0] < init["interface"] if side == "left" else state.x[:, 0] >= init["interface"]
            _set_gas(state, rows, _gas(init[side], physics, rho0, base=uniform), physics, rho0)
    disc = init["pressure_disc"]
    if _on(disc):
        r0, centre = disc["radius"], np.array(disc["centre"], dtype=float)
        inside = ((state.x - centre) ** 2).sum(axis=1) < r0 * r0
        if not inside.any():
            raise InputError(f"initial.pressure_disc.radius: {r0:g} holds no particle (disc at {centre.tolist()})")
        state.u[inside] = disc["pressure"] / ((physics.eos.gamma - 1.0) * rho0)
    wave = init["plane_wave"]
    if _on(wave):
        k = 2.0 * math.pi * np.array(wave["wavevector"], dtype=float) / box.length
        phase = state.x @ k
        state.v += wave["amplitude"] * np.sin(phase)[:, None] * (k / np.linalg.norm(k))[None, :]
    pulse = init["pulse"]
    if _on(pulse):
        width = pulse["width_h"] * h0 if "width_h" in pulse else pulse["width"]
        state.v[:, 0] += pulse["amplitude"] * np.exp(-(((state.x[:, 0] - pulse["centre"]) / width) ** 2))
    if physics.viscosity_switch is not None:
        state.alpha = physics.viscosity_switch.initial(state.n)
    return state


NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]*")


def scene_name(cfg) -> str:
    """The scene's name: one path component (it names results/sim/<name>), so no '/', '..' or leading dot."""
    name = cfg.get("name", DEFAULT_NAME)
    if not isinstance(name, str) or not NAME_PATTERN.fullmatch(name) or ".." in name:
        raise InputError(f"name: must be letters, digits and . _ + - (one directory name, not a path), got {name!r}")
    return name


def _check_memory(n: int, physics: Physics) -> None:
    """Refuse a lattice whose run would not fit in the memory available now (MemAvailable).

    The estimate counts what the engine holds per particle: the neighbour rows (int32 index and float64
    kernel slope, 12 bytes a slot, pi (R h_fact skin)^2 neighbours + 1/4 for the rows' room and for rows
    that grow beside shocks) and ~800 bytes of tables (pair table, two steps' rates, state, accumulators,
    gradients, ghosts). For the 512^2 GSPM blast (truncated Gaussian, h_fact 1.2) that is 1520 bytes, against
    1335 measured after 300 steps (README, bench/memory.py).
    """
    neighbours = math.pi * (physics.kernel.support * physics.h_fact * physics.search_skin) ** 2
    need = n * (12.0 * 1.25 * neighbours + 800.0)
    available = _available_memory()
    if available is not None and need > available:
        raise InputError(f"particles: {n} particles need about {need / 2**30:.3g} GiB, only {available / 2**30:.3g} "
                         "GiB of memory is available; use a smaller particles.lattice/count")


def _available_memory() -> float | None:
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    return None


def build_scene(cfg: dict, positions: np.ndarray | None = None) -> Scene:
    """Validate a parsed scene config and build everything a run needs.

    `positions`: the (N, 2) settled positions a `particles.settled` scene needs (see spmrepro.sim.settle).
    """
    r = resolve_scene(cfg)
    physics = _physics(r)
    box = _box(r)
    return Scene(r["name"], box, _initial_state(r, box, physics, positions), physics, _run_settings(r["run"]), cfg, r)
