"""Analysis of one case: fluid and/or sediment file → metrics.json, CSV tables, figures, animation.

Outputs in ``out_dir`` (written into ``out_dir.part`` and renamed when complete):

* ``metrics.json`` — every scalar result with its definition's key, the checks against REFERENCE
  targets, the figures drawn and, for each figure not drawn, why;
* ``bed_profile.csv`` — x, x/L, z_b initial, z_b final (mean over the final window), erosion;
* ``scour_time.csv`` — t, (t − t_0)/T, Zs, Zs/H, x of Zs (paper Fig. 10);
* ``streaming.csv`` — x, x/L, near-bed ū, its height, Longuet-Higgins ū_s (Fig. 15 top);
* ``suspended_cycle.csv`` — phase, loads per mode at L/8, suspended ratio (Fig. 16 bottom);
* ``fluid_cycle_L8.csv`` — phase, near-bed fluid u at L/8 (Fig. 16 top);
* ``sediment_velocity_grid.csv`` — x, z, period-averaged grain ū, w̄, samples (Fig. 12);
* ``modes.csv`` — per snapshot, number of grains in each transport mode;
* ``figures/figNN.{png,pdf}`` (paper Figs. 4, 7–16), ``figures/fig15b_streaming_field.*`` (the
  period-averaged fluid velocity field: recirculating cells), ``figures/cycle.gif``.

Definitions are in the docstrings of :mod:`analysis.bed`, :mod:`analysis.transport` and
:mod:`analysis.streaming`.
"""
from __future__ import annotations

import csv
import json
import logging
import math
import shutil
import warnings
from pathlib import Path

import numpy as np

from . import animation, bed, figures, streaming, transport, wave_theory
from .io import (AnalysisInputError, check_bed, open_fluid, open_sediment, parse_case, parse_options,
                 provenance_of)
from .snapshots import Progress, SnapshotAnalyzer

log = logging.getLogger("analysis")

END_MARGIN_WAVELENGTHS = 0.05   # bed interior excludes this much (≥ 10 D) at the seaward end
FALL_THROUGH_DIAMETERS = 5.0    # solid above a bin's surface that marks a fall-through (bed.solid_above_surface)


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if (isinstance(v, float) and not math.isfinite(v)) else
                        (f"{v:.9g}" if isinstance(v, float) else v) for v in r])


def _f(v):
    """JSON-safe float (NaN → None)."""
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def wave_summary(case):
    T, H, h, k = case["T"], case["H"], case["h"], case["k"]
    L = 2 * math.pi / k
    S = wave_theory.xie_max_scour(H, T, h, k)
    out = dict(name=case["name"], T=T, H=H, h=h, k=k, L=L, kh=k * h, h_over_L=h / L, H_over_L=H / L,
               L_quoted=case.get("L"), xie_formula_Zs_m=S, xie_formula_Zs_m_over_H=S / H,
               measured_Zs_m=case.get("measured_Zs_m"),
               near_bed_velocity_amplitude_node=float(wave_theory.near_bed_velocity_amplitude(
                   L / 4, H, T, h, k)),
               longuet_higgins_max=0.375 * H * H * (2 * math.pi / T) * k / math.sinh(k * h) ** 2,
               stokes_length=wave_theory.stokes_length(T))
    return out


# --------------------------------------------------------------------------------------------
# sediment
# --------------------------------------------------------------------------------------------
def _fall_through(solid_above, x_bins, window, in_final, t_rel):
    """Where the bed surface fell through a loose pocket (more than FALL_THROUGH_DIAMETERS of solid
    above a bin's raw surface, bed.solid_above_surface): counts of snapshots, in the scour window
    and in the final window that Zs,m averages, and when. A warning, not a correction: z_b keeps
    its definition."""
    with np.errstate(invalid="ignore"):
        hit = solid_above > FALL_THROUGH_DIAMETERS
    in_win = (x_bins >= window[0]) & (x_bins <= window[1])
    snaps = hit.any(axis=1)
    snaps_win = hit[:, in_win].any(axis=1)
    res = dict(threshold_diameters=FALL_THROUGH_DIAMETERS, snapshots=int(snaps.sum()),
               snapshots_in_scour_window=int(snaps_win.sum()),
               final_window_snapshots_in_scour_window=int((snaps_win & in_final).sum()),
               max_solid_above_diameters=_f(float(np.nanmax(solid_above)))
               if np.isfinite(solid_above).any() else None,
               scour_window_t_over_T=[_f(float(t_rel[snaps_win].min())), _f(float(t_rel[snaps_win].max()))]
               if snaps_win.any() else None,
               definition=(f"snapshots with a bin holding more than {FALL_THROUGH_DIAMETERS:g} D of solid "
                           "(area over bin width) above its raw surface z_b: the surface fell through a loose "
                           "pocket and that bin reads bed as erosion (analysis.bed.solid_above_surface)"))
    if res["snapshots_in_scour_window"]:
        log.warning("bed surface fell through a loose pocket in the scour window in %d snapshot(s) (t/T %s), "
                    "%d of them in the final window of Zs,m: Zs there reads bed as erosion",
                    res["snapshots_in_scour_window"], res["scour_window_t_over_T"],
                    res["final_window_snapshots_in_scour_window"])
    return res


