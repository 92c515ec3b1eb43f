"""Fluid forcing from a fluid-field file (DESIGN §4), read only through ``field_contract``.

Two sources (``fluid.source``):
* ``series``: the file's frames ``u(time, z, x)``, ``w``; linear in time between frames.
* ``cycle``: ``u_cycle(phase, z, x)``, ``w_cycle``, looped for as long as configured; the phase of
  time t is ((t − converged_t0)/T) mod 1, periodic (the last phase interpolates to phase 0 + 1).
Frames are read whole (the file is chunked (1, nz, nx)); the DEM runs all its substeps between two
frames inside one compiled call (multiple time stepping).
"""
from __future__ import annotations

import math

import netCDF4
import numpy as np

from field_contract import FieldFileError, check_case_matches, check_field_file

from .config import ConfigError


class FluidSource:
    def __init__(self, path, cfg, bed_x0, bed_x1, diameter):
        fl = cfg["fluid"]
        try:
            self.summary = check_field_file(path, require_cycle=fl["source"] == "cycle")
            if fl["case"]:
                check_case_matches(self.summary, fl["case"], path=path)
        except FieldFileError as e:
            raise ConfigError(str(e)) from None
        sm = self.summary
        tol = 0.5 * sm["dx"] + 1e-9
        if sm["x0"] > bed_x0 + tol or sm["x1"] < bed_x1 - tol:
            raise ConfigError(
                f"fluid field file {path}: x range [{sm['x0']}, {sm['x1']}] m does not cover the "
                f"bed region [{bed_x0}, {bed_x1}] m")
        if sm["z0"] > diameter or sm["z1"] < 3 * diameter:
            raise ConfigError(
                f"fluid field file {path}: z range [{sm['z0']}, {sm['z1']}] m does not cover the "
                f"near-bed layer (needs z0 <= D = {diameter} m and z1 >= 3D)")
        self.path = str(path)
        self.mode = fl["source"]
        self.T = sm["wave_T"]
        self.ds = netCDF4.Dataset(path)
        self.grid = np.array([sm["x0"], sm["dx"], sm["z0"], sm["dz"]])
        if self.mode == "cycle":
            self.phase = np.asarray(self.ds["phase"][:], dtype=np.float64)
            self.t0 = sm["converged_t0"]
            self.nphase = self.phase.size
        else:
            self.times = np.asarray(self.ds["time"][:], dtype=np.float64)
        self._cache = {}

    def close(self):
        self.ds.close()

    def t_begin(self, cfg_t_start):
        if cfg_t_start is not None:
            return float(cfg_t_start)
        return self.summary["t0"] if self.mode == "series" else self.summary["converged_t0"]

    def check_time(self, t0, t1):
        if self.mode == "series" and (t0 < self.times[0] - 1e-12 or t1 > self.times[-1] + 1e-9):
            raise ConfigError(
                f"fluid field file {self.path}: time series covers [{self.times[0]}, "
                f"{self.times[-1]}] s but the run needs [{t0}, {t1}] s (fluid.t_start, "
                f"fluid.duration); use fluid.source = cycle to loop the cycle")

    def _frame(self, key):
        if key not in self._cache:
            if len(self._cache) > 4:
                self._cache.pop(next(iter(self._cache)))
            names = ("u_cycle", "w_cycle") if self.mode == "cycle" else ("u", "w")
            self._cache[key] = tuple(self._read(name, key) for name in names)
        return self._cache[key]

    def _read(self, name, key):
        """One frame of a velocity variable; a masked (fill: never written) or non-finite value
        is an error naming the file, variable, frame and its time, not still water or a NaN
        handed to the grains (both writers write 0 in dry cells explicitly)."""
        a = self.ds[name][key]
        bad = np.ma.getmaskarray(a) | ~np.isfinite(np.ma.getdata(a))
        if bad.any():
            where = (f"phase {self.phase[key]:.4g}" if self.mode == "cycle"
                     else f"t = {self.times[key]:.6g} s")
            iz, ix = np.unravel_index(int(np.argmax(bad)), bad.shape)
            raise ConfigError(
                f"fluid field file {self.path}: {name}[{key}] ({where}) has {int(bad.sum())} "
                f"fill or non-finite values (first at z index {iz}, x index {ix}); allowed: "
                f"finite values everywhere (0 in dry cells)")
        return np.ascontiguousarray(np.ma.getdata(a), dtype=np.float64)

    def bracket(self, t):
        """(u0, w0, u1, w1, t_a, t_b, grid) with t_a <= t < t_b (t_b = t at a series' last
        frame). A time outside a series' record is an error, not its end frames held."""
        if self.mode == "series":
            if t < self.times[0] - 1e-9 or t > self.times[-1] + 1e-9:
                raise ConfigError(
                    f"fluid field file {self.path}: t = {t:.6g} s is outside its time series "
                    f"[{self.times[0]}, {self.times[-1]}] s; allowed: a time inside it, or "
                    f"fluid.source = cycle")
            k = int(np.searchsorted(self.times, t, side="right") - 1)
            k = min(max(k, 0), self.times.size - 2)
            t_a, t_b = self.times[k], self.times[k + 1]
            u0, w0 = self._frame(k)
            u1, w1 = self._frame(k + 1)
            return u0, w0, u1, w1, t_a, t_b, self.grid
        T = self.T
        ph = (t - self.t0) / T
        n_per = math.floor(ph)
        frac = ph - n_per
        k = int(np.searchsorted(self.phase, frac, side="right") - 1)
        if k < 0:       # before the first stored phase: bracket with the previous period's last
            k = self.nphase - 1
            n_per -= 1
        k1 = k + 1
        p_a = self.phase[k]
        if k1 >= self.nphase:
            k1 = 0
            p_b = 1.0 + self.phase[0]
        else:
            p_b = self.phase[k1]
        t_a = self.t0 + (n_per + p_a) * T
        t_b = self.t0 + (n_per + p_b) * T
        u0, w0 = self._frame(k)
        u1, w1 = self._frame(k1)
        return u0, w0, u1, w1, t_a, t_b, self.grid
