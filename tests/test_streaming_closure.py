"""Near-bed streaming closure (fluid_stage.streaming_closure) against boundary-layer theory.

Known answers: REFERENCE §2 / S1, u_s = -(3/8) H^2 w k / sinh^2(kh) sin 2kx at the edge of the
Stokes layer of a standing wave (Longuet-Higgins 1953), and +(3/4) U0^2 k / w for a progressive
one (the Eulerian part of Longuet-Higgins' 5/4 U0^2/c). The closure is applied to the analytic
source WITHOUT streaming, whose first harmonic is exact, so the closed file must carry the
Longuet-Higgins streaming that the same source writes with ``streaming: longuet_higgins``.
"""
import json
import math

import netCDF4
import numpy as np
import pytest
import yaml

from field_contract import check_field_file, read_provenance
from fluid_stage import streaming_closure as SC
from fluid_stage import wave_theory as wt
from fluid_stage.analytic import cli_main as analytic_main
from fluid_stage.cli import main as fluid_main

T, H, h = 1.17, 0.05, 0.30          # Xie test 1 (config/cases.yaml)


def _analytic(tmp_path, streaming="none", name="raw.nc"):
    cfg = tmp_path / f"{name}.yaml"
    cfg.write_text(yaml.safe_dump({"analytic": {
        "periods": 2, "frames_per_period": 40, "streaming": streaming,
        "grid": {"dx": 0.01, "dz": 0.005, "z_max": 0.34}}}))
    out = tmp_path / name
    assert analytic_main(["--case", "xie1", "--out", str(out), "--config", str(cfg)]) == 0
    return out


def test_edge_streaming_general_form_has_both_classical_limits():
    om = 2 * math.pi / T
    k = wt.wavenumber(T, h)
    x = np.linspace(0.0, 1.7, 200)
    # standing: U_hat = U0 sin kx (real) -> -(3/(4w)) U0 U0' = REFERENCE S1 formula
    U0 = H * om / math.sinh(k * h)
    us = wt.streaming_velocity_edge_general(U0 * np.sin(k * x), U0 * k * np.cos(k * x), om)
    np.testing.assert_allclose(us, wt.streaming_velocity_edge(x, H, k, om, h), rtol=0, atol=1e-15)
    # progressive toward +x: U = U0 cos(kx - wt) = Re[U0 e^{-ikx} e^{iwt}] -> +(3/4) U0^2 k / w
    Uh = U0 * np.exp(-1j * k * x)
    us = wt.streaming_velocity_edge_general(Uh, -1j * k * Uh, om)
    np.testing.assert_allclose(us, 0.75 * U0 ** 2 * k / om, rtol=1e-12)
    # the phase origin does not matter (bilinear in U_hat and its conjugate)
    us2 = wt.streaming_velocity_edge_general(Uh * np.exp(0.7j), -1j * k * Uh * np.exp(0.7j), om)
    np.testing.assert_allclose(us2, us, rtol=1e-12)


def test_closure_on_the_exact_standing_wave_gives_longuet_higgins(tmp_path):
    raw = _analytic(tmp_path)
    out = tmp_path / "closed.nc"
    info = SC.apply_closure(raw, out, {"smoothing_wavelengths": 0.0, "band_dp": 2.0})
    summ = check_field_file(out, require_cycle=True)
    assert summ["nx"] > 100
    k = wt.wavenumber(T, h)
    om = 2 * math.pi / T
    with netCDF4.Dataset(out) as ds, netCDF4.Dataset(raw) as dr:
        x = ds["x"][:]
        z = ds["z"][:]
        um = ds["u_cycle"][:].mean(axis=0)
        um_frames = ds["u"][:-1].mean(axis=0)          # 2 whole periods (the last repeats)
        raw_u = dr["u"][:]
        new_u = ds["u"][:]
        assert ds.getncattr("streaming_closure") == SC.MODEL
        assert json.loads(ds.getncattr("streaming_closure_params"))["band_dp"] == 2.0
    # a downstream file's record of this input tells it from the raw file and from other closures
    rec = json.loads(read_provenance(out)["streaming_closure_provenance"])
    assert rec["stage"] == "fluid_stage.streaming_closure"
    assert json.loads(rec["config_json"])["band_dp"] == 2.0
    assert "streaming_closure_provenance" not in read_provenance(raw)
    theory = wt.streaming_velocity_edge(x, H, k, om, h)
    delta = wt.stokes_layer_thickness(T)
    dp = float(info["band_height"]) / 2.0
    band = (z >= 3 * delta) & (z <= 2 * dp + 1e-9)
    assert band.sum() >= 2
    inner = x <= 0.5 * wt.wavelength(T, h)
    # grid derivative of sin kx at dx = 1 cm: relative error ~ (k dx)^2/6 = 2e-5; float32 file
    # the 5 mm rows do not resolve the 0.6 mm layer: the default (inner_profile auto) puts the
    # edge value on every band row (test_sub_grid_stokes_layer_... below)
    assert not info["inner_profile_used"]
    for iz in np.flatnonzero(band):
        err = np.abs(um[iz, inner] - theory[inner])
        assert err.max() < 2e-3 * np.abs(theory).max(), (z[iz], err.max())
    # the frames carry the same steady increment as the cycle
    assert np.abs(um_frames[band] - um[band]).max() < 1e-3 * np.abs(theory).max()
    # above band + taper the field is untouched
    far = z > 3.01 * dp
    assert np.array_equal(raw_u[:, far], new_u[:, far])
    # the oscillation is untouched everywhere (the increment is steady)
    osc = new_u - new_u.mean(axis=0)
    osc_raw = raw_u - raw_u.mean(axis=0)
    assert np.abs(osc - osc_raw).max() < 1e-6
    assert info["u_edge_max"] == pytest.approx(np.abs(theory).max(), rel=2e-3)


