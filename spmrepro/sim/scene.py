"""Scene configs: one YAML file per particle run, turned into (Box, State, Physics, RunSettings).

Every problem is an InputError whose message names the key path and the bad value, raised before
anything is written. Numbers like 1e-3 are floats (YAML 1.2). Keys (defaults in brackets; B in Gaussian
units, converted to HL inside):

  name: str                                   [file stem]
  kernel: truncated-gaussian | gaussian | cubic | quintic | wendland-c2 | wendland-c4   [truncated-gaussian]
  h_fact: float > 0                           [1.2]
  variable_h: bool                            [true]
  box: {lo: [x, y], hi: [x, y], boundary: [periodic|wall, periodic|wall]}   [periodic, periodic]
  particles: {lattice: [nx, ny]} | {settled: {count: [nx, ny], seed: int >= 0}}   (required; settled:
                                              nx*ny relaxed random positions from `spmrepro settle`, given to
                                              the run as --particles FILE; [nx, ny] states the mean spacing)
  physics:
    eos: {kind: isothermal, sound_speed: c} | {kind: adiabatic, gamma: g}   [isothermal, c = 1]
    stress: central | artificial | riemann   (the stress treatment)          [riemann]
    xi: float in [0, 1]                                                      [1.0]
    xi_form: symmetric | paper  (W(h_b) or W(h_a) in the xi term's B_b part)  [symmetric]
    second_order: bool (riemann reconstruction, physics §6.3)                [true]
    cleaning: {sigma: float} | false                                         [false]
    gravity: {g0: float, scale: float} | false  (g_x = -g0 tanh(x/scale))    [false]
    drag: float in [0, 1) | false                                            [false]
    alpha: [viscosity, resistivity, conductivity]  (artificial only)         [1, 1, 1]
  initial:
    density: float > 0                        [1.0]
    pressure: float > 0                       (adiabatic only; isothermal P = c^2 rho)  [1.0]
    velocity: [vx, vy]                        [0, 0]
    magnetic_field: {B: [Bx, By]} | {beta: float > 0, pressure: P_ref}  (beta: B along x, 8 pi P_ref / B^2,
                                              P_ref [the initial gas pressure])   [none: hydro]
    interface: x0                             (left state for x < x0, right for x >= x0)  [0.0]
    left / right: {velocity, pressure, magnetic_field}   (override the uniform state on that side;
                                              the density is common: particles have equal masses)  [none]
    pressure_disc: {radius: r, pressure: P, centre: [x, y]}   (adiabatic blast)        [none]
    plane_wave: {amplitude: A, wavevector: [nx, ny]}  (dv = A sin(k.x) k/|k|, k = 2 pi n / box length)  [none]
    pulse: {amplitude: A, width_h: w_h | width: w, centre: x0 [0.0]}
                                              (dv_x = A exp(-((x - x0)/w)^2), w = w_h h0 with
                                              h0 = h_fact sqrt(area / N), the initial lattice h)  [none]
  run:
    t_end: float > 0                          (required; the cap when stop_when is given)
    max_steps: int > 0                        [1000000]
    courant: float in (0, 1]                  [0.3]
    force_factor: float > 0                   [0.25]
    checkpoint_every: int > 0                 [100]
    snapshot_every: int > 0 | null            (also write snapshots/snapshot_<step>.npz at every step that is a
                                              multiple of it, step 0 included)   [null: snapshot.npz only]
    stop_when: {v_max_below: v, after: t_min [0]}   (stop at the first step with max|v| < v, t >= t_min,
                                              once max|v| has reached v: the relaxed state, not t = 0)  [none]

`apply_overrides(cfg, ["physics.xi=0.5", ...])` is the command line's `--set`: the key path must be
one of the keys above, the value is parsed as YAML, and the result is validated like the file.
"""
from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from ..config import FloatLoader, read_yaml
from ..errors import InputError
from ..kernels import get_kernel
from .effects import Adiabatic, Cleaning, Drag, Isothermal, TanhGravity
from .engine import Physics
from .forces import STRESS_KINDS
from .state import BOUNDARY_KINDS, Box, State, gauss_to_hl, lattice_positions, particle_state


