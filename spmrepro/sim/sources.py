"""The files of the package a particle run computes with, and their digest.

ENGINE is every file a run's bits depend on besides its scene: the engine's modules, the pair-loop terms,
the kernels with their tabulated exponential, and the scene schema (its defaults fill every scene).
PAIR_LOOP is the part a generated pair loop compiles (sim/pairloop.py). Both are glob patterns relative to
the package. The resume key of a run directory (run.engine_digest), the names of the generated pair-loop
modules (pairloop.module_path) and the code inputs of the workflow's particle rules (ENGINE_CODE in
workflow/rules/simulate.smk) are taken from them.
"""
from __future__ import annotations

import hashlib
from functools import lru_cache
from pathlib import Path

import numba
import numpy as np

PACKAGE = Path(__file__).resolve().parents[1]
ENGINE = ("sim/*.py", "sim/terms/*.py", "sim/scene.schema.yaml", "kernels.py", "tabulated_exp.py")
PAIR_LOOP = ("sim/pairloop.py", "sim/forces.py", "sim/riemann.py", "sim/terms/*.py", "kernels.py",
             "tabulated_exp.py")


def files(patterns) -> list[str]:
    """The package files matching `patterns`, as sorted paths relative to the package ("sim/engine.py")."""
    return sorted({p.relative_to(PACKAGE).as_posix() for pattern in patterns for p in PACKAGE.glob(pattern)})


@lru_cache(maxsize=None)
def digest(patterns, length: int = 16) -> str:
    """A hex digest of numba's and numpy's versions and of each file of `patterns` (a tuple): its path and its
    bytes. Taken once per process: the source does not change while it runs."""
    h = hashlib.sha256(f"numba {numba.__version__} numpy {np.__version__}".encode())
    for name in files(patterns):
        h.update(name.encode())
        h.update((PACKAGE / name).read_bytes())
    return h.hexdigest()[:length]
