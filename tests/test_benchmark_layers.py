"""`python -m benchmarks layers --quick`: each row ran under the layer it names (a child process
per layer), the speeds are positive and the JSON carries the ratio it prints."""
import json

import pytest

from benchmarks import layers


@pytest.mark.parametrize("stage", ["dem", "sph"])
def test_quick_rows_run_under_the_layer_they_name(stage, tmp_path, capsys):
    out = tmp_path / "layers.json"
    assert layers.main(["--stage", stage, "--quick", "--repeats", "1", "--rounds", "1", "--out", str(out),
                        "--cache", str(tmp_path / "cache")]) == 0
    d = json.loads(out.read_text())
    assert [r["threading_layer"] for r in d["rows"]] == ["omp", "workqueue"]
    assert all(r["threads"] == 2 and r["speed"] > 0 for r in d["rows"])
    q = {r["threading_layer"]: r["speed"] for r in d["rows"]}
    assert d["ratios"]["omp_over_workqueue_quiet"] == q["omp"] / q["workqueue"]
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith(f"layers_{stage}_omp_over_workqueue_quiet=")