def _leaves(*names):
    return dict.fromkeys(names)


FIELD_KEYS = _leaves("B", "beta", "pressure")
SIDE_KEYS = {"velocity": None, "pressure": None, "magnetic_field": FIELD_KEYS}
# Every key a scene may name: a mapping is a section, None a value. `--set` paths are checked against it.
SCHEMA = {
    **_leaves("name", "kernel", "h_fact", "variable_h"),
    "box": _leaves("lo", "hi", "boundary"),
    "particles": {"lattice": None, "settled": _leaves("count", "seed")},
    "physics": {
        "eos": _leaves("kind", "sound_speed", "gamma"),
        **_leaves("stress", "xi", "xi_form", "second_order", "drag", "alpha"),
        "cleaning": _leaves("sigma"),
        "gravity": _leaves("g0", "scale"),
    },
    "initial": {
        **_leaves("density", "pressure", "velocity", "interface"),
        "magnetic_field": FIELD_KEYS,
        "left": SIDE_KEYS,
        "right": SIDE_KEYS,
        "pressure_disc": _leaves("radius", "pressure", "centre"),
        "plane_wave": _leaves("amplitude", "wavevector"),
        "pulse": _leaves("amplitude", "width_h", "width", "centre"),
    },
    "run": {**_leaves("t_end", "max_steps", "courant", "force_factor", "checkpoint_every", "snapshot_every"),
            "stop_when": _leaves("v_max_below", "after")},
}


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
    name: str
    box: Box
    state: State
    physics: Physics
    run: RunSettings
    config: dict


def read_scene_yaml(path) -> dict:
    """Parse a scene file; missing or malformed files are one-line InputErrors."""
    data = read_yaml(path, what="scene", loader=FloatLoader)
    data.setdefault("name", Path(path).stem)
    return data


def apply_overrides(cfg: dict, assignments=()) -> dict:
    """A copy of `cfg` with each 'key.path=value' set (value parsed as YAML; the path must be in SCHEMA).

    A path through a value that is not a mapping (e.g. `physics.cleaning.sigma` when cleaning is
    false) replaces that value by a mapping. The result still has to pass `build_scene`.
    """
    out = copy.deepcopy(cfg)
    for text in assignments:
        path_text, sep, value_text = text.partition("=")
        if not sep or not path_text:
            raise InputError(f"--set {text}: expected KEY=VALUE, e.g. physics.xi=0.5")
        path = path_text.split(".")
        node = SCHEMA
        for i, key in enumerate(path):
            if not isinstance(node, dict) or key not in node:
                raise InputError(f"--set {path_text}: {'.'.join(path[:i + 1])} is not a scene key")
            node = node[key]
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


# -- small typed getters: each names the key path on error ---------------------------------------------
def _mapping(value, key, allowed, where, expected="a mapping"):
    """`value` if it is a mapping whose keys are all in `allowed`; an InputError naming the key otherwise."""
    if not isinstance(value, dict):
        raise InputError(f"{where}{key}: must be {expected}, got {value!r}")
    unknown = sorted(set(value) - allowed)
    if unknown:
        raise InputError(f"{where}{key}.{unknown[0]}: unknown key")
    return value


def _section(cfg, key, allowed, where):
    value = cfg.get(key, {})
    return _mapping({} if value is None else value, key, set(allowed), where)


def _given(cfg, key, where, default):
    """Whether `cfg` names `key`; absent is fine with a default and an InputError without one."""
    if key in cfg:
        return True
    if default is None:
        raise InputError(f"{where}{key}: missing required key")
    return False


