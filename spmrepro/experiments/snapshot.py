"""Reading a run's final snapshot (spmrepro.sim.run writes it) for the experiment analyses."""
from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np
import yaml

from ..errors import InputError

FIELDS = ("x", "v", "B", "rho", "P", "u", "psi", "h", "m", "div_B_error")
OPTIONAL = ("alpha",)  # written only by the runs whose physics has it


class Snapshot(dict):
    """Final particle arrays of one run (B in Gaussian units) with `.t`, `.scene` (the scene the run stored:
    the resolved one) and `.path`; `.digest`: the run's config digest as stored (None: computed from `.scene`);
    `.history`: the run's per-step diagnostics by name (`t`, `momentum_x`, ...: spmrepro.sim.run's history_*
    arrays; empty for a snapshot without them)."""

    t: float
    steps: int
    scene: dict
    path: str
    digest: str | None = None
    history: dict = {}

    def setting(self, dotted: str, default=None):
        """The resolved scene's value at a dotted key path (`physics.xi`): the scene's own or the schema's
        default (spmrepro/sim/scene.schema.yaml); `default` only where the schema has none either."""
        from ..sim.scene import fill_defaults

        node = fill_defaults(self.scene)
        for part in dotted.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node

    @property
    def box(self):
        """The run's Box, as the engine reads it from the resolved scene (spmrepro.sim.scene)."""
        from ..sim.scene import _box, fill_defaults

        return _box(fill_defaults(self.scene))

    @property
    def xi(self) -> float:
        return float(self.setting("physics.xi"))

    @property
    def kernel(self) -> str:
        return str(self.setting("kernel"))

    @property
    def beta(self) -> float | None:
        """The scene's plasma beta (magnetic_field.beta), if it states one."""
        beta = self.setting("initial.magnetic_field.beta")
        return None if beta is None else float(beta)

    def describe(self) -> dict:
        """The parameters a figure or claim labels this run with; `digest` identifies its scene config but for
        `run`, and `t_end` is the configured end (a run may stop earlier: `t`)."""
        from ..sim.run import config_digest

        t_end = self.setting("run.t_end")
        return {"path": self.path, "digest": self.digest or config_digest(self.scene), "t": self.t,
                "steps": self.steps, "t_end": None if t_end is None else float(t_end), "xi": self.xi,
                "kernel": self.kernel, "beta": self.beta, "xi_form": str(self.setting("physics.xi_form")),
                "variable_h": bool(self.setting("variable_h")),
                "density_tolerance": float(self.setting("physics.density_tolerance")),
                "particles": int(self["m"].size), "stress": str(self.setting("physics.stress"))}


def load_snapshot(path) -> Snapshot:
    """Read `snapshot.npz`; a missing or foreign file is a one-line InputError."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"snapshot: file not found: {path}")
    try:
        with np.load(path, allow_pickle=False) as data:
            snap = Snapshot({k: data[k] for k in FIELDS + tuple(k for k in OPTIONAL if k in data.files)})
            snap.t = float(data["t"])
            snap.steps = int(data["step"])
            snap.scene = yaml.safe_load(str(data["scene"]))
            if "config_digest" in data.files:
                snap.digest = str(data["config_digest"])
            snap.history = {k[len("history_"):]: data[k] for k in data.files if k.startswith("history_")}
    except (KeyError, ValueError, OSError, zipfile.BadZipFile, yaml.YAMLError) as err:
        raise InputError(f"snapshot: {path} is not a spmrepro snapshot ({err})") from None
    snap.path = str(path)
    return snap


def resolution(snap) -> dict:
    """The run's resolution: `mean_spacing` sqrt(box area / particles) and `settled_count`, the scene's
    particles.settled.count (None for other particle layouts)."""
    lo, hi = snap.setting("box.lo"), snap.setting("box.hi")
    area = (float(hi[0]) - float(lo[0])) * (float(hi[1]) - float(lo[1]))
    count = snap.setting("particles.settled.count")
    return {"mean_spacing": float(np.sqrt(area / snap["m"].size)),
            "settled_count": None if count is None else [int(n) for n in count]}


def momentum_injected(snap, speed: float) -> dict:
    """The momentum the run gained since t = 0, |p(t) - p(0)| of the history's total momentum, in units of
    M `speed` (M the total mass): at the end and its largest over the run, for p and for its y component alone.
    NaN without a history."""
    h = snap.history
    if "momentum_x" not in h:
        nan = float("nan")
        return {"momentum_final": nan, "momentum_max": nan, "momentum_y_final": nan, "momentum_y_max": nan}
    scale = float(snap["m"].sum()) * speed
    dx, dy = (np.asarray(h[f"momentum_{c}"], float) - float(h[f"momentum_{c}"][0]) for c in "xy")
    dp = np.hypot(dx, dy)
    return {"momentum_final": float(dp[-1] / scale), "momentum_max": float(dp.max() / scale),
            "momentum_y_final": float(abs(dy[-1]) / scale), "momentum_y_max": float(np.abs(dy).max() / scale)}


def pad_rows(rows) -> np.ndarray:
    """Per-run particle arrays of different lengths as one (runs, max length) array, NaN-padded."""
    n = max(len(r) for r in rows)
    return np.array([np.pad(np.asarray(r, float), (0, n - len(r)), constant_values=np.nan) for r in rows])


def measures_array(measures: dict) -> np.ndarray:
    """Measures (a JSON-able dict) as the 0-d string array a figure-data file stores."""
    return np.array(json.dumps(measures, sort_keys=True))


def read_measures(data) -> dict:
    return json.loads(str(data["measures"]))
