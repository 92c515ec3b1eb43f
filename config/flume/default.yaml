# Default WCSPH wave flume (fluid_stage.flume; keys and allowed values: flume.FLUME_SCHEMA).
# python -m fluid_stage run --config config/flume/default.yaml --case xie1 --out results/fluid/xie1.nc
flume:
  dp: 0.01                  # m; H/dp = 5 (Xie 1) .. 7.5 (Xie 2); h/dp = 30
  paddle_x: null            # m; null = L + ln(100)/k1 + S/2 (one wavelength + evanescent decay)
  physics:
    kernel: wendland        # Wendland C2 (DualSPHysics default); "cubic" = the paper's kernel
    coefh: 1.41             # h = 1.41 dp
    coefsound: 10.0         # c0 = 10 sqrt(g h) = 17.2 m/s (Mach < 0.03; benchmark uses 20)
    viscosity: laminar_sps  # laminar + SPS (paper Eqs. 2-4)
    nu0: 1.0e-6
    xsph_eps: 0.0           # XSPH off (as DualSPHysics); 0.5 = paper Eq. 11
    density_diffusion: fourtakas   # Fourtakas et al. 2019 delta-SPH (DualSPHysics DDT 2)
    delta: 0.1
  solver:
    cfl: 0.4                # symplectic + Fourtakas: stable to CFL 0.8 at dp 0.02 (docs/studies.md)
    integrator: symplectic  # xie1 dp 0.01: W3-W6 pass (K_r 0.924), the cost of Verlet at CFL 0.2;
                            # Verlet (one evaluation per step) is stable only to CFL 0.2
  wavemaker:
    order: 1                # 2 adds the Madsen (1971) second-order paddle correction
    height_gain: 1.0        # paddle height / H (wave-height calibration; a number or {case: gain}:
                            # config/height_calibration.yaml, docs/flume.md)
    ramp: cosine
    ramp_periods: 2
    absorption: awas        # AWAS active absorption at the paddle
    awas_gauge: follow      # the gauge rides in front of the moving face ("fixed": at a fixed x)
    awas_gauge_distance: null   # m; null = 2 h_SPH + dp (smoothing length, not depth) from the moving face (fixed: S/2 + 5 dp
                                # from the mean face)
    drift_periods: 5        # leak time of the AWAS integral (drift correction)
    update_steps: 10        # paddle velocity updated about every 10 solver steps
  run:
    spinup_periods: 8       # frames stored after 8 T: the wall range settles only by period ~9
                            # (xie1 dp 0.015: 0.83-0.92 of 2H in periods 4-8, 0.95-1.02 in 9-15)
    stored_periods: 7       # periods stored (9-15) and phase-averaged into u_cycle/w_cycle
    frames_per_period: 50   # frames every T/50
  grid:                     # null = wall to 1.1 L, bed to h + 1.5 H, dx = dp, dz = dp/2
    x_min: 0.0
    x_max: null
    dx: null
    z_min: 0.0
    z_max: null
    dz: null
  gauges: null              # null = every L/20 from 3 dp to the paddle zone
  probes: null              # null = near-bed (0.1 h) at L/8 and L/4, mid-depth at L/4, L/2
  progress_interval_s: 5