def analyze_sediment(sed, case, opts):
    T, H, L = case["T"], case["H"], 2 * math.pi / case["k"]
    an = SnapshotAnalyzer(sed, opts)
    g, D = an.grid, an.D
    t = sed.time
    n = t.size
    t_start = float(t[0])
    in_cycle = transport.trailing_periods(t, t[-1], opts["cycle_window_periods"], T)
    in_final = transport.trailing_periods(t, t[-1], opts["final_window_periods"], T)
    fig7_idx = sorted(set(np.round(np.linspace(0, n - 1, min(n, 5))).astype(int).tolist()))
    anim_idx = set(animation.last_cycle_indices(t, T, opts["animation_frames"]).tolist())
    last = np.flatnonzero(transport.trailing_periods(t, t[-1], 1, T))
    fig14_idx = sorted({int(last[np.argmin(np.abs(t[last] - (t[-1] - T + q * T / 6)))])
                        for q in range(1, 7)}) if last.size else [n - 1]
    x8, W = L / 8, opts["section_width_wavelengths"] * L
    n_ph = opts["phase_bins"]
    vgrid = transport.VelocityGrid(g.x0, g.x_edges[-1], g.z0, g.z0 + (g.nz * g.slab_height), 
                                   opts["grid_cell_diameters"] * D)
    prof_edges = g.z0 + D * np.arange(int((g.z_edges[-1] - g.z0) / D) + 1)
    prof_sum = np.zeros((prof_edges.size - 1, 6))
    prof_cnt = np.zeros((prof_edges.size - 1, 6))
    zb_raw = np.full((n, g.nx), np.nan)
    zb = np.full((n, g.nx), np.nan)
    solid_above = np.full((n, g.nx), np.nan)     # [D]; bed.solid_above_surface
    mode_counts = np.zeros((n, 4), np.int64)
    loads, load_phase = [], []
    keep = {}
    prog = Progress("bed/modes snapshot", n, float(t[-1]))
    for i in range(n):
        s = an.analyze(i)
        zb_raw[i], zb[i] = s.zb_raw, s.zb
        solid_above[i] = bed.solid_above_surface(g, s.phi, s.zb_raw) / D
        free = sed.fixed == 0
        if i == 0:
            floor_z = bed.floor_height(s.z[~free], sed.diameter[~free])
        mode_counts[i] = np.bincount(s.mode[free], minlength=4)[:4]
        if in_cycle[i]:
            loads.append(transport.mode_loads(s.x, s.u, sed.diameter, s.mode, sed.fixed, x8, W))
            load_phase.append(float(transport.phase_of(s.t, T)))
            vgrid.add(s.x, s.z, s.u, s.w, select=free)
            sel = free & (np.abs(s.x - x8) <= 0.5 * W)
            kph = min(int(transport.phase_of(s.t, T) * 6), 5)
            kk = np.digitize(s.z[sel], prof_edges) - 1
            ok = (kk >= 0) & (kk < prof_edges.size - 1)
            np.add.at(prof_sum[:, kph], kk[ok], s.u[sel][ok])
            np.add.at(prof_cnt[:, kph], kk[ok], 1)
        if i in fig7_idx or i in anim_idx or i in fig14_idx or i == n - 1:
            keep[i] = s
        prog(i, s.t, f"grains={s.x.size} moving={int(np.sum(s.mode[free] > 0))}")

    x_bins = g.x_centres
    erosion = zb[0][None, :] - zb
    x_end = float(np.nanmax(np.where(np.isfinite(zb[0]), x_bins, np.nan)))
    x_interior = x_end - max(END_MARGIN_WAVELENGTHS * L, 10 * D)
    w0, w1 = opts["scour_window"]
    x_lo, x_hi = w0 * L, min(w1 * L, x_interior)
    zs = np.empty(n)          # instantaneous profile
    xzs = np.empty(n)
    zs_pm = np.empty(n)       # profile averaged over the trailing final_window_periods
    xzs_pm = np.empty(n)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for i in range(n):
            zs[i], xzs[i] = bed.scour_depth_in_window(x_bins, erosion[i], x_lo, x_hi)
            sel = transport.trailing_periods(t, t[i], opts["final_window_periods"], T)
            zs_pm[i], xzs_pm[i] = bed.scour_depth_in_window(
                x_bins, zb[0] - np.nanmean(zb[sel], axis=0), x_lo, x_hi)
        zb_final = np.nanmean(zb[in_final], axis=0)
    erosion_final = zb[0] - zb_final
    zs_m, x_s_window = bed.scour_depth_in_window(x_bins, erosion_final, x_lo, x_hi)
    sd = bed.scour_and_deposition(x_bins, erosion_final, x_interior)
    first = bed.first_hole(x_bins, erosion_final, L, x_interior)    # REFERENCE X3
    flanks = bed.first_hole_flanks(x_bins, zb_final, first["scour_x"], L, x_interior, D)
    interior = (x_bins <= x_interior) & np.isfinite(zb_final)
    change = -erosion_final[interior]          # the pattern is that of the bed change
    pattern = dict(fit_period=None, fit_amplitude=None, fit_first_minimum_x=None,
                   fit_explained_variance=None, extrema_period=None, minima_x=[], reason=None)
    extent = float(x_bins[interior][-1] - x_bins[interior][0]) if interior.sum() > 1 else 0.0
    if interior.sum() < 8:
        pattern["reason"] = "fewer than 8 bed bins in the interior"
    elif np.nanstd(change) < 0.25 * D:
        pattern["reason"] = (f"bed change std {np.nanstd(change):.3g} m is below D/4: "
                             "no pattern has formed")
    else:
        lam, amp, xmin, ev = bed.pattern_period_fit(x_bins[interior], change, 0.2 * L,
                                                    min(1.5 * L, extent))
        lam = float(lam)
        prom = max(0.25 * (np.nanmax(change) - np.nanmin(change)), 0.5 * D)
        ext_period, minima = bed.extrema_spacing(x_bins[interior], change, prom)
        lam_lo, lam_hi = 0.2 * L, min(1.5 * L, extent)
        at_bound = math.isfinite(lam) and (lam <= 1.01 * lam_lo or lam >= 0.99 * lam_hi)
        pattern.update(fit_period=None if at_bound else _f(lam), fit_amplitude=_f(amp),
                       fit_first_minimum_x=None if at_bound else _f(xmin),
                       fit_explained_variance=_f(ev), extrema_period=_f(ext_period),
                       minima_x=[float(m) for m in minima])
        if not math.isfinite(lam):
            pattern["reason"] = (f"no wavelength to scan: the bed interior ({extent:.3g} m) is "
                                 f"shorter than 0.2 L = {lam_lo:.3g} m" if lam_hi <= lam_lo else
                                 "fewer than 8 finite bins of bed change to fit")
        elif at_bound:
            pattern["reason"] = (f"best-fitting wavelength {lam:.3g} m lies on the scan bound "
                                 f"[{lam_lo:.3g}, {lam_hi:.3g}] m: no dominant pattern period")
    # how deep the bed is under the scour window: the free grains over the floor at t = 0, and what
    # is left under the deepest point of the final profile (a bed shallower than a hole plus its
    # mobile layer cannot show that hole; docs/results.md § bed thickness)
    in_win = (x_bins >= x_lo) & (x_bins <= x_hi) & np.isfinite(zb[0])
    free_thickness = float(np.min(zb[0][in_win]) - floor_z) if in_win.any() else math.nan
    if math.isfinite(x_s_window):
        k_s = int(np.argmin(np.abs(x_bins - x_s_window)))
        floor_clearance = float(zb_final[k_s] - floor_z)
    else:
        floor_clearance = math.nan
    t_rel = (t - t_start) / T
    fit = bed.power_law_fit(t_rel, zs_pm / H, opts["fit_start_periods"])
    fit_inst = bed.power_law_fit(t_rel, zs / H, opts["fit_start_periods"])
    saturation = bed.saturation_fit(t_rel, zs_pm / H, opts["fit_start_periods"])
    cyc = np.asarray(loads) if loads else np.zeros((0, 4))
    ph = np.asarray(load_phase)
    kb = np.minimum((ph * n_ph).astype(int), n_ph - 1) if ph.size else np.zeros(0, int)
    load_bins = np.zeros((n_ph, 4))
    nsnap_bins = np.bincount(kb, minlength=n_ph) if ph.size else np.zeros(n_ph, int)
    for m in range(4):
        if ph.size:
            load_bins[:, m] = np.bincount(kb, weights=cyc[:, m], minlength=n_ph)
    with np.errstate(invalid="ignore", divide="ignore"):
        load_bins_mean = load_bins / np.maximum(nsnap_bins, 1)[:, None]
        ratio_bins = np.where(load_bins.sum(1) > 0, load_bins[:, transport.SUSPENDED] / load_bins.sum(1),
                              np.nan)
    total = float(cyc.sum()) if cyc.size else 0.0
    ratio_mean = float(cyc[:, transport.SUSPENDED].sum() / total) if total > 0 else math.nan
    stage = stage_diagnostics_ratio(sed, x8, W, float(t[-1] - opts["cycle_window_periods"] * T), T, n_ph)
    um, wm, cnt = vgrid.mean()
    with np.errstate(invalid="ignore", divide="ignore"):
        prof_u = np.where(prof_cnt > 0, prof_sum / np.maximum(prof_cnt, 1), np.nan)
    free = sed.fixed == 0
    nf = max(int(free.sum()), 1)
    return dict(
        analyzer=an, grid=g, D=D, t=t, t_rel=t_rel, x_bins=x_bins, zb=zb, zb_raw=zb_raw,
        zb_final=zb_final, erosion_final=erosion_final, zs=zs, x_zs=xzs, zs_m=zs_m, zs_pm=zs_pm,
        x_zs_pm=xzs_pm, fit_inst=fit_inst, saturation=saturation, scour_window_x=(x_lo, x_hi),
        zs_max_time=float(np.nanmax(zs_pm)) if np.isfinite(zs_pm).any() else math.nan,
        zs_reason=None if math.isfinite(zs_m) else (
            f"no bed bin in the scour window [{w0 * L:.3g}, {w1 * L:.3g}] m (bed bins reach x = "
            f"{float(np.nanmax(np.where(np.isfinite(zb[0]), x_bins, np.nan))):.3g} m)"),
        covers_window=bool(np.nanmax(np.where(np.isfinite(zb[0]), x_bins, np.nan)) >= 3 * L / 8),
        x_s_window=x_s_window, scour_deposition=sd, first_hole=first, first_hole_flanks=flanks,
        x_end=x_end, x_interior=x_interior, pattern=pattern, fit=fit, mode_counts=mode_counts,
        phase_centres=(np.arange(n_ph) + 0.5) / n_ph, load_bins=load_bins_mean, ratio_bins=ratio_bins,
        nsnap_bins=nsnap_bins, ratio_mean=ratio_mean, n_cycle_snapshots=int(in_cycle.sum()),
        n_final_snapshots=int(in_final.sum()), vgrid=vgrid, vg_u=um, vg_w=wm, vg_count=cnt,
        prof_edges=prof_edges, prof_u=prof_u, keep=keep, fig7_idx=fig7_idx, fig14_idx=fig14_idx,
        anim_idx=sorted(anim_idx), final_mode_fraction=(mode_counts[-1] / nf).tolist(),
        cycle_mode_fraction=(mode_counts[in_cycle].mean(0) / nf).tolist(), stage_ratio=stage,
        floor_z=floor_z, free_thickness=free_thickness, floor_clearance=floor_clearance,
        fall_through=_fall_through(solid_above, x_bins, (x_lo, x_hi), in_final, t_rel),
    )


