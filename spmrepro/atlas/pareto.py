"""The Pareto front of (cost, error) points: the configurations no other one beats on both."""
from __future__ import annotations

import numpy as np


def pareto_front(cost, error) -> np.ndarray:
    """Indices of the non-dominated points (no other point has cost <= and error <= with one strictly
    smaller), sorted by cost; points with a non-finite cost or error are never on the front."""
    cost, error = np.asarray(cost, dtype=float), np.asarray(error, dtype=float)
    front, best = [], np.inf
    for i in sorted(np.flatnonzero(np.isfinite(cost) & np.isfinite(error)), key=lambda i: (cost[i], error[i])):
        if error[i] < best:
            front.append(int(i))
            best = error[i]
    return np.array(front, dtype=int)
