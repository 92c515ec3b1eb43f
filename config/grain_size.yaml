# A coarser representative grain: 8 mm instead of 4 mm, the same lab grain (0.12 mm) and
# gravity_viscosity scaling, so the bed's clock (sediment_stage/similarity.py) doubles: 66.7 lab
# periods per model period against 33.3. The contact step is doubled with the diameter (the grain's
# own time D_m/sqrt(g D_l) doubles), so the contacts are the 4 mm runs' in grain units. It asks whether
# the hole grows twice as fast per period, whether its equilibrium depth depends on the grain, and
# (tests 1-4 on the 10 cm bed) whether the grain changes the trend of the equilibrium with kh.
# Over the cached fluid and closure of the current setup (docs/results.md § A coarser grain):
#   snakemake results/analysis/xie2/d8mm_bed6cm/metrics.json results/analysis/xie2/d8mm_bed10cm{,_seed2}/metrics.json \
#       --rerun-triggers mtime --profile profiles/default --configfile config/paper.yaml config/kn16.yaml \
#       config/height_calibration.yaml config/grain_size.yaml --config 'cases=[xie2]'
#   snakemake results/analysis/xie{1,3,4}/d8mm_bed10cm/metrics.json --rerun-triggers mtime --profile profiles/default \
#       --configfile config/paper.yaml config/kn16.yaml config/height_calibration.yaml config/grain_size.yaml \
#       --config 'cases=[xie1,xie3,xie4]'
#   (then results/analysis/xieN/d8mm_bed10cm_180T/metrics.json for N = 1-4, the same command, for the
#   equilibria: docs/results/xie{1,2,3,4}_180T_d8mm_bed10cm_calibrated_closure_prog25)
# The same DEM on the exact linear field (the sediment model's own kh trend, docs/results.md § The four tests
# with an 8 mm grain on the exact linear field), in a run directory of its own, for N = 1..4:
#   snakemake results/analysis/xieN/d8mm_bed10cm/metrics.json results/analysis/xieN/d8mm_bed10cm_180T/metrics.json \
#       --profile profiles/default --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml config/kn16.yaml \
#       config/grain_size.yaml --config 'cases=[xieN]'
sediment:
  sets:
    d8mm_bed6cm:  {grain.diameter: 0.008, contact.dt: 3.6e-5, bed.thickness: 0.06, duration_periods: 90}
    d8mm_bed10cm: {grain.diameter: 0.008, contact.dt: 3.6e-5, bed.thickness: 0.10, duration_periods: 120}
    # continued to 180 T (sediment_stage run --extend-from): for a test whose 120 T record does not fix S_eq
    d8mm_bed10cm_180T: {grain.diameter: 0.008, contact.dt: 3.6e-5, bed.thickness: 0.10, duration_periods: 180,
                        extends: d8mm_bed10cm}
    # the same on another random bed: the seed-to-seed spread of the 8 mm equilibrium
    d8mm_bed10cm_seed2: {grain.diameter: 0.008, contact.dt: 3.6e-5, bed.thickness: 0.10, bed.seed: 2,
                         duration_periods: 120}
    # and continued to 180 T: the bed-to-bed spread of the equilibrium itself
    d8mm_bed10cm_seed2_180T: {grain.diameter: 0.008, contact.dt: 3.6e-5, bed.thickness: 0.10, bed.seed: 2,
                              duration_periods: 180, extends: d8mm_bed10cm_seed2}
