# Issue 6 item 2, shortcut "fluid only until the standing wave is established": the SPH flume
# stopped after 7 periods (cycle from periods 5-7) instead of 15 (periods 9-15), driving the two
# cycle_0p5L sets of config/shortcuts_xie1.yaml. Run in a separate working directory:
#   snakemake --profile profiles/default --configfile config/shortcuts_xie1_spinup4.yaml
cases: [xie1]
threads: {fluid: 2, bed: 2, sediment: 1}
fluid:
  source: wcsph
  wcsph:
    dp: 0.01
    solver: {integrator: verlet, cfl: 0.2}   # as the documented runs (the flume default then)
    run: {spinup_periods: 4, stored_periods: 3, frames_per_period: 50}   # the shortcut: 7 periods, not 15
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
    cycle_0p5L: {}
    cycle_0p5L_velocity: {fluid.shields_scaling: velocity}
analysis:
  options: {final_window_periods: 2, fit_start_periods: 1}
