"""Command line: ``python -m sediment_stage {bed,run,validate-bedload,validate-dispersion}``."""
from __future__ import annotations

import argparse
import logging
import sys


def _threads(text):
    """--threads: an integer >= 1 (argparse names the option and the value when it is not)."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer; allowed: an integer >= 1") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} threads; allowed: an integer >= 1")
    return n


def main(argv=None):
    # numba's threading layer: the default (OpenMP here), not the fluid CLI's workqueue. The
    # DEM launches two short parallel regions per substep, and on a quiet 2-core machine the
    # workqueue's sleeping workers cost 3.2x (2,780 vs 9,000 steps/s on the paper.yaml bed);
    # on a machine shared with other jobs OpenMP's spinning workers cost 5.7x (670 vs 3,850).
    # Snakemake never oversubscribes the cores it is given, so the default suits the workflow;
    # on a shared box set NUMBA_THREADING_LAYER=workqueue (the results are bitwise the same:
    # tests/test_dem_contact.py). Numbers: fluid_stage._jit.prefer_workqueue_threading_layer.
    p = argparse.ArgumentParser(prog="python -m sediment_stage",
                                description="2D DEM sediment stage (paper Eqs. 12–21)")
    sub = p.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("bed", help="prepare a settled bed")
    b.add_argument("--config", required=True)
    b.add_argument("--out", required=True)
    b.add_argument("--threads", type=_threads, default=1)
    r = sub.add_parser("run", help="run the DEM forced by a fluid-field file")
    r.add_argument("--config", required=True)
    r.add_argument("--fluid", required=True)
    r.add_argument("--bed", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--threads", type=_threads, default=1)
    rg = r.add_mutually_exclusive_group()
    rg.add_argument("--resume", action="store_true",
                    help="continue from <out>.checkpoint.npz (error if it was made with another "
                         "configuration or other input files)")
    rg.add_argument("--resume-auto", action="store_true",
                    help="continue from a matching checkpoint, else discard it (warning) and "
                         "start from the beginning (the workflow's choice)")
    r.add_argument("--extend-from", metavar="OLD.nc",
                   help="continue this finished run (same configuration and inputs, shorter "
                        "fluid.duration; its OLD.nc.restart.npz) to this config's duration")
    v = sub.add_parser("validate-bedload", help="bed load in a periodic channel vs MPM")
    v.add_argument("--out", default="results/validation/bedload.json")
    v.add_argument("--threads", type=_threads, default=1)
    v.add_argument("--quick", action="store_true", help="short smoke version")
    v.add_argument("--sample-height", type=float, nargs="+", default=[0.5],
                   help="fluid.sample_height values [D] to run")
    v.add_argument("--solid-fraction-max", type=float, default=0.6,
                   help="fluid.solid_fraction_max (default 0.6 as in the config; 0: off)")
    vd = sub.add_parser("validate-dispersion",
                        help="the random walk's Rouse profile in a log layer (tracers and the "
                             "flume's representative grain)")
    vd.add_argument("--out", default="results/validation/dispersion_rouse.json")
    vd.add_argument("--duration", type=float, default=90.0, help="simulated seconds per run")
    vd.add_argument("--processes", type=int, default=None,
                    help="clouds run at once, one process each (default: the machine's cores)")
    a = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    from .config import ConfigError, load
    from .engine import HealthError
    try:
        if a.cmd in ("bed", "run"):
            # the output before anything is read or computed; run() checks --fluid and --bed
            from .io import check_output_path
            check_output_path(a.out, {"--config": a.config})
        if a.cmd == "bed":
            from .run import prepare_bed
            prepare_bed(load(a.config), a.out, a.threads)
        elif a.cmd == "run":
            from .run import run
            run(load(a.config), a.fluid, a.bed, a.out, a.threads,
                "auto" if a.resume_auto else a.resume, extend_from=a.extend_from)
        elif a.cmd == "validate-dispersion":
            from .validation_dispersion import main as dmain
            dmain(a.out, a.duration, processes=a.processes)
        else:
            from .validation import main as vmain
            vmain(a.out, a.threads, a.quick, tuple(a.sample_height), a.solid_fraction_max)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except HealthError as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    return 0
