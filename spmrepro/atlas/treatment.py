"""The dissipation treatments the atlas compares, by the label its config, run ids, probe files and table
use (the `stress` choice): each label's scene settings, and a run's label read back from its resolved scene.

  central, artificial, riemann   physics.stress alone (physics §5.3, §6)
  artificial-switch              the artificial stress with the Morris & Monaghan viscosity switch at its
                                 defaults: physics.stress = artificial, physics.viscosity_switch = {} (§5.4)
"""
from __future__ import annotations

from functools import cache

from ..errors import InputError

TREATMENTS = {   # label: {scene key: its value as `--set` takes it}
    "central": {"physics.stress": "central"},
    "artificial": {"physics.stress": "artificial"},
    "artificial-switch": {"physics.stress": "artificial", "physics.viscosity_switch": "{}"},
    "riemann": {"physics.stress": "riemann"},
}
KEYS = tuple(dict.fromkeys(key for settings in TREATMENTS.values() for key in settings))


def overrides(label: str) -> list[str]:
    """The scene's `--set` assignments of one treatment."""
    return [f"{key}={value}" for key, value in TREATMENTS[label].items()]


@cache
def _resolved() -> tuple[tuple[tuple, str], ...]:
    """(each treatment's values at KEYS, resolved against the scene schema, its label)."""
    from ..experiments.snapshot import Snapshot
    from ..sim.scene import apply_overrides

    resolved = []
    for label in TREATMENTS:
        settings = Snapshot()
        settings.scene = apply_overrides({}, overrides(label))
        resolved.append((tuple(settings.setting(key) for key in KEYS), label))
    return tuple(resolved)


def treatment(scene) -> str:
    """The label of a run from its scene (a Snapshot: `setting` reads the resolved scene): the treatment
    whose settings, resolved against the scene schema, it has at every key of KEYS."""
    found = tuple(scene.setting(key) for key in KEYS)
    for values, label in _resolved():
        if values == found:
            return label
    raise InputError("the run's scene is none of the atlas's treatments ("
                     + ", ".join(f"{key} = {value!r}" for key, value in zip(KEYS, found)) + ")")
