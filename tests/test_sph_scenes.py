"""Scene runs of the WCSPH solver against reference numbers (REFERENCE.md §5).

* Hydrostatic tank h = 0.3 m, coarse (dp = 15 mm), 20 acoustic periods 4h/c0 (1.4 s):
  the interior pressure (particles more than 2 h_sph from walls, bed and surface) departs
  from rho0 g (h - z) by less than 2 % of the bed pressure rho0 g h = 2943 Pa (H1: "+-2 %
  interior"; not 2 % of the local rho0 g (h - z), which vanishes at the surface),
  max|u| < 0.01 sqrt(g h) (H4), every particle present and inside the tank.
* Martin & Moyce (1952) dam break n^2 = 2, coarse (20 particles across a): front Z(T) within
  +-0.15 of table A for T <= 2.5 allowing a start-time shift <= 0.2 for the gate removal (B1),
  never ahead of Ritter's Z = 1 + 2T (B3), residual column height within +-0.05 of table B (B2).
"""
from pathlib import Path

import numpy as np
import pytest

from fluid_stage import diagnostics as D
from fluid_stage.io import read_snapshots
from fluid_stage.run import run_scene
from fluid_stage.scenes import load_scene

SCENES = Path(__file__).resolve().parents[1] / "config" / "scenes"


@pytest.fixture(scope="module", params=["scene", "verlet"])
def hydrostatic(tmp_path_factory, request):
    """The coarse tank as configured, and with the Verlet integrator (one force evaluation per
    step, DualSPHysics' default) under the same H1/H4 checks."""
    cfg = load_scene(SCENES / "hydrostatic_coarse.yaml")
    if request.param == "verlet":
        cfg["solver"]["integrator"] = "verlet"
    out = tmp_path_factory.mktemp("hydro") / "hydrostatic.nc"
    summary = run_scene(cfg, out, threads=1)
    return cfg, read_snapshots(out), summary


def _dambreak(tmp_path_factory, **overrides):
    cfg = load_scene(SCENES / "dambreak_coarse.yaml")
    for section, values in overrides.items():
        cfg[section].update(values)
    out = tmp_path_factory.mktemp("dambreak") / "dambreak.nc"
    run_scene(cfg, out, threads=1)
    return cfg, read_snapshots(out)


@pytest.fixture(scope="module")
def dambreak(tmp_path_factory):
    return _dambreak(tmp_path_factory)


def test_hydrostatic_tank(hydrostatic):
    cfg, snaps, summary = hydrostatic
    g = cfg["geometry"]
    h_water = g["water_height"]
    c0 = snaps["attrs"]["c0"]
    assert snaps["time"][-1] >= 20 * 4 * h_water / c0 - 1e-9          # >= 20 acoustic periods
    fl = snaps["kind"] == 0
    n0 = int(fl.sum())
    assert n0 == round(g["tank_length"] / g["dp"]) * round(h_water / g["dp"])
    x, z, p = snaps["x"][-1], snaps["z"][-1], snaps["p"][-1]
    u, w = snaps["u"][-1], snaps["w"][-1]
    # every particle present, finite and inside the tank (walls at x = 0, L; bottom z = 0)
    assert np.all(np.isfinite(x[fl])) and np.all(np.isfinite(z[fl]))
    assert np.all((x[fl] > 0) & (x[fl] < g["tank_length"]) & (z[fl] > 0) & (z[fl] < h_water))
    err = D.hydrostatic_errors(x, z, p, snaps["kind"], h_water, g["tank_length"],
                               snaps["attrs"]["h_sph"])
    assert err["n_interior"] > 50
    assert err["max_abs"] < 0.02, err                                   # H1
    speed = np.hypot(u[fl], w[fl]).max()
    assert speed < 0.01 * np.sqrt(9.81 * h_water), speed                # H4


def _front_series(cfg, snaps):
    a = cfg["geometry"]["water_width"]
    dp = cfg["geometry"]["dp"]
    T = snaps["time"] / D.dambreak_time_scale(a)
    Z = np.array([D.front_position(snaps["x"][i], snaps["z"][i], snaps["kind"], dp) / a
                  for i in range(T.size)])
    return T, Z


def _front_error(T, Z):
    """Max |Z - Z_MM(T + shift)| for T <= 2.5, minimised over shift in [0, 0.2] (B1)."""
    sel = T <= 2.5
    shifts = np.linspace(0.0, 0.2, 21)
    errs = [np.max(np.abs(Z[sel] - D.interpolate_reference(D.MARTIN_MOYCE_FRONT, T[sel] + s)))
            for s in shifts]
    k = int(np.argmin(errs))
    return errs[k], shifts[k]


def _check_dambreak(cfg, snaps, tol=0.15):
    T, Z = _front_series(cfg, snaps)
    assert T[-1] >= 2.5
    err, shift = _front_error(T, Z)
    assert err <= tol, (err, shift)                                     # B1
    assert np.all(Z <= D.ritter_front(T) + 1e-5)    # B3 (positions stored as float32)
    a = cfg["geometry"]["water_width"]
    dp = cfg["geometry"]["dp"]
    tau = snaps["time"] * np.sqrt(9.81 / a)
    H = np.array([D.column_height_at_wall(snaps["x"][i], snaps["z"][i], snaps["kind"], dp)
                  for i in range(tau.size)]) / (2 * a)
    sel = (tau >= 0.56) & (tau <= 2.0)
    assert sel.sum() >= 5
    assert np.max(np.abs(H[sel] - D.interpolate_reference(D.MARTIN_MOYCE_HEIGHT, tau[sel]))) < 0.05
    fl = snaps["kind"] == 0
    assert np.all(np.isfinite(snaps["x"][-1][fl]))                      # nobody lost
    return err, shift


def test_dambreak_martin_moyce(dambreak):
    cfg, snaps = dambreak
    _check_dambreak(cfg, snaps)


@pytest.mark.parametrize("variant", [
    {"solver": {"integrator": "symplectic"}},
    {"solver": {"integrator": "verlet"}},
    {"physics": {"kernel": "wendland", "coefh": 1.5, "viscosity": "artificial", "alpha": 0.02,
                 "density_diffusion": "fourtakas"}},
], ids=["symplectic", "verlet", "wendland_av_fourtakas"])
def test_dambreak_alternatives(tmp_path_factory, variant):
    """The alternative integrator, kernel, viscosity and density diffusion pass the same
    Martin & Moyce checks (B1-B3)."""
    cfg, snaps = _dambreak(tmp_path_factory, **variant)
    _check_dambreak(cfg, snaps)
