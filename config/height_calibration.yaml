# Wave-height calibration of the SPH flume (fluid_stage.flume, key wavemaker.height_gain), as in a
# physical flume: the paddle is driven for gain * H so that the incident wave over the test section
# (gauges within 1 L of the wall) is the case's H. gain = 1 / (incident H over H) measured by the
# default-resolution validation runs at gain 1 (docs/validation/flume_<case>_follow.json,
# incident_H_over_H): xie1 1.023, xie2 0.984, xie3 0.929, xie4 0.892. Calibrated where the incident
# height misses H by more than 5 % (xie3 -7.1 %, xie4 -10.8 %); xie1 (+2.3 %) and xie2 (-1.6 %) are
# within that and keep gain 1, so their fluid configs and cached fluid files are unchanged.
#   snakemake --profile profiles/default --configfile config/paper.yaml config/height_calibration.yaml
fluid:
  wcsph:
    wavemaker:
      height_gain: {xie3: 1.076, xie4: 1.121}
