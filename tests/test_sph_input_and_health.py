"""Bad input (issue 2): one clear error naming key, value and what is allowed, before any compute,
nothing written. Health guards: NaN, density band, leaving the domain, dt floor -> an error naming
step, time, particle, position and value; a failed run leaves no file."""
import copy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from fluid_stage import HealthError, sph_loops as L
from fluid_stage.run import run_scene
from fluid_stage.scenes import ConfigError, build_scene, load_scene, validate_scene
from fluid_stage.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
BASE = yaml.safe_load((ROOT / "config" / "scenes" / "dambreak_coarse.yaml").read_text())


def _with(path, value):
    cfg = copy.deepcopy(BASE)
    d = cfg
    keys = path.split(".")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
    d[keys[-1]] = value
    return cfg


@pytest.mark.parametrize("path,value,words", [
    ("geometry.tank_lenght", 0.5, ["unknown key", "geometry.tank_lenght", "allowed", "tank_length"]),
    ("physics.viscosity", "sps", ["physics.viscosity", "'sps'", "laminar_sps"]),
    ("geometry.dp", "0.005", ["geometry.dp", "'0.005'", "a number"]),
    ("geometry.dp", 0.0, ["geometry.dp", "0.0", "> 0"]),
    ("geometry.dp", -0.01, ["geometry.dp", "-0.01", "> 0"]),
    ("geometry.water_height", 0, ["geometry.water_height", "0", "> 0"]),
    ("solver.t_end", -1.0, ["solver.t_end", "-1.0", "> 0"]),
    ("geometry.water_height", 0.3, ["geometry.water_height", "0.3", "outside the tank",
                                    "tank_height"]),
    ("geometry.water_width", 0.7, ["geometry.water_width", "0.7", "outside the tank"]),
    ("physics.coefsound", 4, ["physics.coefsound", "4", ">= 5"]),
    ("solver.cfl", 1.0, ["solver.cfl", "1.0", "< 1"]),
    ("solver.cfl", 1.5, ["solver.cfl", "1.5", "< 1"]),
    ("physics.kernel", "gauss", ["physics.kernel", "'gauss'", "'cubic'", "'wendland'"]),
])
def test_bad_scene_names_key_value_allowed(path, value, words):
    with pytest.raises(ConfigError) as e:
        validate_scene(_with(path, value))
    msg = str(e.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, (w, msg)


def test_bad_config_through_cli_writes_nothing(tmp_path):
    cfg_file = tmp_path / "bad.yaml"
    cfg_file.write_text(yaml.safe_dump(_with("physics.coefsound", 3.0)))
    out = tmp_path / "out.nc"
    r = subprocess.run([sys.executable, "-m", "fluid_stage", "run", "--config", str(cfg_file),
                        "--out", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2
    assert "physics.coefsound" in r.stderr and "3.0" in r.stderr and ">= 5" in r.stderr
    assert not out.exists() and not list(tmp_path.glob("out.nc*"))


def test_cli_run_smoke(tmp_path):
    """Every CLI runs once with a small step budget (CONVENTIONS, tests as a ladder)."""
    out = tmp_path / "db.nc"
    r = subprocess.run([sys.executable, "-m", "fluid_stage", "run", "--config",
                        str(ROOT / "config" / "scenes" / "dambreak_coarse.yaml"), "--out", str(out),
                        "--threads", "1", "--max-steps", "3"], capture_output=True, text=True,
                       cwd=ROOT)
    assert r.returncode == 0, r.stderr
    import netCDF4
    with netCDF4.Dataset(out) as ds:
        assert ds.featureType == "trajectory"
        assert ds["x"].units == "m" and ds["time"].units == "s"
        assert ds["x"].shape == (2, ds.dimensions["particle"].size)
        assert "git_commit" in ds.ncattrs() and "config_json" in ds.ncattrs()
        assert int(ds.steps) == 3


def _small_sim(**opt_overrides):
    cfg = validate_scene(copy.deepcopy(BASE))
    particles, opt, domain, info = build_scene(cfg)
    for k, v in opt_overrides.items():
        setattr(opt, k, v)
    return Simulation(particles, opt, domain, threads=1)


def _assert_names_everything(msg, sim, what):
    assert what in msg
    for word in ("step", "t =", "particle", "x=", "z="):
        assert word in msg, (word, msg)


def test_guard_density_band():
    sim = _small_sim(density_band=0.002)
    with pytest.raises(HealthError) as e:
        sim.advance(t_stop=0.05)
    _assert_names_everything(str(e.value), sim, "density")
    assert e.value.code == L.ERR_DENSITY and abs(e.value.value / 1000 - 1) > 0.002
    assert e.value.step >= 1


def test_guard_nan():
    sim = _small_sim()
    i = int(np.flatnonzero(sim.kind == 0)[5])
    sim.u[i] = np.nan
    with pytest.raises(HealthError) as e:
        sim.advance(n_steps=5)
    _assert_names_everything(str(e.value), sim, "non-finite")
    assert e.value.step == 1


def test_guard_leaving_domain():
    sim = _small_sim()
    i = int(np.argmax(np.where(sim.kind == 0, sim.z, -1)))   # the top fluid particle
    pid = int(sim.pid[i])
    sim.w[i] = 4.0                                           # shot upwards
    lid = sim.z[i] + 0.001
    sim.fp[L.F_Z_MAX] = lid                                  # a low lid for the domain box
    with pytest.raises(HealthError) as e:
        sim.advance(n_steps=200)
    _assert_names_everything(str(e.value), sim, "left the domain")
    assert e.value.code == L.ERR_LEFT_DOMAIN
    assert e.value.particle == pid and e.value.value > lid and e.value.position[1] > lid


def test_guard_dt_floor():
    sim = _small_sim(dt_min_factor=2.0)       # floor above any CFL time step
    sim.fp[L.F_DT_MIN] = 2.0 * sim.options.cfl * sim.options.smoothing_length / sim.options.sound_speed
    with pytest.raises(HealthError) as e:
        sim.advance(n_steps=3)
    _assert_names_everything(str(e.value), sim, "time step")
    assert e.value.code == L.ERR_DT_FLOOR


def test_failed_run_leaves_no_file(tmp_path):
    cfg = load_scene(ROOT / "config" / "scenes" / "dambreak_coarse.yaml")
    cfg["solver"]["density_band"] = 0.002
    out = tmp_path / "fail.nc"
    with pytest.raises(HealthError):
        run_scene(cfg, out, threads=1)
    assert not out.exists() and not list(tmp_path.glob("fail.nc*"))


# ---- bad input found in review: non-finite numbers, --out, --config, --max-steps ------------
@pytest.mark.parametrize("path,value,shown", [
    ("solver.t_end", float("nan"), "nan"), ("geometry.dp", float("nan"), "nan"),
    ("physics.nu0", float("inf"), "inf"), ("output.interval", float("-inf"), "-inf"),
    ("geometry.tank_length", float("inf"), "inf"), ("solver.cfl", float("nan"), "nan"),
])
def test_non_finite_numbers_are_refused(path, value, shown):
    with pytest.raises(ConfigError) as e:
        validate_scene(_with(path, value))
    msg = str(e.value)
    assert f"'{path}' = {shown}" in msg and "allowed a finite number" in msg, msg


def _scene_cli(args, capsys):
    from fluid_stage.cli import main
    rc = main(["run"] + [str(a) for a in args])
    return rc, capsys.readouterr().err


def test_nan_t_end_through_cli_writes_nothing(tmp_path, capsys):
    cfg_file = tmp_path / "nan.yaml"
    cfg_file.write_text(yaml.safe_dump(_with("solver.t_end", float("nan"))))
    out = tmp_path / "out.nc"
    rc, err = _scene_cli(["--config", cfg_file, "--out", out, "--max-steps", 2], capsys)
    assert rc == 2 and err.count("error:") == 1
    assert "solver.t_end" in err and "nan" in err and "finite" in err
    assert not list(tmp_path.glob("out.nc*"))


def test_bad_out_refused_before_any_work(tmp_path, capsys):
    cfg_file = ROOT / "config" / "scenes" / "dambreak_coarse.yaml"
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    outdir = tmp_path / "outdir"
    outdir.mkdir()
    for out, words in [(outdir, ["is a directory"]),
                       (Path("/proc/nope/x.nc"), ["cannot write in '/proc'"]),
                       (a_file / "x.nc", ["is not a directory"]),
                       (cfg_file, ["the same file as --config"])]:
        before = sorted(tmp_path.rglob("*"))
        rc, err = _scene_cli(["--config", cfg_file, "--out", out, "--max-steps", 1], capsys)
        assert rc == 2 and err.count("error:") == 1, err
        assert f"--out = {str(out)!r}" in err and "allowed" in err, err
        for w in words:
            assert w in err, (w, err)
        assert sorted(tmp_path.rglob("*")) == before
        assert not Path(str(out) + ".part").exists() and not Path(str(outdir) + ".part").exists()
    assert list(outdir.iterdir()) == []


def test_config_directory_or_binary_is_one_clear_error(tmp_path, capsys):
    binary = tmp_path / "field.nc"
    binary.write_bytes(b"\x89HDF\r\n\x1a\n\x00\x00\xff\xfe" * 8)
    out = tmp_path / "out.nc"
    for cfg, word in [(tmp_path, "is a directory"), (binary, "is a binary file")]:
        with pytest.raises(ConfigError, match=word) as e:
            load_scene(cfg)
        assert str(cfg) in str(e.value) and "\n" not in str(e.value)
        rc, err = _scene_cli(["--config", cfg, "--out", out], capsys)
        assert rc == 2 and err.count("error:") == 1 and str(cfg) in err and word in err, err
    assert not list(tmp_path.glob("out.nc*"))


@pytest.mark.parametrize("value", ["-5", "0", "two"])
def test_max_steps_below_one_is_refused(tmp_path, capsys, value):
    out = tmp_path / "out.nc"
    with pytest.raises(SystemExit) as e:
        _scene_cli(["--config", ROOT / "config" / "scenes" / "dambreak_coarse.yaml", "--out", out,
                    "--max-steps", value], capsys)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert f"--max-steps = {value!r}: allowed an integer >= 1" in err, err
    assert not list(tmp_path.glob("out.nc*"))
