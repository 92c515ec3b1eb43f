"""Near-bed forcing of a fluid-field file: what the sediment is driven by, row by row.

For each requested height z above the bed and position x/L, from the phase-averaged cycle
(`u_cycle`, DESIGN §4) of the file alone:

* ``amp``: first-harmonic amplitude of u, 2 |mean_phase(u e^(-i 2 pi phase/n))|;
* ``amp_theory``: linear standing-wave theory's near-bed amplitude at x for the file's wave
  (its H, T, h attributes; REFERENCE §1): H omega |sin kx| / sinh kh
  (:func:`analysis.wave_theory.near_bed_velocity_amplitude`);
* ``mean``: the period-mean u (the steady streaming the grains feel), and ``mean_theory``: the
  Longuet-Higgins edge drift at x (REFERENCE §2, :func:`analysis.wave_theory.longuet_higgins_streaming`);
* ``amp2``: second-harmonic amplitude, 2 |mean_phase(u e^(-i 4 pi phase/n))| (0 in a linear field;
  the bound second harmonic of a standing wave has its largest near-bed value at L/8 and 3L/8);
* ``u_max``, ``u_min``: the cycle's extremes, and ``skewness`` <u'^3>/<u'^2>^(3/2) of the
  fluctuation u' = u - mean over the cycle (onshore/offshore asymmetry; 0 for a sinusoid).

The grid row nearest each height is used (its z is reported). Used to compare two fields that
drive the same DEM differently (docs/results.md, the test-3 diagnostics): a sediment flux that
goes as u^3 or steeper turns a few per cent of amplitude into ten or more of scour.

CLI: ``python -m analysis near-bed --fluid A.nc [B.nc ...] --heights 0.004 0.01 0.03
[--x-over-L 0.125 0.25 ...] --out forcing.csv``.

The surface counterpart, :func:`surface_harmonics` (``python -m analysis surface-harmonics
--fluid A.nc [B.nc ...] --out eta.csv``): the first and second harmonics of the elevation
``eta(time, gauge)`` at each gauge over the whole periods that end the stored record,
(t_end - nT, t_end]. A paddle that sheds a free second harmonic (wavenumber k2 != 2k) makes the
second harmonic beat along the flume over 2 pi / |k2 - 2k|; the bound one of a standing wave repeats
every L/2. Comparing its amplitude at the antinodes (x = 0, L/2, L) tells the two apart.
"""
from __future__ import annotations

import numpy as np

from . import wave_theory as wt
from .io import AnalysisInputError, open_fluid, write_rows_csv
from .streaming import whole_period_window
from .transport import trailing_periods

DEFAULT_X_OVER_L = (0.05, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.35, 0.375, 0.4, 0.45)
SURFACE_COLUMNS = ("file", "source", "gauge_x", "x_over_L", "periods", "amp1", "amp2",
                   "amp2_over_amp1")
COLUMNS = ("file", "source", "z", "x", "x_over_L", "amp", "amp_theory", "amp_ratio", "mean",
           "mean_theory", "amp2", "u_max", "u_min", "skewness")


