"""Sediment transport modes, suspended-load ratio, period-averaged sediment velocity (Figs. 11–14, 16).

**Transport modes** (paper §4, Fig. 11: deposited, hyper-concentrated (sheet), saltation,
suspended layers). For a grain of diameter D at (x, z) with speed |v| = √(u² + w²), let
ζ = (z − z_b(x)) / D be its height above the local bed surface z_b (module :mod:`analysis.bed`)
in grain diameters, and φ the solid fraction of the *other* grains in a box one x-bin wide and 2 D tall centred on
it (:func:`local_solid_fraction`):

0. *deposited* — a fixed bottom grain, or ζ ≤ ``bed_layer_diameters`` (0.5) and |v| <
   ``rest_speed`` (0.01 m/s): part of the bed, at most creeping (the paper's deposited layer,
   Fig. 14, moves "with very low velocity");
1. *sheet / hyper-concentrated* — otherwise, ζ ≤ ``sheet_top_diameters`` (4), or the grain sits in a
   dense cell φ ≥ ``sheet_solid_fraction`` (0.25): a moving layer carried by contacts;
2. *saltation* — ``sheet_top`` < ζ ≤ ``saltation_top_diameters`` (6) in a dilute cell;
3. *suspended* — ζ > ``saltation_top`` in a dilute cell.

The default heights come from the paper's Fig. 13 layer bounds (hyper-concentrated 7–11 dp,
saltation 11–13 dp, suspended above 13 dp, over a deposited bed about 7 dp thick: 0–4 D, 4–6 D and
> 6 D above the bed top).

**Load and suspended-load ratio (Fig. 16)** — in a window of width ``section_width`` centred at
x = L/8, the load of a mode is the 2D volumetric transport rate per unit width carried by its grains,
q_m = Σ_i A_i |u_i| / W (A_i = πD_i²/4 the disc area, u_i the horizontal velocity, W the window
width) — absolute values, because the oscillatory net flux crosses zero twice a cycle and a ratio of
net fluxes is meaningless there. The suspended-load ratio is q_suspended / Σ_m q_m (fixed grains
excluded). Its cycle is the average per phase bin of (t/T mod 1) over the snapshots of the last
``cycle_window_periods`` periods; its cycle mean is Σ q_susp / Σ q_total over those snapshots.

**Suspended ratio from the sediment stage's own diagnostics** — when the sediment file carries
``flux(diag, section, mode)`` (net flux through vertical sections by the stage's modes, its
``mode_definition`` attribute), the same ratio Σ|q_suspended| / Σ_m |q_m| is formed at the section
nearest L/8 over the diagnostic intervals in the cycle window (:func:`flux_suspended_ratio`) — an
independent check with the stage's contact-based mode definition, reported beside the snapshot one.

**Period-averaged sediment velocity (Fig. 12)** — on cells of ``grid_cell_diameters`` × D, the mean
velocity of the grains found in a cell over all snapshots of the cycle window (grain-number
weighted Eulerian mean; whole periods of uniformly spaced snapshots).
"""
from __future__ import annotations

import math

import numpy as np

MODE_NAMES = ("deposited", "sheet", "saltation", "suspended")
DEPOSITED, SHEET, SALTATION, SUSPENDED = range(4)


def height_above_bed(x, z, diameter, grid, zb_bins, z_floor):
    """ζ = (z − z_b(x))/D for each grain; bins without a bed use the grid floor ``z_floor``.

    A grain beyond either end of the profile grid (which covers the initial bed; grains slump past
    its seaward end) is measured from the surface of the nearest end bin, the bed continued flat:
    measured from the grid floor instead, a grain at rest on the bottom there would sit 1.5 D
    "above the bed" and count as moving sheet load.
    """
    i = np.floor((np.asarray(x, float) - grid.x0) / grid.bin_width).astype(np.int64)
    zb = np.asarray(zb_bins, float)[np.clip(i, 0, grid.nx - 1)]
    zb = np.where(np.isfinite(zb), zb, z_floor)
    return (np.asarray(z) - zb) / np.asarray(diameter)


