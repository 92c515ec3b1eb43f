"""Issue 6 item 2: the shortcut comparison (benchmarks.study_shortcuts) on analysis outputs with
known answers: a shortcut whose final bed is the full version's scaled by 1.04 changes Zs,m by
+4 % and has an RMS profile difference of 4 % of the full profile's RMS / Zs,m; costs are read
from Snakemake benchmark TSVs."""
import json
import math

import numpy as np
import pytest

from benchmarks import study_shortcuts as S


def _case(d, scale, zs, wall):
    d.mkdir()
    L = 1.7118
    x = np.linspace(0.0, 0.5 * L, 50)
    zb = -zs * np.sin(2 * np.pi * x / (0.5 * L)) * scale / 1.0
    (d / "metrics.json").write_text(json.dumps({
        "wave": {"L": L}, "bed": {"Zs_m": zs * scale, "duration_periods": 60,
                                   "deepest_scour_x_over_L": 0.25, "deposition_x_over_L": 0.45}}))
    rows = ["x,x_over_L,zb_initial,zb_final,erosion_final"]
    rows += [f"{a},{a / L},0.0,{b},{-b}" for a, b in zip(x, zb)]
    (d / "bed_profile.csv").write_text("\n".join(rows) + "\n")
    (d / "bench.tsv").write_text("s\th:m:s\tmax_rss\tcpu_time\n" + f"{wall}\t0:00:01\t1\t{wall / 2}\n")
    return zb


def test_shortcut_against_full_version(tmp_path):
    zb_full = _case(tmp_path / "full", 1.0, 0.012, 100.0)
    _case(tmp_path / "short", 1.04, 0.012, 25.0)
    r = S.compare("x", tmp_path / "full", tmp_path / "short",
                  str(tmp_path / "full" / "bench.tsv"), str(tmp_path / "short" / "bench.tsv"))
    assert r["Zs_m_change"] == pytest.approx(0.04, rel=1e-9)
    rms = math.sqrt(np.mean((0.04 * zb_full) ** 2)) / 0.012
    assert r["profile_rms_diff_over_Zs_m"] == pytest.approx(rms, rel=1e-6)
    assert r["saving_wall"] == pytest.approx(4.0) and r["saving_cpu"] == pytest.approx(4.0)
    out = tmp_path / "s.csv"
    assert S.main(["--out", str(out), "--pair",
                   f"x={tmp_path / 'full'},{tmp_path / 'short'}"]) == 0
    assert out.exists() and out.with_suffix(".png").stat().st_size > 1000


def test_saving_sums_fluid_and_sediment_stages(tmp_path):
    """'+'-joined TSVs: the saving is that of the stages summed (here a shortcut whose whole
    saving is in the fluid stage: 400 + 100 s against 100 + 100 s = 2.5x), and each stage's
    saving is reported on its own."""
    for name, fluid, sed in (("full", 400.0, 100.0), ("short", 100.0, 100.0)):
        _case(tmp_path / name, 1.0, 0.012, 1.0)
        for stage, wall in (("fluid", fluid), ("sediment", sed)):
            (tmp_path / name / f"benchmark_{stage}.tsv").write_text(
                "s\th:m:s\tmax_rss\tcpu_time\n" + f"{wall}\t0:00:01\t1\t{2 * wall}\n")
    bench = {n: f"{tmp_path / n / 'benchmark_fluid.tsv'}+{tmp_path / n / 'benchmark_sediment.tsv'}"
             for n in ("full", "short")}
    r = S.compare("x", tmp_path / "full", tmp_path / "short", bench["full"], bench["short"])
    assert r["wall_s_full"] == pytest.approx(500.0) and r["cpu_s_shortcut"] == pytest.approx(400.0)
    assert r["saving_wall"] == pytest.approx(2.5) and r["saving_cpu"] == pytest.approx(2.5)
    assert r["cost_stages"] == "fluid+sediment"
    assert r["saving_wall_fluid"] == pytest.approx(4.0)
    assert r["saving_cpu_sediment"] == pytest.approx(1.0)
    # the sediment stage alone (as the freeze pairs): no fluid saving, the stages named
    r = S.compare("x", tmp_path / "full", tmp_path / "short",
                  str(tmp_path / "full" / "benchmark_sediment.tsv"),
                  str(tmp_path / "short" / "benchmark_sediment.tsv"))
    assert r["saving_wall"] == pytest.approx(1.0) and r["cost_stages"] == "sediment"
    assert math.isnan(r["saving_wall_fluid"])
