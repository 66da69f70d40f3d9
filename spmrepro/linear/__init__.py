"""Linear analysis of SPMHD on a 2D square lattice (paper §3, §4, §6.2)."""
from .dispersion import (FORMULATIONS, Dispersion, Mode, alfven_speed_squared, dispersion,
                         exact_phase_velocities, stress_matrix, xi_min)
from .lattice import NORMS, LatticeSums, kernel_on_lattice, lattice_sums, mass_over_density

__all__ = [
    "FORMULATIONS", "NORMS", "Dispersion", "LatticeSums", "Mode", "alfven_speed_squared", "dispersion",
    "exact_phase_velocities", "kernel_on_lattice", "lattice_sums", "mass_over_density", "stress_matrix", "xi_min",
]
