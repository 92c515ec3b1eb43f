"""CLI, file layouts, resume, bad input (issue 3 items 3, 5, 6 and "Bad input")."""
import json
import re
import shutil
import subprocess
import sys

import netCDF4
import numpy as np
import pytest
import yaml

from sediment_stage import config, io, run as runmod
from sediment_stage.config import ConfigError
from sediment_stage.synthetic import uniform_field

BED = {"grain": {"diameter": 0.004}, "bed": {"x1": 0.06, "thickness": 0.012, "seed": 2,
                                             "ke_threshold": 1e-9}}
RUN = {"grain": {"diameter": 0.004},
       "fluid": {"source": "cycle", "duration": 0.02},
       "output": {"snapshot_interval": 0.004, "diag_interval": 0.002, "sections": [0.02, 0.04],
                  "checkpoint_interval": 1e-9}}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("dem")
    (d / "bed.yaml").write_text(yaml.safe_dump(BED))
    (d / "run.yaml").write_text(yaml.safe_dump(RUN))
    uniform_field(d / "fluid.nc", U=0.25, x=(-0.01, 0.1), z=(-0.02, 0.05), t1=1.0)
    r = subprocess.run([sys.executable, "-m", "sediment_stage", "bed", "--config",
                        str(d / "bed.yaml"), "--out", str(d / "bed.nc")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d


def test_bed_file_layout_and_reproducible(files):
    with netCDF4.Dataset(files / "bed.nc") as ds:
        for v in ("x", "z", "diameter", "fixed"):
            assert v in ds.variables
        a = {k: ds.getncattr(k) for k in ds.ncattrs()}
        x = ds["x"][:]
        fixed = ds["fixed"][:]
    assert a["grain_diameter"] == 0.004 and a["seed"] == 2
    assert a["n_free"] + a["n_fixed"] == x.size and fixed.sum() == a["n_fixed"]
    assert a["kinetic_energy_per_grain"] < 1e-9
    assert 0.75 < a["packing_fraction"] < 0.91          # 2D discs: random ~0.82, hex 0.907
    assert "config_json" in a and "git_commit" in a
    # reproducible from the seed (in-process settle equals the CLI file)
    s, info = runmod.bedmod.settle(config.validate(BED))
    assert np.allclose(s.x, x, rtol=0, atol=1e-12)


def test_run_cli_writes_trajectory_file(files):
    r = subprocess.run([sys.executable, "-m", "sediment_stage", "run", "--config",
                        str(files / "run.yaml"), "--fluid", str(files / "fluid.nc"), "--bed",
                        str(files / "bed.nc"), "--out", str(files / "sed.nc"), "--threads", "1"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "run:" in r.stderr
    with netCDF4.Dataset(files / "sed.nc") as ds:
        assert ds.featureType == "trajectory"
        assert ds["x"].dimensions == ("time", "particle")
        assert ds["flux"].dimensions == ("diag", "section", "mode")
        assert ds.mode_names == "bed_load,saltation,suspended"
        assert ds.dimensions["time"].size == 6 and ds.dimensions["diag"].size == 10
        assert ds.shields_scaling == "gravity_viscosity" and ds.lab_grain_diameter == 1.2e-4
        assert "inputs_provenance" in ds.ncattrs()
        assert np.all(np.isfinite(ds["x"][:]))
        # the solver's cost counters, the same numbers as the closing log line
        m = re.search(r"run: (\d+) steps, (\d+) rebuilds", r.stderr)
        assert m and int(ds.n_steps) == int(m.group(1)) and int(ds.n_verlet_rebuilds) == int(m.group(2))
        assert 0 < int(ds.n_verlet_rebuilds) <= int(ds.n_steps)
        assert float(ds.steps_per_verlet_rebuild) == pytest.approx(ds.n_steps / ds.n_verlet_rebuilds)
    assert not (files / "sed.nc.part").exists()
    assert not (files / "sed.nc.checkpoint.npz").exists()


def _kill_after_checkpoint(files, cfg, out, monkeypatch, at=4, fluid_override=None, **run_kw):
    """Run until snapshot number ``at`` and die there (a checkpoint exists: interval 1e-9 s)."""
    calls = {"n": 0}
    orig = io.SedimentWriter.snapshot

    def dying(self, k, t, s):
        calls["n"] += 1
        if calls["n"] == at:
            raise KeyboardInterrupt("killed")
        return orig(self, k, t, s)

    monkeypatch.setattr(io.SedimentWriter, "snapshot", dying)
    with pytest.raises(KeyboardInterrupt):
        runmod.run(cfg, fluid_override or files / "fluid.nc", files / "bed.nc", out, **run_kw)
    monkeypatch.setattr(io.SedimentWriter, "snapshot", orig)
    assert not out.exists()
    assert out.with_name(out.name + ".checkpoint.npz").exists()


@pytest.mark.parametrize("dispersion, rolling", [("none", 0.0), ("langevin", 0.0), ("none", 0.2)])
def test_resume_equals_uninterrupted(files, monkeypatch, dispersion, rolling):
    """With the random walk too: its normals are a hash of (seed, grain, step), and ζ is in the
    checkpoint (engine.DemSystem.ff); with rolling resistance, whose moments are in the
    checkpoint's springs (engine.DemSystem.rolling_moment)."""
    run_cfg = json.loads(json.dumps(RUN))
    run_cfg["fluid"]["turbulent_dispersion"] = {"model": dispersion}
    run_cfg["contact"] = {"rolling_friction": rolling}
    cfg = config.validate(run_cfg)
    tag = f"{dispersion}_{rolling}"
    ref = files / f"ref_{tag}.nc"
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", ref)
    out = files / f"res_{tag}.nc"
    _kill_after_checkpoint(files, cfg, out, monkeypatch)
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out, resume=True)
    with netCDF4.Dataset(ref) as a, netCDF4.Dataset(out) as b:
        for v in ("time", "x", "z", "u", "w", "omega", "kinetic_energy", "flux",
                  "transport_rate"):
            assert a[v].shape == b[v].shape, v
            assert np.allclose(a[v][:], b[v][:], rtol=1e-6, atol=1e-12), v
        assert a.turbulent_dispersion == dispersion


def test_resume_refuses_a_checkpoint_of_other_inputs_and_auto_starts_over(files, tmp_path,
                                                                          monkeypatch, caplog):
    """A checkpoint is resumed only against the configuration and the very input files it was
    made from: strict --resume refuses another fluid file; --resume-auto (the workflow rule's
    choice) discards the stale checkpoint with a warning and gives the uninterrupted result."""
    cfg = config.validate(RUN)
    ref = tmp_path / "ref.nc"
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", ref)
    out = tmp_path / "res.nc"
    _kill_after_checkpoint(files, cfg, out, monkeypatch)
    # a new fluid file with the same content: other provenance (creation time), so other inputs
    fluid2 = tmp_path / "fluid2.nc"
    uniform_field(fluid2, U=0.25, x=(-0.01, 0.1), z=(-0.02, 0.05), t1=1.0)
    with netCDF4.Dataset(fluid2, "a") as ds:
        ds.created = "2000-01-01T00:00:00+00:00"
    # the refusal names the input and the provenance key that differ (the .part file's record)
    with pytest.raises(ConfigError, match=r"other fluid or bed files: fluid differs in created "
                                          r"\(.* -> 2000-01-01"):
        runmod.run(cfg, fluid2, files / "bed.nc", out, resume=True)
    assert (tmp_path / "res.nc.checkpoint.npz").exists()        # refused: nothing touched
    # another configuration: refused too, naming the key and both values
    other = config.validate({**RUN, "contact": {"friction": 0.3}})
    with pytest.raises(ConfigError, match=r"another configuration: contact\.friction "
                                          r"\(0\.55 -> 0\.3\)"):
        runmod.run(other, files / "fluid.nc", files / "bed.nc", out, resume=True)
    caplog.set_level("WARNING", logger="sediment_stage")
    runmod.run(cfg, fluid2, files / "bed.nc", out, resume="auto")
    assert "discarding checkpoint" in caplog.text and "other fluid or bed files" in caplog.text
    assert not (tmp_path / "res.nc.checkpoint.npz").exists()
    with netCDF4.Dataset(ref) as a, netCDF4.Dataset(out) as b:
        assert a["time"].shape == b["time"].shape
        assert np.allclose(a["x"][:], b["x"][:], rtol=1e-6, atol=1e-12)


def test_resume_refuses_a_checkpoint_of_another_compile_target(files, tmp_path, monkeypatch,
                                                              caplog):
    """A checkpoint continues bit for bit only under the compile target that wrote it (another
    vector width reorders the fastmath sums and the contacts amplify it: docs/results.md § Which
    bits decide a test-1 record), so one written on another host (simulated: the recorded target
    says AVX-512) is refused by --resume, naming both CPUs, and discarded by --resume-auto."""
    cfg = config.validate(RUN)
    out = tmp_path / "res.nc"
    _kill_after_checkpoint(files, cfg, out, monkeypatch)
    ck = tmp_path / "res.nc.checkpoint.npz"
    st = dict(np.load(ck, allow_pickle=False))
    mine = json.loads(str(st["codegen"]))
    from field_contract import codegen_target
    assert mine["cpu"] == codegen_target()["codegen_cpu"]
    st["codegen"] = json.dumps({"cpu": "znver4", "features": "+avx2,+avx512f,+fma"})
    np.savez(ck, **st)
    with pytest.raises(ConfigError, match=rf"another compile target \(znver4 -> {mine['cpu']}"):
        runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out, resume=True)
    assert ck.exists()                                             # refused: nothing touched
    caplog.set_level("WARNING", logger="sediment_stage")
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out, resume="auto")
    assert "discarding checkpoint" in caplog.text and "another compile target" in caplog.text
    assert out.exists() and not ck.exists()


def test_resume_refuses_a_field_rewritten_by_another_post_processing_step(files, tmp_path,
                                                                         monkeypatch):
    """The streaming closure (and the field swaps) copy the raw field file, attributes and all,
    and add a record of their own (``<step>_provenance``). Two closed files made from one raw file
    with other closure parameters differ only there, so that record must be part of the inputs a
    checkpoint is checked against: once a checkpoint made on the old closure was resumed on the
    new one (a 6 cm-bed run of test 2, caught by the log's "resumed from" at t = 11.2 s)."""
    cfg = config.validate(RUN)
    closed = []
    for name, width in (("closed_a.nc", 0.25), ("closed_b.nc", 0.0)):
        p = tmp_path / name
        shutil.copyfile(files / "fluid.nc", p)
        with netCDF4.Dataset(p, "a") as ds:
            ds.setncattr("streaming_closure_provenance", json.dumps(
                {"stage": "fluid_stage.streaming_closure",
                 "config_json": json.dumps({"progressive_smoothing_wavelengths": width})}))
        closed.append(p)
    out = tmp_path / "res.nc"
    _kill_after_checkpoint(files, cfg, out, monkeypatch, fluid_override=closed[0])
    with pytest.raises(ConfigError, match="other fluid or bed files"):
        runmod.run(cfg, closed[1], files / "bed.nc", out, resume=True)
    with pytest.raises(ConfigError, match="other fluid or bed files"):
        runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out, resume=True)   # the raw file
    runmod.run(cfg, closed[0], files / "bed.nc", out, resume=True)                # its own: fine
    assert out.exists()


