"""Issue 6, fluid half: the study points, their guards and the charts (benchmarks.study_sph).

* every point of config/studies.yaml expands to a unique name and a flume plan / scene that the
  stage's own validation accepts (a bad study config fails here, not after hours of runs);
* edge cases of the stability map: a dam break pushed past its time-step limit (CFL 0.9-0.99,
  no artificial viscosity, no XSPH) must be stopped by the solver's own health guard with a
  diagnostic naming step, particle and value (issue 6 item 3); the same scene at CFL 0.2 with
  the paper's viscosity runs to the end and scores within the B1 band (REFERENCE §5: front
  within 0.15 of Martin & Moyce after the allowed start shift) at 10 particles across;
* the collected CSV marks the Pareto front and the figures are written.
"""
import json
import math
from pathlib import Path

import pytest
import yaml

from benchmarks import study_sph as S
from benchmarks import tradeoff as TR

ROOT = Path(__file__).resolve().parents[1]


def test_points_of_the_studies_config_expand_and_validate():
    from fluid_stage import flume as F
    from fluid_stage.scenes import load_scene, validate_scene
    cfg = yaml.safe_load((ROOT / "config" / "studies.yaml").read_text())["studies"]
    pts = S.expand_points(cfg)
    assert len(pts) == len(set(pts))
    sw = {n: p for n, p in pts.items() if p["study"] == "standing_wave"}
    # one knob at a time: the base appears once and stands for every knob's base value
    assert sum(1 for n in sw if n.endswith("__base")) == 1
    assert len(sw["standing_wave__base"]["knobs"]) == len(
        cfg["sph"]["tradeoff"]["standing_wave"]["knobs"])
    dps = sorted(p["set"]["dp"] for p in sw.values())
    H = 0.075                                        # Xie test 2 (config/cases.yaml)
    assert H / max(dps) <= 3.01 and H / min(dps) >= 10 - 1e-9     # H/dp from ~3 to >= 10
    st = [p for p in pts.values() if p["study"] == "stability"]
    assert len(st) == 4 * 2 * 2 * 2 + 7 and all(p["periods"] >= 10 for p in st)
    for p in pts.values():
        if p["study"] == "dambreak":
            c = load_scene(ROOT / "config" / "scenes" / "dambreak_validation.yaml")
            validate_scene(S._merge(c, S.nested(p["set"])))
        else:
            over = S._merge(S.nested(p["set"]), {"run": {"spinup_periods": p["spinup"],
                                                          "stored_periods": p["periods"] - p["spinup"],
                                                          "frames_per_period": p["frames_per_period"]}})
            plan = F.plan_from_args(str(F.DEFAULT_CONFIG_PATH), p["case"], over)
            assert plan.t_end == pytest.approx(p["periods"] * plan.T, rel=1e-6)


def test_the_studies_schema_takes_the_shipped_config_and_refuses_a_misspelt_key():
    """config/studies.yaml passes the workflow schema; a typo in a study's keys (which the points
    would otherwise ignore, running the default) and an unscored spin-up are refused by name."""
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate
    schema = str(ROOT / "config" / "schema" / "config.schema.yaml")
    cfg = yaml.safe_load((ROOT / "config" / "studies.yaml").read_text())
    validate(json.loads(json.dumps(cfg)), schema)
    bad = json.loads(json.dumps(cfg))
    bad["studies"]["sph"]["stability"]["period"] = 10
    with pytest.raises(WorkflowError, match=r"'period' was unexpected"):
        validate(bad, schema)
    bad = json.loads(json.dumps(cfg))
    bad["studies"]["dem"] = {"enable": True}
    with pytest.raises(WorkflowError, match=r"'enable' was unexpected"):
        validate(bad, schema)
    st = dict(cfg["studies"]["sph"]["stability"], periods=5, spinup=5)
    with pytest.raises(ValueError, match=r"studies\.sph\.stability: periods = 5, spinup = 5 is not "
                                         r"allowed: spinup >= 3 and periods - spinup >= 1"):
        S.expand_points({"sph": {"stability": st}})
    sw = {k: v for k, v in cfg["studies"]["sph"]["tradeoff"]["standing_wave"].items() if k != "spinup"}
    S.expand_points({"sph": {"tradeoff": {"standing_wave": dict(sw, periods=9)}}})    # spinup 6
    with pytest.raises(ValueError, match=r"tradeoff\.standing_wave: periods = 5, spinup = 2"):
        S.expand_points({"sph": {"tradeoff": {"standing_wave": dict(sw, periods=5)}}})


