"""Steady streaming and fluid velocity records from the fluid-field file (paper Figs. 4, 13, 15, 16).

**Averaging window** — the longest whole number of wave periods inside the file's converged window
[``converged_t0``, ``converged_t1``] ∩ [first frame, last frame] (:func:`whole_period_window`).

**Period-averaged Eulerian velocity** ū(x, z) = (1/nT) ∫ u dt over that window, by piecewise-linear
integration of the frames in time (exact for any field that is linear between frames; endpoints
interpolated, so frames need not fall on the window ends), :func:`time_weights`. Only cells whose
``fluid_fraction`` stays ≥ ``fluid_fraction_threshold`` (0.9) in every frame of the window are kept
(cells that dry out in wave troughs, or sit in the kernel-truncated layer at the bed or the wall,
have no meaningful Eulerian mean); the others are NaN.

**Near-bed streaming ū_nb(x)** — in each x column, ū at the lowest kept row (default), or
interpolated at ``near_bed_height`` above the bed. Compared with Longuet-Higgins (1953) at the edge of
the boundary layer, ū_s(x) = −(3/8)H²ωk/sinh²(kh) sin 2kx (REFERENCE S1; toward the antinodes):
the *ratio* is the least-squares amplitude r = Σ ū_nb ū_s / Σ ū_s² over 0 ≤ x ≤ L (1 = Longuet-Higgins
exactly, negative = wrong direction); also the fraction of points (where |ū_s| > 30 % of its
maximum) whose direction matches, and the two maxima.

**Velocity at a point over time (Fig. 4)** — u(x₀, z₀, t) from the frames (nearest column,
linear in z), shown as UT/H against t/T with linear theory u = Hω cosh(kz)/sinh(kh) sin kx sin(ωt+ψ)
whose phase ψ is fitted (the wavemaker start sets it); the amplitude ratio is the least-squares
first-harmonic amplitude over the averaging window divided by the theoretical amplitude.
"""
from __future__ import annotations

import math

import numpy as np

from . import wave_theory


def whole_period_window(t_first, t_last, period, t0=None, t1=None):
    """(a, b, n): the longest window of n ≥ 1 whole periods inside [t0, t1] ∩ [t_first, t_last].

    The window ends at the latest usable time (the best-converged part). Returns None if not even
    one period fits.
    """
    a = t_first if t0 is None else max(t_first, t0)
    b = t_last if t1 is None else min(t_last, t1)
    n = int(math.floor((b - a) / period + 1e-9))
    if n < 1:
        return None
    return b - n * period, b, n


def time_weights(t, a, b):
    """Weights w_i with Σ w_i f_i = (1/(b−a)) ∫_a^b f dt for f linear between the frames t_i."""
    t = np.asarray(t, float)
    w = np.zeros(t.size)
    for i in range(t.size - 1):
        s, e = max(a, t[i]), min(b, t[i + 1])
        if e <= s:
            continue
        theta = (0.5 * (s + e) - t[i]) / (t[i + 1] - t[i])
        w[i] += (e - s) * (1.0 - theta)
        w[i + 1] += (e - s) * theta
    return w / (b - a)


def period_mean(fluid, name, a, b, threshold=0.9):
    """(mean field, wet mask) of variable ``name`` over [a, b] (module doc); NaN where not wet."""
    from .snapshots import Progress
    w = time_weights(fluid.time, a, b)
    idx = np.flatnonzero(w > 0)
    acc = np.zeros((fluid.z.size, fluid.x.size))
    wet = np.ones_like(acc, dtype=bool)
    prog = Progress(f"period mean of {name}: frame", idx.size, b)
    for k, i in enumerate(idx):
        acc += w[i] * fluid.frame(name, i)
        wet &= fluid.frame("fluid_fraction", i) >= threshold
        prog(k, float(fluid.time[i]), f"wet cells={int(wet.sum())}")
    acc /= w[idx].sum()
    return np.where(wet, acc, np.nan), wet


def cycle_mean(fluid, name, threshold=0.9):
    """Period mean from the stored phase-averaged cycle ``name`` (uniform phases: the plain mean).

    The fallback when the frames hold less than one whole period in the converged window; wet mask
    from ``fluid_fraction_cycle`` when present (else every cell counts as wet).
    """
    ds = fluid.ds
    arr = np.asarray(np.ma.filled(ds[name][:], np.nan), float)
    wet = np.ones(arr.shape[1:], bool)
    if "fluid_fraction_cycle" in ds.variables:
        wet = np.all(np.asarray(ds["fluid_fraction_cycle"][:], float) >= threshold, axis=0)
    mean = arr.mean(axis=0)
    return np.where(wet, mean, np.nan), wet


