"""fluid_stage.field_swap (python -m fluid_stage swap-mean): A's oscillation with B's period mean.

Known answer: two synthetic files of the same standing wave (REFERENCE §1), A without a mean flow
and B with a mean u = a + b x + c z (bilinear interpolation is exact for it) on a coarser, larger
grid. The swapped file's cycle mean is B's mean at A's points, its oscillation is A's to float32
round-off (1e-6 m/s), every frame carries the same increment, and the file passes the contract
checker. Different waves or a grid outside the mean file are refused and nothing is written."""
import numpy as np
import pytest

from analysis import synthetic, wave_theory as wt
from field_contract import check_field_file
from fluid_stage.cli import main
from fluid_stage.field_swap import SwapError, swap_mean

CASE = {"name": "xie4", "T": 1.86, "H": 0.055, "h": 0.30}


def _mean(X, Z):
    return 0.004 + 0.01 * X - 0.05 * Z


def _file(path, case, x, z, mean_u=None):
    T = case["T"]
    return synthetic.write_fluid_file(path, case, x, z, np.arange(0, 21) * T / 10, mean_u=mean_u,
                                      converged=(0.0, 2 * T), cycle_phases=10)


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    d = tmp_path_factory.mktemp("swap")
    L = wt.wavelength(CASE["T"], CASE["h"])
    a = _file(d / "a.nc", CASE, np.arange(0.0, 0.5 * L, 0.01), np.arange(0.0, 0.3001, 0.01))
    b = _file(d / "b.nc", CASE, np.arange(0.0, 0.6 * L, 0.02), np.arange(0.0, 0.3001, 0.02), _mean)
    return d, a, b


def _cycle(path):
    import netCDF4
    with netCDF4.Dataset(path) as ds:
        return (np.ma.filled(ds["u_cycle"][:], 0.0).astype(float),
                np.ma.filled(ds["u"][:], 0.0).astype(float),
                np.ma.filled(ds["fluid_fraction"][:], 0.0).astype(float),
                np.asarray(ds["x"][:], float), np.asarray(ds["z"][:], float))


def test_swapped_file_has_a_oscillation_and_b_mean(pair):
    d, a, b = pair
    out = d / "ab.nc"
    info = swap_mean(a, b, out)
    assert info["du_max"] > 1e-3
    check_field_file(out, require_cycle=True)
    uc_a, u_a, ff, x, z = _cycle(a)
    uc_o, u_o, _, _, _ = _cycle(out)
    X, Z = np.meshgrid(x, z)
    wet_c = uc_a != 0.0
    mean_o = uc_o.mean(axis=0)
    wet = np.all(ff > 0, axis=0)
    assert np.allclose(mean_o[wet], _mean(X, Z)[wet], atol=2e-6)
    osc_a = uc_a - uc_a.mean(axis=0)
    osc_o = uc_o - mean_o
    assert np.allclose(osc_o[:, wet], osc_a[:, wet], atol=2e-6)
    # every frame carries the same increment where wet; dry cells are left as A has them
    inc = u_o - u_a
    assert np.allclose(inc[:, wet], (_mean(X, Z))[wet][None, :], atol=2e-6)
    assert np.array_equal(u_o[ff == 0], u_a[ff == 0])   # dry cells untouched
    assert wet_c.any()


def test_refuses_other_wave_and_outside_grid_writing_nothing(pair, tmp_path):
    d, a, b = pair
    other = _file(tmp_path / "o.nc", dict(CASE, T=1.53), np.arange(0.0, 1.0, 0.02),
                  np.arange(0.0, 0.3001, 0.02))
    with pytest.raises(SwapError, match="wave_T = 1.86 .* but 1.53"):
        swap_mean(a, other, tmp_path / "x.nc")
    # A's grid (0 .. 0.5 L) is not inside a mean file that covers 0 .. 0.3 L
    L = wt.wavelength(CASE["T"], CASE["h"])
    short = _file(tmp_path / "s.nc", CASE, np.arange(0.0, 0.3 * L, 0.02), np.arange(0.0, 0.3001, 0.02))
    with pytest.raises(SwapError, match="is not inside"):
        swap_mean(a, short, tmp_path / "y.nc")
    assert not list(tmp_path.glob("x.nc*")) and not list(tmp_path.glob("y.nc*"))
    # above the still-water depth a lower freeboard of the mean file is allowed (its top row used)
    low = _file(tmp_path / "l.nc", CASE, np.arange(0.0, 0.6 * L, 0.02), np.arange(0.0, 0.2801, 0.02))
    with pytest.raises(SwapError, match="is not inside"):
        swap_mean(a, low, tmp_path / "w.nc")             # 0.28 m < h: refused
    lid = _file(tmp_path / "t.nc", CASE, np.arange(0.0, 0.6 * L, 0.02), np.arange(0.0, 0.3201, 0.04),
                _mean)
    tall = _file(tmp_path / "a2.nc", CASE, np.arange(0.0, 0.5 * L, 0.02), np.arange(0.0, 0.3601, 0.01))
    info = swap_mean(tall, lid, tmp_path / "v.nc")       # A's crests (to 0.355 m) over B's 0.32 m
    uc_o, _, _, x, z = _cycle(tmp_path / "v.nc")
    import netCDF4
    with netCDF4.Dataset(tall) as ds:
        ffc = np.ma.filled(ds["fluid_fraction_cycle"][:], 0.0)
    wet_above = (ffc.max(axis=0) > 0) & (z[:, None] > 0.32 + 1e-9)
    assert info["wet_cells_above_mean_grid"] == np.count_nonzero(wet_above) > 0
    X, _ = np.meshgrid(x, z)
    uc_a, _, _, _, _ = _cycle(tall)
    sel = (ffc > 0) & (z[None, :, None] > 0.32 + 1e-9)          # (phase, z, x): wet above B's top
    inc = uc_o - uc_a
    assert sel.any() and np.allclose(inc[sel], np.broadcast_to(_mean(X, 0.32), inc.shape)[sel],
                                     atol=2e-6)
    assert main(["swap-mean", "--oscillation", str(a), "--mean", str(other),
                 "--out", str(tmp_path / "z.nc")]) == 2
    assert not (tmp_path / "z.nc").exists()


