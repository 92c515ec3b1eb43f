"""Analysis end to end on a known-answer synthetic case (analysis/synthetic_case.py): the CLI
`case`, `table`, `export-paraview`, `animate`, `bedflux`; the numbers against the prescribed bed,
streaming and grains; figure and animation files; the ParaView round trip; bad input."""
import csv
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import meshio
import netCDF4
import numpy as np
import pytest

from analysis import cli, synthetic_case, wave_theory
from analysis.paraview import read_pvd

CASE = {"name": "xie1", "T": 1.17, "H": 0.05, "h": 0.30, "measured_Zs_m": 0.013,
        "measured_profile": {"x": [0.1, 0.43, 0.86], "z": [0.004, -0.013, 0.006]}}
OPTS = {"animation_frames": 5}
FIGS = ["fig04", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13", "fig14", "fig15", "fig15b",
        "fig16"]


def run_cli(argv, capsys):
    rc = cli.main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("inputs")
    info = synthetic_case.write_case_inputs(CASE, d, periods=4.0)
    return d, info


@pytest.fixture(scope="module")
def case_run(inputs, tmp_path_factory):
    d, info = inputs
    out = tmp_path_factory.mktemp("out") / "xie1"
    rc = cli.main(["case", "--case-json", json.dumps(CASE), "--fluid", info["fluid"], "--sediment",
                   info["sediment"], "--bed", info["bed"], "--options-json", json.dumps(OPTS),
                   "--out-dir", str(out)])
    assert rc == 0
    return out, json.loads((out / "metrics.json").read_text()), info


def _expected_bed(info):
    """Zs,m and the x of the deepest scour from the prescribed surface (synthetic_case docstring)."""
    T, L, A, t0, t1 = CASE["T"], info["L"], info["amplitude"], info["t0"], info["t_end"]
    t = np.arange(t0, t1 + 1e-9, T / 8)
    xs = np.linspace(L / 8, 3 * L / 8, 20001)
    shape = -synthetic_case.surface(xs, 1.0, L)
    a = A * np.sqrt((t - t0) / (t1 - t0))
    final = t > t1 - T + 1e-9 * T          # (t_end − T, t_end]: each phase once
    return float(np.mean(a[final]) * shape.max()), float(xs[np.argmax(shape)])


