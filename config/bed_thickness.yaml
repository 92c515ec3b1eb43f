# Bed-thickness check for the long records (issue 5): the paper.yaml bed is 4 cm thick, 3.7 cm of free grains
# over the fixed rough row in the scour window: less than Xie's test-4 hole (4.0 cm) and 1.3x tests 2-3's
# (2.8 cm), and in the long test-3
# and test-4 runs the grains in the hole move down to the row above the fixed bottom. The same k_n/16 sets on
# a 6 cm bed, 60 T and (by extension) 120 and 180 T, against the 4 cm runs; test 4 on a 7 cm bed in
# config/bed_thickness_xie4.yaml.
# Result with the closure of the time (docs/results.md, History, the bed-thickness bullet): the thin bed's holes
# run ahead once they near its floor: at 120 T
# test 3 is 2.31 cm on 4 cm and 2.09 on 6 cm, test 2 3.75 cm (+34 %, its hole at the floor) and 2.83 cm (+1.2 %
# of Xie); at 180 T test 3 is 2.69 cm on 4 cm and 2.41 cm (-13.9 %) on 6 cm. With the current closure
# (§ Beds deep enough for the hole) on 6 cm: test 3 1.81 / 2.54 / 2.86 cm at 60 / 120 / 180 T, test 2
# 2.72 / 3.58 / 4.02 cm. Layer it over config/paper.yaml,
# e.g. test 3 on the calibrated flume (the cached fluid and closure of that run are reused; only the bed and the
# DEM run):
#   snakemake --profile profiles/default --configfile config/paper.yaml config/height_calibration.yaml \
#       config/bed_thickness.yaml --config 'cases=[xie3]'
sediment:
  sets:
    kn16_bed6cm:      {contact.dt: 1.8e-5, bed.thickness: 0.06}
    kn16_bed6cm_120T: {contact.dt: 1.8e-5, bed.thickness: 0.06, duration_periods: 120, extends: kn16_bed6cm}
    kn16_bed6cm_180T: {contact.dt: 1.8e-5, bed.thickness: 0.06, duration_periods: 180, extends: kn16_bed6cm_120T}
