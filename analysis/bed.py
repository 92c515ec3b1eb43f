"""Bed profile, scour depth, positions of scour and deposition, pattern period (paper Figs. 7–10, 15).

Definitions (x from the wall, z above the initial bed, D the grain diameter, L the wavelength
from linear dispersion):

**Solid fraction φ(x, z)** — grains are 2D discs. The flume is cut into x-bins of width
``bin_width`` (default 2 D) and horizontal slabs of height ``slab_height`` (default D/4). Each disc
adds to the slab the exact area of the part of the disc between the slab's two heights (a circular
segment difference, :func:`disc_area_below`) in the bin holding its centre; φ = area / (bin·slab).

**Bed profile z_b(x, t)** — the top of the dense granular layer: going up a bin from its bottom,
the first height above which φ stays below ``solid_fraction_threshold`` (default 0.4; random
packings of discs have φ ≈ 0.8) for at least one grain diameter; linear interpolation between slab
centres gives sub-slab resolution. Grains in suspension or saltation above a gap do not raise the
bed (the upper envelope of the *dense* layer). The same rule reads a loose pocket inside the bed (a
run of slabs under the threshold one diameter tall) as the surface and the bed above it as erosion;
:func:`solid_above_surface` measures the solid left above z_b, and the case analysis warns of and
reports (``surface_fall_through``) every snapshot where a bin holds more than 5 D of it. Bins with
no grain are NaN. The profile is then
smoothed with a moving average of width ``smoothing`` (default 5 D) — the scour pattern has a
length scale L/4 ≫ D.

**Erosion e(x, t) = z_b(x, t_0) − z_b(x, t)** (positive = scour), relative to the first snapshot
(the settled initial bed) at the same x, so bed roughness and the offset of z_b from the nominal
z = 0 cancel.

**Scour depth at the first node Zs(t)** — the largest erosion in the window ``scour_window`` =
[L/8, 3L/8] around the first node L/4 (cut at the seaward end of the bed interior). Justification: the
paper measures Zs "at first node" (Figs. 9–10) and reports the hole "at approximately L/4 ... (at
nodes)" (§4), while REFERENCE §3/X3 shows the deepest hole may sit anywhere between L/8 and 3L/8
depending on the sand (bed-load vs suspended pattern); the window keeps the hole that belongs to the
first node whichever pattern forms, and the position of the maximum is reported. Two series: from
the instantaneous profile, and — the one used for Fig. 10 and its power law — from the profile
averaged over the trailing ``final_window_periods`` (one period): loose grains rock to and fro with
the wave, and the maximum over x of an instantaneous profile is biased upward by that noise.
**Zs,m** — the paper's "maximum scour depth at the end of simulation time" (Fig. 9): the largest
erosion in the window of the bed profile averaged over the last period (= the period-averaged Zs at
the last snapshot); the largest period-averaged Zs at any time is reported as well.

**Deepest scour and deposition** — on the final profile (mean z_b over the final window), the x of
the largest erosion and of the largest accretion over the bed interior (away from the seaward end
of the DEM bed, which slumps). **First hole** — the deepest scour of the final profile within the
first half wavelength (x ≤ L/2): the hole in front of the wall, whose position REFERENCE X3 tests
against [L/8, 3L/8]. On a bed longer than L/2 every node has a hole, and the deepest of the whole
bed may be the second (measured: 1.0 L bed, Xie 1, 60 T: 0.745 L, 0.4 % deeper than the first).

**Flank slope** — the first hole's two flanks on the final profile (:func:`hole_flanks`): from
the deepest point of the first hole to the highest z_b on its wall side (x ≥ 0) and on its
seaward side (up to the first hole's x + 3L/8, past the bar at the antinode, within the bed
interior), the mean slope over the middle 80 % of the rise from the hole to the crest, and the
steepest slope of a least-squares line over 10 D along the flank. It tells a hole whose depth is
set by its flanks reaching repose (the DEM's still heap stands at tan 0.29–0.38,
tests/test_dem_heap.py) from one whose depth is set by the flow.

**Pattern period λ_b** — two estimates on the final profile minus its mean: (a) the wavelength
whose least-squares sinusoid explains most variance, scanned over [0.2 L, 1.5 L] (limited by the
bed length) and refined by a parabola — robust on a bed of only one or two pattern periods, where
an FFT has too coarse a resolution; (b) twice the mean spacing between successive prominent minima
and maxima (half-periods). Expected λ_b = L/2 (REFERENCE X4).

**Power law (paper Fig. 10)** — Zs/H = a (t'/T)^b fitted by least squares in log–log space over the
snapshots with t'/T ≥ ``fit_start_periods`` and Zs > 0, where t' = t − t_0 is the time since the
sediment run started.

**Equilibrium depth S_eq (REFERENCE §3, time development)** — Zs/H = s_eq (1 − e^(−t'/T_s))
fitted to the same period-averaged Zs(t) (:func:`saturation_fit`). Xie's Zs,m (X2) and the Xie
formula (X1) are *equilibrium* depths, while the paper's runs, and ours, stop at 60 T. S_eq is
reported only when the record fixes it (T_s ≤ half the record); otherwise the run is still in its
growth phase, S_eq is "not identified" and Zs,m is a lower bound on it.
"""
from __future__ import annotations

