# Xie (1981) test 1 end to end at the paper's sediment settings on 2 cores within the 60-minute
# target of issue 6, on the paper.yaml bed (0.75 L from the wall, 4 cm deep):
#   SPH fluid at the documented default (config/flume/default.yaml: dp = 0.01 m, symplectic at
#   CFL 0.4, the AWAS gauge riding in front of the face; 8 periods of spin-up, the 7 after it
#   stored and phase-averaged), then 60 T of DEM at dt = 4.5e-6 s driven by that cycle looped
#   (`fluid.source: cycle`), with the freeze shortcut (grains > 4 D under the local surface and
#   at rest are not integrated; thawed within 3 D).
# Shortcuts and what docs/studies.md shows each changes: the looped cycle and the fluid stopped
# after 15 periods (§ Shortcuts), the freeze (§ Freeze). The bed is the full paper.yaml bed.
#   snakemake --profile profiles/default --configfile config/paper_test1_60min.yaml
# Time per rule: benchmarks_out/{fluid,bed,sediment}/... (Snakemake `benchmark:` files).
cases: [xie1]
threads: {fluid: 2, bed: 2, sediment: 2}
fluid:
  source: wcsph
  wcsph:
    dp: 0.01
    # explicit: Snakemake merges this file over config/config.yaml key by key, whose coarse
    # default run (3 + 1 periods) would otherwise survive (= config/flume/default.yaml)
    run: {spinup_periods: 8, stored_periods: 7, frames_per_period: 50}
sediment:
  config:
    grain: {diameter: 0.004, density: 2650.0, shape: sphere}
    contact: {dt: 4.5e-6, damping: ratio, damping_ratio_normal: 0.3, friction: 0.55}
    bed: {x0: 0.0, thickness: 0.04, far_end: wall, seed: 1, ke_threshold: 1.0e-9,
          max_settle_time: 3.0, in_water: true}
    fluid: {source: cycle, exposure: bed_following, shields_scaling: gravity_viscosity,
            lab_grain_diameter: 1.2e-4}
    freeze: {enabled: true, depth: 4.0, thaw_depth: 3.0, speed: 0.002, interval: 0.1}
  bed_extent_wavelengths: 0.75
  duration_periods: 60
  snapshots_per_period: 10
  sections_wavelengths: [0.125, 0.25, 0.375]
analysis:
  options: {final_window_periods: 5, fit_start_periods: 2}
