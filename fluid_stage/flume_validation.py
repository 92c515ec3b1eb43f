"""Standing-wave validation of a flume field file (issue 4; REFERENCE W3-W6, S1).

Everything is computed from the file alone (the analysis never needs the solver):

* ``wall_range_per_period``: crest-to-trough range of the gauge nearest the wall in each whole
  period of ``eta_history`` over 2H |cos k x_g| (W4: 1 +- 0.10 for xie1, +- 0.15 for the
  nonlinear xie2-xie4, :func:`wall_range_tolerance`; recorded as ``W4_tolerance``);
* ``steadiness``: over the converged periods, (max - min)/mean of the per-period wall range
  (< 0.10 over >= 5 consecutive periods); ``steady_tail_*``: the longest run of consecutive
  periods ending with the last one that meets that bound, and W4 over it;
* ``first_node``: minimum of the envelope H(x) = max - min of eta over the converged window,
  refined by a parabola through the three gauges around it (W3: L/4 +- 0.05 L);
* ``reflection``: :func:`wave_theory.incident_reflected_split` on the gauges within one
  wavelength of the wall over the converged window (W6: K_r >= 0.9), plus the same split in
  sliding windows of half a wavelength of gauges: the incident height H_i(x) along the flume,
  i.e. the wave-height decay (fitted exponential decay rate per wavelength);
* ``node_velocity``: first-harmonic amplitude of u at the grid column nearest L/4 at z = 0.1 h
  against linear theory H w cosh(kz)/sinh(kh) (W5: +- 15 %);
* ``streaming``: period-mean u of the three lowest grid rows wet at every phase
  (``fluid_fraction_cycle`` > 0.5 over 2 h_sph <= x <= L/2; mean over ``u_cycle``), its sign
  against the Longuet-Higgins edge drift -(3/8) H^2 w k / sinh^2(kh) sin 2kx (toward the
  antinodes, S1) and the least-squares amplitude ratio to it (goal within a factor 2), over
  0..L/2 and separately over the wall cell 0..L/4 and the next cell L/4..L/2.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import sys
from pathlib import Path

import numpy as np

from field_contract import check_field_file
from fluid_stage import wave_theory as wt

log = logging.getLogger("fluid_stage.flume")

TOLERANCES = dict(wall_range_rel=0.10, node_position_in_L=0.05, node_velocity_rel=0.15,
                  steadiness_rel=0.10, steady_periods_min=5, reflection_min=0.90,
                  streaming_factor=2.0)

# W4 per case, REFERENCE §9 W4: "SPH: +-10 % (+-15 % for cases 2-4, nonlinear)"; the Stokes-2
# bound-harmonic ratio a2/a1 is 0.105 / 0.181 / 0.164 / 0.225 (REFERENCE §1). Keyed by the
# case name and by the REFERENCE §1 table's (T [s], H [m], h [m]) of Xie tests 1-4.
W4_CASE_TOLERANCES = {"xie1": 0.10, "xie2": 0.15, "xie3": 0.15, "xie4": 0.15}
_W4_REFERENCE_CASES = {(1.17, 0.050, 0.30): "xie1", (1.32, 0.075, 0.30): "xie2",
                       (1.53, 0.055, 0.30): "xie3", (1.86, 0.055, 0.30): "xie4"}


def wall_range_tolerance(case, T, H, h):
    """W4 relative tolerance and where it came from: the case name when it is one of
    REFERENCE's Xie cases, else the REFERENCE case whose (T, H, h) match to 1e-6 relative,
    else the linear-case value ``TOLERANCES["wall_range_rel"]`` (the stricter one)."""
    name = str(case or "")
    if name in W4_CASE_TOLERANCES:
        return W4_CASE_TOLERANCES[name], f"case name {name}"
    for (Tr, Hr, hr), ref in _W4_REFERENCE_CASES.items():
        if all(math.isclose(a, b, rel_tol=1e-6) for a, b in ((T, Tr), (H, Hr), (h, hr))):
            return W4_CASE_TOLERANCES[ref], f"T, H, h of REFERENCE {ref}"
    return TOLERANCES["wall_range_rel"], "default (not a REFERENCE case)"


def read_field(path):
    import netCDF4
    with netCDF4.Dataset(path) as ds:
        d = {k: np.asarray(ds[k][:], dtype=float) for k in
             ("time", "x", "z", "gauge_x") if k in ds.variables}
        d["attrs"] = {k: ds.getncattr(k) for k in ds.ncattrs()}
        for k in ("history_time", "eta_history", "paddle_xi", "eta", "probe_x", "probe_z",
                  "probe_u", "probe_w"):
            if k in ds.variables:
                d[k] = np.ma.filled(ds[k][:].astype(float), np.nan)
        d["u"] = np.ma.filled(ds["u"][:].astype(float), np.nan)
        d["fluid_fraction_mean"] = np.ma.filled(ds["fluid_fraction"][:].astype(float),
                                                np.nan).mean(axis=0)
        if "u_cycle" in ds.variables:
            d["u_cycle"] = np.ma.filled(ds["u_cycle"][:].astype(float), np.nan)
            d["fluid_fraction_cycle"] = np.ma.filled(ds["fluid_fraction_cycle"][:].astype(float),
                                                     np.nan)
    return d


def per_period_ranges(t, eta, T):
    """Range max - min of eta (n_time, ...) over each whole period [nT, (n+1)T)."""
    n_per = int(math.floor(t[-1] / T + 1e-9))
    out = []
    for n in range(n_per):
        sel = (t >= n * T - 1e-9) & (t < (n + 1) * T - 1e-9)
        if np.count_nonzero(sel) < 4:
            continue
        e = eta[sel]
        out.append(np.nanmax(e, axis=0) - np.nanmin(e, axis=0))
    return np.array(out)


def first_harmonic(t, y, omega, axis=0):
    """Complex amplitude (2/N) sum y e^{-i w t} over whole periods (|.| = amplitude)."""
    ph = np.exp(-1j * omega * t)
    return 2.0 / t.size * np.tensordot(ph, y, axes=([0], [axis]))


def envelope_node(gauge_x, env, L):
    """x of the envelope minimum between 0.1 L and 0.45 L (parabolic refinement)."""
    sel = np.flatnonzero((gauge_x > 0.1 * L) & (gauge_x < 0.45 * L))
    if sel.size < 3:
        return float("nan")
    i = sel[np.argmin(env[sel])]
    if i - 1 < 0 or i + 1 >= env.size:
        return float(gauge_x[i])
    x0, x1, x2 = gauge_x[i - 1:i + 2]
    y0, y1, y2 = env[i - 1:i + 2]
    den = (x0 - x1) * (x0 - x2) * (x1 - x2)
    a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
    b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den
    if a <= 0:
        return float(x1)
    return float(-b / (2 * a))


def analyse(path, figure=None, partial=False) -> dict:
    """All the numbers of the module docstring for one field file, with pass/fail.

    ``partial=True`` reads a copy of a run's ``.part`` file (interim numbers of a run still
    going): no contract check, the converged window ends at the last whole period recorded,
    and the streaming (which needs the cycle) is computed from the stored frames."""
    summary = {} if partial else check_field_file(path, require_cycle=True)
    d = read_field(path)
    A = d["attrs"]
    T, H, h, L, k = (float(A[n]) for n in ("wave_T", "wave_H", "wave_h", "wave_L", "wave_k"))
    omega = 2 * math.pi / T
    t0, t1 = float(A["converged_t0"]), float(A["converged_t1"])
    if partial:
        if d.get("history_time") is None or d["history_time"].size == 0:
            raise ValueError(f"{path}: no gauge record synced to the file yet")
        t_last = float(d["history_time"][-1])
        t1 = t0 + T * math.floor((t_last - t0) / T + 1e-9)
        if t1 <= t0:
            raise ValueError(f"{path}: no whole stored period yet (t = {t_last:.3g} s)")
        if "u_cycle" not in d:       # period mean of the stored frames instead of the cycle
            tt = d["time"]
            sel = (tt >= t0 - 1e-9) & (tt < t1 - 1e-9)
            d["u_cycle"] = d["u"][sel]
            import netCDF4
            with netCDF4.Dataset(path) as ds:
                d["fluid_fraction_cycle"] = np.ma.filled(
                    ds["fluid_fraction"][:].astype(float), np.nan)[sel]
    w4_tol, w4_src = wall_range_tolerance(A.get("case"), T, H, h)
    tol = dict(TOLERANCES, wall_range_rel=w4_tol)
    res = dict(case=A["case"], source=A["source"], path=str(path), T=T, H=H, h=h, L=L,
               dp=float(A["dp"]), paddle_x=float(A["paddle_x"]), converged_t0=t0,
               converged_t1=t1, checker="partial (not checked)" if partial else "pass",
               tolerances=tol, W4_tolerance=w4_tol, W4_tolerance_source=w4_src,
               wall_per_sim_s=float(A.get("wall_per_sim_s", float("nan"))),
               n_particles=int(A.get("n_particles", 0)), threads=int(A.get("threads", 0)),
               # "none" for the solver's own field; else S1 below scores the near-bed closure
               # (fluid_stage/streaming_closure.py), not what SPH resolves
               streaming_closure=str(A.get("streaming_closure", "none")))
    gx = d["gauge_x"]
    th = d.get("history_time", d["time"])
    eh = d.get("eta_history", d["eta"])
    # ---- W4 / steadiness: per-period range at the wall gauge
    ranges = per_period_ranges(th, eh, T)
    theory_wall = 2 * H * abs(math.cos(k * gx[0]))
    wall_ratio = ranges[:, 0] / theory_wall
    n_spin = int(round(t0 / T))
    conv = wall_ratio[n_spin:int(round(t1 / T))]
    res["wall_gauge_x"] = float(gx[0])
    res["wall_range_ratio_per_period"] = [round(float(v), 4) for v in wall_ratio]
    res["wall_range_ratio_converged_mean"] = float(np.mean(conv)) if conv.size else float("nan")
    res["wall_range_error_converged"] = res["wall_range_ratio_converged_mean"] - 1.0
    res["W4_pass"] = bool(conv.size and np.all(np.abs(conv - 1) <= tol["wall_range_rel"]))
    var = float((conv.max() - conv.min()) / conv.mean()) if conv.size else float("nan")
    res["steadiness_variation"] = var
    res["steadiness_periods"] = int(conv.size)
    res["steadiness_pass"] = bool(conv.size >= tol["steady_periods_min"]
                                  and var < tol["steadiness_rel"])
    # the longest run of consecutive periods ending at the last one whose range varies by
    # less than the tolerance (issue 4: "< 10 % over >= 5 consecutive periods")
    n_tail = 0
    for m in range(2, wall_ratio.size + 1):
        w = wall_ratio[-m:]
        if (w.max() - w.min()) / w.mean() < tol["steadiness_rel"]:
            n_tail = m
        else:
            break
    tail = wall_ratio[-n_tail:] if n_tail else wall_ratio[:0]
    res["steady_tail_periods"] = int(n_tail)
    res["steady_tail_first_period"] = int(wall_ratio.size - n_tail + 1) if n_tail else None
    res["steady_tail_variation"] = float((tail.max() - tail.min()) / tail.mean()) if n_tail \
        else float("nan")
    res["steady_tail_mean_ratio"] = float(tail.mean()) if n_tail else float("nan")
    res["steady_tail_W4_pass"] = bool(n_tail >= tol["steady_periods_min"] and np.all(
        np.abs(tail - 1) <= tol["wall_range_rel"]))
    res["steady_tail_pass"] = bool(n_tail >= tol["steady_periods_min"])
    # ---- converged window of the gauge history (whole periods)
    sel = (th >= t0 - 1e-9) & (th < t1 - 1e-9)
    tc, ec = th[sel], eh[sel]
    env = np.nanmax(ec, axis=0) - np.nanmin(ec, axis=0)
    res["envelope_x"] = [round(float(v), 4) for v in gx]
    res["envelope_H_over_2H"] = [round(float(v), 4) for v in env / (2 * H)]
    x_node = envelope_node(gx, env, L)
    res["first_node_x"] = x_node
    res["first_node_error_in_L"] = (x_node - L / 4) / L
    res["W3_pass"] = bool(abs(res["first_node_error_in_L"]) <= tol["node_position_in_L"])
    # ---- W6: incident / reflected split near the wall
    near = gx <= L + 1e-9
    split = wt.incident_reflected_split(gx[near], tc, np.nan_to_num(ec[:, near]), k, omega)
    res["reflection"] = {kk: float(v) for kk, v in split.items()}
    res["incident_H_over_H"] = split["H_incident"] / H
    res["W6_pass"] = bool(split["reflection_coefficient"] >= tol["reflection_min"])
    # ---- wave-height decay along the flume: split in windows of L/2 of gauges
    win = []
    for i0 in range(gx.size):
        m = (gx >= gx[i0]) & (gx <= gx[i0] + 0.5 * L + 1e-9)
        if np.count_nonzero(m) < 4 or gx[m][-1] - gx[i0] < 0.45 * L:
            continue
        s = wt.incident_reflected_split(gx[m], tc, np.nan_to_num(ec[:, m]), k, omega)
        win.append((float(gx[m].mean()), s["H_incident"] / H, s["H_reflected"] / H))
    if win:
        wx = np.array([w[0] for w in win])
        hi = np.array([w[1] for w in win])
        hr = np.array([w[2] for w in win])
        res["decay_window_x"] = [round(v, 4) for v in wx.tolist()]
        res["decay_incident_H_over_H"] = [round(v, 4) for v in hi.tolist()]
        res["decay_reflected_H_over_H"] = [round(v, 4) for v in hr.tolist()]
        if wx.size >= 2:
            # incident wave travels toward -x: H_i(x) = H_i(0) e^{+beta x}, beta >= 0 if it decays
            beta = float(np.polyfit(wx, np.log(hi), 1)[0])
            res["incident_decay_rate_per_m"] = beta
            res["incident_decay_per_wavelength"] = float(1 - math.exp(-beta * L))
    # ---- W5: near-bed velocity amplitude at the node
    x, z, t = d["x"], d["z"], d["time"]
    fsel = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
    ix = int(np.argmin(np.abs(x - L / 4)))
    res["node_velocity_rows"] = []
    for zz in (0.05 * h, 0.1 * h, 0.2 * h):
        iz = int(np.argmin(np.abs(z - zz)))
        amp = abs(first_harmonic(t[fsel], d["u"][fsel, iz, ix], omega))
        theory = H * omega * math.cosh(k * z[iz]) / math.sinh(k * h) * abs(math.sin(k * x[ix]))
        res["node_velocity_rows"].append(dict(x=float(x[ix]), z=float(z[iz]), amplitude=amp,
                                              theory=theory, ratio=amp / theory))
    main_row = res["node_velocity_rows"][1]
    res["node_velocity_ratio"] = main_row["ratio"]
    res["W5_pass"] = bool(abs(main_row["ratio"] - 1) <= tol["node_velocity_rel"])
    # ---- S1: streaming in the lowest wet grid rows
    u_mean = d["u_cycle"].mean(axis=0)
    ff = d["fluid_fraction_cycle"].min(axis=0)       # wet at all phases
    h_sph = float(A["h_sph"]) if float(A["h_sph"]) > 0 else 0.0
    region = (x >= 2 * h_sph - 1e-9) & (x <= 0.5 * L + 1e-9)   # kernel support off the wall
    theory_amp = -0.375 * H * H * omega * k / math.sinh(k * h) ** 2
    s2 = np.sin(2 * k * x)
    rows = []
    for iz in range(z.size):
        # wet at every phase (kernel sum > 0.5: within h of the bed the fluid-only sum is
        # below 1 next to the boundary particles, yet the Shepard velocity is well defined)
        if np.all(ff[iz, region] > 0.5):
            rows.append(iz)
        if len(rows) == 3:
            break
    strm = []
    for iz in rows:
        um = u_mean[iz, region]
        fit = float(np.sum(um * s2[region]) / np.sum(s2[region] ** 2))
        strong = np.abs(s2[region]) > 0.5
        agree = float(np.mean(np.sign(um[strong]) == np.sign(theory_amp * s2[region][strong])))
        cells = []
        for lo, hi in ((0.0, 0.25), (0.25, 0.5)):      # the wall cell and the next one
            m = region & (x >= lo * L) & (x <= hi * L)
            cells.append(float(np.sum(u_mean[iz, m] * s2[m]) / np.sum(s2[m] ** 2) / theory_amp))
        strm.append(dict(z=float(z[iz]), fit_amplitude=fit, theory_amplitude=theory_amp,
                         ratio_cell_0_to_L4=cells[0], ratio_cell_L4_to_L2=cells[1],
                         ratio=fit / theory_amp, sign_agreement=agree,
                         max_abs=float(np.max(np.abs(um)))))
    res["streaming_rows"] = strm
    if strm:
        r0 = strm[0]
        res["streaming_ratio_to_LH"] = r0["ratio"]
        res["streaming_ratio_cell_0_to_L4"] = r0["ratio_cell_0_to_L4"]
        res["streaming_ratio_cell_L4_to_L2"] = r0["ratio_cell_L4_to_L2"]
        res["S1_sign_pass"] = bool(r0["ratio"] > 0 and r0["sign_agreement"] >= 0.75)
        res["S1_factor2_pass"] = bool(1 / tol["streaming_factor"] <= r0["ratio"]
                                      <= tol["streaming_factor"])
    res["summary_checker"] = {k2: (v if isinstance(v, (int, float, str, bool)) else str(v))
                              for k2, v in summary.items() if k2 in
                              ("n_frames", "dt_frame", "nx", "nz", "has_cycle", "n_phase")}
    if figure:
        _figure(figure, res, th, eh, gx, env, x, u_mean, rows, H, L, k, omega, h)
        res["figure"] = str(figure)
    return res


def _figure(path, res, th, eh, gx, env, x, u_mean, rows, H, L, k, omega, h):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
    a = ax[0, 0]
    a.plot(th, eh[:, 0] / H, lw=0.6)
    a.axhline(1, color="k", ls=":")
    a.axhline(-1, color="k", ls=":")
    a.set(xlabel="t [s]", ylabel=r"$\eta/H$ at the wall gauge", title="wall gauge")
    a = ax[0, 1]
    per = np.arange(1, len(res["wall_range_ratio_per_period"]) + 1)
    a.plot(per, res["wall_range_ratio_per_period"], "o-")
    w4 = res["W4_tolerance"]
    a.axhspan(1 - w4, 1 + w4, color="g", alpha=0.15, label=f"W4 +-{100 * w4:.0f} %")
    a.axvline(res["converged_t0"] / res["T"] + 0.5, color="k", ls="--", label="spin-up end")
    a.set(xlabel="period", ylabel="range at wall / 2H", title="per-period range at the wall")
    a.legend()
    a = ax[1, 0]
    xs = np.linspace(0, gx.max(), 300)
    a.plot(xs / L, np.abs(np.cos(k * xs)), "k-", label="linear theory |cos kx|")
    a.plot(gx / L, env / (2 * H), "o", label="SPH envelope (converged)")
    a.axvline(0.25, color="r", ls=":")
    a.set(xlabel="x / L", ylabel="local range / 2H", title="envelope; first node")
    a.legend()
    a = ax[1, 1]
    amp = -0.375 * H * H * omega * k / math.sinh(k * h) ** 2
    reg = x <= 0.5 * L + 1e-9
    a.plot(x[reg] / L, 100 * amp * np.sin(2 * k * x[reg]), "k-", label="Longuet-Higgins edge")
    who = "SPH" if res.get("streaming_closure", "none") == "none" else "SPH + near-bed closure"
    for iz in rows:
        a.plot(x[reg] / L, 100 * u_mean[iz, reg], lw=0.8, label=f"{who}, row {iz}")
    a.set(xlabel="x / L", ylabel="mean u [cm/s]", title=f"near-bed steady streaming ({who})")
    a.legend(fontsize=7)
    fig.suptitle(f"flume {res['case']}: dp={res['dp']} m, paddle {res['paddle_x']} m")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def cli_validate(argv=None) -> int:
    """``validate --case NAME --out result.json [--field existing.nc] [--config] [--threads]``:
    run the flume (default config: 8 spin-up + 7 stored periods) unless ``--field`` names an
    existing file, then write the JSON and a PNG next to it."""
    from fluid_stage import flume as F
    ap = argparse.ArgumentParser(prog="python -m fluid_stage validate-flume")
    ap.add_argument("--case", required=True)
    ap.add_argument("--out", required=True, help="JSON path (PNG and .nc next to it)")
    ap.add_argument("--field", help="analyse this existing field file instead of running")
    ap.add_argument("--partial", action="store_true",
                    help="--field is a copy of a running .part file: interim numbers")
    ap.add_argument("--field-out", help="where the run writes its field file (default: the "
                                        "JSON path with suffix .nc)")
    ap.add_argument("--dp", type=float, help="override flume.dp (resolution studies)")
    ap.add_argument("--config", default=str(F.DEFAULT_CONFIG_PATH))
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--spinup-periods", type=int)
    ap.add_argument("--stored-periods", type=int)
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return int(e.code or 0) and 2
    F._setup_logging()
    out = Path(args.out)
    field = Path(args.field) if args.field else Path(args.field_out or out.with_suffix(".nc"))
    run_summary = None
    if not args.field:
        ov = {} if args.dp is None else {"dp": args.dp}
        if args.spinup_periods is not None:
            ov.setdefault("run", {})["spinup_periods"] = args.spinup_periods
        if args.stored_periods is not None:
            ov.setdefault("run", {})["stored_periods"] = args.stored_periods
        try:
            F._check_out(out)
            F._check_out(field, "--field-out")
            plan = F.plan_from_args(args.config, args.case, ov)
        except F.FlumeConfigError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        run_summary = F.run_flume(plan, field, threads=args.threads)
    res = analyse(field, figure=out.with_suffix(".png"), partial=args.partial)
    if run_summary:
        res["run"] = {k: (float(v) if isinstance(v, (np.floating,)) else v)
                      for k, v in run_summary.items()}
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".part")
    tmp.write_text(json.dumps(res, indent=1, default=float))
    tmp.replace(out)
    log.info("validation %s: W4 %s (wall %+.3f), W3 %s (node %+.3f L), W5 %s (ratio %.3f), "
             "steady %s (%.3f), W6 %s (K_r %.3f), streaming ratio %s", args.case,
             res["W4_pass"], res["wall_range_error_converged"], res["W3_pass"],
             res["first_node_error_in_L"], res["W5_pass"], res["node_velocity_ratio"],
             res["steadiness_pass"], res["steadiness_variation"], res["W6_pass"],
             res["reflection"]["reflection_coefficient"], res.get("streaming_ratio_to_LH"))
    return 0