import math

import numpy as np


# --------------------------------------------------------------------------------------------
# geometry
# --------------------------------------------------------------------------------------------
def disc_area_below(height_above_centre, radius):
    """Area of a disc of ``radius`` below the line at ``height_above_centre`` (clipped to ±r).

    A(y) = r² (π/2 + asin(y/r)) + y √(r² − y²); A(−r) = 0, A(0) = πr²/2, A(r) = πr².
    """
    r = np.asarray(radius, dtype=np.float64)
    y = np.clip(np.asarray(height_above_centre, dtype=np.float64), -r, r)
    return r * r * (0.5 * np.pi + np.arcsin(y / r)) + y * np.sqrt(np.maximum(r * r - y * y, 0.0))


class ProfileGrid:
    """The x-bins and z-slabs on which the solid fraction and the bed profile are computed."""

    def __init__(self, x0, x1, z0, z1, bin_width, slab_height):
        if not (x1 > x0 and z1 > z0 and bin_width > 0 and slab_height > 0):
            raise ValueError("ProfileGrid: need x1 > x0, z1 > z0, positive bin and slab sizes")
        self.nx = max(1, int(math.ceil((x1 - x0) / bin_width)))
        self.nz = max(2, int(math.ceil((z1 - z0) / slab_height)))
        self.x0, self.z0 = float(x0), float(z0)
        self.bin_width, self.slab_height = float(bin_width), float(slab_height)
        self.x_edges = self.x0 + self.bin_width * np.arange(self.nx + 1)
        self.z_edges = self.z0 + self.slab_height * np.arange(self.nz + 1)
        self.x_centres = 0.5 * (self.x_edges[1:] + self.x_edges[:-1])
        self.z_centres = 0.5 * (self.z_edges[1:] + self.z_edges[:-1])

    @classmethod
    def for_grains(cls, x, z, diameter, bin_width_diameters=2.0, slab_height_diameters=0.25,
                   x0=None, x1=None, headroom_diameters=30.0):
        """A grid covering the grains of a snapshot (normally the initial bed) with headroom above."""
        d = float(np.median(diameter))
        r = 0.5 * np.asarray(diameter)
        x0 = float(np.min(x - r)) if x0 is None else x0
        x1 = float(np.max(x + r)) if x1 is None else x1
        return cls(x0, x1, float(np.min(z - r)) - d, float(np.max(z + r)) + headroom_diameters * d,
                   bin_width_diameters * d, slab_height_diameters * d)

    def bin_of(self, x):
        """x-bin index of each position (−1 outside)."""
        i = np.floor((np.asarray(x) - self.x0) / self.bin_width).astype(np.int64)
        return np.where((i >= 0) & (i < self.nx), i, -1)

    def slab_of(self, z):
        j = np.floor((np.asarray(z) - self.z0) / self.slab_height).astype(np.int64)
        return np.where((j >= 0) & (j < self.nz), j, -1)


