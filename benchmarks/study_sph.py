"""Speed against accuracy and stability of the WCSPH fluid stage (issue 6, fluid half).

    python -m benchmarks study_sph point --spec '<json>' --out ROW.json [--threads 1]
    python -m benchmarks study_sph points --config config/studies.yaml      # list the points
    python -m benchmarks study_sph collect --rows DIR --out DIR             # CSV + figures

One *point* is one setting of the solver on one reference scene, run to the end, timed (wall
and process-CPU seconds) and scored from its output file alone:

* ``standing_wave`` (the wave flume of :mod:`fluid_stage.flume`, a Xie case): errors against
  linear theory (REFERENCE W4, W5) from :func:`fluid_stage.flume_validation.analyse` over the
  stored periods after spin-up: ``err_range`` = |mean wall range / 2H - 1|, ``err_node_u`` =
  |near-bed node velocity amplitude / theory - 1|; ``error`` = the larger of the two.
* ``dambreak`` (Martin & Moyce n^2 = 2, ``config/scenes/dambreak_validation.yaml`` with the
  resolution given as particles across the column): ``error`` = max |Z - Z_MM(T)| for
  T <= 2.5 (REFERENCE B1, no start-time shift), ``err_front_shifted`` with the shift <= 0.2
  that B1 allows.
* ``stability`` (the flume run for >= 10 periods): ``stable`` when it reaches the end;
  otherwise ``t_fail`` and the solver's own diagnostic (:class:`fluid_stage.simulation.
  HealthError`: NaN, density band, particle leaving the domain, dt floor, moved too far);
  any other exception is recorded with ``guard`` = its class (a failure the guards missed).

A point's ``spec``: ``{"study": ..., "kind": ..., "name": ..., "case": ..., "knob": ..., "value": ...,
"set": {"dotted.key": value, ...}, "periods": n, "spinup": n, "frames_per_period": n}`` for
the flume (keys of ``config/flume/default.yaml``'s ``flume:`` section, dotted), or
``{"study": "dambreak", "particles_across": n, "set": {"solver.cfl": ...}}``. The workflow
(``rules/studies.smk``) builds one job per point from ``config/studies.yaml`` and then the
charts (``collect``): cost (CPU s) against error with the Pareto front
(:mod:`benchmarks.tradeoff`), and the stability map.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
log = logging.getLogger("benchmarks.study_sph")


# a tradeoff study's name -> the scene it runs (its kind); two studies of one kind differ in
# their base: ``standing_wave`` around the study base of the first rows (Verlet, CFL 0.2),
# ``standing_wave_default`` around the flume's shipped default (symplectic, CFL 0.4)
TRADEOFF_KINDS = {"standing_wave": "standing_wave", "standing_wave_default": "standing_wave",
                  "dambreak": "dambreak"}


def point_kind(spec: dict) -> str:
    """The scene a point runs: ``spec['kind']``, else its study's kind (rows made before the
    kind existed carry the study only)."""
    return spec.get("kind") or TRADEOFF_KINDS.get(spec["study"], spec["study"])


# ---------------------------------------------------------------------------------------------
# overrides
# ---------------------------------------------------------------------------------------------
def nested(dotted: dict) -> dict:
    """{"solver.cfl": 0.3, "dp": 0.01} -> {"solver": {"cfl": 0.3}, "dp": 0.01}."""
    out: dict = {}
    for key, value in (dotted or {}).items():
        parts = key.split(".")
        d = out
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = value
    return out


def _merge(a: dict, b: dict) -> dict:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


# ---------------------------------------------------------------------------------------------
# one point
# ---------------------------------------------------------------------------------------------
def _failure(exc) -> dict:
    """The row of a point the solver's health guards stopped (a HealthError)."""
    from fluid_stage.simulation import HEALTH_NAMES
    return dict(status="unstable", stable=False, t_fail=float(getattr(exc, "time", math.nan)),
                step_fail=int(getattr(exc, "step", -1)),
                guard=f"HealthError: {HEALTH_NAMES.get(getattr(exc, 'code', -1), '?')}",
                diagnostic=str(exc))


def flume_point_plan(spec: dict):
    """The flume plan of a standing-wave or stability point (validated; no compute)."""
    from fluid_stage import flume as F
    periods = int(spec.get("periods", 9))
    spinup = int(spec.get("spinup", max(periods - 3, 0)))
    fpp = int(spec.get("frames_per_period", 25))
    over = _merge(nested(spec.get("set", {})),
                  {"run": {"spinup_periods": spinup, "stored_periods": periods - spinup,
                           "frames_per_period": fpp}, "progress_interval_s": 30.0})
    return F.plan_from_args(str(F.DEFAULT_CONFIG_PATH), spec.get("case", "xie1"), over)


