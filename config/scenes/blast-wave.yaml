# Fig 11, MHD blast wave ([I15] §6.1, physics §11.4, TP12 set-up): 512 x 512 square lattice in the periodic
# [-0.5, 0.5]^2, rho = 1, adiabatic gamma = 1.4, P = 100 inside r < 0.125 and 1 outside,
# B = (10, 0) HL: beta = 0.02 at P = 1 gives B_x = sqrt(8 pi / 0.02) = 35.449 G. riemann + cleaning, t = 0.03.
# xi = 1/2: --set physics.xi=0.5.
name: blast-wave
kernel: truncated-gaussian
h_fact: 1.2
box:
  lo: [-0.5, -0.5]
  hi: [0.5, 0.5]
  boundary: [periodic, periodic]
particles:
  lattice: [512, 512]
physics:
  eos: {kind: adiabatic, gamma: 1.4}
  stress: riemann
  xi: 1.0
  cleaning: {sigma: 0.3}
initial:
  density: 1.0
  pressure: 1.0
  magnetic_field: {beta: 0.02}
  pressure_disc: {radius: 0.125, pressure: 100.0}
run:
  t_end: 0.03
  checkpoint_every: 100
