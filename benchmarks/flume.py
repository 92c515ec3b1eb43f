"""Wave-flume benchmark: the issue-4 scene against DualSPHysics v5.4 CPU (72 s wall per simulated
second; target <= 58 s).

    python -m benchmarks flume [--quick] [--periods 8] [--spinup 5] [--threads 2]
                               [--json results/bench/flume.json] [--keep FILE.nc] [--profile]

Scene (fixed by the issue): Xie test 1 (T = 1.17 s, H = 0.05 m, h = 0.30 m), paddle 3.5 m from
the wall, dp = 0.01 m (H/dp = 5), h = 1.41 dp, c0 = 20 sqrt(g h), CFL 0.2, Laminar+SPS,
density diffusion 0.1 of the **Fourtakas et al. (2019)** type (DualSPHysics DDT type 2),
Wendland kernel, no XSPH, AWAS absorption, 2 threads, and the **Verlet** integrator with an
Euler step every 40 (DualSPHysics' default ``StepAlgorithm``; one force evaluation per step, as
the peer's 193,244 steps in 19 min show: 5.9 ms per step is one evaluation of 11k particles at
its 2.3 M per s). ``--integrator symplectic`` or ``predictor_corrector`` times the two-evaluation
schemes on the same scene.

Reported: wall seconds per simulated second over the run after a compile warm-up (the number
DualSPHysics' 72 s compares with), solver-only share, the Python overhead of the paddle loop
(share of the time loop's wall outside ``Simulation.advance``), steps, ms per step, ns per
neighbour pair, and, when the run is long enough (> spin-up), the standing-wave errors of
:mod:`fluid_stage.flume_validation` (W3-W6, S1). ``--quick`` runs a coarse (dp = 0.025 m) short
smoke version of the same scene. The last line is ``flume_wall_per_sim_s=<value>``.
"""
from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import tempfile
import time
from pathlib import Path

PEER_WALL_PER_SIM_S = 72.0
TARGET_WALL_PER_SIM_S = 58.0


def scene_section(dp=0.01, periods=8, spinup=5, quick=False, integrator="verlet"):
    sec = {
        "dp": dp, "paddle_x": 3.5,
        "physics": {"kernel": "wendland", "coefh": 1.41, "coefsound": 20.0,
                    "viscosity": "laminar_sps", "density_diffusion": "fourtakas", "delta": 0.1,
                    "xsph_eps": 0.0},
        "solver": {"cfl": 0.2, "integrator": integrator},
        "wavemaker": {"absorption": "awas", "order": 1, "ramp_periods": 2},
        "run": {"spinup_periods": min(spinup, max(periods - 1, 0)),
                "stored_periods": max(periods - min(spinup, max(periods - 1, 0)), 1),
                "frames_per_period": 50},
        "progress_interval_s": 10.0,
    }
    if quick:
        sec["run"] = {"spinup_periods": 0, "stored_periods": 1, "frames_per_period": 10}
        sec["grid"] = {"dx": 0.05, "dz": 0.025}
    return sec


