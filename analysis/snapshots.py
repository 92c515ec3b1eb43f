"""Per-snapshot analysis of a sediment file: bed profile, transport modes (shared by all commands).

One :class:`SnapshotAnalyzer` per sediment file fixes the profile grid from the first snapshot (the
settled initial bed) and then gives, for any snapshot, the raw and smoothed bed profile, the solid
fraction grid, each grain's height above the bed and its transport mode (definitions in
:mod:`analysis.bed` and :mod:`analysis.transport`). It also guards the input: a non-finite grain
position stops the analysis with the snapshot, time, particle and value.
"""
from __future__ import annotations

import logging
import time as _time
from dataclasses import dataclass

import numpy as np

from . import bed, transport
from .io import AnalysisInputError

log = logging.getLogger("analysis")


@dataclass
class Snapshot:
    index: int
    t: float
    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    omega: np.ndarray
    zb_raw: np.ndarray
    zb: np.ndarray
    phi: np.ndarray
    zeta: np.ndarray
    mode: np.ndarray


class SnapshotAnalyzer:
    def __init__(self, sed, opts):
        self.sed = sed
        self.opts = opts
        self.D = sed.grain_diameter
        x, z, *_ = self._read(0)
        self.grid = bed.ProfileGrid.for_grains(
            x, z, sed.diameter, opts["bin_width_diameters"], opts["slab_height_diameters"])
        self.smooth_bins = max(1, int(round(opts["smoothing_diameters"] / opts["bin_width_diameters"])))

    def _read(self, i):
        x, z, u, w, om = self.sed.snapshot(i)
        for name, arr in (("x", x), ("z", z), ("u", u), ("w", w)):
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                p = int(bad[0])
                raise AnalysisInputError(
                    f"sediment file {self.sed.path}: snapshot {i} (t={self.sed.time[i]:.6g} s) particle "
                    f"{int(self.sed.particle[p])} at x={x[p]:.6g}, z={z[p]:.6g} has {name}={arr[p]} "
                    f"({bad.size} non-finite values in this snapshot)")
        return x, z, u, w, om

    def analyze(self, i) -> Snapshot:
        o = self.opts
        x, z, u, w, om = self._read(i)
        g = self.grid
        phi = bed.solid_fraction(g, x, z, self.sed.diameter)
        zb_raw = bed.surface_from_solid_fraction(g, phi, o["solid_fraction_threshold"], self.D)
        zb = bed.smooth_profile(zb_raw, self.smooth_bins)
        zeta = transport.height_above_bed(x, z, self.sed.diameter, g, zb, g.z0)
        phil = transport.local_solid_fraction(g, phi, x, z, self.sed.diameter)
        mode = transport.classify_modes(
            zeta, np.hypot(u, w), phil, self.sed.fixed, o["rest_speed"], o["bed_layer_diameters"],
            o["sheet_top_diameters"], o["saltation_top_diameters"], o["sheet_solid_fraction"])
        return Snapshot(i, float(self.sed.time[i]), x, z, u, w, om, zb_raw, zb, phi, zeta, mode)


class Progress:
    """One log line every ``every`` seconds of wall time: step, t/t_end, wall, ETA, a health figure."""

    def __init__(self, what, n, t_end, every=3.0):
        self.what, self.n, self.t_end, self.every = what, n, t_end, every
        self.start = self.last = _time.monotonic()

    def __call__(self, i, t, health=""):
        now = _time.monotonic()
        if now - self.last < self.every and i < self.n - 1:
            return
        self.last = now
        wall = now - self.start
        eta = wall / (i + 1) * (self.n - i - 1)
        log.info("%s %d/%d t=%.4g/%.4g s wall=%.1fs ETA=%.1fs %s", self.what, i + 1, self.n, t,
                 self.t_end, wall, eta, health)
