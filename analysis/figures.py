"""The paper's figures, drawn from the analysis products (matplotlib, Agg backend, PNG + PDF).

Each ``fig_NN`` takes plain arrays/dicts (what the analysis computed, see :mod:`analysis.case`) and an
output stem, writes ``stem.png`` and ``stem.pdf`` and returns both paths. Figure numbers are the
paper's (wcsph-dem-scour-paper, captions list):

* Fig. 4  — non-dimensional horizontal orbital velocity UT/H against t/T at z = 25 cm;
* Fig. 6  — dimensionless bed flux against Shields stress, with the Meyer-Peter & Müller curves;
* Fig. 7  — pattern of scour–deposition (grain snapshots and bed profile) for one case;
* Fig. 8  — bed profiles, numerical (and measured, when given) for tests 1–4;
* Fig. 9  — maximum scour depth Zs,m/H, numerical vs measured, with Xie's formula;
* Fig. 10 — developing scour depth Zs/H at the first node against t/T, with the power-law fit;
* Fig. 11 — transport modes near L/4;
* Fig. 12 — period-averaged sediment velocity (recirculating cells) in the deposited layer near L/4;
* Fig. 13 — horizontal velocity of fluid and sediment over a wave cycle, against height z/D;
* Fig. 14 — horizontal velocity of grains in the deposited layer over a cycle;
* Fig. 15 — steady streaming velocity (top) and bed profile (bottom) within L/2;
* Fig. 16 — horizontal orbital velocity (top) and suspended-load ratio (bottom) over a wave period.
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import wave_theory  # noqa: E402
from .transport import MODE_NAMES  # noqa: E402

MODE_COLOURS = ("#8c6d31", "#e6550d", "#3182bd", "#31a354")


def _legend(ax, **kw):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**kw)


FORMATS = ["png", "pdf"]   # set from the options (``figure_formats``) by the commands


def set_formats(formats):
    allowed = {"png", "pdf", "svg"}
    bad = [f for f in formats if f not in allowed]
    if bad or not formats:
        raise ValueError(f"figure formats {formats}: allowed a non-empty subset of {sorted(allowed)}")
    FORMATS[:] = list(formats)


def _save(fig, stem):
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = [stem.with_suffix("." + f) for f in FORMATS]
    for p in out:
        fig.savefig(p, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return [str(p) for p in out]


def fig04_orbital_velocity(t, u, T, H, theory_amplitude, theory_phase, x0, z0, stem, label=""):
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(t / T, u * T / H, "k-", lw=1.2, label=f"fluid file{label}")
    tt = np.linspace(t[0], t[-1], 600)
    ax.plot(tt / T, theory_amplitude * np.sin(2 * np.pi * tt / T + theory_phase) * T / H, "r--",
            lw=1, label="linear theory (phase fitted)")
    ax.set_xlabel("t/T")
    ax.set_ylabel("UT/H")
    ax.set_title(f"Fig. 4: horizontal orbital velocity at x = {x0:.3f} m, z = {z0:.3f} m")
    _legend(ax, fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, stem)


def fig06_bed_flux(shields, q_star, stem, labels=None):
    fig, ax = plt.subplots(figsize=(5, 4))
    ts = np.linspace(0.06, 1.0, 200)
    ax.plot(ts, wave_theory.bed_flux_mpm(ts, 8.5, 1.5), "k-", label="MPM a=8.5, n=1.5 (Eq. 22)")
    ax.plot(ts, wave_theory.bed_flux_mpm(ts, 7.5, 1.1), "k--", label="sheet flow a=7.5, n=1.1")
    ax.plot(shields, q_star, "ro", label="DEM")
    if labels:
        for s, q, lab in zip(shields, q_star, labels):
            ax.annotate(str(lab), (s, q), fontsize=7)
    ax.set_xlabel("Shields stress τ*")
    ax.set_ylabel("q*")
    ax.set_title("Fig. 6: dimensionless bed flux")
    _legend(ax, fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, stem)


def fig07_pattern(snaps, L, stem, title="test"):
    """``snaps``: list of dict(t_over_T, x, z, x_bins, zb); one panel per snapshot."""
    n = len(snaps)
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.3 * n + 0.6), sharex=True, squeeze=False)
    for ax, s in zip(axes[:, 0], snaps):
        ax.scatter(s["x"] / L, s["z"] * 100, s=0.3, c="0.5", rasterized=True)
        ax.plot(s["x_bins"] / L, s["zb"] * 100, "r-", lw=1)
        ax.set_ylabel("z [cm]")
        ax.text(0.01, 0.8, f"t = {s['t_over_T']:.1f} T", transform=ax.transAxes, fontsize=8)
        for q in (0.25, 0.75):
            ax.axvline(q, color="b", lw=0.5, ls=":")
        for q in (0.5, 1.0):
            ax.axvline(q, color="g", lw=0.5, ls=":")
    axes[-1, 0].set_xlabel("x/L (dotted: nodes blue, antinodes green)")
    axes[0, 0].set_title(f"Fig. 7: scour–deposition pattern, {title}")
    return _save(fig, stem)


def fig08_profiles(cases, stem):
    """``cases``: list of dict(name, x_over_L, zb_over_H, measured_x_over_L?, measured_z_over_H?,
    band? (lo, hi): the range of an ensemble's runs about its mean profile, drawn shaded)."""
    n = len(cases)
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.8 * n + 0.6), sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], cases):
        if c.get("band") is not None:
            ax.fill_between(c["x_over_L"], c["band"][0], c["band"][1], color="0.8", lw=0,
                            label="range of the runs")
        ax.plot(c["x_over_L"], c["zb_over_H"], "k-", label="numerical (mean)" if c.get("band") is not None
                else "numerical")
        if c.get("measured_x_over_L") is not None:
            ax.plot(c["measured_x_over_L"], c["measured_z_over_H"], "ro", ms=3, label="measured")
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_ylabel("z_b/H")
        ax.set_title(c["name"], fontsize=8, loc="left")
        _legend(ax, fontsize=7)
    axes[-1, 0].set_xlabel("x/L")
    axes[0, 0].set_title("Fig. 8: bed profiles", loc="right")
    return _save(fig, stem)


