"""The 2D SPMHD particle engine: state, neighbours, density, pair forces, Riemann solver,
effects, leapfrog integration, scene configs and the `simulate` command."""