def solid_fraction(grid: ProfileGrid, x, z, diameter):
    """φ[ix, jz]: 2D solid (area) fraction of each bin × slab cell (exact disc–slab areas)."""
    x = np.asarray(x, np.float64)
    z = np.asarray(z, np.float64)
    r = 0.5 * np.asarray(diameter, np.float64) * np.ones_like(x)
    ok = np.isfinite(x) & np.isfinite(z)
    ib = grid.bin_of(np.where(ok, x, -np.inf))
    ok &= ib >= 0
    x, z, r, ib = x[ok], z[ok], r[ok], ib[ok]
    area = np.zeros((grid.nx, grid.nz))
    if x.size == 0:
        return area
    j_lo = np.floor((z - r - grid.z0) / grid.slab_height).astype(np.int64)
    n_span = int(np.ceil(2 * r.max() / grid.slab_height)) + 1
    for m in range(n_span + 1):
        j = j_lo + m
        bottom = grid.z0 + j * grid.slab_height
        a = disc_area_below(bottom + grid.slab_height - z, r) - disc_area_below(bottom - z, r)
        sel = (j >= 0) & (j < grid.nz) & (a > 0)
        np.add.at(area, (ib[sel], j[sel]), a[sel])
    return area / (grid.bin_width * grid.slab_height)


def surface_from_solid_fraction(grid: ProfileGrid, phi, threshold=0.4, gap=1.0):
    """Bed surface z_b per bin: top of the dense layer (see the module docstring).

    ``gap``: height [m] over which φ must stay below the threshold above the surface.
    Bins whose φ never reaches the threshold give NaN (no bed there).
    """
    phi = np.asarray(phi)
    nx, nz = phi.shape
    m = max(1, int(math.ceil(gap / grid.slab_height - 1e-9)))
    dense = phi >= threshold
    # below[j]: slabs j..j+m-1 are all below the threshold (beyond the grid counts as empty)
    pad = np.concatenate([~dense, np.ones((nx, m), bool)], axis=1)
    csum = np.concatenate([np.zeros((nx, 1), int), np.cumsum(pad, axis=1)], axis=1)
    run_empty = (csum[:, m:m + nz] - csum[:, :nz]) == m
    zb = np.full(nx, np.nan)
    for i in range(nx):
        jd = np.flatnonzero(dense[i])
        if jd.size == 0:
            continue
        cand = np.flatnonzero(run_empty[i, jd[0]:]) + jd[0]
        j = int(cand[0])                        # first empty slab above the dense layer
        f0 = phi[i, j - 1]
        f1 = phi[i, j] if j < nz else 0.0
        frac = (f0 - threshold) / (f0 - f1) if f0 > f1 else 0.5
        zb[i] = grid.z_centres[j - 1] + frac * grid.slab_height
    return zb


def bed_surface(grid: ProfileGrid, x, z, diameter, threshold=0.4, gap_diameters=1.0):
    """z_b per bin from grain positions (convenience: solid fraction then surface)."""
    phi = solid_fraction(grid, x, z, diameter)
    gap = gap_diameters * float(np.median(diameter))
    return surface_from_solid_fraction(grid, phi, threshold, gap), phi


