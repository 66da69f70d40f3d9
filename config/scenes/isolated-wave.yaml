# Fig 8, isolated wave ([I15] §5.1, physics §11.1): dv_x = 0.01 exp(-(x / 3h)^2), h = h_fact dx, on a square
# lattice dx = 0.01 (our choice). The solution does not depend on y, so a periodic strip of 16 rows stands
# in for the full height. beta = 0.1 at P = 1. x: -4 < x < 4 rather than [-2, 2]: for xi = 1 the
# wave train ahead of each pulse still has 10 % of the pulse's height at x = +-2 by t = 0.6, so in [-2, 2] the
# two trains meet across the periodic seam; in [-4, 4] nothing above 3e-5 reaches |x| = 2 (physics §12).
# Other kernels and xi: --set kernel=cubic --set physics.xi=0.5.
# Constant h = 1.2 dx, as in the linear analysis and in [CW03]'s pulse test (physics §11.1): with variable h the
# grad-h scheme itself sends a precursor ahead of this 3.6 dx wide pulse even without a field (physics §12).
# With variable h (Fig 8's second row) the h iteration stops at |dh|/h < 1e-7: the quintic's xi = 1 front is 0.04
# ahead at the engine's default 1e-6 and moves less than 1e-6 from 1e-7 to 1e-8 (snakemake density_tolerance).
name: isolated-wave
kernel: truncated-gaussian
h_fact: 1.2
variable_h: false
box:
  lo: [-4.0, -0.08]
  hi: [4.0, 0.08]
  boundary: [periodic, periodic]
particles:
  lattice: [800, 16]
physics:
  eos: {kind: isothermal, sound_speed: 1.0}
  stress: central
  xi: 1.0
  density_tolerance: 1.0e-7
initial:
  density: 1.0
  magnetic_field: {beta: 0.1}
  pulse: {amplitude: 0.01, width_h: 3}
run:
  t_end: 0.6
  checkpoint_every: 200
