# Fig 9, colliding flows ([I15] §5.2, physics §11.2): v_x = +-3.75 towards x = 0, rho = 1, isothermal c = 1,
# B = (sqrt(8 pi / beta), 0), settled random particles at mean spacing 0.005 (our choice, physics §10), riemann +
# cleaning, t = 0.2. Exact: rho = 16 between shocks at x = +-0.05.
# x: particles over -3.5 < x < 3.5, periodic there (physics §9). The seam at
# x = +-3.5, where the two streams move apart, starts a rarefaction (as free ends or walls would); its
# fastest signal, u + c_a/2 = 10.8 for xi = 1 at beta = 0.01 (the compressible mode's maximum speed, Fig 7),
# is at |x| = 1.34 by t = 0.2, so the analysed |x| < 1 sees only what the collision sent out. (With free ends
# at +-2.25 that signal would reach |x| = 0.09 and pass for the collision's precursor; physics §12.)
# beta = 0.01 and xi = 1/2: --set initial.magnetic_field.beta=0.01 --set physics.xi=0.5.
name: colliding-flows
kernel: truncated-gaussian
h_fact: 1.2
box:
  lo: [-3.5, -0.0625]
  hi: [3.5, 0.0625]
  boundary: [periodic, periodic]
particles:
  settled: {count: [1400, 25], seed: 1}
physics:
  eos: {kind: isothermal, sound_speed: 1.0}
  stress: riemann
  xi: 1.0
  cleaning: {sigma: 0.3}
initial:
  density: 1.0
  magnetic_field: {beta: 0.1}
  left: {velocity: [3.75, 0.0]}
  right: {velocity: [-3.75, 0.0]}
run:
  t_end: 0.2
  checkpoint_every: 500