def dambreak_point_config(spec: dict) -> dict:
    """The validated scene config of a dam-break point (no compute)."""
    from fluid_stage.scenes import load_scene, validate_scene
    cfg = load_scene(ROOT / "config" / "scenes" / "dambreak_validation.yaml")
    a = cfg["geometry"]["water_width"]
    cfg["geometry"]["dp"] = a / int(spec.get("particles_across", 20))
    return validate_scene(_merge(cfg, nested(spec.get("set", {}))))


def check_points(points: dict) -> None:
    """Build every point's plan or scene config (what its job would run first), so that a bad
    knob, value or case is one error naming the point before any job runs (the workflow calls
    this at parse time). Raises ValueError."""
    for name, spec in points.items():
        try:
            if point_kind(spec) == "dambreak":
                dambreak_point_config(spec)
            else:
                flume_point_plan(spec)
        except (ValueError, KeyError, TypeError) as e:
            raise ValueError(f"config key studies.sph: point {name} ({spec.get('knob')} = "
                             f"{spec.get('value')}): {e}") from None


def run_flume_point(spec: dict, threads=1, keep=None) -> dict:
    """A standing-wave or stability point: run the flume, score it from its field file."""
    from fluid_stage import flume as F
    from fluid_stage.flume_validation import analyse
    from fluid_stage.simulation import HealthError
    periods = int(spec.get("periods", 9))
    plan = flume_point_plan(spec)
    spinup = int(plan.section["run"]["spinup_periods"])
    row = dict(study=spec["study"], kind=point_kind(spec), name=spec.get("name", ""),
               knob=spec.get("knob", ""), value=str(spec.get("value", "")), knobs=spec.get("knobs"),
               case=plan.case_name, dp=plan.dp,
               H_over_dp=plan.H / plan.dp, periods=periods, threads=threads,
               settings=json.dumps(spec.get("set", {}), sort_keys=True))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(keep) if keep else Path(tmp) / "point.nc"
        cpu0, wall0 = time.process_time(), time.perf_counter()
        try:
            s = F.run_flume(plan, out, threads=threads)
        except HealthError as exc:          # the guards' diagnostic is the result here; any
            # other exception is a defect of the study, not a data point: it propagates
            row.update(wall_s=time.perf_counter() - wall0, cpu_s=time.process_time() - cpu0,
                       error=math.nan, **_failure(exc))
            return row
        row.update(wall_s=time.perf_counter() - wall0, cpu_s=time.process_time() - cpu0,
                   status="ok", stable=True, t_fail=math.nan, step_fail=-1, guard="",
                   diagnostic="", n_particles=s["n_particles"], steps=s["steps"],
                   t_end=s["t_end"],
                   # without the job's numba cache load (cpu_s and wall_s include it: one
                   # process per point), for the cheap points where it is most of the cost
                   loop_wall_s=s["loop_wall_s"], solver_wall_s=s["solver_wall_s"])
        if periods - spinup >= 1 and spinup >= 3:
            r = analyse(out)
            row.update(err_range=abs(r["wall_range_error_converged"]),
                       err_node_u=abs(r["node_velocity_ratio"] - 1.0),
                       wall_range_ratio=1.0 + r["wall_range_error_converged"],
                       node_velocity_ratio=r["node_velocity_ratio"],
                       reflection=r["reflection"]["reflection_coefficient"],
                       decay_per_L=r.get("incident_decay_per_wavelength", math.nan),
                       streaming_ratio=r.get("streaming_ratio_to_LH", math.nan))
            row["error"] = max(row["err_range"], row["err_node_u"])
        else:
            row["error"] = math.nan
    return row