@pytest.mark.parametrize("cfl", [0.9, 0.99])
def test_unstable_edge_cases_are_stopped_by_the_guards(cfl):
    row = S.run_point({"study": "dambreak", "particles_across": 10,
                       "set": {"solver.cfl": cfl, "physics.viscosity": "artificial",
                               "physics.alpha": 0.0, "physics.xsph_eps": 0.0}})
    assert row["status"] == "unstable" and row["stable"] is False
    assert row["guard"].startswith("HealthError")
    assert "health check failed" in row["diagnostic"] and "particle" in row["diagnostic"]
    # 0.2142 s: t_end of config/scenes/dambreak_validation.yaml (the guard stops it before)
    assert 0 < row["t_fail"] < 0.2142 and math.isnan(row["error"])


def test_a_flume_point_runs_and_is_scored():
    """A coarse stability point (dp 0.025 m, H/dp 2, 3 periods of spin-up + 1 scored) runs the
    flume and scores its standing wave; at this resolution the wave is 10 % low at the wall and
    14 % at the node (measured 0.897, 0.858), so the scores are checked for range, not accuracy."""
    row = S.run_point({"study": "stability", "case": "xie1", "periods": 4, "spinup": 3,
                       "set": {"dp": 0.025}})
    assert row["status"] == "ok" and row["stable"] is True and row["guard"] == "", row
    assert row["t_end"] == pytest.approx(4 * 1.17, rel=1e-6) and row["steps"] > 1000
    assert 0.7 < row["wall_range_ratio"] < 1.1 and 0.7 < row["node_velocity_ratio"] < 1.1
    assert row["error"] == max(row["err_range"], row["err_node_u"])
    assert 0 < row["solver_wall_s"] <= row["loop_wall_s"] <= row["wall_s"]


def test_a_study_defect_is_raised_not_recorded_as_an_unstable_point(monkeypatch):
    """Only the solver's health guards make an "unstable" row; any other exception (here a
    NameError, as a broken study once gave every flume point) stops the job."""
    from fluid_stage import flume as F

    def broken(*a, **k):
        raise NameError("name 'F' is not defined")
    monkeypatch.setattr(F, "run_flume", broken)
    with pytest.raises(NameError):
        S.run_point({"study": "stability", "case": "xie1", "periods": 4, "spinup": 3,
                     "set": {"dp": 0.025}})


def test_stable_point_scores_against_martin_moyce(tmp_path):
    row = S.run_point({"study": "dambreak", "particles_across": 10, "knob": "particles_across",
                       "value": 10, "set": {"solver.cfl": 0.2}})
    assert row["status"] == "ok" and row["cpu_s"] > 0 and row["wall_s"] > 0
    assert row["err_front_shifted"] <= 0.15, row          # REFERENCE B1 (with the shift)
    assert row["error"] >= row["err_front_shifted"] and row["ritter_bound_respected"]
    # collect: CSV with the Pareto front, the chart
    rows_dir = tmp_path / "rows"
    rows_dir.mkdir()
    slow = dict(row, name="slow", value="slow", cpu_s=row["cpu_s"] * 10, error=row["error"] / 2)
    worse = dict(row, name="worse", value="worse", cpu_s=row["cpu_s"] * 20, error=row["error"])
    for r in (row, slow, worse):
        r = dict(r, knobs=[["particles_across", r["value"]]])
        (rows_dir / f"{r['name'] or 'fast'}.json").write_text(json.dumps(r, default=float))
    out = S.collect(rows_dir, tmp_path / "out")
    csv_rows = TR.read_csv(tmp_path / "out" / "sph_tradeoff.csv")
    front = {r["value"]: r["pareto"] for r in csv_rows}
    assert front == {"10": "True", "slow": "True", "worse": "False"}
    assert (tmp_path / "out" / "sph_tradeoff_dambreak.png").stat().st_size > 1000
    assert out["rows"] == 3


