$schema: "https://json-schema.org/draft/2020-12/schema"
# Every key a scene file may name: its type, default, unit and meaning. spmrepro.sim.scene validates scenes
# and fills in their defaults from it; docs/reference/scene.md is generated from it
# (`python -m spmrepro.scenedoc > docs/reference/scene.md`). Annotation keywords beside JSON Schema's:
#   unit    the key's unit ("length", "velocity", ...; none for pure numbers)
#   notes   text the reference page prints below the table of a section
#   default_text   the default in words where it is not one value (it follows from other keys)
# A default inside `then`/`else` applies when the `if` holds / fails (the gas pressure of an adiabatic eos).
title: Scene
description: >
  One particle run: the particles, the physics the engine simulates, the initial state and when the
  run ends.
type: object
additionalProperties: false
required: [particles, run]
properties:
  name:
    description: >
      The run's name: the default output directory is `results/sim/<name>`. Letters, digits and
      `. _ + -`, starting with a letter or digit, no `..`: one directory name, not a path.
    type: string
    default_text: the file name without `.yaml`
  kernel:
    description: >
      The SPH kernel, shared with the linear analysis. `gaussian` is summed out to 6h, `truncated-gaussian`
      is cut at 3.1h (not renormalised), `cubic` is W_4 (support 2h), `quintic` is W_6 (3h), the Wendland
      kernels have support 2h.
    enum: [gaussian, truncated-gaussian, cubic, quintic, wendland-c2, wendland-c4]
    default: truncated-gaussian
  h_fact:
    description: >
      Smoothing length in units of the local mean spacing: h = h_fact (m/ρ)^½. On a lattice of spacing Δx
      this is h = h_fact Δx.
    type: number
    exclusiveMinimum: 0
    default: 1.2
  variable_h:
    description: >
      `true`: each particle's h follows its density (solved together with ρ, with the grad-h term).
      `false`: every h stays at its initial value, h_fact times the mean spacing.
    type: boolean
    default: true
  box:
    description: The domain and its boundaries.
    type: [object, "null"]
    additionalProperties: false
    default: {}
    properties:
      lo:
        description: Lower corner.
        $ref: "#/$defs/point"
        default: [-0.5, -0.5]
        unit: length
      hi:
        description: Upper corner.
        $ref: "#/$defs/point"
        default: [0.5, 0.5]
        unit: length
      boundary:
        description: >
          [kind in x, kind in y]. `periodic`: the box repeats (image particles). `wall`: a reflecting wall
          at `lo` and `hi` (mirror particles holding the mirror image of the MHD state; a particle that
          crosses a wall in a step is mirrored back with its normal velocity reversed).
        type: array
        items: {enum: [periodic, wall]}
        minItems: 2
        maxItems: 2
        default: [periodic, periodic]
  particles:
    description: Where the particles start; exactly one of `lattice` or `settled`.
    type: [object, "null"]
    additionalProperties: false
    properties:
      lattice:
        description: >
          [nx, ny]: nx × ny particles on a rectangular lattice, offset half a spacing from the box edges.
        $ref: "#/$defs/count"
      lattice_kind:
        description: >
          The arrangement of `lattice` (absent: `square`). `square`: nx × ny particles on a rectangular
          lattice, offset half a spacing from the box edges. `hexagonal`: a triangular lattice, ny rows of
          nx particles spaced a = L_x/nx along x, every other row offset by a/2 (the columns of distinct x
          are a/2 apart, the first a/4 from the box edge), rows a √3/2 apart; ny must be even, both
          boundaries periodic and the box height ny a √3/2 (to a relative 1e-6). The area per particle is
          L_x L_y/(nx ny) on both, so `h_fact` and the particle mass mean the same.
        enum: [square, hexagonal]
      settled:
        description: >
          nx·ny particles at random positions relaxed into a glass by `spmrepro settle`. The run needs the
          file `settle` writes: `spmrepro simulate SCENE.yaml --particles FILE`.
        type: object
        additionalProperties: false
        required: [count, seed]
        properties:
          count:
            description: "[nx, ny]: the number of particles and the mean spacing in x and y."
            $ref: "#/$defs/count"
          seed:
            description: Seed of the random start (`numpy.random.default_rng(seed)`).
            type: integer
            minimum: 0
    notes: >
      The settled positions depend on the box and its boundaries, the count, the kernel, `h_fact` and the
      seed; `simulate` refuses a file settled for other values, naming the field that differs and the
      `settle` command that makes the right file. A lattice or count whose run would not fit in the memory
      available at the start is refused before anything is computed.
  physics:
    description: What the engine simulates.
    type: [object, "null"]
    additionalProperties: false
    default: {}
    properties:
      eos:
        description: The equation of state.
        type: [object, "null"]
        additionalProperties: false
        default: {}
        properties:
          kind:
            description: >
              `isothermal`: P = c²ρ, no energy equation. `adiabatic`: P = (γ − 1)ρu, with an energy equation.
            enum: [isothermal, adiabatic]
            default: isothermal
          sound_speed:
            description: c of the isothermal gas (not with `adiabatic`).
            type: number
            exclusiveMinimum: 0
            unit: velocity
          gamma:
            description: γ of the adiabatic gas (not with `isothermal`).
            type: number
            exclusiveMinimum: 1
        if: {properties: {kind: {const: adiabatic}}, required: [kind]}
        then: {properties: {gamma: {default: 1.6666666666666667}}}
        else: {properties: {sound_speed: {default: 1.0}}}
      stress:
        description: >
          How a particle pair exchanges momentum. `central`: the mean of the two stresses, no dissipation
          (the scheme whose dispersion relation the linear analysis solves). `artificial`: standard SPMHD
          with artificial viscosity, resistivity and conductivity. `riemann`: Godunov SPMHD (GSPM), a
          Riemann solver for the pressure along the pair axis and the method of characteristics for the
          transverse field.
        # enum: the stress treatments of spmrepro.sim.terms (STRESS_KINDS), filled in by scene.load_schema
        default: riemann
      xi:
        description: >
          The size ξ of the correction ξ **B**(∇·**B**)/4π subtracted from the momentum equation. A scene
          with ξ below ξ_min = (1 − β)/2 for its smallest initial β is warned about (the tensile instability).
        type: number
        minimum: 0.0
        maximum: 1.0
        default: 1.0
      xi_form:
        description: >
          The kernel in the ξ term's B_b part: ∇W(h_b) (`symmetric`) or ∇W(h_a) as printed in the paper's
          eq 7 (`paper`). The two are the same at constant h.
        enum: [symmetric, paper]
        default: symmetric
      density_tolerance:
        description: >
          Convergence of each particle's smoothing-length iteration (with `variable_h`): it stops when
          |Δh|/h < density_tolerance. Without `variable_h` h does not change and the key has no effect. How
          the experiments' measures depend on it: `snakemake --cores 2 density_tolerance`
          (docs/how-to/convergence.md).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 1.0e-6
      second_order:
        description: Second-order reconstruction of the Riemann problem's states (`riemann` only).
        type: boolean
        default: true
      cleaning:
        description: "Dedner divergence cleaning. `cleaning: {}` switches it on with the default σ."
        $ref: "#/$defs/switch"
        additionalProperties: false
        default: false
        properties:
          sigma:
            description: >
              Damping of the cleaning field: decay time τ = h/(σ c_h), c_h the largest fast speed of the step.
            type: number
            minimum: 0.0
            default: 0.3
      gravity:
        description: An external acceleration g_x = −g0 tanh(x/scale).
        $ref: "#/$defs/switch"
        additionalProperties: false
        default: false
        properties:
          g0:
            description: Its strength.
            type: number
            default: 2.0
            unit: acceleration
          scale:
            description: Its length scale.
            type: number
            exclusiveMinimum: 0
            default: 1.0
            unit: length
      drag:
        description: After each full step every velocity is multiplied by (1 − drag).
        type: [number, boolean, "null"]
        not: {const: true}
        minimum: 0.0
        exclusiveMaximum: 1
        default: false
      alpha:
        description: >
          [viscosity, resistivity, conductivity]: coefficients of the dissipation terms of `artificial`; with
          `viscosity_switch` each particle's own α takes the place of the viscosity's.
        type: array
        items: {type: number, minimum: 0}
        minItems: 3
        maxItems: 3
        default: [1.0, 1.0, 1.0]
      viscosity_switch:
        description: >
          The Morris & Monaghan viscosity switch of the `artificial` stress: each particle's own α, driven
          towards alpha_max by compression (−div v > 0) and decaying to alpha_min elsewhere (physics §5.4);
          it takes the place of alpha[0]. `viscosity_switch: {}` switches it on with the defaults.
        $ref: "#/$defs/switch"
        additionalProperties: false
        default: false
        properties:
          alpha_min:
            description: The floor α decays to, and every particle's α at the start.
            type: number
            minimum: 0.0
            default: 0.1
          alpha_max:
            description: The ceiling compression drives α towards (above alpha_min).
            type: number
            exclusiveMinimum: 0.0
            default: 2.0
          decay:
            description: >
              Decay rate: α relaxes to alpha_min over the time τ = h/(decay·c_f), c_f the particle's fast speed.
            type: number
            exclusiveMinimum: 0.0
            default: 0.1
    notes: >
      Without `initial.magnetic_field` (here or in `initial.left`/`initial.right`) the run is hydrodynamics:
      the engine compiles its pair loop without any magnetic term. The set of terms a run uses is written
      to `summary.json` (`effects`).
  initial:
    description: The initial state.
    type: [object, "null"]
    additionalProperties: false
    default: {}
    properties:
      density:
        description: The uniform initial density; all particles have equal masses.
        type: number
        exclusiveMinimum: 0
        default: 1.0
        unit: density
      pressure:
        description: >
          Gas pressure of an `adiabatic` gas. Refused for an isothermal gas, whose pressure is c²ρ.
        type: number
        exclusiveMinimum: 0
        unit: pressure
      velocity:
        description: Uniform velocity.
        $ref: "#/$defs/point"
        default: [0.0, 0.0]
        unit: velocity
      magnetic_field:
        description: A uniform field. Without one the run is hydrodynamics.
        $ref: "#/$defs/field"
        default: null
      interface:
        description: >
          Where `left` ends and `right` begins (x < interface is left). Needs `left` or `right`.
        type: number
        unit: length
      left:
        description: >
          Overrides the uniform state for x < interface; what a side leaves out comes from the uniform
          state. Both sides share `initial.density` (equal masses, one spacing), so a side may not set a
          density.
        $ref: "#/$defs/side"
        default: null
      right:
        description: Overrides the uniform state for x ≥ interface, as `left` does.
        $ref: "#/$defs/side"
        default: null
      pressure_disc:
        description: A disc of high pressure (a blast wave); `adiabatic` only.
        $ref: "#/$defs/switch"
        additionalProperties: false
        required: [radius, pressure]
        default: null
        properties:
          radius:
            description: The disc holds the particles with |x − centre| < radius; at least one.
            type: number
            exclusiveMinimum: 0
            unit: length
          pressure:
            description: Pressure inside (set through u at the uniform density).
            type: number
            exclusiveMinimum: 0
            unit: pressure
          centre:
            description: Centre of the disc, inside the box.
            $ref: "#/$defs/point"
            default: [0.0, 0.0]
            unit: length
      plane_wave:
        description: A velocity wave δ**v** = A sin(**k**·**x**) **k**/|k|, added to the velocity.
        $ref: "#/$defs/switch"
        additionalProperties: false
        required: [amplitude, wavevector]
        default: null
        properties:
          amplitude:
            description: A.
            type: number
            unit: velocity
          wavevector:
            description: >
              [nx, ny], not both zero: wave numbers in wavelengths per box length, k = 2π n / (box length)
              in each direction.
            $ref: "#/$defs/point"
      pulse:
        description: >
          A velocity pulse δv_x = A exp(−((x − x0)/w)²), added to v_x; exactly one of `width_h` or `width`.
        $ref: "#/$defs/switch"
        additionalProperties: false
        required: [amplitude]
        default: null
        properties:
          amplitude:
            description: A.
            type: number
            unit: velocity
          width_h:
            description: w in units of the initial smoothing length h0 = h_fact (area/N)^½.
            type: number
            exclusiveMinimum: 0
            unit: initial h
          width:
            description: w itself.
            type: number
            exclusiveMinimum: 0
            unit: length
          centre:
            description: x0.
            type: number
            default: 0.0
            unit: length
    if:
      anyOf:
        - {properties: {left: {type: object}}, required: [left]}
        - {properties: {right: {type: object}}, required: [right]}
    then: {properties: {interface: {default: 0.0}}}
  run:
    description: When the run ends, time step factors, checkpoints and snapshots.
    type: object
    additionalProperties: false
    required: [t_end]
    properties:
      t_end:
        description: End time; the cap when `stop_when` is given. The last step is shortened to land on it.
        type: number
        exclusiveMinimum: 0
        unit: time
      max_steps:
        description: >
          A run that reaches it ends with `"end": "max_steps"` and counts as not finished.
        type: integer
        minimum: 1
        default: 1000000
        unit: steps
      courant:
        description: "Courant factor: Δt ≤ courant · h / v_signal for every particle."
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 0.3
      force_factor:
        description: "Force condition: Δt ≤ force_factor · (h / |a|)^½ for every particle."
        type: number
        exclusiveMinimum: 0
        default: 0.25
      checkpoint_every:
        description: Steps between checkpoints (`checkpoint.npz`, the state a resume continues from).
        type: integer
        minimum: 1
        default: 100
        unit: steps
      snapshot_every:
        description: >
          Also write `snapshots/snapshot_<step>.npz` at every step that is a multiple of it, step 0
          included, besides the final `snapshot.npz`.
        type: [integer, "null"]
        minimum: 1
        default: null
        unit: steps
      stop_when:
        description: End the run when the gas has relaxed (before `t_end`).
        $ref: "#/$defs/switch"
        additionalProperties: false
        required: [v_max_below]
        default: null
        properties:
          v_max_below:
            description: >
              End the run at the first step with max|v| below this, once max|v| has reached it (a gas that
              starts at rest has not relaxed at t = 0).
            type: number
            exclusiveMinimum: 0
            unit: velocity
          after:
            description: …and not before this time.
            type: number
            minimum: 0.0
            default: 0.0
            unit: time
    notes: |
      `summary.json`'s `end` says which ending a run reached: `t_end`, `v_max_below` or `max_steps`.

      **What may change on a resume.** `spmrepro simulate --resume` continues a run from its checkpoint
      only with the same scene apart from the `run` section; with a longer `run.t_end` it continues bit
      for bit as a run started with that `t_end`.