def run_dambreak_point(spec: dict, threads=1) -> dict:
    """Martin & Moyce dam break at ``particles_across`` particles across the column."""
    import numpy as np

    from fluid_stage import diagnostics as D
    from fluid_stage.io import read_snapshots
    from fluid_stage.run import run_scene
    from fluid_stage.simulation import HealthError
    n_across = int(spec.get("particles_across", 20))
    cfg = dambreak_point_config(spec)
    row = dict(study="dambreak", kind="dambreak", name=spec.get("name", ""), knob=spec.get("knob", ""),
               value=str(spec.get("value", "")), knobs=spec.get("knobs"), particles_across=n_across, threads=threads,
               settings=json.dumps(spec.get("set", {}), sort_keys=True))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "dambreak.nc"
        cpu0, wall0 = time.process_time(), time.perf_counter()
        try:
            summary = run_scene(cfg, out, threads=threads, progress_interval_s=30.0)
        except HealthError as exc:
            row.update(wall_s=time.perf_counter() - wall0, cpu_s=time.process_time() - cpu0,
                       error=math.nan, **_failure(exc))
            return row
        row.update(wall_s=time.perf_counter() - wall0, cpu_s=time.process_time() - cpu0,
                   status="ok", stable=True, guard="", diagnostic="",
                   n_particles=summary["n_particles"], steps=summary["steps"])
        s = read_snapshots(out)
    dp, a = cfg["geometry"]["dp"], cfg["geometry"]["water_width"]
    T = s["time"] / D.dambreak_time_scale(a)
    Z = np.array([D.front_position(s["x"][i], s["z"][i], s["kind"], dp) / a
                  for i in range(T.size)])
    sel = T <= 2.5
    row["error"] = float(np.max(np.abs(Z[sel] - D.interpolate_reference(
        D.MARTIN_MOYCE_FRONT, T[sel]))))
    row["err_front_shifted"] = float(min(
        np.max(np.abs(Z[sel] - D.interpolate_reference(D.MARTIN_MOYCE_FRONT, T[sel] + d)))
        for d in np.linspace(0.0, 0.2, 41)))
    row["ritter_bound_respected"] = bool(np.all(Z <= D.ritter_front(T) + 1e-5))
    return row


def run_point(spec: dict, threads=1) -> dict:
    kind = point_kind(spec)
    if kind == "dambreak":
        return run_dambreak_point(spec, threads)
    if kind in ("standing_wave", "stability"):
        return run_flume_point(spec, threads)
    raise ValueError(f"study = {spec['study']!r}: allowed {', '.join(TRADEOFF_KINDS)}, stability")


# ---------------------------------------------------------------------------------------------
# the point list of a studies config
# ---------------------------------------------------------------------------------------------
def _slug(v) -> str:
    return str(v).replace(".", "p").replace("-", "m").replace("/", "_").replace(" ", "")


def expand_points(cfg: dict) -> dict:
    """{name: spec} of every point of ``cfg['sph']`` (config/studies.yaml):
    ``tradeoff.<study>``: a base setting plus one knob varied at a time (a knob value equal to
    the base's is the shared ``<study>__base`` point, run once; ``spec['knobs']`` lists every
    (knob, value) a point stands for); ``stability``: the full product of the axes (plus named
    ``extra`` points)."""
    import itertools
    sph = cfg.get("sph", {})
    points = {}

    def scored(common, where):
        # run_flume_point scores a point only with >= 3 spin-up periods and >= 1 stored one
        periods = int(common.get("periods", 9))
        spinup = int(common.get("spinup", max(periods - 3, 0)))
        if spinup < 3 or periods - spinup < 1:
            raise ValueError(f"config key studies.sph.{where}: periods = {periods}, spinup = {spinup} "
                             f"is not allowed: spinup >= 3 and periods - spinup >= 1 (the scored periods)")
    for study, sec in (sph.get("tradeoff") or {}).items():
        if study not in TRADEOFF_KINDS:
            raise ValueError(f"config key studies.sph.tradeoff.{study}: unknown study; allowed "
                             f"{', '.join(TRADEOFF_KINDS)}")
        kind = TRADEOFF_KINDS[study]
        base = dict(sec.get("base", {}))
        common = {k: sec[k] for k in ("case", "periods", "spinup", "frames_per_period")
                  if k in sec}
        if kind != "dambreak":
            scored(common, f"tradeoff.{study}")
        base_across = sec.get("particles_across", 20)
        for knob, values in sec["knobs"].items():
            for v in values:
                if knob == "particles_across":
                    setting, across = dict(base), v
                    is_base = v == base_across
                else:
                    setting, across = dict(base, **{knob: v}), base_across
                    is_base = knob in base and base[knob] == v
                name = (f"{study}__base" if is_base else
                        f"{study}__{_slug(knob.split('.')[-1])}-{_slug(v)}")
                spec = points.setdefault(name, dict(common, study=study, kind=kind, name=name,
                                                    set=setting, knobs=[]))
                if kind == "dambreak":
                    spec["particles_across"] = across
                spec["knobs"].append([knob, v])
                spec["knob"], spec["value"] = ("base", "base") if is_base else (knob, v)
    st = sph.get("stability")
    if st:
        axes = st["axes"]
        keys = list(axes)
        common = {k: st[k] for k in ("case", "periods", "spinup", "frames_per_period")
                  if k in st}
        scored(common, "stability")
        for combo in itertools.product(*(axes[k] for k in keys)):
            setting = dict(st.get("base", {}), **dict(zip(keys, combo)))
            name = "stability__" + "__".join(f"{_slug(k.split('.')[-1])}-{_slug(v)}" for k, v in
                                               zip(keys, combo))
            points[name] = dict(common, study="stability", name=name, set=setting,
                                knob="map", value="/".join(str(v) for v in combo))
        for label, setting in (st.get("extra") or {}).items():
            name = f"stability__{_slug(label)}"
            points[name] = dict(common, study="stability", name=name,
                                set=dict(st.get("base", {}), **setting), knob="extra",
                                value=label)
    return points


