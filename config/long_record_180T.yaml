# Long-record diagnostic (issue 5): 180 T of DEM instead of 60 T, layered over a 60 T setup, for the case whose
# 60 T hole is furthest from Xie's equilibrium (test 4: 1.33 cm of 4.0 at 60 T at paddle gain 1, 1.48 cm on the
# calibrated flume, growing linearly). Run it in its
# own working directory (same set names as the 60 T run), e.g. Xie test 4 on the calibrated flume at k_n/16
# (docs/results/xie4_180T_kn16_calibrated/):
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/height_calibration.yaml config/long_record_180T.yaml --config 'cases=[xie4]'
sediment:
  duration_periods: 180
