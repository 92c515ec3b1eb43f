"""analysis.near_bed (python -m analysis near-bed) on a field with a known answer: the linear
standing wave (REFERENCE §1) plus 0.7 x the Longuet-Higgins drift (REFERENCE §2), uniform in z.
The first harmonic of u at height z is H w cosh(kz) |sin kx| / sinh(kh), so its ratio to the
near-bed theory is cosh(kz); the period mean is 0.7 x the drift. Sampled on 20 phases, both are
exact to round-off (float32 in the file: 1e-5 relative)."""
import csv
import math

import numpy as np
import pytest

from analysis import synthetic, wave_theory as wt
from analysis.cli import main
from analysis.io import AnalysisInputError
from analysis.near_bed import near_bed_forcing

CASE = {"name": "xie3", "T": 1.53, "H": 0.055, "h": 0.30}


@pytest.fixture(scope="module")
def field(tmp_path_factory):
    T, H, h = CASE["T"], CASE["H"], CASE["h"]
    L = wt.wavelength(T, h)
    x = np.arange(0.0, 0.6 * L, 0.01)
    z = np.arange(0.0, h + 0.0001, 0.005)
    times = np.arange(0, 41) * T / 20
    path = tmp_path_factory.mktemp("nb") / "field.nc"
    return synthetic.write_fluid_file(
        path, CASE, x, z, times, mean_u=lambda X, Z: 0.7 * wt.longuet_higgins_streaming(X, H, T, h),
        converged=(0.0, 2 * T), cycle_phases=20)


def test_known_amplitude_and_mean_flow(field):
    T, H, h = CASE["T"], CASE["H"], CASE["h"]
    k = wt.wavenumber(T, h)
    rows = near_bed_forcing(field, [0.005, 0.03], (0.125, 0.2, 0.25, 0.375))
    assert len(rows) == 8
    for r in rows:
        assert r["amp_ratio"] == pytest.approx(math.cosh(k * r["z"]), rel=1e-5)
        assert r["mean"] == pytest.approx(0.7 * r["mean_theory"], rel=1e-5, abs=1e-8)
    node = [r for r in rows if abs(r["x_over_L"] - 0.25) < 0.01 and r["z"] == pytest.approx(0.005)]
    assert node and node[0]["amp_theory"] == pytest.approx(H * 2 * math.pi / T / math.sinh(k * h),
                                                           rel=1e-3)


def test_cli_writes_the_csv_and_refuses_bad_heights(field, tmp_path, capsys):
    out = tmp_path / "nb.csv"
    assert main(["near-bed", "--fluid", str(field), "--heights", "0.01", "--out", str(out)]) in (0, None)
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 11 and rows[0]["source"] == "analytic"
    with pytest.raises(AnalysisInputError, match="--heights 5.0: outside"):
        near_bed_forcing(field, [5.0])


def test_second_harmonic_and_skewness_known_answer(tmp_path):
    # u = A sin(wt) + B cos(2wt) at each point, with B = 0.3 A sin(2kx)/|sin kx| chosen here only as
    # a known input: the second harmonic's amplitude is |B|, and the skewness of the fluctuation is
    # <u^3>/<u^2>^1.5 = -(3/4) A^2 B / ((A^2 + B^2)/2)^1.5 (<sin^2 cos 2> = -1/4, the other
    # terms average to 0). Exact on 20 phases (harmonics up to 6 are resolved), float32: 1e-5.
    T, H, h = CASE["T"], CASE["H"], CASE["h"]
    L, k = wt.wavelength(T, h), wt.wavenumber(T, h)
    x = np.arange(0.0, 0.5 * L, 0.01)
    z = np.arange(0.0, 0.05, 0.005)

    def u2(X, Z):
        A = H * (2 * math.pi / T) * np.cosh(k * Z) / np.sinh(k * h) * np.abs(np.sin(k * X))
        return 0.3 * A * np.sin(2 * k * X) / np.maximum(np.abs(np.sin(k * X)), 1e-9)

    path = synthetic.write_fluid_file(tmp_path / "f2.nc", CASE, x, z, np.arange(0, 41) * T / 20,
                                      converged=(0.0, 2 * T), cycle_phases=20, u2=u2)
    rows = near_bed_forcing(path, [0.01], (0.125, 0.25, 0.375))
    for r in rows:
        A = r["amp"]
        B = 0.3 * A * math.sin(2 * k * r["x"]) / abs(math.sin(k * r["x"]))
        assert r["amp2"] == pytest.approx(abs(B), rel=1e-4, abs=1e-7)
        expect = -0.75 * A * A * B / ((A * A + B * B) / 2) ** 1.5
        assert r["skewness"] == pytest.approx(expect, rel=1e-4, abs=1e-6)
        assert r["u_max"] > 0 > r["u_min"]
    node = [r for r in rows if abs(r["x_over_L"] - 0.25) < 0.01][0]
    assert node["amp2"] < 0.01 * rows[0]["amp2"]   # sin 2kx ~ 0 at the grid point nearest L/4


def test_linear_field_has_no_second_harmonic_or_skewness(field):
    for r in near_bed_forcing(field, [0.005], (0.125, 0.2, 0.375)):
        assert r["amp2"] < 1e-4 * r["amp"] and abs(r["skewness"]) < 1e-3


def test_surface_harmonics_known_answer(tmp_path):
    # eta = H cos(kx) cos(wt) + e2(x) cos(2wt) at the gauges (analysis.synthetic): the first
    # harmonic is H |cos kx|, the second |e2(x)|, exact on whole periods (41 frames on 20 per
    # period: 2 whole periods, the first frame outside the half-open window); float32: 1e-5.
    T, H, h = CASE["T"], CASE["H"], CASE["h"]
    L, k = wt.wavelength(T, h), wt.wavenumber(T, h)
    gx = np.array([0.0, 0.1, 0.3, 0.5]) * L

    def e2(x):
        return 0.004 * np.cos(2 * k * x) + 0.001 * np.cos(1.6 * k * x)      # bound + a free part

    path = synthetic.write_fluid_file(tmp_path / "e.nc", CASE, np.arange(0.0, 0.6 * L, 0.02),
                                      np.arange(0.0, 0.31, 0.01), np.arange(0, 41) * T / 20,
                                      gauge_x=gx, converged=(0.0, 2 * T), eta2=e2)
    from analysis.near_bed import surface_harmonics
    rows = surface_harmonics(path)
    assert [r["periods"] for r in rows] == [2] * 4
    for r, x in zip(rows, gx):
        assert r["x_over_L"] == pytest.approx(x / L)
        assert r["amp1"] == pytest.approx(H * abs(math.cos(k * x)), rel=1e-4, abs=1e-6)
        assert r["amp2"] == pytest.approx(abs(e2(x)), rel=1e-4, abs=1e-6)
    out = tmp_path / "e.csv"
    assert main(["surface-harmonics", "--fluid", str(path), "--out", str(out)]) in (0, None)
    assert len(list(csv.DictReader(out.open()))) == 4
    short = synthetic.write_fluid_file(tmp_path / "s.nc", CASE, np.arange(0.0, 0.6 * L, 0.02),
                                       np.arange(0.0, 0.31, 0.01), np.arange(0, 5) * T / 20,
                                       gauge_x=gx, converged=(0.0, T))
    with pytest.raises(AnalysisInputError, match="holds no whole period"):
        surface_harmonics(short)
