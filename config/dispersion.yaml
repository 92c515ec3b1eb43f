# Turbulent dispersion on tests 1 and 4 (the shortest and the longest wave): the current setup with the random
# walk of the vertical fluid velocity switched on (fluid.turbulent_dispersion.model: langevin,
# sediment_stage/kernels.py dispersion_update). Under gravity_viscosity scaling u*/w_s is the lab sand's
# (1.56 for the paper's Table 1 u*: suspension expected), but the stored SPH field has no turbulence at the
# grain scale, so without the walk no grain of any run is suspended. It asks whether suspension changes the
# depth of the hole and its dependence on kh. Over the cached fluid and closure of the current setup
# (docs/results.md § Turbulent dispersion):
#   snakemake results/analysis/xie1/kn16_disp/metrics.json results/analysis/xie4/kn16_disp/metrics.json \
#       [results/analysis/xie{1,4}/kn16_disp_seed2/metrics.json] \
#       --rerun-triggers mtime --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/height_calibration.yaml config/dispersion.yaml --config 'cases=[xie1,xie4]'
sediment:
  sets:
    kn16_disp: {contact.dt: 1.8e-5, fluid.turbulent_dispersion.model: langevin}
    # the same with another stream of normal numbers: how much of a difference is the walk's noise
    kn16_disp_seed2: {contact.dt: 1.8e-5, fluid.turbulent_dispersion.model: langevin,
                      fluid.turbulent_dispersion.seed: 2}