# ---------------------------------------------------------------------------------------------
# collect: CSV + charts
# ---------------------------------------------------------------------------------------------
def collect(rows_dir, out_dir) -> dict:
    """Gather the point rows under ``rows_dir`` into ``sph_tradeoff.csv`` (Pareto front marked
    per study), ``sph_stability.csv`` and their figures in ``out_dir``."""
    from benchmarks import tradeoff as TR
    rows = [json.loads(p.read_text()) for p in sorted(Path(rows_dir).glob("*.json"))]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    trade = []
    for r in rows:
        if r["study"] in TRADEOFF_KINDS:
            for knob, value in r.get("knobs") or [[r["knob"], r["value"]]]:
                trade.append(dict(r, knob=knob, value=str(value)))
    if trade:
        TR.mark_pareto(trade, group_keys=("study",))
        written.append(TR.write_csv(trade, out / "sph_tradeoff.csv"))
        labels = {"standing_wave": "max(|range/2H - 1|, |u_node/theory - 1|)",
                  "dambreak": "max |Z - Z_MM| (T <= 2.5, no shift)"}
        for study, kind in TRADEOFF_KINDS.items():
            sel = [r for r in trade if r["study"] == study]
            if sel:
                written.append(TR.speed_accuracy_figure(
                    sel, out / f"sph_tradeoff_{study}", f"WCSPH {study}: cost vs error "
                    f"(one knob at a time from the base)", error_label=labels[kind]))
    stab = [r for r in rows if r["study"] == "stability"]
    if stab:
        for r in stab:
            s = json.loads(r["settings"])
            for k, v in s.items():
                r[k.split(".")[-1]] = v
        written.append(TR.write_csv(stab, out / "sph_stability.csv"))
        grid = [r for r in stab if r["knob"] == "map"]
        if grid:
            axes = [k for k in ("cfl", "coefsound", "density_diffusion", "viscosity")
                    if k in grid[0]]
            if len(axes) >= 2:
                written.append(TR.stability_figure(
                    grid, out / "sph_stability", axes[0], axes[1], axes[2:],
                    f"WCSPH standing wave ({grid[0].get('case')}, dp {grid[0].get('dp')} m, "
                    f"{grid[0].get('periods')} T)", t_label="t_fail [s]"))
    return {"rows": len(rows), "files": [str(p) for p in written]}


# ---------------------------------------------------------------------------------------------
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks study_sph")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("point", help="run one point, write its row as JSON")
    p.add_argument("--spec", required=True, help="JSON spec (see the module docstring)")
    p.add_argument("--out", required=True)
    p.add_argument("--threads", type=int, default=1)
    q = sub.add_parser("points", help="list the points of a studies config")
    q.add_argument("--config", default=str(ROOT / "config" / "studies.yaml"))
    c = sub.add_parser("collect", help="CSV + figures from the point rows")
    c.add_argument("--rows", required=True)
    c.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    if args.cmd == "point":
        spec = json.loads(args.spec)
        row = run_point(spec, threads=args.threads)
        row["load_average"] = list(os.getloadavg())
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_name(out.name + ".part")
        tmp.write_text(json.dumps(row, indent=1, default=float))
        tmp.replace(out)
        print(json.dumps({k: row.get(k) for k in ("name", "status", "error", "wall_s",
                                                   "cpu_s", "t_fail")}, default=float))
        return 0
    if args.cmd == "points":
        import yaml
        cfg = yaml.safe_load(Path(args.config).read_text())
        for name, spec in expand_points(cfg.get("studies", cfg)).items():
            print(name, json.dumps(spec))
        return 0
    print(json.dumps(collect(args.rows, args.out)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
