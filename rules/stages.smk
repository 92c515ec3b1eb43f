# Parse-time set-up (cases, sediment sets, beds; every stage section validated) and the rules.
import re
import shlex
import sys

from sediment_stage.config import ConfigError as SedimentConfigError
from sediment_stage.config import canonical as SEDIMENT_CANONICAL
from sediment_stage.config import validate as SEDIMENT_DEFAULTS
from field_contract import codegen_pin_env
from fluid_stage import wave_theory


# The interpreter that runs Snakemake runs the stages too (a venv need not be activated).
PY = sys.executable


def _fail(msg):
    # One clear line, before any job runs.
    raise WorkflowError(yaml11_hint(msg))


try:
    CASES = load_cases(config)
    ALL_CASE_NAMES = case_names(config)
    SETS = sediment_sets(config)
    SET_KEYS = set_workflow_keys(config)
except (ConfigError, SedimentConfigError) as e:
    _fail(str(e))

FLUID = config["fluid"]
SED = config["sediment"]
THREADS = config["threads"]
# codegen_cpu: the target numba compiles the solvers for, and numpy's SIMD dispatch
# (field_contract.codegen_pin_env). null compiles for the host, whose instruction set (FMA,
# AVX-512) can change the bits of a run (fastmath contraction and reassociation, amplified by a
# chaotic flow and granular bed); a pinned level gives
# every host that can run it the same instructions. A pinned level goes into the params of the
# rules that compute (fluid, closure, bed, sediment, analysis, dam break: changing it reruns them)
# and into their environment; provenance records the target either way (environment_json).
try:
    CODEGEN_ENV = codegen_pin_env(config.get("codegen_cpu"))
except ValueError as e:
    _fail(str(e))
CODEGEN_PARAMS = {"codegen": config["codegen_cpu"]} if CODEGEN_ENV else {}
CODEGEN_SH = "".join(f"{k}={shlex.quote(v)} " for k, v in CODEGEN_ENV.items())   # "" if not pinned
FLUID_SRC = source_hash("fluid_stage", "field_contract")
# The fluid and closure rules hash only the modules their command runs (module_closure): the
# flume (or the analytic source) and what it imports, in fluid_stage/ and field_contract/. The CLI's
# argument parser (fluid_stage/cli.py) is left out: it dispatches every subcommand, so hashing it
# would make each new tool rerun every cached flume file; the arguments a rule passes are in its
# shell command, which Snakemake tracks itself.
_FLUID_PKGS = ("fluid_stage", "field_contract")
FLUID_RUN_SRC = module_source_hash(("fluid_stage.flume", "fluid_stage.analytic"), _FLUID_PKGS)
CLOSURE_SRC = module_source_hash(("fluid_stage.streaming_closure",), _FLUID_PKGS)
SED_SRC = source_hash("sediment_stage", "field_contract")
ANA_SRC = source_hash("analysis", "field_contract")


def case_summary(name):
    c = CASES[name]
    L = float(wave_theory.wavelength(c["T"], c["h"]))
    return dict(c, L=L, k=2 * 3.141592653589793 / L)


def fluid_config(case):
    """The fluid stage's config for one case (what the fluid rule's params carry)."""
    return fluid_stage_config(case)


def fluid_raw_path(case):
    """The fluid-field file the fluid source makes for `case` (the fluid rule), or the given one."""
    if FLUID["source"] == "file":
        return FLUID["files"][case]
    return f"results/fluid/{case}.nc"


NBS = FLUID["near_bed_streaming"]
NBS_PARAMS = {k: v for k, v in NBS.items() if k != "model"}


def fluid_path(case):
    """The fluid-field file that drives `case`'s sediment: the raw one, or its near-bed
    streaming closure (rule streaming_closure) when fluid.near_bed_streaming.model is set."""
    if NBS["model"] == "none":
        return fluid_raw_path(case)
    return f"results/fluid_closed/{case}-lh{short_hash(NBS_PARAMS)}.nc"


