# A second random bed (bed.seed 2) for the current setup's 60 T runs: how far one bed
# realisation moves Zs,m on the SPH flume + closure (the flat-bed reruns moved it by about
# ±10 % from the stepped beds, docs/results.md). Same sets as config/kn16.yaml,
# config/bed_thickness.yaml and config/bed_thickness_xie4.yaml, seed 2. Use with those files:
#   snakemake results/analysis/xie3/kn16_bed6cm_seed2/metrics.json --profile profiles/default \
#     --configfile config/paper.yaml config/kn16.yaml config/height_calibration.yaml \
#                  config/bed_thickness.yaml config/bed_seed2.yaml --config 'cases=[xie3]'
# Results (docs/results.md § A second bed): against seed 1 the 60 T Zs,m moves by +8.3, -5.2, -0.8 and -2.4 %
# (tests 1-4: 1.388, 2.870, 1.992, 1.914 cm); no goal-7 verdict changes.
sediment:
  sets:
    kn16_seed2:        {contact.dt: 1.8e-5, bed.seed: 2}
    kn16_bed6cm_seed2: {contact.dt: 1.8e-5, bed.thickness: 0.06, bed.seed: 2}
    kn16_bed7cm_seed2: {contact.dt: 1.8e-5, bed.thickness: 0.07, bed.seed: 2}
