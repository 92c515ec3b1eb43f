# Issue 6 products: speed-accuracy charts and stability maps (config key `studies`,
# config/studies.yaml). Target: `snakemake studies --configfile config/studies.yaml`.
# One job per SPH point (benchmarks.study_sph.expand_points), then the charts; the DEM study
# is one job (benchmarks.study_dem). Nothing here runs unless the config has `studies`.
import shlex

STUDIES = config.get("studies") or {}

if STUDIES:
    from benchmarks.study_sph import check_points as _check_sph_points
    from benchmarks.study_sph import expand_points as _sph_points

    try:
        SPH_POINTS = _sph_points(STUDIES) if STUDIES.get("sph") else {}
        _check_sph_points(SPH_POINTS)       # each point's plan: a bad knob fails here, not in a job
    except ValueError as e:
        _fail(str(e))
    STUDY_SRC = source_hash("fluid_stage", "sediment_stage", "field_contract", "benchmarks")
    STUDY_OUT = ["results/studies/sph_summary.json"] if SPH_POINTS else []
    if (STUDIES.get("dem") or {}).get("enabled", False):
        STUDY_OUT += ["results/studies/dem_stability.csv", "results/studies/dem_tradeoff.csv"]

    rule studies:
        input:
            STUDY_OUT,

    rule study_sph_point:
        output:
            "results/studies/sph/{point}.json",
        wildcard_constraints:
            point="|".join(map(re.escape, SPH_POINTS)) if SPH_POINTS else "none",
        params:
            spec=lambda w: shlex.quote(json.dumps(SPH_POINTS[w.point])),
            src=STUDY_SRC,
        log:
            "logs/studies/sph/{point}.log",
        benchmark:
            "benchmarks_out/studies/sph/{point}.tsv"
        threads: STUDIES.get("threads", 1)
        shell:
            "{PY} -m benchmarks study_sph point --spec {params.spec} --threads {threads} "
            "--out {output} 2> {log}"

    rule study_sph_collect:
        input:
            [f"results/studies/sph/{p}.json" for p in SPH_POINTS],
        output:
            summary="results/studies/sph_summary.json",
            # copies of the charts collect draws beside its CSVs, for the report
            figures=report(directory("results/studies/figures_sph"), patterns=["{name}.png"],
                           category="Studies", subcategory="SPH", caption="../report/studies.rst"),
        params:
            src=STUDY_SRC,
        log:
            "logs/studies/sph_collect.log",
        shell:
            "{PY} -m benchmarks study_sph collect --rows results/studies/sph "
            "--out results/studies > {output.summary} 2> {log} && mkdir -p {output.figures} && "
            "for f in results/studies/sph_*.png; do if [ -e \"$f\" ]; then cp \"$f\" {output.figures}/; fi; done"

    rule study_dem:
        output:
            "results/studies/dem_stability.csv",
            "results/studies/dem_tradeoff.csv",
            figures=report(directory("results/studies/figures_dem"), patterns=["{name}.png"],
                           category="Studies", subcategory="DEM", caption="../report/studies.rst"),
        params:
            src=STUDY_SRC,
        log:
            "logs/studies/dem.log",
        benchmark:
            "benchmarks_out/studies/dem.tsv"
        threads: 1
        shell:
            "{PY} -m benchmarks study_dem --what all --out results/studies --threads 1 2> {log} && "
            "mkdir -p {output.figures} && cp results/studies/dem_*.png {output.figures}/"


# Sediment knobs against Xie's Zs,m on one cached fluid field (config key `scour_study`,
# config/knobs_xie1_60T.yaml). Target: `snakemake scour_study --configfile config/paper.yaml
# config/knobs_xie1_60T.yaml`. Each point is a sediment set of the config; the costs are the
# sediment rule's benchmark files.
SCOUR = config.get("scour_study") or {}

if SCOUR:
    _sc_case = SCOUR["case"]
    _sc_sets = list(SCOUR["points"]) + [s for p in (SCOUR.get("pairs") or {}).values() for s in p]
    if _sc_case not in CASES:
        _fail(f"config key scour_study.case: {_sc_case!r} is not one of cases ({', '.join(CASES)})")
    for _s in _sc_sets + ([SCOUR["base"]] if SCOUR.get("base") else []):
        if _s not in SETS:
            _fail(f"config key scour_study: set {_s!r} is not a sediment set of this config "
                  f"(sets: {', '.join(SETS)})")
    if SCOUR.get("base") and SCOUR["base"] not in SCOUR["points"]:
        _fail(f"config key scour_study.base: {SCOUR['base']!r} is not one of scour_study.points")

    def _sc_run(s):
        """(analysis directory, sediment benchmark TSV) of set s."""
        return f"results/analysis/{_sc_case}/{s}", f"benchmarks_out/sediment/{_sc_case}/{s}.tsv"

    def _scour_args():
        a = []
        for s, (knob, value) in SCOUR["points"].items():
            a += ["--point", f"{knob}={value}={','.join(_sc_run(s))}"]
        if SCOUR.get("base"):
            knob, value = SCOUR["points"][SCOUR["base"]]
            a += ["--base", f"{knob}={value}"]
        return " ".join(shlex.quote(x) for x in a)

    def _pair_args():
        a = []
        for label, (full, short) in (SCOUR.get("pairs") or {}).items():
            r, s = _sc_run(full), _sc_run(short)
            a += ["--pair", f"{label}={r[0]},{s[0]},{r[1]},{s[1]}"]
        return " ".join(shlex.quote(x) for x in a)

    _SC_OUT = [f"results/studies/scour_{_sc_case}.csv"]
    if SCOUR.get("pairs"):
        _SC_OUT.append(f"results/studies/shortcuts_{_sc_case}.csv")

    rule scour_study:
        input:
            _SC_OUT,

    rule scour_study_collect:
        input:
            [f"results/analysis/{_sc_case}/{s}/metrics.json" for s in dict.fromkeys(_sc_sets)],
        output:
            _SC_OUT,
            figures=report(directory(f"results/studies/figures_scour_{_sc_case}"),
                           patterns=["{name}.png"], category="Studies", subcategory="Sediment knobs",
                           caption="../report/studies.rst"),
        params:
            points=_scour_args(),
            pairs=_pair_args(),
            case=_sc_case,
            src=source_hash("benchmarks"),
        log:
            f"logs/studies/scour_{_sc_case}.log",
        shell:
            "({PY} -m benchmarks study_scour --out results/studies/scour_{params.case}.csv "
            "{params.points} && if [ -n {params.pairs:q} ]; then {PY} -m benchmarks "
            "study_shortcuts --out results/studies/shortcuts_{params.case}.csv {params.pairs}; "
            "fi) > {log} 2>&1 && mkdir -p {output.figures} && for f in "
            "results/studies/scour_{params.case}.png results/studies/shortcuts_{params.case}.png; "
            "do if [ -e \"$f\" ]; then cp \"$f\" {output.figures}/; fi; done"