def flume_section_for(case):
    """fluid.wcsph for one case: a per-case wavemaker.height_gain mapping becomes that case's
    number, and is dropped where it is 1 (the default), so a gain given for one case leaves
    every other case's fluid config, and its cached fluid file, as it was."""
    sec = json.loads(json.dumps(FLUID["wcsph"]))
    gain = (sec.get("wavemaker") or {}).get("height_gain")
    if isinstance(gain, dict):
        unknown = sorted(set(gain) - set(ALL_CASE_NAMES))
        if unknown:
            _fail(f"config key fluid.wcsph.wavemaker.height_gain: unknown case(s) {unknown}; "
                  f"known cases: {', '.join(sorted(ALL_CASE_NAMES))}")
        g = gain.get(case, 1.0)
        if g == 1.0:
            del sec["wavemaker"]["height_gain"]
            if not sec["wavemaker"]:
                del sec["wavemaker"]
        else:
            sec["wavemaker"]["height_gain"] = g
    return sec


def _check_fluid(case):
    if FLUID["source"] == "file":
        from field_contract import FieldFileError, check_case_matches, check_field_file
        if case not in FLUID["files"]:
            _fail(f"config key fluid.files: no file for case {case!r} (fluid.source = 'file'); "
                  f"given: {sorted(FLUID['files'])}")
        try:
            check_case_matches(check_field_file(FLUID["files"][case]), CASES[case])
        except FieldFileError as e:
            _fail(f"config key fluid.files.{case}: {e}")
    elif FLUID["source"] == "analytic":
        from fluid_stage.analytic import AnalyticConfigError, make_plan
        try:
            make_plan(case, CASES[case], FLUID["analytic"])
        except AnalyticConfigError as e:
            _fail(f"fluid.config: {e}")
    else:
        from fluid_stage.flume import FlumeConfigError, make_plan as make_flume_plan
        try:
            make_flume_plan(case, CASES[case], flume_section_for(case))
        except FlumeConfigError as e:
            _fail(f"fluid.config: {e}")


def set_duration_periods(sed):
    """DEM record of set `sed` in wave periods: the set's own duration_periods, else
    sediment.duration_periods (None: the sediment config's fluid.duration as given)."""
    return SET_KEYS.get(sed, {}).get("duration_periods", SED["duration_periods"])


def _set_gives(sed, key):
    """Whether sediment set `sed` sets the dotted key itself (in sediment.sets, or as the sweep key)."""
    given = SED.get("sets") or {}
    sweep = config.get("sweep") or {}
    return key in (given.get(sed) or {}) or (sed not in given and sweep.get("key") == key)


def _check_bed_thickness():
    unknown = sorted(set(SED.get("bed_thickness") or {}) - set(ALL_CASE_NAMES))
    if unknown:
        _fail(f"config key sediment.bed_thickness: unknown case(s) {unknown}; known cases: "
              f"{', '.join(sorted(ALL_CASE_NAMES))}")


def sediment_config(case, sed):
    """Stage config of sediment set `sed` for `case`: case, bed depth and extent, duration injected."""
    c = json.loads(json.dumps(SETS[sed]))
    cs = case_summary(case)
    # a per-case bed depth (sediment.bed_thickness), unless the set gives bed.thickness itself
    thick = SED.get("bed_thickness") or {}
    if case in thick and not _set_gives(sed, "bed.thickness"):
        c["bed"]["thickness"] = thick[case]
    c["fluid"]["case"] = {"T": cs["T"], "H": cs["H"], "h": cs["h"]}
    extent = SET_KEYS.get(sed, {}).get("bed_extent_wavelengths", SED["bed_extent_wavelengths"])
    if extent:
        c["bed"]["x1"] = round(c["bed"]["x0"] + extent * cs["L"], 4)
    periods = set_duration_periods(sed)
    if periods:
        c["fluid"]["duration"] = periods * cs["T"]
    if SED["snapshots_per_period"]:
        c.setdefault("output", {})["snapshot_interval"] = cs["T"] / SED["snapshots_per_period"]
        c["output"]["diag_interval"] = cs["T"] / (10 * SED["snapshots_per_period"])
    if SED["sections_wavelengths"]:
        c.setdefault("output", {})["sections"] = [round(f * cs["L"], 5)
                                                  for f in SED["sections_wavelengths"]]
    try:
        out = SEDIMENT_DEFAULTS(c)
    except SedimentConfigError as e:
        _fail(f"sediment set {sed!r}, case {case!r}: {e}")
    b, secs = out["bed"], out["output"]["sections"]
    off = [x for x in secs if not b["x0"] <= x <= b["x1"]]
    if off:
        # the stage refuses it too (against the bed file), but only when its job starts
        _fail(f"sediment set {sed!r}, case {case!r}: flux sections {off} m lie off the bed "
              f"[{b['x0']}, {b['x1']}] m (sediment.sections_wavelengths = "
              f"{SED['sections_wavelengths']} of L = {cs['L']:.4g} m, or sediment.config."
              f"output.sections); allowed: sections on the bed")
    return out


