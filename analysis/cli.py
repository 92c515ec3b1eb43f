"""Command line of the analysis stage: ``python -m analysis <command> ...`` (or ``scour-analysis``).

Commands (inputs and outputs explicit, for Snakemake ``shell:`` rules):

* ``case``   --case-json J [--fluid F.nc] [--sediment S.nc] [--bed B.nc] [--options-json O] --out-dir DIR
  → DIR/metrics.json, DIR/*.csv, DIR/figures/figNN.{png,pdf}, DIR/figures/cycle.gif
* ``table``  --inputs DIR1/metrics.json ... --out table.csv [--fig-dir FIGS] [--labels set|dir]
* ``export-paraview`` --case-json J [--sediment S.nc] [--fluid F.nc] --out-dir DIR [--every N] [--fluid-all]
  → DIR/grains.pvd + grains_NNNNN.vtu, DIR/fluid.xdmf + fluid*.bin
* ``animate`` --case-json J --sediment S.nc --out cycle.gif [--options-json O]
* ``bedflux`` --inputs R.json|R.csv ... --out-dir DIR [--figure-formats png,pdf]   (paper Fig. 6)
* ``synthetic`` --case-json J --out-dir DIR   (known-answer fluid/bed/sediment files, for smoke runs)
* ``scour-fit`` --scour-time DIR/scour_time.csv ... [--fit-start-periods P] [--out fits.json]
  (the power law and the equilibrium fit of Zs(t) again, from the CSVs ``case`` wrote: for runs
  whose sediment files are gone)

J and O are a JSON object or a path to a JSON file. Every input is checked before anything is
computed or written; a bad one ends the command with one line ``analysis: error: ...`` (exit 2).
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import sys
from pathlib import Path

from .io import AnalysisInputError

log = logging.getLogger("analysis")


def _parser():
    p = argparse.ArgumentParser(prog="python -m analysis", description=__doc__.split("\n")[0])
    p.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("case", help="analyse one case")
    c.add_argument("--case-json", required=True, help="case: JSON object or file (T, H, h, measured_Zs_m, ...)")
    c.add_argument("--fluid", help="fluid-field file (field_contract)")
    c.add_argument("--sediment", help="sediment file (docs/file_formats.md)")
    c.add_argument("--bed", help="bed file (checked against the sediment file, recorded)")
    c.add_argument("--options-json", help="analysis options: JSON object or file (analysis/io.py OPTIONS_SCHEMA)")
    c.add_argument("--out-dir", required=True)
    t = sub.add_parser("table", help="one table across cases (+ cross-case figures)")
    t.add_argument("--inputs", nargs="+", required=True, help="metrics.json files")
    t.add_argument("--out", required=True, help="CSV table")
    t.add_argument("--fig-dir", help="directory for the cross-case figures 8, 9, 10, 15, 16")
    t.add_argument("--figure-formats", default="png,pdf", help="comma-separated: png, pdf, svg")
    t.add_argument("--labels", default="set", choices=["set", "dir"],
                   help="run labels: case/sediment set (default) or each metrics.json's directory name "
                        "(one set made on several hosts)")
    e = sub.add_parser("export-paraview", help="grains (VTU + PVD) and fluid (XDMF) for ParaView")
    e.add_argument("--case-json", required=True)
    e.add_argument("--sediment")
    e.add_argument("--fluid")
    e.add_argument("--options-json")
    e.add_argument("--every", type=int, default=1, help="export every N-th snapshot/frame")
    e.add_argument("--fluid-all", action="store_true",
                   help="export every --every-th fluid frame (default: only the last wave period)")
    e.add_argument("--out-dir", required=True)
    a = sub.add_parser("animate", help="GIF of grains and bed over the last wave cycle")
    a.add_argument("--case-json", required=True)
    a.add_argument("--sediment", required=True)
    a.add_argument("--options-json")
    a.add_argument("--out", required=True)
    b = sub.add_parser("bedflux", help="paper Fig. 6 from (tau_star, q_star) records")
    b.add_argument("--inputs", nargs="+", required=True)
    b.add_argument("--out-dir", required=True)
    b.add_argument("--figure-formats", default="png,pdf", help="comma-separated: png, pdf, svg")
    s = sub.add_parser("synthetic", help="write known-answer input files for a case")
    s.add_argument("--case-json", required=True)
    s.add_argument("--out-dir", required=True)
    s.add_argument("--periods", type=float, default=4.0)
    f = sub.add_parser("scour-fit", help="power law and equilibrium fit from scour_time.csv files")
    f.add_argument("--scour-time", nargs="+", required=True, help="scour_time.csv files of `case`")
    f.add_argument("--fit-start-periods", type=float, default=None,
                   help="first period fitted (default: the analysis option's default, "
                        "analysis/io.py OPTIONS_SCHEMA; config/paper.yaml uses 2)")
    f.add_argument("--out", help="JSON file (default: stdout)")
    nb = sub.add_parser("near-bed", help="near-bed first and second harmonics, mean and skewness "
                                         "of u of fluid files against linear theory and "
                                         "Longuet-Higgins")
    nb.add_argument("--fluid", nargs="+", required=True, help="fluid-field files (with u_cycle)")
    nb.add_argument("--heights", nargs="+", type=float, required=True, help="z above the bed [m]")
    nb.add_argument("--x-over-L", nargs="+", type=float, default=None,
                    help="positions x/L (default: 0.05 .. 0.45, analysis/near_bed.py)")
    nb.add_argument("--out", required=True, help="CSV file")
    sh = sub.add_parser("surface-harmonics", help="first and second harmonics of the gauge "
                                                  "elevations of fluid files (a free second "
                                                  "harmonic beats along the flume)")
    sh.add_argument("--fluid", nargs="+", required=True, help="fluid-field files (with eta)")
    sh.add_argument("--out", required=True, help="CSV file")
    ml = sub.add_parser("mobile-layer", help="depth of the mobile layer in an x-window of a sediment "
                                             "file, and the bed left over its fixed bottom")
    ml.add_argument("--sediment", required=True, help="sediment file")
    ml.add_argument("--window", nargs=2, type=float, required=True, metavar=("LO", "HI"),
                    help="x-window [LO, HI] in wavelengths, e.g. 0.22 0.29 around a hole at L/4")
    ml.add_argument("--every-periods", type=float, default=10.0, help="periods between rows")
    ml.add_argument("--min-displacement", type=float, default=0.5,
                    help="a grain moving more than this many D over one period is mobile")
    ml.add_argument("--out", required=True, help="CSV file")
    return p


def cmd_mobile_layer(args):
    from .mobile_layer import mobile_layer, write_rows
    rows = mobile_layer(args.sediment, args.window, args.every_periods, args.min_displacement)
    write_rows(rows, args.out)
    for r in rows:
        print(f"{r['t_over_T']:6.1f} T: top {r['top_over_floor_D']:5.1f} D over the floor, lowest moving "
              f"grain {r['lowest_moving_over_floor_D']:5.1f} D, mobile layer {r['mobile_depth_D']:4.1f} D "
              f"({r['n_moving']}/{r['n_grains']} grains)")


def cmd_surface_harmonics(args):
    from .near_bed import surface_harmonics, write_surface_rows
    rows = []
    for path in args.fluid:
        rows += surface_harmonics(path)
    write_surface_rows(rows, args.out)
    for r in rows:
        print(f"{Path(r['file']).name} ({r['source']}) gauge x/L {r['x_over_L']:.3f}: first harmonic "
              f"{r['amp1'] * 1e3:.2f} mm, second {r['amp2'] * 1e3:.2f} mm ({r['amp2_over_amp1']:.3f}), "
              f"{r['periods']} periods")


def cmd_near_bed(args):
    from .near_bed import DEFAULT_X_OVER_L, near_bed_forcing, write_rows
    rows = []
    for path in args.fluid:
        rows += near_bed_forcing(path, args.heights, args.x_over_L or DEFAULT_X_OVER_L)
    write_rows(rows, args.out)
    for r in rows:
        print(f"{Path(r['file']).name} ({r['source']}) z {r['z'] * 1e3:5.1f} mm x/L {r['x_over_L']:.3f}: "
              f"amp {r['amp']:.4f} m/s = {r['amp_ratio']:.3f} of theory; mean {r['mean'] * 1e3:+.2f} "
              f"mm/s (Longuet-Higgins {r['mean_theory'] * 1e3:+.2f}); 2nd harmonic {r['amp2']:.4f} m/s, "
              f"skewness {r['skewness']:+.3f}")


def cmd_scour_fit(args):
    from . import bed
    from .io import OPTIONS_SCHEMA
    from .table import read_csv_columns
    t_min = (args.fit_start_periods if args.fit_start_periods is not None else
             OPTIONS_SCHEMA["properties"]["fit_start_periods"]["default"])
    out = {}
    for path in args.scour_time:
        p = Path(path)
        if not p.exists():
            raise AnalysisInputError(f"scour-fit: {p}: does not exist")
        cols = read_csv_columns(p)
        need = ("t_over_T", "Zs_period_mean_over_H")
        if not cols or any(k not in cols for k in need):
            raise AnalysisInputError(f"scour-fit: {p}: not a scour_time.csv of `analysis case` "
                                     f"(needs columns {list(need)})")
        t, y = cols["t_over_T"], cols["Zs_period_mean_over_H"]
        out[str(p)] = dict(power_law=bed.power_law_fit(t, y, t_min),
                           saturation=bed.saturation_fit(t, y, t_min), fit_start_periods=t_min,
                           final_Zs_period_mean_over_H=float(y[-1]))
    text = json.dumps(out, indent=1)
    if args.out:
        Path(args.out).write_text(text + "\n")
    print(text)


def _set_formats(args, what):
    from . import figures
    try:
        figures.set_formats([f.strip() for f in args.figure_formats.split(",") if f.strip()])
    except ValueError as e:
        raise AnalysisInputError(f"{what}: --figure-formats={args.figure_formats!r}: {e}") from None


def cmd_case(args):
    from .case import run_case
    m = run_case(args.out_dir, args.case_json, args.options_json, args.fluid, args.sediment, args.bed)
    print(json.dumps({"case": m["case"], "out_dir": args.out_dir,
                      "Zs_m": (m.get("bed") or {}).get("Zs_m"),
                      "streaming_ratio": (m.get("fluid") or {}).get("streaming_ratio"),
                      "checks": m["checks"]}))


def cmd_table(args):
    from .table import run_table, trend_path
    _set_formats(args, "table")
    rows, drawn, trend = run_table(args.inputs, args.out, args.fig_dir, labels=args.labels)
    eq = trend["S_eq_over_H"]
    print(json.dumps({"table": args.out, "trend": str(trend_path(args.out)),
                      "runs": [r["run"] for r in rows],
                      "S_eq_trend": {k: eq[k] for k in ("a", "p", "p_se", "p_ci95", "n", "reason")
                                     if k in eq},
                      "figures": sorted(drawn)}))


def cmd_export(args):
    from . import paraview
    from .io import open_fluid, open_sediment, parse_case, parse_options
    case = parse_case(args.case_json)
    opts = parse_options(args.options_json)
    if not args.sediment and not args.fluid:
        raise AnalysisInputError("export-paraview: give --sediment and/or --fluid")
    if args.every < 1:
        raise AnalysisInputError(f"export-paraview: --every={args.every}; allowed: an integer >= 1")
    fluid = open_fluid(args.fluid, case) if args.fluid else None
    sed = None
    try:
        sed = open_sediment(args.sediment, case) if args.sediment else None
        res = paraview.export(args.out_dir, sed, fluid, opts, args.every,
                              None if args.fluid_all else case["T"])
    finally:
        for f in (fluid, sed):
            if f is not None:
                f.close()
    print(json.dumps(res))


def cmd_animate(args):
    import math

    from . import animation
    from .io import open_sediment, parse_case, parse_options
    from .snapshots import SnapshotAnalyzer
    case = parse_case(args.case_json)
    opts = parse_options(args.options_json)
    if not str(args.out).endswith(".gif"):
        raise AnalysisInputError(f"animate: --out={args.out!r}; allowed: a path ending in .gif")
    sed = open_sediment(args.sediment, case)
    try:
        an = SnapshotAnalyzer(sed, opts)
        idx = animation.last_cycle_indices(sed.time, case["T"], opts["animation_frames"])
        frames = []
        for i in idx:
            s = an.analyze(int(i))
            frames.append(dict(t=s.t, x=s.x, z=s.z, mode=s.mode, x_bins=an.grid.x_centres, zb=s.zb))
        p = animation.write_cycle_gif(frames, 2 * math.pi / case["k"], case["T"], args.out, case["name"])
    finally:
        sed.close()
    print(json.dumps({"animation": p, "frames": len(frames)}))


def cmd_bedflux(args):
    import csv

    from . import figures
    _set_formats(args, "bedflux")
    shields, q = [], []
    for p in args.inputs:
        path = Path(p)
        if not path.exists():
            raise AnalysisInputError(f"bedflux: input {p}: does not exist")
        if path.suffix == ".csv":
            recs = list(csv.DictReader(open(path)))
        else:
            try:
                obj = json.loads(path.read_text())
            except json.JSONDecodeError as e:
                raise AnalysisInputError(f"bedflux: input {p}: not JSON ({e})") from None
            recs = obj if isinstance(obj, list) else obj.get("records", [obj])
        for r in recs:
            ks = next((k for k in ("tau_star", "shields") if k in r), None)
            kq = next((k for k in ("q_star", "q_star_dem") if k in r), None)
            if ks is None or kq is None:
                raise AnalysisInputError(f"bedflux: input {p}: record {r!r} lacks tau_star (or shields) "
                                         "and q_star (or q_star_dem)")
            shields.append(float(r[ks]))
            q.append(float(r[kq]))
    out = Path(args.out_dir)
    drawn = figures.fig06_bed_flux(shields, q, out / "fig06")
    print(json.dumps({"figures": drawn, "points": len(q)}))


def cmd_synthetic(args):
    from .io import parse_case
    from .synthetic_case import write_case_inputs
    case = parse_case(args.case_json)
    if not (math.isfinite(args.periods) and args.periods >= 1):
        raise AnalysisInputError(f"synthetic: --periods = {args.periods}: allowed a number >= 1 "
                                 "(the sediment record after the 2-period lead-in)")
    print(json.dumps(write_case_inputs(case, Path(args.out_dir), args.periods)))


COMMANDS = {"case": cmd_case, "table": cmd_table, "export-paraview": cmd_export, "animate": cmd_animate,
            "bedflux": cmd_bedflux, "synthetic": cmd_synthetic, "scour-fit": cmd_scour_fit,
            "near-bed": cmd_near_bed, "surface-harmonics": cmd_surface_harmonics, "mobile-layer": cmd_mobile_layer}


def main(argv=None):
    args = _parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    try:
        COMMANDS[args.command](args)
    except AnalysisInputError as e:
        print(f"analysis: error: {e}", file=sys.stderr)
        return 2
    return 0