def test_increment_is_divergence_free_and_zero_at_the_bed():
    k = wt.wavenumber(T, h)
    x = np.arange(0, 2.0, 0.01)
    z = np.arange(0, 0.33, 0.005)
    phase = np.arange(20) / 20
    U = 0.08 * (np.sin(k * x) + 0.05 * np.cos(k * x))          # partial standing wave
    u_cycle = np.sin(2 * np.pi * phase)[:, None, None] * np.cosh(k * z)[None, :, None] * U
    rng = np.random.default_rng(1)
    u_cycle = u_cycle + 0.005 * rng.standard_normal((1, z.size, x.size))   # a steady "SPH" mean
    du, dw, u_edge, info = SC.compute_increment(x, z, phase, u_cycle, None, T, h, 0.01,
                                                {"inner_profile": "always"})
    # the discrete continuity the increment is built with (trapezoid in z): exact
    div_c = 0.5 * (np.gradient(du, 0.01, axis=1)[1:] + np.gradient(du, 0.01, axis=1)[:-1]) \
        + np.diff(dw, axis=0) / 0.005
    assert np.abs(div_c).max() < 1e-12
    assert np.all(dw[0] == 0)
    # the new mean in the band: the SPH mean is gone, the edge streaming is there
    new_mean = u_cycle.mean(axis=0) + du
    assert np.abs(new_mean[0]).max() < 1e-12                     # no slip at the bed row
    assert np.allclose(new_mean[2:5], u_edge[None, :], atol=1e-6 * np.abs(u_edge).max() + 1e-12)
    assert info["inner_profile_used"]


def test_sub_grid_stokes_layer_leaves_the_edge_streaming_on_the_bed_row():
    # delta = sqrt(2 nu / w) = 0.61 mm for xie1 (REFERENCE §2): under a 5 mm row spacing the
    # default (inner_profile auto) gives the bed row the edge value, so a bilinear sample at
    # 2 mm (3.3 delta, where f/(-3/4) = 0.97) gets the drift, not 0.4 of it; on a grid that
    # resolves the layer (dz = 0.1 mm < delta) the Stokes-layer shape is kept, 0 at the bed
    k = wt.wavenumber(T, h)
    x = np.arange(0, 2.0, 0.01)
    phase = np.arange(20) / 20
    U = 0.08 * np.sin(k * x)
    delta = wt.stokes_layer_thickness(T)
    for dz, resolved in ((0.005, False), (0.0001, True)):
        z = np.arange(0, 0.33 if not resolved else 0.035, dz)
        u_cycle = np.sin(2 * np.pi * phase)[:, None, None] * np.cosh(k * z)[None, :, None] * U
        du, dw, u_edge, info = SC.compute_increment(x, z, phase, u_cycle, None, T, h, 0.01, {})
        new_mean = u_cycle.mean(axis=0) + du
        assert info["inner_profile_used"] is resolved
        scale = np.abs(u_edge).max()
        if resolved:
            assert np.abs(new_mean[0]).max() < 1e-12
            i3 = int(np.argmin(np.abs(z - 3.3 * delta)))
            f = float(wt.streaming_inner_profile(z[i3] / delta)) / -0.75
            assert np.allclose(new_mean[i3], f * u_edge, atol=1e-9 * scale)
        else:
            assert np.allclose(new_mean[0], u_edge, atol=1e-9 * scale)
            sample = 0.6 * new_mean[0] + 0.4 * new_mean[1]           # bilinear at z = 2 mm
            assert np.allclose(sample, u_edge, atol=1e-9 * scale)
        assert np.all(dw[0] == 0)
    with pytest.raises(SC.ClosureError, match="inner_profile = 'never' is not allowed"):
        SC.validate_params({"inner_profile": "never"})