def _number(cfg, key, where, default=None, lo=None, hi=None, lo_open=False, integer=False):
    if not _given(cfg, key, where, default):
        return default
    value = cfg[key]
    kind = int if integer else (int, float)
    if isinstance(value, bool) or not isinstance(value, kind) or not math.isfinite(value):
        raise InputError(f"{where}{key}: must be {'an integer' if integer else 'a number'}, got {value!r}")
    if lo is not None and (value <= lo if lo_open else value < lo):
        raise InputError(f"{where}{key}: must be {'>' if lo_open else '>='} {lo}, got {value!r}")
    if hi is not None and value > hi:
        raise InputError(f"{where}{key}: must be <= {hi}, got {value!r}")
    return value


def _vector(cfg, key, where, default=None, integer=False):
    if not _given(cfg, key, where, default):
        return default
    value = cfg[key]
    kind = int if integer else (int, float)
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or any(isinstance(c, bool) or not isinstance(c, kind) for c in value)):
        raise InputError(f"{where}{key}: must be a list of two {'integers' if integer else 'numbers'}, got {value!r}")
    if not all(math.isfinite(c) for c in value):
        raise InputError(f"{where}{key}: must be finite, got {value!r}")
    return tuple(value)


def _flag(cfg, key, where, default):
    value = cfg.get(key, default)
    if not isinstance(value, bool):
        raise InputError(f"{where}{key}: must be true or false, got {value!r}")
    return value


def _optional_section(cfg, key, allowed, where):
    """A mapping, or false/absent (returns None)."""
    value = cfg.get(key, False)
    if value is False or value is None:
        return None
    return _mapping(value, key, set(allowed), where, expected="a mapping or false")


def _eos(phys):
    eos = _section(phys, "eos", SCHEMA["physics"]["eos"], "physics.")
    kind = eos.get("kind", "isothermal")
    if kind == "isothermal":
        if "gamma" in eos:
            raise InputError("physics.eos.gamma: not used with kind: isothermal")
        return Isothermal(_number(eos, "sound_speed", "physics.eos.", 1.0, lo=0, lo_open=True))
    if kind == "adiabatic":
        if "sound_speed" in eos:
            raise InputError("physics.eos.sound_speed: not used with kind: adiabatic (set initial.pressure)")
        return Adiabatic(_number(eos, "gamma", "physics.eos.", 5.0 / 3.0, lo=1, lo_open=True))
    raise InputError(f"physics.eos.kind: {kind!r} is not one of isothermal, adiabatic")


def _names_a_field(initial) -> bool:
    """Whether the initial state (or one side of it) names a magnetic field: without one the run is
    hydrodynamics and its pair loop has no magnetic term."""
    sections = [initial] + [initial.get(side) for side in ("left", "right")] if isinstance(initial, dict) else []
    return any(isinstance(sec, dict) and sec.get("magnetic_field") not in (None, False) for sec in sections)


def _kernel(cfg):
    return get_kernel(cfg.get("kernel", "truncated-gaussian"))


def _h_fact(cfg):
    return _number(cfg, "h_fact", "", 1.2, lo=0, lo_open=True)


