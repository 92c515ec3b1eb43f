"""`python -m benchmarks dem_layers --quick`: each row ran under the layer it names (a child
process per layer), the rates are positive and the JSON carries the ratio it prints."""
import json

from benchmarks import dem_layers


def test_quick_rows_run_under_the_layer_they_name(tmp_path, capsys):
    out = tmp_path / "layers.json"
    assert dem_layers.main(["--quick", "--repeats", "1", "--out", str(out),
                            "--cache", str(tmp_path / "cache")]) == 0
    d = json.loads(out.read_text())
    assert [r["threading_layer"] for r in d["rows"]] == ["omp", "workqueue"]
    assert all(r["threads"] == 2 and r["fluid"] and r["steps_per_wall_s"] > 0 for r in d["rows"])
    q = {r["threading_layer"]: r["steps_per_wall_s"] for r in d["rows"]}
    assert d["ratios"]["omp_over_workqueue_quiet"] == q["omp"] / q["workqueue"]
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("dem_layers_omp_over_workqueue_quiet=")
