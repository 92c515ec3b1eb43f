# Xie (1981) test 1 end to end at the paper's sediment settings, within the 60-minute target of
# issue 6 on 2 cores: SPH fluid at the documented default resolution (dp = 0.01 m, H/dp = 5,
# config/flume/default.yaml: 8 periods of spin-up, the 7 after it stored and phase-averaged),
# then 60 T of DEM at dt = 4.5e-6 s driven by that one cycle looped (`fluid.source: cycle`),
# on a bed over the scouring region only (0.5 L from the wall, 2.4 cm deep).
# Shortcuts used, and where docs/studies.md shows what each changes: the looped cycle, the DEM
# region, the fluid stopped once the standing wave is established.
#   snakemake --profile profiles/default --configfile config/paper_test1_fast.yaml
# Time per rule: benchmarks_out/{fluid,bed,sediment}/... (Snakemake `benchmark:` files).
cases: [xie1]
threads: {fluid: 2, bed: 2, sediment: 2}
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
    bed: {x0: 0.0, thickness: 0.024, far_end: wall, seed: 1, ke_threshold: 1.0e-9,
          max_settle_time: 2.0, in_water: true}
    fluid: {source: cycle, exposure: bed_following, shields_scaling: gravity_viscosity,
            lab_grain_diameter: 1.2e-4}
  bed_extent_wavelengths: 0.5
  duration_periods: 60
  snapshots_per_period: 10
  sections_wavelengths: [0.125, 0.25]
analysis:
  options: {final_window_periods: 5, fit_start_periods: 2}
