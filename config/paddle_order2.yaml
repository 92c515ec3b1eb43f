# Second-order paddle (Madsen 1971, REFERENCE G3; fluid_stage/wave_theory.py
# piston_second_order_amplitude): the piston also moves at 2 omega so that the free second
# harmonic a first-order paddle sheds (0.5 / 4 / 7 / 14 % of the first harmonic for Xie 1-4,
# docs/flume.md) is not generated. The first harmonic, and so config/height_calibration.yaml's
# gains, are unchanged. Used for the test-4 A/B of docs/results.md § A second-order paddle:
#   snakemake results/analysis/xie4/kn16_bed7cm/metrics.json --profile profiles/default \
#     --configfile config/paper.yaml config/kn16.yaml config/height_calibration.yaml \
#     config/bed_thickness_xie4.yaml config/paddle_order2.yaml --config 'cases=[xie4]'
fluid:
  wcsph:
    wavemaker:
      order: 2
