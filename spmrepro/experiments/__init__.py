"""The paper's particle experiments (§5.1-5.3, §6.1): exact solutions and the measures taken from runs.

One module per experiment; each turns the snapshots of its runs into one figure-data file
(`reduce(snapshots) -> (spec, arrays, measures)`) that the figure and the claims table read:

  isolated_wave     §5.1, Fig 8:  pulse against the d'Alembert split (physics §11.1)
  colliding_flows   §5.2, Fig 9:  per-particle density against the isothermal two-shock solution (physics §11.2)
  hydrostatic       §5.3, Fig 10: density against rho_c sech^2 x and the residual (physics §11.3)
  blast_wave        §6.1, Fig 11: SPH-interpolated density map, symmetry, div B, particle disorder (physics §11.4)
"""
from __future__ import annotations

import importlib

EXPERIMENTS = ("isolated_wave", "colliding_flows", "hydrostatic", "blast_wave")


def experiment_module(name: str):
    """The module of experiment `name` (one of EXPERIMENTS, dashes allowed)."""
    from ..errors import InputError

    key = name.replace("-", "_")
    if key not in EXPERIMENTS:
        raise InputError(f"experiment: {name!r} is not one of {', '.join(EXPERIMENTS)}")
    return importlib.import_module(f"{__name__}.{key}")