def stage_diagnostics_ratio(sed, x_section, width, t_from, period, n_bins):
    """Suspended ratio from the sediment stage's flux(diag, section, mode), if the file has it."""
    ds = sed.ds
    need = ("flux", "section_x", "diag_time")
    if any(n not in ds.variables for n in need) or "mode_names" not in ds.ncattrs():
        return dict(reason="sediment file has no flux(diag, section, mode) diagnostics")
    sx = np.asarray(ds["section_x"][:], float)
    if sx.size == 0:
        return dict(reason="sediment file has no flux sections")
    i = int(np.argmin(np.abs(sx - x_section)))
    if abs(sx[i] - x_section) > 0.5 * width:
        return dict(reason=f"no flux section within {0.5 * width:.3g} m of L/8 = {x_section:.3g} m "
                           f"(sections at {sx.tolist()})")
    names = [n.strip() for n in str(ds.getncattr("mode_names")).split(",")]
    res = transport.flux_suspended_ratio(np.asarray(ds["diag_time"][:], float),
                                         np.ma.filled(ds["flux"][:, i, :], np.nan), names, t_from,
                                         period, n_bins)
    if res is None:
        return dict(reason=f"no 'suspended' mode in mode_names={names} or no diagnostics after "
                           f"t={t_from:.4g} s")
    return dict(section_x=float(sx[i]), mode_names=names,
                mode_definition=str(ds.getncattr("mode_definition")) if "mode_definition" in ds.ncattrs()
                else None, suspended_ratio=res[0], phase=res[1].tolist(), ratio_by_phase=res[2].tolist())