def fig09_max_scour(points, stem, depth=0.30, s_eq_fit=None):
    """``points``: list of dict(name, h_over_L, zs_m_over_H, measured_over_H, s_eq_over_H (an
    identified equilibrium, optional), members and std (optional: an ensemble's runs, drawn as
    small marks, and the mean ± one standard deviation)); ``s_eq_fit``:
    :func:`analysis.table.power_fit_in_sinh_kh` of the equilibria (dict(a, p, p_se)), dashed."""
    fig, ax = plt.subplots(figsize=(5, 4))
    hl = np.linspace(0.08, 0.2, 200)
    # Xie: S/H = 0.4 / sinh(kh)^1.35 with kh = 2π h/L (REFERENCE X1)
    ax.plot(hl, 0.4 / np.sinh(2 * np.pi * hl) ** 1.35, "k-", label="Xie S/H = 0.4/sinh(kh)^1.35")
    any_eq = False
    stacked = {}                 # runs at one h/L (bed realisations): labels stacked, not overprinted
    any_members = False
    for p in points:
        if p.get("members"):
            any_members = True
            ax.plot([p["h_over_L"]] * len(p["members"]), p["members"], "s", color="tab:blue", ms=3,
                    alpha=0.35, mew=0, label=None)
            ax.errorbar(p["h_over_L"], p["zs_m_over_H"], yerr=p["std"], fmt="bs", capsize=3, label=None)
        else:
            ax.plot(p["h_over_L"], p["zs_m_over_H"], "bs", label=None)
        if p.get("measured_over_H") is not None:
            ax.plot(p["h_over_L"], p["measured_over_H"], "ro", mfc="none", label=None)
        if p.get("s_eq_over_H") is not None:
            ax.plot(p["h_over_L"], p["s_eq_over_H"], "b^", mfc="none", label=None)
            any_eq = True
        key = round(p["h_over_L"], 6)
        j = stacked[key] = stacked.get(key, -1) + 1
        ax.annotate(p["name"], (p["h_over_L"], p["zs_m_over_H"]), xytext=(4, 4 - 10 * j),
                    textcoords="offset points", fontsize=6, rotation=25)
    ax.plot([], [], "bs", label="numerical Zs,m" + (" (ensembles: mean ± s.d., runs small)"
                                                     if any_members else ""))
    if any_eq:
        ax.plot([], [], "b^", mfc="none", label="numerical S_eq (identified)")
    ax.plot([], [], "ro", mfc="none", label="measured (Xie 1981)")
    if s_eq_fit:
        f = s_eq_fit
        ax.plot(hl, f["a"] * np.sinh(2 * np.pi * hl) ** (-f["p"]), "b--", lw=0.9,
                label=f"S_eq fit {f['a']:.2f}/sinh(kh)^({f['p']:.2f} ± {f['p_se']:.2f})")
    ax.set_xlabel("h/L")
    ax.set_ylabel("Zs,m/H")
    ax.set_title("Fig. 9: maximum scour depth")
    _legend(ax, fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, stem)


