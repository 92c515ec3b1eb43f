"""Sediment knobs scored against Xie's measured scour depth (issue 6 item 1, "scour depth
against Xie for test 1"), from the analysis outputs of workflow runs alone:

    python -m benchmarks study_scour --out docs/studies/dem_scour_xie1.csv --base "stiffness=k_n/16" \\
        --point "stiffness=k_n/16=RUN_DIR,SEDIMENT_BENCH.tsv" ...

Each ``--point`` is ``KNOB=VALUE=RUN_DIR[,BENCH]`` (VALUE may hold '='): the knob and its setting, the
analysis directory of the run (``metrics.json`` as ``python -m analysis case`` writes it) and,
optionally, the Snakemake ``benchmark:`` TSV of the rule whose cost the knob changes (the
sediment rule; several joined by ``+``). Every point must come from the same case and the
same fluid field, so that only the knob differs: a point whose case or fluid file differs
from the first point's is refused.

Per point: Zs,m (analysis/bed.py: the largest erosion in [L/8, 3L/8] of the bed profile
averaged over the final window), Xie's measured Zs,m (paper Table 2, REFERENCE X2), the
error ``|Zs,m / Zs,m(Xie) - 1|`` (the speed-accuracy error of the chart) and its sign, the
change against the ``--base`` point, the position checks X3/X4, and the cost (wall and CPU
seconds). Rows are speed-accuracy rows (benchmarks/tradeoff.py): the Pareto front is marked
per knob and over all points, and the chart is cost against error.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from benchmarks.study_shortcuts import _bench


class StudyError(ValueError):
    pass


def point(knob, value, run_dir, bench=None) -> dict:
    p = Path(run_dir) / "metrics.json"
    if not p.is_file():
        raise StudyError(f"--point {knob}={value}: {p} does not exist (expected the analysis "
                         f"directory of a workflow run, with metrics.json)")
    m = json.loads(p.read_text())
    bed, case = m["bed"], m["case_input"]
    zs, meas = bed.get("Zs_m"), case.get("measured_Zs_m")
    if meas is None:
        raise StudyError(f"--point {knob}={value}: case {case.get('name')!r} in {p} has no "
                         f"measured Zs,m (case key Zs_measured) to score against")
    signed = zs / meas - 1.0 if zs is not None else math.nan
    wall, cpu = _bench(bench)
    checks = m.get("checks", {})
    return dict(
        study=f"scour_{case['name']}", knob=knob, value=value, run=str(run_dir),
        case=case["name"], fluid=m["inputs"]["fluid"].get("path", ""),
        duration_periods=bed.get("duration_periods"),
        wall_s=wall, cpu_s=cpu,
        Zs_m_cm=zs * 100 if zs is not None else math.nan, Zs_xie_cm=meas * 100,
        error=abs(signed), signed_error=signed,
        status="ok" if zs is not None else f"no Zs,m: {bed.get('Zs_reason')}",
        deepest_scour_x_over_L=bed.get("deepest_scour_x_over_L"),
        first_hole_x_over_L=bed.get("first_hole_x_over_L"),      # the hole X3 tests
        deposition_x_over_L=bed.get("deposition_x_over_L"),
        pattern_period_over_L=bed.get("pattern_period_over_L"),
        X3=checks.get("X3_deepest_scour_in_L8_3L8"),
        X4=checks.get("X4_pattern_period_L2_pm15pct"),
    )


def study(specs, base=None) -> list[dict]:
    rows = []
    for spec in specs:
        # the knob is up to the first '=', the run after the last: the value may hold '='
        head, _, rest = spec.rpartition("=")
        knob, sep, value = head.partition("=")
        if not sep or not knob or not rest:
            raise StudyError(f"--point {spec!r}: expected KNOB=VALUE=RUN_DIR[,BENCH]")
        run_dir, _, bench = rest.partition(",")
        rows.append(point(knob, value, run_dir, bench or None))
    first = rows[0]
    for r in rows[1:]:
        for key in ("case", "fluid"):
            if r[key] != first[key]:
                raise StudyError(
                    f"--point {r['knob']}={r['value']}: {key} {r[key]!r} differs from the "
                    f"first point's {first[key]!r}; a knob study compares runs on one case "
                    f"and one fluid field")
    if base is not None:
        ref = [r for r in rows if f"{r['knob']}={r['value']}" == base]
        if len(ref) != 1:
            raise StudyError(f"--base {base!r}: not one of the points "
                             f"({', '.join(r['knob'] + '=' + r['value'] for r in rows)})")
        z0 = ref[0]["Zs_m_cm"]
        for r in rows:
            r["change_vs_base"] = r["Zs_m_cm"] / z0 - 1.0
    from benchmarks.tradeoff import mark_pareto
    mark_pareto(rows, group_keys=("knob",))
    for r in rows:
        r["pareto_knob"] = r.pop("pareto")
    mark_pareto(rows, group_keys=("study",))
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks study_scour")
    ap.add_argument("--point", action="append", required=True,
                    help="KNOB=VALUE=RUN_DIR[,BENCH.tsv[+BENCH2.tsv]]")
    ap.add_argument("--base", default=None, help="KNOB=VALUE of the point changes refer to")
    ap.add_argument("--out", required=True, help="CSV path (figure next to it, PNG and PDF)")
    args = ap.parse_args(argv)
    try:
        rows = study(args.point, args.base)
    except StudyError as e:
        sys.exit(f"study_scour: error: {e}")
    from benchmarks.tradeoff import speed_accuracy_figure, write_csv
    out = write_csv(rows, args.out)
    r0 = rows[0]
    speed_accuracy_figure(
        rows, out, f"DEM knobs against Xie's Zs,m = {r0['Zs_xie_cm']:.2f} cm "
                   f"({r0['case']}, {r0['duration_periods']:.0f} T, one fluid field)",
        cost_key="cpu_s", error_key="error", error_label="|Zs,m / Zs,m(Xie) − 1|")
    for r in rows:
        print(f"{r['knob']:>10} {r['value']:>14}  Zs,m {r['Zs_m_cm']:.3f} cm  "
              f"error {r['signed_error']:+.3f}  change {r.get('change_vs_base', math.nan):+.3f}"
              f"  cpu {r['cpu_s']:.0f} s  wall {r['wall_s']:.0f} s  X3 {r['X3']} X4 {r['X4']}"
              f"{'  pareto' if r['pareto'] else ''}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
