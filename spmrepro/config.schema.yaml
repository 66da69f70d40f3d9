$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the spmrepro pipeline (config/config.yaml; config/quick.yaml overrides sizes for CI).
  Each entry under `linear` is one linear job: a YAML section that `spmrepro pipeline scan` turns into
  results/data/<name>.npz. The figure each job feeds is named in its description.
type: object
additionalProperties: false
required: [linear]
properties:
  results_dir:
    description: >
      The tree every output goes to (data/, figures/, claims, logs/, benchmarks/, sim/): `results` for the
      committed full-resolution results, `results/quick` for the CI-sized config (git-ignored).
    type: string
    pattern: "[^/]$"      # no trailing slash
    default: results
  simulate:
    description: >
      The particle experiments (paper §5, §6.1; workflow/rules/simulate.smk). Each entry is one experiment:
      a scene file, the sweep (one run per combination of the listed xi, beta, kernel and variable_h values), the `--set`
      overrides applied to every run and to its settling (resolution in config/quick.yaml), and numba threads.
    type: object
    additionalProperties: false
    properties:
      isolated_wave:
        description: "Fig 8"
        $ref: "#/$defs/experiment"
      colliding_flows:
        description: "Fig 9"
        $ref: "#/$defs/experiment"
      hydrostatic:
        description: "Fig 10"
        $ref: "#/$defs/experiment"
      blast_wave:
        description: "Fig 11"
        $ref: "#/$defs/experiment"
  accuracy_cost:
    description: >
      The accuracy-cost atlas (workflow/rules/atlas.smk, spmrepro/atlas/): the linear phase errors of
      every (kernel, h, xi, beta), the engine's measured cost per (kernel, h, stress), the fixed-width pulse
      runs at several resolutions, and the generated table, figure and page (results/accuracy_cost.md).
    type: object
    additionalProperties: false
    required: [linear, probe, pulse, report]
    properties:
      linear:
        type: object
        additionalProperties: false
        required: [kernels, h_over_dx, xi, beta, k_long, bands, n_k, n_theta, theta_max]
        properties:
          kernels: {type: array, minItems: 1, items: {$ref: "#/$defs/kernel"}}
          h_over_dx: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
          xi: {type: array, minItems: 1, items: {$ref: "#/$defs/xi"}}
          beta: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
          k_long: {description: "the long-wavelength |k| (units pi/dx)", type: number, exclusiveMinimum: 0, maximum: 1}
          bands: {description: "upper |k| of each band (units pi/dx)", type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}}
          n_k: {$ref: "#/$defs/count"}
          n_theta: {$ref: "#/$defs/count"}
          theta_max: {description: "largest angle (degrees, < 90: the slow mode's exact speed vanishes at 90)", type: number, minimum: 0, exclusiveMaximum: 90}
      probe:
        description: The engine cost probe per (kernel, h/dx) and stress (spmrepro/atlas/probe.py).
        type: object
        additionalProperties: false
        required: [scene, kernels, h_over_dx, stress, lattice, steps, repeats]
        properties:
          scene: {type: string}
          kernels: {type: array, minItems: 1, items: {$ref: "#/$defs/kernel"}}
          h_over_dx: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
          stress: {type: array, minItems: 1, items: {$ref: "#/$defs/stress"}}
          lattice: {type: integer, minimum: 8}
          steps: {type: integer, minimum: 1}
          repeats: {type: integer, minimum: 1}
      pulse:
        description: The fixed-width pulse runs (spmrepro/atlas/pulse.py); one run per configuration x resolution.
        type: object
        additionalProperties: false
        required: [scene, amplitude, width, half_length, rows, t_end, step_cap, columns, configurations]
        properties:
          scene: {type: string}
          amplitude: {$ref: "#/$defs/positive"}
          width: {description: "the pulse's e-folding half-width w (box units)", $ref: "#/$defs/positive"}
          half_length: {$ref: "#/$defs/positive"}
          rows: {type: integer, minimum: 1}
          t_end: {$ref: "#/$defs/positive"}
          step_cap: {description: "run.max_steps as a multiple of a stable run's steps (a capped run is unstable)", type: number, minimum: 1}
          columns: {description: "lattice columns N of each resolution", type: array, minItems: 1, items: {type: integer, minimum: 4}}
          configurations:
            description: Products of choice lists; the runs are their union.
            type: array
            items:
              type: object
              additionalProperties: false
              required: [kernel, h_over_dx, xi, stress, beta]
              properties:
                kernel: {type: array, minItems: 1, items: {$ref: "#/$defs/kernel"}}
                h_over_dx: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
                xi: {type: array, minItems: 1, items: {$ref: "#/$defs/xi"}}
                stress: {type: array, minItems: 1, items: {$ref: "#/$defs/stress"}}
                beta: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
      density_tolerance:
        description: >
          The density-tolerance axis: one pulse configuration with variable h at one resolution, run and probed
          (on the probe's scene, lattice, steps and repeats) at each physics.density_tolerance listed.
        type: object
        additionalProperties: false
        required: [tolerances, kernel, h_over_dx, xi, stress, beta, columns]
        properties:
          tolerances: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}}
          kernel: {$ref: "#/$defs/kernel"}
          h_over_dx: {$ref: "#/$defs/positive"}
          xi: {$ref: "#/$defs/xi"}
          stress: {$ref: "#/$defs/stress"}
          beta: {$ref: "#/$defs/positive"}
          columns: {description: "lattice columns N of the pulse runs", type: integer, minimum: 4}
      report:
        type: object
        additionalProperties: false
        required: [threshold, comparisons]
        properties:
          threshold: {description: "the phase (and pulse L1) error a recommendation must stay below", $ref: "#/$defs/positive"}
          comparisons:
            description: Pairs of linear configurations the page compares in a sentence (numbers from the table).
            type: array
            items:
              type: object
              additionalProperties: false
              required: [beta, xi, base, other]
              properties:
                beta: {$ref: "#/$defs/positive"}
                xi: {$ref: "#/$defs/xi"}
                base: {description: "[kernel, h/dx]", type: array, minItems: 2, maxItems: 2}
                other: {description: "[kernel, h/dx]", type: array, minItems: 2, maxItems: 2}
                mode: {enum: [slow, fast]}
                region: {type: string}
  lattices:
    description: >
      The linear analysis beyond the square lattice (workflow/rules/lattices.smk, spmrepro/linear/findings.py):
      xi thresholds over each lattice's Brillouin zone and at its high-symmetry points, the instabilities no xi
      cures, the optimal xi at long wavelengths, and the Fig 5, 6 analogues (results/lattices.md,
      results/figures/lattices.png).
    type: object
    additionalProperties: false
    required: [lattices, kernels, h_over_dx, beta, n_xi, n_zone, k_long, n_theta, n_phi, theta_max, xi_step, maps]
    properties:
      lattices:
        description: "lattice name (spmrepro.linear.LATTICES) -> the B0 directions to analyse it with (2 or 3 components each)"
        type: object
        minProperties: 1
        propertyNames: {enum: [square, hexagonal, sc, bcc, fcc]}
        additionalProperties: {type: array, minItems: 1, items: {type: array, minItems: 2, maxItems: 3, items: {type: number}}}
      kernels: {type: array, minItems: 1, items: {$ref: "#/$defs/kernel"}}
      h_over_dx: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
      beta: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
      n_xi: {description: "nodes of the xi grid on [0, 1] the thresholds start from", type: integer, minimum: 3}
      n_zone: {description: "zone sample points per reciprocal vector [2D, 3D] (n^d points)", type: array, minItems: 2, maxItems: 2, items: {type: integer, minimum: 2}}
      k_long: {description: "the long-wavelength |k| of the optimal xi (units pi/dx)", type: number, exclusiveMinimum: 0, maximum: 1}
      n_theta: {description: "angles from B0 in [0, theta_max] (2D: on each side)", $ref: "#/$defs/count"}
      n_phi: {description: "3D: azimuths about B0", $ref: "#/$defs/count"}
      theta_max: {description: "largest angle between k and B0 (degrees, < 90: the slow mode's exact speed vanishes at 90)", type: number, minimum: 0, exclusiveMaximum: 90}
      xi_step: {description: "spacing of the xi grid the optimal xi is refined from", type: number, exclusiveMinimum: 0, maximum: 1}
      maps:
        description: The Fig 5 and Fig 6 analogues per lattice (B0 along x, the plane k_z = 0).
        type: object
        additionalProperties: false
        required: [lattices, kernel, h_over_dx, beta, xi, n_grid, theta, k_min, n_k]
        properties:
          lattices: {type: array, minItems: 1, items: {enum: [square, hexagonal, sc, bcc, fcc]}}
          kernel: {$ref: "#/$defs/kernel"}
          h_over_dx: {$ref: "#/$defs/positive"}
          beta: {$ref: "#/$defs/positive"}
          xi: {type: array, minItems: 1, maxItems: 2, items: {$ref: "#/$defs/xi"}}
          n_grid: {description: "map cells per side (n_grid + 1 nodes)", type: integer, minimum: 2}
          theta: {description: "angles of Fig 6's lines from B0 (radians)", type: array, minItems: 1, items: {type: number}}
          k_min: {type: number, exclusiveMinimum: 0}
          n_k: {$ref: "#/$defs/count"}
  convergence:
    description: >
      The colliding flows and the hydrostatic test at several resolutions (workflow/rules/convergence.smk,
      spmrepro/checks/convergence.py): each experiment's runs of `simulate` (its scene, overrides, sweep) once
      per particles.settled.count listed, their claims measures against resolution, and the default
      resolution they justify.
    type: object
    additionalProperties: false
    properties:
      colliding_flows: {$ref: "#/$defs/resolutions"}
      hydrostatic: {$ref: "#/$defs/resolutions"}
  density_tolerance:
    description: >
      The variable-h particle experiments at several h-iteration tolerances (workflow/rules/convergence.smk,
      spmrepro/checks/convergence.py): each experiment's runs of `simulate` (its scene, overrides, sweep,
      settled particles) once per physics.density_tolerance listed, their claims measures against the
      tolerance, and the loosest tolerance they justify.
    type: object
    additionalProperties: false
    properties:
      isolated_wave: {$ref: "#/$defs/tolerances"}
      colliding_flows: {$ref: "#/$defs/tolerances"}
      hydrostatic: {$ref: "#/$defs/tolerances"}
  linear:
    type: object
    additionalProperties: false
    required: [angle_xi1, angle_xi_half, map_standard, map_morris, lines, beta_scan, stability, angle_xi1_variable_h,
               angle_xi_half_variable_h, beta_scan_variable_h, upstream_variable_h, stability_variable_h]
    properties:
      angle_xi1:
        description: Figs 1 and 2, long-wavelength phase velocity versus angle at xi = 1 (paper sec 4.1).
        $ref: "#/$defs/angle"
      angle_xi1_variable_h:
        description: Figs 1 and 2's dashed curves, as angle_xi1 with h_mode variable (the grad-h dispersion relation).
        $ref: "#/$defs/angle"
      angle_xi_half_variable_h:
        description: Fig 3's dashed curves, as angle_xi_half with h_mode variable.
        $ref: "#/$defs/angle"
      angle_xi_half:
        description: Fig 3 (and the xi-independence claim of Fig 1), the same at xi = 1/2.
        $ref: "#/$defs/angle"
      map_standard:
        description: Figs 4 and 5, (kx, ky) maps of c_num/c_exact, standard/GSPM formulation (sec 4.2).
        $ref: "#/$defs/map"
      map_morris:
        description: Fig 12, the slow-mode map of the Morris formulation (sec 6.2, eq 36).
        $ref: "#/$defs/map"
      lines:
        description: Fig 6, phase velocity versus |k| along fixed angles (sec 4.2).
        $ref: "#/$defs/line"
      beta_scan:
        description: Fig 7, maximum phase velocity of the compressible mode versus beta at theta = 0.
        $ref: "#/$defs/beta"
      beta_scan_variable_h:
        description: Fig 7's variable-h curve, as beta_scan with h_mode variable.
        $ref: "#/$defs/beta"
      upstream_variable_h:
        description: >
          The prediction of the colliding flows' upstream signal (sec 5.2): the fastest compressible speed along
          B0 of their scheme (kernel, h, variable h, xi = 1) at their beta; read by the claims table.
        $ref: "#/$defs/beta"
      stability:
        description: The stability threshold xi_min of eq 26, per kernel, h and beta (sec 3.1.1).
        $ref: "#/$defs/stability"
      stability_variable_h:
        description: As stability with h_mode variable, for the claims table's variable-h finding.
        $ref: "#/$defs/stability"

