"""One table across cases (from each case's ``metrics.json``) and the cross-case figures.

Rows are runs, labelled ``case/sediment-set`` (the sediment file's stem), so a sediment sweep
of one case gives one row per set. Columns (definitions in :mod:`analysis.bed`, :mod:`analysis.streaming`, :mod:`analysis.transport`):
case, wave (T, H, h, L, kh, h/L), Zs,m and Zs,m/H, the measured Zs,m and the relative error, Xie's
formula S and the relative error, x of the deepest scour / deposition over L, pattern period over
L, the power law a, b of Fig. 10, streaming ratio to Longuet-Higgins and direction agreement, the
suspended-load ratio at L/8, the duration in periods, the bed's free thickness over the fixed bottom in
the scour window and what is left of it under the hole at the end (in D), the steepest slope of the
first hole's wall-side and seaward flanks (:func:`analysis.bed.hole_flanks`), the node excursion
A = H/sinh(kh) (:func:`analysis.wave_theory.node_excursion_amplitude`) with S_eq and the measured Zs,m
over it, and the checks.

Trend in relative depth (:func:`kh_trend`, written next to the table as ``<table>.trend.json``): the
across-case fit Q/H = a / sinh(kh)^p of the identified equilibria S_eq (one per case, its longest
record) and of Zs,m per record length, the form of Xie's S/H = 0.4 / sinh(kh)^1.35 (REFERENCE X1), with
the standard error and 95 % interval of p, so that "the model's slope in kh" is a number with its
uncertainty rather than a reading of Fig. 9.

Bed realisations (:func:`setup_of`, :func:`ensembles`, written next to the table as
``<table>.ensembles.csv``): runs that differ only in the random bed (``bed.seed``; the same case, record
length and fluid, closure, sediment and bed settings, read from the provenance each metrics.json
carries) are realisations of one setup. Each setup gets one row: the number of beds, the mean Zs,m,
its sample standard deviation and range, and the mean's error against Xie's measured depth with the
issue-5 verdict (±15 %) for the mean and for every bed. The trend fit uses a setup's mean where its
case has several beds at one record length. The same bits twice (one seed, one Zs,m to the last digit)
is a duplicate, refused for the trend; the same seed with another result (another field file, or
the bed or DEM compiled for another target) is another realisation and counts.

Flow realisations (:mod:`analysis.realisations`): where a setup's records were driven by more than
one realisation of the SPH flow (:func:`fluid_bits_of`; the same field file made again bit for bit
is one), its ensemble row also gives the mean of the flows' means, the spread within one flow and
between them, and the one-way F over the flows with its permutation p-value, so that records
pooled from several hosts say how much of their spread is the flow's realisation. ``--labels dir``
labels each run by its directory's name, for tables that hold one set made on several hosts
(``case/set`` would repeat).

Cross-case figures (``--fig-dir``): Fig. 8 (profiles), 9 (Zs,m/H vs h/L with Xie), 10 (Zs/H vs
t/T), 15 (streaming and bed within L/2), 16 (orbital velocity and suspended ratio at L/8), read from
the CSV files next to each metrics.json.
"""
from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import warnings
from pathlib import Path

import numpy as np

from . import bed, figures, realisations, wave_theory
from .io import AnalysisInputError, write_rows_csv

COLUMNS = ["run", "case", "T", "H", "h", "L", "kh", "h_over_L", "Zs_m", "Zs_m_over_H", "measured_Zs_m",
           "error_vs_measured", "xie_formula_Zs_m", "error_vs_xie_formula", "deepest_scour_x_over_L",
           "deposition_x_over_L", "pattern_period_over_L", "power_law_a", "power_law_b",
           "S_eq", "S_eq_over_H", "S_eq_T_s_periods", "S_eq_T_s_lab_periods", "S_eq_identified",
           "error_S_eq_vs_measured",
           "streaming_ratio", "streaming_direction_agreement", "suspended_ratio_L8",
           "duration_periods", "free_thickness", "floor_clearance_final_diameters",
           "flank_steepest_wall", "flank_steepest_sea",
           "node_excursion", "S_eq_over_A", "measured_Zs_m_over_A",
           "bed_seed", "setup", "sediment_git_commit", "fluid_file_created", "fluid_compile_target",
           "fluid_realisation", "checks_passed", "checks_failed"]

