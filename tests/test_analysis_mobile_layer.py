"""analysis.mobile_layer on a known answer: a hexagonal lattice bed (analysis.synthetic.lattice_bed)
whose top three rows slide one grain diameter per wave period while the rest stay put, so the
surface, the lowest moving grain and the floor are known lattice heights."""
import csv
import math

import numpy as np
import pytest

from analysis import cli, synthetic, wave_theory
from analysis.io import AnalysisInputError
from analysis.mobile_layer import mobile_layer

CASE = {"name": "xie1", "T": 1.17, "H": 0.05, "h": 0.30}
D, N_ROWS, N_MOVING = 0.004, 8, 3


@pytest.fixture(scope="module")
def sediment(tmp_path_factory):
    T = CASE["T"]
    L = 2 * math.pi / wave_theory.wavenumber(T, CASE["h"])
    x, z, fixed = synthetic.lattice_bed(lambda xx: 0 * xx, 0.0, 0.5 * L, D, N_ROWS)
    row = np.tile(np.arange(N_ROWS), x.size // N_ROWS)          # lattice_bed: column-major rows
    moving = row < N_MOVING
    times = np.arange(0, 6 * T + 1e-9, T / 4)
    snaps = [dict(x=x + np.where(moving, D * t / T, 0.0), z=z) for t in times]
    path = tmp_path_factory.mktemp("ml") / "sed.nc"
    synthetic.write_sediment_file(path, CASE, times, snaps, np.full(x.size, D), fixed)
    return path, L


def test_known_lattice_heights(sediment):
    path, L = sediment
    rows = mobile_layer(path, (0.1, 0.4), every_periods=2)
    assert [round(r["t_over_T"], 6) for r in rows] == [1.0, 3.0, 5.0, 6.0]
    s3 = math.sqrt(3)
    # top row centres at -D/2 in every other column, -D/2 - sqrt(3) D/2 in the others (lattice_bed);
    # the 98th percentile is the higher one
    floor = -0.5 * D - s3 * D / 4 - (N_ROWS - 1) * s3 * D + 0.5 * D   # mean fixed centre + D/2
    lowest = -0.5 * D - s3 * D / 2 - (N_MOVING - 1) * s3 * D          # deepest moving row
    for r in rows:
        assert r["floor"] == pytest.approx(floor, abs=1e-6)
        assert r["top"] == pytest.approx(-0.5 * D, abs=1e-6)
        assert r["lowest_moving"] == pytest.approx(lowest, abs=1e-6)
        assert r["mobile_depth_D"] == pytest.approx((-0.5 * D - lowest) / D, abs=1e-4)
        assert r["n_moving"] / r["n_grains"] == pytest.approx(N_MOVING / (N_ROWS - 1), abs=0.02)
    # a threshold above the slide (1 D per period): nothing moves
    assert all(math.isnan(r["lowest_moving"]) for r in mobile_layer(path, (0.1, 0.4), 2, 1.5))


def test_cli_writes_the_rows_and_bad_windows_are_refused(sediment, tmp_path, capsys):
    path, _ = sediment
    out = tmp_path / "ml.csv"
    assert cli.main(["mobile-layer", "--sediment", str(path), "--window", "0.1", "0.4",
                     "--out", str(out)]) == 0
    with open(out) as fh:
        got = list(csv.DictReader(fh))
    assert len(got) == 2 and float(got[0]["t_over_T"]) == 1.0        # 1 T, then the last (6 T)
    assert "mobile layer" in capsys.readouterr().out
    with pytest.raises(AnalysisInputError, match="need 0 <= lo < hi"):
        mobile_layer(path, (0.4, 0.1))
    assert cli.main(["mobile-layer", "--sediment", str(tmp_path / "none.nc"), "--window", "0.1", "0.4",
                     "--out", str(tmp_path / "x.csv")]) == 2
    assert not (tmp_path / "x.csv").exists()
