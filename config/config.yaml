# The paper-resolution linear pipeline (default for `snakemake --cores 2`).
# Validated at load time against spmrepro/config.schema.yaml. Wavenumbers in units of pi/dx,
# rho0 = c = 1, beta = 8 pi P0 / B0^2. Each entry is one job -> <results_dir>/data/<name>.npz.
results_dir: results      # the committed full-resolution results
linear:
  angle_xi1:              # Figs 1 (fast) and 2 (slow): |k| = 1e-3 pi/dx, xi = 1 (sec 4.1)
    kind: angle
    kernels: [gaussian, truncated-gaussian, cubic, quintic]
    panels:               # (beta, h) = (0.1, dx), (0.01, dx), (0.1, 1.2 dx), (0.01, 1.2 dx)
      - {beta: 0.1, h_over_dx: 1.0}
      - {beta: 0.01, h_over_dx: 1.0}
      - {beta: 0.1, h_over_dx: 1.2}
      - {beta: 0.01, h_over_dx: 1.2}
    xi: 1.0
    k: 1.0e-3
    n_theta: 181
  angle_xi1_variable_h:   # Figs 1-2's dashed curves: as angle_xi1 with the grad-h (variable h) dispersion relation
    kind: angle
    kernels: [gaussian, truncated-gaussian, cubic, quintic]
    panels:
      - {beta: 0.1, h_over_dx: 1.0}
      - {beta: 0.01, h_over_dx: 1.0}
      - {beta: 0.1, h_over_dx: 1.2}
      - {beta: 0.01, h_over_dx: 1.2}
    xi: 1.0
    k: 1.0e-3
    n_theta: 181
    h_mode: variable
    xi_form: symmetric    # the engine's (physics.xi_form); the two forms agree at xi = 1
  angle_xi_half:          # Fig 3 (slow), and the fast mode's xi-independence claim of Fig 1
    kind: angle
    kernels: [gaussian, truncated-gaussian, cubic, quintic]
    panels:
      - {beta: 0.1, h_over_dx: 1.0}
      - {beta: 0.01, h_over_dx: 1.0}
      - {beta: 0.1, h_over_dx: 1.2}
      - {beta: 0.01, h_over_dx: 1.2}
    xi: 0.5
    k: 1.0e-3
    n_theta: 181
  angle_xi_half_variable_h:   # Fig 3's dashed curves: as angle_xi_half with variable h
    kind: angle
    kernels: [gaussian, truncated-gaussian, cubic, quintic]
    panels:
      - {beta: 0.1, h_over_dx: 1.0}
      - {beta: 0.01, h_over_dx: 1.0}
      - {beta: 0.1, h_over_dx: 1.2}
      - {beta: 0.01, h_over_dx: 1.2}
    xi: 0.5
    k: 1.0e-3
    n_theta: 181
    h_mode: variable
    xi_form: symmetric
  map_standard:           # Figs 4 (fast) and 5 (slow): Gaussian, beta = 0.1, h = 1.2 dx
    kind: map
    kernel: gaussian
    h_over_dx: 1.2
    beta: 0.1
    xi: [1.0, 0.5]
    n_grid: 200
  map_morris:             # Fig 12: the Morris formulation (eq 36 has no xi; the value is ignored)
    kind: map
    kernel: gaussian
    h_over_dx: 1.2
    beta: 0.1
    xi: [1.0]
    n_grid: 200
    formulation: morris
  lines:                  # Fig 6: the paper names only the Gaussian; beta and h as in Fig 5 (assumed)
    kind: line
    kernel: gaussian
    h_over_dx: 1.2
    beta: 0.1
    xi: [1.0, 0.5]
    theta: [0.0, 0.05]
    k_min: 0.002
    n_k: 500
  beta_scan:              # Fig 7: Gaussian, xi = 1, theta = 0; h = 1.2 dx assumed as in Figs 4-6
    kind: beta
    kernel: gaussian
    h_over_dx: 1.2
    xi: 1.0
    theta: 0.0
    beta_min: 1.0e-3
    beta_max: 10.0
    n_beta: 41
    k_min: 0.002
    n_k: 500
  beta_scan_variable_h:   # Fig 7's second curve: as beta_scan with variable h (the paper's experiments' h)
    kind: beta
    kernel: gaussian
    h_over_dx: 1.2
    xi: 1.0
    theta: 0.0
    beta_min: 1.0e-3
    beta_max: 10.0
    n_beta: 41
    k_min: 0.002
    n_k: 500
    h_mode: variable
    xi_form: symmetric
  upstream_variable_h:    # the colliding flows' scheme (W_tG, h = 1.2 dx, variable h, xi = 1): the fastest
    kind: beta            # compressible speed along B0 at their two beta, the prediction of the upstream signal (sec 5.2)
    kernel: truncated-gaussian
    h_over_dx: 1.2
    xi: 1.0
    theta: 0.0
    beta_min: 0.01
    beta_max: 0.1
    n_beta: 2
    k_min: 0.002
    n_k: 500
    h_mode: variable
    xi_form: symmetric
  stability:              # eq 26, xi_min = (1 - beta)/2, checked for every kernel
    kind: stability
    kernels: [gaussian, truncated-gaussian, cubic, quintic]
    h_over_dx: [1.0, 1.2]
    beta: [0.1, 0.01, 0.001]
    dxi: 0.01
    n_grid: 50
  stability_variable_h:   # xi_min (eq 26) with variable h, for the claims table's variable-h finding
    kind: stability
    kernels: [gaussian, truncated-gaussian, cubic, quintic]
    h_over_dx: [1.0, 1.2]
    beta: [0.1, 0.01, 0.001]
    dxi: 0.01
    n_grid: 50
    h_mode: variable
    xi_form: symmetric
