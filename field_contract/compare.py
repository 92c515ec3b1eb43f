"""Bit-for-bit comparison of two output files of one kind (fluid, bed, sediment NetCDF).

``python -m field_contract.compare A.nc B.nc [--json out.json]`` prints, per data variable, whether
the two files hold the same bits, and where they do not: the first record (along the variable's
first dimension, time for the time series) that differs, the largest difference there and at the
last record. Attributes are not compared (the creation time and the environment always differ).
Exit status 0 when every data variable is identical, 1 when one differs, 2 when the files cannot
be compared (a variable missing from one, another shape).

It answers "did this machine make the same run?" (docs/results.md § Which bits decide a test-1
record): a field made again on another compile target differs from its first stored frame, a
granular bed within one snapshot interval.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np


def compare(a_path, b_path) -> dict:
    """Per data variable of ``a_path``: ``{"identical": bool, ...}``; for a differing variable with
    at least one dimension ``first_differing_index`` (along the first dimension, of ``n``),
    ``max_abs_diff_there`` and ``max_abs_diff_last``; ``"error"`` for one that cannot be compared.
    NaN equals NaN (a missing value at the same place is the same bits)."""
    import netCDF4
    out = {}
    with netCDF4.Dataset(a_path) as a, netCDF4.Dataset(b_path) as b:
        for name, va in a.variables.items():
            kind = "coordinate" if name in a.dimensions else "data"
            if name not in b.variables:
                out[name] = {"kind": kind, "error": f"not in {b_path}"}
                continue
            x, y = np.ma.filled(va[:], np.nan), np.ma.filled(b.variables[name][:], np.nan)
            if x.shape != y.shape:
                out[name] = {"kind": kind, "error": f"shape {x.shape} against {y.shape}"}
                continue
            if x.dtype.kind in "fc":
                same = (x == y) | (np.isnan(x) & np.isnan(y))
            else:
                same = x == y
            rec = {"kind": kind, "identical": bool(np.all(same))}
            if not rec["identical"] and x.ndim >= 1 and x.dtype.kind in "fciu":
                per = np.all(same.reshape(x.shape[0], -1), axis=1)
                k = int(np.argmax(~per))
                d = np.abs(x.astype(float) - y.astype(float))
                rec.update(first_differing_index=k, n=int(x.shape[0]),
                           max_abs_diff_there=float(np.nanmax(d[k])),
                           max_abs_diff_last=float(np.nanmax(d[-1])))
            out[name] = rec
        for name in b.variables:
            if name not in a.variables:
                out[name] = {"kind": "data", "error": f"not in {a_path}"}
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m field_contract.compare", description=__doc__.split("\n")[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--json", help="also write the comparison here")
    a = p.parse_args(argv)
    for f in (a.a, a.b):
        if not Path(f).is_file():
            print(f"compare: no such file: {f}", file=sys.stderr)
            return 2
    res = compare(a.a, a.b)
    for name, r in res.items():
        if "error" in r:
            print(f"{name:22s} cannot compare: {r['error']}")
        elif r["identical"]:
            print(f"{name:22s} identical")
        elif "first_differing_index" in r:
            print(f"{name:22s} differs from record {r['first_differing_index']} of {r['n']}: "
                  f"max |diff| {r['max_abs_diff_there']:.3g} there, {r['max_abs_diff_last']:.3g} at the last")
        else:
            print(f"{name:22s} differs")
    if a.json:
        Path(a.json).write_text(json.dumps({"a": str(a.a), "b": str(a.b), "variables": res}, indent=1))
    if any("error" in r for r in res.values()):
        return 2
    return 0 if all(r["identical"] for r in res.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
