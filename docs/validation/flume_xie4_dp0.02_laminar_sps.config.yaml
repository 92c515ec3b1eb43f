cases:
  xie4:
    D: 0.004
    H: 0.055
    L_xie: 3.0
    T: 1.86
    Zs_measured: 0.04
    description: Xie (1981) test 4, paper Table 2 (fine sand, 60 T)
    h: 0.3
    name: xie4
    rho_s: 2650.0
flume:
  dp: 0.02
  physics:
    viscosity: laminar_sps
  run:
    frames_per_period: 25
    spinup_periods: 6
    stored_periods: 3
  wavemaker:
    height_gain: 1.121