def extension_base(sed):
    """The set whose finished run set `sed` continues (its `extends` key), or None."""
    return SET_KEYS.get(sed, {}).get("extends")


def _check_extension(case, sed):
    """A set that extends another must have its configuration but a longer record (checked
    again, with the files, by sediment_stage run --extend-from)."""
    from sediment_stage.run import changed_keys, config_sans_duration
    base = extension_base(sed)
    if base is None:
        return
    a, b = sediment_config(case, base), sediment_config(case, sed)
    if config_sans_duration(a) != config_sans_duration(b):
        diff = changed_keys(json.loads(config_sans_duration(a)), json.loads(config_sans_duration(b)))
        _fail(f"config key sediment.sets.{sed}.extends = {base!r}: set {sed!r} differs from "
              f"{base!r} in {', '.join(diff)} (case {case}); an extension may change the "
              f"duration only")
    if b["fluid"]["duration"] <= a["fluid"]["duration"]:
        _fail(f"config key sediment.sets.{sed}.extends = {base!r}: set {sed!r} runs "
              f"{b['fluid']['duration']:g} s, not longer than {base!r}'s {a['fluid']['duration']:g} s "
              f"(case {case}); allowed: a longer duration_periods")


BED_KEYS = ("grain", "contact", "bed", "health")


def bed_config(case, sed):
    c = SEDIMENT_CANONICAL(sediment_config(case, sed))    # a neutral new key keeps the bed's name
    return {k: c[k] for k in BED_KEYS}


def bed_name(case, sed):
    return "bed-" + short_hash(bed_config(case, sed))


_check_bed_thickness()
BEDS = {}
for _case in CASES:
    _check_fluid(_case)
    for _sed in SETS:
        _check_extension(_case, _sed)
        BEDS.setdefault(bed_name(_case, _sed), bed_config(_case, _sed))


def analysis_case_json(case):
    c = CASES[case]
    out = {"name": case, "T": c["T"], "H": c["H"], "h": c["h"]}
    if "L_xie" in c:
        out["L"] = c["L_xie"]
    if "Zs_measured" in c:
        out["measured_Zs_m"] = c["Zs_measured"]
    # the record length, when every set has the same one (a set's own length is in its metrics:
    # duration_periods, read from the sediment file)
    periods = {set_duration_periods(sed) for sed in SETS}
    if len(periods) == 1 and None not in periods:
        out["simulation_periods"] = periods.pop()
    return out


ALL_TARGETS = ["results/analysis/table.csv"]
for _case in CASES:
    for _sed in SETS:
        ALL_TARGETS.append(f"results/analysis/{_case}/{_sed}/metrics.json")
        if config["analysis"]["paraview"]:
            ALL_TARGETS.append(f"results/paraview/{_case}/{_sed}/grains.pvd")
if config.get("demo_dambreak"):
    ALL_TARGETS.append("results/dambreak/dambreak.png")

wildcard_constraints:
    # the names as literals: a set such as lab_grain_diameter-0.00012 holds a regex metacharacter
    case="|".join(map(re.escape, CASES)) if CASES else "none",
    sed="|".join(map(re.escape, SETS)),
    # only the beds and the closure this config defines: another hash would be built with this
    # config's parameters under a name that says otherwise
    bed="|".join(map(re.escape, BEDS)) if BEDS else "none",
    nbs=re.escape(short_hash(NBS_PARAMS)),


def stage_config_file(stage, name, cfg, fmt="yaml"):
    """Write a stage's config as YAML under results/configs/ (only when its content changed,
    so an unchanged config keeps its mtime and reruns nothing); return the path."""
    path = Path("results/configs", stage, f"{name}.{fmt}")
    if fmt == "yaml":
        text = yaml.safe_dump(json.loads(json.dumps(cfg)), sort_keys=True)
    else:
        text = json.dumps(cfg, indent=1, sort_keys=True) + "\n"
    if not path.exists() or path.read_text() != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{fmt}.part")
        tmp.write_text(text)
        tmp.replace(path)
    return str(path)


