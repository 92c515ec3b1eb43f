"""DEM on 2 threads under numba's two threading layers, quiet and beside another job:
``python -m benchmarks dem_layers [--quick] [--out results/bench/dem_layers.json]``.

Why: the sediment CLI keeps numba's default layer (OpenMP without TBB) and the fluid CLI prefers
``workqueue`` (``fluid_stage._jit.prefer_workqueue_threading_layer``); README § Fluid stage gives
the reason as a measurement, and this is it. The layer is fixed when a process first runs a
parallel region, so every row is a child process of its own with ``NUMBA_THREADING_LAYER`` set.
"Beside another job" starts one single-threaded busy process (a pure-Python loop) before the
child and stops it after, which is the situation of a DEM run next to one other 1-thread job.

Each child: the settled 5k periodic bed of ``benchmarks dem`` (1k with ``--quick``), fluid
forcing on (as in a run), 2 threads, warm-up, then the median of ``--repeats`` timed calls of
``n`` substeps; reported as DEM steps per wall second and million particle-steps per wall and
CPU second. Last line: ``dem_layers_omp_over_workqueue_quiet=<ratio of wall rates>``.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

LAYERS = ("omp", "workqueue")


def _child(args) -> int:
    import numba

    from benchmarks.dem import _bed, measure
    bed = _bed(1000 if args.quick else 5000, args.cache, 2)
    n = 300 if args.quick else 2000
    r = measure(bed, 2, True, n, args.repeats)
    r["threading_layer"] = numba.threading_layer()
    r["steps_per_wall_s"] = r["mpsteps_per_wall_s"] * 1e6 / r["n_particles"]
    print(json.dumps(r))
    return 0


def _run_child(layer, competing, args) -> dict:
    env = dict(os.environ, NUMBA_THREADING_LAYER=layer, NUMBA_NUM_THREADS="2")
    busy = None
    if competing:
        busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        time.sleep(1.0)                          # let it take its core
    try:
        cmd = [sys.executable, "-m", "benchmarks", "dem_layers", "--child",
               "--cache", args.cache, "--repeats", str(args.repeats)] + (["--quick"] if args.quick else [])
        out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False,
                             cwd=Path(__file__).resolve().parent.parent)
    finally:
        if busy is not None:
            busy.kill()
            busy.wait()
    if out.returncode != 0:
        raise RuntimeError(f"dem_layers child ({layer}, competing={competing}) failed:\n"
                           f"{out.stderr[-2000:]}")
    row = json.loads(out.stdout.strip().splitlines()[-1])
    if row["threading_layer"] != layer:
        raise RuntimeError(f"asked for threading layer {layer!r}, numba ran "
                           f"{row['threading_layer']!r}")
    row.update(requested_layer=layer, competing_jobs=int(competing))
    return row


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks dem_layers")
    p.add_argument("--quick", action="store_true", help="smoke: 1k bed, few steps, quiet only")
    p.add_argument("--out", default="results/bench/dem_layers.json")
    p.add_argument("--cache", default="results/bench")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.repeats < 1:
        p.error(f"--repeats = {args.repeats}: allowed an integer >= 1")
    if args.child:
        return _child(args)
    load_start = os.getloadavg()
    rows = []
    for competing in ((0,) if args.quick else (0, 1)):
        for layer in LAYERS:
            r = _run_child(layer, competing, args)
            rows.append(r)
            print(f"layer {layer:9s} beside {competing} busy job(s): {r['steps_per_wall_s']:8.0f} "
                  f"steps/wall-s  {r['mpsteps_per_wall_s']:6.2f} M particle-steps/wall-s  "
                  f"{r['mpsteps_per_cpu_s']:6.2f} M/CPU-s  (N = {r['n_particles']})", flush=True)
    rate = {(r["requested_layer"], r["competing_jobs"]): r["steps_per_wall_s"] for r in rows}
    ratios = {f"omp_over_workqueue_{'quiet' if c == 0 else 'beside_1_job'}":
              rate[("omp", c)] / rate[("workqueue", c)] for c in sorted({k[1] for k in rate})}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(dict(rows=rows, ratios=ratios, threads=2, fluid=True,
                                   load_average=dict(start=load_start, end=os.getloadavg(),
                                                     cpus=os.cpu_count()),
                                   quick=args.quick), indent=1))
    for k, v in ratios.items():
        print(f"{k}: {v:.2f}")
    print(f"dem_layers_omp_over_workqueue_quiet={ratios['omp_over_workqueue_quiet']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