simulate:                 # the particle experiments (paper §5, §6.1): scene -> runs -> figure data
  isolated_wave:          # Fig 8: pulse on a lattice, beta = 0.1, t = 0.6; constant h (the scene's) and variable h
    scene: config/scenes/isolated-wave.yaml
    sweep: {xi: [1.0, 0.5], kernel: [truncated-gaussian, cubic, quintic], variable_h: [false, true]}
  colliding_flows:        # Fig 9: v_x = +-3.75, settled particles, riemann + cleaning, t = 0.2
    scene: config/scenes/colliding-flows.yaml
    sweep: {xi: [1.0, 0.5], beta: [0.1, 0.01]}
    # the scene file's mean spacing 0.005 (1400 x 25): the convergence study's rule (docs/how-to/convergence.md)
  hydrostatic:            # Fig 10: g_x = -2 tanh x, walls, drag, until max|v| < 1e-3
    scene: config/scenes/hydrostatic.yaml
    sweep: {xi: [1.0, 0.5], beta: [0.1, 0.01]}
    # Each run ends by the paper's rule, max|v| < 1e-3 (the scene's run.stop_when); the scene's run.t_end = 100
    # only caps it (each run's summary.json says which end it reached). The scene file's mean spacing 0.02
    # (200 x 25): the convergence study's rule (docs/how-to/convergence.md)
  blast_wave:             # Fig 11: adiabatic, t = 0.03, the paper's 512^2 (the scene file's lattice)
    scene: config/scenes/blast-wave.yaml
    sweep: {xi: [1.0, 0.5]}
    threads: 1
convergence:              # the runs above at several resolutions: `snakemake --cores 2 convergence`, not part of `all`
  colliding_flows:        # particles.settled.count of each: mean spacing 0.025, 0.0125, 0.0083, 0.005 (the default above)
    counts: [[280, 5], [560, 10], [840, 15], [1400, 25]]
  hydrostatic:            # mean spacing 0.08, 0.04, 0.028, 0.02 (the default above)
    counts: [[50, 6], [100, 12], [140, 18], [200, 25]]
lattices:                 # beyond the square lattice: docs/explanation/lattices.md, results/lattices.md
  lattices:               # each lattice with its B0 directions: along a lattice axis / bond, and off it
    square: [[1, 0], [1, 1]]
    hexagonal: [[1, 0], [1, 1]]
    sc: [[1, 0, 0], [1, 1, 1]]
    bcc: [[1, 0, 0], [1, 1, 1]]
    fcc: [[1, 0, 0], [1, 1, 1]]
  kernels: [gaussian, truncated-gaussian, cubic, quintic, wendland-c2, wendland-c4]
  h_over_dx: [1.0, 1.2, 1.5]
  beta: [0.1, 0.01]
  n_xi: 13                # xi = j/12: no node on (1 - beta)/2 = 0.45 or 0.495, where T0 b = 0 (docs)
  n_zone: [36, 12]        # 36^2 and 12^3 points of the reciprocal cell
  k_long: 1.0e-3          # as accuracy_cost.linear
  n_theta: 86             # every degree of [0, theta_max]
  n_phi: 12               # 3D: every 30 degrees about B0
  theta_max: 85.0
  xi_step: 0.1
  maps:                   # the Fig 5, 6 analogues at Fig 5's parameters
    lattices: [square, hexagonal, sc, bcc, fcc]
    kernel: gaussian
    h_over_dx: 1.2
    beta: 0.1
    xi: [1.0, 0.5]
    n_grid: 200
    theta: [0.0, 0.05]
    k_min: 0.002
    n_k: 400
