"""Linear analysis of SPMHD on a 2D square lattice (paper §3, §4, §6.2), and on any Bravais lattice in 2D or 3D
(`bravais`, `general`)."""
from .dispersion import (FORMULATIONS, H_MODES, XI_FORMS, Dispersion, Mode, alfven_speed_squared, dispersion,
                         exact_phase_velocities, stress_matrix, xi_min)
from .bravais import LATTICE_NORMS, LATTICES, Lattice, bravais_sums, get_lattice, make_lattice
from .general import LatticeDispersion, field_direction, lattice_dispersion, lattice_matrix
from .lattice import NORMS, GradHSums, LatticeSums, grad_h_sums, kernel_on_lattice, lattice_sums, mass_over_density

__all__ = [
    "FORMULATIONS", "H_MODES", "LATTICES", "LATTICE_NORMS", "NORMS", "XI_FORMS", "Dispersion", "GradHSums",
    "Lattice", "LatticeDispersion", "LatticeSums", "Mode", "bravais_sums", "field_direction", "get_lattice",
    "lattice_dispersion", "lattice_matrix", "make_lattice",
    "alfven_speed_squared", "dispersion", "exact_phase_velocities", "grad_h_sums", "kernel_on_lattice",
    "lattice_sums", "mass_over_density", "stress_matrix", "xi_min",
]
