"""Cell-list neighbours against brute force, with strongly varying smoothing lengths (spec §9)."""
import numpy as np
import pytest

from spmrepro.sim.neighbours import find_neighbours, make_ghosts, row_layout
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
        assert set(nl.row(a)) == expected[a]


def test_reused_rows_regrow_and_shrink():
    """A list built into the last list's rows (as every step does): rows that outgrow their room and rows
    left with far more room than they need are laid out again, and every row still matches brute force."""
    rng = np.random.default_rng(11)
    box = Box((0.0, 0.0), (1.0, 1.0), (PERIODIC, PERIODIC))
    n = 300
    x = rng.random((n, 2))
    radius = 3.1
    nl = None
    buffers = []
    for scale in (1.0, 1.6, 1.6, 0.7):  # grow, the same again (rows reused as they are), shrink
        hs = 0.02 * scale * (1.0 + (x[:, 0] > 0.5))
        ghosts = make_ghosts(x, box, radius * hs.max())
        x_ext = np.concatenate([x, ghosts.x])
        hs_ext = np.concatenate([hs, hs[ghosts.parent]])
        nl = find_neighbours(x_ext, hs_ext, n, radius, nl)
        buffers.append(nl.nbr)
        expected = brute_force(x_ext, hs_ext, n, radius)
        assert all(set(nl.row(a)) == expected[a] for a in range(n))
        assert (nl.count <= np.diff(nl.start)).all() and nl.start[-1] == nl.nbr.size
        assert nl.start[-1] <= 1.25 * row_layout(nl.count)[-1]  # never far more room than the counts need
    assert buffers[1] is not buffers[0] and buffers[2] is buffers[1] and buffers[3] is not buffers[2]
