# breakwater-scour workflow: fluid → bed → sediment → analysis → figures → report (DESIGN §2).
#
#   snakemake --profile profiles/default                        # default: config/config.yaml
#   snakemake --profile profiles/default --configfile config/paper.yaml
#   snakemake --profile profiles/slurm --configfile config/paper.yaml   (cluster)
#   snakemake --report report.html
#
# Each solver rule gets its stage's config section through params (a changed parameter reruns
# exactly what depends on it) plus a hash of that stage's sources; a sediment sweep never reruns
# the fluid rule, whose params hold only the fluid section and the case.
import json
from pathlib import Path

from snakemake.utils import validate

configfile: "config/config.yaml"
validate(config, "config/schema/config.schema.yaml")

include: "rules/common.smk"
include: "rules/stages.smk"
include: "rules/studies.smk"

rule all:
    input:
        ALL_TARGETS,
    default_target: True
