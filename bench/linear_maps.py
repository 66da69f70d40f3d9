"""Benchmark: one 201 x 201 (kx, ky) dispersion map, both modes with eigenvectors, per kernel.

Prints a table (median of 5 runs after a warm-up) and how the time scales with the summation radius
(number of lattice offsets) and with the grid size. Run: .venv/bin/python bench/linear_maps.py
Results are also written to bench/results/linear_maps.json.
"""
from __future__ import annotations

import json
import os
import pathlib
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from spmrepro.kernels import PAPER_KERNELS, KERNELS  # noqa: E402
from spmrepro.linear import dispersion, kernel_on_lattice  # noqa: E402

REPEATS = 5


def median_seconds(fn):
    fn()
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def map_time(kernel, h, n):
    axis = np.linspace(-1, 1, n)
    return median_seconds(lambda: dispersion(kernel, h, 0.1, 1.0, axis, axis, grid=True))


def main():
    rows = []
    print(f"201x201 map, both modes + eigenvectors, h = 1.2 dx, median of {REPEATS} (threads: OMP=1)")
    print(f"{'kernel':20s} {'offsets':>8s} {'seconds':>9s} {'vs 0.05 s target':>17s}")
    for kernel in KERNELS:
        n_off = kernel_on_lattice(kernel, 1.2).offsets.size
        t = map_time(kernel, 1.2, 201)
        rows.append({"kernel": kernel, "h_over_dx": 1.2, "grid": 201, "offsets_per_axis": n_off, "seconds": t})
        print(f"{kernel:20s} {n_off:8d} {t:9.4f} {t / 0.05:16.2f}x")
    print("\nscaling with summation radius (gaussian, 201x201): h/dx -> offsets per axis, seconds")
    radius = []
    for h in (1.0, 1.2, 2.0, 3.0, 4.0):
        n_off = kernel_on_lattice("gaussian", h).offsets.size
        t = map_time("gaussian", h, 201)
        radius.append({"h_over_dx": h, "offsets_per_axis": n_off, "seconds": t})
        print(f"  h={h:3.1f}  {n_off:4d}  {t:.4f}")
    print("\nscaling with grid size (gaussian, h = 1.2 dx): points per axis, seconds, seconds per point")
    grid = []
    for n in (51, 101, 201, 401, 801):
        t = map_time("gaussian", 1.2, n)
        grid.append({"grid": n, "seconds": t})
        print(f"  {n:4d}  {t:.4f}  {t / n**2 * 1e6:.2f} us")
    out = pathlib.Path(__file__).with_name("results") / "linear_maps.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps({"maps": rows, "radius_scaling": radius, "grid_scaling": grid}, indent=1))


if __name__ == "__main__":
    main()
