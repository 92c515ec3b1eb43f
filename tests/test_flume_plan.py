"""Flume scene from a wave case: default paddle position, freeboard, particles, bad input.

References: REFERENCE.md §1 (W1 dispersion), §4 (G1/G2 Biesel stroke); linear wavemaker
theory for the evanescent modes (Dean & Dalrymple 1991 §6.3: w^2 = -g k_n tan(k_n h)).
No SPH time stepping here (fast).
"""
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from fluid_stage import flume as F
from fluid_stage import wave_theory as wt

XIE = {"xie1": (1.17, 0.05, 0.30), "xie4": (1.86, 0.055, 0.30)}


def _plan(case="xie1", **section):
    return F.plan_from_args(None, case, section)


@pytest.mark.parametrize("case", ["xie1", "xie4"])
def test_default_paddle_position_from_the_case(case):
    T, H, h = XIE[case]
    k1 = F.first_evanescent_wavenumber(T, h)
    omega = 2 * math.pi / T
    # k1 solves the evanescent dispersion relation, in (pi/2, pi)/h
    assert abs(omega ** 2 + 9.81 * k1 * math.tan(k1 * h)) < 1e-9 * omega ** 2
    assert 0.5 * math.pi < k1 * h < math.pi
    p = _plan(case)
    L = wt.wavelength(T, h)
    S = wt.piston_stroke(H, T, h)
    expected = L + math.log(100) / k1 + S / 2
    # rounded up to dp, then to the particle lattice (one dp at most)
    assert abs(p.paddle_x - expected) <= p.dp + 1e-12
    assert p.paddle_x >= L + S / 2                      # >= one wavelength of standing wave
    assert p.paddle_x <= 1.5 * L                         # no longer than needed
    # evanescent mode decayed to ~1 % between the paddle's forward-most face and x = L
    assert math.exp(-k1 * (p.paddle_x - S / 2 - L)) < 0.0125
    # freeboard: wall and paddle tops at least h + 2H
    assert p.wall_top >= h + 2 * H
    # REFERENCE W1 wavelength, G2 stroke (the stroke the paddle position above is made of)
    ref_L = {"xie1": 1.7118, "xie4": 3.0045}[case]
    assert abs(p.L - ref_L) / ref_L < 1e-4
    ref_S = {"xie1": 0.04660, "xie4": 0.08795}[case]
    assert S == pytest.approx(ref_S, abs=5e-6)


def test_default_grid_gauges_probes_cover_sediment_region_and_water_column():
    p = _plan("xie1")
    assert p.grid_x[0] == 0.0 and p.grid_x[-1] >= 1.09 * p.L      # wall to ~1.1 L
    assert p.grid_z[0] == 0.0 and p.grid_z[-1] >= p.h + 1.5 * p.H - 1e-12
    assert np.allclose(np.diff(p.grid_x), p.dp) and np.allclose(np.diff(p.grid_z), p.dp / 2)
    assert p.gauge_x.size >= 20 and p.gauge_x[0] == pytest.approx(3 * p.dp)
    assert p.gauge_x.max() < p.paddle_x - 0.5 * wt.piston_stroke(p.H, p.T, p.h)
    assert p.dt_frame == pytest.approx(p.T / 50)
    assert p.t_store0 == pytest.approx(8 * p.T) and p.t_end == pytest.approx(15 * p.T)


def test_particles_fill_the_flume_and_the_piston_is_body_0():
    from fluid_stage.sph_loops import FIXED_BOUNDARY, FLUID, MOVING_BOUNDARY
    p = _plan("xie1", dp=0.025)
    opt = F.solver_options_for(p.section, p.h)
    parts, info = F.flume_particles(p, opt)
    fl = parts["kind"] == FLUID
    # fluid exactly fills [0, X_p] x [0, h] with dp^2 squares (mass = rho0 dp^2 each)
    assert fl.sum() * p.dp ** 2 == pytest.approx(p.paddle_x * p.h, rel=1e-12)
    assert parts["x"][fl].min() == pytest.approx(p.dp / 2)
    assert parts["x"][fl].max() == pytest.approx(p.paddle_x - p.dp / 2)
    pis = parts["kind"] == MOVING_BOUNDARY
    assert np.all(parts["body"][pis] == 0) and np.all(parts["x"][pis] > p.paddle_x)
    assert parts["z"][pis].max() > p.h + 2 * p.H - p.dp
    fixed = parts["kind"] == FIXED_BOUNDARY
    # the bed reaches under the piston's rearmost position plus its layers
    assert parts["x"][fixed].max() > p.paddle_x + p.excursion + p.layers * p.dp
    assert p.layers * p.dp >= 2 * opt.smoothing_length       # kernel support covered


