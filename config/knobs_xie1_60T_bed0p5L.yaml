# Issue 6 item 2, the DEM-region shortcut at 60 T: the paper.yaml bed (0.75 L x 4 cm) against a
# bed of 0.5 L x 4 cm, both at the k_n/16 base of config/knobs_xie1_60T.yaml (same fluid file).
#   snakemake --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T_bed0p5L.yaml
cases: [xie1]
sediment:
  bed_extent_wavelengths: 0.5
  sets:
    kn16_bed0p5L: {contact.dt: 1.8e-5}
