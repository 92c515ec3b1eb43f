"""Issue 6 item 1: sediment knobs scored against Xie's measured Zs,m (benchmarks.study_scour),
on analysis outputs with known answers: Zs,m 1.17 cm against Xie's 1.3 cm is an error of
exactly 0.1 (−10 %); a point 20 % deeper than the base changes by +0.2; the Pareto front (CPU
against error) keeps the cheap accurate point and drops the dearer, worse one; points from
another case or another fluid field are refused, as is a missing run directory."""
import json

import pytest

from benchmarks import study_scour as S


def _run(d, zs, cpu, case="xie1", fluid="results/fluid_closed/xie1.nc", meas=0.013):
    d.mkdir()
    (d / "metrics.json").write_text(json.dumps({
        "case_input": {"name": case, "measured_Zs_m": meas},
        "inputs": {"fluid": {"path": fluid}},
        "bed": {"Zs_m": zs, "duration_periods": 60, "deepest_scour_x_over_L": 0.26,
                "deposition_x_over_L": 0.46, "pattern_period_over_L": 0.5},
        "checks": {"X3_deepest_scour_in_L8_3L8": True, "X4_pattern_period_L2_pm15pct": True}}))
    (d / "bench.tsv").write_text(f"s\th:m:s\tcpu_time\n{cpu / 2}\t0:00:01\t{cpu}\n")
    return f"{d},{d / 'bench.tsv'}"


def test_scores_against_xie_with_pareto(tmp_path):
    a = _run(tmp_path / "a", 0.0117, 400.0)       # -10 %, cheap
    b = _run(tmp_path / "b", 0.01404, 1600.0)     # +8 %, dear: on the front (lower error)
    c = _run(tmp_path / "c", 0.0091, 1600.0)      # -30 %, dear: dominated by a
    rows = S.study([f"k=a={a}", f"k=b={b}", f"k=zeta=0.6={c}"], base="k=a")
    assert rows[2]["value"] == "zeta=0.6"               # a value may hold '='

    assert rows[0]["error"] == pytest.approx(0.1, abs=1e-12)
    assert rows[0]["signed_error"] == pytest.approx(-0.1, abs=1e-12)
    assert rows[1]["change_vs_base"] == pytest.approx(0.2, abs=1e-12)
    assert [r["pareto"] for r in rows] == [True, True, False]
    assert rows[0]["cpu_s"] == 400.0 and rows[0]["wall_s"] == 200.0
    out = tmp_path / "s.csv"
    assert S.main(["--out", str(out), "--base", "k=a", "--point", f"k=a={a}",
                   "--point", f"k=b={b}"]) == 0
    assert out.exists() and out.with_suffix(".png").stat().st_size > 1000


def test_refuses_foreign_points(tmp_path):
    a = _run(tmp_path / "a", 0.0117, 400.0)
    other_fluid = _run(tmp_path / "b", 0.0117, 400.0, fluid="results/fluid/analytic.nc")
    with pytest.raises(S.StudyError, match="fluid"):
        S.study([f"k=a={a}", f"k=b={other_fluid}"])
    other_case = _run(tmp_path / "c", 0.0117, 400.0, case="xie2", meas=0.028)
    with pytest.raises(S.StudyError, match="case"):
        S.study([f"k=a={a}", f"k=c={other_case}"])
    with pytest.raises(S.StudyError, match="does not exist"):
        S.study([f"k=a={a}", f"k=d={tmp_path / 'missing'}"])
    with pytest.raises(S.StudyError, match="not one of the points"):
        S.study([f"k=a={a}"], base="k=z")
