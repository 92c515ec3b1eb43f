"""The SPH flume end to end on a coarse scene (dp = 0.025 m, ~1500 particles).

* the piston follows the commanded Biesel motion (REFERENCE G1/G2) to round-off: the solver
  integrates the held chunk velocity exactly (x = x0 + dt u), so the paddle particles sit at
  X_p - xi(t) at every chunk end;
* no particle is lost and the fluid mass is conserved exactly;
* the first generated wave reaches a gauge 0.5 m in front of the paddle with the right sign
  (the paddle pushes first: crest first) and a trough within +-50 % of H/2
  (coarse: H/dp = 2; the default-resolution numbers come from the validation command);
* the file passes the contract checker; a run killed mid-way (SIGKILL, no clean-up) leaves
  nothing at the output path and the rerun completes.
"""
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from field_contract import check_field_file
from fluid_stage import flume as F
from fluid_stage.sph_loops import FLUID, MOVING_BOUNDARY

COARSE = {"dp": 0.025, "run": {"spinup_periods": 0, "stored_periods": 1,
                               "frames_per_period": 10},
          "wavemaker": {"ramp_periods": 0.5}, "grid": {"dx": 0.05, "dz": 0.025}}


def test_coarse_flume_generates_the_wave_and_writes_the_contract(tmp_path, monkeypatch):
    plan = F.plan_from_args(None, "xie1", dict(COARSE, wavemaker={"ramp_periods": 0.5,
                                                                   "absorption": "none"}))
    out = tmp_path / "coarse.nc"
    # spy on the piston through the public run (the same loop as production); keep the
    # Simulation the run builds to count its fluid particles at the end
    built, real_build = [], F.build_flume

    def spy_build(*a, **kw):
        sim, info = real_build(*a, **kw)
        built.append(sim)
        return sim, info

    monkeypatch.setattr(F, "build_flume", spy_build)
    s = F.run_flume(plan, out, threads=1)
    assert len(built) == 1
    summ = check_field_file(out, require_cycle=True)
    assert summ["n_frames"] == 11 and summ["source"] == "wcsph"
    import netCDF4
    with netCDF4.Dataset(out) as ds:
        ds.set_auto_mask(False)
        th = ds["history_time"][:]
        xi = ds["paddle_xi"][:]
        eta = ds["eta_history"][:]
        gx = ds["gauge_x"][:]
        n_fluid_file = int(ds.getncattr("n_fluid"))
    # no particle lost: the fluid block [0, X_p] x [0, h] holds round(X_p/dp) round(h/dp)
    # particles, and at the end of the run all of them are fluid, finite and in the domain
    n_block = int(round(plan.paddle_x / plan.dp)) * int(round(plan.h / plan.dp))
    final = built[0].state()
    fl = final["kind"] == FLUID
    x0, x1, z0, z1 = plan.domain
    inside = (np.isfinite(final["x"]) & np.isfinite(final["z"]) & (final["x"] >= x0)
              & (final["x"] <= x1) & (final["z"] >= z0) & (final["z"] <= z1))
    assert built[0].t == pytest.approx(plan.t_end)
    assert n_fluid_file == s["n_fluid"] == n_block == 1068     # 89 x 12 at dp = 0.025 m
    assert np.count_nonzero(fl & inside) == n_block
    wm = F.make_wavemaker(plan)
    target = np.array([wm.target_displacement(t) for t in th])
    # without absorption the paddle is exactly the Biesel signal (float32 in the file)
    assert np.max(np.abs(xi - target)) < 1e-6
    assert np.max(np.abs(xi)) > 0.4 * wm.stroke
    # the wave: the gauge ~0.5 m in front of the paddle sees the first crest
    ig = int(np.argmin(np.abs(gx - (plan.paddle_x - 0.5))))
    e = eta[:, ig]
    assert np.all(np.isfinite(e))
    # the push (ramped over T/2) arrives first as a crest, then the full-amplitude trough
    # of the pull: -min(eta) vs H/2 (linear wavemaker theory), coarse: within +-50 %
    assert 0 < int(np.argmax(e)) < int(np.argmin(e))
    assert 0.5 * plan.H / 2 < -e.min() < 1.5 * plan.H / 2
    assert s["python_overhead_fraction"] < 0.5
    assert s["steps_per_chunk"] > 3

    # wave-height calibration: with height_gain 1.5 the same trough is 1.5 times deeper (linear
    # wavemaker theory, REFERENCE G1: eta ~ stroke ~ H; +-15 %, coarse: H/dp = 2 and 3)
    cal = F.plan_from_args(None, "xie1", dict(COARSE, wavemaker={
        "ramp_periods": 0.5, "absorption": "none", "height_gain": 1.5}))
    out2 = tmp_path / "coarse_gain.nc"
    F.run_flume(cal, out2, threads=1)
    with netCDF4.Dataset(out2) as ds:
        ds.set_auto_mask(False)
        e2 = ds["eta_history"][:][:, int(np.argmin(np.abs(ds["gauge_x"][:] - (cal.paddle_x - 0.5))))]
        assert math.isclose(float(ds.getncattr("paddle_height_gain")), 1.5)
        assert math.isclose(float(ds.getncattr("wave_H")), plan.H)
    assert 1.5 * 0.85 < e2.min() / e.min() < 1.5 * 1.15