def test_resume_auto_continues_a_matching_checkpoint(files, tmp_path, monkeypatch, caplog):
    cfg = config.validate(RUN)
    ref = tmp_path / "ref.nc"
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", ref)
    out = tmp_path / "res.nc"
    _kill_after_checkpoint(files, cfg, out, monkeypatch)
    caplog.set_level("INFO", logger="sediment_stage")
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out, resume="auto")
    assert "resumed from" in caplog.text and "discarding" not in caplog.text
    with netCDF4.Dataset(ref) as a, netCDF4.Dataset(out) as b:
        for v in ("time", "x", "u", "flux"):
            assert a[v].shape == b[v].shape, v
            assert np.allclose(a[v][:], b[v][:], rtol=1e-6, atol=1e-12), v


def test_a_fresh_start_removes_the_earlier_checkpoint(files, tmp_path, monkeypatch, caplog):
    """A run started over (no --resume) beside an interrupted one's checkpoint removes that
    checkpoint: killed again before its own first checkpoint, it leaves nothing to resume, and
    --resume-auto then gives the uninterrupted result. (The old checkpoint used to survive next to
    the new .part, and a resume joined them into a file with masked snapshots, exit 0.) A
    checkpoint is also tied to its .part by the .part's creation stamp."""
    cfg = config.validate(RUN)
    ref = tmp_path / "ref.nc"
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", ref)
    out = tmp_path / "res.nc"
    ckpt, part = out.with_name(out.name + ".checkpoint.npz"), out.with_name(out.name + ".part")
    _kill_after_checkpoint(files, cfg, out, monkeypatch)
    caplog.set_level("INFO", logger="sediment_stage")

    def dies_at_once(self, k, t, s):
        raise KeyboardInterrupt("killed")
    monkeypatch.setattr(io.SedimentWriter, "snapshot", dies_at_once)
    with pytest.raises(KeyboardInterrupt):
        runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out)
    monkeypatch.undo()
    assert "removing the earlier checkpoint" in caplog.text
    assert not ckpt.exists() and not part.exists() and not out.exists()
    # a checkpoint beside a .part of another start is refused by name
    _kill_after_checkpoint(files, cfg, out, monkeypatch)
    with netCDF4.Dataset(part, "a") as ds:
        ds.setncattr("created", "2000-01-01T00:00:00+00:00")
    with pytest.raises(config.ConfigError, match="another partial output"):
        runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out, resume=True)
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out, resume="auto")
    with netCDF4.Dataset(ref) as a, netCDF4.Dataset(out) as b:
        for v in ("time", "x", "u", "flux"):
            assert a[v].shape == b[v].shape, v
            assert np.allclose(a[v][:], b[v][:], rtol=1e-6, atol=1e-12), v