def classify_modes(zeta, speed, solid_fraction_local, fixed, rest_speed=0.01, bed_layer=0.5,
                   sheet_top=4.0, saltation_top=6.0, sheet_solid_fraction=0.25):
    """Transport mode per grain (0 deposited, 1 sheet, 2 saltation, 3 suspended); see module doc."""
    zeta = np.asarray(zeta, float)
    speed = np.asarray(speed, float)
    phi = np.asarray(solid_fraction_local, float)
    fixed = np.asarray(fixed).astype(bool)
    mode = np.full(zeta.shape, SUSPENDED, np.int8)
    mode[zeta <= saltation_top] = SALTATION
    mode[(zeta <= sheet_top) | (phi >= sheet_solid_fraction)] = SHEET
    mode[fixed | ((zeta <= bed_layer) & (speed < rest_speed))] = DEPOSITED
    return mode


def local_solid_fraction(grid, phi, x, z, diameter):
    """Solid fraction of the *other* grains in the box (bin width) × (z ± D) around each grain.

    From the profile-grid φ: the area in the slabs overlapping [z − D, z + D] of the grain's bin,
    minus the grain's own disc (wholly inside, since φ assigns a disc to the bin of its centre),
    over the box area. An isolated grain has 0; a grain in a dense sheet ≈ the packing fraction.
    """
    x = np.asarray(x, float)
    z = np.asarray(z, float)
    d = np.asarray(diameter, float) * np.ones_like(x)
    ib = grid.bin_of(x)
    j0 = np.clip(np.floor((z - d - grid.z0) / grid.slab_height).astype(np.int64), 0, grid.nz)
    j1 = np.clip(np.floor((z + d - grid.z0) / grid.slab_height).astype(np.int64) + 1, 0, grid.nz)
    cum = np.concatenate([np.zeros((grid.nx, 1)), np.cumsum(phi, axis=1)], axis=1)
    ok = (ib >= 0) & (j1 > j0)
    out = np.zeros(x.shape)
    cell = grid.bin_width * grid.slab_height
    area = (cum[ib[ok], j1[ok]] - cum[ib[ok], j0[ok]]) * cell - 0.25 * np.pi * d[ok] ** 2
    out[ok] = np.maximum(area, 0.0) / (cell * (j1[ok] - j0[ok]))
    return out


def mode_loads(x, u, diameter, mode, fixed, x_centre, width):
    """Load q_m [m² s-1] per mode in the window |x − x_centre| ≤ width/2 (module doc)."""
    sel = (np.abs(np.asarray(x) - x_centre) <= 0.5 * width) & ~np.asarray(fixed).astype(bool)
    area = 0.25 * np.pi * np.asarray(diameter) ** 2 * np.ones(np.shape(x))
    flux = area * np.abs(np.asarray(u))
    loads = np.zeros(len(MODE_NAMES))
    np.add.at(loads, np.asarray(mode)[sel].astype(np.int64), flux[sel])
    return loads / width


def suspended_ratio(loads):
    """q_suspended / q_total of a loads vector (NaN when nothing moves)."""
    total = float(np.sum(loads))
    return float(loads[SUSPENDED]) / total if total > 0 else math.nan


