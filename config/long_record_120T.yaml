# Long-record diagnostic (issue 5): 120 T of DEM instead of 60 T, layered over a 60 T setup. Run it in its own
# working directory (same set names as the 60 T run, so it would replace that run's outputs), e.g. Xie test 3 on
# the calibrated flume at k_n/16 (docs/results/xie3_120T_kn16_calibrated/):
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/height_calibration.yaml config/long_record_120T.yaml --config 'cases=[xie3]'
sediment:
  duration_periods: 120
