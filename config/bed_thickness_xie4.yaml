# Test 4 on a deep bed (issue 5; docs/results.md § bed thickness). Xie's test-4 hole is 4.0 cm, so the check
# bed_deep_enough_for_measured_Zs_m asks for 4.0 cm + 5 D = 6 cm of free grains in the scour window; paper.yaml's
# 4 cm bed has 3.7 cm and its 180 T run's hole reached 4 D over the fixed bottom row. 7 cm of bed (10,293 free grains
# for xie4) on the calibrated flume, whose cached fluid and closure are reused:
#   snakemake --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/height_calibration.yaml config/bed_thickness_xie4.yaml --config 'cases=[xie4]'
# (a separate file from config/bed_thickness.yaml so that tests 2-3 are not also run on 7 cm).
# Result on the calibrated SPH flume with the current closure (docs/results.md § Status): 1.80 cm at 60 T (-55.1 % of
# Xie; 1.84 cm on the 4 cm bed), 12.2 D of bed left under the hole, still growing; 2.55 cm at 120 T (-36.3 %);
# 3.00 cm at 180 T (-25.1 %), the equilibrium identified: S_eq = 0.598 H = 3.29 cm (-17.7 %), T_s = 79 T.
# The _120T and _180T sets extend the 60 T run (sediment_stage run --extend-from). On the analytic field
# (no SPH: the DEM alone, 4,511 s for the 60 T leg on 2 cores), target the sets one after another:
#   snakemake results/analysis/xie4/kn16_bed7cm_120T/metrics.json --profile profiles/default \
#       --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml config/bed_thickness_xie4.yaml --config 'cases=[xie4]'
sediment:
  sets:
    kn16_bed7cm:      {contact.dt: 1.8e-5, bed.thickness: 0.07}
    kn16_bed7cm_120T: {contact.dt: 1.8e-5, bed.thickness: 0.07, duration_periods: 120, extends: kn16_bed7cm}
    kn16_bed7cm_180T: {contact.dt: 1.8e-5, bed.thickness: 0.07, duration_periods: 180, extends: kn16_bed7cm_120T}
