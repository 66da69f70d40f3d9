"""Small scenes for the stress suite (a shared 2-core machine: every simulation case is a few seconds)."""
import copy

import yaml

TINY = {
    "name": "tiny-box",
    "kernel": "truncated-gaussian",
    "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["periodic", "periodic"]},
    "particles": {"lattice": [12, 12]},
    "physics": {"eos": {"kind": "adiabatic", "gamma": 1.4}, "stress": "riemann", "xi": 1.0,
                "cleaning": {"sigma": 0.3}},
    "initial": {"density": 1.0, "pressure": 1.0, "magnetic_field": {"beta": 0.5},
                "pressure_disc": {"radius": 0.2, "pressure": 5.0}},
    "run": {"t_end": 1.0, "max_steps": 12, "checkpoint_every": 4},
}


def scene(base=TINY, **changes):
    """A deep copy of `base` with dotted-path changes: scene(physics__xi=0.3) sets physics.xi."""
    out = copy.deepcopy(base)
    for dotted, value in changes.items():
        path = dotted.split("__")
        node = out
        for key in path[:-1]:
            node = node.setdefault(key, {})
        node[path[-1]] = value
    return out


def write(directory, cfg, name="scene.yaml"):
    path = directory / name
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path
