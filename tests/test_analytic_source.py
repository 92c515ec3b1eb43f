"""Analytic fluid source (fluid_stage.analytic): the file equals linear theory, passes the contract.

Formulas: REFERENCE.md §1 (standing wave, written out independently below in project
coordinates z_here = z_REFERENCE + h), §2 / S1 (streaming), the field contract of DESIGN §4.
"""
import json
import logging
import math

import netCDF4
import numpy as np
import pytest
import yaml

from field_contract import check_case_matches, check_field_file
from fluid_stage import analytic
from fluid_stage import wave_theory as wt
from fluid_stage.analytic import cli_main

SMALL = {"periods": 2, "frames_per_period": 20, "grid": {"dx": 0.05, "dz": 0.01}}
XIE1 = dict(T=1.17, H=0.05, h=0.30)


def _write(tmp_path, section, case="xie1", name="f.nc", extra=None):
    cfg = tmp_path / f"cfg_{name}.yaml"
    doc = {"analytic": section}
    if extra:
        doc.update(extra)
    cfg.write_text(yaml.safe_dump(doc))
    out = tmp_path / name
    rc = cli_main(["--case", case, "--out", str(out), "--config", str(cfg)])
    return rc, out


def _read(path):
    with netCDF4.Dataset(path) as ds:
        ds.set_auto_mask(False)
        d = {v: np.asarray(ds[v][:]) for v in ds.variables}
        d["attrs"] = {a: ds.getncattr(a) for a in ds.ncattrs()}
    return d


def _linear_u(x, z, t, T, H, h):
    """REFERENCE §1: u = H w cosh k(z_SWL + h)/sinh kh sin kx sin wt, z_SWL + h = z (bed)."""
    k = wt.wavenumber(T, h)
    om = 2 * math.pi / T
    return H * om * np.cosh(k * z) / np.sinh(k * h) * np.sin(k * x) * np.sin(om * t)


def _linear_w(x, z, t, T, H, h):
    k = wt.wavenumber(T, h)
    om = 2 * math.pi / T
    return -H * om * np.sinh(k * z) / np.sinh(k * h) * np.cos(k * x) * np.sin(om * t)


def _close_f32(a, b, floor=1e-12):
    """File (float32) equals formula (float64) to 1e-6 relative, with a 1e-12 absolute floor."""
    err = np.abs(a.astype(np.float64) - b)
    bad = err > 1e-6 * np.abs(b) + floor
    assert not bad.any(), f"{bad.sum()} points differ; worst {err.max():.3g}"


def test_file_passes_contract_checker_with_cycle(tmp_path):
    rc, out = _write(tmp_path, SMALL)
    assert rc == 0 and out.exists() and not (tmp_path / "f.nc.part").exists()
    s = check_field_file(out, require_cycle=True)
    check_case_matches(s, XIE1)
    T = XIE1["T"]
    L = wt.wavelength(T, 0.3)
    assert s["source"] == "analytic" and s["case"] == "xie1" and s["has_cycle"]
    assert s["n_frames"] == 2 * 20 + 1 and s["dt_frame"] == pytest.approx(T / 20, rel=1e-12)
    assert s["wave_L"] == pytest.approx(L, rel=1e-12)
    assert s["dp"] == 0.0 and s["h_sph"] == 0.0 and s["c0"] == 0.0 and s["paddle_x"] == 0.0
    assert s["spinup_periods"] == 0.0
    assert s["converged_t0"] == s["t0"] and s["converged_t1"] == s["t1"] == pytest.approx(2 * T)
    # default extent: wall to one wavelength + margin, bed to the crest h + H
    assert s["x0"] == 0.0 and L < s["x1"] <= 1.1 * L + 0.05
    assert s["z0"] == 0.0 and s["z1"] == pytest.approx(0.35)
    cfg = json.loads(s["config_json"])
    assert cfg["case"]["T"] == T and cfg["analytic"]["streaming"] == "longuet_higgins"