ENSEMBLE_COLUMNS = ["setup", "case", "duration_periods", "n_beds", "n_records", "bed_seeds", "runs",
                    "same_bits_twice", "git_commits", "n_fluid_files", "n_fluid_realisations",
                    "fluid_compile_targets",
                    "Zs_m_mean", "Zs_m_std", "Zs_m_min", "Zs_m_max", "Zs_m_over_H_mean",
                    "measured_Zs_m", "error_of_mean_vs_measured", "error_min_vs_measured",
                    "error_max_vs_measured", "mean_within_15pct", "every_bed_within_15pct",
                    "records_per_fluid_realisation", "Zs_m_fluid_realisation_means",
                    "Zs_m_mean_of_fluid_realisation_means", "error_of_fluid_realisation_means_vs_measured",
                    "fluid_realisation_means_within_15pct", "Zs_m_std_within_fluid_realisation",
                    "Zs_m_std_between_fluid_realisations", "fluid_realisation_F", "fluid_realisation_F_p",
                    "fluid_realisation_F_p_method"]
LABELS = ("set", "dir")   # run labels: case/sediment set (the metrics' own), or the metrics' directory name
GOAL_TOLERANCE = 0.15     # issue 5, goal 7: Zs,m within ±15 % of Xie's measured depth


# the wave fields every row reads (row_of); `analysis case` writes them all
WAVE_KEYS = ("T", "H", "h", "L", "kh", "h_over_L", "xie_formula_Zs_m")


def load_metrics(paths, labels="set"):
    """The metrics.json files as dicts (``_dir``: their directory), each with a unique ``run`` label.

    ``labels``: ``set`` keeps each file's own ``case/sediment-set`` label, ``dir`` gives each run its
    directory's name (one set made on several hosts, in directories of its own). Refused, naming the
    files: a file given twice, a label that repeats, and two files that analyse one sediment file
    (the same record twice, e.g. analysed again with other code)."""
    if labels not in LABELS:
        raise AnalysisInputError(f"table: --labels {labels!r}: must be one of {list(LABELS)}")
    out = []
    for p in paths:
        p = Path(p)
        if not p.exists():
            raise AnalysisInputError(f"table: metrics file {p}: does not exist")
        try:
            m = json.loads(p.read_text())
        except json.JSONDecodeError as e:
            raise AnalysisInputError(f"table: metrics file {p}: not JSON ({e})") from None
        if not isinstance(m, dict) or "wave" not in m or "case" not in m:
            raise AnalysisInputError(f"table: file {p}: not an analysis metrics.json (no 'wave'/'case')")
        missing = [k for k in WAVE_KEYS if not isinstance(m["wave"], dict) or k not in m["wave"]]
        if missing:
            raise AnalysisInputError(f"table: file {p}: its 'wave' lacks {missing} (an analysis "
                                     f"metrics.json has {list(WAVE_KEYS)})")
        m["_dir"] = p.parent
        out.append(m)
    paths = [str(Path(p).resolve()) for p in paths]
    dup = sorted({p for p in paths if paths.count(p) > 1})
    if dup:
        raise AnalysisInputError(f"table: metrics file(s) {dup} given more than once")
    for m in out:
        m.setdefault("run", m["case"])
        if labels == "dir":
            m["run"] = m["_dir"].resolve().name
    runs = [m["run"] for m in out]
    dup = sorted({r for r in runs if runs.count(r) > 1})
    if dup:
        how = ("directory name(s)" if labels == "dir" else
               "(case/sediment set; one set from several hosts: put each in its own directory and give "
               "--labels dir)")
        raise AnalysisInputError(f"table: run label(s) {dup} {how} appear more than once in the inputs")
    seen = {}
    for p, m in zip(paths, out):
        key = sediment_file_of(m)
        if key is not None and key in seen:
            raise AnalysisInputError(f"table: {seen[key]} and {p} analyse one sediment file (created "
                                     f"{key[0]}): the same record twice; give one of them")
        if key is not None:
            seen[key] = p
    return out


def sediment_file_of(m):
    """The sediment file a run analysed, as (creation stamp, its whole provenance but the path):
    two runs made side by side can share a stamp to the second, not a provenance (code version,
    settings, input files' provenance); None where the metrics.json records no creation stamp."""
    sed = (m.get("inputs") or {}).get("sediment") or {}
    if not sed.get("created"):
        return None
    return (sed["created"], json.dumps({k: v for k, v in sed.items() if k != "path"}, sort_keys=True,
                                       default=str))


def _config_of(prov):
    """The settings JSON a stage's provenance records ({} when it has none)."""
    try:
        return json.loads((prov or {}).get("config_json") or "{}")
    except (TypeError, ValueError):
        return {}


