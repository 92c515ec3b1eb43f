"""The shortcuts that make 60-period runs affordable, each against its full version (issue 6
item 2), from the analysis outputs of workflow runs alone:

    python -m benchmarks study_shortcuts --out docs/studies/shortcuts.csv \\
        --pair "looped cycle vs time series=REF_DIR,RUN_DIR[,REF_BENCH.tsv,RUN_BENCH.tsv]" ...

Each ``--pair`` is a label, then the analysis directory of the full version (``REF_DIR``, with
``metrics.json`` and ``bed_profile.csv`` as ``python -m analysis case`` writes them) and of the
shortcut (``RUN_DIR``), optionally with the Snakemake ``benchmark:`` TSVs of its rules (several
joined by ``+``; wall ``s`` and ``cpu_time`` summed): give both sides the same stages, fluid and
sediment (``benchmark_fluid.tsv+benchmark_sediment.tsv``), so that the saving is that of the
pipeline wherever the shortcut's cost lies. ``cost_stages`` names the stages summed and
``saving_{wall,cpu}_{fluid,sediment}`` give the saving of each stage on its own.

Per pair: Zs,m of both and the relative change (Zs,m as analysis/bed.py defines it: the largest
erosion in [L/8, 3L/8] of the bed profile averaged over the final window), the shift of the
deepest-scour and deposition positions in L, the RMS difference of the two final bed profiles
over their common x relative to the full version's Zs,m (the shape, not only the extreme), and
the saving (full cost / shortcut cost) when both costs are given. The figure plots the saving
against |ΔZs,m| with the 5 % bound of the issue's speed target.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np


def _stage(path):
    """The stage a benchmark TSV times, from its name: benchmark_fluid.tsv -> fluid."""
    name = Path(path).name
    name = name[:-4] if name.endswith(".tsv") else name
    return name[len("benchmark_"):] if name.startswith("benchmark_") else name


def _bench_stages(paths):
    """{stage: (wall s, cpu s)} summed over Snakemake benchmark TSVs ('+'-joined; {} when
    none), the stage named by the file (:func:`_stage`)."""
    stages = {}
    for p in paths.split("+") if paths else ():
        with open(p) as fh:
            row = next(csv.DictReader(fh, delimiter="\t"))
        w0, c0 = stages.get(_stage(p), (0.0, 0.0))
        stages[_stage(p)] = (w0 + float(row["s"]), c0 + float(row.get("cpu_time") or "nan"))
    return stages


def _bench(paths):
    """(wall s, cpu s) summed over Snakemake benchmark TSVs ('+'-joined), or (nan, nan)."""
    stages = _bench_stages(paths)
    if not stages:
        return math.nan, math.nan
    return (sum(w for w, _ in stages.values()), sum(c for _, c in stages.values()))


def _profile(d):
    with open(Path(d) / "bed_profile.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if not r.get("x", "").startswith("#")]
    x = np.array([float(r["x"]) for r in rows])
    zf = np.array([float(r["zb_final"]) if r["zb_final"] not in ("", "nan") else np.nan
                   for r in rows])
    return x, zf


def compare(label, ref_dir, run_dir, ref_bench=None, run_bench=None) -> dict:
    mr = json.loads((Path(ref_dir) / "metrics.json").read_text())
    ms = json.loads((Path(run_dir) / "metrics.json").read_text())
    L = float(mr["wave"]["L"]) if "L" in mr.get("wave", {}) else math.nan
    zr, zs = mr["bed"]["Zs_m"], ms["bed"]["Zs_m"]
    row = dict(shortcut=label, full=str(ref_dir), shortcut_run=str(run_dir),
               periods_full=mr["bed"].get("duration_periods"),
               periods_shortcut=ms["bed"].get("duration_periods"),
               Zs_m_full=zr, Zs_m_shortcut=zs,
               Zs_m_change=(zs / zr - 1.0) if zr and zs is not None else math.nan,
               deepest_x_over_L_full=mr["bed"].get("deepest_scour_x_over_L"),
               deepest_x_over_L_shortcut=ms["bed"].get("deepest_scour_x_over_L"),
               deposition_x_over_L_full=mr["bed"].get("deposition_x_over_L"),
               deposition_x_over_L_shortcut=ms["bed"].get("deposition_x_over_L"),
               # the hole in front of the wall (analysis/bed.py first_hole; older metrics: none)
               first_hole_x_over_L_full=mr["bed"].get("first_hole_x_over_L"),
               first_hole_x_over_L_shortcut=ms["bed"].get("first_hole_x_over_L"))
    if not ((Path(ref_dir) / "bed_profile.csv").exists()
            and (Path(run_dir) / "bed_profile.csv").exists()):
        xr = fr = xs = fs = np.zeros(0)       # no profiles kept (older results): Zs,m only
    else:
        xr, fr = _profile(ref_dir)
        xs, fs = _profile(run_dir)
    lo = max(xr.min(), xs.min()) if xr.size and xs.size else 0.0
    hi = min(xr.max(), xs.max()) if xr.size and xs.size else -1.0
    sel = (xr >= lo) & (xr <= hi) & np.isfinite(fr)
    if sel.sum() >= 3 and zr:
        fs_i = np.interp(xr[sel], xs[np.isfinite(fs)], fs[np.isfinite(fs)])
        row["profile_rms_diff_over_Zs_m"] = float(np.sqrt(np.mean((fs_i - fr[sel]) ** 2)) / zr)
        row["profile_compared_x_over_L"] = f"{lo / L:.3f}-{hi / L:.3f}" if L == L else ""
    wr, cr = _bench(ref_bench)
    ws, cs = _bench(run_bench)
    sr, ss = _bench_stages(ref_bench), _bench_stages(run_bench)
    row.update(wall_s_full=wr, wall_s_shortcut=ws, cpu_s_full=cr, cpu_s_shortcut=cs,
               saving_wall=wr / ws if ws and ws == ws else math.nan,
               saving_cpu=cr / cs if cs and cs == cs else math.nan,
               # which stages the costs sum (both sides must time the same ones)
               cost_stages="+".join(sr) if set(sr) == set(ss) else
               f"full: {'+'.join(sr) or '-'}; shortcut: {'+'.join(ss) or '-'}")
    for stage in ("fluid", "sediment"):            # the per-stage savings, where both timed it
        (w1, c1), (w2, c2) = sr.get(stage, (math.nan,) * 2), ss.get(stage, (math.nan,) * 2)
        row[f"saving_wall_{stage}"] = w1 / w2 if w2 and w2 == w2 else math.nan
        row[f"saving_cpu_{stage}"] = c1 / c2 if c2 and c2 == c2 else math.nan
    return row


def figure(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    xs = []
    for r in rows:
        y = abs(r["Zs_m_change"]) * 100
        x = r["saving_wall"] if math.isfinite(r["saving_wall"]) and r["saving_wall"] > 0 else 1.0
        if not math.isfinite(y):        # no Zs,m in one of the two runs: nothing to place
            continue
        xs.append(x)
        ax.plot(x, y, "o")
        ax.annotate(r["shortcut"], (x, y), fontsize=7, xytext=(4, 3), textcoords="offset points")
    ax.axhline(5.0, color="r", ls="--", lw=0.8, label="issue-6 bound: |ΔZs,m| < 5 %")
    if xs:
        ax.set_xscale("log")
    ax.set_xlabel("saving (wall of the full version / wall of the shortcut, the stages in "
                  "cost_stages;\n1 = not timed)", fontsize=8)
    ax.set_ylabel("|ΔZs,m| against the full version [%]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    p = Path(path).with_suffix("")
    for ext in (".png", ".pdf"):
        fig.savefig(p.with_suffix(ext), dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks study_shortcuts")
    ap.add_argument("--pair", action="append", required=True,
                    help="LABEL=REF_DIR,RUN_DIR[,REF_BENCH,RUN_BENCH]")
    ap.add_argument("--out", required=True, help="CSV path (figure next to it)")
    args = ap.parse_args(argv)
    rows = []
    for spec in args.pair:
        label, _, rest = spec.partition("=")
        parts = rest.split(",")
        if len(parts) not in (2, 4):
            sys.exit(f"study_shortcuts: error: --pair {spec!r}: expected LABEL=REF,RUN[,RB,SB]")
        rows.append(compare(label, *parts))
    from benchmarks.tradeoff import write_csv
    out = write_csv(rows, args.out)
    figure(rows, out)
    print(json.dumps(rows, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
