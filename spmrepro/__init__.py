"""spmrepro: reproduction of Iwasaki, "Minimizing Dispersive Errors in SPMHD for Strongly Magnetized Medium"."""

__version__ = "0.1.0"