def near_bed_profile(z, mean_u, height=None):
    """ū_nb(x) and the height used per column (lowest wet row, or interpolated at ``height``)."""
    z = np.asarray(z, float)
    nz, nx = mean_u.shape
    out = np.full(nx, np.nan)
    zused = np.full(nx, np.nan)
    for i in range(nx):
        col = mean_u[:, i]
        ok = np.flatnonzero(np.isfinite(col))
        if ok.size == 0:
            continue
        if height is None:
            out[i], zused[i] = col[ok[0]], z[ok[0]]
        elif z[ok[0]] <= height <= z[ok[-1]]:
            out[i] = np.interp(height, z[ok], col[ok])
            zused[i] = height
    return out, zused


def compare_with_longuet_higgins(x, u_nb, H, period, depth):
    """Ratio and direction agreement of ū_nb(x) with Longuet-Higgins (module doc); dict."""
    k = wave_theory.wavenumber(period, depth)
    L = 2 * math.pi / k
    x = np.asarray(x, float)
    theory = wave_theory.longuet_higgins_streaming(x, H, period, depth, k)
    sel = np.isfinite(u_nb) & (x >= 0) & (x <= L)
    if sel.sum() < 3:
        return dict(ratio=math.nan, direction_agreement=math.nan, n_points=int(sel.sum()),
                    max_measured=math.nan, max_theory=float(np.max(np.abs(theory))) if x.size else math.nan,
                    reason="fewer than 3 near-bed points with valid period means in 0 <= x <= L")
    ratio = float(np.sum(u_nb[sel] * theory[sel]) / np.sum(theory[sel] ** 2))
    strong = sel & (np.abs(theory) > 0.3 * 0.375 * H * H * (2 * math.pi / period) * k
                    / math.sinh(k * depth) ** 2)
    agree = float(np.mean(np.sign(u_nb[strong]) == np.sign(theory[strong]))) if strong.any() else math.nan
    i_m = np.flatnonzero(sel)[np.argmax(np.abs(u_nb[sel]))]
    return dict(ratio=ratio, direction_agreement=agree, n_points=int(sel.sum()),
                max_measured=float(abs(u_nb[i_m])), x_max_measured=float(x[i_m]),
                max_theory=float(0.375 * H * H * (2 * math.pi / period) * k / math.sinh(k * depth) ** 2))


def point_series(fluid, name, x0, z0):
    """Time series of variable ``name`` at (x0, z0): nearest column, linear in z; also wetness."""
    i = int(np.argmin(np.abs(fluid.x - x0)))
    z = fluid.z
    j = int(np.clip(np.searchsorted(z, z0) - 1, 0, z.size - 2))
    f = float(np.clip((z0 - z[j]) / (z[j + 1] - z[j]), 0.0, 1.0))
    out = np.empty(fluid.time.size)
    wet = np.empty(fluid.time.size)
    ds = fluid.ds
    for n in range(fluid.time.size):
        col = np.asarray(ds[name][n, j:j + 2, i], float)
        ff = np.asarray(ds["fluid_fraction"][n, j:j + 2, i], float)
        out[n] = (1 - f) * col[0] + f * col[1]
        wet[n] = (1 - f) * ff[0] + f * ff[1]
    return out, wet, float(fluid.x[i])


def fit_sinusoid(t, u, period):
    """Least-squares u ≈ c + a sin(ωt) + b cos(ωt): returns (amplitude, phase ψ, mean c)."""
    om = 2 * math.pi / period
    A = np.column_stack([np.ones_like(t), np.sin(om * t), np.cos(om * t)])
    coef, *_ = np.linalg.lstsq(A, u, rcond=None)
    return float(math.hypot(coef[1], coef[2])), float(math.atan2(coef[2], coef[1])), float(coef[0])


def column_cycle(fluid, name, x0, period, window, n_bins):
    """Phase-binned cycle (phase = t/T mod 1) of the column at x0 over the window: (phases, nz×n)."""
    i = int(np.argmin(np.abs(fluid.x - x0)))
    a, b, _ = window
    # (a, b]: a window of whole periods closed at both ends would hold its first phase twice
    sel = np.flatnonzero((fluid.time > a + 1e-9 * period) & (fluid.time <= b + 1e-9 * period))
    if sel.size == 0:
        return None
    cols = np.stack([np.asarray(fluid.ds[name][n, :, i], float) for n in sel], axis=1)
    wet = np.stack([np.asarray(fluid.ds["fluid_fraction"][n, :, i], float) for n in sel], axis=1)
    ph = np.mod(fluid.time[sel] / period, 1.0)
    k = np.minimum((ph * n_bins).astype(int), n_bins - 1)
    out = np.full((fluid.z.size, n_bins), np.nan)
    for kk in range(n_bins):
        m = k == kk
        if m.any():
            out[:, kk] = np.nanmean(np.where(wet[:, m] > 0.5, cols[:, m], np.nan), axis=1)
    return (np.arange(n_bins) + 0.5) / n_bins, out, float(fluid.x[i])