$defs:
  stress:
    description: >
      A stress treatment of the atlas (spmrepro/atlas/treatment.py): physics.stress, or artificial-switch,
      the artificial stress with physics.viscosity_switch at its defaults.
    type: string
    enum: [central, artificial, artificial-switch, riemann]
  kernel:
    type: string
    enum: [gaussian, truncated-gaussian, cubic, quintic, wendland-c2, wendland-c4]
  positive:
    type: number
    exclusiveMinimum: 0
  xi:
    type: number
    minimum: 0
    maximum: 1
  formulation:
    type: string
    enum: [standard, morris]
    default: standard
  norm:
    description: m0/rho0 = 1/sum_b W (the lattice's own summation density, "sph") or dx^2 ("dx2").
    type: string
    enum: [sph, dx2]
    default: sph
  h_mode:
    description: Smoothing length fixed ("constant", the paper's analysis) or tied to the density with the grad-h factors ("variable", the engine's variable_h).
    type: string
    enum: [constant, variable]
    default: constant
  xi_form:
    description: With variable h, the B_b part of the xi term with grad W(h_b) ("symmetric") or grad W(h_a) ("paper"), as the engine's physics.xi_form.
    type: string
    enum: [symmetric, paper]
    default: symmetric
  count:
    type: integer
    minimum: 2

  angle:
    description: Phase velocity of both modes versus theta in [0, pi/2] at fixed |k|, per kernel and (beta, h) panel.
    type: object
    additionalProperties: false
    required: [kind, kernels, panels, xi, k, n_theta]
    properties:
      kind: {const: angle}
      kernels: {type: array, minItems: 1, items: {$ref: "#/$defs/kernel"}}
      panels:
        description: The (beta, h/dx) pair of each panel, in the paper's panel order.
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [beta, h_over_dx]
          properties:
            beta: {$ref: "#/$defs/positive"}
            h_over_dx: {$ref: "#/$defs/positive"}
      xi: {$ref: "#/$defs/xi"}
      k:
        description: "|k| in units of pi/dx (the paper uses 1e-3)."
        type: number
        exclusiveMinimum: 0
        maximum: 1
      n_theta: {$ref: "#/$defs/count"}
      formulation: {$ref: "#/$defs/formulation"}
      norm: {$ref: "#/$defs/norm"}
      h_mode: {$ref: "#/$defs/h_mode"}
      xi_form: {$ref: "#/$defs/xi_form"}

  map:
    description: Both modes on a cell-centred n_grid x n_grid grid of (kx, ky) in [-1, 1]^2 (units pi/dx), one map per xi.
    type: object
    additionalProperties: false
    required: [kind, kernel, h_over_dx, beta, xi, n_grid]
    properties:
      kind: {const: map}
      kernel: {$ref: "#/$defs/kernel"}
      h_over_dx: {$ref: "#/$defs/positive"}
      beta: {$ref: "#/$defs/positive"}
      xi: {type: array, minItems: 1, items: {$ref: "#/$defs/xi"}}
      n_grid: {type: integer, minimum: 2, multipleOf: 2}
      formulation: {$ref: "#/$defs/formulation"}
      norm: {$ref: "#/$defs/norm"}
      h_mode: {$ref: "#/$defs/h_mode"}
      xi_form: {$ref: "#/$defs/xi_form"}

  line:
    description: Both modes versus |k| in [k_min, 1] (units pi/dx) along each angle theta, one set per xi.
    type: object
    additionalProperties: false
    required: [kind, kernel, h_over_dx, beta, xi, theta, k_min, n_k]
    properties:
      kind: {const: line}
      kernel: {$ref: "#/$defs/kernel"}
      h_over_dx: {$ref: "#/$defs/positive"}
      beta: {$ref: "#/$defs/positive"}
      xi: {type: array, minItems: 1, items: {$ref: "#/$defs/xi"}}
      theta: {type: array, minItems: 1, items: {type: number, minimum: 0, maximum: 1.5707963267948966}}
      k_min: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      n_k: {$ref: "#/$defs/count"}
      formulation: {$ref: "#/$defs/formulation"}
      norm: {$ref: "#/$defs/norm"}
      h_mode: {$ref: "#/$defs/h_mode"}
      xi_form: {$ref: "#/$defs/xi_form"}

  beta:
    description: At each of n_beta log-spaced beta, both modes along |k| in [k_min, 1] at angle theta; the compressible mode's maximum.
    type: object
    additionalProperties: false
    required: [kind, kernel, h_over_dx, xi, theta, beta_min, beta_max, n_beta, k_min, n_k]
    properties:
      kind: {const: beta}
      kernel: {$ref: "#/$defs/kernel"}
      h_over_dx: {$ref: "#/$defs/positive"}
      xi: {$ref: "#/$defs/xi"}
      theta: {type: number, minimum: 0, maximum: 1.5707963267948966}
      beta_min: {$ref: "#/$defs/positive"}
      beta_max: {$ref: "#/$defs/positive"}
      n_beta: {$ref: "#/$defs/count"}
      k_min: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      n_k: {$ref: "#/$defs/count"}
      formulation: {$ref: "#/$defs/formulation"}
      norm: {$ref: "#/$defs/norm"}
      h_mode: {$ref: "#/$defs/h_mode"}
      xi_form: {$ref: "#/$defs/xi_form"}

  stability:
    description: >
      xi_min by bisection on omega^2 of the slow mode at k = (pi/dx, 0) (eq 25), and the fraction of an
      n_grid x n_grid (kx, ky) quadrant that is unstable at xi_min - dxi and xi_min + dxi.
    type: object
    additionalProperties: false
    required: [kind, kernels, h_over_dx, beta, dxi, n_grid]
    properties:
      kind: {const: stability}
      kernels: {type: array, minItems: 1, items: {$ref: "#/$defs/kernel"}}
      h_over_dx: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
      beta: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
      dxi: {type: number, exclusiveMinimum: 0, maximum: 0.5}
      n_grid: {$ref: "#/$defs/count"}
      norm: {$ref: "#/$defs/norm"}
      h_mode: {$ref: "#/$defs/h_mode"}
      xi_form: {$ref: "#/$defs/xi_form"}
  resolutions:
    type: object
    additionalProperties: false
    required: [counts]
    properties:
      counts:
        description: "the particles.settled.count [nx, ny] of each resolution"
        type: array
        minItems: 2
        items: {type: array, minItems: 2, maxItems: 2, items: {type: integer, minimum: 1}}
      sweep:
        description: "the runs at each resolution (default: the experiment's sweep under simulate)"
        $ref: "#/$defs/experiment/properties/sweep"
  tolerances:
    type: object
    additionalProperties: false
    required: [tolerances]
    properties:
      tolerances:
        description: "the physics.density_tolerance of each level"
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      sweep:
        description: "the runs at each tolerance (default: the experiment's sweep under simulate)"
        $ref: "#/$defs/experiment/properties/sweep"
  experiment:
    type: object
    additionalProperties: false
    required: [scene]
    properties:
      scene:
        description: the scene file (config/scenes/*.yaml)
        type: string
      sweep:
        type: object
        additionalProperties: false
        properties:
          xi: {type: array, minItems: 1, items: {$ref: "#/$defs/xi"}}
          beta: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
          kernel: {type: array, minItems: 1, items: {$ref: "#/$defs/kernel"}}
          variable_h:
            description: "the scene's variable_h (a run with true is named ..._variable-h)"
            type: array
            minItems: 1
            items: {type: boolean}
      set:
        description: "scene overrides {dotted.key: value}, applied to every run and to the settling"
        type: object
        default: {}
      threads:
        description: numba threads per run (results are the same for any count)
        type: integer
        minimum: 1
        default: 1