def test_file_equals_linear_theory_and_streaming(tmp_path):
    T, H, h = XIE1["T"], XIE1["H"], XIE1["h"]
    k = wt.wavenumber(T, h)
    om = 2 * math.pi / T
    for streaming in ("none", "longuet_higgins"):
        rc, out = _write(tmp_path, dict(SMALL, streaming=streaming), name=f"{streaming}.nc")
        assert rc == 0
        d = _read(out)
        x, z, t = d["x"], d["z"], d["time"]
        X, Z = np.meshgrid(x, z)
        dz = z[1] - z[0]
        for i in range(t.size):
            eta = H * np.cos(k * x) * np.cos(om * t[i])                     # REFERENCE §1
            frac = np.clip(0.5 + (h + eta[None, :] - z[:, None]) / dz, 0, 1)
            np.testing.assert_allclose(d["fluid_fraction"][i], frac, atol=1e-6)
            water = frac > 0
            u_ref = _linear_u(X, Z, t[i], T, H, h)
            w_ref = _linear_w(X, Z, t[i], T, H, h)
            if streaming == "longuet_higgins":
                u_ref = u_ref + wt.steady_streaming_u(X, Z, H, k, om, h)
                w_ref = w_ref + wt.steady_streaming_w(X, Z, H, k, om, h)
            _close_f32(d["u"][i][water], u_ref[water])
            _close_f32(d["w"][i][water], w_ref[water])
            assert np.all(d["u"][i][~water] == 0) and np.all(d["w"][i][~water] == 0)
            _close_f32(d["eta"][i], H * np.cos(k * d["gauge_x"]) * np.cos(om * t[i]))
        # the cycle is the field at t0 + phase T, steady part included
        for j, ph in enumerate(d["phase"]):
            np.testing.assert_allclose(d["u_cycle"][j], d["u"][j], rtol=1e-6, atol=1e-9)
            np.testing.assert_allclose(d["w_cycle"][j], d["w"][j], rtol=1e-6, atol=1e-9)
            np.testing.assert_allclose(d["fluid_fraction_cycle"][j], d["fluid_fraction"][j], atol=1e-6)
        below_trough = z < h - H - dz
        steady = wt.steady_streaming_u(X, Z, H, k, om, h) if streaming != "none" else 0 * X
        np.testing.assert_allclose(d["u_cycle"].mean(axis=0)[below_trough], steady[below_trough],
                                   atol=1e-6 * H * om / math.sinh(k * h))


def test_streaming_in_lowest_rows_points_to_antinodes_S1(tmp_path):
    rc, out = _write(tmp_path, dict(SMALL, frames_per_period=40, periods=1))
    assert rc == 0
    d = _read(out)
    a = d["attrs"]
    T, H, h, k, om = a["wave_T"], a["wave_H"], a["wave_h"], a["wave_k"], a["wave_omega"]
    L = 2 * math.pi / k
    x = d["x"]
    u_mean = d["u"][:-1].mean(axis=0)          # one full period of equally spaced frames
    # REFERENCE S1: -(3/8) H^2 w k / sinh^2(kh) sin 2kx at the layer edge (z = 0 row: no layer)
    us = -0.375 * H * H * om * k / math.sinh(k * h) ** 2 * np.sin(2 * k * x)
    Ub = H * om / math.sinh(k * h)
    np.testing.assert_allclose(u_mean[0], us, atol=2e-6 * Ub)
    assert a["streaming_edge_amplitude"] == pytest.approx(-0.375 * H * H * om * k / math.sinh(k * h) ** 2)
    # toward the antinodes (x = 0, L/2): negative on (0, L/4), positive on (L/4, L/2)
    for row in (0, 1):
        sel1 = (x > 0.05 * L) & (x < 0.2 * L)
        sel2 = (x > 0.3 * L) & (x < 0.45 * L)
        assert np.all(u_mean[row][sel1] < 0) and np.all(u_mean[row][sel2] > 0)
    # zero net flux through each water column in the mean (return flow over the depth)
    z = d["z"]
    wet = z <= h
    flux = np.trapezoid(u_mean[wet], z[wet], axis=0)
    assert np.max(np.abs(flux)) < 0.05 * np.max(np.abs(us)) * h


