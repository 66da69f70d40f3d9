# A periodic MHD box: the TP12 blast wave set-up (physics §11.4) at development resolution.
# B in Gaussian units: 35.449 = 10 sqrt(4 pi), i.e. B_HL = 10, beta_out = 0.02.
name: periodic-box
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
  courant: 0.3
  force_factor: 0.25
  checkpoint_every: 50
