# Grain friction (Eq. 15's mu, the paper's 0.55) on the exact linear field with 8 mm grains: does the
# flank balance set the sediment model's equilibrium S_eq ~ 0.65 A (docs/results.md § The four tests with
# an 8 mm grain on the exact linear field)? The same 10 cm bed seed and DEM as set d8mm_bed10cm, with mu
# lowered to 0.3 and raised to 0.8 (the bed is settled with the set's own mu, so its file differs).
# In a run directory of its own, for a case N:
#   snakemake results/analysis/xieN/d8mm_bed10cm_mu03/metrics.json results/analysis/xieN/d8mm_bed10cm_mu08/metrics.json \
#       --profile profiles/default --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml config/kn16.yaml \
#       config/grain_size.yaml config/friction.yaml --config 'cases=[xieN]'
sediment:
  sets:
    d8mm_bed10cm_mu03: {grain.diameter: 0.008, contact.dt: 3.6e-5, contact.friction: 0.3, bed.thickness: 0.10,
                        duration_periods: 120}
    d8mm_bed10cm_mu08: {grain.diameter: 0.008, contact.dt: 3.6e-5, contact.friction: 0.8, bed.thickness: 0.10,
                        duration_periods: 120}
