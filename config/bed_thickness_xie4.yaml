# Test 4 on a deep bed (issue 5; docs/results.md § bed thickness). Xie's test-4 hole is 4.0 cm, so the check
# bed_deep_enough_for_measured_Zs_m asks for 4.0 cm + 5 D = 6 cm of free grains in the scour window; paper.yaml's
# 4 cm bed has 3.7 cm and its 180 T run's hole reached 4 D over the fixed bottom row. 7 cm of bed (10,293 free grains
# for xie4, built; the DEM is expected to cost ~1.75x the 4 cm bed's, not yet run) on the calibrated flume, whose cached fluid and closure are reused:
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/height_calibration.yaml config/bed_thickness_xie4.yaml --config 'cases=[xie4]'
# (a separate file from config/bed_thickness.yaml so that tests 2-3 are not also run on 7 cm).
sediment:
  sets:
    kn16_bed7cm: {contact.dt: 1.8e-5, bed.thickness: 0.07}
