"""Depth of the mobile layer under a scour hole, and how much bed is left beneath it.

For the free grains whose centres lie in a window [x_lo, x_hi] (in wavelengths L) of a sediment
file, at snapshots ``every_periods`` wave periods apart (and the last one):

* ``top``: the 98th percentile of their centre heights (the local surface, robust to a few grains
  in saltation);
* ``lowest_moving``: the lowest centre of a grain that moved more than ``min_displacement`` D
  (net distance) since the snapshot one wave period earlier;
* ``floor``: the top of the fixed bottom row (mean centre of the fixed grains in the first snapshot
  plus D/2; sediment_stage/bed.py lays one such row);
* ``mobile_depth`` = top − lowest_moving, and every height also in D above the floor.

docs/results.md § bed thickness: the mobile layer under the test-3 and test-4 holes is 4–5 D deep,
on a 4 cm and a 6 cm bed alike, which is where the 5 D margin of the analysis check
``bed_deep_enough_for_measured_Zs_m`` comes from.

CLI: ``python -m analysis mobile-layer --sediment S.nc --window 0.22 0.29 [--every-periods 10]
[--min-displacement 0.5] --out mobile_layer.csv``.
"""
from __future__ import annotations

import math

import numpy as np

from . import bed
from .io import AnalysisInputError, open_sediment, write_rows_csv

COLUMNS = ("t", "t_over_T", "n_grains", "n_moving", "top", "lowest_moving", "floor", "mobile_depth",
           "top_over_floor_D", "lowest_moving_over_floor_D", "mobile_depth_D")


def mobile_layer(path, x_over_L, every_periods=10.0, min_displacement=0.5):
    """Rows (dicts with COLUMNS) of the mobile layer in the window ``x_over_L`` = (lo, hi)."""
    lo, hi = map(float, x_over_L)
    if not 0 <= lo < hi:
        raise AnalysisInputError(f"mobile-layer: window {x_over_L}: need 0 <= lo < hi (in L)")
    if not every_periods > 0 or not min_displacement > 0:
        raise AnalysisInputError(f"mobile-layer: every_periods = {every_periods} and min_displacement = "
                                 f"{min_displacement} must be > 0")
    sed = open_sediment(path)
    try:
        a = sed.attrs
        if "wave_T" not in a or "wave_k" not in a:
            raise AnalysisInputError(f"mobile-layer: {path}: no wave_T / wave_k attributes (a sediment "
                                     "file of the workflow names its wave)")
        T, L = float(a["wave_T"]), 2 * math.pi / float(a["wave_k"])
        t = sed.time
        fixed = sed.fixed != 0
        if not fixed.any():
            raise AnalysisInputError(f"mobile-layer: {path}: no fixed grains (no floor to measure from)")
        D = sed.grain_diameter
        _, z0, *_ = sed.snapshot(0)
        floor = bed.floor_height(z0[fixed], sed.diameter[fixed])
        picks, nxt = [], t[0] + T
        for i, ti in enumerate(t):
            if ti >= nxt - 1e-9 * T or i == t.size - 1:
                picks.append(i)
                nxt = ti + every_periods * T
        rows = []
        for i in picks:
            j = int(np.argmin(np.abs(t - (t[i] - T))))
            if abs(t[j] - (t[i] - T)) > 0.05 * T or j == i:
                continue                     # no snapshot one period earlier
            xi, zi, *_ = sed.snapshot(i)
            xj, zj, *_ = sed.snapshot(j)
            sel = ~fixed & (xi >= lo * L) & (xi <= hi * L)
            if not sel.any():
                continue
            moved = np.hypot(xi - xj, zi - zj)[sel] > min_displacement * D
            zz = zi[sel]
            top = float(np.percentile(zz, 98))
            low = float(zz[moved].min()) if moved.any() else math.nan
            rows.append(dict(t=float(t[i]), t_over_T=float((t[i] - t[0]) / T), n_grains=int(sel.sum()),
                             n_moving=int(moved.sum()), top=top, lowest_moving=low, floor=floor,
                             mobile_depth=top - low, top_over_floor_D=(top - floor) / D,
                             lowest_moving_over_floor_D=(low - floor) / D,
                             mobile_depth_D=(top - low) / D))
        return rows
    finally:
        sed.close()


def write_rows(rows, out):
    write_rows_csv(rows, out, COLUMNS)