def _with_duration(duration, **over):
    c = json.loads(json.dumps(RUN))
    c["fluid"]["duration"] = duration
    for k, v in over.items():
        sec, key = k.split(".")
        c.setdefault(sec, {})[key] = v
    return config.validate(c)


def test_extension_equals_one_uninterrupted_longer_run(files, tmp_path):
    """--extend-from: a finished 0.02 s run continued to 0.04 s gives exactly the 0.04 s run
    (every snapshot and diagnostic), like a resume; its provenance records the new duration and
    what it extends, and it keeps its own restart so it can be extended again."""
    f, b = files / "fluid.nc", files / "bed.nc"
    ref = tmp_path / "ref.nc"
    runmod.run(_with_duration(0.04), f, b, ref)
    short = tmp_path / "short.nc"
    runmod.run(_with_duration(0.02), f, b, short)
    assert (tmp_path / "short.nc.restart.npz").exists()
    long_ = tmp_path / "long.nc"
    runmod.run(_with_duration(0.04, **{"output.checkpoint_interval": 5.0}), f, b, long_,
               extend_from=short)
    with netCDF4.Dataset(ref) as a, netCDF4.Dataset(long_) as c, netCDF4.Dataset(short) as s0:
        assert s0["time"].shape[0] < c["time"].shape[0]
        for v in ("time", "x", "z", "u", "w", "omega", "diag_time", "kinetic_energy",
                  "max_overlap", "flux", "transport_rate"):
            assert a[v].shape == c[v].shape, v
            assert np.array_equal(a[v][:], c[v][:]), v
        assert json.loads(c.config_json)["fluid"]["duration"] == 0.04
        # the cost counters continue across the extension: those of one uninterrupted run
        assert (int(c.n_steps), int(c.n_verlet_rebuilds)) == (int(a.n_steps), int(a.n_verlet_rebuilds))
        assert int(s0.n_steps) < int(c.n_steps)
        assert json.loads(c.extended_from)["path"] == str(short)
        assert json.loads(c.extended_from)["time"] == pytest.approx(float(s0["time"][-1]))
    assert (tmp_path / "long.nc.restart.npz").exists()
    assert not (tmp_path / "long.nc.part").exists()
    with netCDF4.Dataset(short) as s0:              # the run it extends is left as it was
        assert s0["time"].shape[0] == 6