@pytest.mark.parametrize("section, case, fragment", [
    ({}, "bad_H", "H = 0.35"),                                      # H >= h
    ({"paddle_x": 1.2}, "xie1", "flume.paddle_x = 1.2"),            # wavelength does not fit
    ({"grid": {"x_max": 5.0}}, "xie1", "flume.grid.x_max = 5.0"),   # grid outside
    ({"grid": {"z_min": -0.1}}, "xie1", "flume.grid.z_min = -0.1"),
    ({"grid": {"z_max": 1.0}}, "xie1", "flume.grid.z_max = 1.0"),
    ({"gauges": [0.5, 3.0]}, "xie1", "flume.gauges[1] = 3.0"),      # gauge outside the water
    ({"probes": [[0.4, 0.29]]}, "xie1", "flume.probes[0]"),         # probe above the trough
    ({"run": {"frames_per_period": 8}}, "xie1", "coarser than T/10"),
    ({"dp": 0.04}, "xie1", "flume.dp = 0.04"),                      # H/dp < 2
    ({"physics": {"kernel": "gauss"}}, "xie1", "flume.physics.kernel = 'gauss'"),
    ({"wavemaker": {"absorption": "yes"}}, "xie1", "flume.wavemaker.absorption"),
    ({"bogus": 1}, "xie1", "flume.bogus"),
    ({"wavemaker": {"height_gain": 3.0}}, "xie1", "flume.wavemaker.height_gain = 3.0"),
    ({"wavemaker": {"height_gain": {"xie1": "big"}}}, "xie1",
     "flume.wavemaker.height_gain.xie1 = 'big'"),
    ({"wavemaker": {"height_gain": 1.5}}, "steep", "the paddle height 1.5 H"),   # > Miche
    ({"wavemaker": {"height_gain": {"xie9": 1.1}}}, "xie1",         # a case that does not exist
     "flume.wavemaker.height_gain.xie9 = 1.1: unknown case; allowed case names: bad_H, steep, "
     "xie1, xie2, xie3, xie4"),
    ({"dp": float("nan")}, "xie1", "flume.dp = nan"),                # non-finite numbers
    ({"grid": {"x_min": float("inf")}}, "xie1", "flume.grid.x_min = inf"),
    ({"wavemaker": {"height_gain": {"xie1": float("nan")}}}, "xie1",
     "flume.wavemaker.height_gain.xie1 = nan"),
    ({"probes": [[float("nan"), 0.01]]}, "xie1", "flume.probes[0] = [nan, 0.01]"),
])
def test_bad_input_one_clear_error_naming_the_key(section, case, fragment):
    extra = {"bad_H": {"T": 1.17, "H": 0.35, "h": 0.30}, "steep": {"T": 1.17, "H": 0.15, "h": 0.30}}
    with pytest.raises(F.FlumeConfigError) as e:
        from fluid_stage.analytic import load_cases, wave_case
        cases = load_cases(None, extra)
        F.make_plan(case, wave_case(case, cases), section, known_cases=cases)
    assert fragment in str(e.value)
    assert "allowed" in str(e.value)


def test_cli_bad_input_writes_nothing(tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"flume": {"gauges": [0.5, 3.0]}}))
    out = tmp_path / "sub" / "f.nc"
    rc = F.cli_run(["--config", str(cfg), "--case", "xie1", "--out", str(out)])
    assert rc == 2
    err = capsys.readouterr().err
    assert err.count("error:") == 1 and "flume.gauges[1] = 3.0" in err
    assert not out.exists() and not (tmp_path / "sub").exists()
    rc = F.cli_run(["--case", "nosuch", "--out", str(out)])
    assert rc == 2 and "unknown wave case" in capsys.readouterr().err


def test_default_config_file_is_valid_and_matches_the_schema_defaults():
    doc = yaml.safe_load(F.DEFAULT_CONFIG_PATH.read_text())
    p_file = F.plan_from_args(F.DEFAULT_CONFIG_PATH, "xie1")
    p_default = _plan("xie1")
    assert p_file.section == p_default.section
    assert doc["flume"]["physics"]["coefh"] == 1.41 and doc["flume"]["physics"]["coefsound"] == 10


def test_core_cli_dispatches_flume_runs(tmp_path, capsys):
    from fluid_stage.cli import main
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"flume": {"run": {"frames_per_period": 5}}}))
    out = tmp_path / "f.nc"
    # a config with a flume: section goes to the flume even without --case (which it needs)
    assert F.is_flume_invocation(["--config", str(cfg), "--out", str(out)])
    assert main(["run", "--config", str(cfg), "--case", "xie1", "--out", str(out)]) == 2
    assert "coarser than T/10" in capsys.readouterr().err and not out.exists()
    scene = tmp_path / "s.yaml"
    scene.write_text(yaml.safe_dump({"scene": "dambreak"}))
    assert not F.is_flume_invocation(["--config", str(scene), "--out", str(out)])


