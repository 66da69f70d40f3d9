"""Benchmark: one 201 x 201 map of every mode on a plane of k-space, per lattice and kernel (one thread).

The 2D lattices' map is their (kx, ky) plane over [-1, 1]^2 pi/dx; the 3D lattices' map is the plane kz = 0
over the same square. Prints the median of 3 runs after a warm-up and the number of lattice vectors the sums
run over (both signs). Run: .venv/bin/python bench/lattice_maps.py
"""
from __future__ import annotations

import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from spmrepro.linear import LATTICES, lattice_dispersion  # noqa: E402
from spmrepro.linear.bravais import kernel_on_bravais  # noqa: E402

REPEATS = 3
KERNELS = ("gaussian", "truncated-gaussian", "cubic", "quintic")


def plane(dim, n=201):
    axis = np.linspace(-1.0, 1.0, n)
    kx, ky = np.meshgrid(axis, axis, indexing="ij")
    return np.stack([kx, ky] + [np.zeros_like(kx)] * (dim - 2), axis=-1)


def main():
    print(f"201x201 plane, every mode with eigenvectors, h = 1.2 dx, median of {REPEATS} (OMP=1)")
    print(f"{'lattice':10s} {'kernel':20s} {'vectors':>8s} {'seconds':>9s}")
    for name, lattice in LATTICES.items():
        k = plane(lattice.dim)
        for kernel in KERNELS:
            lattice_dispersion(name, kernel, 1.2, 0.1, 0.5, k)
            times = []
            for _ in range(REPEATS):
                start = time.perf_counter()
                lattice_dispersion(name, kernel, 1.2, 0.1, 0.5, k)
                times.append(time.perf_counter() - start)
            vectors = 2 * len(kernel_on_bravais(name, kernel, 1.2).r)
            print(f"{name:10s} {kernel:20s} {vectors:8d} {statistics.median(times):9.3f}")


if __name__ == "__main__":
    main()