density_tolerance:        # the variable-h runs above at several h-iteration tolerances: `snakemake --cores 2 density_tolerance`, not part of `all`
  isolated_wave:          # Fig 8's variable-h runs (with constant h the iteration does not run); to 1e-8, one beyond the
    tolerances: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8]   # scene's 1e-7: the xi = 1 fronts move until 1e-7
    sweep: {xi: [1.0, 0.5], kernel: [truncated-gaussian, cubic, quintic], variable_h: [true]}
  colliding_flows:       # to 1e-7, one beyond the default physics.density_tolerance 1e-6
    tolerances: [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]
  hydrostatic:
    tolerances: [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]
accuracy_cost:            # the accuracy-cost atlas: `snakemake --cores 2 accuracy_cost`, not part of `all`
  linear:                 # worst |c_num/c_exact - 1| over theta, long wavelengths and |k| dx/pi <= each band
    kernels: [gaussian, truncated-gaussian, cubic, quintic, wendland-c2, wendland-c4]
    h_over_dx: [1.0, 1.2, 1.5]
    xi: [1.0, 0.5]
    beta: [0.1, 0.01]
    k_long: 1.0e-3
    bands: [0.05, 0.25, 0.5]   # wavelengths >= 40, 8 and 4 dx
    n_k: 60
    n_theta: 86           # every degree of [0, theta_max]
    theta_max: 85.0       # degrees; at 90 the exact slow speed vanishes (spmrepro/atlas/linear.py)
  probe:                  # the engine's seconds per particle-step per (kernel, h, stress), 32^2 periodic lattice
    scene: config/scenes/isolated-wave.yaml
    kernels: [gaussian, truncated-gaussian, cubic, quintic, wendland-c2, wendland-c4]
    h_over_dx: [1.0, 1.2, 1.5]
    stress: [central, artificial, artificial-switch, riemann]   # artificial-switch: artificial + physics.viscosity_switch
    lattice: 32
    steps: 10
    repeats: 5
  pulse:                  # fixed-width pulse w = 0.1 on [-1, 1] x 8 rows, t = 0.4 (the slow mode along B0)
    scene: config/scenes/isolated-wave.yaml
    amplitude: 1.0e-4     # small: at A = 0.01 the nonlinear speed c + v shifts the peak by ~A t/2, an E floor of ~0.3 %
    width: 0.1
    half_length: 1.0
    rows: 8
    t_end: 0.4
    step_cap: 3.0         # a run past 3x the steps of a stable one has blown up: recorded as unstable
    columns: [40, 80, 160, 320]
    configurations:       # a subset of the full product: the study runs in about 4 min on 2 cores
      - {kernel: [gaussian, truncated-gaussian, cubic, quintic, wendland-c2, wendland-c4], h_over_dx: [1.2], xi: [1.0, 0.5], stress: [central], beta: [0.1]}
      - {kernel: [cubic, quintic, wendland-c4], h_over_dx: [1.0, 1.5], xi: [0.5], stress: [central], beta: [0.1]}
      - {kernel: [truncated-gaussian, quintic], h_over_dx: [1.2], xi: [0.5], stress: [artificial, artificial-switch, riemann], beta: [0.1]}
      - {kernel: [truncated-gaussian, quintic], h_over_dx: [1.2], xi: [1.0, 0.5], stress: [central], beta: [0.01]}
  density_tolerance:      # the h iteration's tolerance with variable h: the probe's cost and the pulse's E at each
    tolerances: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6]
    kernel: truncated-gaussian
    h_over_dx: 1.2
    xi: 0.5
    stress: central
    beta: 0.1
    columns: 160
  report:
    threshold: 0.01       # 1 % phase error (and pulse E)
    comparisons:
      - {beta: 0.01, xi: 1.0, base: [cubic, 1.2], other: [quintic, 1.2]}
      - {beta: 0.01, xi: 0.5, base: [cubic, 1.2], other: [quintic, 1.2]}
      - {beta: 0.1, xi: 1.0, base: [cubic, 1.2], other: [quintic, 1.2]}
      - {beta: 0.01, xi: 0.5, base: [quintic, 1.2], other: [gaussian, 1.5]}
      - {beta: 0.1, xi: 0.5, base: [cubic, 1.2], other: [wendland-c4, 1.5], region: "k<=0.25"}
