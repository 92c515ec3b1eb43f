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

# Snakemake reads config files with PyYAML (YAML 1.1), for which 1e-5 without a '.' is text:
# say so where a refused value is such a text (the stages' own loaders read it as a number)
_YAML11_NUMBER = re.compile(r"'[-+]?[0-9]+(?:\.[0-9]*)?[eE][-+]?[0-9]+'")


def yaml11_hint(msg):
    m = _YAML11_NUMBER.search(msg)
    if not m:
        return msg
    v = m.group(0).strip("'")
    mant, exp = re.split("[eE]", v)
    return (f"{msg} [the workflow's YAML reader takes {v} for text; write it with a decimal point, "
            f"{mant if '.' in mant else mant + '.0'}e{exp}]")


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
    raise WorkflowError(yaml11_hint(_msg)) from None

include: "rules/common.smk"
include: "rules/stages.smk"
include: "rules/studies.smk"

rule all:
    input:
        ALL_TARGETS,
    default_target: True
