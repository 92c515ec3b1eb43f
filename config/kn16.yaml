# The k_n/16 DEM set alone (contact.dt 1.8e-5 s, 4x the paper's; Eq. 16 keeps Δt/Δt_c): the cheap
# base of config/knobs_xie1_60T.yaml, for diagnostics on other cases and fluids, e.g. issue 5's
# long-wave question (SPH + closure against the analytic field, same DEM):
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml --config 'cases=[xie3]'
#   snakemake --profile profiles/default --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml \
#       config/kn16.yaml --config 'cases=[xie3]'        (in another working directory)
sediment:
  sets:
    kn16: {contact.dt: 1.8e-5}
