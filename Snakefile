# breakwater-scour workflow: fluid → bed → sediment → analysis → figures → report (DESIGN §2).
#
#   snakemake --profile profiles/default                        # default: config/config.yaml
#   snakemake --profile profiles/default --configfile config/paper.yaml
#   snakemake --profile profiles/slurm --workflow-profile none --configfile config/paper.yaml   (cluster)
#   snakemake --report report.html
#
# Each solver rule gets its stage's config section through params (a changed parameter reruns
# exactly what depends on it) plus a hash of that stage's sources; a sediment sweep never reruns
# the fluid rule, whose params hold only the fluid section and the case.
import json
import re
from pathlib import Path

from snakemake.utils import validate

configfile: "config/config.yaml"
try:
    validate(config, "config/schema/config.schema.yaml")
except WorkflowError as e:
    # one line naming the key, the value and the rule broken (snakemake's own message goes on to
    # print the whole schema and the whole config, ~950 lines)
    _v = e.__context__            # validate() raises from inside its `except ValidationError`
    if not (hasattr(_v, "absolute_path") and hasattr(_v, "message")):
        raise
    _key = ".".join(str(p) for p in _v.absolute_path) or "(top level)"
    _spath = "".join(f"[{p!r}]" for p in list(_v.absolute_schema_path)[:-1]) or "(top level)"
    _msg = f"config key {_key}: {_v.message} (config/schema/config.schema.yaml, schema path {_spath})"
    if isinstance(_v.instance, str) and re.fullmatch(r"[-+]?[0-9]+(?:\.[0-9]*)?[eE][-+]?[0-9]+", _v.instance):
        _msg += (f" [the workflow's YAML reader takes {_v.instance} for text; write it with a decimal "
                 "point, e.g. 1.0e-5]")
    raise WorkflowError(_msg) from None

include: "rules/common.smk"
include: "rules/stages.smk"
include: "rules/studies.smk"

rule all:
    input:
        ALL_TARGETS,
    default_target: True