def flux_suspended_ratio(diag_time, flux_by_mode, mode_names, t_from, period, n_bins):
    """(cycle-mean ratio, phase centres, per-bin ratio) of |suspended flux| / Σ|flux| (module doc).

    ``flux_by_mode``: (n_diag, n_mode) fluxes at one section; ``mode_names``: the stage's names.
    """
    if "suspended" not in mode_names:
        return None
    t = np.asarray(diag_time, float)
    f = np.abs(np.asarray(flux_by_mode, float))
    sel = (t > t_from + 1e-9 * period) & np.all(np.isfinite(f), axis=1)
    if not sel.any():
        return None
    f, t = f[sel], t[sel]
    js = mode_names.index("suspended")
    tot = f.sum()
    k = np.minimum((phase_of(t, period) * n_bins).astype(np.int64), n_bins - 1)
    num = np.bincount(k, weights=f[:, js], minlength=n_bins)
    den = np.bincount(k, weights=f.sum(axis=1), minlength=n_bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        per_bin = np.where(den > 0, num / den, np.nan)
    return (float(f[:, js].sum() / tot) if tot > 0 else math.nan,
            (np.arange(n_bins) + 0.5) / n_bins, per_bin)


def trailing_periods(t, t_end, n_periods, period):
    """Mask of the frames in the half-open window (t_end − n_periods·T, t_end].

    Half-open, so that frames uniform in phase give each phase once: a closed window of whole
    periods holds its first phase twice (its two ends), which biases every mean over it toward
    that phase (a grain u = U sin ωt sampled every T/8 over 5 periods then averages U/41, not 0).
    The 1e-9·T guards the frame that sits exactly n_periods·T before t_end against round-off.
    """
    t = np.asarray(t, float)
    return (t > t_end - n_periods * period + 1e-9 * period) & (t <= t_end + 1e-9 * period)


def phase_of(t, period):
    """Wave phase t/T mod 1 (t: seconds since the wavemaker start, the files' clock)."""
    return np.mod(np.asarray(t, float) / period, 1.0)


def phase_bin_average(phase, values, n_bins, weights=None):
    """Mean of ``values`` per phase bin [k/n, (k+1)/n); returns (bin centres, means, counts)."""
    phase = np.asarray(phase, float)
    values = np.asarray(values, float)
    w = np.ones_like(values) if weights is None else np.asarray(weights, float)
    ok = np.isfinite(values) & np.isfinite(phase)
    k = np.minimum((phase[ok] * n_bins).astype(np.int64), n_bins - 1)
    num = np.bincount(k, weights=(w * values)[ok], minlength=n_bins)
    den = np.bincount(k, weights=w[ok], minlength=n_bins)
    cnt = np.bincount(k, minlength=n_bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(den > 0, num / den, np.nan)
    return (np.arange(n_bins) + 0.5) / n_bins, mean, cnt


class VelocityGrid:
    """Accumulates grain velocities per (x, z) cell to give period-averaged sediment velocity."""

    def __init__(self, x0, x1, z0, z1, cell):
        self.nx = max(1, int(math.ceil((x1 - x0) / cell)))
        self.nz = max(1, int(math.ceil((z1 - z0) / cell)))
        self.x0, self.z0, self.cell = float(x0), float(z0), float(cell)
        self.sum_u = np.zeros((self.nz, self.nx))
        self.sum_w = np.zeros((self.nz, self.nx))
        self.count = np.zeros((self.nz, self.nx))
        self.x = self.x0 + self.cell * (np.arange(self.nx) + 0.5)
        self.z = self.z0 + self.cell * (np.arange(self.nz) + 0.5)

    def add(self, x, z, u, w, select=None):
        i = np.floor((np.asarray(x) - self.x0) / self.cell).astype(np.int64)
        j = np.floor((np.asarray(z) - self.z0) / self.cell).astype(np.int64)
        ok = (i >= 0) & (i < self.nx) & (j >= 0) & (j < self.nz) & np.isfinite(u) & np.isfinite(w)
        if select is not None:
            ok &= select
        np.add.at(self.sum_u, (j[ok], i[ok]), np.asarray(u)[ok])
        np.add.at(self.sum_w, (j[ok], i[ok]), np.asarray(w)[ok])
        np.add.at(self.count, (j[ok], i[ok]), 1)

    def mean(self, min_count=1):
        """(ū, w̄, count) arrays (nz, nx); NaN where fewer than ``min_count`` samples."""
        with np.errstate(invalid="ignore", divide="ignore"):
            ok = self.count >= min_count
            u = np.where(ok, self.sum_u / np.maximum(self.count, 1), np.nan)
            w = np.where(ok, self.sum_w / np.maximum(self.count, 1), np.nan)
        return u, w, self.count.copy()


def profile_by_height(z, u, z_edges):
    """Mean of u in height bins ``z_edges`` (for velocity profiles, Fig. 13); NaN for empty bins."""
    k = np.digitize(np.asarray(z), z_edges) - 1
    ok = (k >= 0) & (k < len(z_edges) - 1) & np.isfinite(u)
    n = len(z_edges) - 1
    num = np.bincount(k[ok], weights=np.asarray(u)[ok], minlength=n)
    cnt = np.bincount(k[ok], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(cnt > 0, num / np.maximum(cnt, 1), np.nan), cnt