def test_stokes_layer_no_slip_and_drift_reversal(tmp_path):
    T, H, h = XIE1["T"], XIE1["H"], XIE1["h"]
    k = wt.wavenumber(T, h)
    om = 2 * math.pi / T
    delta = wt.stokes_layer_thickness(T)
    sec = {"periods": 1, "frames_per_period": 40, "stokes_layer": True,
           "grid": {"dx": 0.05, "dz": 1e-4, "z_max": 0.004}}
    rc, out = _write(tmp_path, sec)
    assert rc == 0
    d = _read(out)
    check_field_file(out, require_cycle=True)
    assert d["attrs"]["stokes_layer_thickness"] == pytest.approx(delta)
    x, z, t = d["x"], d["z"], d["time"]
    Ub = H * om / math.sinh(k * h)
    assert np.max(np.abs(d["u"][:, 0, :])) < 1e-12 * Ub                          # no slip
    assert np.max(np.abs(d["w"][:, 0, :])) < 1e-12 * Ub
    X, Z = np.meshgrid(x, z)
    U0 = H * om * np.sin(k * X) / np.sinh(k * h)
    zeta = Z / delta
    steady = wt.steady_streaming_u(X, Z, H, k, om, h, delta)
    for i in (3, 17, 29):
        # REFERENCE §1 potential flow plus the Stokes-layer defect -U0 e^-zeta sin(wt - zeta)
        u_ref = _linear_u(X, Z, t[i], T, H, h) - U0 * np.exp(-zeta) * np.sin(om * t[i] - zeta) + steady
        _close_f32(d["u"][i], u_ref)
    u_mean = d["u"][:-1].mean(axis=0)
    s2 = np.sin(2 * k * x)
    sel = np.abs(s2) > 0.3
    inner = (z > 0.2 * delta) & (z < 1.0 * delta)
    outer = z > 3 * delta
    # REFERENCE §2: the drift reverses (toward the nodes, sign of +sin 2kx) below ~1.2 delta
    assert np.all((u_mean[inner][:, sel] * s2[sel]) > 0)
    assert np.all((u_mean[outer][:, sel] * s2[sel]) < 0)


@pytest.mark.parametrize("case", ["xie1", "xie2", "xie3", "xie4"])
def test_default_grid_each_xie_case(tmp_path, case):
    out = tmp_path / f"{case}.nc"
    assert cli_main(["--case", case, "--out", str(out), "--periods", "1"]) == 0
    s = check_field_file(out, require_cycle=True)
    d = _read(out)
    T, H, h, k = s["wave_T"], s["wave_H"], s["wave_h"], s["wave_k"]
    L = 2 * math.pi / k
    assert s["wave_L"] == pytest.approx(wt.wavelength(T, h), rel=1e-12)
    assert s["dt_frame"] == pytest.approx(T / 50, rel=1e-12) and s["x1"] >= L
    np.testing.assert_allclose(d["gauge_x"], [0, L / 8, L / 4, 3 * L / 8, L / 2], rtol=1e-12)
    eta = d["eta"].astype(float)
    assert eta[:, 0].max() - eta[:, 0].min() == pytest.approx(2 * H, rel=1e-6)   # W4: range 2H at the wall
    assert np.max(np.abs(eta[:, 2])) < 1e-7                                      # W3: node at L/4
    split = wt.incident_reflected_split(d["gauge_x"], d["time"][:-1], eta[:-1], k, 2 * math.pi / T)
    assert split["reflection_coefficient"] == pytest.approx(1.0, abs=1e-6)         # W6: full reflection
    assert split["H_incident"] == pytest.approx(H, rel=1e-6)


@pytest.mark.parametrize("section,extra,case,needles", [
    ({}, {"cases": {"deep": {"T": 1.2, "H": 0.35, "h": 0.3}}}, "deep",
     ["cases.deep.H = 0.35", "allowed 0 < H < 0.3"]),
    ({"grid": {"x_min": -0.1}}, None, "xie1", ["analytic.grid.x_min = -0.1", "allowed x_min >= 0"]),
    ({"grid": {"z_max": 1.0}}, None, "xie1", ["analytic.grid.z_max = 1.0", "h + 2H"]),
    ({"grid": {"dx": 5.0, "x_max": 1.0}}, None, "xie1", ["analytic.grid.dx = 5.0", "allowed 0 < dx <= 1 m"]),
    ({"grid": {"dx": 1e-9}}, None, "xie1", ["analytic.grid =", "too many per frame"]),
    ({"gauges": [-0.2]}, None, "xie1", ["analytic.gauges[0] = -0.2", "outside the water"]),
    ({"gauges": [0.1, 50.0]}, None, "xie1", ["analytic.gauges[1] = 50.0", "outside the water"]),
    ({"gauges": []}, None, "xie1", ["analytic.gauges = []", "at least 1"]),
    ({"frames_per_period": 5}, None, "xie1", ["analytic.frames_per_period = 5", ">= 10"]),
    ({"grid": {"dy": 0.1}}, None, "xie1", ["analytic.grid.dy", "unknown key", "allowed keys: x_min"]),
    ({"streaming": "lh"}, None, "xie1", ["analytic.streaming = 'lh'", "'none', 'longuet_higgins'"]),
    ({"periods": "three"}, None, "xie1", ["analytic.periods = 'three'", "integer"]),
    ({"viscosity": -1e-6}, None, "xie1", ["analytic.viscosity = -1e-06", "> 0"]),
    ({}, None, "xie7", ["case = 'xie7'", "known cases: xie1, xie2, xie3, xie4"]),
    ({}, {"cases": {"c": {"H": 0.05, "h": 0.3}}}, "c", ["cases.c", "missing required key 'T'"]),
])
def test_bad_input_one_clear_error_and_nothing_written(tmp_path, capsys, section, extra, case, needles):
    rc, out = _write(tmp_path, section, case=case, extra=extra)
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    for n in needles:
        assert n in err[0], err[0]
    assert not out.exists() and not out.with_name(out.name + ".part").exists()