def setup_of(m):
    """(setup id, bed seed) of one run from the provenance in its metrics.json.

    The setup is everything that makes the run but its random bed: the case, the record length in
    whole periods, the fluid file's settings and those of every post-processing step it went
    through (the streaming closure), the sediment settings, and the bed's settings less
    ``bed.seed``. Two runs with one setup and two seeds are two realisations of one experiment;
    code versions are not part of it (:func:`ensembles` lists them). Without a bed provenance
    (a metrics.json of a run with no bed file) the id is None: the run is a setup of its own."""
    inp = m.get("inputs") or {}
    bed_cfg = _config_of(inp.get("bed"))
    if not bed_cfg:
        return None, None
    seed = (bed_cfg.get("bed") or {}).get("seed")
    bed_cfg = dict(bed_cfg, bed={k: v for k, v in (bed_cfg.get("bed") or {}).items() if k != "seed"})
    fluid = inp.get("fluid") or {}
    steps = {}
    for k, v in sorted(fluid.items()):
        if k.endswith("_provenance"):
            try:
                steps[k] = _config_of(json.loads(v) if isinstance(v, str) else v)
            except (TypeError, ValueError):
                steps[k] = v
    dur = (m.get("bed") or {}).get("duration_periods")
    key = dict(case=m["case"], periods=None if dur is None else round(float(dur)),
               fluid=_config_of(fluid), fluid_steps=steps, sediment=_config_of(inp.get("sediment")),
               bed=bed_cfg)
    digest = hashlib.sha1(json.dumps(key, sort_keys=True).encode()).hexdigest()[:10]
    return digest, seed


def fluid_realisation_of(m):
    """Which SPH field file drove a run: its creation stamp (``fluid_file_created``, the raw file's,
    which the streaming closure keeps) and the target numba compiled the fluid solver for
    (``fluid_compile_target``: ``codegen_cpu`` of its environment, or ``host_cpu`` for files made
    before that was recorded). One setup made again on another target is another realisation of
    the flow (docs/results.md § Which bits decide a test-1 record), so an ensemble says over how
    many field files its beds spread."""
    fl = (m.get("inputs") or {}).get("fluid") or {}
    env = fl.get("environment_json")
    try:
        env = json.loads(env) if isinstance(env, str) else (env or {})
    except ValueError:
        env = {}
    return dict(fluid_file_created=fl.get("created"),
                fluid_compile_target=env.get("codegen_cpu") or env.get("host_cpu"),
                fluid_realisation=fluid_bits_of(m))


FLOW_DIGITS = 8     # significant digits of the fluid results that tell two flows apart (fluid_bits_of)


def _rounded(v, digits):
    """``v`` with every float rounded to ``digits`` significant digits (lists and dicts recursed)."""
    if isinstance(v, float):
        return float(f"{v:.{digits}g}") if math.isfinite(v) else str(v)
    if isinstance(v, dict):
        return {k: _rounded(x, digits) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_rounded(x, digits) for x in v]
    return v


def fluid_bits_of(m):
    """Which flow a run was driven by, as the analysis read it: a digest of the fluid results its
    metrics.json holds (streaming ratio, the Fig. 4 point, the near-bed amplitude at L/8, ... all
    computed from the field file alone). A field file made again bit for bit on another machine of
    one family (a new creation stamp) gives the same digest, another realisation of the flow another
    one. The results are compared to ``FLOW_DIGITS`` significant digits: one field file read on
    two hosts can differ in the last bit of a sum (numpy's SIMD kernels), while two flows differ
    from the third digit on (test 1's streaming ratio: 0.94413, 0.94424, 0.95616 for its three).
    Records to be pooled should be analysed by one analysis version (another one may read the same
    file into other numbers). Without fluid results: the field file's creation stamp."""
    f = m.get("fluid")
    if isinstance(f, dict) and f:
        text = json.dumps(_rounded(f, FLOW_DIGITS), sort_keys=True, default=str)
        return "fluid:" + hashlib.sha1(text.encode()).hexdigest()[:10]
    created = ((m.get("inputs") or {}).get("fluid") or {}).get("created")
    return None if created is None else "created:" + str(created)