def test_pareto_front():
    # lower cost and lower error are better; NaN (failed) never on the front
    cost = [1, 2, 3, 4, 0.5]
    err = [0.5, 0.2, 0.3, 0.1, math.nan]
    assert TR.pareto_front(cost, err) == [0, 1, 3]


def test_the_default_study_sits_on_the_shipped_flume_default_and_charts_apart(tmp_path):
    """``standing_wave_default`` is the standing-wave study around the flume's shipped default
    (config/flume/default.yaml): its base must be that default's integrator, CFL, viscosity and
    diffusion (a changed default without the study fails here); it runs the standing-wave scene
    (its kind), gets its own Pareto front and chart in ``collect``, and a misspelt study name is
    one error naming it."""
    cfg = yaml.safe_load((ROOT / "config" / "studies.yaml").read_text())["studies"]
    flume = yaml.safe_load((ROOT / "config" / "flume" / "default.yaml").read_text())["flume"]
    base = cfg["sph"]["tradeoff"]["standing_wave_default"]["base"]
    for key in ("solver.cfl", "solver.integrator", "physics.viscosity", "physics.density_diffusion"):
        sec, name = key.split(".")
        assert base[key] == flume[sec][name], key
    pts = S.expand_points(cfg)
    dflt = {n: p for n, p in pts.items() if p["study"] == "standing_wave_default"}
    assert dflt and all(S.point_kind(p) == "standing_wave" for p in dflt.values())
    assert all(S.point_kind(p) == p["study"] for p in pts.values()
               if p["study"] in ("standing_wave", "dambreak"))
    assert S.point_kind({"study": "standing_wave"}) == "standing_wave"     # rows without a kind
    with pytest.raises(ValueError, match=r"studies\.sph\.tradeoff\.standing_wav: unknown study"):
        S.expand_points({"sph": {"tradeoff": {"standing_wav": {"knobs": {"dp": [0.02]}}}}})
    # collect: two standing-wave studies, one front each (the cheaper one's best point would
    # dominate the other study's if they were pooled)
    rows = tmp_path / "rows"
    rows.mkdir()
    for study, cost, err in (("standing_wave", 10.0, 0.10), ("standing_wave", 20.0, 0.05),
                             ("standing_wave_default", 30.0, 0.20), ("standing_wave_default", 40.0, 0.15)):
        r = dict(study=study, name=f"{study}__{cost}", knob="dp", value=str(cost), cpu_s=cost,
                 error=err, status="ok", case="xie2")
        (rows / f"{study}__{int(cost)}.json").write_text(json.dumps(r))
    out = S.collect(rows, tmp_path / "out")
    csv = (tmp_path / "out" / "sph_tradeoff.csv").read_text().splitlines()
    head = csv[0].split(",")
    on_front = {(line.split(",")[head.index("study")], line.split(",")[head.index("cpu_s")]):
                line.split(",")[head.index("pareto")] for line in csv[1:]}
    assert set(on_front.values()) == {"True"}, on_front        # each point is on its own front
    assert any(f.endswith("sph_tradeoff_standing_wave_default.png") for f in out["files"])
    assert any(f.endswith("sph_tradeoff_standing_wave.png") for f in out["files"])