def test_extension_across_compile_targets_warns_and_continues(files, tmp_path, caplog):
    """A restart made under another compile target (simulated: its record says znver4, AVX-512)
    is still a valid state to continue, so --extend-from goes on, but it says in the log that the
    result is not the bits of one uninterrupted run; with its own target it says nothing."""
    f, b = files / "fluid.nc", files / "bed.nc"
    short = tmp_path / "short.nc"
    runmod.run(_with_duration(0.02), f, b, short)
    caplog.set_level("WARNING", logger="sediment_stage")
    runmod.run(_with_duration(0.04), f, b, tmp_path / "same.nc", extend_from=short)
    assert "compile target" not in caplog.text
    rs = tmp_path / "short.nc.restart.npz"
    st = dict(np.load(rs, allow_pickle=False))
    st["codegen"] = json.dumps({"cpu": "znver4", "features": "+avx2,+avx512f,+fma"})
    np.savez(rs, **st)
    runmod.run(_with_duration(0.04), f, b, tmp_path / "other.nc", extend_from=short)
    assert "another compile target (znver4 -> " in caplog.text
    assert "not bit for bit one uninterrupted run" in caplog.text
    assert (tmp_path / "other.nc").exists()


def test_extension_of_a_run_that_ends_between_snapshots(files, tmp_path):
    """A 0.018 s run (snapshots every 0.004 s) ends between snapshots and so carries its final
    state as an extra snapshot; extended to 0.04 s it still equals the uninterrupted 0.04 s run:
    the extension overwrites that extra snapshot with its next regular one (a workflow duration
    of 60 T rounds to diagnostic intervals, not to snapshot intervals, e.g. Xie test 2)."""
    f, b = files / "fluid.nc", files / "bed.nc"
    ref = tmp_path / "ref.nc"
    runmod.run(_with_duration(0.04), f, b, ref)
    odd = tmp_path / "odd.nc"
    runmod.run(_with_duration(0.018), f, b, odd)
    with netCDF4.Dataset(odd) as o:
        t_odd = np.asarray(o["time"][:])
    with netCDF4.Dataset(ref) as a:
        t_ref = np.asarray(a["time"][:])
    assert t_odd.size == 6 and not np.isin(t_odd[-1], t_ref)    # 5 regular + the extra final one
    long_ = tmp_path / "long.nc"
    runmod.run(_with_duration(0.04), f, b, long_, extend_from=odd)
    with netCDF4.Dataset(ref) as a, netCDF4.Dataset(long_) as c:
        for v in ("time", "x", "z", "u", "w", "omega", "diag_time", "kinetic_energy", "flux"):
            assert a[v].shape == c[v].shape, v
            assert np.array_equal(a[v][:], c[v][:]), v


