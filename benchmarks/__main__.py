"""Dispatch ``python -m benchmarks <name> [args]`` to ``benchmarks.<name>.main(args)``."""
import importlib
import sys

NAMES = ("sph", "dem", "layers", "flume", "study_sph", "study_dem", "study_shortcuts", "study_scour")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in NAMES:
        sys.exit(f"usage: python -m benchmarks {{{'|'.join(NAMES)}}} [options]")
    mod = importlib.import_module(f"benchmarks.{argv[0]}")
    return mod.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