def row_of(m):
    w, b, f, t = m["wave"], m.get("bed") or {}, m.get("fluid") or {}, m.get("transport") or {}
    pl = b.get("power_law") or {}
    sat = b.get("saturation") or {}
    ck = m.get("checks", {})
    flanks = first_hole_flanks(m)
    setup, seed = setup_of(m)
    A = wave_theory.node_excursion_amplitude(w["H"], w["T"], w["h"], k=w["kh"] / w["h"])
    return dict(
        run=m["run"], case=m["case"], T=w["T"], H=w["H"], h=w["h"], L=w["L"], kh=w["kh"], h_over_L=w["h_over_L"],
        Zs_m=b.get("Zs_m"), Zs_m_over_H=b.get("Zs_m_over_H"), measured_Zs_m=w.get("measured_Zs_m"),
        error_vs_measured=b.get("relative_error_vs_measured"), xie_formula_Zs_m=w["xie_formula_Zs_m"],
        error_vs_xie_formula=b.get("relative_error_vs_xie_formula"),
        deepest_scour_x_over_L=b.get("deepest_scour_x_over_L"),
        deposition_x_over_L=b.get("deposition_x_over_L"),
        pattern_period_over_L=b.get("pattern_period_over_L"), power_law_a=pl.get("a"),
        power_law_b=pl.get("b"), S_eq=b.get("S_eq"), S_eq_over_H=sat.get("s_eq"),
        S_eq_T_s_periods=sat.get("tau"), S_eq_T_s_lab_periods=b.get("T_s_lab_periods"),
        S_eq_identified=sat.get("identified"),
        error_S_eq_vs_measured=(b["S_eq"] / w["measured_Zs_m"] - 1)
        if b.get("S_eq") and w.get("measured_Zs_m") else None,
        free_thickness=b.get("free_thickness_in_scour_window"),
        floor_clearance_final_diameters=b.get("floor_clearance_final_diameters"),
        flank_steepest_wall=(flanks.get("wall") or {}).get("steepest"),
        flank_steepest_sea=(flanks.get("sea") or {}).get("steepest"),
        node_excursion=A, S_eq_over_A=b["S_eq"] / A if b.get("S_eq") else None,
        measured_Zs_m_over_A=w["measured_Zs_m"] / A if w.get("measured_Zs_m") else None,
        streaming_ratio=f.get("streaming_ratio"),
        streaming_direction_agreement=f.get("direction_agreement"),
        suspended_ratio_L8=t.get("suspended_ratio_cycle_mean"), duration_periods=b.get("duration_periods"),
        bed_seed=seed, setup=setup or "",
        sediment_git_commit=((m.get("inputs") or {}).get("sediment") or {}).get("git_commit"),
        **fluid_realisation_of(m),
        checks_passed=";".join(k for k, v in ck.items() if v is True),
        checks_failed=";".join(k for k, v in ck.items() if v is False),
    )


# two-sided 95 % quantiles of Student's t for 1..10 degrees of freedom (any table of t)
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228)
XIE_SLOPE = 1.35          # REFERENCE X1: S/H = 0.4 / sinh(kh)^1.35
XIE_COEFF = 0.4


def _t975(dof):
    """t_{0.975, dof}; above 10 dof the Cornish-Fisher expansion about the normal (error < 0.01)."""
    if dof <= len(_T975):
        return _T975[dof - 1]
    z = 1.959964
    return z + (z ** 3 + z) / (4 * dof) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * dof ** 2)


