# Issue 6 item 2, the freeze shortcut against the full run: Xie 1, analytic fluid (linear
# standing wave + Longuet-Higgins streaming), the paper.yaml bed (0.75 L x 4 cm), 7 T of DEM
# at dt = 4.5e-6 s, default and velocity Shields scaling, freeze off / on (defaults: depth
# 4 D, thaw 3 D, rest 2 mm/s, checks every 0.1 s).
#   snakemake --profile profiles/default --configfile config/freeze_xie1_analytic.yaml
cases: [xie1]
threads: {fluid: 1, bed: 2, sediment: 1}
fluid:
  source: analytic
  analytic: {periods: 2, frames_per_period: 50}
sediment:
  config:
    grain: {diameter: 0.004, density: 2650.0, shape: sphere}
    contact: {dt: 4.5e-6, damping: ratio, damping_ratio_normal: 0.3, friction: 0.55}
    bed: {x0: 0.0, x1: 1.2838, thickness: 0.04, far_end: wall, seed: 1, ke_threshold: 1.0e-9,
          max_settle_time: 2.0, in_water: true}
    fluid: {source: cycle, exposure: bed_following, shields_scaling: gravity_viscosity,
            lab_grain_diameter: 1.2e-4}
  bed_extent_wavelengths: null
  duration_periods: 7
  snapshots_per_period: 10
  sections_wavelengths: [0.125, 0.25]
  sets:
    full: {}
    frozen: {freeze.enabled: true}
    full_velocity: {fluid.shields_scaling: velocity}
    frozen_velocity: {fluid.shields_scaling: velocity, freeze.enabled: true}
    frozen_still: {freeze.enabled: true, freeze.speed: 1.0e-5}
    frozen_still_velocity: {fluid.shields_scaling: velocity, freeze.enabled: true,
                            freeze.speed: 1.0e-5}
    frozen6: {freeze.enabled: true, freeze.depth: 6.0, freeze.thaw_depth: 5.0}
    frozen6_velocity: {fluid.shields_scaling: velocity, freeze.enabled: true,
                       freeze.depth: 6.0, freeze.thaw_depth: 5.0}
analysis:
  options: {final_window_periods: 2, fit_start_periods: 1}
