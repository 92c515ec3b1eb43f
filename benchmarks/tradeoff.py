"""Shared pieces of the speed-accuracy and stability studies (issue 6): rows, CSV, the Pareto
front and the two chart kinds. The studies themselves are ``benchmarks.study_sph`` and
``benchmarks.study_dem``; this module has no solver imports.

A *speed-accuracy row* is one setting of one knob: ``study`` (what reference), ``knob``,
``value`` (the setting, as text), ``wall_s``, ``cpu_s`` (process CPU, all threads),
``error`` (the study's error measure, dimensionless, >= 0; NaN when the run failed) and
``status`` (``ok`` or the solver's own failure diagnostic), plus any study-specific columns.

A *stability row* is one point of a map: the axes' values, ``stable`` (bool), ``t_fail``
(simulated time of the failure, NaN when stable), ``diagnostic`` (the guard's message) and
``guard`` (which guard stopped it: the exception class and, for SPH, the health code name).
"""
from __future__ import annotations

import csv
import math
from pathlib import Path


PARETO_REL_TOL = 1e-9     # costs or errors this close are equal (round-off, not a trade-off)


def _no_worse(a, b, rel_tol):
    return a <= b or math.isclose(a, b, rel_tol=rel_tol, abs_tol=0.0)


def _better(a, b, rel_tol):
    return a < b and not math.isclose(a, b, rel_tol=rel_tol, abs_tol=0.0)


def dominates(p, q, rel_tol=PARETO_REL_TOL):
    """Whether point ``p`` = (cost, error) dominates ``q``: no worse in both (within the
    relative tolerance ``rel_tol``) and better in one beyond it (lower is better in both)."""
    return (_no_worse(p[0], q[0], rel_tol) and _no_worse(p[1], q[1], rel_tol)
            and (_better(p[0], q[0], rel_tol) or _better(p[1], q[1], rel_tol)))


def pareto_front(cost, error, rel_tol=PARETO_REL_TOL):
    """Indices of the points no other point dominates (:func:`dominates`: lower is better in
    both cost and error, values within ``rel_tol`` of each other count as equal, so errors
    that differ by round-off do not put a costlier point on the front; NaN errors never on
    the front), sorted by cost. Points equal within the tolerance in both are all kept."""
    pts = [(c, e, i) for i, (c, e) in enumerate(zip(cost, error))
           if c == c and e == e and math.isfinite(c) and math.isfinite(e)]
    pts.sort()
    return [i for c, e, i in pts
            if not any(dominates((c2, e2), (c, e), rel_tol) for c2, e2, _ in pts)]


def mark_pareto(rows, group_keys=("study",), cost_key="cpu_s", error_key="error"):
    """Set ``row['pareto']`` per group of rows sharing ``group_keys``."""
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r.get(k) for k in group_keys), []).append(r)
    for grp in groups.values():
        front = set(pareto_front([float(r[cost_key]) for r in grp],
                                 [float(r.get(error_key, math.nan)) for r in grp]))
        for i, r in enumerate(grp):
            r["pareto"] = i in front
    return rows


def write_csv(rows, path):
    """Write rows (dicts) with the union of their keys as columns, atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    tmp = path.with_name(path.name + ".part")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    tmp.replace(path)
    return path


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def speed_accuracy_figure(rows, path, title, cost_key="cpu_s", error_key="error",
                          error_label="error", group_key="knob", log_cost=True):
    """Cost against error, one marker per row, one colour per ``group_key``, each point
    labelled with its value, the Pareto front over all rows drawn as a step line.
    Writes PNG and PDF (``path`` without suffix or with .png)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path).with_suffix("")
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    groups = {}
    for r in rows:
        groups.setdefault(str(r[group_key]), []).append(r)
    for name, grp in groups.items():
        c = [float(r[cost_key]) for r in grp]
        e = [float(r[error_key]) if r.get(error_key) not in ("", None) else math.nan
             for r in grp]
        ax.plot(c, e, "o", label=name)
        for ci, ei, r in zip(c, e, grp):
            if ei == ei:
                ax.annotate(str(r["value"]), (ci, ei), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
            elif ci > 0 or not log_cost:
                # a failed run at its cost; one refused before step 1 (cost 0) has no place
                # on a log axis
                ax.axvline(ci, color="0.7", lw=0.8, ls=":")
    cost = [float(r[cost_key]) for r in rows]
    err = [float(r[error_key]) if r.get(error_key) not in ("", None) else math.nan
           for r in rows]
    front = pareto_front(cost, err)
    if front:
        ax.step([cost[i] for i in front], [err[i] for i in front], where="post", color="k",
                lw=1.0, alpha=0.6, marker="o", mfc="none", ms=10, label="Pareto front")
    positive = [c for c in cost if math.isfinite(c) and c > 0]
    if log_cost and positive:
        ax.set_xscale("log")
        ax.set_xlim(min(positive) / 1.5, max(positive) * 1.5)
    ax.set_xlabel(f"cost: {cost_key.replace('_', ' ')}")
    ax.set_ylabel(error_label)
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    for ext in (".png", ".pdf"):
        fig.savefig(path.with_suffix(ext), dpi=110)
    plt.close(fig)
    return path.with_suffix(".png")


def stability_figure(rows, path, x_key, y_key, panel_keys, title, t_key="t_fail",
                     t_label="time of failure"):
    """One panel per combination of ``panel_keys``: ``x_key`` against ``y_key``, stable
    points as open circles, unstable as filled squares coloured by the time of failure
    (labelled). PNG and PDF."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path).with_suffix("")
    panels = {}
    for r in rows:
        panels.setdefault(tuple(str(r[k]) for k in panel_keys), []).append(r)
    n = len(panels)
    ncol = min(n, 4)
    nrow = int(math.ceil(n / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 2.9 * nrow), squeeze=False)
    for ax, (key, grp) in zip(axes.flat, sorted(panels.items())):
        for r in grp:
            xv, yv = float(r[x_key]), float(r[y_key])
            stable = str(r["stable"]).lower() in ("true", "1")
            if stable:
                ax.plot(xv, yv, "o", mfc="none", mec="tab:green", ms=9)
            else:
                ax.plot(xv, yv, "s", color="tab:red", ms=9)
                tf = r.get(t_key)
                if tf not in ("", None) and float(tf) == float(tf):
                    ax.annotate(f"{float(tf):.3g}", (xv, yv), fontsize=7, xytext=(5, -3),
                                textcoords="offset points")
        ax.set_title(", ".join(f"{k}={v}" for k, v in zip(panel_keys, key)), fontsize=8)
        ax.set_xlabel(x_key)
        ax.set_ylabel(y_key)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.suptitle(f"{title}  (o stable, ■ unstable: {t_label})", fontsize=9)
    fig.tight_layout()
    for ext in (".png", ".pdf"):
        fig.savefig(path.with_suffix(ext), dpi=110)
    plt.close(fig)
    return path.with_suffix(".png")
