# Fig 10, hydrostatic equilibrium ([I15] §5.3, physics §11.3): uniform static gas at rho0 = tanh(2)/2 (the
# mass of rho_eq = sech^2 x between the walls), g_x = -2 tanh x, walls at x = +-2, periodic y, drag
# v <- (1 - 0.005) v per step, settled random particles at mean spacing 0.02 (our choice, physics §10), stop when
# max|v| < 1e-3 once the gas has moved (t_end is only a cap). beta refers to the central P = 1.
# beta = 0.01 and xi = 1/2: --set initial.magnetic_field.beta=0.01 --set physics.xi=0.5.
name: hydrostatic
kernel: truncated-gaussian
h_fact: 1.2
box:
  lo: [-2.0, -0.25]
  hi: [2.0, 0.25]
  boundary: [wall, periodic]
particles:
  settled: {count: [200, 25], seed: 1}
physics:
  eos: {kind: isothermal, sound_speed: 1.0}
  stress: riemann
  xi: 1.0
  cleaning: {sigma: 0.3}
  gravity: {g0: 2.0, scale: 1.0}
  drag: 0.005
initial:
  density: 0.48201379003790845
  magnetic_field: {beta: 0.1, pressure: 1.0}
run:
  t_end: 100.0
  stop_when: {v_max_below: 1.0e-3}
  checkpoint_every: 1000
