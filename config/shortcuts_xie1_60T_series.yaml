# Issue 6, the speed target's condition: config/paper.yaml's test 1 uses two fluid shortcuts,
# 15 periods of SPH (8 spin-up + 7 stored) and the phase-averaged cycle of the 7 stored periods
# looped for the 60 T of sediment. This is their full version: the same SPH flume run on for
# 8 + 60 periods, the DEM driven by the stored time series itself (no looping), the near-bed
# closure computed from the 60-period cycle. Same bed, DEM and analysis as config/paper.yaml.
#   snakemake --profile profiles/default --configfile config/shortcuts_xie1_60T_series.yaml
# then compare with the paper.yaml run (docs/studies.md, § Shortcuts at 60 T):
#   python -m benchmarks study_shortcuts --out ... --pair "looped 7-period cycle vs 60-period
#     SPH series (60 T)=<this run's analysis dir>,docs/results/xie1_60T_paper_closure,..."
# Cost: ~4.5x the fluid periods of paper.yaml (68 instead of 15; measured 1,798 against 439 s, 4.1x), a
# ~0.55 GB field file.
cases: [xie1]
threads: {fluid: 2, bed: 2, sediment: 2}
fluid:
  source: wcsph
  wcsph:
    dp: 0.01
    run: {spinup_periods: 8, stored_periods: 60, frames_per_period: 50}
  near_bed_streaming: {model: longuet_higgins}
sediment:
  config:
    grain: {diameter: 0.004, density: 2650.0, shape: sphere}
    contact: {dt: 4.5e-6, damping: ratio, damping_ratio_normal: 0.3, friction: 0.55}
    bed: {x0: 0.0, thickness: 0.04, far_end: wall, seed: 1, ke_threshold: 1.0e-9,
          max_settle_time: 3.0, in_water: true}
    fluid: {source: series, exposure: bed_following, shields_scaling: gravity_viscosity,
            lab_grain_diameter: 1.2e-4}
  bed_extent_wavelengths: 0.75
  duration_periods: 60
  snapshots_per_period: 10
  sections_wavelengths: [0.125, 0.25, 0.375]
analysis:
  options: {final_window_periods: 5, fit_start_periods: 2}