def fig10_scour_development(series, stem):
    """``series``: list of dict(name, t_over_T, zs_over_H (period-averaged), fit=dict(a, b) or None,
    zs_inst_over_H (per snapshot, optional), saturation (:func:`analysis.bed.saturation_fit`,
    optional: drawn dashed, labelled "not identified" when the record is still growing), band
    (optional (lo, hi): the range of an ensemble's runs about its mean, shaded))."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for s in series:
        line, = ax.plot(s["t_over_T"], s["zs_over_H"], "o-", ms=2, lw=0.8, label=f"{s['name']} (period mean)")
        if s.get("band") is not None:
            ax.fill_between(s["t_over_T"], s["band"][0], s["band"][1], color=line.get_color(), alpha=0.2,
                            lw=0)
        if s.get("zs_inst_over_H") is not None:
            ax.plot(s["t_over_T"], s["zs_inst_over_H"], ".", ms=1.5, color=line.get_color(), alpha=0.4)
        if s.get("fit"):
            tt = np.linspace(max(np.nanmin(s["t_over_T"]), 1e-3), np.nanmax(s["t_over_T"]), 100)
            f = s["fit"]
            ax.plot(tt, f["a"] * tt ** f["b"], "-", color=line.get_color(),
                    label=f"{f['a']:.3g} (t/T)^{f['b']:.2f}")
        sat = s.get("saturation")
        if sat:
            tt = np.linspace(0.0, np.nanmax(s["t_over_T"]), 100)
            state = (f"S_eq/H = {sat['s_eq']:.3g}, T_s = {sat['tau']:.3g} T" if sat["identified"]
                     else f"S_eq not identified (T_s fit {sat['tau_fit']:.3g} T)")
            ax.plot(tt, sat["s_eq_fit"] * -np.expm1(-tt / sat["tau_fit"]), "--", lw=0.9,
                    color=line.get_color(), label=f"S_eq(1-e^(-t/T_s)): {state}")
    ax.set_xlabel("t/T")
    ax.set_ylabel("Zs/H")
    ax.set_title("Fig. 10: scour depth at the first node")
    _legend(ax, fontsize=7)
    ax.grid(alpha=0.3)
    return _save(fig, stem)


def fig11_modes(x, z, mode, x_bins, zb, L, D, stem, window):
    fig, ax = plt.subplots(figsize=(8, 3))
    sel = (x >= window[0]) & (x <= window[1])
    for m, name in enumerate(MODE_NAMES):
        s = sel & (mode == m)
        ax.scatter(x[s] / L, z[s] / D, s=4, c=MODE_COLOURS[m], label=f"{name} ({int(s.sum())})",
                   rasterized=True)
    b = (x_bins >= window[0]) & (x_bins <= window[1])
    ax.plot(x_bins[b] / L, zb[b] / D, "k-", lw=0.8, label="bed z_b")
    ax.set_xlabel("x/L")
    ax.set_ylabel("z/D")
    ax.set_title("Fig. 11: transport modes near L/4")
    _legend(ax, fontsize=7, markerscale=2, loc="upper right")
    return _save(fig, stem)


def fig12_sediment_circulation(xg, zg, u, w, count, L, D, stem, window):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    X, Z = np.meshgrid(xg, zg)
    sel = (X >= window[0]) & (X <= window[1]) & np.isfinite(u)
    sp = np.hypot(u, w)
    if sel.any():
        q = ax.quiver(X[sel] / L, Z[sel] / D, u[sel], w[sel], sp[sel], cmap="viridis", width=0.003)
        ref = float(np.nanmax(sp[sel])) or 1.0
        ax.quiverkey(q, 0.85, 1.03, ref, f"{ref:.3g} m/s", labelpos="E", fontproperties={"size": 7})
    cols = (xg >= window[0]) & (xg <= window[1])
    if cols.sum() >= 2 and np.isfinite(u[:, cols]).sum() > 4:
        try:
            ax.streamplot(xg[cols] / L, zg / D, np.nan_to_num(u[:, cols] / L),
                          np.nan_to_num(w[:, cols] / D), color="k", linewidth=0.5, density=0.8)
        except Exception:  # streamplot refuses some irregular data; the arrows remain
            pass
    ax.set_xlabel("x/L")
    ax.set_ylabel("z/D")
    if not sel.any():
        ax.text(0.5, 0.5, "no grains in the window", transform=ax.transAxes, ha="center")
    ax.set_title("Fig. 12: period-averaged sediment velocity near L/4")
    return _save(fig, stem)


def fig13_velocity_cycle(phases, z_over_D_sed, u_sed, z_over_D_fluid, u_fluid, x0, stem):
    """u_sed: (n_zbins, n_phase); u_fluid: (n_z, n_phase) or None."""
    n = len(phases)
    fig, axes = plt.subplots(1, n, figsize=(2.0 * n, 3.5), sharey=True, squeeze=False)
    for k, ax in enumerate(axes[0]):
        if u_fluid is not None:
            ax.plot(u_fluid[:, k], z_over_D_fluid, "b-", lw=1, label="fluid")
        if u_sed is not None:
            ax.plot(u_sed[:, k], z_over_D_sed, "ro", ms=2, label="sediment")
        ax.axvline(0, color="0.6", lw=0.5)
        ax.set_title(f"t/T = {phases[k]:.2f}", fontsize=8)
        ax.set_xlabel("u [m/s]")
    axes[0, 0].set_ylabel("z/D (above the initial bed)")
    _legend(axes[0, 0], fontsize=7)
    if u_sed is not None and np.isfinite(u_sed).any():
        zs = np.asarray(z_over_D_sed)[np.isfinite(u_sed).any(axis=1)]
        axes[0, 0].set_ylim(zs.min() - 1, max(30.0, zs.max() + 5))
    fig.suptitle(f"Fig. 13: horizontal fluid and sediment velocity over a cycle, x = {x0:.3f} m",
                 fontsize=9)
    return _save(fig, stem)


def fig14_deposited_velocity(snaps, L, D, stem):
    """``snaps``: list of dict(phase, x, z, u) of deposited/bed-layer grains."""
    n = len(snaps)
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.2 * n + 0.8), sharex=True, squeeze=False)
    vmax = max([np.nanmax(np.abs(s["u"])) if len(s["u"]) else 0 for s in snaps] + [1e-6])
    for ax, s in zip(axes[:, 0], snaps):
        sc = ax.scatter(s["x"] / L, s["z"] / D, c=s["u"], s=3, cmap="coolwarm", vmin=-vmax, vmax=vmax,
                        rasterized=True)
        ax.text(0.01, 0.75, f"t/T = {s['phase']:.2f}", transform=ax.transAxes, fontsize=8)
        ax.set_ylabel("z/D")
    axes[-1, 0].set_xlabel("x/L")
    fig.colorbar(sc, ax=axes[:, 0], label="u [m/s]")
    axes[0, 0].set_title("Fig. 14: horizontal velocity of grains in the deposited layer")
    return _save(fig, stem)


def fig15_streaming_and_bed(cases, stem):
    """``cases``: list of dict(name, x_over_L, u_nb, u_lh (theory), bed_x_over_L, zb_over_H)."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for c in cases:
        if c.get("u_nb") is not None:
            line, = a1.plot(c["x_over_L"], c["u_nb"] * 100, "-", label=f"{c['name']}")
            a1.plot(c["x_over_L"], c["u_lh"] * 100, "--", color=line.get_color(), lw=0.8,
                    label=f"{c['name']} Longuet-Higgins")
        if c.get("zb_over_H") is not None:
            a2.plot(c["bed_x_over_L"], c["zb_over_H"], "-", label=c["name"])
    a1.axhline(0, color="0.6", lw=0.5)
    a1.set_ylabel("near-bed ū [cm/s]")
    _legend(a1, fontsize=7)
    a1.set_title("Fig. 15: steady streaming (top) and bed profile (bottom)")
    a2.set_ylabel("z_b/H")
    a2.set_xlabel("x/L")
    a2.set_xlim(0, 0.5)
    _legend(a2, fontsize=7)
    return _save(fig, stem)


