# The second-order paddle (config/paddle_order2.yaml's wavemaker.order 2) with its own wave-height
# calibration. At config/height_calibration.yaml's gains the order-2 paddle's incident wave is
# 1.029 H (xie3) and 1.039 H (xie4) (docs/validation/flume_xie{3,4}_order2_calibrated_raw.json,
# incident_H_over_H), so the gains are set to old gain / that ratio: xie3 1.076/1.0293 = 1.045,
# xie4 1.121/1.0389 = 1.079. xie2 (1.016 H at gain 1) is inside the 5 % band and keeps gain 1, as
# in height_calibration.yaml. Measured with these gains: 1.000 H (xie3), 0.998 H (xie4)
# (docs/validation/flume_xie3_order2_gain1.045_raw.json, flume_xie4_order2_gain1.079_raw.json). xie1 has
# no order-2 run. Use in place of height_calibration.yaml:
#   snakemake results/analysis/xie4/kn16_bed7cm/metrics.json --profile profiles/default \
#     --configfile config/paper.yaml config/kn16.yaml config/height_calibration_order2.yaml \
#     config/bed_thickness_xie4.yaml --config 'cases=[xie4]'
fluid:
  wcsph:
    wavemaker:
      order: 2
      height_gain: {xie3: 1.045, xie4: 1.079}