def test_killed_extension_resumes_to_the_same_result(files, tmp_path, monkeypatch, caplog):
    """An extension killed after a checkpoint restarts from that checkpoint (--resume-auto, as
    the workflow rule passes) and still equals the uninterrupted longer run."""
    f, b = files / "fluid.nc", files / "bed.nc"
    ref = tmp_path / "ref.nc"
    runmod.run(_with_duration(0.04), f, b, ref)
    short = tmp_path / "short.nc"
    runmod.run(_with_duration(0.02), f, b, short)
    long_ = tmp_path / "long.nc"
    _kill_after_checkpoint(files, _with_duration(0.04), long_, monkeypatch, at=3, resume="auto",
                           extend_from=short)
    caplog.set_level("INFO", logger="sediment_stage")
    runmod.run(_with_duration(0.04), f, b, long_, resume="auto", extend_from=short)
    assert "resumed from" in caplog.text
    with netCDF4.Dataset(ref) as a, netCDF4.Dataset(long_) as c:
        for v in ("time", "x", "u", "omega", "flux", "kinetic_energy"):
            assert a[v].shape == c[v].shape, v
            assert np.array_equal(a[v][:], c[v][:]), v


def test_extension_refusals_name_what_differs(files, tmp_path):
    f, b = files / "fluid.nc", files / "bed.nc"
    short = tmp_path / "short.nc"
    runmod.run(_with_duration(0.02), f, b, short)
    out = tmp_path / "out.nc"
    cases = [
        (_with_duration(0.04, **{"contact.friction": 0.3}), f,
         r"differs in contact.friction \(0.55 -> 0.3\); an extension may change fluid.duration"),
        (_with_duration(0.02), f, r"already ran \d+ steps.*allowed is a longer duration"),
        (_with_duration(0.014), f, r"already ran"),
    ]
    fluid2 = tmp_path / "fluid2.nc"
    uniform_field(fluid2, U=0.25, x=(-0.01, 0.1), z=(-0.02, 0.05), t1=1.0)
    with netCDF4.Dataset(fluid2, "a") as ds:
        ds.created = "2000-01-01T00:00:00+00:00"
    cases.append((_with_duration(0.04), fluid2,
                  r"other fluid or bed files: fluid differs in created \(.* -> 2000-01-01"))
    # a closed field whose record the run lacks (made by a version that did not record the
    # closure): named, so the user knows to start over rather than suspect another fluid
    closed = tmp_path / "closed.nc"
    shutil.copyfile(f, closed)
    with netCDF4.Dataset(closed, "a") as ds:
        ds.setncattr("streaming_closure_provenance", json.dumps({"stage": "closure"}))
    cases.append((_with_duration(0.04), closed, r"fluid differs in streaming_closure_provenance "
                                                r"\(not in the record of short.nc\)"))
    for cfg, fl, match in cases:
        with pytest.raises(ConfigError, match=match):
            runmod.run(cfg, fl, b, out, extend_from=short)
        assert not out.exists() and not (tmp_path / "out.nc.part").exists()
    with pytest.raises(ConfigError, match="must be another file"):
        runmod.run(_with_duration(0.04), f, b, short, extend_from=short)
    nore = tmp_path / "nore.nc"
    runmod.run(_with_duration(0.02, **{"output.restart": False}), f, b, nore)
    assert not (tmp_path / "nore.nc.restart.npz").exists()
    with pytest.raises(ConfigError, match="no nore.nc.restart.npz"):
        runmod.run(_with_duration(0.04), f, b, out, extend_from=nore)
    frz = tmp_path / "frz.nc"
    runmod.run(_with_duration(0.02, **{"freeze.enabled": True}), f, b, frz)
    with pytest.raises(ConfigError, match="freeze shortcut"):
        runmod.run(_with_duration(0.04, **{"freeze.enabled": True}), f, b, out, extend_from=frz)


