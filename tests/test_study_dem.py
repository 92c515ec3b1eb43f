"""Issue 6, DEM half: the quick stability map and speed-accuracy study (benchmarks.study_dem).

Item 3: every unstable run of a sample of edge cases was stopped by the solver's own guards with
a diagnostic; a known-stable point is stable; the paper's exact set on the packed patch is
unstable and caught. Item 1: the speed-accuracy rows have the shared columns and finite, small
errors at the default setting.
"""
import math

import pytest

from benchmarks import study_dem, tradeoff


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("study_dem")
    assert study_dem.main(["--what", "all", "--quick", "--out", str(out), "--threads", "1"]) == 0
    return out


def _is_true(v):
    return str(v).lower() in ("true", "1")


def test_stability_map_every_unstable_run_stopped_by_a_guard(quick):
    rows = tradeoff.read_csv(quick / "dem_stability.csv")
    assert (quick / "dem_stability.png").stat().st_size > 0
    for key in ("case", "dt_over_dtc", "damping_ratio_normal", "tangential_damping", "stable",
                "t_fail", "diagnostic", "guard", "config_guard", "stopped_by"):
        assert key in rows[0], key
    unstable = [r for r in rows if not _is_true(r["stable"])]
    assert len(unstable) >= 5                  # the sample holds edge cases, not only safe points
    for r in unstable:
        where = (r["case"], r["dt_over_dtc"], r["damping_ratio_normal"], r["tangential_damping"])
        # every unstable run was stopped by a guard of the solver itself, with its diagnostic
        assert r["guard"] == "HealthError", where
        if int(r["step"]) == 0:
            # refused before step 1: dt above the one-contact limit (DemSystem's own check,
            # the same limit config.validate applies to runs from a config)
            assert r["diagnostic"].startswith("DEM health check failed before step 1"), where
            assert "above the stability limit" in r["diagnostic"], where
            assert "above the stability limit" in r["config_guard"], where
            assert r["stopped_by"] == "HealthError (before step 1)"
        else:
            # a runtime guard fired: its message names the step, the time and the cause
            assert r["diagnostic"].startswith("DEM health guard at step"), where
            assert math.isfinite(float(r["t_fail"])) and int(r["step"]) < int(r["n_steps"])
            assert r["stopped_by"] == "HealthError"
    # the unstable runs that the configuration accepts (packed bed below the one-contact
    # limit) were caught at run time
    accepted = [r for r in unstable if not r["config_guard"]]
    assert accepted and all(int(r["step"]) > 0 for r in accepted)


def test_default_set_stable_and_paper_exact_set_caught(quick):
    rows = tradeoff.read_csv(quick / "dem_stability.csv")
    default = [r for r in rows if r["label"] == "default set"]
    assert {r["case"] for r in default} == {"packed_patch", "wall_impact"}
    for r in default:                          # ζ_n = 0.3, ζ_s = 0, Δt/Δt_c = 0.05 (4.5e-6 s)
        assert float(r["dt_over_dtc"]) == pytest.approx(0.05)
        assert _is_true(r["stable"]) and int(r["step"]) == int(r["n_steps"])
        assert float(r["energy_growth"]) <= 1.0 + 1e-6
    paper = [r for r in rows if r["label"] == "paper exact set" and r["case"] == "packed_patch"]
    assert len(paper) == 1
    p = paper[0]
    # c_n = 2 sqrt(m k_n): ζ = sqrt(2) for a grain pair; Δt = 4.5e-6 s = Δt_c/20
    assert float(p["damping_ratio_normal"]) == pytest.approx(math.sqrt(2), rel=1e-3)
    assert float(p["dt"]) == pytest.approx(4.5e-6, rel=1e-9)
    # its dashpots are over-critical and 4.5e-6 s is above the integrator's one-contact limit
    # (contact.oscillator_step_limit): refused before step 1, and by the config check naming it
    assert not _is_true(p["stable"]) and int(p["step"]) == 0
    assert "before step 1" in p["diagnostic"] and "damping='paper'" in p["diagnostic"]
    assert "damping = 'paper'" in p["config_guard"]


def test_quick_tradeoff_columns_and_default_errors(quick):
    rows = tradeoff.read_csv(quick / "dem_tradeoff.csv")
    assert len(rows) == 2
    for key in ("study", "knob", "value", "wall_s", "cpu_s", "error", "status", "pareto"):
        assert key in rows[0], key
    by = {r["study"]: r for r in rows}
    for r in rows:
        assert r["status"] == "ok"
        assert float(r["cpu_s"]) > 0 and float(r["wall_s"]) > 0
        assert math.isfinite(float(r["error"]))
        assert float(r["dt"]) == pytest.approx(4.5e-6)          # the default (paper's) Δt
    # REFERENCE §6 F1: w_s = 0.4571 m/s within 1 % (tests/test_dem_fluid.py uses the same)
    assert float(by["settling"]["error"]) < 0.01
    assert float(by["settling"]["t99"]) == pytest.approx(0.24, rel=0.05)     # F3, ±5 %
    # Restitution against E1 e = exp(-πζ/√(1-ζ²)), ζ = 0.3: worst of 8 contact phases. The
    # error is first order in Δt/t_c; at the default Δt a pair contact lasts t_c = 10.5 steps
    # and the phase error is about ω₀Δt/2 = 0.157 (measured 0.151, mean 0.093); E1's 1 % needs
    # Δt ≲ t_c/50 (tests/test_dem_contact.py, one phase). Bound: ω₀Δt/2 + 25 %.
    rest = by["restitution"]
    assert float(rest["e_ref"]) == pytest.approx(0.3723, rel=1e-3)
    assert float(rest["error"]) < 0.2
    assert float(rest["error_mean"]) < 0.12


def test_settling_runs_with_the_settings_stiffness():
    """The stiffness knob's settling rows carry its soft k_n: the grain touches nothing, so
    k_n only decides whether the one-contact guard admits the Δt. Δt = 7.2e-5 s is above the
    paper k_n's limit (1.62e-5 s: refused before step 1) but Δt_c/20 of k_n = 845 N/m."""
    dt = 7.2e-5
    kn, label = study_dem._stiffness_value(dt)
    row = study_dem.tradeoff_point("settling", "stiffness", label, dict(kn=kn, dt=dt))
    assert row["status"] == "ok", row["status"]
    assert row["kn"] == kn and float(row["dt_over_dtc"]) == pytest.approx(0.05)
    assert row["error"] < 0.01 and row["cpu_s"] > 0                     # F1 within 1 %
    paper = study_dem.settling_point(dt)                                 # the paper's k_n
    assert paper["status"].startswith("DEM health check failed before step 1")
    assert "k_n = 2.164e+05" in paper["status"]


def test_tradeoff_figures_from_the_csv(quick, tmp_path):
    """``--what figures`` redraws the speed-accuracy charts from dem_tradeoff.csv alone."""
    (tmp_path / "dem_tradeoff.csv").write_bytes((quick / "dem_tradeoff.csv").read_bytes())
    assert study_dem.main(["--what", "figures", "--out", str(tmp_path)]) == 0
    for study in ("restitution", "settling"):
        assert (tmp_path / f"dem_tradeoff_{study}.png").stat().st_size > 1000
        assert (tmp_path / f"dem_tradeoff_{study}.pdf").stat().st_size > 1000
