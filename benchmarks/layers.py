"""Both stages on 2 threads under numba's two threading layers, quiet and beside another job:
``python -m benchmarks layers --stage dem|sph [--quick] [--out results/bench/layers_<stage>.json]``.

Why: the sediment CLI keeps numba's default layer (OpenMP without TBB) and the fluid CLI prefers
``workqueue`` (``fluid_stage._jit.prefer_workqueue_threading_layer``); README § Fluid stage gives
the reasons as measurements, and this is them. The layer is fixed when a process first runs a
parallel region, so every row is a child process of its own with ``NUMBA_THREADING_LAYER`` set.
"Beside another job" starts one single-threaded busy process (a pure-Python loop) before the
child and stops it after: a run next to one other 1-thread job on this 2-core machine.

Rows (each the median of ``--repeats`` timed calls after a warm-up, every row run in each of
``--rounds`` rounds, in reversed order every other round; the speeds compared are the medians
over the rounds, with their range):
* ``dem``: the settled 5k periodic bed of ``benchmarks dem`` (1k with ``--quick``), fluid forcing
  on, 2 threads, ``n`` substeps per call: DEM steps per wall second.
* ``sph``: the dam break of ``benchmarks sph`` at ~40k particles (~3k with ``--quick``),
  Laminar+SPS, 20 steps per call: wall ms per step; also 1 thread beside the busy job, the
  baseline that 2 threads must beat there.
``--quick`` runs the quiet rows only. Last line:
``layers_<stage>_omp_over_workqueue_quiet=<ratio of speeds, > 1: OpenMP faster>``.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

LAYERS = ("omp", "workqueue")


def _child(args) -> int:
    import numba
    if args.stage == "dem":
        from benchmarks.dem import _bed, measure
        bed = _bed(1000 if args.quick else 5000, args.cache, 2)
        r = measure(bed, args.threads, True, 300 if args.quick else 2000, args.repeats)
        r["speed"] = r["mpsteps_per_wall_s"] * 1e6 / r["n_particles"]     # steps per wall-s
        r["speed_unit"] = "DEM steps per wall second"
    else:
        from benchmarks.sph import measure
        from fluid_stage._jit import set_threads
        set_threads(args.threads)
        r = measure(3000 if args.quick else 40000, args.threads, args.repeats,
                    5 if args.quick else 20, "laminar_sps")
        r["speed"] = 1.0 / r["wall_per_step"]
        r["speed_unit"] = "SPH steps per wall second"
    r["threading_layer"] = numba.threading_layer() if args.threads > 1 else "none (1 thread)"
    print(json.dumps(r, default=float))
    return 0


def _run_child(stage, layer, competing, threads, args) -> dict:
    env = dict(os.environ, NUMBA_THREADING_LAYER=layer, NUMBA_NUM_THREADS="2")
    busy = None
    if competing:
        busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        time.sleep(1.0)                          # let it take its core
    try:
        cmd = [sys.executable, "-m", "benchmarks", "layers", "--child", "--stage", stage,
               "--threads", str(threads), "--cache", args.cache, "--repeats", str(args.repeats)]
        out = subprocess.run(cmd + (["--quick"] if args.quick else []), env=env,
                             capture_output=True, text=True, check=False,
                             cwd=Path(__file__).resolve().parent.parent)
    finally:
        if busy is not None:
            busy.kill()
            busy.wait()
    if out.returncode != 0:
        raise RuntimeError(f"layers child ({stage}, {layer}, competing={competing}) failed:\n"
                           f"{out.stderr[-2000:]}")
    row = json.loads(out.stdout.strip().splitlines()[-1])
    if threads > 1 and row["threading_layer"] != layer:
        raise RuntimeError(f"asked for threading layer {layer!r}, numba ran "
                           f"{row['threading_layer']!r}")
    row.update(stage=stage, requested_layer=layer if threads > 1 else None,
               competing_jobs=int(competing))
    return row


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks layers")
    p.add_argument("--stage", choices=["dem", "sph"], required=True)
    p.add_argument("--quick", action="store_true", help="smoke: small scene, quiet rows only")
    p.add_argument("--out", default=None, help="default results/bench/layers_<stage>.json")
    p.add_argument("--cache", default="results/bench")
    p.add_argument("--repeats", type=int, default=3, help="timed calls per child (median)")
    p.add_argument("--rounds", type=int, default=3,
                   help="rounds over all rows (the speed is the median over rounds; this "
                        "machine's noise between rounds is larger than within a child)")
    p.add_argument("--threads", type=int, default=2, help=argparse.SUPPRESS)
    p.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    for flag in ("repeats", "rounds"):
        if getattr(args, flag) < 1:
            p.error(f"--{flag} = {getattr(args, flag)}: allowed an integer >= 1")
    if args.child:
        return _child(args)
    load_start = os.getloadavg()
    rows = []
    runs = [(layer, c, 2) for c in ((0,) if args.quick else (0, 1)) for layer in LAYERS]
    if args.stage == "sph" and not args.quick:
        runs.append(("omp", 1, 1))               # 1 thread beside the busy job: the baseline
    for k in range(args.rounds):
        for layer, competing, threads in (runs if k % 2 == 0 else runs[::-1]):
            r = _run_child(args.stage, layer, competing, threads, args)
            r["round"] = k
            rows.append(r)
            print(f"round {k}: {args.stage} {threads} thread(s) layer {r['threading_layer']:16s} "
                  f"beside {competing} busy job(s): {r['speed']:9.1f} {r['speed_unit']}",
                  flush=True)
    speed, spread = {}, {}
    for key in {(r["requested_layer"], r["competing_jobs"]) for r in rows}:
        v = [r["speed"] for r in rows if (r["requested_layer"], r["competing_jobs"]) == key]
        speed[key], spread[key] = statistics.median(v), (min(v), max(v))
    for key in sorted(speed, key=str):
        print(f"median over {args.rounds} round(s): layer {key[0] or '1 thread'}, beside "
              f"{key[1]} busy job(s): {speed[key]:.1f} (range {spread[key][0]:.1f}-"
              f"{spread[key][1]:.1f})", flush=True)
    ratios = {f"omp_over_workqueue_{'quiet' if c == 0 else 'beside_1_job'}":
              speed[("omp", c)] / speed[("workqueue", c)]
              for c in sorted({k[1] for k in speed if k[0] is not None})}
    if (None, 1) in speed:
        for layer in LAYERS:
            ratios[f"2_threads_{layer}_over_1_thread_beside_1_job"] = \
                speed[(layer, 1)] / speed[(None, 1)]
    out = Path(args.out or f"results/bench/layers_{args.stage}.json")
    out.parent.mkdir(parents=True, exist_ok=True)
    medians = [dict(layer=k[0] or "1 thread", competing_jobs=k[1], speed_median=v,
                    speed_min=spread[k][0], speed_max=spread[k][1]) for k, v in speed.items()]
    out.write_text(json.dumps(dict(stage=args.stage, rows=rows, medians=medians, ratios=ratios,
                                   rounds=args.rounds,
                                   load_average=dict(start=load_start, end=os.getloadavg(),
                                                     cpus=os.cpu_count()),
                                   quick=args.quick), indent=1, default=float))
    for k, v in ratios.items():
        print(f"{k}: {v:.2f}")
    print(f"layers_{args.stage}_omp_over_workqueue_quiet={ratios['omp_over_workqueue_quiet']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
