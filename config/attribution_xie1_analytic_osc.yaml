# The other half of config/attribution_xie1.yaml's swap (see its header for the two input files):
# the linear analytic field's oscillation with the SPH flume + closure's period mean (the closure's drift).
#   python -m fluid_stage swap-mean --oscillation results/swap/A.nc --mean results/swap/S.nc \
#       --out results/swap/xie1-analytic-osc-sph-mean.nc
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/attribution_xie1_analytic_osc.yaml
cases: [xie1]
fluid:
  source: file
  files: {xie1: results/swap/xie1-analytic-osc-sph-mean.nc}
  near_bed_streaming: {model: none}
