# CI-sized overrides of config/config.yaml: `snakemake --cores 2 --configfile config/quick.yaml`.
# Snakemake merges these keys into the defaults; every job keeps its physics, only grids shrink,
# and every output goes to results/quick/ (git-ignored), never over the committed results/.
results_dir: results/quick
linear:
  angle_xi1: {n_theta: 19}
  angle_xi_half: {n_theta: 19}
  angle_xi1_variable_h: {n_theta: 19}
  angle_xi_half_variable_h: {n_theta: 19}
  map_standard: {n_grid: 40}
  map_morris: {n_grid: 40}
  lines: {n_k: 60, k_min: 0.01}
  beta_scan: {n_beta: 7, n_k: 60, k_min: 0.01}
  beta_scan_variable_h: {n_beta: 7, n_k: 60, k_min: 0.01}
  upstream_variable_h: {n_k: 60, k_min: 0.01}
  stability: {beta: [0.1, 0.01], h_over_dx: [1.2], n_grid: 12}
  stability_variable_h: {beta: [0.1, 0.01], h_over_dx: [1.2], n_grid: 12}
simulate:                 # every experiment's physics, at CI resolution
  isolated_wave: {set: {particles.lattice: [400, 8]}}   # the sweep as config.yaml's: both h modes
  colliding_flows: {set: {particles.settled.count: [280, 5]}}
  hydrostatic: {set: {particles.settled.count: [100, 12], run.t_end: 3.0}}
  blast_wave: {set: {particles.lattice: [64, 64]}}
lattices:                 # the lattice findings' code path at CI size
  kernels: [truncated-gaussian, quintic]
  h_over_dx: [1.2]
  beta: [0.1]
  n_zone: [12, 6]
  n_theta: 18
  n_phi: 4
  maps: {n_grid: 30, n_k: 40}
accuracy_cost:            # the atlas's code path at CI size
  linear: {kernels: [cubic, quintic], h_over_dx: [1.2], n_k: 12, n_theta: 18}
  probe: {kernels: [cubic, quintic], h_over_dx: [1.2], stress: [central], lattice: 16, steps: 3, repeats: 1}
  pulse:
    columns: [25, 50, 100]
    configurations:
      - {kernel: [quintic], h_over_dx: [1.2], xi: [0.5], stress: [central], beta: [0.1]}
  density_tolerance: {tolerances: [1.0e-2, 1.0e-4, 1.0e-6], kernel: quintic, columns: 50}
  report:
    comparisons:
      - {beta: 0.01, xi: 1.0, base: [cubic, 1.2], other: [quintic, 1.2]}
convergence:              # the study's code path at CI size: three tiny resolutions, one run each
  colliding_flows: {counts: [[140, 3], [168, 3], [224, 4]], sweep: {xi: [1.0], beta: [0.1]}}
  hydrostatic: {counts: [[25, 3], [38, 5], [50, 6]], sweep: {xi: [1.0], beta: [0.1]}}
density_tolerance:        # the study's code path at CI size: three tolerances, one run each
  isolated_wave: {tolerances: [1.0e-2, 1.0e-3, 1.0e-4], sweep: {xi: [0.5], kernel: [cubic], variable_h: [true]}}
  colliding_flows: {tolerances: [1.0e-2, 1.0e-3, 1.0e-4], sweep: {xi: [1.0], beta: [0.1]}}
  hydrostatic: {tolerances: [1.0e-2, 1.0e-3, 1.0e-4], sweep: {xi: [1.0], beta: [0.1]}}
