# Attribution of test 1's depth on the SPH flume with the fixed closure bed row (issue 5; docs/results.md,
# § The four tests with the fixed closure bed row): SPH + closure digs 1.60 cm at 60 T where the linear analytic
# field digs 1.21 cm on the same bed and DEM (1.19 cm at the paper's k_n). The same bed and DEM (config/paper.yaml + config/kn16.yaml, 60 T)
# driven by the SPH's oscillation with the analytic period mean (fluid_stage/field_swap.py); the other half
# of the swap is config/attribution_xie1_analytic_osc.yaml. The two files (each made by the workflow in its
# own directory):
#   S = SPH flume + closure: snakemake results/fluid_closed/xie1-lh110dcea0f3.nc
#       --profile profiles/default --configfile config/paper.yaml config/kn16.yaml <overlay>
#       where <overlay> is a YAML file with fluid: {near_bed_streaming: {inner_profile: auto,
#       progressive_smoothing_wavelengths: 0.0}}: the closure this attribution used (the file was
#       xie1-lhd380bdab06.nc before the progressive key existed; today's defaults give xie1-lhe7ae77aaf7.nc)
#   A = linear analytic field + Longuet-Higgins streaming: snakemake results/fluid/xie1.nc
#       --profile profiles/default --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml
#       config/kn16.yaml
# then, in the directory of this run, with S and A copied to results/swap/:
#   python -m fluid_stage swap-mean --oscillation results/swap/S.nc --mean results/swap/A.nc \
#       --out results/swap/xie1-sph-osc-analytic-mean.nc
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/attribution_xie1.yaml
cases: [xie1]
fluid:
  source: file
  files: {xie1: results/swap/xie1-sph-osc-analytic-mean.nc}
  near_bed_streaming: {model: none}
