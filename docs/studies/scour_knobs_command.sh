# docs/studies/dem_scour_xie1.csv (sediment knobs against Xie's Zs,m, issue 6 item 1) and
# docs/studies/shortcuts_60T_dem.csv (the freeze and DEM-region shortcuts at 60 T, item 2), from
# workflow runs on ONE cached fluid field (paper.yaml's xie1 flume + near-bed closure), 60 T each:
#   snakemake --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T.yaml
#   snakemake --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T_bed1p0L.yaml
#   snakemake --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T_bed0p5L.yaml
# (all three in one working directory, so the fluid rule runs once), then, from that directory,
#   for s in results/analysis/xie1/*/; do n=$(basename $s); d=docs/studies/scour_runs/$n; mkdir -p $d
#     cp $s/{metrics.json,bed_profile.csv,scour_time.csv} benchmarks_out/sediment/xie1/$n.tsv $d/; done
# The paper's k_n point is the committed paper.yaml run (same config with contact.dt 4.5e-6 s).
R=docs/studies/scour_runs
P=docs/results/xie1_60T_paper_closure
pt() { echo "--point $1=$2=$R/$3,$R/$3/$3.tsv"; }
python -m benchmarks study_scour --out docs/studies/dem_scour_xie1.csv --base "stiffness=k_n/16" \
  --point "stiffness=k_n (paper)=$P,$P/benchmark_sediment.tsv" \
  $(pt stiffness k_n/4 kn4) $(pt stiffness k_n/16 kn16) $(pt stiffness k_n/64 kn64) \
  $(pt damping zeta_n=0.1 kn16_zeta0.1) $(pt damping zeta_n=0.6 kn16_zeta0.6) \
  $(pt hindrance "solid_fraction_max=0" kn16_nohind) $(pt exposure none kn16_expnone) \
  $(pt freeze on kn16_freeze) $(pt bed_extent 0.5L kn16_bed0p5L) $(pt bed_extent 1.0L kn16_bed1p0L)
python -m benchmarks study_shortcuts --out docs/studies/shortcuts_60T_dem.csv \
  --pair "freeze (defaults) vs all grains integrated (60 T, k_n/16)=$R/kn16,$R/kn16_freeze,$R/kn16/kn16.tsv,$R/kn16_freeze/kn16_freeze.tsv" \
  --pair "DEM over 0.75 L (paper.yaml) vs 1.0 L, both 4 cm (60 T, k_n/16)=$R/kn16_bed1p0L,$R/kn16,$R/kn16_bed1p0L/kn16_bed1p0L.tsv,$R/kn16/kn16.tsv" \
  --pair "DEM over 0.5 L vs 1.0 L, both 4 cm (60 T, k_n/16)=$R/kn16_bed1p0L,$R/kn16_bed0p5L,$R/kn16_bed1p0L/kn16_bed1p0L.tsv,$R/kn16_bed0p5L/kn16_bed0p5L.tsv" \
  --pair "k_n/16 (contact.dt 1.8e-5 s) vs the paper's k_n (60 T)=$P,$R/kn16,$P/benchmark_sediment.tsv,$R/kn16/kn16.tsv"
