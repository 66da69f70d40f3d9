"""Figures: one small module per paper figure, each a `plot(scans) -> matplotlib Figure`.

Figures read data files (`spmrepro.linear.scans.load_scan`) only; they never call the solver or run the engine.
Figs 8-11 read the figure data of `spmrepro pipeline analyse` (spmrepro.experiments).
"""
from __future__ import annotations

import importlib

FIGURES = (1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12)


def figure_module(number: int):
    """The module that draws paper figure `number`."""
    return importlib.import_module(f"{__name__}.fig{number:02d}")
