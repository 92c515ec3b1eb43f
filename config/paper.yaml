# Xie (1981) tests 1-4 at the paper's settings (paper Table 2; 60 T of sediment at dt = 4.5e-6 s).
#   snakemake --profile profiles/default --configfile config/paper.yaml      (long: hours on 2 cores)
#   snakemake --profile profiles/slurm --workflow-profile none --configfile config/paper.yaml   (cluster)
cases: [xie1, xie2, xie3, xie4]
threads: {fluid: 2, bed: 2, sediment: 2}
fluid:
  source: wcsph
  wcsph:
    dp: 0.01
    run: {spinup_periods: 8, stored_periods: 7, frames_per_period: 50}   # = config/flume/default.yaml
  # the Longuet-Higgins drift of the 0.6-1 mm Stokes layer, which dp = 0.01 m cannot resolve, from the
  # field's own oscillation (fluid_stage/streaming_closure.py; docs/flume.md): xie1 Zs,m -48 % without, -13 % with
  # (those numbers with the closure's earlier bed row, inner_profile: always; the defaults are now auto,
  # docs/flume.md § The bed row, and progressive_smoothing_wavelengths 0.25, and a change of them reruns the
  # closure and the sediment, not the fluid; with both and config/kn16.yaml xie1 is +7.3 %,
  # docs/results/xie1_60T_kn16_calibrated_closure_prog25)
  near_bed_streaming: {model: longuet_higgins}
sediment:
  config:
    grain: {diameter: 0.004, density: 2650.0, shape: sphere}
    contact: {dt: 4.5e-6, damping: ratio, damping_ratio_normal: 0.3, friction: 0.55}
    bed: {x0: 0.0, thickness: 0.04, far_end: wall, seed: 1, ke_threshold: 1.0e-9,
          max_settle_time: 3.0, in_water: true}
    fluid: {source: cycle, exposure: bed_following, shields_scaling: gravity_viscosity,
            lab_grain_diameter: 1.2e-4}
  bed_extent_wavelengths: 0.75
  duration_periods: 60
  snapshots_per_period: 10
  sections_wavelengths: [0.125, 0.25, 0.375]
analysis:
  options: {final_window_periods: 5, fit_start_periods: 2}