def solid_above_surface(grid: ProfileGrid, phi, zb):
    """Solid height [m] above each bin's surface: Σ φ × slab height over the slabs at or above z_b
    (NaN where z_b is). The surface is the top of the lowest dense layer with a gap of one grain
    above it (:func:`surface_from_solid_fraction`), so a loose pocket inside the bed (a run of
    slabs under the threshold as tall as the gap) reads as the surface and the bed above it as
    erosion. Grains lying or hopping above the bed add little (one disc in a 2 D bin is 0.39 D);
    several grain diameters of solid above z_b are the bed itself: the surface fell through
    (docs/results.md § Tests 3 and 4 on more beds, test 4's bed 5)."""
    phi = np.asarray(phi)
    zb = np.asarray(zb, np.float64)
    out = np.full(zb.shape, np.nan)
    ok = np.flatnonzero(np.isfinite(zb))
    j0 = np.ceil((zb[ok] - grid.z0) / grid.slab_height - 1e-9).astype(np.int64)
    csum = np.concatenate([np.cumsum(phi[:, ::-1], axis=1)[:, ::-1], np.zeros((phi.shape[0], 1))], axis=1)
    out[ok] = csum[ok, np.clip(j0, 0, phi.shape[1])] * grid.slab_height
    return out


def smooth_profile(zb, window_bins):
    """NaN-aware centred moving average over ``window_bins`` bins (odd; 1 = no smoothing)."""
    zb = np.asarray(zb, np.float64)
    w = int(window_bins)
    if w <= 1:
        return zb.copy()
    w += (w + 1) % 2
    ok = np.isfinite(zb)
    v = np.where(ok, zb, 0.0)
    kern = np.ones(w)
    num = np.convolve(v, kern, mode="same")
    den = np.convolve(ok.astype(float), kern, mode="same")
    out = np.where(den > 0, num / np.maximum(den, 1), np.nan)
    out[~ok] = np.nan
    return out


# --------------------------------------------------------------------------------------------
# scour metrics
# --------------------------------------------------------------------------------------------
def floor_height(z_fixed, d_fixed):
    """Top of the fixed rough bottom under a bed (sediment_stage/bed.py lays one row of fixed grains):
    the mean centre of the fixed grains plus half their mean diameter; NaN when there are none."""
    z_fixed = np.asarray(z_fixed, float)
    if z_fixed.size == 0:
        return math.nan
    return float(np.mean(z_fixed) + 0.5 * np.mean(d_fixed))


def scour_depth_in_window(x, erosion, x_lo, x_hi):
    """(Zs, x of the maximum) = largest erosion within x_lo ≤ x ≤ x_hi; NaN if no bin there."""
    x = np.asarray(x)
    e = np.asarray(erosion)
    sel = (x >= x_lo) & (x <= x_hi) & np.isfinite(e)
    if not sel.any():
        return math.nan, math.nan
    i = np.flatnonzero(sel)[np.argmax(e[sel])]
    return float(e[i]), float(x[i])


def scour_and_deposition(x, erosion, x_max=None):
    """Deepest scour and largest deposition on a profile: dict of depths/heights and positions."""
    x = np.asarray(x)
    e = np.asarray(erosion)
    sel = np.isfinite(e) & ((x <= x_max) if x_max is not None else True)
    if not sel.any():
        return dict(scour_depth=math.nan, scour_x=math.nan, deposition_height=math.nan,
                    deposition_x=math.nan)
    idx = np.flatnonzero(sel)
    i_s = idx[np.argmax(e[sel])]
    i_d = idx[np.argmin(e[sel])]
    return dict(scour_depth=float(e[i_s]), scour_x=float(x[i_s]),
                deposition_height=float(-e[i_d]), deposition_x=float(x[i_d]))


def first_hole(x, erosion, L, x_max=None):
    """The scour hole in front of the wall (REFERENCE X3: its position is tested against
    [L/8, 3L/8]): the deepest scour of the profile within the first half wavelength,
    x <= min(L/2, x_max). A bed longer than L/2 has a hole at every node (L/4 + n L/2), and any
    of them may be the deepest of the whole bed (scour_and_deposition), so X3 uses this one."""
    return scour_and_deposition(x, erosion, 0.5 * L if x_max is None else min(x_max, 0.5 * L))


FLANK_FIT_DIAMETERS = 10.0     # length of the line fitted for a flank's steepest slope, in D