# --------------------------------------------------------------------------------------------
# fluid
# --------------------------------------------------------------------------------------------
def analyze_fluid(fluid, case, opts):
    T, H, h, k = case["T"], case["H"], case["h"], case["k"]
    L = 2 * math.pi / k
    s = fluid.summary
    res = dict(reason=None)
    window = streaming.whole_period_window(float(fluid.time[0]), float(fluid.time[-1]), T,
                                           s["converged_t0"], s["converged_t1"])
    res["window"] = window
    thr = opts["fluid_fraction_threshold"]
    if window is None and not fluid.has_cycle:
        res["reason"] = (f"fluid file covers less than one whole period inside the converged window "
                         f"[{s['converged_t0']}, {s['converged_t1']}] s and has no u_cycle")
        return res
    if window is None:
        log.info("fluid: less than one period of frames; streaming from the stored cycle u_cycle")
        res["streaming_source"] = "u_cycle"
        mean_u, wet = streaming.cycle_mean(fluid, "u_cycle", thr)
        mean_w, _ = streaming.cycle_mean(fluid, "w_cycle", thr)
    else:
        a, b, nper = window
        log.info("fluid: period-averaging %d period(s) over [%.4g, %.4g] s", nper, a, b)
        res["streaming_source"] = "frames"
        mean_u, wet = streaming.period_mean(fluid, "u", a, b, thr)
        mean_w, _ = streaming.period_mean(fluid, "w", a, b, thr)
    u_nb, z_used = streaming.near_bed_profile(fluid.z, mean_u, opts["near_bed_height"])
    cmp = streaming.compare_with_longuet_higgins(fluid.x, u_nb, H, T, h)
    res.update(mean_u=mean_u, mean_w=mean_w, wet=wet, u_nb=u_nb, z_used=z_used, comparison=cmp,
               u_lh=wave_theory.longuet_higgins_streaming(fluid.x, H, T, h, k))
    if window is None:
        res["fig4"] = None
        res["fig4_reason"] = "no whole period of frames in the converged window (Fig. 4 needs a record)"
        return res
    # Fig. 4: a point record
    x0 = opts["fig4_x_over_L"] * L
    z0 = opts["fig4_height"]
    if fluid.z[0] <= z0 <= fluid.z[-1] and fluid.x[0] <= x0 <= fluid.x[-1]:
        u_pt, wet_pt, x_used = streaming.point_series(fluid, "u", x0, z0)
        sel = transport.trailing_periods(fluid.time, b, (b - a) / T, T)
        amp, psi, mean = streaming.fit_sinusoid(fluid.time[sel], u_pt[sel], T)
        th_amp = H * (2 * math.pi / T) * math.cosh(k * z0) / math.sinh(k * h) * abs(math.sin(k * x_used))
        res["fig4"] = dict(t=fluid.time, u=u_pt, x=x_used, z=z0, fit_amplitude=amp, fit_phase=psi,
                           theory_amplitude=th_amp, amplitude_ratio=amp / th_amp if th_amp > 0 else math.nan,
                           min_fluid_fraction=float(np.min(wet_pt)))
    else:
        res["fig4"] = None
        res["fig4_reason"] = f"point x={x0:.3g} m, z={z0:.3g} m outside the fluid grid"
    # near-bed cycle at L/8 (Fig. 16 top) and columns for Fig. 13
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        c16 = streaming.column_cycle(fluid, "u", L / 8, T, window, opts["phase_bins"])
        c13 = streaming.column_cycle(fluid, "u", L / 8, T, window, 6)
    if c16 is not None and fluid.x[0] <= L / 8 <= fluid.x[-1]:
        i_col = int(np.argmin(np.abs(fluid.x - L / 8)))
        rows = np.flatnonzero(wet[:, i_col])
        if rows.size:
            res["cycle_L8"] = dict(phase=c16[0], u=c16[1][rows[0]], z=float(fluid.z[rows[0]]), x=c16[2])
        res["cycle13"] = dict(phase=c13[0], u=c13[1], x=c13[2])
    return res


# --------------------------------------------------------------------------------------------
# orchestration
# --------------------------------------------------------------------------------------------
# everything `case` writes into its output directory (check_out_dir)
OUTPUT_NAMES = frozenset({"metrics.json", "figures", "bed_profile.csv", "scour_time.csv",
                          "suspended_cycle.csv", "modes.csv", "sediment_velocity_grid.csv",
                          "streaming.csv", "fluid_cycle_L8.csv"})