def test_cli_extend_from(files, tmp_path):
    short = tmp_path / "short.nc"
    runmod.run(_with_duration(0.02), files / "fluid.nc", files / "bed.nc", short)
    (tmp_path / "long.yaml").write_text(yaml.safe_dump({**RUN, "fluid": {"source": "cycle",
                                                                          "duration": 0.03}}))
    r = subprocess.run([sys.executable, "-m", "sediment_stage", "run", "--config",
                        str(tmp_path / "long.yaml"), "--fluid", str(files / "fluid.nc"), "--bed",
                        str(files / "bed.nc"), "--out", str(tmp_path / "long.nc"),
                        "--extend-from", str(short), "--resume-auto"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "extending" in r.stderr
    with netCDF4.Dataset(tmp_path / "long.nc") as ds:
        assert ds["time"][-1] == pytest.approx(0.03, abs=1e-4)      # whole diagnostic intervals


def _expect_error(files, tmp_path, match, cfg_over=None, fluid=None, bed=None):
    cfg = {k: dict(v) for k, v in RUN.items()}
    for k, v in (cfg_over or {}).items():
        cfg.setdefault(k, {}).update(v)
    out = tmp_path / "bad.nc"
    with pytest.raises(ConfigError, match=match):
        runmod.run(config.validate(cfg), fluid or files / "fluid.nc", bed or files / "bed.nc",
                   out)
    assert not out.exists() and not (tmp_path / "bad.nc.part").exists()


@pytest.mark.parametrize("key,value,name", [
    ("diameter", -0.004, "grain.diameter"), ("density", 0.0, "grain.density")])
def test_bad_grain_values(key, value, name):
    with pytest.raises(ConfigError, match=rf"{name} = {value!r}.*> 0"):
        config.validate({"grain": {key: value}})


def test_bad_stiffness():
    with pytest.raises(ConfigError, match=r"contact.stiffness_normal = -5.0"):
        config.validate({"contact": {"stiffness_normal": -5.0}})
    with pytest.raises(ConfigError, match=r"contact.stiffness_tangential = 0"):
        config.validate({"contact": {"stiffness_tangential": 0}})


def test_dt_above_stability_limit_names_the_limit():
    with pytest.raises(ConfigError, match=r"contact.dt = 4.5e-06 s is above the stability "
                                          r"limit [0-9.e-]+ s"):
        config.validate({"contact": {"stiffness_normal": 1e7}})


def test_bad_fluid_files(files, tmp_path):
    junk = tmp_path / "junk.nc"
    junk.write_text("not a netcdf file")
    _expect_error(files, tmp_path, "not a NetCDF-4 file", fluid=junk)
    small = uniform_field(tmp_path / "small.nc", U=0.1, x=(0.0, 0.03), z=(-0.02, 0.05))
    _expect_error(files, tmp_path, "does not cover the bed region", fluid=small)
    _expect_error(files, tmp_path, "different case", cfg_over={"fluid": {"case": {"T": 1.5}}})
    nocyc = tmp_path / "nocycle.nc"
    from sediment_stage.synthetic import write_field
    write_field(nocyc, np.linspace(-0.01, 0.1, 5), np.linspace(-0.02, 0.05, 8), [0.0, 0.05, 0.1],
                lambda t, X, Z: 0 * X, lambda t, X, Z: 0 * X)
    _expect_error(files, tmp_path, "no u_cycle", fluid=nocyc)
    _expect_error(files, tmp_path, "time series covers", fluid=nocyc,
                  cfg_over={"fluid": {"source": "series", "duration": 1.0}})


def test_bed_for_another_grain_size(files, tmp_path):
    _expect_error(files, tmp_path, r"made for grain_diameter = 0.004 m.*grain.diameter = 0.003",
                  cfg_over={"grain": {"diameter": 0.003}})


def test_cli_bad_config_exits_with_one_line(files, tmp_path):
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump({"grain": {"diameter": 0}}))
    r = subprocess.run([sys.executable, "-m", "sediment_stage", "bed", "--config",
                        str(tmp_path / "bad.yaml"), "--out", str(tmp_path / "b.nc")],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip().startswith("error: config key grain.diameter = 0")
    assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "b.nc").exists()


def test_progress_line_reports_the_overlap_of_resting_grains(files, tmp_path, caplog):
    """The progress line's max overlap is that of the last diagnostic interval: a bed resting
    under gravity always overlaps a little (it read 0 D when taken after the interval's reset)."""
    import re
    cfg = config.validate({**RUN, "output": {**RUN["output"], "progress_interval": 1e-9}})
    caplog.set_level("INFO", logger="sediment_stage")
    runmod.run(cfg, files / "fluid.nc", files / "bed.nc", tmp_path / "p.nc")
    ov = [float(v) for v in re.findall(r"max overlap ([0-9.eE+-]+) D", caplog.text)]
    assert ov and min(ov) > 0.0 and max(ov) < 0.05        # 0.05 D: the health guard's limit


@pytest.mark.parametrize("name", ["bed_small", "run_small", "bed_xie", "run_xie"])
def test_the_stage_cli_configs_shipped_in_config_sediment_validate(name):
    """The README's stage-CLI commands name these files: each must pass the schema (a key renamed in
    SCHEMA, or a time step over the contact's stability limit, fails here, not on a user's run)."""
    from pathlib import Path
    path = Path(__file__).resolve().parents[1] / "config" / "sediment" / f"{name}.yaml"
    cfg = config.load(path)
    assert cfg["grain"]["diameter"] > 0


def test_a_periodic_bed_shorter_than_three_contact_cells_is_refused_by_the_config():
    # 3 cells of D (1 + skin) = 3 * 4 mm * 1.1 = 13.2 mm: a 12 mm periodic bed cannot wrap the cell list
    base = {"grain": {"diameter": 0.004}, "bed": {"x0": 0.0, "x1": 0.012, "far_end": "periodic"}}
    with pytest.raises(ConfigError, match=r"bed\.x1 = 0\.012 is not allowed with bed\.far_end = periodic"
                                          r".*0\.0132 m"):
        config.validate(base)
    config.validate({**base, "bed": {**base["bed"], "x1": 0.014}})       # 3.5 cells: accepted
    config.validate({**base, "bed": {**base["bed"], "far_end": "wall"}})  # a walled bed has no wrap


@pytest.mark.parametrize("value", ["0", "-2", "two"])
def test_the_stage_cli_refuses_a_thread_count_below_one(value, tmp_path):
    r = subprocess.run([sys.executable, "-m", "sediment_stage", "bed", "--config", "none.yaml",
                        "--out", str(tmp_path / "bed.nc"), "--threads", value],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert re.search(r"--threads: .*allowed: an integer >= 1", r.stderr), r.stderr
    assert not (tmp_path / "bed.nc").exists()


# --- non-finite numbers, unknown case keys, unreadable configs, bad --out (bad input, DESIGN §8)
@pytest.mark.parametrize("cfg, key, value", [
    ({"grain": {"diameter": float("nan")}}, "grain.diameter", "nan"),
    ({"fluid": {"duration": float("inf")}}, "fluid.duration", "inf"),
    ({"contact": {"poisson": float("nan")}}, "contact.poisson", "nan"),
    ({"fluid": {"rho": float("nan")}}, "fluid.rho", "nan"),
    ({"health": {"max_overlap": float("inf")}}, "health.max_overlap", "inf"),
    ({"contact": {"stiffness_normal": float("-inf")}}, "contact.stiffness_normal", "-inf"),
    ({"fluid": {"t_start": float("nan")}}, "fluid.t_start", "nan"),
    ({"output": {"sections": [0.02, float("inf")]}}, "output.sections.1", "inf"),
])
def test_non_finite_numbers_are_refused_by_the_config(cfg, key, value):
    """NaN and ±inf passed the schema's bounds (NaN compares false to each, inf passes a minimum):
    a traceback, a health error blaming dt, or a silently disabled overlap guard."""
    with pytest.raises(ConfigError, match=rf"^config key {re.escape(key)} = {value} is not "
                                          rf"allowed: a finite number"):
        config.validate(cfg)


@pytest.mark.parametrize("cmd", ["bed", "run"])
def test_cli_refuses_a_yaml_nan_with_one_line(files, tmp_path, cmd):
    (tmp_path / "nan.yaml").write_text("grain: {diameter: .nan}\n")
    args = ["--fluid", str(files / "fluid.nc"), "--bed", str(files / "bed.nc")] if cmd == "run" else []
    r = subprocess.run([sys.executable, "-m", "sediment_stage", cmd, "--config",
                        str(tmp_path / "nan.yaml"), *args, "--out", str(tmp_path / "o.nc")],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip() == ("error: config key grain.diameter = nan is not allowed: a finite "
                                "number > 0 (model grain diameter D [m])")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["nan.yaml"]


def test_an_unknown_key_in_fluid_case_is_refused():
    """A misspelt case key silently skipped the fluid file's case check."""
    with pytest.raises(ConfigError, match=r"^config key fluid\.case\.HH = 3 is not allowed: unknown "
                                          r"key .*allowed keys at fluid\.case: \['H', 'T', 'h'\]"):
        config.validate({"fluid": {"case": {"T": 1.0, "HH": 3}}})
    assert config.validate({"fluid": {"case": {"T": 1.0, "H": 0.05, "h": 0.3}}})["fluid"]["case"]


@pytest.mark.parametrize("kind", ["directory", "binary"])
def test_cli_config_that_is_a_directory_or_binary_is_one_line(tmp_path, kind):
    cfg = tmp_path / "cfg"
    if kind == "directory":
        cfg.mkdir()
        match = rf"error: config file {cfg}: is a directory"
    else:
        cfg.write_bytes(bytes(range(256)))
        match = rf"error: config file {cfg}: not a text \(UTF-8 YAML\) file"
    r = subprocess.run([sys.executable, "-m", "sediment_stage", "bed", "--config", str(cfg),
                        "--out", str(tmp_path / "b.nc")], capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert re.match(match, r.stderr.strip()), r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cfg"]


def _cli(files, cmd, out, fluid=None, bed=None):
    args = (["--config", str(files / "run.yaml"), "--fluid", str(fluid or files / "fluid.nc"),
             "--bed", str(bed or files / "bed.nc")] if cmd == "run"
            else ["--config", str(files / "bed.yaml")])
    return subprocess.run([sys.executable, "-m", "sediment_stage", cmd, *args, "--out", str(out)],
                          capture_output=True, text=True)


@pytest.mark.parametrize("cmd", ["bed", "run"])
def test_cli_refuses_an_out_that_is_a_directory_or_unwritable_before_any_compute(files, tmp_path,
                                                                                cmd):
    """An existing directory as --out ran the whole simulation, then failed at the rename, leaving
    <out>.part and a restart file; an uncreatable parent was a FileNotFoundError traceback."""
    outdir = tmp_path / "outdir"
    outdir.mkdir()
    r = _cli(files, cmd, outdir)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert r.stderr.startswith(f"error: --out {outdir}: is an existing directory")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["outdir"] and not any(outdir.iterdir())
    r = _cli(files, cmd, "/proc/nope/x.nc")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert r.stderr.startswith("error: --out /proc/nope/x.nc: cannot create a file in")
    parent_file = tmp_path / "plain"
    parent_file.write_text("x")
    r = _cli(files, cmd, parent_file / "x.nc")
    assert r.returncode == 2 and f"{parent_file} is not a directory" in r.stderr
    assert parent_file.read_text() == "x"
    with pytest.raises(ConfigError, match="is an existing directory"):     # the library call too
        if cmd == "bed":
            runmod.prepare_bed(config.validate(BED), outdir)
        else:
            runmod.run(config.validate(RUN), files / "fluid.nc", files / "bed.nc", outdir)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["outdir", "plain"]


@pytest.mark.parametrize("which", ["fluid", "bed", "config"])
def test_cli_refuses_an_out_that_is_one_of_its_inputs(files, tmp_path, which):
    """run --out f.nc --fluid f.nc overwrote its input."""
    src = {"fluid": files / "fluid.nc", "bed": files / "bed.nc", "config": files / "run.yaml"}[which]
    same = tmp_path / src.name
    shutil.copyfile(src, same)
    before = same.read_bytes()
    kw = {which: same} if which != "config" else {}
    if which == "config":
        r = subprocess.run([sys.executable, "-m", "sediment_stage", "run", "--config", str(same),
                            "--fluid", str(files / "fluid.nc"), "--bed", str(files / "bed.nc"),
                            "--out", str(same)], capture_output=True, text=True)
    else:
        r = _cli(files, "run", tmp_path / "." / same.name, **kw)     # another spelling of it
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert f"is the input --{which} {same}" in r.stderr, r.stderr
    assert same.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [same.name]


def test_restart_file_is_written_only_after_the_output_is_renamed(files, tmp_path, monkeypatch):
    def failing_close(self):
        self.ds.close()
        raise OSError("rename failed")
    monkeypatch.setattr(io.SedimentWriter, "close", failing_close)
    with pytest.raises(OSError, match="rename failed"):
        runmod.run(config.validate(RUN), files / "fluid.nc", files / "bed.nc", tmp_path / "s.nc")
    assert not (tmp_path / "s.nc.restart.npz").exists() and not (tmp_path / "s.nc").exists()


def test_config_file_reads_an_exponent_without_a_point_as_a_number(tmp_path):
    """`dt: 1e-5` is a number (YAML 1.2; PyYAML's YAML 1.1 made it the text '1e-5', refused as
    not a number); the fluid stage's reader does the same."""
    from fluid_stage.config_file import yaml_load
    p = tmp_path / "c.yaml"
    p.write_text("grain: {diameter: 4e-3}\ncontact: {dt: 1e-5}\n")
    raw = yaml.safe_load(p.read_text())
    assert raw["contact"]["dt"] == "1e-5"                     # what PyYAML alone gives
    cfg = config.load(p)
    assert cfg["contact"]["dt"] == 1e-5 and cfg["grain"]["diameter"] == 0.004
    assert yaml_load("a: -2E+3\nb: 12\nc: abc\nd: 1_0\n") == {"a": -2000.0, "b": 12, "c": "abc", "d": 10}


def test_a_bed_thinner_than_two_grains_and_sections_off_the_bed_are_refused(files, tmp_path):
    """Before any work: bed.thickness < 2 D (no packing), and an output.sections x outside the
    bed file's extent (its flux would be zero for the whole run)."""
    with pytest.raises(config.ConfigError, match=r"bed.thickness = 0.006 .*at least 2 grain diameters"):
        config.validate({"grain": {"diameter": 0.004}, "bed": {"x1": 0.06, "thickness": 0.006}})
    run_cfg = json.loads(json.dumps(RUN))
    run_cfg.setdefault("output", {})["sections"] = [0.02, 5.0]
    cfg = config.validate(run_cfg)
    out = tmp_path / "s.nc"
    with pytest.raises(config.ConfigError, match=r"output.sections = \[0.02, 5.0\]: \[5.0\] lie off the bed"):
        runmod.run(cfg, files / "fluid.nc", files / "bed.nc", out)
    assert not out.exists() and not out.with_name(out.name + ".part").exists()