def power_fit_in_sinh_kh(kh, q):
    """Least squares of log q = log a − p log sinh(kh): dict(a, p, p_se, p_ci95, r2, n), or a
    dict with ``reason`` when it cannot be fitted (fewer than 3 points, or one kh only).

    p_se is the usual slope standard error from the residuals (n − 2 degrees of freedom); with 3
    points that is one degree of freedom, so the 95 % interval is wide (t = 12.7) and says so."""
    kh, q = np.asarray(kh, float), np.asarray(q, float)
    ok = np.isfinite(kh) & np.isfinite(q) & (q > 0) & (kh > 0)
    kh, q = kh[ok], q[ok]
    n = int(kh.size)
    if n < 3:
        return dict(n=n, reason=f"{n} point(s): a slope with an uncertainty needs at least 3")
    x = np.log(np.sinh(kh))
    y = np.log(q)
    sxx = float(np.sum((x - x.mean()) ** 2))
    if sxx <= 1e-12 * n:
        return dict(n=n, reason="all points at one kh: no slope")
    slope = float(np.sum((x - x.mean()) * (y - y.mean())) / sxx)
    icpt = float(y.mean() - slope * x.mean())
    res = y - (icpt + slope * x)
    ss_res = float(np.sum(res ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    dof = n - 2
    se = math.sqrt(ss_res / dof / sxx)
    p = -slope
    half = _t975(dof) * se
    return dict(a=math.exp(icpt), p=p, p_se=se, p_ci95=[p - half, p + half],
                r2=1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0, n=n, dof=dof,
                xie_p_in_ci95=bool(p - half <= XIE_SLOPE <= p + half))


def _groups(rows):
    """Rows by setup, in first-appearance order; a row without a setup is a group of its own."""
    out = {}
    for r in rows:
        out.setdefault(r.get("setup") or ("run:" + r["run"]), []).append(r)
    return out


def same_bits_twice(rs):
    """Pairs of runs among ``rs`` that are one result twice: the same bed seed and the same Zs,m,
    relative equilibrium and power law to the last digit. Two realisations (another field file,
    bed or DEM compile target, thread count) never agree to every digit; a run made again bit for
    bit does, and counting it twice would shrink the spread it is pooled into."""
    seen, out = {}, []
    for r in rs:
        key = (r.get("bed_seed"), r.get("Zs_m"), r.get("S_eq_over_H"), r.get("power_law_a"),
               r.get("power_law_b"))
        if r.get("Zs_m") is not None and key in seen:
            out.append((seen[key], r["run"]))
        seen.setdefault(key, r["run"])
    return out


def _by_fluid_realisation(rs, err):
    """The ensemble columns of the decomposition by flow realisation (:func:`fluid_bits_of`,
    :mod:`analysis.realisations`); empty where every run was driven by one."""
    keep = [r for r in rs if r.get("Zs_m") is not None]
    st = realisations.by_group([r["Zs_m"] for r in keep], [r.get("fluid_realisation") for r in keep])
    if st is None:
        return {}
    mm = st["mean_of_group_means"]
    return dict(records_per_fluid_realisation=";".join(str(n) for n in st["sizes"]),
                Zs_m_fluid_realisation_means=";".join(f"{v:.6g}" for v in st["group_means"]),
                Zs_m_mean_of_fluid_realisation_means=mm, error_of_fluid_realisation_means_vs_measured=err(mm),
                fluid_realisation_means_within_15pct=None if err(mm) is None
                else bool(abs(err(mm)) <= GOAL_TOLERANCE),
                Zs_m_std_within_fluid_realisation=st["std_within"],
                Zs_m_std_between_fluid_realisations=st["std_between"],
                fluid_realisation_F=st["F"], fluid_realisation_F_p=st["F_p"],
                fluid_realisation_F_p_method=st["F_p_method"])


def ensembles(rows):
    """One row per setup (:func:`setup_of`): the Zs,m of its bed realisations, their mean, sample
    standard deviation (n − 1; None for one record) and range, and the errors against Xie's measured
    depth with the ±15 % verdict for the mean and for every bed. ``n_beds`` counts distinct seeds,
    ``n_records`` the runs (a seed made again on another field file or compile target is another
    record); ``same_bits_twice`` names duplicates (:func:`same_bits_twice`). ``n_fluid_files``,
    ``n_fluid_realisations`` and ``fluid_compile_targets`` say how many SPH field files (by creation
    stamp), how many flows (:func:`fluid_bits_of`: a file made again bit for bit is one flow) and
    which compile targets drove the runs; with two or more flows the row also gives each flow's
    record count and mean, the mean of those means with its error and verdict, the spread within
    and between flows and F over them (:mod:`analysis.realisations`)."""
    out = []
    for setup, rs in _groups(rows).items():
        zs = np.array([r["Zs_m"] for r in rs if r.get("Zs_m") is not None], float)
        meas = rs[0].get("measured_Zs_m")
        seeds = [r.get("bed_seed") for r in rs]
        mean = float(zs.mean()) if zs.size else None
        err = (lambda v: v / meas - 1.0 if (v is not None and meas) else None)
        errs = [err(float(v)) for v in zs] if meas else []      # a case without a measured depth: none
        out.append(dict(
            setup="" if setup.startswith("run:") else setup, case=rs[0]["case"],
            duration_periods=rs[0].get("duration_periods"), n_beds=len(set(seeds)), n_records=len(rs),
            bed_seeds=";".join(str(x) for x in seeds), runs=";".join(r["run"] for r in rs),
            same_bits_twice=";".join(f"{a}={b}" for a, b in same_bits_twice(rs)),
            git_commits=";".join(sorted({str(r.get("sediment_git_commit"))[:7] for r in rs})),
            n_fluid_files=len({r.get("fluid_file_created") for r in rs}),
            n_fluid_realisations=len({r.get("fluid_realisation") for r in rs}),
            fluid_compile_targets=";".join(sorted({str(r.get("fluid_compile_target")) for r in rs})),
            Zs_m_mean=mean, Zs_m_std=float(zs.std(ddof=1)) if zs.size > 1 else None,
            Zs_m_min=float(zs.min()) if zs.size else None, Zs_m_max=float(zs.max()) if zs.size else None,
            Zs_m_over_H_mean=mean / rs[0]["H"] if mean is not None else None, measured_Zs_m=meas,
            error_of_mean_vs_measured=err(mean), error_min_vs_measured=min(errs) if errs else None,
            error_max_vs_measured=max(errs) if errs else None,
            mean_within_15pct=None if err(mean) is None else bool(abs(err(mean)) <= GOAL_TOLERANCE),
            every_bed_within_15pct=bool(all(abs(e) <= GOAL_TOLERANCE for e in errs)) if errs
            else None,
            **_by_fluid_realisation(rs, err)))
    return out


def kh_trend(rows):
    """The across-case trend of the relative depth in kh (see the module docstring).

    ``S_eq_over_H``: the runs whose equilibrium is identified, one per case (its longest record:
    a longer record of the same case contains the shorter one); ``Zs_m_over_H``: per record length
    (``"60T"``, ...), one run per case (the same case twice at one length, e.g. two sediment sets,
    is refused for that length with a reason rather than counted twice, unless every run of that
    case at that length is a bed realisation of one setup, :func:`setup_of`: then the setup's mean
    is the case's point, and ``ensembles`` names the case and its number of records; one result
    twice, :func:`same_bits_twice`, is refused)."""
    out = {"form": "Q/H = a / sinh(kh)^p", "xie": {"a": XIE_COEFF, "p": XIE_SLOPE}}
    best = {}
    for r in rows:
        if r.get("S_eq_identified") is True and r.get("S_eq_over_H"):
            cur = best.get(r["case"])
            if cur is None or (r.get("duration_periods") or 0) > (cur.get("duration_periods") or 0):
                best[r["case"]] = r
    sel = [best[c] for c in sorted(best)]
    fit = power_fit_in_sinh_kh([r["kh"] for r in sel], [r["S_eq_over_H"] for r in sel])
    fit["runs"] = [r["run"] for r in sel]
    out["S_eq_over_H"] = fit
    by_len = {}
    for r in rows:
        if r.get("Zs_m_over_H") is not None and r.get("duration_periods") is not None:
            # whole periods as configured: the step count rounds a record to 179.998 or 180.002 T
            by_len.setdefault(f"{round(float(r['duration_periods'])):d}T", []).append(r)
    zs = {}
    for length, rs in sorted(by_len.items(), key=lambda kv: int(kv[0][:-1])):
        by_case = {}
        for r in rs:
            by_case.setdefault(r["case"], []).append(r)
        points, bad = [], []
        for case, cr in by_case.items():
            setups = {r.get("setup") for r in cr}
            if len(cr) > 1 and (len(setups) > 1 or "" in setups or None in setups
                                or same_bits_twice(cr)):
                bad.append(case)
            points.append((cr, float(np.mean([r["Zs_m_over_H"] for r in cr]))))
        if bad:
            zs[length] = dict(n=len(rs), runs=[r["run"] for r in rs],
                              reason=f"a case appears more than once at this record length ({bad}) "
                                     "other than as bed realisations (bed.seed) of one setup, or one "
                                     "result twice")
            continue
        f = power_fit_in_sinh_kh([cr[0]["kh"] for cr, _ in points], [q for _, q in points])
        f["runs"] = [r["run"] for cr, _ in points for r in cr]
        ens = {cr[0]["case"]: len(cr) for cr, _ in points if len(cr) > 1}
        if ens:
            f["ensembles"] = ens
        zs[length] = f
    out["Zs_m_over_H"] = zs
    return out


def first_hole_flanks(m):
    """The first hole's flanks of one run: from its metrics.json, or, for a metrics.json written
    before the flank metric, by the same function (analysis.bed.first_hole_flanks) on the final
    profile in the run's bed_profile.csv; {} when neither has it."""
    b = m.get("bed") or {}
    if "first_hole_flanks" in b:
        return b["first_hole_flanks"] or {}
    need = ("first_hole_x", "bed_interior_x_max", "grain_diameter")
    bp = read_csv_columns(Path(m["_dir"]) / "bed_profile.csv") if "_dir" in m else None
    if bp is None or any(b.get(k) is None for k in need):
        return {}
    return bed.first_hole_flanks(bp["x"], bp["zb_final"], b["first_hole_x"], m["wave"]["L"],
                                 b["bed_interior_x_max"], b["grain_diameter"])


def read_csv_columns(path):
    """A CSV written by `case` as {column: float array}; None when missing or empty.

    Raises AnalysisInputError naming the file, column, row and value when a cell is not a number
    (a CSV that `case` did not write)."""
    if not Path(path).exists():
        return None
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return None
    out = {}
    for k in rows[0]:
        col = np.empty(len(rows))
        for n, r in enumerate(rows):
            v = r[k]
            try:
                col[n] = float(v) if v not in ("", None) else np.nan
            except (TypeError, ValueError):
                raise AnalysisInputError(
                    f"{path}: column {k!r}, data row {n + 1}: {v!r} is not a number (not a CSV "
                    "written by `analysis case`)") from None
        out[k] = col
    return out


def _beside(out_csv, suffix):
    out_csv = Path(out_csv)
    return out_csv.with_name(out_csv.stem + suffix)


def trend_path(out_csv):
    """Where :func:`run_table` writes the trend in kh: ``<table>.trend.json`` next to the CSV."""
    return _beside(out_csv, ".trend.json")


def ensembles_path(out_csv):
    """Where :func:`run_table` writes the bed realisations: ``<table>.ensembles.csv``."""
    return _beside(out_csv, ".ensembles.csv")


def run_table(inputs, out_csv, fig_dir=None, labels="set"):
    ms = load_metrics(inputs, labels=labels)
    out_csv = Path(out_csv)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_csv.with_name(out_csv.name + ".part")
    rows = [row_of(m) for m in ms]
    with open(tmp, "w", newline="") as fh:
        wr = csv.DictWriter(fh, COLUMNS)
        wr.writeheader()
        for r in rows:
            wr.writerow({k: ("" if v is None else (f"{v:.6g}" if isinstance(v, float) else v))
                         for k, v in r.items()})
    os.replace(tmp, out_csv)
    trend = kh_trend(rows)
    write_rows_csv(ensembles(rows), ensembles_path(out_csv), ENSEMBLE_COLUMNS)
    tpath = trend_path(out_csv)
    ttmp = tpath.with_name(tpath.name + ".part")
    ttmp.write_text(json.dumps(trend, indent=1))
    os.replace(ttmp, tpath)
    drawn = {}
    if fig_dir is not None:
        drawn = cross_case_figures(ms, Path(fig_dir), trend)
    return rows, drawn, trend


def _same_grid(arrays):
    """True when every array is present and has the first one's shape and values to 1e-3 of its
    mean spacing (one grid: the bins of a bed profile move by ~1e-4 of a bin with the grains)."""
    if any(a is None for a in arrays):
        return False
    a0 = np.asarray(arrays[0], float)
    if a0.ndim != 1 or a0.size < 2:
        return False
    tol = 1e-3 * float(np.nanmax(a0) - np.nanmin(a0)) / (a0.size - 1)
    return all(np.asarray(a, float).shape == a0.shape and np.allclose(a, a0, rtol=0.0, atol=tol,
                                                                      equal_nan=True) for a in arrays)


def _mean_band(arrays):
    """(mean, min, max) over runs of one grid, NaN-aware; None when the grids differ."""
    if not arrays or any(a is None for a in arrays):
        return None
    shapes = {np.shape(a) for a in arrays}
    if len(shapes) != 1:
        return None
    st = np.vstack([np.asarray(a, float)[None] for a in arrays])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)      # an all-NaN column stays NaN
        return np.nanmean(st, axis=0), np.nanmin(st, axis=0), np.nanmax(st, axis=0)


def figure_groups(ms):
    """Runs drawn as one in the cross-case figures: {setup id: [indices into ms]} for every setup
    (:func:`setup_of`) with two or more runs, in first-appearance order. With tens of bed
    realisations, a figure of every run is a figure of labels; an ensemble is drawn as its mean with
    the range of its runs (and in Fig. 9 every run as a small mark with the mean ± one standard
    deviation), labelled once with its case, record length and number of runs."""
    groups = {}
    for n, m in enumerate(ms):
        sid, _ = setup_of(m)
        if sid is not None:
            groups.setdefault(sid, []).append(n)
    return {k: v for k, v in groups.items() if len(v) > 1}


def _group_label(ms, idx):
    m = ms[idx[0]]
    dur = (m.get("bed") or {}).get("duration_periods")
    length = f", {round(float(dur))} T" if dur is not None else ""
    return f"{m['case']}{length}: mean of {len(idx)} runs"


def _collapse(entries, ms, groups, merge):
    """``entries``: (index into ms, figure entry) pairs; each group's entries replaced by
    ``merge(label, [entries])`` at the place of its first run; None from merge keeps them apart."""
    of = {n: sid for sid, idx in groups.items() for n in idx}
    out, done = [], set()
    for n, e in entries:
        sid = of.get(n)
        if sid is None:
            out.append(e)
            continue
        if sid in done:
            continue
        done.add(sid)
        members = [ee for nn, ee in entries if of.get(nn) == sid]
        merged = merge(_group_label(ms, groups[sid]), members) if len(members) > 1 else None
        out.extend([merged] if merged is not None else members)
    return out


def _merge_banded(label, es, x, y, **over):
    """One entry for the runs ``es``: the mean of curve ``y`` on the common grid ``x`` with the runs'
    range as ``band`` (``over``: keys the merged entry sets, e.g. no per-run fit); None when the
    grids differ."""
    if not _same_grid([e[x] for e in es]):
        return None
    mb = _mean_band([e[y] for e in es])
    return dict(es[0], name=label, band=(mb[1], mb[2]), **{y: mb[0]}, **over)


def _merge_profiles(label, es):
    return _merge_banded(label, es, "x_over_L", "zb_over_H")


def _merge_points(label, es):
    v = np.array([e["zs_m_over_H"] for e in es], float)
    eq = [e["s_eq_over_H"] for e in es if e.get("s_eq_over_H") is not None]
    return dict(es[0], name=label, zs_m_over_H=float(v.mean()), std=float(v.std(ddof=1)),
                members=[float(x) for x in v], s_eq_over_H=float(np.mean(eq)) if len(eq) == len(es) else None)


def _merge_series(label, es):
    return _merge_banded(label, es, "t_over_T", "zs_over_H", fit=None, zs_inst_over_H=None, saturation=None)


def _merge_curves(label, es, pairs):
    """The mean of each curve ``y`` over the runs on the grid ``x``, for (x, (y, ...)) in ``pairs``;
    a curve no run has stays None; None (runs kept apart) when only some have it or grids differ."""
    out = dict(es[0], name=label)
    for x, ys in pairs:
        if all(e[x] is None for e in es):
            continue
        if not _same_grid([e[x] for e in es]):
            return None
        for y in ys:
            mb = _mean_band([e[y] for e in es])
            if mb is None:
                return None
            out[y] = mb[0]
    return out


def _merge_streaming(label, es):
    return _merge_curves(label, es, (("x_over_L", ("u_nb", "u_lh")), ("bed_x_over_L", ("zb_over_H",))))


def _merge_cycle(label, es):
    return _merge_curves(label, es, (("phase_u", ("u",)), ("phase_r", ("ratio",))))


def cross_case_figures(ms, fig_dir, trend=None):
    fig_dir.mkdir(parents=True, exist_ok=True)
    prof, pts, ser, f15, f16 = [], [], [], [], []
    for n, m in enumerate(ms):
        w, d = m["wave"], m["_dir"]
        H, L = w["H"], w["L"]
        bp = read_csv_columns(d / "bed_profile.csv")
        st = read_csv_columns(d / "scour_time.csv")
        sm = read_csv_columns(d / "streaming.csv")
        sc = read_csv_columns(d / "suspended_cycle.csv")
        fc = read_csv_columns(d / "fluid_cycle_L8.csv")
        b = m.get("bed") or {}
        if bp is not None:
            mp = (m.get("case_input") or {}).get("measured_profile")
            prof.append((n, dict(name=m["run"], x_over_L=bp["x_over_L"],
                                 zb_over_H=(bp["zb_final"] - bp["zb_initial"]) / H,
                                 measured_x_over_L=np.asarray(mp["x"]) / L if mp else None,
                                 measured_z_over_H=np.asarray(mp["z"]) / H if mp else None)))
        if b.get("Zs_m_over_H") is not None:
            meas = w.get("measured_Zs_m")
            sat = b.get("saturation") or {}
            pts.append((n, dict(name=m["run"], h_over_L=w["h_over_L"], zs_m_over_H=b["Zs_m_over_H"],
                                measured_over_H=meas / H if meas is not None else None,
                                s_eq_over_H=sat.get("s_eq") if sat.get("identified") else None)))
        if st is not None:
            ser.append((n, dict(name=m["run"], t_over_T=st["t_over_T"], zs_over_H=st["Zs_period_mean_over_H"],
                                fit=b.get("power_law"), zs_inst_over_H=st["Zs_over_H"],
                                saturation=b.get("saturation"))))
        if sm is not None or bp is not None:
            f15.append((n, dict(name=m["run"], x_over_L=sm["x_over_L"] if sm is not None else None,
                                u_nb=sm["u_near_bed"] if sm is not None else None,
                                u_lh=sm["u_longuet_higgins"] if sm is not None else None,
                                bed_x_over_L=bp["x_over_L"] if bp is not None else None,
                                zb_over_H=(bp["zb_final"] - bp["zb_initial"]) / H if bp is not None else None)))
        if sc is not None or fc is not None:
            f16.append((n, dict(name=m["run"], phase_u=fc["phase"] if fc is not None else None,
                                u=fc["u_near_bed"] if fc is not None else None,
                                phase_r=sc["phase"] if sc is not None else None,
                                ratio=sc["suspended_ratio"] if sc is not None else None)))
    groups = figure_groups(ms)
    prof = _collapse(prof, ms, groups, _merge_profiles)
    pts = _collapse(pts, ms, groups, _merge_points)
    ser = _collapse(ser, ms, groups, _merge_series)
    f15 = _collapse(f15, ms, groups, _merge_streaming)
    f16 = _collapse(f16, ms, groups, _merge_cycle)
    drawn = {}
    if prof:
        drawn["fig08"] = figures.fig08_profiles(prof, fig_dir / "fig08")
    if pts:
        eq = (trend or {}).get("S_eq_over_H") or {}
        drawn["fig09"] = figures.fig09_max_scour(pts, fig_dir / "fig09",
                                                 s_eq_fit=eq if "p" in eq else None)
    if ser:
        drawn["fig10"] = figures.fig10_scour_development(ser, fig_dir / "fig10")
    if f15:
        drawn["fig15"] = figures.fig15_streaming_and_bed(f15, fig_dir / "fig15")
    if f16:
        drawn["fig16"] = figures.fig16_orbital_and_suspended(f16, fig_dir / "fig16")
    return drawn
