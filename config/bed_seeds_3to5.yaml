# More random beds (bed.seed 3, 4, 5) for tests 1 and 2 at 60 T, the two tests that meet goal 7
# (Zs,m within +-15 % of Xie) on seeds 1 and 2: whether they meet it on every bed, and the
# bed-to-bed spread from more than one pair (docs/results.md § More beds for tests 1 and 2).
# Result (2026-12-25, znver3 host): test 2 within +-15 % on all five beds (mean +6.4 %), test 1 on
# two of five (beds 3-5 +15.1, +22.8, +15.4 %; mean +11.7 %).
# Same sets as config/kn16.yaml and config/bed_thickness.yaml with other seeds. Use with those files:
#   snakemake results/analysis/xie1/kn16_seed3/metrics.json --profile profiles/default \
#     --configfile config/paper.yaml config/kn16.yaml config/height_calibration.yaml \
#                  config/bed_seeds_3to5.yaml --config 'cases=[xie1]'
#   snakemake results/analysis/xie2/kn16_bed6cm_seed3/metrics.json --profile profiles/default \
#     --configfile config/paper.yaml config/kn16.yaml config/height_calibration.yaml \
#                  config/bed_thickness.yaml config/bed_seeds_3to5.yaml --config 'cases=[xie2]'
# Tests 3 (6 cm bed, the kn16_bed6cm_seed* sets, config/bed_thickness.yaml) and 4 (7 cm bed, the
# kn16_bed7cm_seed* sets, config/bed_thickness_xie4.yaml) the same way, for five-bed means of all four.
# Result (2026-12-25, znver3 host): test 3 on beds 3-5 -21.7, -23.1, -24.2 % (mean of five -25.2 %),
# test 4 on beds 3-5 -55.3, -52.4, -54.0 % (mean of five -53.0 %).
sediment:
  sets:
    kn16_seed3:        {contact.dt: 1.8e-5, bed.seed: 3}
    kn16_seed4:        {contact.dt: 1.8e-5, bed.seed: 4}
    kn16_seed5:        {contact.dt: 1.8e-5, bed.seed: 5}
    kn16_bed6cm_seed3: {contact.dt: 1.8e-5, bed.thickness: 0.06, bed.seed: 3}
    kn16_bed6cm_seed4: {contact.dt: 1.8e-5, bed.thickness: 0.06, bed.seed: 4}
    kn16_bed6cm_seed5: {contact.dt: 1.8e-5, bed.thickness: 0.06, bed.seed: 5}
    kn16_bed7cm_seed3: {contact.dt: 1.8e-5, bed.thickness: 0.07, bed.seed: 3}
    kn16_bed7cm_seed4: {contact.dt: 1.8e-5, bed.thickness: 0.07, bed.seed: 4}
    kn16_bed7cm_seed5: {contact.dt: 1.8e-5, bed.thickness: 0.07, bed.seed: 5}
