# Benchmark scene (bench/engine.py, bench/memory.py): the full GSPM step. Not a development scene:
# changing it changes what the benchmark numbers mean, so keep it fixed.
# TP12 blast set-up (physics §11.4) in a periodic box: adiabatic gamma = 1.4, B_HL = 10 along x (35.449 G =
# 10 sqrt(4 pi), beta_out = 0.02), P = 100 inside r < 0.125; riemann stress, second order, cleaning, xi = 1,
# variable h, truncated Gaussian with h = 1.2 dx (~44 neighbours). bench/engine.py sets the lattice.
name: bench-gspm-blast
kernel: truncated-gaussian
h_fact: 1.2
variable_h: true
box:
  lo: [-0.5, -0.5]
  hi: [0.5, 0.5]
  boundary: [periodic, periodic]
particles:
  lattice: [64, 64]
physics:
  eos: {kind: adiabatic, gamma: 1.4}
  stress: riemann
  xi: 1.0
  second_order: true
  cleaning: {sigma: 0.3}
initial:
  density: 1.0
  pressure: 1.0
  magnetic_field: {B: [35.449, 0.0]}
  pressure_disc: {radius: 0.125, pressure: 100.0}
run:
  t_end: 0.005
