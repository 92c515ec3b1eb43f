# SLURM profile: `pip install snakemake-executor-plugin-slurm` (or `pip install -e ".[slurm]"`), then
#   snakemake --profile profiles/slurm --workflow-profile none --configfile config/paper.yaml
# (--workflow-profile none: Snakemake loads profiles/default, the local profile, as this workflow's
# own profile on every run, and its `cores: all` would then cap each job at the login node's cores.)
# Per-rule resources below; set your account/partition in default-resources (or export SBATCH_ACCOUNT).
# bed and sediment have no set-threads or cpus_per_task here: they run with exactly the config's
# `threads:` counts (their results depend on the count), and SLURM allocates the rule's threads.
executor: slurm
jobs: 20
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
default-resources:
  slurm_partition: "compute"
  mem_mb: 2000
  runtime: 30
  cpus_per_task: 1
set-threads:
  fluid: 8
set-resources:
  fluid:
    mem_mb: 8000
    runtime: 720
    cpus_per_task: 8
  sediment:
    mem_mb: 4000
    runtime: 720
  bed:
    mem_mb: 2000
    runtime: 60
  analysis_case:
    mem_mb: 4000
    runtime: 30
