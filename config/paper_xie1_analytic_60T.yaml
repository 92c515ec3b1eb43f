# issue 6 shortcut "analytic fluid instead of SPH" at 60 T on config/paper.yaml's xie1 bed and DEM
#   snakemake --profile profiles/default --configfile config/paper.yaml config/paper_xie1_analytic_60T.yaml --config 'cases=[xie1]'
fluid:
  source: analytic
  analytic: {periods: 2, frames_per_period: 50}
  near_bed_streaming: {model: none}
