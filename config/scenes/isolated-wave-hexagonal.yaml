# The isolated wave of isolated-wave.yaml (Fig 8) on a hexagonal lattice with its bonds along B0 = x: 16 rows of
# 800 particles spaced a = 0.01 along x, every other row offset by a/2, rows a sqrt(3)/2 apart, so the box height
# is 16 a sqrt(3)/2. One particle per dx^2 with dx = a (sqrt(3)/2)^(1/2) = 0.0093, h = 1.2 dx, the pulse 3h wide.
# The analysis of isolated-wave runs reads it (1600 columns of distinct x, a/2 apart) and predicts it with the
# hexagonal lattice's dispersion (spmrepro.linear.pulse, lattice="hexagonal"; docs/explanation/lattices.md).
# The amplitude is 1e-3, not Fig 8's 0.01: at h = 1.2 dx the truncated Gaussian's cut (3.1h) lies 6.5e-4 of itself
# inside the lattice's shell at 2 sqrt(3) a, and a pulse above 1.7e-3 c compresses the lattice enough to pull that
# shell across the cut, where W jumps; the run then leaves the linear prediction (by 0.46 of A at A = 0.01).
name: isolated-wave-hexagonal
kernel: truncated-gaussian
h_fact: 1.2
variable_h: false
box:
  lo: [-4.0, -0.06928203230275509]
  hi: [4.0, 0.06928203230275509]
  boundary: [periodic, periodic]
particles:
  lattice: [800, 16]
  lattice_kind: hexagonal
physics:
  eos: {kind: isothermal, sound_speed: 1.0}
  stress: central
  xi: 1.0
initial:
  density: 1.0
  magnetic_field: {beta: 0.1}
  pulse: {amplitude: 0.001, width_h: 3}
run:
  t_end: 0.6
  checkpoint_every: 200
