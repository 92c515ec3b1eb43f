# Issue 6 item 1, sediment knobs scored against Xie's Zs,m (test 1, 60 T, the paper.yaml bed and
# near-bed closure), one knob at a time, all on ONE cached fluid field (the paper.yaml xie1 flume).
# Layer over paper.yaml:
#   snakemake --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T.yaml
# Base of the sweep: k_n/16 of the paper's (contact.dt 4x the paper's 4.5e-6 s; k_n follows Eq. 16
# with the same dt_ratio, so Δt/Δt_c and hence the restitution error stay the paper's). The paper's
# k_n itself is the committed paper.yaml run (docs/results/xie1_60T_paper_closure/), the same
# config with contact.dt 4.5e-6. Scored by `python -m benchmarks study_scour` (docs/studies.md).
# The bed-extent shortcut (a global key, not a set key) runs in config/knobs_xie1_60T_bed*.yaml.
cases: [xie1]
sediment:
  sets:
    kn16:            {contact.dt: 1.8e-5}
    kn64:            {contact.dt: 3.6e-5}
    kn4:             {contact.dt: 9.0e-6}
    kn16_zeta0.1:    {contact.dt: 1.8e-5, contact.damping_ratio_normal: 0.1}
    kn16_zeta0.6:    {contact.dt: 1.8e-5, contact.damping_ratio_normal: 0.6}
    kn16_freeze:     {contact.dt: 1.8e-5, freeze.enabled: true}
    kn16_nohind:     {contact.dt: 1.8e-5, fluid.solid_fraction_max: 0.0}
    kn16_expnone:    {contact.dt: 1.8e-5, fluid.exposure: none}