def test_keep_harmonics_removes_a_known_second_harmonic(tmp_path):
    # the same standing wave with and without u2 cos(2wt) (u only): keeping one harmonic of the
    # first must give the second, in the cycle and in every frame (frames on the cycle's phases:
    # exact to float32 round-off), and the near-bed analysis then finds no second harmonic
    from analysis.near_bed import near_bed_forcing
    from fluid_stage.field_swap import keep_harmonics
    L = wt.wavelength(CASE["T"], CASE["h"])
    x, z = np.arange(0.0, 0.5 * L, 0.02), np.arange(0.0, 0.3601, 0.01)
    T = CASE["T"]

    def make(path, u2):
        return synthetic.write_fluid_file(path, CASE, x, z, np.arange(0, 21) * T / 10, mean_u=_mean,
                                          converged=(0.0, 2 * T), cycle_phases=10, u2=u2)

    with_2 = make(tmp_path / "w2.nc", lambda X, Z: 0.05 * np.sin(2 * np.pi * X / L))
    plain = make(tmp_path / "p.nc", None)
    info = keep_harmonics(with_2, tmp_path / "k1.nc", 1)
    assert info["removed_max"] == pytest.approx(0.05, rel=1e-3)
    uc_k, u_k, ff, _, _ = _cycle(tmp_path / "k1.nc")
    uc_p, u_p, _, _, _ = _cycle(plain)
    wet = ff > 0
    import netCDF4
    with netCDF4.Dataset(plain) as ds:
        wet_c = np.ma.filled(ds["fluid_fraction_cycle"][:], 0.0) > 0
    assert np.allclose(uc_k[wet_c], uc_p[wet_c], atol=2e-6)
    assert np.allclose(u_k[wet], u_p[wet], atol=2e-6)
    check_field_file(tmp_path / "k1.nc", require_cycle=True)
    r = near_bed_forcing(tmp_path / "k1.nc", [0.01], (0.125,))[0]
    assert r["amp2"] < 1e-4 and near_bed_forcing(with_2, [0.01], (0.125,))[0]["amp2"] > 0.03   # 0.05 sin(pi/4)
    with pytest.raises(SwapError, match="--keep = 0"):
        keep_harmonics(with_2, tmp_path / "k0.nc", 0)
    with pytest.raises(SwapError, match="needs at least 12"):
        keep_harmonics(with_2, tmp_path / "k5.nc", 5)
    assert not list(tmp_path.glob("k0.nc*")) and not list(tmp_path.glob("k5.nc*"))


def test_out_that_is_an_input_is_refused_and_the_input_untouched(pair, tmp_path, capsys):
    import shutil
    _, a0, b0 = pair
    a, b = shutil.copy(a0, tmp_path / "a.nc"), shutil.copy(b0, tmp_path / "b.nc")
    data = {p: open(p, "rb").read() for p in (a, b)}
    for argv, flag, src in [
            (["swap-mean", "--oscillation", a, "--mean", b, "--out", a], "--oscillation", a),
            (["swap-mean", "--oscillation", a, "--mean", b, "--out", b], "--mean", b),
            (["keep-harmonics", "--in", a, "--keep", "1", "--out", a], "--in", a)]:
        assert main([str(v) for v in argv]) == 2
        err = capsys.readouterr().err
        assert err.count("error:") == 1, err
        assert f"--out = {str(src)!r}: the same file as {flag} = {str(src)!r}" in err, err
    assert all(open(p, "rb").read() == d for p, d in data.items())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc", "b.nc"]