# what the fluid stage reads of a case (flume.plan, analytic.wave_case): only these go into its
# config, so an analysis-only field (Zs_measured, description, L_xie) reruns the analysis alone
FLUID_CASE_KEYS = ("name", "T", "H", "h")


def fluid_stage_config(case):
    entry = {k: v for k, v in CASES[case].items() if k in FLUID_CASE_KEYS}
    if FLUID["source"] == "analytic":
        return {"analytic": FLUID["analytic"], "cases": {case: entry}}
    return {"flume": flume_section_for(case), "cases": {case: entry}}



FLUID_CFG = ({c: stage_config_file("fluid", c, fluid_stage_config(c)) for c in CASES}
             if FLUID["source"] != "file" else {})
SED_CFG = {(c, s): stage_config_file("sediment", f"{c}-{s}", sediment_config(c, s))
           for c in CASES for s in SETS}
BED_CFG = {b: stage_config_file("bed", b, cfg) for b, cfg in BEDS.items()}
CASE_JSON = {c: stage_config_file("case", c, analysis_case_json(c), "json") for c in CASES}
try:
    # the analysis's own check (analysis/io.py OPTIONS_SCHEMA), at parse time, not in its job
    # after the fluid and the sediment have run
    from analysis.io import AnalysisInputError, parse_case, parse_options
    parse_options(config["analysis"]["options"])
    for _c in CASES:
        parse_case(analysis_case_json(_c))
except AnalysisInputError as e:
    _fail(f"config key analysis.options / cases: {e}")
ANA_OPTS = stage_config_file("analysis", "options", config["analysis"]["options"], "json")


# source = file: the field files are given (fluid.files), so there is no fluid rule (a given
# path under results/fluid/ would otherwise match it)
if FLUID["source"] != "file":

    rule fluid:
        input:
            cfg=lambda w: FLUID_CFG[w.case],
        output:
            "results/fluid/{case}.nc",
        params:
            cfg=lambda w: fluid_stage_config(w.case),
            src=FLUID_RUN_SRC,
            cmd="analytic" if FLUID["source"] == "analytic" else "run",
            **CODEGEN_PARAMS,
        log:
            "logs/fluid/{case}.log",
        benchmark:
            "benchmarks_out/fluid/{case}.tsv"
        threads: THREADS["fluid"]
        shell:
            "{CODEGEN_SH}{PY} -m fluid_stage {params.cmd} --config {input.cfg} --case {wildcards.case} "
            "--out {output} --threads {threads} 2> {log}"


rule streaming_closure:
    # the wall model of the unresolved Stokes layer (fluid_stage/streaming_closure.py): seconds;
    # a changed closure parameter reruns this, the sediment and the analysis, never the fluid
    input:
        lambda w: fluid_raw_path(w.case),
    output:
        "results/fluid_closed/{case}-lh{nbs}.nc",
    params:
        cfg=NBS_PARAMS,
        src=CLOSURE_SRC,
        args=" ".join(f"--{k.replace('_', '-')} {v}" for k, v in sorted(NBS_PARAMS.items())),
        **CODEGEN_PARAMS,
    log:
        "logs/fluid_closed/{case}-lh{nbs}.log",
    shell:
        "{CODEGEN_SH}{PY} -m fluid_stage streaming-closure --in {input} --out {output} {params.args} 2> {log}"


rule bed:
    input:
        cfg=lambda w: BED_CFG[w.bed],
    output:
        "results/bed/{bed}.nc",
    params:
        cfg=lambda w: BEDS[w.bed],
        src=SED_SRC,
        # the configured count, not Snakemake's {threads} (scaled down to --cores): the DEM
        # sums in a thread-count-dependent order, and the settling amplifies that round-off
        # into another packing, so the bed is a function of its config alone
        threads=THREADS["bed"],
        **CODEGEN_PARAMS,
    log:
        "logs/bed/{bed}.log",
    benchmark:
        "benchmarks_out/bed/{bed}.tsv"
    threads: THREADS["bed"]
    resources:
        cpus_per_task=THREADS["bed"],     # a cluster allocates what the job will use
    shell:
        "{CODEGEN_SH}{PY} -m sediment_stage bed --config {input.cfg} --out {output} "
        "--threads {params.threads} 2> {log}"