def test_health_guard_stops_with_diagnostic_and_leaves_nothing(tmp_path, capsys, monkeypatch):
    real = analytic.AnalyticField.frame
    calls = {"n": 0}

    def poisoned(self, t):
        u, w, f = real(self, t)
        calls["n"] += 1
        if calls["n"] == 4:
            u = u.copy()
            u[2, 3] = np.nan
        return u, w, f

    monkeypatch.setattr(analytic.AnalyticField, "frame", poisoned)
    rc, out = _write(tmp_path, SMALL)
    assert rc == 3                        # a health stop, as the SPH scene and the DEM
    err = capsys.readouterr().err
    assert "frame 3" in err and "u is nan" in err and "x = 0.15 m" in err and "z = 0.02 m" in err
    assert not out.exists() and not out.with_name(out.name + ".part").exists()
    monkeypatch.setattr(analytic.AnalyticField, "frame", real)
    rc, out = _write(tmp_path, SMALL)          # the rerun completes
    assert rc == 0 and out.exists()


def test_progress_log_line(tmp_path, caplog):
    with caplog.at_level(logging.INFO, logger="fluid_stage.analytic"):
        rc, _ = _write(tmp_path, SMALL)
    assert rc == 0
    lines = [r.getMessage() for r in caplog.records if r.getMessage().startswith("frame ")]
    assert lines, "no progress line"
    last = lines[-1]
    for word in ("frame 41/41", "t 2.3400/2.3400 s", "dt 0.0585 s", "wall", "ETA", "max|u|", "max|eta|"):
        assert word in last, last


def test_periods_override_and_schema_is_json_schema():
    import jsonschema
    jsonschema.Draft7Validator.check_schema(analytic.ANALYTIC_SCHEMA)
    case = analytic.wave_case("xie2", analytic.load_cases())
    plan = analytic.make_plan("xie2", case, {"periods": 4, "frames_per_period": 10})
    assert plan.times.size == 41 and plan.times[-1] == pytest.approx(4 * 1.32)
    assert plan.section["phases_per_period"] == 10 and plan.phases.size == 10


def test_bad_input_leaves_an_existing_output_untouched(tmp_path):
    out = tmp_path / "f.nc"
    out.write_bytes(b"previous result")
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump({"analytic": {"grid": {"z_min": -0.01}}}))
    assert cli_main(["--case", "xie1", "--out", str(out), "--config", str(cfg)]) == 2
    assert out.read_bytes() == b"previous result"


def test_cli_argument_errors(tmp_path, capsys):
    assert cli_main(["--case", "xie1"]) == 2                       # --out missing (argparse)
    assert cli_main(["--case", "xie1", "--out", str(tmp_path / "a.nc"), "--threads", "0"]) == 2
    assert "--threads = 0" in capsys.readouterr().err
    assert cli_main(["--case", "xie1", "--out", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
    assert cli_main(["--case", "xie1", "--out", str(tmp_path / "a.nc"),
                     "--config", str(tmp_path / "missing.yaml")]) == 2
    assert "file does not exist" in capsys.readouterr().err
    assert not (tmp_path / "a.nc").exists()
    sub = tmp_path / "new" / "dir"                                   # bad input: no directory made
    assert cli_main(["--case", "xie9", "--out", str(sub / "a.nc")]) == 2
    assert not (tmp_path / "new").exists()
