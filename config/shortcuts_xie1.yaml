# Issue 6 item 2: the sediment-side shortcuts of config/paper_test1_fast.yaml against their full
# versions, on the one SPH field of that config (same fluid section: the fluid rule is reused).
# 7 T of DEM: the stored SPH window (periods 9-15) is 7 T long, so the time-series version can
# be run without looping. Each shortcut is run with the default Shields scaling and with
# `velocity` scaling (about 3x more scour in 7 T on this field, 0.111 -> 0.323 cm: a more sensitive
# test of the forcing).
#   snakemake --profile profiles/default --configfile config/shortcuts_xie1.yaml
# then: python -m benchmarks study_shortcuts --pair ... (docs/studies.md gives the command).
# The analytic-fluid and short-spin-up shortcuts need other fluid files: run them in another
# working directory (config/shortcuts_xie1_analytic.yaml, config/shortcuts_xie1_spinup4.yaml).
cases: [xie1]
threads: {fluid: 2, bed: 2, sediment: 1}
fluid:
  source: wcsph
  wcsph:
    dp: 0.01
    solver: {integrator: verlet, cfl: 0.2}   # as the documented runs (the flume default then)
    # explicit: Snakemake merges this file over config/config.yaml key by key, whose coarse
    # default run (3 + 1 periods) would otherwise survive (= config/flume/default.yaml)
    run: {spinup_periods: 8, stored_periods: 7, frames_per_period: 50}
sediment:
  config:
    grain: {diameter: 0.004, density: 2650.0, shape: sphere}
    contact: {dt: 4.5e-6, damping: ratio, damping_ratio_normal: 0.3, friction: 0.55}
    bed: {x0: 0.0, x1: 0.8559, thickness: 0.024, far_end: wall, seed: 1, ke_threshold: 1.0e-9,
          max_settle_time: 2.0, in_water: true}
    fluid: {source: cycle, exposure: bed_following, shields_scaling: gravity_viscosity,
            lab_grain_diameter: 1.2e-4}
  bed_extent_wavelengths: null     # per set: bed.x1 (0.5 L = 0.8559 m, 0.75 L = 1.2838 m)
  duration_periods: 7
  snapshots_per_period: 10
  sections_wavelengths: [0.125, 0.25]
  sets:
    cycle_0p5L: {}                                            # the shortcuts (= fast config)
    series_0p5L: {fluid.source: series}                       # full: the stored time series
    cycle_0p75L_4cm: {bed.x1: 1.2838, bed.thickness: 0.04}    # full: the paper.yaml bed
    cycle_0p75L: {bed.x1: 1.2838}                             # extent alone (2.4 cm deep)
    cycle_0p5L_seed2: {bed.seed: 2}                           # noise floor: another bed
    cycle_0p5L_velocity_seed2: {bed.seed: 2, fluid.shields_scaling: velocity}
    cycle_0p5L_velocity: {fluid.shields_scaling: velocity}
    series_0p5L_velocity: {fluid.source: series, fluid.shields_scaling: velocity}
    cycle_0p75L_4cm_velocity: {bed.x1: 1.2838, bed.thickness: 0.04,
                               fluid.shields_scaling: velocity}
analysis:
  options: {final_window_periods: 2, fit_start_periods: 1}
