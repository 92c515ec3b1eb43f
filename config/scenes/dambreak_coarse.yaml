# Martin & Moyce (1952) dam break, n^2 = 2: column a x 2a against the left wall (coarse:
# 20 particles across a). Used by the fast tests, `benchmarks sph` and the README's `fluid_stage run`
# example (the workflow's optional dam break, demo_dambreak, runs dambreak_validation.yaml).
scene: dambreak
name: dambreak_coarse
geometry:
  tank_length: 0.55     # 5.5 a: room for the front to Z = 4 (T ~ 3.3)
  tank_height: 0.24
  water_width: 0.10     # a
  water_height: 0.20    # n^2 a
  dp: 0.005
physics:
  kernel: cubic
  coefh: 1.3
  coefsound: 10
  viscosity: laminar_sps
  xsph_eps: 0.5
solver:
  t_end: 0.2142         # T = t sqrt(2 g / a) = 3.0
  cfl: 0.2
  integrator: predictor_corrector
output:
  interval: 0.01