def first_hole_flanks(x, zb, x_hole, L, x_interior, diameter):
    """:func:`hole_flanks` of the first hole (module docstring, **Flank slope**): wall side from
    x = 0, seaward side to min(x_hole + 3L/8, x_interior), the steepest slope over
    FLANK_FIT_DIAMETERS grains; both sides None when there is no first hole."""
    if not math.isfinite(x_hole):
        return {"wall": None, "sea": None}
    return hole_flanks(x, zb, x_hole, 0.0, min(x_hole + 0.375 * L, x_interior),
                       FLANK_FIT_DIAMETERS * diameter)


def hole_flanks(x, zb, x_hole, x_lo, x_hi, fit_length):
    """The two flanks of a scour hole on a bed profile z_b(x) (module docstring, **Flank slope**).

    The wall-side crest is the highest z_b in [x_lo, x_hole], the seaward crest the highest in
    [x_hole, x_hi]; each flank runs from its crest to the hole's deepest point ``x_hole``. Per
    flank: ``mean`` = 0.8 × the crest height over the hole / the horizontal distance between the
    first points, going out from the hole, at 10 % and 90 % of that height (a crest on a plateau
    has no one x); ``steepest`` = the largest |dz_b/dx| of a least-squares line over
    ``fit_length`` (several bins: the profile's bin noise is not a slope) slid along the flank.
    Slopes are tan of the flank angle; the DEM's discs stand at 16–21° (tan 0.29–0.38) in a still
    heap (tests/test_dem_heap.py), so a flank near that is at repose. Returns {side: dict(crest_x,
    crest_height, mean, steepest)} for 'wall' and 'sea', a side None when it has fewer than 3 bins
    or no crest above the hole."""
    x = np.asarray(x, np.float64)
    zb = np.asarray(zb, np.float64)
    ok = np.isfinite(zb)
    k_hole = int(np.argmin(np.abs(np.where(ok, x, np.inf) - x_hole)))
    z_hole = zb[k_hole]
    out = {}
    for side, sel in (("wall", ok & (x >= x_lo) & (x <= x[k_hole])),
                      ("sea", ok & (x >= x[k_hole]) & (x <= x_hi))):
        idx = np.flatnonzero(sel)
        if idx.size < 3 or not math.isfinite(z_hole):
            out[side] = None
            continue
        k_crest = int(idx[np.argmax(zb[idx])])
        rise = float(zb[k_crest] - z_hole)
        if rise <= 0.0 or k_crest == k_hole:
            out[side] = None
            continue
        a, b = sorted((k_crest, k_hole))
        seg = np.flatnonzero(ok[a:b + 1]) + a
        xs, zs = x[seg], zb[seg]
        steep = 0.0
        for j in range(xs.size):
            w = np.abs(xs - xs[j]) <= 0.5 * fit_length
            if w.sum() >= 3 and np.ptp(xs[w]) > 0:
                steep = max(steep, abs(float(np.polyfit(xs[w], zs[w], 1)[0])))
        # mean: over the middle 80 % of the rise (a crest on a plateau has no one x), the first
        # crossings of 10 % and 90 % of it going out from the hole
        walk = seg if k_hole == a else seg[::-1]
        rel = (zb[walk] - z_hole) / rise
        x10 = float(x[walk[np.argmax(rel >= 0.1)]])
        x90 = float(x[walk[np.argmax(rel >= 0.9)]])
        out[side] = dict(crest_x=float(x[k_crest]), crest_height=rise,
                         mean=0.8 * rise / abs(x90 - x10) if x90 != x10 else math.nan,
                         steepest=steep)
    return out


