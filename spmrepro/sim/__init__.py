"""The 2D SPMHD particle engine (issue 4): state, neighbours, density, pair forces, Riemann solver,
effects, leapfrog integration, scene configs and the `simulate` command."""
