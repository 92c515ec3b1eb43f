# docs/studies/dem_scour_xie1.csv (sediment knobs against Xie's Zs,m, issue 6 item 1) and
# docs/studies/shortcuts_60T_dem.csv (the freeze and DEM-region shortcuts at 60 T, item 2), from
# workflow runs on ONE cached fluid field (paper.yaml's xie1 flume + near-bed closure), 60 T each:
#   snakemake --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T.yaml
#   snakemake scour_study --profile profiles/default --configfile config/paper.yaml config/knobs_xie1_60T.yaml
# (the workflow target writes the same tables to results/studies/scour_xie1.csv, shortcuts_xie1.csv).
# The committed tables were made from the runs' analysis outputs copied to docs/studies/scour_runs/
#   for s in results/analysis/xie1/*/; do n=$(basename $s); d=docs/studies/scour_runs/$n; mkdir -p $d
#     cp $s/{metrics.json,bed_profile.csv,scour_time.csv} benchmarks_out/sediment/xie1/$n.tsv $d/; done
# with the paper's-k_n point (set kn1) taken from the committed paper.yaml run of test 1, which is
# the same sediment config on the same fluid field (its fluid metrics are identical to the sweep's).
R=docs/studies/scour_runs
P=docs/results/xie1_60T_paper_closure
pt() { echo "--point $1=$2=$R/$3,$R/$3/$3.tsv"; }
python -m benchmarks study_scour --out docs/studies/dem_scour_xie1.csv --base "stiffness=k_n/16" \
  --point "stiffness=k_n (paper)=$P,$P/benchmark_sediment.tsv" \
  $(pt stiffness k_n/4 kn4) $(pt stiffness k_n/16 kn16) $(pt stiffness k_n/64 kn64) \
  $(pt damping zeta_n=0.1 kn16_zeta0.1) $(pt damping zeta_n=0.6 kn16_zeta0.6) \
  $(pt hindrance "solid_fraction_max=0" kn16_nohind) $(pt exposure none kn16_expnone) \
  $(pt freeze on kn16_freeze) $(pt noise bed_seed_2 kn16_seed2) $(pt bed_extent 0.5L kn16_bed0p5L) $(pt bed_extent 1.0L kn16_bed1p0L)
python -m benchmarks study_shortcuts --out docs/studies/shortcuts_60T_dem.csv \
  --pair "k_n/16 vs the paper's k_n=$P,$R/kn16,$P/benchmark_sediment.tsv,$R/kn16/kn16.tsv" \
  --pair "freeze (defaults) vs all grains integrated=$R/kn16,$R/kn16_freeze,$R/kn16/kn16.tsv,$R/kn16_freeze/kn16_freeze.tsv" \
  --pair "noise floor: another random bed (seed 2)=$R/kn16,$R/kn16_seed2,$R/kn16/kn16.tsv,$R/kn16_seed2/kn16_seed2.tsv" \
  --pair "DEM over 0.75 L (paper.yaml) vs 1.0 L=$R/kn16_bed1p0L,$R/kn16,$R/kn16_bed1p0L/kn16_bed1p0L.tsv,$R/kn16/kn16.tsv" \
  --pair "DEM over 0.5 L vs 1.0 L=$R/kn16_bed1p0L,$R/kn16_bed0p5L,$R/kn16_bed1p0L/kn16_bed1p0L.tsv,$R/kn16_bed0p5L/kn16_bed0p5L.tsv"
