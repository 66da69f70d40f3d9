"""Cell-list neighbours against brute force, with strongly varying smoothing lengths (spec §9)."""
import numpy as np
import pytest

from spmrepro.sim.neighbours import find_neighbours, make_ghosts
from spmrepro.sim.state import PERIODIC, WALL, Box


def brute_force(x, hs, n_real, radius):
    d2 = ((x[:n_real, None, :] - x[None, :, :]) ** 2).sum(axis=2)
    reach = radius * np.maximum(hs[:n_real, None], hs[None, :])
    hits = d2 < reach ** 2
    hits[np.arange(n_real), np.arange(n_real)] = False
    return [set(np.flatnonzero(row)) for row in hits]


@pytest.mark.parametrize("contrast", [1.0, 4.0, 20.0])
@pytest.mark.parametrize("boundary", [(PERIODIC, PERIODIC), (WALL, PERIODIC)])
def test_cell_list_matches_brute_force(contrast, boundary):
    rng = np.random.default_rng(7)
    box = Box((0.0, 0.0), (1.0, 0.6), boundary)
    n = 400
    x = rng.random((n, 2)) * [1.0, 0.6]
    hs = 0.02 * (1.0 + (contrast - 1.0) * (x[:, 0] > 0.5) * rng.random(n))  # h varies by up to `contrast`
    radius = 3.1
    ghosts = make_ghosts(x, box, radius * hs.max())
    x_ext = np.concatenate([x, ghosts.x])
    hs_ext = np.concatenate([hs, hs[ghosts.parent]])
    nl = find_neighbours(x_ext, hs_ext, n, radius)
    expected = brute_force(x_ext, hs_ext, n, radius)
    for a in range(n):
        assert set(nl.nbr[a, :nl.count[a]]) == expected[a]