def test_case_metrics_match_the_prescribed_answers(case_run):
    out, m, info = case_run
    L, D, H = info["L"], info["diameter"], CASE["H"]
    b = m["bed"]
    zs_expected, x_expected = _expected_bed(info)
    # bed of discs: z_b follows the surface to 0.15 D (test_analysis_theory_bed)
    assert b["Zs_m"] == pytest.approx(zs_expected, abs=0.15 * D)
    assert b["x_Zs_final"] == pytest.approx(x_expected, abs=3 * 2 * D)
    assert b["deepest_scour_x"] == pytest.approx(x_expected, abs=3 * 2 * D)
    assert b["first_hole_x"] == pytest.approx(x_expected, abs=3 * 2 * D)
    assert b["deposition_x"] < 3 * 2 * D                        # the antinode at the wall
    assert b["pattern_period_over_L"] == pytest.approx(0.5, rel=0.03)
    assert b["pattern"]["extrema_period"] == pytest.approx(L / 2, rel=0.05)
    # an intact lattice bed has no fall-through of its surface (bed.solid_above_surface)
    ft = b["surface_fall_through"]
    assert ft["snapshots"] == 0 and ft["scour_window_t_over_T"] is None
    assert ft["max_solid_above_diameters"] < ft["threshold_diameters"]   # 1.2 D: the grains placed above the bed (sheet, saltation, suspension)
    # flanks of the first hole: the prescribed surface's steepest |dz/dx| on each side (wall: from
    # x = 0; sea: to the hole + 3L/8, past the antinode bar at L/2) and its crest over the hole
    a_final = zs_expected / float(-synthetic_case.surface(x_expected, 1.0, L))
    for side, (x0, x1) in (("wall", (0.0, x_expected)), ("sea", (x_expected, x_expected + 0.375 * L))):
        xs = np.linspace(x0, x1, 4001)
        zs = a_final * synthetic_case.surface(xs, 1.0, L)
        fl = b["first_hole_flanks"][side]
        assert fl["steepest"] == pytest.approx(np.max(np.abs(np.gradient(zs, xs))), rel=0.03)
        assert fl["crest_height"] == pytest.approx(zs.max() - zs.min(), abs=0.3 * D)
    # Zs ∝ t^0.5 by construction: the fit on the per-snapshot series recovers the exponent
    assert b["power_law_instantaneous"]["b"] == pytest.approx(0.5, abs=0.03)
    # the equilibrium fit is recorded; Zs ∝ t^0.5 still grows at the end of the record, so the
    # known answer is "no equilibrium identified" and no S_eq
    sat = b["saturation"]
    assert sat["n"] > 3 and sat["tau_fit"] > 0
    assert sat["identified"] is False and b["S_eq"] is None, sat
    # a synthetic file represents no lab grain: no bed clock, no lab time scale
    assert b["bed_clock_factor"] is None and b["T_s_lab_periods"] is None
    # the period-averaged series: trailing one-period mean of the prescribed a(t) (bed.py docstring)
    T, L, A, t0, t1 = CASE["T"], info["L"], info["amplitude"], info["t0"], info["t_end"]
    with open(out / "scour_time.csv") as fh:
        st = list(csv.DictReader(fh))
    ts = np.array([float(r["t"]) for r in st])
    a = A * np.sqrt((ts - t0) / (t1 - t0))
    shape_max = zs_expected / np.mean(a[ts > t1 - T + 1e-9 * T])
    pm = np.array([np.mean(a[(ts > tt - T + 1e-9 * T) & (ts <= tt)]) for tt in ts]) * shape_max
    np.testing.assert_allclose([float(r["Zs_period_mean"]) for r in st], pm, atol=0.15 * D)
    assert float(st[-1]["Zs_period_mean"]) == pytest.approx(b["Zs_m"], rel=1e-7)
    assert b["relative_error_vs_measured"] == pytest.approx(b["Zs_m"] / 0.013 - 1, rel=1e-9)
    # the floor: the lattice's bottom grains are the fixed ones, 4 rows of sqrt(3) D and the mean
    # column stagger sqrt(3) D / 4 under the flat initial surface (synthetic.lattice_bed), so the
    # free thickness is sqrt(3) D (n_rows - 3/4) to z_b's 0.15 D; what is left under the hole at the end
    # is that less Zs,m (the initial surface is flat)
    free = math.sqrt(3) * D * (5 - 0.75)
    assert b["free_thickness_in_scour_window"] == pytest.approx(free, abs=0.2 * D)
    assert b["floor_clearance_final"] == pytest.approx(free - b["Zs_m"], abs=0.3 * D)
    assert b["floor_clearance_final_diameters"] == pytest.approx(b["floor_clearance_final"] / D, rel=1e-9)
    assert b["free_thickness_needed_for_measured"] == pytest.approx(0.013 + 5 * D, rel=1e-12)
    # 0.0294 m of grains cannot show a 1.3 cm hole with a 5 D mobile layer under it
    assert m["checks"]["bed_deep_enough_for_measured_Zs_m"] is False
    w = m["wave"]
    assert w["xie_formula_Zs_m"] == pytest.approx(0.01350, abs=1e-5)                  # REFERENCE X1
    assert w["L"] == pytest.approx(1.7118, rel=1e-4)
    f = m["fluid"]
    assert f["streaming_ratio"] == pytest.approx(info["streaming_factor"], abs=2e-3)   # 0.7 × S1
    assert f["direction_agreement"] == 1.0
    assert f["fig4_point"]["amplitude_ratio"] == pytest.approx(1.0, abs=2e-3)
    t = m["transport"]
    assert t["suspended_ratio_cycle_mean"] == pytest.approx(0.5, abs=1e-6)
    assert t["turbulent_dispersion"] == "none"      # a file without the attribute
    with open(out / "suspended_cycle.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 12
    assert all(abs(float(r["suspended_ratio"]) - 0.5) < 1e-6 for r in rows if r["suspended_ratio"])
    with open(out / "modes.csv") as fh:
        last = list(csv.DictReader(fh))[-1]
    assert (int(last["sheet"]), int(last["saltation"]), int(last["suspended"])) == (6, 3, 4)
    assert m["checks"]["X3_deepest_scour_in_L8_3L8"] and m["checks"]["S1_streaming_toward_antinodes"]
    assert m["checks"]["issue5_pattern_period_L2_pm10pct"] is True      # the pattern is L/2 by construction
    assert m["inputs"]["sediment"]["stage"] == "sediment"


def test_reference_checks_at_their_bounds():
    """case.reference_checks against the targets' own bounds: X3 the first hole in [L/8, 3L/8];
    the pattern period L/2 ± 15 % (REFERENCE X4) and ± 10 % (issue 5, goal 7), so 0.53 L passes
    both, 0.56 L only X4 and 0.60 L neither; Zs,m −20 % of measured passes X2 (±30 %) but not goal 7
    (±15 %); what cannot be measured is None or absent, not False."""
    from analysis.case import reference_checks
    L = 2.0

    def bed(hole_x, pp, err, covers=True):
        return dict(first_hole_x=hole_x, bed_covers_L8_to_3L8=covers, pattern_period_over_L=pp,
                    relative_error_vs_measured=err, free_thickness_needed_for_measured=0.03,
                    free_thickness_in_scour_window=0.04)

    ck = reference_checks(bed(0.5, 0.53, -0.20), {"streaming_ratio": 0.8}, L)
    assert ck == {"X3_deepest_scour_in_L8_3L8": True, "X4_pattern_period_L2_pm15pct": True,
                  "issue5_pattern_period_L2_pm10pct": True, "X2_Zs_m_within_30pct_of_measured": True,
                  "issue5_Zs_m_within_15pct_of_measured": False, "bed_deep_enough_for_measured_Zs_m": True,
                  "S1_streaming_toward_antinodes": True, "S1_streaming_within_factor_2": True}
    ck = reference_checks(bed(0.76, 0.56, 0.10), None, L)
    assert (ck["X3_deepest_scour_in_L8_3L8"], ck["X4_pattern_period_L2_pm15pct"],
            ck["issue5_pattern_period_L2_pm10pct"], ck["issue5_Zs_m_within_15pct_of_measured"]) == \
        (False, True, False, True)
    assert "S1_streaming_toward_antinodes" not in ck
    ck = reference_checks(bed(0.24, 0.60, None, covers=False), None, L)
    assert ck["X3_deepest_scour_in_L8_3L8"] is None and ck["X4_pattern_period_L2_pm15pct"] is False
    assert ck["issue5_pattern_period_L2_pm10pct"] is False and "X2_Zs_m_within_30pct_of_measured" not in ck
    assert reference_checks(bed(0.5, None, 0.0), None, L)["issue5_pattern_period_L2_pm10pct"] is None
    assert reference_checks(None, None, L) == {}


def test_case_writes_every_figure_and_the_animation(case_run):
    out, m, _ = case_run
    for key in FIGS:
        assert key in m["figures"], (key, m["not_drawn"].get(key))
        for rel in m["figures"][key]:
            p = out / rel
            assert p.stat().st_size > 1000 and p.suffix in (".png", ".pdf")
    assert "fig06" in m["not_drawn"]                                  # needs the bed-flux runs
    from PIL import Image
    with Image.open(out / m["figures"]["animation"][0]) as im:
        assert im.format == "GIF" and 2 <= im.n_frames <= OPTS["animation_frames"]
    for name in ("bed_profile", "scour_time", "streaming", "suspended_cycle", "fluid_cycle_L8",
                 "sediment_velocity_grid", "modes"):
        assert (out / f"{name}.csv").exists()
    assert not out.with_name(out.name + ".part").exists()


def test_fluid_only_case_says_what_is_not_drawn(inputs, tmp_path, capsys):
    d, info = inputs
    out = tmp_path / "fluid_only"
    rc, _, err = run_cli(["case", "--case-json", json.dumps(CASE), "--fluid", info["fluid"],
                          "--options-json", json.dumps({"animation": False, "figure_formats": ["png"]}),
                          "--out-dir", str(out)], capsys)
    assert rc == 0, err
    m = json.loads((out / "metrics.json").read_text())
    assert "bed" not in m and m["not_drawn"]["fig07"] == "no sediment file given"
    assert "fig04" in m["figures"] and "fig15" in m["figures"]


def test_table_across_cases_and_cross_case_figures(case_run, tmp_path, capsys):
    out, m, _ = case_run
    other = tmp_path / "xie1b"
    shutil.copytree(out, other)
    # the copy stands for a metrics.json older than the flank metric: the table computes the flanks
    # from its bed_profile.csv, and must find the first run's own numbers
    # (and it carries an equilibrium of 2 cm, so that S_eq/A is checked with a known value)
    # (another set: its own sediment file, so another creation stamp)
    m2 = dict(m, run="xie1/other_set", bed=dict({k: v for k, v in m["bed"].items() if k != "first_hole_flanks"},
                                                S_eq=0.02),
              inputs=dict(m["inputs"], sediment=dict(m["inputs"]["sediment"], created="2026-12-25T00:00:01+00:00")))
    (other / "metrics.json").write_text(json.dumps(m2))
    table = tmp_path / "table.csv"
    rc, stdout, err = run_cli(["table", "--inputs", str(out / "metrics.json"), str(other / "metrics.json"),
                               "--out", str(table), "--fig-dir", str(tmp_path / "figs"),
                               "--figure-formats", "png"], capsys)
    assert rc == 0, err
    with open(table) as fh:
        rows = list(csv.DictReader(fh))
    assert [r["run"] for r in rows] == ["xie1/sediment", "xie1/other_set"]
    assert [r["case"] for r in rows] == ["xie1", "xie1"]
    assert float(rows[0]["Zs_m"]) == pytest.approx(m["bed"]["Zs_m"], rel=1e-5)
    assert float(rows[0]["streaming_ratio"]) == pytest.approx(m["fluid"]["streaming_ratio"], rel=1e-5)
    for side in ("wall", "sea"):
        own = m["bed"]["first_hole_flanks"][side]["steepest"]
        assert float(rows[0][f"flank_steepest_{side}"]) == pytest.approx(own, rel=1e-5)
        # from the CSV's printed profile (6 significant digits), the same to 1e-3
        assert float(rows[1][f"flank_steepest_{side}"]) == pytest.approx(own, rel=1e-3)
    # the node excursion A = H/sinh(kh) (REFERENCE §1: 37.4 mm for test 1) and the depths over it
    A = m["wave"]["H"] / math.sinh(m["wave"]["kh"])
    assert float(rows[0]["node_excursion"]) == pytest.approx(A, rel=1e-6)
    assert float(rows[0]["measured_Zs_m_over_A"]) == pytest.approx(0.013 / A, rel=1e-6)
    assert float(rows[1]["S_eq_over_A"]) == pytest.approx(0.02 / A, rel=1e-6)
    # the synthetic record identifies no equilibrium (above), so its S_eq/A cell is empty
    assert m["bed"]["S_eq"] is None and rows[0]["S_eq_over_A"] == ""
    for key in ("fig08", "fig09", "fig10", "fig15", "fig16"):
        assert (tmp_path / "figs" / f"{key}.png").exists() and not (tmp_path / "figs" / f"{key}.pdf").exists()
    # the trend file: one case only, so no slope (said, not fitted)
    trend = json.loads((tmp_path / "table.trend.json").read_text())
    assert trend["xie"] == {"a": 0.4, "p": 1.35}
    assert "p" not in trend["S_eq_over_H"] and "reason" in trend["S_eq_over_H"]
    assert "appears more than once" in next(iter(trend["Zs_m_over_H"].values()))["reason"]
    assert json.loads(stdout)["trend"] == str(tmp_path / "table.trend.json")
    rc, _, err = run_cli(["table", "--inputs", str(out / "metrics.json"), str(out / "metrics.json"),
                          "--out", str(tmp_path / "t2.csv")], capsys)
    assert rc == 2 and "given more than once" in err


def test_kh_trend_fit_recovers_a_known_law_and_its_uncertainty():
    """Q = a / sinh(kh)^p (the form of Xie's S/H = 0.4/sinh(kh)^1.35, REFERENCE X1): exact points
    give a and p to 1e-12 and zero standard error; noisy points give an interval that holds the
    true p and a t-based width (3 points: 1 dof, t = 12.706)."""
    from analysis.table import power_fit_in_sinh_kh, kh_trend
    kh = np.array([1.1012, 0.9415, 0.7860, 0.6274])          # Xie tests 1-4 (REFERENCE W2)
    f = power_fit_in_sinh_kh(kh, 0.4 / np.sinh(kh) ** 1.35)
    assert f["a"] == pytest.approx(0.4, rel=1e-12) and f["p"] == pytest.approx(1.35, rel=1e-12)
    assert f["p_se"] < 1e-10 and f["xie_p_in_ci95"] and f["n"] == 4 and f["dof"] == 2
    # one multiplicative error of known size on the middle of three points: the residual and the
    # slope error follow from the formulas of simple regression
    x3 = kh[[0, 2, 3]]
    q = 0.5 / np.sinh(x3) ** 0.5 * np.array([1.0, 1.05, 1.0])
    g = power_fit_in_sinh_kh(x3, q)
    xs = np.log(np.sinh(x3))
    A = np.vstack([np.ones(3), xs]).T
    coef, res, *_ = np.linalg.lstsq(A, np.log(q), rcond=None)
    se = np.sqrt(res[0] / 1 / np.sum((xs - xs.mean()) ** 2))
    assert g["p"] == pytest.approx(-coef[1], rel=1e-12) and g["p_se"] == pytest.approx(se, rel=1e-12)
    assert g["p_ci95"][1] - g["p"] == pytest.approx(12.706 * se, rel=1e-9)
    assert g["p_ci95"][0] < 0.5 < g["p_ci95"][1]
    # too few points or one kh only: a reason, no numbers
    assert "at least 3" in power_fit_in_sinh_kh(kh[:2], [0.3, 0.4])["reason"]
    assert "one kh" in power_fit_in_sinh_kh([0.8, 0.8, 0.8], [0.3, 0.4, 0.5])["reason"]
    # selection: identified equilibria only, the longest record of each case
    rows = [dict(run=f"xie{i}/r{d}", case=f"xie{i}", kh=k, S_eq_over_H=0.4 / np.sinh(k) ** 1.35
                 * (1.0 if d == 180 else 3.0), S_eq_identified=True, duration_periods=d,
                 Zs_m_over_H=0.3 / np.sinh(k) ** 0.5 * d / 60)
            for i, k in zip((1, 2, 3, 4), kh) for d in (120, 180)]
    rows[3]["duration_periods"] = 179.998      # a record's length as its step count gives it
    rows[5]["duration_periods"] = 180.002
    rows.append(dict(run="xie2/unidentified", case="xie2", kh=kh[1], S_eq_over_H=9.0,
                     S_eq_identified=False, duration_periods=240, Zs_m_over_H=None))
    t = kh_trend(rows)
    assert t["S_eq_over_H"]["runs"] == ["xie1/r180", "xie2/r180", "xie3/r180", "xie4/r180"]
    assert t["S_eq_over_H"]["p"] == pytest.approx(1.35, rel=1e-12)
    assert list(t["Zs_m_over_H"]) == ["120T", "180T"]
    assert t["Zs_m_over_H"]["120T"]["p"] == pytest.approx(0.5, rel=1e-12)
    assert t["Zs_m_over_H"]["180T"]["a"] == pytest.approx(0.9, rel=1e-12)


def _realisation(m, run, seed, zs, friction=0.55, field=None, flow=1.0):
    """A copy of one run's metrics.json as another bed realisation: its own bed seed, sediment
    friction and Zs,m (the provenance records the settings: analysis.table.setup_of) and its own
    sediment file (creation stamp from the label); ``field`` (created, host_cpu): the fluid file made
    again elsewhere, the same settings; ``flow`` ≠ 1: another realisation of the flow (the analysis
    reads another streaming ratio from it: analysis.table.fluid_bits_of)."""
    inputs = dict(m["inputs"])
    if field:
        inputs["fluid"] = dict(inputs["fluid"], created=field[0],
                               environment_json=json.dumps({"host_cpu": field[1]}))
    inputs["bed"] = dict(inputs.get("bed") or {}, config_json=json.dumps(
        {"bed": {"seed": seed, "thickness": 0.04, "x0": 0.0}, "grain": {"diameter": 0.004}}))
    inputs["sediment"] = dict(inputs.get("sediment") or {}, git_commit="abcdef0123",
                              created=f"2026-12-25T00:00:00 {run}",
                              config_json=json.dumps({"contact": {"friction": friction}}))
    fluid = dict(m["fluid"], streaming_ratio=m["fluid"]["streaming_ratio"] * flow)
    return dict(m, run=run, inputs=inputs, fluid=fluid,
                bed=dict(m["bed"], Zs_m=zs, Zs_m_over_H=zs / CASE["H"]))


def test_bed_realisations_of_one_setup_are_one_ensemble(case_run, tmp_path, capsys):
    """Runs that differ only in bed.seed are one setup: one row of <table>.ensembles.csv with the
    mean, sample standard deviation and range of Zs,m, the mean's error against Xie's 1.3 cm
    (REFERENCE X2) and the ±15 % verdict (issue 5) for the mean and for every bed; another
    friction is another setup; the trend refuses a case that is there twice other than as
    realisations of one setup, or one result twice (the same seed and Zs,m). A seed whose bed or
    DEM was compiled for another target, with another result, is another record of the setup."""
    out, m, _ = case_run
    zs = {1: 0.011, 2: 0.013, 3: 0.0145}                 # errors −15.4 %, 0, +11.5 %
    runs = [_realisation(m, f"xie1/s{s}", s, z, field=("2026-12-25T02:14:14+00:00", "znver3")
                         if s == 3 else None) for s, z in zs.items()]
    runs.append(_realisation(m, "xie1/mu03", 1, 0.02, friction=0.3))
    runs.append(_realisation(m, "xie1/s1_again", 1, 0.011))          # seed 1's result again: a duplicate
    runs.append(_realisation(m, "xie1/s1_nofma", 1, 0.012))          # seed 1, DEM for another target
    paths = []
    for r in runs:
        d = tmp_path / r["run"].replace("/", "_")
        d.mkdir()
        (d / "metrics.json").write_text(json.dumps(r))
        paths.append(str(d / "metrics.json"))

    def table(ps, name):
        rc, _, err = run_cli(["table", "--inputs", *ps, "--out", str(tmp_path / f"{name}.csv")], capsys)
        assert rc == 0, err
        with open(tmp_path / f"{name}.ensembles.csv") as fh:
            ens = list(csv.DictReader(fh))
        return ens, json.loads((tmp_path / f"{name}.trend.json").read_text())

    ens, trend = table(paths[:4], "four")
    assert [e["n_beds"] for e in ens] == ["3", "1"]
    assert ens[0]["runs"] == "xie1/s1;xie1/s2;xie1/s3" and ens[0]["bed_seeds"] == "1;2;3"
    assert ens[0]["git_commits"] == "abcdef0"
    # bed 3 was driven by a field made again on another host: the same setup, a second field file
    host = json.loads(m["inputs"]["fluid"]["environment_json"])
    assert ens[0]["n_fluid_files"] == "2" and ens[1]["n_fluid_files"] == "1"
    # ... whose fluid results are the first file's to every digit: one flow, made again bit for bit
    assert ens[0]["n_fluid_realisations"] == "1"
    assert ens[0]["fluid_compile_targets"] == ";".join(sorted({host["codegen_cpu"], "znver3"}))
    v = np.array(list(zs.values()))
    assert float(ens[0]["Zs_m_mean"]) == pytest.approx(v.mean(), rel=1e-5)
    assert float(ens[0]["Zs_m_std"]) == pytest.approx(v.std(ddof=1), rel=1e-5)
    assert (float(ens[0]["Zs_m_min"]), float(ens[0]["Zs_m_max"])) == pytest.approx((0.011, 0.0145))
    assert float(ens[0]["error_of_mean_vs_measured"]) == pytest.approx(v.mean() / 0.013 - 1, rel=1e-4)
    assert float(ens[0]["error_min_vs_measured"]) == pytest.approx(0.011 / 0.013 - 1, rel=1e-4)
    # the mean is within ±15 % of Xie, the first bed (−15.4 %) is not
    assert (ens[0]["mean_within_15pct"], ens[0]["every_bed_within_15pct"]) == ("True", "False")
    assert ens[1]["runs"] == "xie1/mu03" and ens[1]["Zs_m_std"] == ""
    assert ens[1]["setup"] != ens[0]["setup"]
    (length, fit), = trend["Zs_m_over_H"].items()
    assert "more than once" in fit["reason"] and "bed realisations" in fit["reason"]
    # the three beds alone: one point (their mean), named as an ensemble
    _, trend = table(paths[:3], "three")
    fit = trend["Zs_m_over_H"][length]
    assert fit["ensembles"] == {"xie1": 3} and fit["n"] == 1 and "at least 3" in fit["reason"]
    # one result twice is a duplicate, not a realisation: named in the ensemble, refused by the trend
    ens, trend = table([paths[0], paths[4]], "twice")
    assert "more than once" in trend["Zs_m_over_H"][length]["reason"]
    assert ens[0]["same_bits_twice"] == "xie1/s1=xie1/s1_again" and ens[0]["n_records"] == "2"
    # the same seed with another result (its DEM compiled for another target) is another record
    ens, trend = table([paths[0], paths[1], paths[5]], "nofma")
    assert (ens[0]["n_beds"], ens[0]["n_records"], ens[0]["same_bits_twice"]) == ("2", "3", "")
    assert trend["Zs_m_over_H"][length]["ensembles"] == {"xie1": 3}
    # one field: no decomposition by flow; the cells are empty
    assert ens[0]["n_fluid_realisations"] == "1" and ens[0]["fluid_realisation_F"] == ""


def test_one_set_from_several_hosts_is_pooled_by_flow(case_run, tmp_path, capsys):
    """One sediment set made on two hosts (its label repeats): refused with case/set labels and a
    hint, pooled with ``--labels dir``; the ensemble splits the records by the flow that drove them
    (two field realisations), with the mean of the flows' means, the pooled within-flow and the
    random-effects between-flow spread and F with its exact permutation p-value, each against the
    one-way formulas (analysis.realisations) evaluated here by hand. The same sediment file analysed
    twice is refused."""
    out, m, _ = case_run
    host_a = {1: 0.0128, 2: 0.0139}                               # flow A, beds 1-2
    host_b = {1: 0.0160, 2: 0.0168, 3: 0.0155}                    # flow B, beds 1-3
    paths = []
    for host, flow, zs in (("a", 1.0, host_a), ("b", 1.02, host_b)):
        for seed, z in zs.items():
            # host A's second file reads the same flow to the last bits only (numpy's SIMD sums on
            # another host): one flow all the same
            r = _realisation(m, f"xie1/kn16_seed{seed}", seed, z,
                             flow=1.0 + 1e-14 if (host, seed) == ("a", 2) else flow,
                             field=(f"2026-12-2{1 if host == 'a' else 5}T00:00:00+00:00", host))
            r["inputs"]["sediment"]["created"] += host
            d = tmp_path / f"{host}_seed{seed}"
            d.mkdir()
            (d / "metrics.json").write_text(json.dumps(r))
            paths.append(str(d / "metrics.json"))
    rc, _, err = run_cli(["table", "--inputs", *paths, "--out", str(tmp_path / "t.csv")], capsys)
    assert rc == 2 and "appear more than once" in err and "--labels dir" in err
    rc, _, err = run_cli(["table", "--labels", "dir", "--inputs", *paths, "--out", str(tmp_path / "t.csv")],
                         capsys)
    assert rc == 0, err
    with open(tmp_path / "t.csv") as fh:
        assert [r["run"] for r in csv.DictReader(fh)] == ["a_seed1", "a_seed2", "b_seed1", "b_seed2", "b_seed3"]
    with open(tmp_path / "t.ensembles.csv") as fh:
        (e,) = list(csv.DictReader(fh))
    assert (e["n_beds"], e["n_records"], e["n_fluid_files"], e["n_fluid_realisations"]) == ("3", "5", "2", "2")
    assert e["records_per_fluid_realisation"] == "2;3"
    a, b = np.array(list(host_a.values())), np.array(list(host_b.values()))
    allv = np.concatenate([a, b])
    msw = (((a - a.mean()) ** 2).sum() + ((b - b.mean()) ** 2).sum()) / (5 - 2)
    msb = (2 * (a.mean() - allv.mean()) ** 2 + 3 * (b.mean() - allv.mean()) ** 2) / (2 - 1)
    n0 = (5 - (4 + 9) / 5) / (2 - 1)
    mm = (a.mean() + b.mean()) / 2
    assert float(e["Zs_m_mean_of_fluid_realisation_means"]) == pytest.approx(mm, rel=1e-5)
    assert float(e["error_of_fluid_realisation_means_vs_measured"]) == pytest.approx(mm / 0.013 - 1, rel=1e-4)
    assert float(e["Zs_m_std_within_fluid_realisation"]) == pytest.approx(np.sqrt(msw), rel=1e-5)
    assert float(e["Zs_m_std_between_fluid_realisations"]) == pytest.approx(np.sqrt((msb - msw) / n0), rel=1e-5)
    assert float(e["fluid_realisation_F"]) == pytest.approx(msb / msw, rel=1e-5)
    # 10 ways to deal five records 2 + 3; only the observed split (host A's two lowest) reaches its F
    assert e["fluid_realisation_F_p_method"] == "exact" and float(e["fluid_realisation_F_p"]) == pytest.approx(0.1)
    # the mean of all five is +15.4 % (outside ±15 %), the mean of the flows' means +13.3 % (inside)
    assert (e["mean_within_15pct"], e["fluid_realisation_means_within_15pct"]) == ("False", "True")
    # one sediment file analysed twice (another directory, the same provenance): the same record twice
    d = tmp_path / "a_seed1_reanalysed"
    shutil.copytree(Path(paths[0]).parent, d)
    rc, _, err = run_cli(["table", "--labels", "dir", "--inputs", paths[0], str(d / "metrics.json"),
                          "--out", str(tmp_path / "t3.csv")], capsys)
    assert rc == 2 and "analyse one sediment file" in err and "a_seed1_reanalysed" in err


def test_cross_case_figures_draw_an_ensemble_as_its_mean_and_range(case_run, tmp_path, monkeypatch):
    """Three bed realisations of one setup beside one run of another (friction 0.3): the figures
    get one entry for the ensemble (its mean profile with the range of its runs, Fig. 9's mean ± one
    standard deviation with every run as a small mark, the mean Zs(t) with its range) and one for
    the single run. The realisations' final beds are the first one's raised by 0, 3 and 6 mm, so
    the mean is +3 mm and the range 0 to +6 mm (in H) everywhere."""
    from analysis import figures
    from analysis.table import cross_case_figures, load_metrics
    out, m, _ = case_run
    H = CASE["H"]
    paths = []
    for k, (name, seed, zs, mu) in enumerate((("s1", 1, 0.011, 0.55), ("s2", 2, 0.013, 0.55),
                                              ("s3", 3, 0.0145, 0.55), ("mu03", 1, 0.02, 0.3))):
        d = tmp_path / name
        shutil.copytree(out, d)
        (d / "metrics.json").write_text(json.dumps(_realisation(m, f"xie1/{name}", seed, zs, friction=mu)))
        with open(d / "bed_profile.csv") as fh:
            rows = list(csv.DictReader(fh))
        for r in rows:                                  # (an empty cell is a bin without grains)
            r["zb_final"] = repr(float(r["zb_final"]) + 0.003 * k) if r["zb_final"] else ""
        with open(d / "bed_profile.csv", "w", newline="") as fh:
            wr = csv.DictWriter(fh, list(rows[0]))
            wr.writeheader()
            wr.writerows(rows)
        paths.append(d / "metrics.json")
    got = {}
    for key in ("fig08_profiles", "fig09_max_scour", "fig10_scour_development", "fig15_streaming_and_bed"):
        monkeypatch.setattr(figures, key, lambda entries, stem, _k=key, **kw: got.setdefault(_k, entries) and [])
    cross_case_figures(load_metrics(paths), tmp_path / "figs")
    prof, pts, ser = got["fig08_profiles"], got["fig09_max_scour"], got["fig10_scour_development"]
    assert [e["name"] for e in prof] == ["xie1, 4 T: mean of 3 runs", "xie1/mu03"]
    with open(out / "bed_profile.csv") as fh:
        base = list(csv.DictReader(fh))
    zb0 = np.array([(float(r["zb_final"] or "nan") - float(r["zb_initial"] or "nan")) / H for r in base])
    assert np.isfinite(zb0).sum() > 10
    np.testing.assert_allclose(prof[0]["zb_over_H"], zb0 + 0.003 / H, atol=1e-9)
    np.testing.assert_allclose(prof[0]["band"][0], zb0, atol=1e-9)
    np.testing.assert_allclose(prof[0]["band"][1], zb0 + 0.006 / H, atol=1e-9)
    assert "band" not in prof[1]
    v = np.array([0.011, 0.013, 0.0145]) / H
    assert pts[0]["members"] == pytest.approx(list(v)) and pts[0]["zs_m_over_H"] == pytest.approx(v.mean())
    assert pts[0]["std"] == pytest.approx(v.std(ddof=1)) and "members" not in pts[1]
    assert len(ser) == 2 and ser[0]["fit"] is None and ser[0]["band"] is not None
    assert [e["name"] for e in got["fig15_streaming_and_bed"]] == [prof[0]["name"], "xie1/mu03"]


def test_one_way_statistics_and_permutation_p_against_known_answers(monkeypatch):
    """analysis.realisations on layouts whose answers are known by hand: [1,2,3] | [4,5,6] has
    MS_between 13.5, MS_within 1, F 13.5, n0 3; of its 20 deals into 3 + 3 two (the observed one and
    its mirror) separate the groups fully, so the exact p is 0.1; 14 records into 2 + 7 + 5 can be
    dealt 72,072 ways; random deals (forced by a low limit) give p near the exact one; constant
    groups have no F."""
    from analysis import realisations as R
    st = R.one_way([[1, 2, 3], [4, 5, 6]])
    assert (st["ms_between"], st["ms_within"], st["F"], st["n0"]) == pytest.approx((13.5, 1.0, 13.5, 3.0))
    assert st["std_between"] == pytest.approx(np.sqrt(12.5 / 3)) and st["std_within"] == pytest.approx(1.0)
    assert R.permutation_p([[1, 2, 3], [4, 5, 6]]) == dict(p=pytest.approx(0.1), method="exact", deals=20)
    assert R.n_deals([2, 7, 5]) == 72072
    rng = np.random.default_rng(3)
    g = [rng.normal(0, 1, 4), rng.normal(0.8, 1, 4), rng.normal(0.2, 1, 3)]        # 11,550 deals
    exact = R.permutation_p(g)
    assert exact["method"] == "exact"
    monkeypatch.setattr(R, "EXACT_LIMIT", 10)
    rand = R.permutation_p(g)
    assert rand["method"].startswith("20000 random") and rand["p"] == pytest.approx(exact["p"], abs=0.01)
    assert R.by_group([1.0, 1.0, 2.0, 2.0], ["a", "a", "b", "b"])["F"] is None       # no spread within
    assert R.by_group([1.0, 2.0], ["a", "a"]) is None                                 # one group
    with pytest.raises(ValueError, match="at least two groups"):
        R.one_way([[1.0, 2.0]])


def test_kh_trend_fits_the_mean_of_a_cases_bed_realisations():
    """Xie's law Q = 0.4/sinh(kh)^1.35 (REFERENCE X1) through tests 1-4, test 4 on two beds at
    0.8 and 1.2 times the law: the fit takes their mean and recovers a and p to 1e-12."""
    from analysis.table import kh_trend
    kh = [1.1012, 0.9415, 0.7860, 0.6274]                  # REFERENCE W2
    law = lambda k: 0.4 / np.sinh(k) ** 1.35                # noqa: E731
    rows = [dict(run=f"xie{i}/a", case=f"xie{i}", kh=k, Zs_m_over_H=law(k), duration_periods=60,
                 setup=f"s{i}", bed_seed=1) for i, k in zip((1, 2, 3), kh)]
    rows += [dict(run=f"xie4/seed{s}", case="xie4", kh=kh[3], Zs_m_over_H=law(kh[3]) * f,
                  duration_periods=60, setup="s4", bed_seed=s) for s, f in ((1, 0.8), (2, 1.2))]
    fit = kh_trend(rows)["Zs_m_over_H"]["60T"]
    assert fit["p"] == pytest.approx(1.35, rel=1e-12) and fit["a"] == pytest.approx(0.4, rel=1e-12)
    assert fit["n"] == 4 and fit["ensembles"] == {"xie4": 2}
    # a case without a measured depth: the pooled depths, and no verdict rather than an error
    from analysis.table import ensembles
    rows = [dict(r, H=0.055, Zs_m=r["Zs_m_over_H"] * 0.055, measured_Zs_m=None) for r in rows[3:]]
    (e,) = ensembles(rows)
    assert e["n_beds"] == 2 and e["Zs_m_mean"] == pytest.approx(law(kh[3]) * 0.055, rel=1e-12)
    assert e["error_of_mean_vs_measured"] is None and e["mean_within_15pct"] is None
    assert e["every_bed_within_15pct"] is None and e["error_min_vs_measured"] is None


def test_paraview_export_reads_back(inputs, tmp_path, capsys, monkeypatch):
    d, info = inputs
    out = tmp_path / "pv"
    rc, stdout, err = run_cli(["export-paraview", "--case-json", json.dumps(CASE), "--sediment",
                               info["sediment"], "--fluid", info["fluid"], "--every", "8", "--fluid-all",
                               "--out-dir", str(out)], capsys)
    assert rc == 0, err
    entries = read_pvd(out / "grains.pvd")
    with netCDF4.Dataset(info["sediment"]) as ds:
        t = ds["time"][:]
        assert [e[0] for e in entries] == pytest.approx(list(t[::8]), rel=1e-9)
        k = 2
        mesh = meshio.read(entries[k][1])
        np.testing.assert_allclose(mesh.points[:, 0], ds["x"][8 * k], rtol=1e-6)
        np.testing.assert_allclose(mesh.points[:, 2], ds["z"][8 * k], rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(mesh.point_data["velocity"][:, 0], ds["u"][8 * k], rtol=1e-6)
    modes = mesh.point_data["mode"]
    assert set(np.unique(modes)) <= {0, 1, 2, 3}
    assert np.sum(modes == 3) == 4 and np.sum(modes == 2) == 3 and np.sum(modes == 1) == 6
    monkeypatch.chdir(out)          # meshio's XDMF "Binary" data files are relative to the cwd
    with meshio.xdmf.TimeSeriesReader("fluid.xdmf") as r:
        pts, cells = r.read_points_cells()
        tk, pdata, _ = r.read_data(3)
    with netCDF4.Dataset(info["fluid"]) as ds:
        nz, nx = ds.dimensions["z"].size, ds.dimensions["x"].size
        assert tk == pytest.approx(float(ds["time"][24]))
        np.testing.assert_allclose(pdata["velocity"][:, 0].reshape(nz, nx), ds["u"][24], rtol=1e-6)
        np.testing.assert_allclose(pts[:, 2].reshape(nz, nx)[:, 0], ds["z"][:])
    assert cells[0].type == "quad" and len(cells[0].data) == (nz - 1) * (nx - 1)
    # default: the fluid frames of the last wave period only (frames every T/20: one cycle = 20)
    rc, stdout, err = run_cli(["export-paraview", "--case-json", json.dumps(CASE), "--fluid", info["fluid"],
                               "--out-dir", str(tmp_path / "pv2")], capsys)
    assert rc == 0, err
    assert json.loads(stdout)["fluid"]["frames"] == 20


def test_animate_and_bedflux_commands(inputs, tmp_path, capsys):
    d, info = inputs
    gif = tmp_path / "c.gif"
    rc, _, err = run_cli(["animate", "--case-json", json.dumps(CASE), "--sediment", info["sediment"],
                          "--options-json", json.dumps({"animation_frames": 3}), "--out", str(gif)], capsys)
    assert rc == 0, err
    assert gif.stat().st_size > 1000
    recs = [{"tau_star": s, "q_star": float(wave_theory.bed_flux_mpm(s))} for s in (0.2, 0.4, 0.6, 0.8)]
    (tmp_path / "flux.json").write_text(json.dumps(recs))
    rc, _, err = run_cli(["bedflux", "--inputs", str(tmp_path / "flux.json"), "--out-dir", str(tmp_path)],
                         capsys)
    assert rc == 0, err
    assert (tmp_path / "fig06.png").exists() and (tmp_path / "fig06.pdf").exists()


# ------------------------------------------------------------------------------------------ bad input
def _case_args(info, out, **over):
    args = {"--case-json": json.dumps(CASE), "--fluid": info["fluid"], "--sediment": info["sediment"],
            "--out-dir": str(out)}
    args.update(over)
    return ["case"] + [v for kv in args.items() for v in kv if kv[1] is not None]


@pytest.mark.parametrize("over,needle", [
    ({"--sediment": "/nonexistent/sed.nc"}, "sediment file /nonexistent/sed.nc: does not exist"),
    ({"--fluid": "/nonexistent/f.nc"}, "fluid field file /nonexistent/f.nc: does not exist"),
    ({"--sediment": "FLUID"}, "featureType"),                                  # foreign file
    ({"--fluid": "SEDIMENT"}, "missing global attributes"),                    # foreign file
    ({"--case-json": json.dumps(dict(CASE, T=1.32))}, "wave_T=1.17"),          # wrong case
    ({"--case-json": json.dumps(dict(CASE, Tp=1.0))}, "unknown key(s) ['Tp']"),
    ({"--case-json": json.dumps(dict(CASE, H=-0.05))}, "key 'H' = -0.05"),
    ({"--case-json": json.dumps({"T": 1.17, "h": 0.3})}, "missing required key(s) ['H']"),
    ({"--case-json": "{not json"}, "case JSON: not valid JSON"),
    ({"--options-json": json.dumps({"phase_bins": 1})}, "key 'phase_bins' = 1"),
    ({"--options-json": json.dumps({"scour_window": [0.4, 0.1]})}, "scour_window"),
])
def test_bad_input_gives_one_clear_error_and_writes_nothing(inputs, tmp_path, capsys, over, needle):
    d, info = inputs
    over = {k: (info["fluid"] if v == "FLUID" else info["sediment"] if v == "SEDIMENT" else v)
            for k, v in over.items()}
    out = tmp_path / "out"
    out.mkdir()
    (out / "metrics.json").write_text("previous result")      # an earlier output: kept on failure
    rc, stdout, err = run_cli(_case_args(info, out, **over), capsys)
    assert rc == 2
    lines = [ln for ln in err.splitlines() if ln.startswith("analysis: error:")]
    assert len(lines) == 1 and needle in lines[0], err
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]
    assert (out / "metrics.json").read_text() == "previous result"
    assert not out.with_name("out.part").exists()


def test_non_finite_grain_names_snapshot_and_particle(inputs, tmp_path, capsys):
    d, info = inputs
    bad = tmp_path / "bad.nc"
    shutil.copy(info["sediment"], bad)
    with netCDF4.Dataset(bad, "a") as ds:
        ds["z"][2, 17] = np.nan
    rc, _, err = run_cli(_case_args(info, tmp_path / "o", **{"--sediment": str(bad), "--fluid": None}), capsys)
    assert rc == 2 and "snapshot 2" in err and "particle 17" in err and "z=nan" in err
    assert not (tmp_path / "o").exists() and not (tmp_path / "o.part").exists()


def test_module_entry_point_reports_errors_in_one_line(tmp_path):
    r = subprocess.run([sys.executable, "-m", "analysis", "case", "--case-json", json.dumps(CASE),
                        "--sediment", str(tmp_path / "missing.nc"), "--out-dir", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines()[-1].startswith("analysis: error: sediment file")
    assert len([ln for ln in r.stderr.splitlines() if "error" in ln]) == 1


def test_scour_fit_from_the_csv_equals_the_case_metrics(case_run, tmp_path, capsys):
    """`scour-fit` refits Zs(t) from scour_time.csv alone (runs whose sediment file is gone) and
    gives the numbers `case` put in metrics.json; a file that is not such a CSV is refused."""
    out, m, _ = case_run
    js = tmp_path / "fits.json"
    assert cli.main(["scour-fit", "--scour-time", str(out / "scour_time.csv"),
                     "--fit-start-periods", str(m["options"]["fit_start_periods"]),
                     "--out", str(js)]) == 0
    fit = json.loads(js.read_text())[str(out / "scour_time.csv")]
    # the CSV holds 9 significant digits: equal to 1e-6
    for key in ("s_eq_fit", "tau_fit", "identified"):
        assert fit["saturation"][key] == pytest.approx(m["bed"]["saturation"][key], rel=1e-6)
    assert fit["power_law"]["b"] == pytest.approx(m["bed"]["power_law"]["b"], rel=1e-6)
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    assert cli.main(["scour-fit", "--scour-time", str(bad)]) == 2
    assert "not a scour_time.csv" in capsys.readouterr().err
    # a CSV with a text column: one error naming the file, the column and the value
    foreign = tmp_path / "foreign.csv"
    foreign.write_text("run,t_over_T,Zs_period_mean_over_H\nxie1,1.0,0.1\n")
    assert cli.main(["scour-fit", "--scour-time", str(foreign)]) == 2
    err = capsys.readouterr().err
    assert "foreign.csv" in err and "'run'" in err and "'xie1' is not a number" in err


def test_table_refuses_a_metrics_file_without_the_wave_fields(tmp_path, capsys):
    """A JSON with 'wave' and 'case' but not the wave's numbers is refused by name (it gave a
    KeyError traceback from the row builder)."""
    p = tmp_path / "metrics.json"
    p.write_text(json.dumps({"wave": {"T": 1.17}, "case": "x"}))
    rc, _, err = run_cli(["table", "--inputs", str(p), "--out", str(tmp_path / "t.csv")], capsys)
    assert rc == 2 and "lacks ['H', 'h', 'L', 'kh', 'h_over_L', 'xie_formula_Zs_m']" in err
    assert not (tmp_path / "t.csv").exists()


def test_out_dir_holding_other_files_or_an_input_is_refused_and_left_alone(inputs, case_run, tmp_path, capsys):
    """`case` replaces its --out-dir as a whole, so it refuses (before any work, input files untouched)
    a directory that holds anything it does not write, one that holds an input, and '.'; an earlier
    output of its own (all of whose names are in OUTPUT_NAMES) is replaced."""
    from analysis.case import OUTPUT_NAMES
    d, info = inputs
    out, _, _ = case_run
    assert {p.name for p in out.iterdir()} <= OUTPUT_NAMES
    precious = tmp_path / "precious"
    precious.mkdir()
    sed = precious / "sed.nc"
    shutil.copy(info["sediment"], sed)
    (precious / "notes.txt").write_text("mine")
    base = ["case", "--case-json", json.dumps(CASE), "--fluid", info["fluid"], "--bed", info["bed"]]
    rc, _, err = run_cli(base + ["--sediment", str(sed), "--out-dir", str(precious)], capsys)
    assert rc == 2 and "lies in" in err and sed.exists()
    rc, _, err = run_cli(base + ["--sediment", info["sediment"], "--out-dir", str(precious)], capsys)
    assert rc == 2 and "'notes.txt'" in err and (precious / "notes.txt").read_text() == "mine"
    rc, _, err = run_cli(base + ["--sediment", info["sediment"], "--out-dir", "."], capsys)
    assert rc == 2 and "by name" in err


def test_synthetic_refuses_a_record_shorter_than_a_period(tmp_path, capsys):
    for bad in ("-1", "0.5", "nan"):
        rc, _, err = run_cli(["synthetic", "--case-json", json.dumps(CASE), "--out-dir",
                              str(tmp_path / "s"), "--periods", bad], capsys)
        assert rc == 2 and "--periods" in err and "allowed a number >= 1" in err
        assert not (tmp_path / "s").exists()
