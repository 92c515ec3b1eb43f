"""Records of one setup made from several SPH field files: the spread within one field file and
between them, and whether the field files differ more than chance would make them.

A setup (:func:`analysis.table.setup_of`) run on several beds is an ensemble; run again on another
compile target, or with a field file made again elsewhere, its records also differ by the flow's
realisation (docs/results.md § Which bits decide a test-1 record). Grouping the records by the
field file that drove them gives a one-way layout, and these are its textbook statistics:

* ``F`` = MS_between / MS_within, with MS_between = Σ n_g (ȳ_g − ȳ)² / (k − 1) and
  MS_within = Σ Σ (y − ȳ_g)² / (N − k);
* the within-group standard deviation √MS_within (pooled over the groups) and the between-group
  one of the one-way random-effects model, √(max(MS_between − MS_within, 0) / n0), with
  n0 = (N − Σ n_g² / N) / (k − 1) for unequal groups (Searle, Casella & McCulloch 1992, §3.6);
* the permutation p-value of F: the share of all ways to deal the N records into groups of the
  observed sizes whose F is at least the observed one (exact where there are at most
  ``EXACT_LIMIT`` ways, else ``DRAWS`` random deals with seed 0; scipy is not a dependency). It
  assumes nothing about the records' distribution, which with a handful of records per group is the
  honest choice.
"""
from __future__ import annotations

import itertools
import math

import numpy as np

EXACT_LIMIT = 200_000        # deals enumerated exactly up to this many
DRAWS = 20_000               # random deals above it (seed 0)


def one_way(groups):
    """F, the mean squares, n0 and the within / between standard deviations of a one-way layout.

    ``groups``: sequences of numbers, one per group (at least two groups with one value each).
    F and the within-group spread are None where no group has two records (N = k), F also where
    every group is constant (MS_within = 0)."""
    gs = [np.asarray(g, float) for g in groups]
    if len(gs) < 2 or any(g.size == 0 for g in gs):
        raise ValueError("one_way: needs at least two groups, none empty")
    allv = np.concatenate(gs)
    k, n = len(gs), allv.size
    grand = allv.mean()
    msb = sum(g.size * (g.mean() - grand) ** 2 for g in gs) / (k - 1)
    msw = sum(((g - g.mean()) ** 2).sum() for g in gs) / (n - k) if n > k else None
    sizes = np.array([g.size for g in gs], float)
    n0 = (sizes.sum() - (sizes ** 2).sum() / sizes.sum()) / (k - 1)
    return dict(
        k=k, n=int(n), ms_between=float(msb), ms_within=None if msw is None else float(msw), n0=float(n0),
        F=float(msb / msw) if msw else None,
        std_within=None if msw is None else math.sqrt(msw),
        std_between=None if msw is None else math.sqrt(max(msb - msw, 0.0) / n0),
        group_means=[float(g.mean()) for g in gs])


def _deals(n, sizes):
    """Every way to deal indices 0..n-1 into groups of the given sizes (the last takes the rest)."""
    def rec(left, sizes):
        if len(sizes) == 1:
            yield (tuple(left),)
            return
        for c in itertools.combinations(left, sizes[0]):
            taken = set(c)
            rest = [i for i in left if i not in taken]
            for tail in rec(rest, sizes[1:]):
                yield (c,) + tail
    yield from rec(list(range(n)), list(sizes))


def n_deals(sizes):
    """The number of ways to deal sum(sizes) records into groups of these sizes (multinomial)."""
    out, left = 1, int(sum(sizes))
    for s in sizes:
        out *= math.comb(left, int(s))
        left -= int(s)
    return out


def permutation_p(groups):
    """dict(p, method, deals): the permutation p-value of the one-way F of ``groups``.

    With the total sum of squares fixed, F grows with Σ S_g² / n_g (S_g a group's sum), so that is
    the statistic compared; a deal counts where it reaches the observed value to 1e-12 relative
    (ties, e.g. equal records, count as reaching it). Exact: the observed deal is one of those
    counted, so p ≥ 1 / deals. Random: (hits + 1) / (draws + 1)."""
    gs = [np.asarray(g, float) for g in groups]
    sizes = [g.size for g in gs]
    y = np.concatenate(gs)
    y = y - y.mean()                       # the statistic is invariant to a shift; this keeps it well scaled
    yl = [float(v) for v in y]             # plain floats: the exact loop runs up to EXACT_LIMIT deals

    def stat(parts):
        return sum(sum(yl[i] for i in part) ** 2 / len(part) for part in parts)
    cuts = np.cumsum(sizes)[:-1]
    observed = stat(np.split(np.arange(y.size), cuts))
    tol = 1e-12 * max(abs(observed), float((y ** 2).sum()), 1e-300)
    total = n_deals(sizes)
    if total <= EXACT_LIMIT:
        hits = sum(1 for d in _deals(y.size, sizes) if stat(d) >= observed - tol)
        return dict(p=hits / total, method="exact", deals=total)
    rng = np.random.default_rng(0)
    hits = sum(1 for _ in range(DRAWS) if stat(np.split(rng.permutation(y.size), cuts)) >= observed - tol)
    return dict(p=(hits + 1) / (DRAWS + 1), method=f"{DRAWS} random deals, seed 0", deals=total)


def by_group(values, keys):
    """The one-way statistics of ``values`` grouped by ``keys`` (one key per value; groups in
    first-appearance order), with the permutation p-value; None with fewer than two groups."""
    groups = {}
    for v, key in zip(values, keys):
        groups.setdefault(key, []).append(v)
    if len(groups) < 2:
        return None
    gs = list(groups.values())
    out = one_way(gs)
    out["sizes"] = [len(g) for g in gs]
    out["mean_of_group_means"] = float(np.mean(out["group_means"]))
    if out["F"] is not None:
        perm = permutation_p(gs)
        out.update(F_p=perm["p"], F_p_method=perm["method"])
    else:
        out.update(F_p=None, F_p_method=None)
    return out