def _physics(cfg, run_cfg) -> Physics:
    if isinstance(cfg.get("physics"), dict) and "dissipation" in cfg["physics"]:
        raise InputError("physics.dissipation: not a scene key; the stress treatment is physics.stress "
                         "(central, artificial or riemann)")
    phys = _section(cfg, "physics", SCHEMA["physics"], "")
    stress = phys.get("stress", "riemann")
    if stress not in STRESS_KINDS:
        raise InputError(f"physics.stress: {stress!r} is not one of {', '.join(STRESS_KINDS)}")
    cleaning = _optional_section(phys, "cleaning", SCHEMA["physics"]["cleaning"], "physics.")
    gravity = _optional_section(phys, "gravity", SCHEMA["physics"]["gravity"], "physics.")
    drag = phys.get("drag", False)
    if drag is not False and drag is not None:
        drag = Drag(_number(phys, "drag", "physics.", lo=0.0))
    else:
        drag = None
    alpha = phys.get("alpha", (1.0, 1.0, 1.0))
    if (not isinstance(alpha, (list, tuple)) or len(alpha) != 3
            or any(isinstance(a, bool) or not isinstance(a, (int, float)) or a < 0 for a in alpha)):
        raise InputError(f"physics.alpha: must be three non-negative numbers, got {alpha!r}")
    return Physics(
        kernel=_kernel(cfg),
        magnetic=_names_a_field(cfg.get("initial")),
        eos=_eos(phys),
        stress=stress,
        xi=_number(phys, "xi", "physics.", 1.0, lo=0.0, hi=1.0),
        xi_form=phys.get("xi_form", "symmetric"),
        h_fact=_h_fact(cfg),
        variable_h=_flag(cfg, "variable_h", "", True),
        second_order=_flag(phys, "second_order", "physics.", True),
        cleaning=None if cleaning is None else Cleaning(_number(cleaning, "sigma", "physics.cleaning.", 0.3, lo=0.0)),
        gravity=None if gravity is None else TanhGravity(
            _number(gravity, "g0", "physics.gravity.", 2.0),
            _number(gravity, "scale", "physics.gravity.", 1.0, lo=0, lo_open=True)),
        drag=drag,
        alpha=tuple(float(a) for a in alpha),
        courant=_number(run_cfg, "courant", "run.", 0.3, lo=0, lo_open=True, hi=1.0),
        force_factor=_number(run_cfg, "force_factor", "run.", 0.25, lo=0, lo_open=True),
    )


def _box(cfg) -> Box:
    box = _section(cfg, "box", SCHEMA["box"], "")
    lo = _vector(box, "lo", "box.", (-0.5, -0.5))
    hi = _vector(box, "hi", "box.", (0.5, 0.5))
    kinds = box.get("boundary", ["periodic", "periodic"])
    if not isinstance(kinds, (list, tuple)) or len(kinds) != 2 or any(k not in BOUNDARY_KINDS for k in kinds):
        raise InputError(f"box.boundary: must be two of {', '.join(BOUNDARY_KINDS)}, got {kinds!r}")
    return Box(tuple(map(float, lo)), tuple(map(float, hi)), tuple(BOUNDARY_KINDS[k] for k in kinds))


def _gas(section, where, physics: Physics, rho0, base=None):
    """(velocity, pressure, B in Gaussian units) of a uniform gas section; unset keys fall back to `base`."""
    base = base or ((0.0, 0.0), 1.0 if physics.eos.adiabatic else physics.eos.sound_speed ** 2 * rho0, (0.0, 0.0))
    if physics.eos.adiabatic:
        pressure = _number(section, "pressure", where, base[1], lo=0, lo_open=True)
    else:
        if "pressure" in section:
            raise InputError(f"{where}pressure: not used with an isothermal eos (P = c^2 rho); "
                             "set physics.eos.sound_speed")
        pressure = base[1]
    velocity = _vector(section, "velocity", where, base[0])
    B_gauss = base[2]
    field = _optional_section(section, "magnetic_field", FIELD_KEYS, where)
    if field is not None:
        if ("B" in field) == ("beta" in field):
            raise InputError(f"{where}magnetic_field: give exactly one of B (Gaussian units) or beta")
        if "B" in field:
            if "pressure" in field:
                raise InputError(f"{where}magnetic_field.pressure: only used with beta")
            B_gauss = _vector(field, "B", f"{where}magnetic_field.")
        else:
            beta = _number(field, "beta", f"{where}magnetic_field.", lo=0, lo_open=True)
            reference = _number(field, "pressure", f"{where}magnetic_field.", pressure, lo=0, lo_open=True)
            B_gauss = (math.sqrt(8.0 * math.pi * reference / beta), 0.0)
    return velocity, pressure, B_gauss


def _set_gas(state: State, rows, gas, physics: Physics, rho0) -> None:
    velocity, pressure, B_gauss = gas
    state.v[rows] = velocity
    state.b[rows] = gauss_to_hl(B_gauss) / rho0
    state.u[rows] = pressure / ((physics.eos.gamma - 1.0) * rho0) if physics.eos.adiabatic else 0.0