def profile_step(sim, n=20):
    """Where a step's time goes: the full compiled step vs one force evaluation
    (``sph_loops.evaluate_rates``, once per Verlet step, twice per symplectic or
    predictor-corrector step) on the same state. Returns a dict
    (or the reason it could not run: the core's loop signatures may change)."""
    import statistics

    from fluid_stage import sph_loops as L
    ws = sim._ws
    try:
        args = (sim.x, sim.z, sim.u, sim.w, sim.rho, sim.kind, sim.tau_xx, sim.tau_xz,
                sim.tau_zz, ws["cell_start"], sim.fp, sim.ip, ws["ax"], ws["az"], ws["drho"],
                ws["u_xsph"], ws["w_xsph"], ws["tau_xx_new"], ws["tau_xz_new"],
                ws["tau_zz_new"], ws["p_over_rho2"], ws["n_neighbours"], ws["mu_max"],
                ws["visc_total"])
        sim.advance(n_steps=2)
        L.evaluate_rates(*args)
        ev = []
        for _ in range(n):
            t0 = time.perf_counter()
            r = L.evaluate_rates(*args)
            ev.append(time.perf_counter() - t0)
        st = []
        for _ in range(5):
            t0 = time.perf_counter()
            sim.advance(n_steps=n // 5 or 1)
            st.append((time.perf_counter() - t0) / (n // 5 or 1))
        pairs = float(r[-1]) if isinstance(r, tuple) else float(ws["n_neighbours"].sum())
        e, s_ = statistics.median(ev), statistics.median(st)
        k = 1 if sim.options.integrator == "verlet" else 2
        return dict(ms_per_step=1e3 * s_, ms_per_force_evaluation=1e3 * e,
                    evaluations_per_step=k,
                    force_share_of_step=k * e / s_, rest_of_step_ms=1e3 * (s_ - k * e),
                    pairs_per_evaluation=pairs, ns_per_pair=1e9 * e / max(pairs, 1.0),
                    n_particles=int(sim.x.size), threads=sim.threads)
    except Exception as exc:        # pragma: no cover - depends on the core's internals
        return {"unavailable": f"{type(exc).__name__}: {exc}"}


def warm_up_recorder(sim, plan):
    """Run once each kernel that :func:`fluid_stage.flume.run_flume` calls besides the step,
    on the warm-up simulation, so that none compiles (or loads from numba's cache) inside the
    timed run: the free-surface scan of the gauges (down from the top) and of the AWAS gauge
    (up from the bed), the probes' and the field grid's ``interpolate_grid``, the health
    summary of the progress line."""
    from fluid_stage.flume import recorder_instruments
    for instrument in recorder_instruments(plan):        # the ones run_flume records with
        instrument.measure(sim)
    sim.interpolate_grid(plan.grid_x, plan.grid_z)
    sim.health_summary()


def _threading_layer():
    """numba's threading layer of this process's parallel runs (the benchmark keeps numba's
    default choice, unlike the fluid CLI, which prefers workqueue)."""
    import numba
    try:
        return numba.threading_layer()
    except ValueError:              # no parallel region ran (1 thread)
        return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks flume")
    ap.add_argument("--quick", action="store_true", help="coarse smoke run (dp 0.025, 1 period)")
    ap.add_argument("--periods", type=int, default=8)
    ap.add_argument("--spinup", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--integrator", default="verlet",
                    choices=["verlet", "symplectic", "predictor_corrector"])
    ap.add_argument("--t-end", type=float, default=None,
                    help="stop at this simulated time [s] (a rate measurement shorter than "
                         "--periods; no standing-wave errors then)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--keep", default=None, help="keep the field file here")
    ap.add_argument("--profile", action="store_true",
                    help="also time one force evaluation vs a whole step (1 and N threads)")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    from fluid_stage import flume as F
    from fluid_stage.flume_validation import analyse

    dp = 0.025 if args.quick else 0.01
    sec = scene_section(dp, args.periods, args.spinup, args.quick, args.integrator)
    plan = F.plan_from_args(None, "xie1", sec)
    if args.t_end is not None:
        plan.t_end = min(plan.t_end, plan.dt_frame * max(1, round(args.t_end / plan.dt_frame)))
    # compile / cache-load warm-up on the same scene (not timed): the step and the gauge, probe
    # and grid kernels of run_flume's recorder, whose first frame is inside the timed wall
    sim, info = F.build_flume(plan, threads=args.threads)
    sim.advance(n_steps=3)
    warm_up_recorder(sim, plan)
    prof = {}
    if args.profile:
        for th in sorted({1, args.threads}):
            from fluid_stage._jit import set_threads
            set_threads(th)
            sim.threads = th
            prof[f"{th}_threads"] = profile_step(sim)
        set_threads(args.threads)
    del sim
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(args.keep) if args.keep else Path(tmp) / "bench_flume.nc"
        cpu0 = time.process_time()
        s = F.run_flume(plan, out, threads=args.threads)
        cpu = time.process_time() - cpu0
        row = {k: (float(v) if hasattr(v, "item") else v) for k, v in s.items() if k != "path"}
        row.update(
            scene=dict(case="xie1", paddle_x=plan.paddle_x, dp=dp, coefh=1.41,
                       coefsound=20.0, cfl=0.2, viscosity="laminar_sps",
                       integrator=args.integrator,
                       density_diffusion="fourtakas 0.1", absorption="awas"),
            ms_per_step=1000 * s["wall_s"] / s["steps"],
            cpu_s_per_sim_s=cpu / s["t_end"],
            load_average=os.getloadavg(),
            peer_wall_per_sim_s=PEER_WALL_PER_SIM_S, target_wall_per_sim_s=TARGET_WALL_PER_SIM_S,
            quick=args.quick, profile=prof,
            threading_layer=_threading_layer())
        row["t_end_measured"] = plan.t_end
        if not args.quick and plan.section["run"]["spinup_periods"] >= 4 and \
                plan.t_end > plan.t_store0 + plan.T:
            r = analyse(out)
            row["standing_wave"] = {k: r[k] for k in (
                "wall_range_ratio_per_period", "wall_range_error_converged", "W4_pass",
                "first_node_error_in_L", "W3_pass", "node_velocity_ratio", "W5_pass",
                "steadiness_variation", "steadiness_pass", "incident_H_over_H",
                "incident_decay_per_wavelength", "streaming_ratio_to_LH") if k in r}
            row["standing_wave"]["reflection_coefficient"] = \
                r["reflection"]["reflection_coefficient"]
    text = json.dumps(row, indent=1, default=float)
    print(text)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(text)
    print(f"flume_wall_per_sim_s={row['wall_per_sim_s']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
