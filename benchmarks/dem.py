"""DEM throughput: ``python -m benchmarks dem [--quick] [--out results/bench/dem.json]``.

Settled periodic beds of 5k and 20k grains (the 20k bed is the 5k bed tiled 4× along x, then
relaxed) at Δt = 4.5e-6 s, default contact set, 1 and 2 threads, without and with fluid forcing
(bilinear/linear-in-time sampling, bed-following exposure, drag + lift + added mass + buoyancy).
The rolling moment's cost (``contact.rolling_friction`` 0.2 against 0, serial kernel, timed
alternately, 11 rounds) is a row of its own; "alternately" means in rounds whose order reverses
every round, so that neither system always runs first. Median of ≥ 3 runs; million particle-steps
per CPU-second, CPU-seconds from ``time.process_time`` (all threads of this process, so
time-sharing with other jobs on a loaded machine does not count, and idle spinning of worker
threads does); the wall-clock rate is reported next to it.
Reference (issue 3, same machine class): LAMMPS true 2D 1.15e7, LIGGGHTS 5.1–7.6e6, Yade 1.6e6
particle-steps per CPU-second. Last line: ``dem_mpsteps_1t=<5k bed, 1 thread, no fluid>``.

One thread runs the serial kernel, more threads the prange kernel (same half Verlet table and two
passes per substep, one block per thread). The 2-thread speed-up at 20k is a row of its own:
measured on wall time (meaningless on a loaded machine, so the load average is recorded) and
bounded from CPU time as 2 × (prange kernel on 1 thread) / (serial kernel), the two measured
interleaved in one process, which time-sharing does not distort.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np


def _bed(n_target, cache_dir, threads):
    from sediment_stage import config
    from sediment_stage.bed import settle
    path = Path(cache_dir) / f"bed_{n_target}.npz"
    if path.exists():
        d = np.load(path)
        return {k: d[k] for k in d.files}
    D = 0.004
    L = max(0.1, math.sqrt(n_target) * D * 1.6)
    thick = n_target * math.pi * (D / 2) ** 2 / 0.82 / L
    cfg = config.validate({"bed": {"x1": L, "thickness": thick, "far_end": "periodic",
                                   "ke_threshold": 1e-9, "seed": 7}})
    s, info = settle(cfg, threads=threads)
    out = dict(x=s.x, z=s.z, fixed=1 - s.free, L=np.array(L), z_bottom=np.array(info["z_bottom"]))
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, **out)
    return out


def _tile(bed, k):
    L = float(bed["L"])
    x = np.concatenate([bed["x"] + i * L for i in range(k)])
    z = np.tile(bed["z"], k)
    fixed = np.tile(bed["fixed"], k)
    return dict(x=x, z=z, fixed=fixed, L=np.array(k * L), z_bottom=bed["z_bottom"])


def _system(bed, threads, fluid_on, rolling_friction=0.0):
    from sediment_stage import config
    from sediment_stage.bed import make_system
    from sediment_stage.engine import FluidParams
    L = float(bed["L"])
    cfg = config.validate({"bed": {"x0": 0.0, "x1": L, "far_end": "periodic"},
                           "contact": {"rolling_friction": rolling_friction}})
    fl = FluidParams(on=fluid_on, submerged=True, exposure="bed_following", lift_model="paper")
    s = make_system(cfg, bed["x"], bed["z"], bed["fixed"], float(bed["z_bottom"]),
                    threads=threads, fluid=fl, sections=[0.25 * L, 0.5 * L])
    return s


def _frames(L):
    """A log-law-like near-bed flow at u* = 0.02 m/s over the bed (two frames, 0.05 s apart)."""
    xg = np.linspace(-0.01, L + 0.01, 64)
    zg = np.linspace(-0.1, 0.1, 201)
    X, Z = np.meshgrid(xg, zg)
    u = 0.02 / 0.41 * np.log1p(np.maximum(Z, 0) / 3.3e-4)
    w = np.zeros_like(u)
    c = lambda a: np.ascontiguousarray(a, dtype=np.float64)
    grid = np.array([xg[0], xg[1] - xg[0], zg[0], zg[1] - zg[0]])
    return (c(u), c(w), c(0.9 * u), c(w), 0.0, 1e9, grid)


def measure(bed, threads, fluid_on, n_steps, repeats, force_parallel=False):
    from sediment_stage._jit import set_threads
    set_threads(threads)
    s = _system(bed, threads, fluid_on)
    s.force_parallel = force_parallel
    frames = _frames(float(bed["L"])) if fluid_on else None
    s.advance(200, frames)                      # compile / warm up
    rates, wall_rates = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        c = time.process_time()
        s.advance(n_steps, frames)
        wall = time.perf_counter() - t
        cpu = time.process_time() - c
        rates.append(s.n * n_steps / cpu / 1e6)
        wall_rates.append(s.n * n_steps / wall / 1e6)
    return dict(n_particles=int(s.n), threads=threads, fluid=fluid_on, n_steps=n_steps,
                kernel="parallel" if (force_parallel or threads > 1) else "serial",
                repeats=repeats, mpsteps_per_cpu_s=statistics.median(rates),
                mpsteps_per_wall_s=statistics.median(wall_rates),
                all_runs=rates, all_runs_wall=wall_rates, rebuilds=int(s.n_rebuilds),
                mean_neighbours=float(np.mean(s.nnbr[s.free == 1])))


def _interleave(systems, n_steps, repeats):
    """Million particle-steps per CPU-second of each system, timed alternately (a shared load
    hits all of them alike; the order reverses every round, so a drift within a round does not
    favour one): one list of ``repeats`` rates per system, entry r of each from round r."""
    rates = tuple([] for _ in systems)
    for r in range(repeats):
        order = range(len(systems)) if r % 2 == 0 else reversed(range(len(systems)))
        for k in order:
            s = systems[k]
            c = time.process_time()
            s.advance(n_steps)
            rates[k].append(s.n * n_steps / (time.process_time() - c) / 1e6)
    return rates


def measure_interleaved(bed, n_steps, repeats):
    """Serial kernel and prange kernel on 1 thread, timed alternately (a shared load hits both)."""
    from sediment_stage._jit import set_threads
    set_threads(1)
    systems = []
    for fp in (False, True):
        s = _system(bed, 1, False)
        s.force_parallel = fp
        s.advance(200)
        systems.append(s)
    rates = _interleave(systems, n_steps, repeats)
    return [dict(n_particles=int(s.n), threads=1, fluid=False, n_steps=n_steps,
                 kernel="parallel" if s.force_parallel else "serial", interleaved=True,
                 repeats=repeats, mpsteps_per_cpu_s=statistics.median(r), all_runs=r)
            for s, r in zip(systems, rates)]


def measure_rolling(bed, n_steps, repeats, mu_r=0.2):
    """Serial kernel without and with the rolling moment (contact.rolling_friction), timed
    alternately in one process: the cost of the moment (kernels.rolling_torque in the pair pass,
    kernels.rolling_walls_range for the walls)."""
    from sediment_stage._jit import set_threads
    set_threads(1)
    systems = []
    for m in (0.0, mu_r):
        s = _system(bed, 1, False, rolling_friction=m)
        s.advance(200)
        systems.append(s)
    rates = _interleave(systems, n_steps, repeats)
    return [dict(n_particles=int(s.n), threads=1, fluid=False, n_steps=n_steps, kernel="serial",
                 interleaved=True, rolling_friction=m, repeats=repeats,
                 mpsteps_per_cpu_s=statistics.median(r), all_runs=r)
            for s, m, r in zip(systems, (0.0, mu_r), rates)]


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m benchmarks dem")
    p.add_argument("--quick", action="store_true", help="smoke: 1k bed, few steps")
    p.add_argument("--out", default="results/bench/dem.json")
    p.add_argument("--cache", default="results/bench")
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    load_start = os.getloadavg()
    import numba
    max_t = min(2, numba.config.NUMBA_NUM_THREADS)
    rows = []
    if a.quick:
        bed = _bed(1000, a.cache, max_t)
        sizes = [("1k", bed, 500)]
    else:
        b5 = _bed(5000, a.cache, max_t)
        sizes = [("5k", b5, 2000), ("20k", _tile(b5, 4), 500)]
    for label, bed, n in sizes:
        for th in sorted({1, max_t}):
            for fl in (False, True):
                r = measure(bed, th, fl, n, a.repeats)
                r["bed"] = label
                rows.append(r)
                print(f"{label:>4} threads={th} fluid={'yes' if fl else 'no ':>3} "
                      f"N={r['n_particles']:6d}  {r['mpsteps_per_cpu_s']:7.2f} M particle-steps"
                      f"/CPU-s  ({r['mpsteps_per_wall_s']:.2f} M/wall-s, runs "
                      f"{', '.join(f'{x:.2f}' for x in r['all_runs'])})", flush=True)
    # overhead of the parallel regions: the prange kernel on one thread vs the serial kernel,
    # timed alternately in one process
    overhead = {}
    for label, bed, n in sizes:
        ser, par = measure_interleaved(bed, n, max(a.repeats, 5))
        for r in (ser, par):
            r["bed"] = label
            rows.append(r)
        overhead[label] = ser["mpsteps_per_cpu_s"] / par["mpsteps_per_cpu_s"] - 1.0
        print(f"{label}: prange kernel on 1 thread {par['mpsteps_per_cpu_s']:.2f} M/CPU-s vs "
              f"serial {ser['mpsteps_per_cpu_s']:.2f} (interleaved): "
              f"{100 * overhead[label]:+.1f} % CPU per particle-step", flush=True)
    # the rolling moment's cost (in the pair pass, plus a pass over the walls), on the first bed
    label, bed, n = sizes[0]
    off, on = measure_rolling(bed, n, max(a.repeats, 11))
    for r in (off, on):
        r["bed"] = label
        rows.append(r)
    rolling_cost = off["mpsteps_per_cpu_s"] / on["mpsteps_per_cpu_s"] - 1.0
    print(f"{label}: rolling resistance mu_r = {on['rolling_friction']} {on['mpsteps_per_cpu_s']:.2f} "
          f"M/CPU-s vs off {off['mpsteps_per_cpu_s']:.2f} (serial, interleaved): "
          f"{100 * rolling_cost:+.1f} % CPU per particle-step", flush=True)
    speedup = {}
    for label, _, _ in sizes:
        one = [r for r in rows if r["bed"] == label and r["threads"] == 1 and not r["fluid"]
               and r["kernel"] == "serial" and not r.get("interleaved")]
        two = [r for r in rows if r["bed"] == label and r["threads"] == 2 and not r["fluid"]]
        if one and two:
            speedup[label] = two[0]["mpsteps_per_wall_s"] / one[0]["mpsteps_per_wall_s"]
            print(f"{label}: 2-thread speed-up (wall) {speedup[label]:.2f}x")
    # the 2-thread speed-up at the largest bed as a row: wall (load-sensitive) and the CPU bound
    big = sizes[-1][0]
    if big in speedup:
        bound = 2.0 / (1.0 + overhead[big])
        rows.append(dict(bed=big, metric="speedup_2t", threads=2, speedup_wall=speedup[big],
                         speedup_bound_cpu=bound, target=1.6))
        print(f"{big:>4} threads=2 speed-up vs 1 thread: wall {speedup[big]:.2f}x, "
              f"CPU bound 2 x serial/prange-1t cost {bound:.2f}x (target 1.6x)", flush=True)
    load_end = os.getloadavg()
    print(f"load average (1, 5, 15 min) at start {load_start[0]:.1f} {load_start[1]:.1f} "
          f"{load_start[2]:.1f}, at end {load_end[0]:.1f} {load_end[1]:.1f} {load_end[2]:.1f} "
          f"on {os.cpu_count()} CPUs", flush=True)
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    ref = [r for r in rows if r["threads"] == 1 and not r.get("fluid", True)
           and r.get("kernel") == "serial"][0]
    out.write_text(json.dumps(dict(rows=rows, speedup_2t=speedup, dt=4.5e-6,
                                   parallel_region_overhead_1t=overhead,
                                   rolling_resistance_cost_1t=rolling_cost,
                                   load_average=dict(start=load_start, end=load_end,
                                                     cpus=os.cpu_count()),
                                   threading_layer=numba.threading_layer()
                                   if max_t > 1 else "serial",
                                   targets=dict(one_thread=17.0, fluid=11.0, speedup_20k=1.6),
                                   reference=dict(lammps=11.5, liggghts=[5.1, 7.6], yade=1.6)),
                              indent=1))
    print(f"dem_mpsteps_1t={ref['mpsteps_per_cpu_s']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
