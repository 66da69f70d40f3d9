"""Small scenes for the stress suite (a shared 2-core machine: every simulation case is a few seconds)."""
import copy

import yaml

from test_sim_cli import SCENE as TINY  # tests/ is on sys.path: the tiny 12^2 adiabatic blast of the CLI tests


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