def pattern_period_fit(x, profile, lam_min, lam_max, n_scan=400):
    """Wavelength [m] of the least-squares sinusoid that explains most of the profile's variance.

    Returns (λ, amplitude, phase_x_of_first_minimum, explained_variance_fraction); the fit is
    z ≈ c + a cos(2π x/λ) + b sin(2π x/λ), scanned over λ ∈ [lam_min, lam_max] and refined by a
    parabola through the best three scan points.
    """
    x = np.asarray(x, float)
    zz = np.asarray(profile, float)
    ok = np.isfinite(zz)
    x, zz = x[ok], zz[ok]
    if x.size < 8 or lam_max <= lam_min:
        return math.nan, math.nan, math.nan, math.nan
    zz = zz - zz.mean()
    total = float(np.sum(zz * zz))
    if total <= 0:
        return math.nan, 0.0, math.nan, 0.0

    def explained(lam):
        kx = 2 * np.pi * x / lam
        A = np.column_stack([np.ones_like(x), np.cos(kx), np.sin(kx)])
        coef, *_ = np.linalg.lstsq(A, zz, rcond=None)
        res = zz - A @ coef
        return 1.0 - float(np.sum(res * res)) / total, coef

    lams = np.geomspace(lam_min, lam_max, n_scan)
    ev = np.array([explained(l)[0] for l in lams])
    i = int(np.argmax(ev))
    lam = float(lams[i])
    if 0 < i < n_scan - 1:      # parabola through the best three points, in log λ
        step = math.log(lams[1] / lams[0])
        fa, fb, fc = ev[i - 1:i + 2]
        den = fa - 2 * fb + fc
        if den < 0:
            lam = float(lams[i] * math.exp(0.5 * step * (fa - fc) / den))
    frac, coef = explained(lam)
    amp = float(math.hypot(coef[1], coef[2]))
    # a cos(kx) + b sin(kx) = amp cos(kx − ψ): maximum at x = ψλ/2π, first minimum half a λ on
    psi = math.atan2(coef[2], coef[1])
    x_max = (psi / (2 * np.pi)) * lam
    x_min = (x_max + 0.5 * lam) % lam
    return float(lam), amp, float(x_min), float(frac)


def extrema_spacing(x, profile, prominence):
    """Twice the mean spacing of alternating prominent minima and maxima (half-periods) [m].

    An extremum counts when the profile moves by at least ``prominence`` between it and the
    previous accepted extremum of the other kind. Returns (period estimate, x of the minima).
    """
    x = np.asarray(x, float)
    p = np.asarray(profile, float)
    ok = np.isfinite(p)
    x, p = x[ok], p[ok]
    if x.size < 3:
        return math.nan, []
    ext = []            # (index, kind) alternating; kind +1 maximum, -1 minimum
    hi = lo = 0
    trend = 0           # 0 unknown, +1 rising (looking for a maximum), -1 falling
    for i in range(1, p.size):
        if trend >= 0 and p[i] > p[hi]:
            hi = i
        if trend <= 0 and p[i] < p[lo]:
            lo = i
        if trend >= 0 and p[hi] - p[i] >= prominence:
            ext.append((hi, +1))
            trend, lo = -1, i
        elif trend <= 0 and p[i] - p[lo] >= prominence:
            ext.append((lo, -1))
            trend, hi = +1, i
    # drop extrema at the ends of the record (a boundary is not a turning point)
    ext = [(i, k) for i, k in ext if 0 < i < p.size - 1]
    minima = [float(x[i]) for i, k in ext if k == -1]
    if len(ext) < 2:
        return math.nan, minima
    xs = np.array([x[i] for i, _ in ext])
    return float(2.0 * np.mean(np.diff(xs))), minima


def power_law_fit(t_over_T, zs_over_H, t_min=1.0):
    """Fit Zs/H = a (t/T)^b in log–log space (paper Fig. 10); dict(a, b, r2, n) or None."""
    t = np.asarray(t_over_T, float)
    y = np.asarray(zs_over_H, float)
    sel = np.isfinite(t) & np.isfinite(y) & (t >= t_min) & (t > 0) & (y > 0)
    if sel.sum() < 3:
        return None
    lx, ly = np.log(t[sel]), np.log(y[sel])
    b, la = np.polyfit(lx, ly, 1)
    pred = la + b * lx
    ss_res = float(np.sum((ly - pred) ** 2))
    ss_tot = float(np.sum((ly - ly.mean()) ** 2))
    return dict(a=float(np.exp(la)), b=float(b), r2=(1 - ss_res / ss_tot) if ss_tot > 0 else 1.0,
                n=int(sel.sum()))