def settled_spec(cfg) -> tuple[tuple[int, int], int] | None:
    """(count, seed) of `particles.settled`, or None for a lattice."""
    parts = _section(cfg, "particles", SCHEMA["particles"], "")
    if ("lattice" in parts) == ("settled" in parts):
        raise InputError("particles: give exactly one of lattice or settled")
    if "lattice" in parts:
        return None
    settled = _mapping(parts["settled"], "settled", set(SCHEMA["particles"]["settled"]), "particles.")
    count = _vector(settled, "count", "particles.settled.", integer=True)
    if min(count) < 1:
        raise InputError(f"particles.settled.count: counts must be positive, got {list(count)!r}")
    return count, _number(settled, "seed", "particles.settled.", lo=0, integer=True)


def settled_key(cfg) -> dict | None:
    """What settled positions depend on (physics §10): box with its boundary kinds, count, kernel, h_fact, seed."""
    spec = settled_spec(cfg)
    if spec is None:
        return None
    box = _box(cfg)
    names = {kind: name for name, kind in BOUNDARY_KINDS.items()}
    return {"box": {"lo": list(box.lo), "hi": list(box.hi), "boundary": [names[k] for k in box.boundary]},
            "count": list(spec[0]), "kernel": _kernel(cfg).name, "h_fact": float(_h_fact(cfg)), "seed": spec[1]}


def _positions(cfg, box: Box, physics: Physics, positions) -> np.ndarray:
    spec = settled_spec(cfg)
    if spec is None:
        if positions is not None:
            raise InputError("--particles: the scene puts its particles on a lattice (particles.lattice)")
        nx, ny = _vector(cfg["particles"], "lattice", "particles.", integer=True)
        if nx < 1 or ny < 1:
            raise InputError(f"particles.lattice: counts must be positive, got {[nx, ny]!r}")
        _check_memory(nx * ny, physics)
        return lattice_positions(box, (nx, ny))
    if positions is None:
        raise InputError("particles.settled: needs the settled positions: pass --particles FILE "
                         "(made by: spmrepro settle SCENE.yaml --output FILE)")
    (nx, ny), _ = spec
    _check_memory(nx * ny, physics)
    if np.shape(positions) != (nx * ny, 2):
        raise InputError(f"--particles: {np.shape(positions)[0]} positions, particles.settled.count needs {nx * ny}")
    return np.array(positions, dtype=float)


