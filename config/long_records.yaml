# Long records by extension (issue 5): the k_n/16 DEM set for 60 T, then continued to 120 T and 180 T
# (sediment_stage run --extend-from; each set `extends` the one before, so the three records cost one
# 180 T run, and the 120 T and 180 T files equal uninterrupted runs of that length). The paper: "for lower
# h/L the numerical model needs more simulation time" than its 60 T; Xie's Zs,m are equilibrium depths.
# Layer it over config/paper.yaml (and config/height_calibration.yaml for the calibrated flume), e.g.
#   snakemake --profile profiles/default --configfile config/paper.yaml config/height_calibration.yaml \
#       config/long_records.yaml --config 'cases=[xie4]'
sediment:
  sets:
    kn16:      {contact.dt: 1.8e-5}
    kn16_120T: {contact.dt: 1.8e-5, duration_periods: 120, extends: kn16}
    kn16_180T: {contact.dt: 1.8e-5, duration_periods: 180, extends: kn16_120T}