def reference_checks(sr, fr, L):
    """The targets a record is judged by, {name: True | False | None (not measurable)}; reported in
    metrics["checks"], never asserted. ``sr`` is the bed summary, ``fr`` the fluid results (either
    may be None), L the wavelength.

    * X2 (REFERENCE): Zs,m within ±30 % of Xie's measured depth;
    * X3 (REFERENCE, and goal 7's "deepest scour between L/8 and 3L/8"): the first hole, the
      deepest scour in front of the wall (bed.first_hole), lies in [L/8, 3L/8]; None where the
      bed does not cover that window;
    * X4 (REFERENCE): the pattern period within L/2 ± 15 %;
    * issue 5, goal 7: Zs,m within ±15 % of measured, and the pattern period within L/2 ± 10 %;
    * bed_deep_enough_for_measured_Zs_m (no target; whether the bed could show the measured depth
      at all): the free thickness in the scour window ≥ measured Zs,m + floor_margin_diameters D;
    * S1 (REFERENCE): near-bed streaming toward the antinodes, and within a factor 2 of
      Longuet-Higgins."""
    ck = {}
    if sr is not None:
        xs_ = sr["first_hole_x"]
        ck["X3_deepest_scour_in_L8_3L8"] = (None if xs_ is None or not sr["bed_covers_L8_to_3L8"]
                                             else bool(L / 8 <= xs_ <= 3 * L / 8))
        pp = sr["pattern_period_over_L"]
        ck["X4_pattern_period_L2_pm15pct"] = None if pp is None else bool(abs(pp / 0.5 - 1) <= 0.15)
        ck["issue5_pattern_period_L2_pm10pct"] = None if pp is None else bool(abs(pp / 0.5 - 1) <= 0.10)
        err = sr["relative_error_vs_measured"]
        if err is not None:
            ck["X2_Zs_m_within_30pct_of_measured"] = bool(abs(err) <= 0.30)
            ck["issue5_Zs_m_within_15pct_of_measured"] = bool(abs(err) <= 0.15)
        if sr["free_thickness_needed_for_measured"] is not None and sr["free_thickness_in_scour_window"] is not None:
            ck["bed_deep_enough_for_measured_Zs_m"] = bool(
                sr["free_thickness_in_scour_window"] >= sr["free_thickness_needed_for_measured"])
    if fr is not None and fr.get("streaming_ratio") is not None:
        ck["S1_streaming_toward_antinodes"] = bool(fr["streaming_ratio"] > 0)
        ck["S1_streaming_within_factor_2"] = bool(0.5 <= fr["streaming_ratio"] <= 2.0)
    return ck


def check_out_dir(out_dir, inputs):
    """Refuse an output directory the analysis must not replace, before any work.

    ``run_case`` writes into ``<out_dir>.part`` and then replaces ``out_dir`` with it, so an existing
    ``out_dir`` (and ``.part``) is deleted: allowed only where it holds nothing but what the
    analysis writes (:data:`OUTPUT_NAMES`: an earlier output, or what Snakemake left of one after
    removing the declared outputs) and none of the inputs. A path without a name ('.', '/') is
    refused.
    """
    out_dir = Path(out_dir)
    if out_dir.name in ("", ".", "..") or out_dir.resolve() == Path(out_dir.resolve().anchor):
        raise AnalysisInputError(f"--out-dir {str(out_dir)!r}: give a directory by name (the analysis "
                                 "replaces it as a whole), not '.', '..' or '/'")
    res = out_dir.resolve()
    part = res.with_name(res.name + ".part")
    for d in (res, part):
        for p in inputs:
            if p is not None and (d == Path(p).resolve() or d in Path(p).resolve().parents):
                raise AnalysisInputError(f"--out-dir {out_dir}: input {p} lies in {d}, which the "
                                         "analysis replaces; write the analysis elsewhere")
    if out_dir.exists():
        foreign = (sorted(p.name for p in out_dir.iterdir() if p.name not in OUTPUT_NAMES)
                   if out_dir.is_dir() else [out_dir.name])
        if foreign:
            raise AnalysisInputError(f"--out-dir {out_dir}: exists and holds {foreign[:5]}, which the "
                                     "analysis does not write; it would replace the directory: remove "
                                     "it or give another path")


def run_case(out_dir, case, options=None, fluid_path=None, sediment_path=None, bed_path=None):
    """Validate all inputs, analyse, write everything to ``out_dir`` (atomically). Returns metrics."""
    case = parse_case(case)
    opts = parse_options(options)
    if fluid_path is None and sediment_path is None:
        raise AnalysisInputError("case: no input; give a fluid file (--fluid) and/or a sediment file "
                                 "(--sediment)")
    check_out_dir(out_dir, (fluid_path, sediment_path, bed_path))
    fluid = open_fluid(fluid_path, case) if fluid_path else None
    sed = None
    try:
        sed = open_sediment(sediment_path, case) if sediment_path else None
        bed_attrs = check_bed(bed_path) if bed_path else None
        if bed_attrs is not None and sed is not None:
            a, b = float(bed_attrs["grain_diameter"]), sed.grain_diameter
            if abs(a - b) > 1e-6 * b:
                raise AnalysisInputError(f"bed file {bed_path}: grain_diameter={a} but the sediment file "
                                         f"{sediment_path} has grain_diameter={b} (not its bed)")
        out_dir = Path(out_dir)
        tmp = out_dir.with_name(out_dir.name + ".part")
        if tmp.exists():
            shutil.rmtree(tmp)
        (tmp / "figures").mkdir(parents=True)
        try:
            metrics = _analyze_and_write(tmp, out_dir, case, opts, fluid, sed, fluid_path,
                                         sediment_path, bed_path, bed_attrs)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        if out_dir.exists():
            shutil.rmtree(out_dir)
        tmp.replace(out_dir)
        return metrics
    finally:
        if fluid is not None:
            fluid.close()
        if sed is not None:
            sed.close()


