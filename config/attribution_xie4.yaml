# Attribution of test 4's scour deficit on the SPH flume (issue 5; docs/results.md, test 4): the
# same bed and DEM (config/paper.yaml + config/kn16.yaml, 60 T) driven by a field that takes its
# oscillation from one file and its period mean from the other (fluid_stage/field_swap.py).
# The two files (each made by the workflow in its own directory):
#   S = calibrated SPH flume + closure: snakemake results/fluid_closed/xie4-lh8be0f93f36.nc
#       --profile profiles/default --configfile config/paper.yaml config/kn16.yaml
#       config/height_calibration.yaml <overlay>
#       where <overlay> is a YAML file with fluid: {near_bed_streaming: {inner_profile: always,
#       progressive_smoothing_wavelengths: 0.0}}: the closure (old bed row) this attribution used (the file
#       was xie4-lhe26ba43316.nc before those keys existed; today's defaults give xie4-lhe7ae77aaf7.nc)
#   A = linear analytic field + Longuet-Higgins streaming: snakemake results/fluid/xie4.nc
#       --profile profiles/default --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml
#       config/kn16.yaml 
# then, in the directory of this run, with S and A copied to results/swap/:
#   python -m fluid_stage swap-mean --oscillation results/swap/S.nc --mean results/swap/A.nc \
#       --out results/swap/xie4-sph-osc-analytic-mean.nc
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/attribution_xie4.yaml
# The other half of the swap (A's oscillation, S's mean) is config/attribution_xie4_analytic_osc.yaml;
# S's first harmonic alone with A's mean is config/attribution_xie4_osc1.yaml.
cases: [xie4]
fluid:
  source: file
  files: {xie4: results/swap/xie4-sph-osc-analytic-mean.nc}
  near_bed_streaming: {model: none}