def test_awas_gauge_follows_the_face_clear_of_the_piston_kernel_support():
    """Default: the AWAS gauge rides 2h + dp in front of the moving face, so its kernel support
    (2h) never reaches the piston particles (the fluid ends ~dp/2 before the face); 'fixed'
    keeps S/2 + 5 dp from the mean face; a follow distance inside the support is refused."""
    p = _plan("xie2")
    h_sph = p.section["physics"]["coefh"] * p.dp
    assert p.section["wavemaker"]["awas_gauge"] == "follow"
    assert p.awas_gauge_distance == pytest.approx(2 * h_sph + p.dp)
    q = _plan("xie2", wavemaker={"awas_gauge": "fixed"})
    S = wt.piston_stroke(q.H, q.T, q.h)
    assert q.awas_gauge_distance == pytest.approx(0.5 * S + 5 * q.dp)
    with pytest.raises(F.FlumeConfigError, match="awas_gauge_distance = 0.02"):
        _plan("xie2", wavemaker={"awas_gauge_distance": 0.02})


def test_height_gain_drives_the_paddle_for_gain_times_H_and_keeps_the_case_H():
    """Wave-height calibration (flume.wavemaker.height_gain): the Biesel stroke (REFERENCE G1,
    linear in H) and the AWAS target are those of gain * H; the case's H, against which the
    validation scores the wave, is unchanged. A {case: gain} mapping gives unnamed cases 1."""
    base = _plan("xie4")
    cal = _plan("xie4", wavemaker={"height_gain": 1.12})
    assert cal.H == base.H and math.isclose(cal.paddle_H, 1.12 * base.H, rel_tol=1e-12)
    wb, wc = F.make_wavemaker(base), F.make_wavemaker(cal)
    assert math.isclose(wc.stroke, 1.12 * wb.stroke, rel_tol=1e-12)
    assert math.isclose(wc.target_elevation(3.0, 0.1), 1.12 * wb.target_elevation(3.0, 0.1),
                        rel_tol=1e-12)
    assert cal.section["wavemaker"]["height_gain"] == 1.12
    mapped = {"wavemaker": {"height_gain": {"xie4": 1.12, "xie3": 1.08}}}
    assert math.isclose(_plan("xie4", **mapped).paddle_H, cal.paddle_H, rel_tol=1e-12)
    assert _plan("xie1", **mapped).paddle_H == _plan("xie1").H
    assert _plan("xie1", **mapped).section["wavemaker"]["height_gain"] == 1.0


def test_cli_refuses_unknown_gain_case_log_level_bad_config_and_out(tmp_path, capsys):
    out = tmp_path / "sub" / "f.nc"
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"flume": {"wavemaker": {"height_gain": {"xie9": 1.1}}}}))
    assert F.cli_run(["--config", str(cfg), "--case", "xie1", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("error:") == 1 and "height_gain.xie9 = 1.1: unknown case" in err
    assert "xie1, xie2, xie3, xie4" in err
    # a case added by the config's own cases: is a known case
    cfg.write_text(yaml.safe_dump({"flume": {"wavemaker": {"height_gain": {"mine": 1.1}},
                                             "run": {"frames_per_period": 5}},
                                   "cases": {"mine": {"T": 1.17, "H": 0.05, "h": 0.30}}}))
    assert F.cli_run(["--config", str(cfg), "--case", "xie1", "--out", str(out)]) == 2
    assert "coarser than T/10" in capsys.readouterr().err      # got past the gain check
    assert F.cli_run(["--case", "xie1", "--log-level", "FOO", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--log-level" in err and "'FOO'" in err and "'INFO'" in err
    binary = tmp_path / "field.nc"
    binary.write_bytes(b"\x89HDF\r\n\x1a\n\x00\x00\xff\xfe" * 8)
    for bad, word in [(tmp_path, "is a directory"), (binary, "is a binary file")]:
        assert F.cli_run(["--config", str(bad), "--case", "xie1", "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("error:") == 1 and f"--config = {str(bad)!r}: {word}" in err, err
    outdir = tmp_path / "outdir"
    outdir.mkdir()
    for bad, word in [(outdir, "is a directory"), (Path("/proc/nope/x.nc"), "cannot write in")]:
        assert F.cli_run(["--case", "xie1", "--out", str(bad)]) == 2
        err = capsys.readouterr().err
        assert f"--out = {str(bad)!r}: {word}" in err, err
    assert not (tmp_path / "sub").exists() and list(outdir.iterdir()) == []
    assert not list(tmp_path.glob("*.part"))


def test_cli_health_stop_exits_3_with_the_diagnostic(tmp_path, capsys, monkeypatch):
    """A health stop of the flume exits 3, as the SPH scene, the analytic source and the DEM do
    (2 is bad input); the message is the guard's (the solver itself is tested in test_flume_sph)."""
    from fluid_stage.simulation import HealthError

    def stops(plan, out, threads=None):
        raise HealthError("step 12, t = 0.0042 s: particle 7 at (0.1, 0.2) has rho = nan")
    monkeypatch.setattr(F, "run_flume", stops)
    rc = F.cli_run(["--case", "xie1", "--out", str(tmp_path / "f.nc")])
    assert rc == 3
    assert "particle 7" in capsys.readouterr().err
    assert not (tmp_path / "f.nc").exists()