def near_bed_forcing(path, heights, x_over_L=DEFAULT_X_OVER_L):
    """Rows (dicts with COLUMNS) of the near-bed first harmonic and mean of u in ``path``."""
    fl = open_fluid(path)
    try:
        if not fl.has_cycle:
            raise AnalysisInputError(f"near-bed: {path}: the file has no u_cycle (needed for the "
                                     f"first harmonic and the period mean)")
        s = fl.summary
        H, T, h = float(s["wave_H"]), float(s["wave_T"]), float(s["wave_h"])
        L = wt.wavelength(T, h)
        uc = np.asarray(np.ma.filled(fl.ds["u_cycle"][:], np.nan), dtype=np.float64)
        n = uc.shape[0]
        phase = np.exp(-2j * np.pi * np.arange(n) / n)
        if n < 5:
            raise AnalysisInputError(f"near-bed: {path}: u_cycle has {n} phases; the second "
                                     f"harmonic needs at least 5")
        rows = []
        for zq in heights:
            if not fl.z[0] <= zq <= fl.z[-1]:
                raise AnalysisInputError(f"near-bed: --heights {zq}: outside the grid's z "
                                         f"[{fl.z[0]:.4g}, {fl.z[-1]:.4g}] m of {path}")
            iz = int(np.argmin(np.abs(fl.z - zq)))
            row_u = uc[:, iz, :]
            amp = 2.0 * np.abs((row_u * phase[:, None]).mean(axis=0))
            # the plain phase mean, not streaming.cycle_mean: its wet mask (fraction >= 0.9 at
            # every phase) blanks the SPH's lowest rows, which the DEM samples all the same
            mean = row_u.mean(axis=0)
            amp2 = 2.0 * np.abs((row_u * (phase ** 2)[:, None]).mean(axis=0))
            fluct = row_u - mean[None, :]
            var = (fluct ** 2).mean(axis=0)
            with np.errstate(invalid="ignore", divide="ignore"):
                skew = np.where(var > 0, (fluct ** 3).mean(axis=0) / var ** 1.5, 0.0)
            for f in x_over_L:
                xq = f * L
                if not fl.x[0] <= xq <= fl.x[-1]:
                    raise AnalysisInputError(f"near-bed: --x-over-L {f}: x = {xq:.4g} m is "
                                             f"outside the grid's x of {path}")
                ix = int(np.argmin(np.abs(fl.x - xq)))
                x = float(fl.x[ix])
                a_th = abs(float(wt.near_bed_velocity_amplitude(x, H, T, h)))
                rows.append(dict(file=str(path), source=str(s.get("source", "")),
                                 z=float(fl.z[iz]), x=x, x_over_L=x / L, amp=float(amp[ix]),
                                 amp_theory=a_th,
                                 amp_ratio=float(amp[ix]) / a_th if a_th > 0 else float("nan"),
                                 mean=float(mean[ix]),
                                 mean_theory=float(wt.longuet_higgins_streaming(x, H, T, h)),
                                 amp2=float(amp2[ix]), u_max=float(row_u[:, ix].max()),
                                 u_min=float(row_u[:, ix].min()), skewness=float(skew[ix])))
        return rows
    finally:
        fl.close()


def write_rows(rows, out):
    write_rows_csv(rows, out, COLUMNS)


def surface_harmonics(path):
    """Rows (dicts with SURFACE_COLUMNS): first and second harmonic amplitudes of ``eta`` at each
    gauge of ``path`` over the whole periods ending the stored record (the mean removed)."""
    fl = open_fluid(path)
    try:
        s = fl.summary
        if "eta" not in fl.ds.variables or fl.ds["eta"].shape[1] == 0:
            raise AnalysisInputError(f"surface-harmonics: {path}: the file has no gauge "
                                     f"elevations (variable eta)")
        T, h = float(s["wave_T"]), float(s["wave_h"])
        L = wt.wavelength(T, h)
        t = fl.time
        win = whole_period_window(t[0], t[-1], T)
        if win is None or t.size < 5:
            raise AnalysisInputError(f"surface-harmonics: {path}: the record ({t[-1] - t[0]:.3g} s, "
                                     f"{t.size} frames) holds no whole period of {T} s")
        n = win[2]
        sel = trailing_periods(t, t[-1], n, T)
        tt = t[sel]
        eta = np.asarray(np.ma.filled(fl.ds["eta"][:], np.nan), dtype=np.float64)[sel]
        eta = eta - eta.mean(axis=0)
        om = 2.0 * np.pi / T
        a1 = 2.0 * np.abs((eta * np.exp(-1j * om * tt)[:, None]).mean(axis=0))
        a2 = 2.0 * np.abs((eta * np.exp(-2j * om * tt)[:, None]).mean(axis=0))
        gx = np.asarray(fl.ds["gauge_x"][:], dtype=np.float64)
        return [dict(file=str(path), source=str(s.get("source", "")), gauge_x=float(x),
                     x_over_L=float(x) / L, periods=n, amp1=float(b1), amp2=float(b2),
                     amp2_over_amp1=float(b2 / b1) if b1 > 0 else float("nan"))
                for x, b1, b2 in zip(gx, a1, a2)]
    finally:
        fl.close()


def write_surface_rows(rows, out):
    write_rows_csv(rows, out, SURFACE_COLUMNS)