if:
  properties: {physics: {properties: {eos: {properties: {kind: {const: adiabatic}}, required: [kind]}},
                         required: [eos]}}
  required: [physics]
then:
  properties: {initial: {properties: {pressure: {default: 1.0}}}}
$defs:
  point:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
  count:
    type: array
    items: {type: integer, minimum: 1}
    minItems: 2
    maxItems: 2
  switch:
    # a section that `false` (or null, or leaving it out) switches off
    type: [object, boolean, "null"]
    not: {const: true}
  field:
    description: Exactly one of `B` or `beta`.
    $ref: "#/$defs/switch"
    additionalProperties: false
    properties:
      B:
        description: The field itself.
        $ref: "#/$defs/point"
        unit: Gaussian field
      beta:
        description: A field along x with β = 8πP_ref/B², i.e. B_x = (8πP_ref/β)^½.
        type: number
        exclusiveMinimum: 0
      pressure:
        description: P_ref of `beta` (with `beta` only).
        type: number
        exclusiveMinimum: 0
        default_text: the gas pressure
        unit: pressure
  side:
    $ref: "#/$defs/switch"
    additionalProperties: false
    properties:
      velocity:
        description: Velocity on this side.
        $ref: "#/$defs/point"
        default_text: initial.velocity
        unit: velocity
      pressure:
        description: Gas pressure on this side (`adiabatic` only).
        type: number
        exclusiveMinimum: 0
        default_text: initial.pressure
        unit: pressure
      magnetic_field:
        description: The field on this side, as `initial.magnetic_field`.
        $ref: "#/$defs/field"
        default_text: initial.magnetic_field
