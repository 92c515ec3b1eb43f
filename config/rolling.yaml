# Rolling resistance (contact.rolling_friction, EPSD2; not in the paper, whose discs roll freely) on the
# exact linear field with 8 mm grains: does the flank balance set the sediment model's equilibrium
# S_eq ~ 0.65 A (docs/results.md § The four tests with an 8 mm grain on the exact linear field)?
# mu_r = 0.2 raises the discs' repose from 16.5-18.3 deg to 24.8-29.2 deg (seeds 0-3; tests/test_dem_heap.py
# checks seed 0), near that of natural sand (30-34 deg). The same bed seed, DEM and grain as set d8mm_bed10cm; the bed is settled with the moment.
# In a run directory of its own, for a case N:
#   snakemake results/analysis/xieN/d8mm_bed10cm_mur02/metrics.json --profile profiles/default \
#       --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml config/kn16.yaml \
#       config/grain_size.yaml config/rolling.yaml --config 'cases=[xieN]'
sediment:
  sets:
    d8mm_bed10cm_mur02: {grain.diameter: 0.008, contact.dt: 3.6e-5, contact.rolling_friction: 0.2,
                         bed.thickness: 0.10, duration_periods: 120}
    d8mm_bed10cm_mur02_180T: {grain.diameter: 0.008, contact.dt: 3.6e-5, contact.rolling_friction: 0.2,
                              bed.thickness: 0.10, duration_periods: 180, extends: d8mm_bed10cm_mur02}
    # the same on another random bed (bed.seed 2, as set d8mm_bed10cm_seed2 without the moment)
    d8mm_bed10cm_mur02_seed2: {grain.diameter: 0.008, contact.dt: 3.6e-5, contact.rolling_friction: 0.2,
                               bed.thickness: 0.10, bed.seed: 2, duration_periods: 120}
    d8mm_bed10cm_mur02_seed2_180T: {grain.diameter: 0.008, contact.dt: 3.6e-5, contact.rolling_friction: 0.2,
                                    bed.thickness: 0.10, bed.seed: 2, duration_periods: 180,
                                    extends: d8mm_bed10cm_mur02_seed2}