def test_paddle_particles_follow_the_command_and_mass_is_conserved():
    plan = F.plan_from_args(None, "xie1", COARSE)
    sim, info = F.build_flume(plan, threads=1)
    wm = F.make_wavemaker(plan)
    pis = sim.kind == MOVING_BOUNDARY
    x0 = np.sort(sim.x[pis]).min()
    dtc = plan.dt_frame / 4
    for i in range(12):
        u_in = wm.command(sim.t, dtc, None)
        sim.set_body_velocity(0, -u_in, 0.0)
        sim.advance(t_stop=(i + 1) * dtc)
        wm.moved(dtc)
        xmin = sim.x[sim.kind == MOVING_BOUNDARY].min()
        assert xmin == pytest.approx(x0 - wm.xi, abs=1e-12)
        assert wm.xi == pytest.approx(wm.target_displacement(sim.t), abs=1e-12)
    assert np.count_nonzero(sim.kind == FLUID) == info["n_fluid"]


def _cli(out, extra=()):
    cmd = [sys.executable, "-m", "fluid_stage.flume", "run", "--case", "xie1", "--out",
           str(out), "--threads", "1", *extra]
    return cmd


@pytest.mark.timeout(300)
def test_killed_run_leaves_nothing_and_the_rerun_completes(tmp_path):
    import yaml
    cfg = tmp_path / "c.yaml"
    small = dict(COARSE, run={"spinup_periods": 0, "stored_periods": 1, "frames_per_period": 10})
    cfg.write_text(yaml.safe_dump({"flume": dict(small, progress_interval_s=0.5)}))
    out = tmp_path / "k.nc"
    p = subprocess.Popen(_cli(out, ["--config", str(cfg), "--stored-periods", "50"]),
                         stderr=subprocess.PIPE, text=True)
    part = out.with_name(out.name + ".part")
    t0 = time.time()
    while not part.exists() and time.time() - t0 < 200 and p.poll() is None:
        time.sleep(0.2)
    assert part.exists(), "the run never started writing"
    time.sleep(1.0)
    p.send_signal(signal.SIGKILL)       # no clean-up possible
    p.wait()
    assert not out.exists()
    rc = subprocess.run(_cli(out, ["--config", str(cfg)]), capture_output=True, text=True)
    assert rc.returncode == 0, rc.stderr[-2000:]
    assert out.exists() and not part.exists()
    check_field_file(out, require_cycle=True)
    assert "step" in rc.stderr and "ETA" in rc.stderr          # progress lines on stderr
