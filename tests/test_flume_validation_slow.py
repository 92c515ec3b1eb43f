"""Standing-wave validation at the documented default resolution (slow: tens of minutes to
hours on 2 cores; `pytest -m slow tests/test_flume_validation_slow.py`). The same numbers come
from `python -m fluid_stage validate-flume --case xie1 --out results/validation/flume_xie1.json`.

Tolerances: REFERENCE.md §9 W3 (first node at L/4 +- 0.05 L), W4 (range at the wall 2H
+- 10 % for xie1, +- 15 % for the nonlinear cases 2-4; the analysis records the one it used as
W4_tolerance), W5 (near-bed node velocity +- 15 %), W6 (K_r >= 0.9), S1 (streaming toward the
antinodes); issue 4: the antinode range varies < 10 % over >= 5 consecutive periods.

Last recorded (docs/validation/flume_*_follow.json, docs/flume.md): W3-W6 and the steadiness pass
for all three cases; the S1 sign check fails for xie1 and xie4 (the Stokes layer is 1/16 of dp),
so those two fail on the last assert: a known open defect of issue 4, not hidden here.
"""
import json

import pytest

from fluid_stage.flume_validation import cli_validate

# REFERENCE §9 W4: "SPH: +-10 % (+-15 % for cases 2-4, nonlinear)"
W4_TOLERANCE = {"xie1": 0.10, "xie2": 0.15, "xie4": 0.15}


@pytest.mark.slow
@pytest.mark.timeout(6 * 3600)
@pytest.mark.parametrize("case", ["xie1", "xie2", "xie4"])
def test_standing_wave_at_default_resolution(case, tmp_path):
    out = tmp_path / f"flume_{case}.json"
    assert cli_validate(["--case", case, "--out", str(out), "--threads", "2"]) == 0
    r = json.loads(out.read_text())
    assert r["W4_tolerance"] == W4_TOLERANCE[case]
    assert r["W4_pass"], r["wall_range_ratio_per_period"]
    assert r["W3_pass"], r["first_node_error_in_L"]
    assert r["W5_pass"], r["node_velocity_ratio"]
    assert r["steadiness_pass"], r["steadiness_variation"]
    assert r["W6_pass"], r["reflection"]
    assert r["S1_sign_pass"], r["streaming_rows"]
