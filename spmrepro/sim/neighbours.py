"""Ghost images and the cell-list neighbour search (physics §9).

Boundaries are realised by ghost particles appended after the N real ones:
  periodic axis -> shifted copies (every image within the search width, so a box thinner than the
                   kernel support, e.g. a strip a few rows high, is handled exactly);
  wall axis     -> mirror images about the wall (physics §9, [NDS] ibound=2); the pair table reverses their
                   normal velocity, tangential B and psi (pairloop.pack).
Corner ghosts are the products of both. Ghosts carry the parent's properties, so the pair loops see a
plain set of positions and never apply a minimum image.

The neighbour list has one row per real particle a: nbr[start[a] : start[a] + count[a]] are indices
into the extended (real + ghost) arrays, chosen with the gather-and-scatter criterion
r < R max(hs_a, hs_b) (R = kernel support in units of h, hs = search smoothing length >= h), so every
pair sum is symmetric. A row is found by scan_row, called by the one pass of density.DensitySolve
that solves each particle's density from its row as soon as the row is scanned (fill_rows lays the
rows out and repeats the pass when one outgrows its room). The rows lie end to end in one flat array,
each with room for its own count at the last build plus a few slots (start[a + 1] - start[a]), not
padded to the longest row: in the blast wave the longest row grows to a multiple of the mean (the
particles beside the shock, where h jumps and the gather-and-scatter criterion takes the larger h), so
rows padded to the longest would be mostly padding.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from numba import prange

from .state import PERIODIC, Box

JIT = dict(cache=True, error_model="numpy")
MAX_CELL_SPAN = 4  # cells are at least 1/4 of the largest interaction radius
ROW_SLACK = 4  # spare slots per row beyond its count at the last layout (and count // ROW_SLACK_FRACTION)
ROW_SLACK_FRACTION = 8
GHOST_CHUNKS = 64  # blocks of consecutive particles whose images are found in parallel


@numba.njit(**JIT)
def _axis_images(xa, lo, hi, kind, width, out_c, out_flip):
    """Images of one coordinate along one axis: returns the count; out_c[0] is the particle itself."""
    out_c[0] = xa
    out_flip[0] = 0
    k = 1
    if kind == PERIODIC:
        length = hi - lo
        reach = int(math.ceil(width / length))
        for shift in range(-reach, reach + 1):
            if shift == 0:
                continue
            c = xa + shift * length
            if lo - width <= c < hi + width:
                out_c[k] = c
                out_flip[k] = 0
                k += 1
    else:
        if xa - lo < width:
            out_c[k] = 2.0 * lo - xa
            out_flip[k] = 1
            k += 1
        if hi - xa < width:
            out_c[k] = 2.0 * hi - xa
            out_flip[k] = 1
            k += 1
    return k


class Ghosts(NamedTuple):
    """Ghost images: parent index (G,), position (G,2), mirror flags per axis (G,2) int8."""

    parent: np.ndarray
    x: np.ndarray
    flip: np.ndarray


class Axes(NamedTuple):
    """The box's axes as _ghosts reads them: lower and upper bounds (2,) and boundary kinds (2,) int64."""

    lo: np.ndarray
    hi: np.ndarray
    kinds: np.ndarray