def fig16_orbital_and_suspended(cases, stem):
    """``cases``: list of dict(name, phase_u, u (near-bed fluid at L/8), phase_r, ratio)."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    for c in cases:
        if c.get("u") is not None:
            a1.plot(c["phase_u"], c["u"], "-o", ms=2, label=c["name"])
        if c.get("ratio") is not None:
            a2.plot(c["phase_r"], 100 * np.asarray(c["ratio"]), "-s", ms=3, label=c["name"])
    a1.set_ylabel("u near bed at L/8 [m/s]")
    a1.axhline(0, color="0.6", lw=0.5)
    _legend(a1, fontsize=7)
    a1.set_title("Fig. 16: orbital velocity (top) and suspended-load ratio (bottom) at L/8")
    a2.set_ylabel("suspended / total load [%]")
    a2.set_xlabel("t/T (mod 1)")
    a2.set_xlim(0, 1)
    _legend(a2, fontsize=7)
    return _save(fig, stem)


def fig15b_streaming_field(x, z, mean_u, mean_w, L, H, stem, title=""):
    """Period-averaged Eulerian velocity field (the recirculating streaming cells) within L/2."""
    fig, ax = plt.subplots(figsize=(8, 3.5))
    X, Z = np.meshgrid(x, z)
    keep = np.zeros_like(X, dtype=bool)       # at most ~40 x 20 arrows
    nx_half = max(1, int(np.sum(x <= 0.5 * L)))
    keep[::max(1, z.size // 20), ::max(1, nx_half // 40)] = True
    sel = keep & np.isfinite(mean_u) & np.isfinite(mean_w) & (X <= 0.5 * L + 1e-9)
    if sel.any():
        sp = np.hypot(mean_u, mean_w)
        q = ax.quiver(X[sel] / L, Z[sel], mean_u[sel], mean_w[sel], sp[sel], cmap="viridis", width=0.002)
        ref = float(np.nanmax(sp[sel])) or 1.0
        ax.quiverkey(q, 0.85, 1.03, ref, f"{ref:.3g} m/s", labelpos="E", fontproperties={"size": 7})
    for qx in (0.25,):
        ax.axvline(qx, color="b", lw=0.5, ls=":")
    ax.set_xlabel("x/L (dotted: first node)")
    ax.set_ylabel("z [m]")
    ax.set_title(f"steady streaming field (period-averaged Eulerian velocity) {title}", fontsize=9)
    return _save(fig, stem)