def _initial_state(cfg, box: Box, physics: Physics, positions=None) -> State:
    x = _positions(cfg, box, physics, positions)
    init = _section(cfg, "initial", SCHEMA["initial"], "")
    rho0 = _number(init, "density", "initial.", 1.0, lo=0, lo_open=True)
    uniform = _gas(init, "initial.", physics, rho0)
    state = particle_state(x, box, rho0, physics.h_fact)
    h0 = float(state.h[0])
    _set_gas(state, slice(None), uniform, physics, rho0)
    for side in ("left", "right"):
        if isinstance(init.get(side), dict) and "density" in init[side]:
            raise InputError(f"initial.{side}.density: not supported: particles have equal masses and one "
                             "spacing, so both sides share initial.density")
    sides = {side: _optional_section(init, side, SIDE_KEYS, "initial.") for side in ("left", "right")}
    x0 = _number(init, "interface", "initial.", 0.0)
    if "interface" in init and sides == {"left": None, "right": None}:
        raise InputError("initial.interface: needs initial.left or initial.right")
    for side, section in sides.items():
        if section is None:
            continue
        rows = state.x[:, 0] < x0 if side == "left" else state.x[:, 0] >= x0
        _set_gas(state, rows, _gas(section, f"initial.{side}.", physics, rho0, base=uniform), physics, rho0)
    disc = _optional_section(init, "pressure_disc", SCHEMA["initial"]["pressure_disc"], "initial.")
    if disc is not None:
        if not physics.eos.adiabatic:
            raise InputError("initial.pressure_disc: needs an adiabatic eos")
        r0 = _number(disc, "radius", "initial.pressure_disc.", lo=0, lo_open=True)
        p_in = _number(disc, "pressure", "initial.pressure_disc.", lo=0, lo_open=True)
        centre = np.array(_vector(disc, "centre", "initial.pressure_disc.", (0.0, 0.0)), dtype=float)
        if not all(lo <= c <= hi for c, lo, hi in zip(centre, box.lo, box.hi)):
            raise InputError(f"initial.pressure_disc.centre: {centre.tolist()} is outside the box "
                             f"[{box.lo[0]:g}, {box.hi[0]:g}] x [{box.lo[1]:g}, {box.hi[1]:g}]")
        inside = ((state.x - centre) ** 2).sum(axis=1) < r0 * r0
        if not inside.any():
            raise InputError(f"initial.pressure_disc.radius: {r0:g} holds no particle (disc at {centre.tolist()})")
        state.u[inside] = p_in / ((physics.eos.gamma - 1.0) * rho0)
    wave = _optional_section(init, "plane_wave", SCHEMA["initial"]["plane_wave"], "initial.")
    if wave is not None:
        amp = _number(wave, "amplitude", "initial.plane_wave.")
        n = np.array(_vector(wave, "wavevector", "initial.plane_wave."), dtype=float)
        if not np.any(n):
            raise InputError("initial.plane_wave.wavevector: must not be zero")
        k = 2.0 * math.pi * n / box.length
        phase = state.x @ k
        state.v += amp * np.sin(phase)[:, None] * (k / np.linalg.norm(k))[None, :]
    pulse = _optional_section(init, "pulse", SCHEMA["initial"]["pulse"], "initial.")
    if pulse is not None:
        where = "initial.pulse."
        if ("width_h" in pulse) == ("width" in pulse):
            raise InputError("initial.pulse: give exactly one of width_h (in units of the initial h) or width")
        amp = _number(pulse, "amplitude", where)
        if "width_h" in pulse:
            width = _number(pulse, "width_h", where, lo=0, lo_open=True) * h0
        else:
            width = _number(pulse, "width", where, lo=0, lo_open=True)
        centre = _number(pulse, "centre", where, 0.0)
        state.v[:, 0] += amp * np.exp(-(((state.x[:, 0] - centre) / width) ** 2))
    return state


NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]*")


def scene_name(cfg) -> str:
    """The scene's name: one path component (it names results/sim/<name>), so no '/', '..' or leading dot."""
    name = cfg.get("name", "scene")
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
    unknown = sorted(set(cfg) - set(SCHEMA))
    if unknown:
        raise InputError(f"{unknown[0]}: unknown key (scene keys: {', '.join(sorted(SCHEMA))})")
    name = scene_name(cfg)
    run_cfg = _section(cfg, "run", SCHEMA["run"], "")
    stop = _optional_section(run_cfg, "stop_when", SCHEMA["run"]["stop_when"], "run.")
    run = RunSettings(
        t_end=_number(run_cfg, "t_end", "run.", lo=0, lo_open=True),
        max_steps=_number(run_cfg, "max_steps", "run.", 1_000_000, lo=1, integer=True),
        checkpoint_every=_number(run_cfg, "checkpoint_every", "run.", 100, lo=1, integer=True),
        snapshot_every=None if run_cfg.get("snapshot_every") is None else _number(
            run_cfg, "snapshot_every", "run.", lo=1, integer=True),
        v_max_below=None if stop is None else _number(stop, "v_max_below", "run.stop_when.", lo=0, lo_open=True),
        stop_after=0.0 if stop is None else _number(stop, "after", "run.stop_when.", 0.0, lo=0.0),
    )
    physics = _physics(cfg, run_cfg)
    box = _box(cfg)
    state = _initial_state(cfg, box, physics, positions)
    return Scene(name, box, state, physics, run, cfg)


def load_scene(path, overrides=(), positions=None) -> Scene:
    """The scene in `path` with `--set` overrides applied (see `apply_overrides`)."""
    return build_scene(apply_overrides(read_scene_yaml(path), overrides), positions)