def _analyze_and_write(tmp, out_dir, case, opts, fluid, sed, fluid_path, sediment_path, bed_path,
                       bed_attrs):
    T, H, h = case["T"], case["H"], case["h"]
    L = 2 * math.pi / case["k"]
    wave = wave_summary(case)
    run = case["name"] + (f"/{Path(sediment_path).stem}" if sediment_path else "")
    metrics = dict(case=case["name"], run=run, wave=wave, case_input=case, options=opts, inputs={},
                   figures={}, not_drawn={}, files={}, checks={})
    for role, p in (("fluid", fluid_path), ("sediment", sediment_path), ("bed", bed_path)):
        if p:
            metrics["inputs"][role] = provenance_of(p)
    figdir = tmp / "figures"
    rel = lambda paths: [str(Path(p).relative_to(tmp)) for p in paths]  # noqa: E731
    draw = opts["figures"]
    figures.set_formats(opts["figure_formats"])

    def drawn(key, paths):
        metrics["figures"][key] = rel(paths)

    S = sr = fr = None
    F = {}
    if sed is not None:
        S = analyze_sediment(sed, case, opts)
        D = S["D"]
        sd = S["scour_deposition"]
        meas = case.get("measured_Zs_m")
        fit = S["fit"]
        clock = _f(float(sed.attrs["bed_clock_factor"])) if "bed_clock_factor" in sed.attrs else None
        sr = dict(
            grain_diameter=D, n_snapshots=int(S["t"].size), t_start=float(S["t"][0]),
            t_end=float(S["t"][-1]), duration_periods=float(S["t_rel"][-1]),
            Zs_m=_f(S["zs_m"]), Zs_m_over_H=_f(S["zs_m"] / H), Zs_reason=S["zs_reason"],
            bed_covers_L8_to_3L8=S["covers_window"],
            Zs_m_definition=(f"max erosion in [{S['scour_window_x'][0]:.4g}, {S['scour_window_x'][1]:.4g}] m "
                             f"(= [{opts['scour_window'][0]}L, {opts['scour_window'][1]}L] within the bed "
                             f"interior) of the bed profile averaged over the last "
                             f"{opts['final_window_periods']} period(s) ({S['n_final_snapshots']} snapshots)"),
            Zs_max_over_time=_f(S["zs_max_time"]),
            Zs_instantaneous_final=_f(S["zs"][-1]),
            x_Zs_final=_f(S["x_s_window"]), x_Zs_final_over_L=_f(S["x_s_window"] / L),
            deepest_scour=_f(sd["scour_depth"]), deepest_scour_x=_f(sd["scour_x"]),
            deepest_scour_x_over_L=_f(sd["scour_x"] / L), deposition_height=_f(sd["deposition_height"]),
            deposition_x=_f(sd["deposition_x"]), deposition_x_over_L=_f(sd["deposition_x"] / L),
            first_hole_depth=_f(S["first_hole"]["scour_depth"]),
            first_hole_x=_f(S["first_hole"]["scour_x"]),
            first_hole_x_over_L=_f(S["first_hole"]["scour_x"] / L),
            first_hole_definition="deepest erosion of the final profile in x <= min(L/2, bed interior)",
            first_hole_flanks=S["first_hole_flanks"],
            first_hole_flanks_definition=(
                "per side (wall: x >= 0; sea: up to the first hole's x + 3L/8 within the bed interior) "
                "of the final profile: crest = highest z_b, crest_height above the hole, mean = slope "
                "over the middle 80 % of crest_height (its 10 % and 90 % crossings going out from the "
                "hole), steepest = largest |slope| of a least-squares line over "
                f"{bed.FLANK_FIT_DIAMETERS:g} D along the flank (tan of the angle; the DEM's still heap "
                "stands at 0.29-0.38, tests/test_dem_heap.py)"),
            bed_interior_x_max=_f(S["x_interior"]),
            pattern=S["pattern"],
            pattern_period_over_L=_f(S["pattern"]["fit_period"] / L) if S["pattern"]["fit_period"] else None,
            power_law=fit, power_law_instantaneous=S["fit_inst"],
            power_law_definition=("Zs/H = a ((t - t_start)/T)^b, least squares in log-log, on the "
                                  "period-averaged Zs(t); _instantaneous: on the per-snapshot Zs(t)"),
            saturation=S["saturation"],
            S_eq=_f(S["saturation"]["s_eq"] * H) if (S["saturation"] or {}).get("s_eq") else None,
            saturation_definition=("Zs/H = s_eq (1 - exp(-(t - t_start)/(tau T))) on the "
                                   "period-averaged Zs(t) (REFERENCE §3 time development); S_eq = "
                                   "s_eq H only when identified (tau <= half the fitted record)"),
            relative_error_vs_measured=_f(S["zs_m"] / meas - 1) if meas and math.isfinite(S["zs_m"]) else None,
            relative_error_vs_xie_formula=_f(S["zs_m"] / wave["xie_formula_Zs_m"] - 1),
            floor_z=_f(S["floor_z"]), free_thickness_in_scour_window=_f(S["free_thickness"]),
            floor_clearance_final=_f(S["floor_clearance"]),
            floor_clearance_final_diameters=_f(S["floor_clearance"] / D),
            floor_definition=("floor_z: top of the fixed bottom row; free_thickness: least initial z_b "
                              "minus floor_z in the scour window; floor_clearance_final: final z_b minus "
                              "floor_z at the Zs,m point"),
            free_thickness_needed_for_measured=_f(meas + opts["floor_margin_diameters"] * D) if meas else None,
            surface_fall_through=S["fall_through"],
            bed_clock_factor=clock,
            T_s_lab_periods=_f(S["saturation"]["tau"] * clock)
            if clock and (S["saturation"] or {}).get("tau") else None,
            bed_clock_definition=("bed_clock_factor: lab wave periods per model period of bed-load work, "
                                  "sqrt(g'/g) (D_m/D_l)^1.5 from the sediment file (the representative grain "
                                  "moves D_m/D_l times the lab flux per width at the lab's Shields number; "
                                  "sediment_stage/similarity.py); T_s_lab_periods = tau x bed_clock_factor, "
                                  "when tau is identified. None without a lab grain (shields_scaling off) or "
                                  "in a file older than the attribute"),
        )
        tr = dict(
            # the DEM's random walk of the fluid velocity (sediment_stage kernels.dispersion_update);
            # a file older than the attribute was made without it
            turbulent_dispersion=str(sed.attrs.get("turbulent_dispersion", "none")),
            suspended_ratio_cycle_mean=_f(S["ratio_mean"]),
            suspended_ratio_reason=None if math.isfinite(S["ratio_mean"]) else
            "no free grain moved in the window around L/8 during the cycle window",
            section_x=L / 8,
            section_width=opts["section_width_wavelengths"] * L,
            n_cycle_snapshots=S["n_cycle_snapshots"],
            stage_diagnostics=S["stage_ratio"],
            mode_names=list(transport.MODE_NAMES), final_mode_fraction=S["final_mode_fraction"],
            cycle_mode_fraction=S["cycle_mode_fraction"],
            max_period_averaged_sediment_speed=_f(np.nanmax(np.hypot(S["vg_u"], S["vg_w"])))
            if np.isfinite(S["vg_u"]).any() else None,
        )
        metrics["bed"] = sr
        metrics["transport"] = tr
        xs = S["x_bins"]
        write_csv(tmp / "bed_profile.csv", ["x", "x_over_L", "zb_initial", "zb_final", "erosion_final"],
                  [(float(a), float(a / L), float(b), float(c), float(d)) for a, b, c, d in
                   zip(xs, S["zb"][0], S["zb_final"], S["erosion_final"])])
        write_csv(tmp / "scour_time.csv", ["t", "t_over_T", "Zs", "Zs_over_H", "x_Zs", "Zs_period_mean",
                                           "Zs_period_mean_over_H", "x_Zs_period_mean"],
                  [(float(a), float(b), float(c), float(c / H), float(d), float(e), float(e / H), float(f))
                   for a, b, c, d, e, f in zip(S["t"], S["t_rel"], S["zs"], S["x_zs"], S["zs_pm"],
                                               S["x_zs_pm"])])
        write_csv(tmp / "suspended_cycle.csv",
                  ["phase", *[f"load_{m}" for m in transport.MODE_NAMES], "suspended_ratio", "n_snapshots"],
                  [(float(p), *map(float, lb), float(r), int(c)) for p, lb, r, c in
                   zip(S["phase_centres"], S["load_bins"], S["ratio_bins"], S["nsnap_bins"])])
        write_csv(tmp / "modes.csv", ["t", *transport.MODE_NAMES],
                  [(float(a), *map(int, b)) for a, b in zip(S["t"], S["mode_counts"])])
        vg = S["vgrid"]
        write_csv(tmp / "sediment_velocity_grid.csv", ["x", "z", "u_mean", "w_mean", "samples"],
                  [(float(vg.x[i]), float(vg.z[j]), float(S["vg_u"][j, i]), float(S["vg_w"][j, i]),
                    int(S["vg_count"][j, i])) for j in range(vg.nz) for i in range(vg.nx)
                   if S["vg_count"][j, i] > 0])
    if fluid is not None:
        F = analyze_fluid(fluid, case, opts)
        fr = dict(reason=F["reason"], source=fluid.summary["source"],
                  # a near-bed closure (fluid_stage/streaming_closure.py) puts the streaming
                  # into the file: S1 then checks the closure, not the fluid solver
                  streaming_closure=(fluid.ds.getncattr("streaming_closure")
                                     if "streaming_closure" in fluid.ds.ncattrs() else "none"),
                  streaming_closure_params=(json.loads(fluid.ds.getncattr("streaming_closure_params"))
                                            if "streaming_closure_params" in fluid.ds.ncattrs()
                                            else None))
        if F["reason"] is None:
            a, b, nper = F["window"] if F["window"] is not None else (None, None, 0)
            cmp = F["comparison"]
            fr.update(window=[a, b], periods=nper, streaming_source=F["streaming_source"],
                      longuet_higgins=cmp,
                      streaming_ratio=_f(cmp.get("ratio")),
                      direction_agreement=_f(cmp.get("direction_agreement")))
            if F.get("fig4"):
                f4 = F["fig4"]
                fr["fig4_point"] = dict(x=f4["x"], z=f4["z"], amplitude_ratio=_f(f4["amplitude_ratio"]),
                                        theory_amplitude=f4["theory_amplitude"],
                                        min_fluid_fraction=f4["min_fluid_fraction"])
            write_csv(tmp / "streaming.csv", ["x", "x_over_L", "u_near_bed", "z_near_bed", "u_longuet_higgins"],
                      [(float(x), float(x / L), float(u), float(z), float(lh)) for x, u, z, lh in
                       zip(fluid.x, F["u_nb"], F["z_used"], F["u_lh"])])
            if F.get("cycle_L8"):
                c = F["cycle_L8"]
                fr["near_bed_u_L8_amplitude"] = _f(np.nanmax(np.abs(c["u"])))
                write_csv(tmp / "fluid_cycle_L8.csv", ["phase", "u_near_bed"],
                          [(float(p), float(u)) for p, u in zip(c["phase"], c["u"])])
        metrics["fluid"] = fr

    # ---- checks against REFERENCE targets and issue 5's goal 7 (reported, never asserted here)
    metrics["checks"].update(reference_checks(sr, fr, L))

    # ---- figures
    nd = metrics["not_drawn"]
    no_sed = "no sediment file given"
    no_fluid = "no fluid file given" if fluid is None else (fr or {}).get("reason")
    nd["fig06"] = ("bed flux vs Shields stress needs the unidirectional-flow DEM runs (paper §3.4); draw it "
                   "with `python -m analysis bedflux`")
    if draw:
        if fluid is not None and fr.get("reason") is None and F.get("fig4"):
            f4 = F["fig4"]
            drawn("fig04", figures.fig04_orbital_velocity(f4["t"], f4["u"], T, H, f4["theory_amplitude"],
                                                          f4["fit_phase"], f4["x"], f4["z"],
                                                          figdir / "fig04"))
        else:
            nd["fig04"] = no_fluid or F.get("fig4_reason")
        if S is not None:
            g = S["grid"]
            snaps7 = [dict(t_over_T=float(S["t_rel"][i]), x=S["keep"][i].x, z=S["keep"][i].z,
                           x_bins=g.x_centres, zb=S["zb"][i]) for i in S["fig7_idx"]]
            drawn("fig07", figures.fig07_pattern(snaps7, L, figdir / "fig07", case["name"]))
            mp = case.get("measured_profile")
            drawn("fig08", figures.fig08_profiles([dict(
                name=case["name"], x_over_L=S["x_bins"] / L, zb_over_H=(S["zb_final"] - S["zb"][0]) / H,
                measured_x_over_L=np.asarray(mp["x"]) / L if mp else None,
                measured_z_over_H=np.asarray(mp["z"]) / H if mp else None)], figdir / "fig08"))
            drawn("fig09", figures.fig09_max_scour([dict(
                name=case["name"], h_over_L=h / L, zs_m_over_H=S["zs_m"] / H,
                measured_over_H=(case["measured_Zs_m"] / H) if case.get("measured_Zs_m") is not None
                else None)], figdir / "fig09"))
            drawn("fig10", figures.fig10_scour_development([dict(
                name=case["name"], t_over_T=S["t_rel"], zs_over_H=S["zs_pm"] / H, fit=S["fit"],
                zs_inst_over_H=S["zs"] / H, saturation=S["saturation"])],
                figdir / "fig10"))
            last = S["keep"][S["t"].size - 1]
            win = (opts["scour_window"][0] * L, opts["scour_window"][1] * L)
            drawn("fig11", figures.fig11_modes(last.x, last.z, last.mode, g.x_centres, last.zb, L, S["D"],
                                               figdir / "fig11", win))
            drawn("fig12", figures.fig12_sediment_circulation(S["vgrid"].x, S["vgrid"].z, S["vg_u"],
                                                              S["vg_w"], S["vg_count"], L, S["D"],
                                                              figdir / "fig12", win))
            snaps14 = []
            for i in S["fig14_idx"]:
                s = S["keep"][i]
                # the deposited layer: resting free grains within 4 D of the bed surface
                m = ((s.mode == transport.DEPOSITED) & (sed.fixed == 0) & (s.x >= win[0]) & (s.x <= win[1])
                     & (s.zeta > -4.0))
                snaps14.append(dict(phase=float(transport.phase_of(s.t, T)), x=s.x[m], z=s.z[m], u=s.u[m]))
            snaps14.sort(key=lambda d: d["phase"])
            drawn("fig14", figures.fig14_deposited_velocity(snaps14, L, S["D"], figdir / "fig14"))
        else:
            for k in ("fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig14"):
                nd[k] = no_sed
        have_f = fluid is not None and fr.get("reason") is None
        if S is not None or (have_f and F.get("cycle13")):
            D = S["D"] if S is not None else 0.004   # no grains: heights in units of the paper's 4 mm
            zc_sed = 0.5 * (S["prof_edges"][1:] + S["prof_edges"][:-1]) / D if S is not None else None
            c13 = F.get("cycle13") if have_f else None
            drawn("fig13", figures.fig13_velocity_cycle(
                np.arange(6) / 6 + 1 / 12, zc_sed, S["prof_u"] if S is not None else None,
                fluid.z / D if c13 else None, c13["u"] if c13 else None, L / 8, figdir / "fig13"))
        else:
            nd["fig13"] = "neither sediment nor usable fluid data"
        if have_f or S is not None:
            drawn("fig15", figures.fig15_streaming_and_bed([dict(
                name=case["name"], x_over_L=fluid.x / L if have_f else None,
                u_nb=F["u_nb"] if have_f else None, u_lh=F["u_lh"] if have_f else None,
                bed_x_over_L=S["x_bins"] / L if S is not None else None,
                zb_over_H=(S["zb_final"] - S["zb"][0]) / H if S is not None else None)],
                figdir / "fig15"))
            if have_f:
                drawn("fig15b", figures.fig15b_streaming_field(fluid.x, fluid.z, F["mean_u"], F["mean_w"], L, H,
                                                               figdir / "fig15b_streaming_field",
                                                               case["name"]))
            c = F.get("cycle_L8") if have_f else None
            drawn("fig16", figures.fig16_orbital_and_suspended([dict(
                name=case["name"], phase_u=c["phase"] if c else None, u=c["u"] if c else None,
                phase_r=S["phase_centres"] if S is not None else None,
                ratio=S["ratio_bins"] if S is not None else None)], figdir / "fig16"))
            if not have_f:
                metrics["figures_partial"] = {"fig15": "no streaming (top)", "fig16": "no orbital velocity (top)"}
            elif S is None:
                metrics["figures_partial"] = {"fig15": "no bed (bottom)", "fig16": "no suspended ratio (bottom)"}
        else:
            nd["fig15"] = nd["fig16"] = "no data"
        if S is not None and opts["animation"]:
            frames = [dict(t=S["keep"][i].t, x=S["keep"][i].x, z=S["keep"][i].z, mode=S["keep"][i].mode,
                           x_bins=S["grid"].x_centres, zb=S["keep"][i].zb) for i in S["anim_idx"]]
            p = animation.write_cycle_gif(frames, L, T, figdir / "cycle.gif", case["name"])
            metrics["figures"]["animation"] = rel([p])
        elif opts["animation"]:
            nd["animation"] = no_sed
    else:
        metrics["figures_disabled"] = True
    for f in sorted(tmp.glob("*.csv")):
        metrics["files"][f.stem] = f.name
    with open(tmp / "metrics.json", "w") as fh:
        json.dump(clean_json(metrics), fh, indent=1, allow_nan=False)
    log.info("case %s: Zs,m=%s, streaming ratio=%s, suspended ratio=%s -> %s", case["name"],
             (sr or {}).get("Zs_m"), (fr or {}).get("streaming_ratio"),
             (metrics.get("transport") or {}).get("suspended_ratio_cycle_mean"), out_dir)
    return metrics


def clean_json(o):
    """Plain-JSON copy: numpy → Python, NaN/inf → None, paths → str."""
    if isinstance(o, dict):
        return {str(k): clean_json(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [clean_json(v) for v in o]
    if isinstance(o, np.ndarray):
        return [clean_json(v) for v in o.tolist()]
    if isinstance(o, np.generic):
        o = o.item()
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, Path):
        return str(o)
    return o
