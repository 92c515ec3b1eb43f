# A second random bed (bed.seed 2) for the current setup's 60 T runs: how far one bed
# realisation moves Zs,m on the SPH flume + closure (the flat-bed reruns moved it by about
# ±10 % from the stepped beds, docs/results.md). Same sets as config/kn16.yaml,
# config/bed_thickness.yaml and config/bed_thickness_xie4.yaml, seed 2. Use with those files:
#   snakemake results/analysis/xie3/kn16_bed6cm_seed2/metrics.json --profile profiles/default \
#     --configfile config/paper.yaml config/kn16.yaml config/height_calibration.yaml \
#                  config/bed_thickness.yaml config/bed_seed2.yaml --config 'cases=[xie3]'
sediment:
  sets:
    kn16_seed2:        {contact.dt: 1.8e-5, bed.seed: 2}
    kn16_bed6cm_seed2: {contact.dt: 1.8e-5, bed.thickness: 0.06, bed.seed: 2}
    kn16_bed7cm_seed2: {contact.dt: 1.8e-5, bed.thickness: 0.07, bed.seed: 2}