def _dissipating_standing_wave(x, k, alpha, U0=0.08):
    """U_hat(x) = U0 sinh((alpha + ik) x): a wave coming in from +x, reflected perfectly at the wall
    (u = 0 at x = 0), both decaying along their path at the spatial rate alpha. Its edge streaming
    is exact: with q = conj(U) U' = (U0^2/2) [alpha sinh 2ax + k sin 2kx + i (k sinh 2ax - alpha
    sin 2kx)], the progressive part -(3/(4w)) Im q is the energy flux toward the wall, 0 at the
    wall and growing seaward (the dissipation on the way), with no structure on the L/2 scale but
    a 2kx ripple of relative size alpha/k."""
    s = (alpha + 1j * k) * x
    return U0 * np.sinh(s), U0 * (alpha + 1j * k) * np.cosh(s)


def test_progressive_part_is_taken_on_the_flux_scale_not_from_a_noisy_phase():
    # Known answer: the exact edge streaming of _dissipating_standing_wave (boundary-layer theory,
    # wave_theory.streaming_velocity_edge_general). The "SPH" first harmonic carries a phase error
    # eta(x) of 0.04 rad rms correlated over ~0.03 L, as the flume's does at dp = 10 mm (it wanders
    # 0.05-0.1 rad over 0.06 L; docs/results.md, § The four tests with the fixed closure bed row).
    # A phase error enters only Im q (conj(U e^{i eta}) (U e^{i eta})' = q + i eta' |U|^2), so it
    # is the progressive part that must be taken on a longer scale than the amplitude.
    k = wt.wavenumber(T, h)
    L = 2 * math.pi / k
    om = 2 * math.pi / T
    dx = 0.01
    x = np.arange(0, 2.0 * L, dx)
    z = np.arange(0, 0.10, 0.005)
    alpha = 0.01 * k
    Uh, dUh = _dissipating_standing_wave(x, k, alpha)
    exact = wt.streaming_velocity_edge_general(Uh, dUh, om)
    _, exact_prog = wt.streaming_velocity_edge_parts(Uh, dUh, om)
    rng = np.random.default_rng(7)
    ncorr = max(1, int(round(0.03 * L / dx)))
    eta = np.convolve(rng.standard_normal(x.size + 6 * ncorr),
                      np.exp(-0.5 * (np.arange(-3 * ncorr, 3 * ncorr + 1) / ncorr) ** 2), "valid")
    eta *= 0.04 / eta.std()
    phase = np.arange(40) / 40
    zr = 0.1 * h
    # u = Re[U_hat e^{i eta} e^{i w t}] cosh(kz): the closure carries z_ref down with 1/cosh(k z_ref)
    u_cycle = np.real((Uh * np.exp(1j * eta))[None, None, :]
                      * np.exp(2j * np.pi * phase)[:, None, None]) * np.cosh(k * z)[None, :, None]
    bed = x <= 0.75 * L                              # the paper.yaml bed, 0.75 L from the wall
    peak = np.abs(exact[bed]).max()
    assert np.abs(exact_prog[bed]).max() > 0.05 * peak     # the flux part is there to be kept
    err = {}
    for sp in (0.0, 0.25):
        _, _, u_edge, _ = SC.compute_increment(
            x, z, phase, u_cycle, None, T, h, 0.01,
            {"progressive_smoothing_wavelengths": sp, "reference_height": zr / h})
        err[sp] = np.abs(u_edge[bed] - exact[bed]).max() / peak
    # the local phase gradient turns 0.04 rad of noise into swings of > 15 % of the peak drift
    # (0.17-0.77 over 12 seeds); taken on the 0.25 L scale the drift is within 5 % of the exact
    # one everywhere on the bed (0.012-0.037 over the same seeds)
    # (what is left: the 0.02 L smoothing of U at the peaks, 1 - exp(-(2 pi 0.02)^2) = 1.6 % (both
    # U and U' are smoothed: u_edge/LH = 0.984 on the exact standing wave), the lost
    # 2kx ripple of the flux, alpha/k = 1 %, and the noise's residue)
    assert err[0.0] > 0.15, err
    assert err[0.25] < 0.05, err
    # an undisturbed pure standing wave keeps its exact drift with the default
    Us = 0.08 * np.sin(k * x)
    u_cycle = np.sin(2 * np.pi * phase)[:, None, None] * np.cosh(k * z)[None, :, None] * Us
    _, _, u_edge, _ = SC.compute_increment(x, z, phase, u_cycle, None, T, h, 0.01,
                                           {"smoothing_wavelengths": 0.0})
    ex = wt.streaming_velocity_edge_general(Us.astype(complex), 0.08 * k * np.cos(k * x), om)
    assert np.abs(u_edge[bed] - ex[bed]).max() < 1e-3 * np.abs(ex).max()


