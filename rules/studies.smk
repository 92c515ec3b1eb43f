# Issue 6 products: speed-accuracy charts and stability maps (config key `studies`,
# config/studies.yaml). Target: `snakemake studies --configfile config/studies.yaml`.
# One job per SPH point (benchmarks.study_sph.expand_points), then the charts; the DEM study
# is one job (benchmarks.study_dem). Nothing here runs unless the config has `studies`.
import shlex

STUDIES = config.get("studies") or {}

if STUDIES:
    from benchmarks.study_sph import expand_points as _sph_points

    SPH_POINTS = _sph_points(STUDIES) if STUDIES.get("sph") else {}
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
        log:
            "logs/studies/sph_collect.log",
        shell:
            "{PY} -m benchmarks study_sph collect --rows results/studies/sph "
            "--out results/studies > {output.summary} 2> {log}"

    rule study_dem:
        output:
            "results/studies/dem_stability.csv",
            "results/studies/dem_tradeoff.csv",
        params:
            src=STUDY_SRC,
        log:
            "logs/studies/dem.log",
        benchmark:
            "benchmarks_out/studies/dem.tsv"
        threads: 1
        shell:
            "{PY} -m benchmarks study_dem --what all --out results/studies --threads 1 2> {log}"