rule sediment:
    input:
        cfg=lambda w: SED_CFG[(w.case, w.sed)],
        fluid=lambda w: fluid_path(w.case),
        bed=lambda w: f"results/bed/{bed_name(w.case, w.sed)}.nc",
        # the finished run this set continues (`extends`), none otherwise
        base=lambda w: ([f"results/sediment/{w.case}/{extension_base(w.sed)}.nc"]
                        if extension_base(w.sed) else []),
    output:
        "results/sediment/{case}/{sed}.nc",
    params:
        cfg=lambda w: sediment_config(w.case, w.sed),
        src=SED_SRC,
        threads=THREADS["sediment"],      # the configured count (see rule bed)
        extend_flag=lambda w: (f"--extend-from results/sediment/{w.case}/{extension_base(w.sed)}.nc"
                          if extension_base(w.sed) else ""),
        **CODEGEN_PARAMS,
    log:
        "logs/sediment/{case}/{sed}.log",
    benchmark:
        "benchmarks_out/sediment/{case}/{sed}.tsv"
    threads: THREADS["sediment"]
    resources:
        cpus_per_task=THREADS["sediment"],
    shell:
        # --resume-auto: a killed job restarts from its last checkpoint (every
        # output.checkpoint_interval wall seconds) if configuration and inputs are the same
        "{CODEGEN_SH}{PY} -m sediment_stage run --config {input.cfg} --fluid {input.fluid} --bed {input.bed} "
        "--out {output} --threads {params.threads} --resume-auto {params.extend_flag} 2> {log}"


rule analysis_case:
    input:
        case=lambda w: CASE_JSON[w.case],
        opts=ANA_OPTS,
        fluid=lambda w: fluid_path(w.case),
        sediment="results/sediment/{case}/{sed}.nc",
        bed=lambda w: f"results/bed/{bed_name(w.case, w.sed)}.nc",
    output:
        metrics="results/analysis/{case}/{sed}/metrics.json",
        figures=report(directory("results/analysis/{case}/{sed}/figures"),
                       patterns=["{name}.png", "{name}.gif"],
                       category="{case}", subcategory="{sed}",
                       caption="../report/case.rst"),
    params:
        src=ANA_SRC,
        out_dir="results/analysis/{case}/{sed}",
        **CODEGEN_PARAMS,
    log:
        "logs/analysis/{case}/{sed}.log",
    shell:
        "{CODEGEN_SH}{PY} -m analysis case --case-json {input.case} --options-json {input.opts} "
        "--fluid {input.fluid} --sediment {input.sediment} --bed {input.bed} "
        "--out-dir {params.out_dir} > {log} 2>&1"


rule table:
    input:
        [f"results/analysis/{c}/{s}/metrics.json" for c in CASES for s in SETS],
    output:
        table=report("results/analysis/table.csv", category="Summary", caption="../report/table.rst"),
        trend="results/analysis/table.trend.json",
        ensembles="results/analysis/table.ensembles.csv",
        figures=report(directory("results/analysis/figures"), patterns=["{name}.png"],
                       category="Summary", caption="../report/summary.rst"),
    params:
        src=ANA_SRC,
    log:
        "logs/analysis/table.log",
    shell:
        "{PY} -m analysis table --inputs {input} --out {output.table} "
        "--fig-dir {output.figures} > {log} 2>&1"


rule paraview:
    input:
        case=lambda w: CASE_JSON[w.case],
        fluid=lambda w: fluid_path(w.case),
        sediment="results/sediment/{case}/{sed}.nc",
    output:
        "results/paraview/{case}/{sed}/grains.pvd",
    params:
        src=ANA_SRC,
        out_dir="results/paraview/{case}/{sed}",
    log:
        "logs/paraview/{case}/{sed}.log",
    shell:
        "{PY} -m analysis export-paraview --case-json {input.case} --sediment {input.sediment} "
        "--fluid {input.fluid} --out-dir {params.out_dir} > {log} 2>&1"


rule dambreak:
    output:
        json="results/dambreak/dambreak.json",
        fig=report("results/dambreak/dambreak.png", category="Fluid core",
                   caption="../report/dambreak.rst"),
    params:
        dp=config["demo_dambreak"],
        src=FLUID_SRC,
        **CODEGEN_PARAMS,
    log:
        "logs/dambreak.log",
    benchmark:
        "benchmarks_out/dambreak.tsv"
    threads: THREADS["fluid"]
    shell:
        "{CODEGEN_SH}{PY} -m fluid_stage validate --what dambreak --dp {params.dp} --out results/dambreak "
        "--threads {threads} 2> {log}"
