# docs/studies/shortcuts_60T.csv: paper.yaml's fluid shortcuts (15 periods of SPH, the 7-period
# cycle looped) against their full version (68 periods, the 60-period series), both at 60 T on
# paper.yaml's bed and DEM. The runs:
#   snakemake --profile profiles/default --configfile config/paper.yaml --config 'cases=[xie1]'
#     -> docs/results/xie1_60T_paper_closure/
#   snakemake --profile profiles/default --configfile config/shortcuts_xie1_60T_series.yaml
#     -> docs/results/xie1_60T_series_closure/
python -m benchmarks study_shortcuts --out docs/studies/shortcuts_60T.csv --pair "looped 7-period cycle + 15-period fluid vs 60-period SPH series (60 T; paper.yaml test 1)=docs/results/xie1_60T_series_closure,docs/results/xie1_60T_paper_closure,docs/results/xie1_60T_series_closure/benchmark_fluid.tsv+docs/results/xie1_60T_series_closure/benchmark_sediment.tsv,docs/results/xie1_60T_paper_closure/benchmark_fluid.tsv+docs/results/xie1_60T_paper_closure/benchmark_sediment.tsv"