@pytest.mark.parametrize("key,val,word", [
    ("band_dp", 0.0, "band_dp = 0.0"), ("taper_dp", -1, "taper_dp = -1"),
    ("reference_height", 1.5, "reference_height = 1.5"), ("smoothing_wavelengths", "a", "= 'a'"),
    ("bandwidth", 1.0, "'bandwidth' is not allowed"),
    ("progressive_smoothing_wavelengths", 0.6, "progressive_smoothing_wavelengths = 0.6"),
])
def test_bad_parameters_name_key_value_and_allowed(key, val, word):
    with pytest.raises(SC.ClosureError) as e:
        SC.validate_params({key: val})
    assert word in str(e.value) and ("allowed" in str(e.value))


def test_cli_refuses_foreign_and_closed_files_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "not.nc"
    bad.write_text("x")
    out = tmp_path / "o.nc"
    assert fluid_main(["streaming-closure", "--in", str(bad), "--out", str(out)]) == 2
    assert "not a NetCDF-4 file" in capsys.readouterr().err
    assert fluid_main(["streaming-closure", "--in", str(tmp_path / "missing.nc"),
                       "--out", str(out)]) == 2
    assert not out.exists() and not (tmp_path / "o.nc.part").exists()
    raw = _analytic(tmp_path)
    assert fluid_main(["streaming-closure", "--in", str(raw), "--out", str(out),
                       "--band-dp", "0"]) == 2
    assert "band_dp = 0.0" in capsys.readouterr().err and not out.exists()
    assert fluid_main(["streaming-closure", "--in", str(raw), "--out", str(out)]) == 0
    again = tmp_path / "o2.nc"
    assert fluid_main(["streaming-closure", "--in", str(out), "--out", str(again)]) == 2
    assert "already carries the streaming closure" in capsys.readouterr().err
    assert not again.exists()


def test_cli_refuses_out_that_is_the_input_and_leaves_it_untouched(tmp_path, capsys):
    raw = _analytic(tmp_path)
    data = raw.read_bytes()
    (tmp_path / "sub").mkdir()
    for out in (raw, tmp_path / "sub" / ".." / raw.name):     # the same file by another name
        assert fluid_main(["streaming-closure", "--in", str(raw), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("error:") == 1 and f"--out = {str(out)!r}" in err, err
        assert f"the same file as --in = {str(raw)!r}" in err and "allowed" in err
    assert raw.read_bytes() == data and not list(tmp_path.glob("*.part"))
    with pytest.raises(SC.ClosureError, match="is a directory"):
        SC.apply_closure(raw, tmp_path / "sub")
    assert list((tmp_path / "sub").iterdir()) == [] and not list(tmp_path.glob("*.part"))


def test_band_is_measured_from_the_bed_and_the_grid_must_start_on_the_wall():
    """The replacement band is band_dp dp above the bed (z = 0), whatever the lowest row's height
    (it was measured from the lowest row); and the odd extension about the wall mirrors about the
    first grid point, so a grid that does not start at x = 0 is refused (x0 = 0.4 dx gave 0.13 of
    the drift at the first point)."""
    k = wt.wavenumber(T, h)
    x = np.arange(0, 2.0, 0.01)
    z = 0.0025 + np.arange(0, 0.33, 0.005)            # rows at 2.5, 7.5, ... mm
    phase = np.arange(20) / 20
    U = 0.08 * np.sin(k * x)
    u_cycle = np.sin(2 * np.pi * phase)[:, None, None] * np.cosh(k * z)[None, :, None] * U
    du, _, u_edge, info = SC.compute_increment(x, z, phase, u_cycle, None, T, h, 0.01, {})
    # band 2 dp = 20 mm, cos^2 taper over 1 dp: weights at 17.5, 22.5, 27.5 mm from z = 0
    zz = z[3:6]
    b = np.where(zz <= 0.02, 1.0, np.cos(0.5 * np.pi * (zz - 0.02) / 0.01) ** 2)
    i = int(np.argmax(np.abs(u_edge)))
    np.testing.assert_allclose(du[3:6, i] / u_edge[i], b, rtol=1e-6)
    assert b[1] == pytest.approx(0.854, abs=1e-3) and du[6, i] == 0.0
    with pytest.raises(SC.ClosureError, match=r"starts at x = 0.004 m: .*grid point on the wall"):
        SC.compute_increment(x + 0.004, z, phase, u_cycle, None, T, h, 0.01, {})
