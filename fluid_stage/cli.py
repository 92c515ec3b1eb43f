"""Command line: ``python -m fluid_stage {run, analytic, validate, validate-flume, streaming-closure,
swap-mean, keep-harmonics} ...`` (console: fluid-stage).

* ``run --config <scene.yaml> --out <file.nc> [--threads N] [--max-steps N]``: a scene
  (hydrostatic tank, dam break) to a particle snapshot file.
* ``run --config <flume.yaml> --case <name> --out <file.nc> [--threads N]``: the wave flume
  (:func:`fluid_stage.flume.cli_run`), chosen when ``--case`` is given or the config has a
  ``flume:`` section; ``validate-flume --case <name> --out <file.json>``: its validation.
* ``analytic ...``: delegated to :func:`fluid_stage.analytic.cli_main` (linear standing-wave
  field file; written by the wave-flume work).
* ``streaming-closure --in raw.nc --out closed.nc``: the near-bed Longuet-Higgins streaming
  closure of a field file (:mod:`fluid_stage.streaming_closure`).
* ``swap-mean --oscillation A.nc --mean B.nc --out C.nc``: A's oscillation with B's period mean
  (:mod:`fluid_stage.field_swap`), to attribute a scour difference between two fields;
  ``keep-harmonics --in A.nc --keep N --out B.nc``: A with only its mean and first N harmonics.
* ``validate --what dambreak|hydrostatic --out <dir> [--threads N] [--dp DP]``: validation at
  resolution, writes ``<what>.json`` and ``<what>.png``.

Bad input (config or arguments) gives one line naming the key, the value and what is allowed,
exit status 2, and writes nothing.
"""
from __future__ import annotations

import argparse
import logging
import sys


def _setup_logging():
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")


def _integer_at_least_1(flag):
    def parse(value):
        try:
            n = int(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{flag} = {value!r}: allowed an integer >= 1") \
                from None
        if n < 1:
            raise argparse.ArgumentTypeError(f"{flag} = {value!r}: allowed an integer >= 1")
        return n
    return parse


_threads = _integer_at_least_1("--threads")


def main(argv=None):
    if argv is None:
        # run as a program (python -m fluid_stage, console script): this process runs the
        # fluid stage only (scenes and flume), so choose the threading layer before any
        # parallel launch; a caller passing argv (tests, other tools) keeps its own
        from ._jit import prefer_workqueue_threading_layer
        prefer_workqueue_threading_layer()
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "streaming-closure":
        from .streaming_closure import cli_main as closure_main
        return closure_main(argv[1:])
    if argv and argv[0] == "swap-mean":
        from .field_swap import cli_main as swap_main
        return swap_main(argv[1:])
    if argv and argv[0] == "keep-harmonics":
        from .field_swap import cli_keep_harmonics
        return cli_keep_harmonics(argv[1:])
    if argv and argv[0] == "analytic":
        from . import analytic  # lazily: written by the wave-flume work
        return analytic.cli_main(argv[1:])
    # wave flume (fluid_stage.flume): `run --case NAME ...` or a config with a `flume:` section
    if argv and argv[0] == "validate-flume":
        from .flume_validation import cli_validate
        return cli_validate(argv[1:])
    if argv and argv[0] == "run":
        from .flume import is_flume_invocation
        if is_flume_invocation(argv[1:]):
            from .flume import cli_run
            return cli_run(argv[1:])
    parser = argparse.ArgumentParser(prog="python -m fluid_stage",
                                     description="2D WCSPH fluid stage (paper Eqs. 1-11)")
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="run a scene YAML to a particle snapshot file")
    p_run.add_argument("--config", required=True)
    p_run.add_argument("--out", required=True)
    p_run.add_argument("--threads", type=_threads, default=None)
    p_run.add_argument("--max-steps", type=_integer_at_least_1("--max-steps"), default=None,
                       help="stop after this many steps (smoke runs)")
    p_run.add_argument("--progress-interval", type=float, default=5.0,
                       help="seconds of wall time between progress lines")
    # dispatched above, before this parser: listed here so that --help names every command
    sub.add_parser("analytic", help="analytic standing-wave field (fluid_stage.analytic)")
    sub.add_parser("validate-flume", help="standing-wave validation of a flume run: JSON "
                                          "(fluid_stage.flume_validation)")
    sub.add_parser("streaming-closure", help="near-bed Longuet-Higgins streaming closure of a "
                                             "field file (fluid_stage.streaming_closure)")
    sub.add_parser("swap-mean", help="one file's oscillation with another's period mean "
                                     "(fluid_stage.field_swap)")
    sub.add_parser("keep-harmonics", help="a field file with only its mean and first N "
                                          "harmonics (fluid_stage.field_swap)")
    p_val = sub.add_parser("validate", help="validation at resolution: JSON + PNG")
    p_val.add_argument("--what", required=True, choices=["dambreak", "hydrostatic"])
    p_val.add_argument("--out", required=True, help="output directory")
    p_val.add_argument("--threads", type=_threads, default=None)
    p_val.add_argument("--dp", type=float, default=None, help="override the particle spacing")
    args = parser.parse_args(argv)
    _setup_logging()
    if args.command == "run":
        from .io import check_out_path, refuse_same_file
        from .scenes import ConfigError, load_scene
        try:
            cfg = load_scene(args.config)
            check_out_path(args.out, ConfigError)
            refuse_same_file(args.out, {"--config": args.config}, ConfigError)
        except ConfigError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        from .run import run_scene
        from .simulation import HealthError
        try:
            run_scene(cfg, args.out, threads=args.threads, max_steps=args.max_steps,
                      progress_interval_s=args.progress_interval)
        except HealthError as e:
            print(f"error: {e}", file=sys.stderr)
            return 3
        return 0
    if args.command == "validate":
        from .validate import main as validate_main
        return validate_main(args.what, args.out, threads=args.threads, dp=args.dp)
    return 1


if __name__ == "__main__":
    sys.exit(main())
