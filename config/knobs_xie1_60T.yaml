# Issue 6: sediment knobs scored against Xie's Zs,m (item 1) and the DEM shortcuts at 60 T (item 2),
# Xie test 1, 60 T, the paper.yaml bed and near-bed closure, one knob at a time, all on ONE cached
# fluid field (paper.yaml's xie1 flume: the fluid rule runs once). Layer over paper.yaml:
#   snakemake --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T.yaml
#   snakemake scour_study --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T.yaml
# -> results/studies/scour_xie1.csv (+ .png/.pdf) and shortcuts_xie1.csv (benchmarks/study_scour.py,
# study_shortcuts.py). Base of the sweep: k_n/16 of the paper's (contact.dt 4x the paper's 4.5e-6 s;
# k_n follows Eq. 16 with the same dt_ratio, so Δt/Δt_c and hence the restitution error stay the
# paper's), 3.7x cheaper than the paper's k_n (set kn1, ~30 min of DEM on 2 cores) and -2.2 % on Zs,m.
# Committed results: docs/studies.md § Sediment knobs against Xie (docs/studies/dem_scour_xie1.csv).
cases: [xie1]
sediment:
  sets:
    kn1:             {contact.dt: 4.5e-6}      # the paper's k_n = config/paper.yaml's set
    kn4:             {contact.dt: 9.0e-6}
    kn16:            {contact.dt: 1.8e-5}
    kn64:            {contact.dt: 3.6e-5}
    kn16_zeta0.1:    {contact.dt: 1.8e-5, contact.damping_ratio_normal: 0.1}
    kn16_zeta0.6:    {contact.dt: 1.8e-5, contact.damping_ratio_normal: 0.6}
    kn16_nohind:     {contact.dt: 1.8e-5, fluid.solid_fraction_max: 0.0}
    kn16_expnone:    {contact.dt: 1.8e-5, fluid.exposure: none}
    kn16_freeze:     {contact.dt: 1.8e-5, freeze.enabled: true}
    kn16_seed2:      {contact.dt: 1.8e-5, bed.seed: 2}      # the noise floor: another random bed
    kn16_bed0p5L:    {contact.dt: 1.8e-5, bed_extent_wavelengths: 0.5}
    kn16_bed1p0L:    {contact.dt: 1.8e-5, bed_extent_wavelengths: 1.0}
scour_study:
  case: xie1
  base: kn16
  points:
    kn1: [stiffness, k_n (paper)]
    kn4: [stiffness, k_n/4]
    kn16: [stiffness, k_n/16]
    kn64: [stiffness, k_n/64]
    kn16_zeta0.1: [damping, zeta_n=0.1]
    kn16_zeta0.6: [damping, zeta_n=0.6]
    kn16_nohind: [hindrance, solid_fraction_max=0]
    kn16_expnone: [exposure, none]
    kn16_freeze: [freeze, "on"]
    kn16_seed2: [noise, bed_seed_2]
    kn16_bed0p5L: [bed_extent, 0.5L]
    kn16_bed1p0L: [bed_extent, 1.0L]
  pairs:
    "k_n/16 vs the paper's k_n": [kn1, kn16]
    "freeze (defaults) vs all grains integrated": [kn16, kn16_freeze]
    "noise floor: another random bed (seed 2)": [kn16, kn16_seed2]
    "DEM over 0.75 L (paper.yaml) vs 1.0 L": [kn16_bed1p0L, kn16]
    "DEM over 0.5 L vs 1.0 L": [kn16_bed1p0L, kn16_bed0p5L]
