"""Probes for the wave flume (grid interpolation, gauges), moving boundary bodies, exact landing
on t_stop, and parallel = serial (CONVENTIONS: test parallel=True against a serial run)."""
import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from fluid_stage import sph_loops as L
from fluid_stage.scenes import build_scene, validate_scene
from fluid_stage.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]


def _scene(name, threads=1):
    cfg = validate_scene(yaml.safe_load((ROOT / "config" / "scenes" / name).read_text()))
    particles, opt, domain, info = build_scene(cfg)
    return Simulation(particles, opt, domain, threads=threads), cfg


def test_grid_interpolation_and_gauges_on_still_tank():
    """Shepard interpolation reproduces a linear velocity field u = U0 + G z exactly in the
    interior of a symmetric lattice (first-order consistency); the kernel sum is ~1 in water and
    0 in air; the gauge finds the free surface of the still tank (h = 0.3 m) within dp/2."""
    sim, cfg = _scene("hydrostatic_coarse.yaml")
    fl = sim.kind == 0
    U0, G = 0.1, 0.5
    sim.u[fl] = U0 + G * sim.z[fl]
    sim.w[fl] = -0.05
    dp, h = sim.options.dp, sim.options.smoothing_length
    gx = np.linspace(3 * h, 0.3 - 3 * h, 7)
    gz = np.array([2.5 * h, 0.15, 0.3 - 2.5 * h, 0.3 + 2.2 * h])
    u, w, frac = sim.interpolate_grid(gx, gz)
    assert u.shape == (gz.size, gx.size)
    np.testing.assert_allclose(u[:3], (U0 + G * gz[:3])[:, None] * np.ones((1, gx.size)), rtol=1e-3)
    np.testing.assert_allclose(w[:3], -0.05, rtol=1e-9)
    np.testing.assert_allclose(frac[:3], 1.0, atol=0.02)
    assert np.all(frac[3] == 0) and np.all(u[3] == 0)
    zs = sim.surface_height(gx)
    np.testing.assert_allclose(zs, cfg["geometry"]["water_height"], atol=0.5 * dp)
    # inside the walls (no fluid particle's kernel sum reaches 0.5 there) the gauge reads dry: NaN
    assert np.all(np.isnan(sim.surface_height([-0.5 * dp, -2 * dp, 0.3 + 0.5 * dp])))
    # scanned up from the bed: the same surface in a still tank (the AWAS gauge's mode) ...
    np.testing.assert_allclose(sim.surface_height(gx, z_bottom=0.0, z_top=0.45, from_bottom=True), zs,
                               atol=0.25 * dp)
    # ... but blind to a drop above it, which the downward scan takes for the surface
    fl_idx = np.flatnonzero(fl)
    # (6 surface particles from the far end of the tank, put 9 cm above the surface at gx[3])
    far = fl_idx[np.argsort(np.abs(sim.x[fl_idx] - gx[0]) + np.abs(sim.z[fl_idx] - 0.30))[:6]]
    sim.x[far] += gx[3] - gx[0]
    sim.z[far] += 0.09
    sim._sort()
    down = sim.surface_height([gx[3]], z_top=0.45)[0]
    up = sim.surface_height([gx[3]], z_bottom=0.0, z_top=0.45, from_bottom=True)[0]
    assert down > 0.35                         # the drop (~0.39 m) read as the surface
    assert abs(up - 0.3) < dp                  # the water column under it


def test_moving_body_and_exact_stop_time():
    """A boundary body moves rigidly with its prescribed velocity (x += u dt every step) and
    advance lands exactly on t_stop; the velocity can be changed between calls."""
    sim, cfg = _scene("dambreak_coarse.yaml")
    right = (sim.kind == 1) & (sim.x > cfg["geometry"]["tank_length"])
    ids = np.sort(sim.pid[right])
    sim.kind[right] = L.MOVING_BOUNDARY
    sim.body[right] = 0
    sim.n_bodies = 1
    sim.body_velocity = np.zeros((1, 2))
    x_before = sim.state()["x"][ids]
    sim.set_body_velocity(0, u=-0.2, w=0.0)
    t = sim.advance(t_stop=0.01)
    assert t == 0.01
    sim.set_body_velocity(0, u=0.1, w=0.0)
    t = sim.advance(t_stop=0.015)
    assert t == 0.015 and sim.steps > 20
    x_after = sim.state()["x"][ids]
    np.testing.assert_allclose(x_after - x_before, -0.2 * 0.01 + 0.1 * 0.005, rtol=0, atol=1e-12)


# runs in a fresh interpreter with NUMBA_NUM_THREADS=2: numba fixes its pool size at import, so
# the parallel path is exercised on a one-core runner too (two threads on one core are slower,
# not wrong), and this process's thread count is never touched
_PARALLEL_SCRIPT = r"""
import sys
import numpy as np
sys.path.insert(0, sys.argv[2])
from fluid_stage._jit import distinct_threads_seen
from test_sph_probes_parallel import _scene
out = {}
for threads in (1, 2):
    sim, _ = _scene("dambreak_coarse.yaml", threads=threads)
    seen = distinct_threads_seen()
    sim.advance(n_steps=60)
    st = sim.state()
    for k in ("x", "z", "u", "w", "rho"):
        out[f"{k}{threads}"] = st[k]
    out[f"t{threads}"] = sim.t
    out[f"threads{threads}"] = sim.threads
    out[f"seen{threads}"] = seen
np.savez(sys.argv[1], **out)
"""


@pytest.mark.timeout(600)
def test_parallel_equals_serial(tmp_path):
    """Gather-form loops without atomics: 2 threads give the 1-thread result (to 1e-10)."""
    import os
    import subprocess
    import sys
    res = tmp_path / "parallel.npz"
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    r = subprocess.run([sys.executable, "-c", _PARALLEL_SCRIPT, str(res), str(ROOT / "tests")],
                       cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    d = np.load(res)
    # the thread count each run asked for, and the distinct threads prange really used
    assert (int(d["threads1"]), int(d["seen1"])) == (1, 1)
    assert (int(d["threads2"]), int(d["seen2"])) == (2, 2)
    assert d["t1"] == d["t2"]
    for k in ("x", "z", "u", "w", "rho"):
        a, b = d[f"{k}1"], d[f"{k}2"]
        scale = np.abs(a).max()
        assert np.abs(a - b).max() <= 1e-10 * scale, k