@numba.njit(parallel=True, **JIT)
def _ghosts(x, axes, width, chunk_first, out):
    """The images within `width` of the box `axes` of GHOST_CHUNKS blocks of consecutive particles, in
    parallel, into the Ghosts `out`; returns each block's count.

    Block c writes its images from index chunk_first[c] on, or only counts them if chunk_first[c] < 0
    (make_ghosts counts first, then fills). The images follow their particle's index, so the ghosts come
    in the same order on any number of threads."""
    lo, hi, kinds = axes.lo, axes.hi, axes.kinds
    parent, gx, flip = out.parent, out.x, out.flip
    n = x.shape[0]
    maxk = 3
    for axis in range(2):
        if kinds[axis] == PERIODIC:
            maxk = max(maxk, 2 * int(math.ceil(width / (hi[axis] - lo[axis]))) + 1)
    counts = np.zeros(GHOST_CHUNKS, dtype=np.int64)
    for c in prange(GHOST_CHUNKS):
        cx = np.empty(maxk)
        fx = np.empty(maxk, dtype=np.int8)
        cy = np.empty(maxk)
        fy = np.empty(maxk, dtype=np.int8)
        g = chunk_first[c]
        found = 0
        for a in range(c * n // GHOST_CHUNKS, (c + 1) * n // GHOST_CHUNKS):
            if lo[0] + width <= x[a, 0] < hi[0] - width and lo[1] + width <= x[a, 1] < hi[1] - width:
                continue  # deep inside: no image reaches the box
            kx = _axis_images(x[a, 0], lo[0], hi[0], kinds[0], width, cx, fx)
            ky = _axis_images(x[a, 1], lo[1], hi[1], kinds[1], width, cy, fy)
            for i in range(kx):
                for j in range(ky):
                    if i == 0 and j == 0:
                        continue
                    if g >= 0:
                        parent[g] = a
                        gx[g, 0] = cx[i]
                        gx[g, 1] = cy[j]
                        flip[g, 0] = fx[i]
                        flip[g, 1] = fy[j]
                        g += 1
                    found += 1
        counts[c] = found
    return counts


def make_ghosts(x: np.ndarray, box: Box, width: float) -> Ghosts:
    """Every periodic image and wall mirror of the real particles within `width` of the box."""
    axes = Axes(np.array(box.lo, dtype=float), np.array(box.hi, dtype=float),
                np.array(box.boundary, dtype=np.int64))
    counting = np.full(GHOST_CHUNKS, -1, dtype=np.int64)  # chunk_first < 0: count only
    counts = _ghosts(x, axes, width, counting, _empty_ghosts(0))
    first = np.zeros(GHOST_CHUNKS, dtype=np.int64)
    np.cumsum(counts[:-1], out=first[1:])
    ghosts = _empty_ghosts(int(counts.sum()))
    _ghosts(x, axes, width, first, ghosts)
    return ghosts


def _empty_ghosts(g: int) -> Ghosts:
    return Ghosts(np.empty(g, dtype=np.int64), np.empty((g, 2)), np.empty((g, 2), dtype=np.int8))


@numba.njit(**JIT)
def _cell_sort(x, lo, cell, ncx, ncy):
    n = x.shape[0]
    cid = np.empty(n, dtype=np.int64)
    counts = np.zeros(ncx * ncy + 1, dtype=np.int64)
    for i in range(n):
        ix = min(max(int((x[i, 0] - lo[0]) / cell), 0), ncx - 1)
        iy = min(max(int((x[i, 1] - lo[1]) / cell), 0), ncy - 1)
        cid[i] = ix * ncy + iy
        counts[cid[i] + 1] += 1
    start = np.cumsum(counts)
    fill = start[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[fill[cid[i]]] = i
        fill[cid[i]] += 1
    return start, order


@numba.njit(**JIT)
def _cell_hmax(hs, order, start):
    """Largest search length in each cell."""
    out = np.zeros(start.size - 1)
    for cc in range(start.size - 1):
        for p in range(start[cc], start[cc + 1]):
            out[cc] = max(out[cc], hs[order[p]])
    return out


@numba.njit(inline="always")
def _gap(xa, c, lo, cell, nc):
    """Distance from coordinate xa to cell c along one axis (the last cell is open-ended)."""
    left = lo + c * cell
    if xa < left:
        return left - xa
    if c < nc - 1 and xa > left + cell:
        return xa - left - cell
    return 0.0


@numba.njit(parallel=True, **JIT)
def _cell_points(x, hs, radius, order):
    """In cell order, one row per particle: position and reach radius * hs (radius * max(hs_a, hs_b) is
    max(radius * hs_a, radius * hs_b) exactly: rounding is monotonic)."""
    pts = np.empty((order.size, 3))
    for p in prange(order.size):
        pts[p, 0] = x[order[p], 0]
        pts[p, 1] = x[order[p], 1]
        pts[p, 2] = radius * hs[order[p]]
    return pts


class Cells(NamedTuple):
    """The cell list of the extended particles, as scan_row reads it: positions x (N_ext, 2) and search
    lengths hs (N_ext,), pairs within radius * max(hs_a, hs_b); cells of side `cell` from `lo`, ncx x ncy of
    them (cell jx * ncy + jy); particles order[start[c] : start[c + 1]] in cell c, in index order; hmax[c]
    their largest search length, hs_max the largest of all; pts their positions and reaches in that order."""

    x: np.ndarray
    hs: np.ndarray
    radius: float
    lo: np.ndarray
    cell: float
    ncx: int
    ncy: int
    start: np.ndarray
    order: np.ndarray
    hmax: np.ndarray
    hs_max: float
    pts: np.ndarray


def cell_list(x_ext: np.ndarray, hs_ext: np.ndarray, radius: float) -> Cells:
    # per column: numpy's axis-0 reduction of an (N, 2) array is slower than two column reductions
    lo = np.array([x_ext[:, 0].min(), x_ext[:, 1].min()])
    span = np.array([x_ext[:, 0].max(), x_ext[:, 1].max()]) - lo
    cell = radius * max(float(hs_ext.min()), float(hs_ext.max()) / MAX_CELL_SPAN)
    ncx = max(1, int(span[0] / cell))
    ncy = max(1, int(span[1] / cell))
    start, order = _cell_sort(x_ext, lo, cell, ncx, ncy)
    hmax = _cell_hmax(hs_ext, order, start)
    return Cells(x_ext, hs_ext, radius, lo, cell, ncx, ncy, start, order, hmax, float(hmax.max()),
                 _cell_points(x_ext, hs_ext, radius, order))


@numba.njit(**JIT)
def scan_row(cells, a, rows, d2):
    """The neighbours b of real particle a, |x_a - x_b| < radius * max(hs_a, hs_b), into its row of `rows`
    (a NeighbourList), nbr[start[a] : start[a + 1]], and their squared distances into d2, in cell order, as
    many as fit; returns the number of all hits (more than the row's room: the row did not fit, and the
    caller lays the rows out again and scans once more).

    Only the cells a pair could reach are scanned: a cell within radius * max(hs_a, largest hs in the cell)
    of a, so cells may be smaller than the largest interaction radius (compressed regions stay cheap).
    """
    lo, cell, ncx, ncy, radius = cells.lo, cells.cell, cells.ncx, cells.ncy, cells.radius
    pts, order = cells.pts, cells.order
    row = rows.start[a]
    cap = rows.start[a + 1] - row
    nbr = rows.nbr
    xa = cells.x[a, 0]
    ya = cells.x[a, 1]
    hsa = cells.hs[a]
    rha = radius * hsa
    ix = min(max(int((xa - lo[0]) / cell), 0), ncx - 1)
    iy = min(max(int((ya - lo[1]) / cell), 0), ncy - 1)
    span = int(math.ceil(radius * max(hsa, cells.hs_max) / cell))
    c = 0
    for jx in range(max(ix - span, 0), min(ix + span + 1, ncx)):
        gx = _gap(xa, jx, lo[0], cell, ncx)
        for jy in range(max(iy - span, 0), min(iy + span + 1, ncy)):
            cc = jx * ncy + jy
            reach = radius * max(hsa, cells.hmax[cc])
            gy = _gap(ya, jy, lo[1], cell, ncy)
            if gx * gx + gy * gy >= reach * reach:
                continue
            for p in range(cells.start[cc], cells.start[cc + 1]):
                dx = xa - pts[p, 0]
                dy = ya - pts[p, 1]
                reach = max(rha, pts[p, 2])
                r2 = dx * dx + dy * dy
                if r2 < reach * reach and order[p] != a:
                    if c < cap:
                        nbr[row + c] = order[p]
                        d2[c] = r2
                    c += 1
    return c


class NeighbourList(NamedTuple):
    """Neighbours of the real particles over the extended arrays: row a is
    nbr[start[a] : start[a] + count[a]], with room for start[a + 1] - start[a]; start (N + 1,) int64,
    count (N,) int64, nbr flat int32."""

    start: np.ndarray
    count: np.ndarray
    nbr: np.ndarray

    @property
    def mean_count(self) -> float:
        return float(self.count.mean()) if self.count.size else 0.0

    def row(self, a: int) -> np.ndarray:
        return self.nbr[self.start[a]:self.start[a] + self.count[a]]


def row_room(counts: np.ndarray) -> np.ndarray:
    """Slots a freshly laid-out row gets: its count plus ROW_SLACK + count // ROW_SLACK_FRACTION."""
    return counts + ROW_SLACK + counts // ROW_SLACK_FRACTION


def row_layout(counts: np.ndarray) -> np.ndarray:
    """start (N + 1,) of rows laid end to end, each with row_room(count) slots."""
    start = np.zeros(counts.size + 1, dtype=np.int64)
    np.cumsum(row_room(counts), out=start[1:])
    return start


def fill_rows(x_ext: np.ndarray, hs_ext: np.ndarray, n_real: int, radius: float, previous: NeighbourList | None,
              scan) -> NeighbourList:
    """The rows of all b != a with |x_a - x_b| < radius * max(hs_a, hs_b), for the first n_real particles.

    scan(cells, rows) is one pass over the particles that calls scan_row into the rows
    nbr[start[a] : start[a + 1]] and sets count[a] (density.DensitySolve, which solves each particle's
    density from its row as soon as it is found). The pass goes into the rows of `previous`
    (the last list: its layout and buffer are reused, so a step neither allocates nor page-faults a new
    list). If a row has outgrown its room, or the rows hold far more room than the counts need, the rows
    are laid out again from the new counts and the pass is repeated; a first call runs once into empty
    rows to count.
    """
    cells = cell_list(x_ext, hs_ext, radius)
    if previous is not None and previous.count.size == n_real:
        row_start, counts, buf = previous.start, previous.count, previous.nbr
    else:
        row_start = np.zeros(n_real + 1, dtype=np.int64)
        counts, buf = np.empty(n_real, dtype=np.int64), np.empty(0, dtype=np.int32)
    previous = None
    while True:
        scan(cells, NeighbourList(row_start, counts, buf))
        fits = bool((counts <= np.diff(row_start)).all())
        needed = int(row_room(counts).sum())
        if fits and row_start[-1] <= needed + needed // 4:
            return NeighbourList(row_start, counts, buf)
        # laid out again from the new counts and rescanned; the old rows are released before the new ones
        # are allocated (the caller hands the last list over)
        row_start, buf = row_layout(counts), None
        buf = np.empty(int(row_start[-1]), dtype=np.int32)