def saturation_fit(t_over_T, zs_over_H, t_min=1.0, identified_fraction=0.5):
    """Fit Zs/H = s_eq (1 - exp(-t/tau)) to the scour history (t and tau in periods).

    REFERENCE §3, "Time development": S(t) = S_eq (1 - e^(-t/T_s)) is the usual form, no time scale
    is known for a vertical wall, and DEM runs of tens of periods are far from equilibrium, so
    S_eq and T_s are fitted, never assumed. Xie's Zs,m (X2) are equilibrium depths; a run's Zs,m
    at 60 T is a lower bound on its own S_eq.

    Method: for a trial tau the best s_eq is linear least squares (s_eq = <f y>/<f f>, f = 1 -
    e^(-t/tau)); tau is scanned on a log grid from 0.01 to 100 times the last fitted t and refined
    by golden-section search on the residual. Points with t < ``t_min`` are left out (the bed's
    first-period swelling), as for :func:`power_law_fit`.

    **Identified** only when tau <= ``identified_fraction`` * t_max (default 1/2: the run has
    reached at least 1 - e^-2 = 86 % of the fitted S_eq, so the extrapolation is at most 1.16x).
    Otherwise the run is still in its growth phase, the data fix mainly the initial slope
    s_eq/tau, and ``s_eq``/``tau`` are None with the reason; the best-fitting values are kept as
    ``s_eq_fit``/``tau_fit`` for the record, not as results.

    Returns dict(s_eq, tau, s_eq_fit, tau_fit, r2, n, t_max, identified, reason) or None when
    fewer than 4 points of positive scour remain.
    """
    t = np.asarray(t_over_T, float)
    y = np.asarray(zs_over_H, float)
    sel = np.isfinite(t) & np.isfinite(y) & (t >= t_min) & (t > 0)
    t, y = t[sel], y[sel]
    if np.count_nonzero(y > 0) < 4:
        return None
    t_max = float(t.max())

    def fit_at(log_tau):
        f = -np.expm1(-t / math.exp(log_tau))
        s = float(np.dot(f, y) / np.dot(f, f))
        return s, float(np.sum((y - s * f) ** 2))

    lo, hi = math.log(0.01 * t_max), math.log(100.0 * t_max)
    grid = np.linspace(lo, hi, 241)
    res = np.array([fit_at(g)[1] for g in grid])
    k = int(np.argmin(res))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    g = (math.sqrt(5.0) - 1.0) / 2.0                         # golden-section refinement
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = fit_at(c)[1], fit_at(d)[1]
    for _ in range(60):                                      # one new evaluation per step
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = fit_at(c)[1]
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = fit_at(d)[1]
    log_tau = 0.5 * (a + b)
    s_eq, ss_res = fit_at(log_tau)
    tau = math.exp(log_tau)
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    out = dict(s_eq_fit=s_eq, tau_fit=tau, r2=(1 - ss_res / ss_tot) if ss_tot > 0 else 1.0,
               n=int(t.size), t_max=t_max, identified_fraction=identified_fraction)
    if k == grid.size - 1 or tau > identified_fraction * t_max:
        out.update(s_eq=None, tau=None, identified=False,
                   reason=(f"still growing: the fitted time scale {tau:.3g} T exceeds "
                           f"{identified_fraction:g} x the {t_max:.3g} T fitted, so S_eq is an "
                           "extrapolation the data do not fix (Zs,m is a lower bound)"))
    elif s_eq <= 0:
        out.update(s_eq=None, tau=None, identified=False, reason="no net scour")
    else:
        out.update(s_eq=s_eq, tau=tau, identified=True, reason=None)
    return out
