"""Test 1's 60 T depths grouped by the SPH field file that drove them (docs/results.md § Which bits
decide a test-1 record).

    python docs/results/test1_field_realisations/summarise.py > docs/results/test1_field_realisations/summary.json

(and records.png beside it).

Reads the committed metrics.json of each record below. A group is one field file (one
realisation of the flume: the same configs, compiled for another target); the records in it
differ in the bed (seed) or, with the same seed, in the bits of the bed or DEM stage. Prints per
group n, mean, sample standard deviation; the within-field (pooled) and between-field standard
deviations (one-way random effects, Searle's n0 for unequal groups); and the one-way F statistic
with its exact permutation p-value (every deal of the records into groups of these sizes), for the
three fields and for this host's two alone, all from `analysis.realisations` (which `python -m
analysis table` uses for the same numbers in its ensembles); and, bed by bed (the same bed file and
DEM on this host), the relative change the no-FMA field makes, with the exact sign-flip p-value of
its mean.

`python -m analysis table --labels dir --inputs <the 14 metrics.json> --out T.csv` gives the same
pooled numbers in `T.ensembles.csv`, the groups found from the records themselves (the two AVX-512
field files are one flow, made again bit for bit)."""
import json
from pathlib import Path

import numpy as np

from analysis import realisations

R = Path(__file__).resolve().parents[1]
B = "xie1_60T_kn16_calibrated_closure_prog25_flatbed"
MEASURED = 0.013                                   # Xie (1981) test 1, paper Table 2 (REFERENCE X2)
GROUPS = {
    "znver4 field (AVX-512, FMA)": [f"{B}_farwall", f"{B}_seed2"],
    "znver3 field (AVX2, FMA)": [f"{B}_znver3", f"{B}_znver3_demnofma", f"{B}_znver3_bednofma",
                                 f"{B}_seed3", f"{B}_seed4", f"{B}_seed5", f"{B}_znver3_seed2"],
    "no-FMA field (AVX2 or SSE2, no FMA)": [f"{B}_fieldnofma", f"{B}_fieldnofma_seed2",
                                            f"{B}_fieldnofma_seed3", f"{B}_fieldnofma_seed4",
                                            f"{B}_fieldnofma_seed5"],
}


# the same bed file and DEM code on this host (znver3), only the field differs: seed -> (FMA, no-FMA)
PAIRS = {1: (f"{B}_znver3", f"{B}_fieldnofma"), 2: (f"{B}_znver3_seed2", f"{B}_fieldnofma_seed2"),
         3: (f"{B}_seed3", f"{B}_fieldnofma_seed3"), 4: (f"{B}_seed4", f"{B}_fieldnofma_seed4"),
         5: (f"{B}_seed5", f"{B}_fieldnofma_seed5")}


def zs(name):
    p = R / name / "metrics.json"
    return json.loads(p.read_text())["bed"]["Zs_m"] if p.exists() else None


def main():
    out, groups = {"measured_Zs_m": MEASURED, "groups": {}}, []
    for label, names in GROUPS.items():
        recs = {n: zs(n) for n in names}
        v = np.array([z for z in recs.values() if z is not None])
        groups.append(v)
        out["groups"][label] = dict(
            records={n: z for n, z in recs.items() if z is not None},
            missing=[n for n, z in recs.items() if z is None], n=int(v.size),
            mean=float(v.mean()), std=float(v.std(ddof=1)) if v.size > 1 else None,
            error_of_mean_vs_measured=float(v.mean() / MEASURED - 1))
    st = realisations.one_way(groups)
    perm = realisations.permutation_p(groups)
    allv = np.concatenate(groups)
    means = np.array(st["group_means"])
    out.update(
        n_records=int(allv.size), n_fields=len(groups),
        within_field_std=st["std_within"], between_field_std=st["std_between"],
        F=st["F"], F_permutation_p=perm["p"], F_permutation_method=perm["method"],
        mean_of_field_means=float(means.mean()),
        error_of_mean_of_field_means_vs_measured=float(means.mean() / MEASURED - 1),
        all_records_mean=float(allv.mean()), all_records_std=float(allv.std(ddof=1)))
    # this host's two fields alone (every stage but the fluid the same code and machine)
    out.update(this_host_F=realisations.one_way(groups[1:])["F"],
               this_host_F_permutation_p=realisations.permutation_p(groups[1:])["p"])
    # paired by bed: the relative change the no-FMA field makes, and the exact sign-flip p-value
    rel = np.array([zs(b) / zs(a) - 1 for a, b in PAIRS.values()])
    signs = np.array(np.meshgrid(*[[1, -1]] * rel.size)).reshape(rel.size, -1).T
    flips = np.abs((signs * rel).mean(axis=1)) >= abs(rel.mean()) - 1e-15
    out["paired_by_bed"] = dict(
        seeds=list(PAIRS), relative_change=[float(r) for r in rel], mean=float(rel.mean()),
        std=float(rel.std(ddof=1)), sign_flip_p=float(flips.mean()))
    print(json.dumps(out, indent=1))
    figure(groups, Path(__file__).with_name("records.png"))


def figure(groups, path):
    """The records by field file, Xie's depth and its ±15 % band (goal 7)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.0, 3.2))
    ax.axhspan(0.85 * MEASURED * 100, 1.15 * MEASURED * 100, color="0.9", label="Xie ±15 %")
    ax.axhline(MEASURED * 100, color="k", lw=1, label="Xie (1981) 1.3 cm")
    for i, (label, g) in enumerate(zip(GROUPS, groups)):
        x = i + np.linspace(-0.12, 0.12, g.size)
        ax.plot(x, g * 100, "o", ms=5)
        ax.plot([i - 0.25, i + 0.25], [g.mean() * 100] * 2, "k-", lw=2)
    ax.set_xticks(range(len(GROUPS)), [lab.replace(" (", "\n(") for lab in GROUPS], fontsize=7)
    ax.set_ylabel("Zs,m at 60 T (cm)")
    ax.set_title("Xie test 1: records by SPH field file (bar: mean)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
