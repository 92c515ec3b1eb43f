"""The numerical wave flume: a WCSPH scene built from a wave case (T, H, h), run, written as
the fluid-field file of DESIGN §4 (issue 4).

Scene (DESIGN §3 coordinates)::

      z
      |  wall                                       piston (moving boundary, body 0)
      |  |~~~~~~~~~~~~~~~~~~ still water z = h ~~~~~~|  <- face at X_p - xi(t)
      |  |            fluid                          |
      +--+-------------------------------------------+------  bed z = 0 (fixed boundary)
         x = 0 (breakwater face)                     x = X_p

* flat bottom at z = 0 (the initial bed), dynamic-boundary (DBC) layers below it, extending
  under the piston beyond its largest excursion;
* vertical reflecting wall at x = 0 (layers at x < 0);
* piston face at x = X_p (layers at x > X_p), driven by :mod:`fluid_stage.wavemaker`;
* wall and piston tops at h + 2H (rounded up to dp, + 2 dp): freeboard for the 2H crest of the
  standing wave (the linear antinode crest is H above still water; Stokes-2 adds ~20 %).

Default paddle position (documented choice)::

    X_p = L + ln(100)/k_1 + S/2          rounded up to a multiple of dp

``L`` gives one full wavelength of standing wave in front of the wall (the sediment region is
the wall to ~1 L, DESIGN §7); ``ln(100)/k_1`` is the distance over which the slowest
evanescent mode of the piston (k_1 from w^2 = -g k_1 tan(k_1 h), k_1 h in (pi/2, pi)) decays to
1 % (about 0.49 m for Xie 1); ``S/2`` keeps that distance from the paddle's forward-most
position. Nothing longer is needed because AWAS absorbs the reflected wave at the paddle.
Xie 1-4: X_p = 2.23, 2.52, 2.90, 3.51 m (1.30, 1.26, 1.21, 1.17 L) at dp = 0.01 m.

Configuration: YAML with a section ``flume:`` (keys, defaults, allowed values in
:data:`FLUME_SCHEMA`; the default file is ``config/flume/default.yaml``) and optional ``cases:``
merged over ``config/cases.yaml``. Every check (H < h, the wavelength fits the flume, the grid
inside the domain, gauges and probes in the water, frames no coarser than T/10, resolution)
runs in :func:`make_plan` before any particle is made; a failure raises
:class:`FlumeConfigError` naming the key, the value and what is allowed, and nothing is written.

CLI::

    python -m fluid_stage run --config config/flume/default.yaml --case xie1 --out f.nc [--threads 2]
    python -m fluid_stage validate-flume --case xie1 --out results/validation/flume_xie1.json
    python -m fluid_stage.flume run ...       (the same, without the core CLI)
    python -m fluid_stage.flume validate --case xie1 --out results/validation/flume_xie1.json
"""
from __future__ import annotations

import argparse
import copy
import json
import logging
import math
import signal
import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from field_contract import provenance_attrs
from fluid_stage import wave_theory as wt
from fluid_stage.config_file import read_section
from fluid_stage.analytic import AnalyticConfigError, load_cases, validate, wave_case

log = logging.getLogger("fluid_stage.flume")

DEFAULT_CONFIG_PATH = Path(__file__).resolve().parents[1] / "config" / "flume" / "default.yaml"


class FlumeConfigError(ValueError):
    """Bad flume input; the message names the key, the value and what is allowed."""


_POS = {"type": "number", "exclusiveMinimum": 0}
_NONNEG = {"type": "number", "minimum": 0}
_NUM_OR_NULL = {"type": ["number", "null"]}

FLUME_SCHEMA = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "title": "WCSPH wave flume (fluid_stage.flume)",
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "dp": dict(_POS, default=0.01, description="particle spacing [m]"),
        "paddle_x": dict(_NUM_OR_NULL, default=None,
                         description="mean piston face x [m]; default L + ln(100)/k1 + S/2"),
        "physics": {
            "type": "object", "additionalProperties": False, "default": {},
            "properties": {
                "kernel": {"enum": ["cubic", "wendland"], "default": "wendland"},
                "coefh": {"type": "number", "minimum": 0.9, "maximum": 2.5, "default": 1.41,
                          "description": "h = coefh dp"},
                "coefsound": {"type": "number", "minimum": 5, "default": 10.0,
                              "description": "c0 = coefsound sqrt(g h_water)"},
                "viscosity": {"enum": ["laminar_sps", "artificial", "laminar"],
                              "default": "laminar_sps"},
                "nu0": dict(_NONNEG, default=1.0e-6),
                "alpha": dict(_NONNEG, default=0.01),
                "sps_cs": dict(_NONNEG, default=0.12),
                "sps_ci": dict(_NONNEG, default=0.0066),
                "xsph_eps": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.0},
                "density_diffusion": {"enum": ["none", "molteni", "fourtakas"],
                                      "default": "fourtakas"},
                "delta": dict(_NONNEG, default=0.1),
                "rho0": dict(_POS, default=1000.0),
                "gravity": dict(_POS, default=9.81),
            },
        },
        "solver": {
            "type": "object", "additionalProperties": False, "default": {},
            "properties": {
                "cfl": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1,
                        "default": 0.4,
                        "description": "0.4 with symplectic (stable to 0.8 at dp 0.02 with "
                                       "Fourtakas diffusion); Verlet is stable only to 0.2"},
                "integrator": {"enum": ["predictor_corrector", "symplectic", "verlet"],
                               "default": "symplectic",
                               "description": "predictor_corrector (the paper, Monaghan 1995), "
                                              "symplectic (2 force evaluations per step) or "
                                              "verlet (1 per step, DualSPHysics' default)"},
                "verlet_steps": {"type": "integer", "minimum": 2, "default": 40,
                                 "description": "Verlet: one Euler step every this many"},
                "density_band": {"type": "number", "exclusiveMinimum": 0, "maximum": 1,
                                 "default": 0.1},
            },
        },
        "wavemaker": {
            "type": "object", "additionalProperties": False, "default": {},
            "properties": {
                "order": {"enum": [1, 2], "default": 1,
                          "description": "1 Biesel, 2 + Madsen (1971) second order"},
                "height_gain": {"type": ["number", "object"], "minimum": 0.5, "maximum": 2.0,
                                "default": 1.0,
                                "description": "paddle height / case H (wave-height "
                                               "calibration, as in a physical flume: the "
                                               "stroke and the AWAS target are made for "
                                               "gain * H so the incident wave reaching the "
                                               "test section is H); a number, or {case: "
                                               "number} (cases not named: 1)"},
                "ramp": {"enum": ["cosine", "linear", "none"], "default": "cosine"},
                "ramp_periods": dict(_NONNEG, default=2.0),
                "absorption": {"enum": ["awas", "none"], "default": "awas"},
                "awas_gauge": {"enum": ["follow", "fixed"], "default": "follow",
                               "description": "follow: the AWAS gauge rides a fixed distance "
                                              "in front of the moving face (a paddle-mounted "
                                              "gauge); fixed: at a fixed x"},
                "awas_gauge_distance": dict(_NUM_OR_NULL, default=None,
                                            description="[m]; follow: from the moving face, "
                                                        "default 2 h_SPH + dp (smoothing length); fixed: from the "
                                                        "mean face, default S/2 + 5 dp"),
                "drift_periods": dict(_NONNEG, default=5.0,
                                      description="leak time of the AWAS integral [T]; 0 off"),
                "drift_filter": {"enum": ["leak", "highpass"], "default": "leak",
                                 "description": "leak: leaky AWAS integral; highpass: also "
                                                "remove the running mean error (no drift "
                                                "from a constant gauge bias)"},
                "update_steps": {"type": "integer", "minimum": 1, "maximum": 1000, "default": 10,
                                 "description": "solver steps between paddle updates (about)"},
            },
        },
        "run": {
            "type": "object", "additionalProperties": False, "default": {},
            "properties": {
                "spinup_periods": {"type": "integer", "minimum": 0, "default": 8},
                "stored_periods": {"type": "integer", "minimum": 1, "default": 7},
                "frames_per_period": {"type": "integer", "minimum": 1, "maximum": 2000,
                                      "default": 50,
                                      "description": "frames per period; >= 10 (T/10)"},
            },
        },
        "grid": {
            "type": "object", "additionalProperties": False, "default": {},
            "properties": {
                "x_min": {"type": "number", "default": 0.0},
                "x_max": dict(_NUM_OR_NULL, default=None,
                              description="default dx ceil(1.1 L/dx), within the flume"),
                "dx": dict(_NUM_OR_NULL, default=None, description="default dp"),
                "z_min": {"type": "number", "default": 0.0},
                "z_max": dict(_NUM_OR_NULL, default=None,
                              description="default h + 1.5 H (the crest), <= wall top"),
                "dz": dict(_NUM_OR_NULL, default=None, description="default dp/2"),
            },
        },
        "gauges": {"type": ["array", "null"], "items": {"type": "number"}, "minItems": 2,
                   "default": None,
                   "description": "gauge x [m]; default every L/20 from 3 dp to the paddle zone"},
        "probes": {"type": ["array", "null"], "items": {"type": "array"}, "default": None,
                   "description": "velocity probes [[x, z], ...]; default near-bed at L/8, L/4"},
        "progress_interval_s": dict(_POS, default=5.0),
    },
}


# =============================================================================================
# geometry helpers (pure functions)
# =============================================================================================
def first_evanescent_wavenumber(period, depth, g=wt.GRAVITY):
    """k_1 [1/m] of the slowest-decaying evanescent mode: w^2 = -g k tan(k h),
    k h in (pi/2, pi) (linear wavemaker theory, Dean & Dalrymple 1991 §6.3)."""
    omega = wt.angular_frequency(period)
    target = omega * omega * depth / g

    def f(q):                     # q = k h
        return -q * math.tan(q) - target

    lo, hi = 0.5 * math.pi + 1e-12, math.pi - 1e-12
    for _ in range(200):          # -q tan q decreases from +inf to 0 on (pi/2, pi)
        mid = 0.5 * (lo + hi)
        if f(mid) > 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi) / depth


def evanescent_decay_distance(period, depth, fraction=0.01, g=wt.GRAVITY):
    """Distance [m] over which the first evanescent mode decays to ``fraction``."""
    return math.log(1.0 / fraction) / first_evanescent_wavenumber(period, depth, g)


def default_paddle_x(T, H, h, dp, g=wt.GRAVITY):
    """X_p = L + ln(100)/k_1 + S/2, rounded up to a multiple of dp (module docstring)."""
    L = wt.wavelength(T, h, g)
    S = wt.piston_stroke(H, T, h, g)
    x = L + evanescent_decay_distance(T, h, 0.01, g) + 0.5 * S
    return dp * math.ceil(x / dp - 1e-9)


def wall_layers_for(coefh):
    """DBC layers covering the kernel support 2h: ceil(2 coefh)."""
    return int(math.ceil(2.0 * coefh - 1e-9))


# =============================================================================================
# plan: every check before compute
# =============================================================================================
@dataclass
class FlumePlan:
    case_name: str
    case: dict
    section: dict
    T: float
    H: float
    paddle_H: float            # the height the paddle is driven for: height_gain * H
    h: float
    L: float
    k: float
    omega: float
    dp: float
    paddle_x: float
    wall_top: float
    layers: int
    excursion: float
    grid_x: np.ndarray
    grid_z: np.ndarray
    gauge_x: np.ndarray
    probe_x: np.ndarray
    probe_z: np.ndarray
    awas_gauge_x: float             # fixed gauge: its x; follow: x at the mean face position
    awas_gauge_distance: float      # fixed: from the mean face; follow: from the moving face
    t_end: float
    t_store0: float
    dt_frame: float
    domain: tuple = field(default=())


def _err(msg):
    raise FlumeConfigError(msg)


def _grid_axis(lo, hi, step, name):
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if n < 2:
        _err(f"flume.grid.d{name} = {step!r}: larger than the extent {hi - lo:.6g} m; allowed "
             f"0 < d{name} <= {hi - lo:.6g}")
    return lo + step * np.arange(n)


def paddle_height_gain(value, case_name: str, known_cases=None) -> float:
    """The wave-height calibration gain of ``case_name`` from ``flume.wavemaker.height_gain``:
    a number for every case, or ``{case: number}`` (a case not named gets 1; a name that is no
    case of ``known_cases``, default ``case_name`` and the cases of config/cases.yaml, is
    refused: a misspelt case would silently run uncalibrated)."""
    if isinstance(value, dict):
        known = set(known_cases) if known_cases is not None else _default_case_names()
        known.add(case_name)
        for name in value:
            if name not in known:
                _err(f"flume.wavemaker.height_gain.{name} = {value[name]!r}: unknown case; "
                     f"allowed case names: {', '.join(sorted(known, key=str))}")
        for name, v in value.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.5 <= v <= 2.0:
                _err(f"flume.wavemaker.height_gain.{name} = {v!r}: allowed a number in "
                     f"[0.5, 2.0]")
        return float(value.get(case_name, 1.0))
    return float(value)


def _default_case_names() -> set:
    try:
        return set(load_cases(None))
    except AnalyticConfigError:
        return set()


def make_plan(case_name: str, case: dict, section: dict | None, known_cases=None) -> FlumePlan:
    """Validate the section and the case; resolve every default. Raises FlumeConfigError.
    ``known_cases``: the case names a per-case mapping may name (default: config/cases.yaml)."""
    try:
        sec = validate(dict(section or {}), FLUME_SCHEMA, "flume")
    except AnalyticConfigError as e:
        raise FlumeConfigError(str(e)) from None
    T, H, h = float(case["T"]), float(case["H"]), float(case["h"])
    g = sec["physics"]["gravity"]
    dp = float(sec["dp"])
    if not 0 < H < h:
        _err(f"cases.{case_name}.H = {H!r}: the wave height must be below the depth; allowed "
             f"0 < H < h = {h}")
    k = wt.wavenumber(T, h, g)
    L = 2 * math.pi / k
    omega = wt.angular_frequency(T)
    h_break = 0.142 * L * math.tanh(k * h)        # Miche (1944) limiting steepness
    if not H < h_break:
        _err(f"cases.{case_name}.H = {H!r}: exceeds the Miche breaking limit 0.142 L tanh(kh) = "
             f"{h_break:.4g} m; allowed 0 < H < {h_break:.4g}")
    if H / dp < 2.0:
        _err(f"flume.dp = {dp!r}: the wave height H = {H} m spans {H / dp:.3g} dp; allowed "
             f"dp <= H/2 = {H / 2:.4g} m")
    if abs(h / dp - round(h / dp)) > 1e-6:
        _err(f"flume.dp = {dp!r}: the depth h = {h} m is not a whole number of dp "
             f"({h / dp:.6g}); allowed dp = h/n")
    wm = sec["wavemaker"]
    gain = paddle_height_gain(wm["height_gain"], case_name, known_cases)
    H_paddle = gain * H
    if not H_paddle < min(h, h_break):
        _err(f"flume.wavemaker.height_gain = {wm['height_gain']!r}: the paddle height "
             f"{gain:.4g} H = {H_paddle:.4g} m reaches the depth or the breaking limit; allowed "
             f"gain < {min(h, h_break) / H:.4g} for case {case_name}")
    stroke = wt.piston_stroke(H_paddle, T, h, g)
    x2 = wt.piston_second_order_amplitude(H_paddle, T, h, g) if wm["order"] == 2 else 0.0
    excursion = 0.5 * stroke + abs(x2) + 1.0 * stroke        # target + AWAS bound (wavemaker)
    px = sec["paddle_x"]
    paddle_x = default_paddle_x(T, H_paddle, h, dp, g) if px is None else float(px)
    paddle_x = dp * round(paddle_x / dp)
    if paddle_x < L + 0.5 * stroke:
        _err(f"flume.paddle_x = {px!r}: the wavelength L = {L:.4g} m (T = {T} s, h = {h} m) does "
             f"not fit the flume (one wavelength of standing wave plus the half stroke "
             f"{0.5 * stroke:.4g} m is needed); allowed paddle_x >= {L + 0.5 * stroke:.4g} m "
             f"(default {default_paddle_x(T, H_paddle, h, dp, g):.4g} m)")
    if paddle_x / dp > 20000:
        _err(f"flume.dp = {dp!r}: {paddle_x / dp:.0f} spacings along the flume; allowed <= 20000")
    coefh = sec["physics"]["coefh"]
    h_sph = coefh * dp
    layers = wall_layers_for(coefh)
    wall_top = dp * math.ceil((h + 2 * max(H, H_paddle)) / dp - 1e-9) + 2 * dp
    dist = wm["awas_gauge_distance"]
    front_limit = paddle_x - 0.5 * stroke - abs(x2) - 2 * h_sph   # seaward end of clear water
    if wm["awas_gauge"] == "follow":
        # riding in front of the face: the kernel support (2 h) stays clear of the piston
        # particles (the fluid ends ~dp/2 before the face), so the gauge never reads the
        # kernel-sum deficit at the piston, which moved a fixed gauge's reading with the
        # paddle and fed back into the AWAS correction (xie2, dp 0.01, ~9 s)
        awas_d = 2 * h_sph + dp if dist is None else float(dist)
        lo, hi = 2 * h_sph + 0.5 * dp, front_limit - 2 * h_sph
    else:
        awas_d = 0.5 * stroke + abs(x2) + 5 * dp if dist is None else float(dist)
        lo, hi = 0.5 * stroke + abs(x2) + 2 * h_sph, paddle_x - 2 * h_sph
    if not (lo <= awas_d <= hi):
        _err(f"flume.wavemaker.awas_gauge_distance = {dist!r}: the gauge must be in the water in "
             f"front of the moving paddle ({wm['awas_gauge']} gauge); allowed {lo:.4g} .. "
             f"{hi:.4g} m")
    run = sec["run"]
    fpp = run["frames_per_period"]
    if fpp < 10:
        _err(f"flume.run.frames_per_period = {fpp!r}: frames every T/{fpp} are coarser than T/10;"
             f" allowed >= 10 (default 50)")
    # grid
    gr = sec["grid"]
    dx = gr["dx"] if gr["dx"] is not None else dp
    dz = gr["dz"] if gr["dz"] is not None else 0.5 * dp
    for key, v in (("dx", dx), ("dz", dz)):
        if not v > 0:
            _err(f"flume.grid.{key} = {v!r}: allowed a number > 0")
    x_max = gr["x_max"] if gr["x_max"] is not None else \
        min(dx * math.ceil(1.1 * L / dx - 1e-9), dx * math.floor(front_limit / dx))
    z_max = gr["z_max"] if gr["z_max"] is not None else dz * math.ceil((h + 1.5 * H) / dz - 1e-9)
    if gr["x_min"] < 0:
        _err(f"flume.grid.x_min = {gr['x_min']!r}: behind the wall (outside the domain); "
             f"allowed >= 0")
    if not gr["x_min"] < x_max <= front_limit + 1e-9:
        _err(f"flume.grid.x_max = {x_max!r}: outside the water domain; allowed "
             f"{gr['x_min']} < x_max <= {front_limit:.4g} m (in front of the moving paddle)")
    if gr["z_min"] < 0:
        _err(f"flume.grid.z_min = {gr['z_min']!r}: below the bed (outside the domain); allowed >= 0")
    if not gr["z_min"] < z_max <= wall_top + 1e-9:
        _err(f"flume.grid.z_max = {z_max!r}: outside the domain; allowed {gr['z_min']} < z_max <= "
             f"wall top {wall_top:.4g} m")
    grid_x = _grid_axis(gr["x_min"], x_max, dx, "x")
    grid_z = _grid_axis(gr["z_min"], z_max, dz, "z")
    if grid_x.size * grid_z.size > 2_000_000:
        _err(f"flume.grid = {grid_x.size} x {grid_z.size} points: too many per frame; allowed "
             f"<= 2e6 (coarsen dx/dz)")
    # gauges
    if sec["gauges"] is None:
        n_g = int(math.floor((front_limit - 3 * dp) / (L / 20)))
        gauge_x = np.array([max(j * L / 20, 3 * dp) for j in range(n_g + 1)])
    else:
        gauge_x = np.asarray(sec["gauges"], dtype=float)
        for i, gx in enumerate(sec["gauges"]):
            if not 2 * h_sph <= gx <= front_limit:
                _err(f"flume.gauges[{i}] = {gx!r}: outside the water (a gauge needs its kernel "
                     f"support in the fluid, in front of the moving paddle); allowed "
                     f"{2 * h_sph:.4g} <= x <= {front_limit:.4g} m")
    # probes
    if sec["probes"] is None:
        probes = [(L / 8, 0.1 * h), (L / 4, 0.1 * h), (L / 4, 0.5 * h), (L / 2, 0.5 * h)]
    else:
        probes = []
        for i, p in enumerate(sec["probes"]):
            ok = (isinstance(p, (list, tuple)) and len(p) == 2
                  and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in p))
            if not ok:
                _err(f"flume.probes[{i}] = {p!r}: allowed a pair [x, z] of numbers")
            if not (0 <= p[0] <= front_limit and 0 <= p[1] <= h - H):
                _err(f"flume.probes[{i}] = {list(p)!r}: outside the water; allowed 0 <= x <= "
                     f"{front_limit:.4g} m and 0 <= z <= h - H = {h - H:.4g} m (always wet)")
            probes.append((float(p[0]), float(p[1])))
    probe_x = np.array([p[0] for p in probes])
    probe_z = np.array([p[1] for p in probes])
    dt_frame = T / fpp
    t_store0 = run["spinup_periods"] * T
    t_end = (run["spinup_periods"] + run["stored_periods"]) * T
    x_right = paddle_x + excursion + (layers + 4) * dp
    domain = (-layers * dp, x_right, -layers * dp, wall_top + max(h, 4 * H))
    sec_resolved = copy.deepcopy(sec)
    sec_resolved["paddle_x"] = paddle_x
    sec_resolved["wavemaker"]["awas_gauge_distance"] = awas_d
    sec_resolved["wavemaker"]["height_gain"] = gain
    sec_resolved["grid"].update(x_max=float(grid_x[-1]), z_max=float(grid_z[-1]), dx=dx, dz=dz)
    sec_resolved["gauges"] = [float(v) for v in gauge_x]
    sec_resolved["probes"] = [[float(a), float(b)] for a, b in probes]
    # the physics check of the core (c0, cfl, ...) before any particle is made
    opt = solver_options_for(sec_resolved, h)
    from fluid_stage.simulation import check_options
    try:
        check_options(opt)
    except ValueError as e:
        raise FlumeConfigError(f"flume: {e}") from None
    return FlumePlan(case_name=case_name, case=case, section=sec_resolved, T=T, H=H,
                     paddle_H=H_paddle, h=h, L=L,
                     k=k, omega=omega, dp=dp, paddle_x=paddle_x, wall_top=wall_top,
                     layers=layers, excursion=excursion, grid_x=grid_x, grid_z=grid_z,
                     gauge_x=gauge_x, probe_x=probe_x, probe_z=probe_z,
                     awas_gauge_x=paddle_x - awas_d, awas_gauge_distance=awas_d, t_end=t_end,
                     t_store0=t_store0, dt_frame=dt_frame, domain=domain)


def solver_options_for(section: dict, water_depth: float):
    from fluid_stage.simulation import SolverOptions
    kw = dict(section["physics"])
    kw.update(section["solver"])
    return SolverOptions(dp=float(section["dp"]), water_depth=float(water_depth), **kw)


# =============================================================================================
# particles
# =============================================================================================
def flume_particles(plan: FlumePlan, opt):
    """Fluid block [0, X_p] x [0, h], DBC wall (x < 0), bottom (z < 0, under the piston's
    whole excursion) and piston layers (x > X_p, body 0). Centres of dp x dp squares."""
    from fluid_stage.simulation import hydrostatic_density
    from fluid_stage.sph_loops import FIXED_BOUNDARY, FLUID, MOVING_BOUNDARY
    dp, n_l = plan.dp, plan.layers
    nxf = int(round(plan.paddle_x / dp))
    nzf = int(round(plan.h / dp))
    xf, zf = np.meshgrid((np.arange(nxf) + 0.5) * dp, (np.arange(nzf) + 0.5) * dp)
    xf, zf = xf.ravel(), zf.ravel()
    nzt = int(round(plan.wall_top / dp))
    layer = (np.arange(n_l) + 0.5) * dp
    # bottom: from behind the wall to beyond the piston's rearmost position + its layers
    n_bottom_right = int(math.ceil((plan.paddle_x + plan.excursion) / dp)) + n_l + 2
    xs = (np.arange(-n_l, n_bottom_right) + 0.5) * dp
    bx = [xs for _ in layer]
    bz = [np.full(xs.size, -zl) for zl in layer]
    zs = (np.arange(nzt) + 0.5) * dp
    bx += [np.full(zs.size, -xl) for xl in layer]
    bz += [zs for _ in layer]
    px = np.concatenate([np.full(zs.size, plan.paddle_x + xl) for xl in layer])
    pz = np.concatenate([zs for _ in layer])
    bx, bz = np.concatenate(bx), np.concatenate(bz)
    x = np.concatenate([xf, bx, px])
    z = np.concatenate([zf, bz, pz])
    kind = np.concatenate([np.full(xf.size, FLUID, np.int8),
                           np.full(bx.size, FIXED_BOUNDARY, np.int8),
                           np.full(px.size, MOVING_BOUNDARY, np.int8)])
    body = np.concatenate([np.full(xf.size + bx.size, -1, np.int32),
                           np.zeros(px.size, np.int32)])
    surface = nzf * dp
    rho = hydrostatic_density(np.minimum(z, surface), surface, opt)
    particles = dict(x=x, z=z, rho=rho, kind=kind, body=body)
    info = dict(n_fluid=int(xf.size), n_boundary=int(bx.size), n_piston=int(px.size),
                n_particles=int(x.size))
    return particles, info


def build_flume(plan: FlumePlan, threads=None):
    """(Simulation, info) of a plan."""
    from fluid_stage.simulation import Simulation
    opt = solver_options_for(plan.section, plan.h)
    particles, info = flume_particles(plan, opt)
    sim = Simulation(particles, opt, plan.domain, n_bodies=1, threads=threads)
    return sim, info


def make_wavemaker(plan: FlumePlan):
    from fluid_stage.wavemaker import PistonWavemaker
    wm = plan.section["wavemaker"]
    return PistonWavemaker(H=plan.paddle_H, T=plan.T, h=plan.h, order=wm["order"],
                           ramp=wm["ramp"],
                           ramp_periods=wm["ramp_periods"], absorption=wm["absorption"],
                           gauge_distance=plan.awas_gauge_distance,
                           drift_periods=wm["drift_periods"], drift_filter=wm["drift_filter"],
                           gravity=plan.section["physics"]["gravity"])


# =============================================================================================
# run
# =============================================================================================
def file_attributes(plan: FlumePlan, opt, wavemaker, info, config) -> dict:
    p = plan
    attrs = dict(
        wave_T=p.T, wave_H=p.H, wave_h=p.h, wave_L=p.L, wave_k=p.k,
        paddle_H=p.paddle_H, paddle_height_gain=p.paddle_H / p.H,
        dp=p.dp, h_sph=opt.smoothing_length, c0=opt.sound_speed,
        solver_options=opt.as_dict(), paddle_x=p.paddle_x,
        spinup_periods=int(p.section["run"]["spinup_periods"]),
        converged_t0=p.t_store0, converged_t1=p.t_end, source="wcsph", case=p.case_name,
        wave_omega=p.omega, wavemaker=wavemaker.describe(), awas_gauge_x=p.awas_gauge_x,
        wall_top=p.wall_top, n_fluid=info["n_fluid"], n_particles=info["n_particles"],
        density_diffusion_scheme=opt.density_diffusion,
        title=f"WCSPH wave flume, case {p.case_name}",
    )
    attrs.update(provenance_attrs("fluid_stage.flume", config))
    return attrs


class _Terminate(Exception):
    pass


def _sigterm(signum, frame):           # turn SIGTERM into an exception: the writer cleans up
    raise _Terminate(f"terminated by signal {signum}")


def recorder_instruments(plan: FlumePlan):
    """(gauges, AWAS gauge, probes) of a flume run: the free-surface gauges scan down from
    h + 2.5 H; the AWAS gauge scans up from the bed (the connected water column: a splash or a
    sheet on the paddle face above it is not the surface the absorption must see)."""
    from fluid_stage.field_output import Gauges, Probes
    z_scan_top = min(plan.h + 2.5 * plan.H, plan.domain[3])
    return (Gauges(plan.gauge_x, plan.h, 0.0, z_scan_top),
            Gauges([plan.awas_gauge_x], plan.h, 0.0, z_scan_top, from_bottom=True),
            Probes(plan.probe_x, plan.probe_z))


def run_flume(plan: FlumePlan, out, threads=None, max_wall_s=None) -> dict:
    """Run the flume of ``plan`` and write the field file ``out`` (atomic). Returns a summary
    with timings (wall per simulated second, Python share of the time loop's wall) and counts."""
    from fluid_stage.field_output import FieldRecorder
    wall0 = _time.perf_counter()
    sim, info = build_flume(plan, threads)
    wm = make_wavemaker(plan)
    opt = sim.options
    config = {"case_name": plan.case_name, "case": plan.case, "flume": plan.section}
    attrs = file_attributes(plan, opt, wm, info, config)
    gauges, awas_gauge, probes = recorder_instruments(plan)
    follow = plan.section["wavemaker"]["awas_gauge"] == "follow"
    # chunks: a whole number per frame, each about update_steps steps of the acoustic dt
    dt_est = opt.cfl * opt.smoothing_length / opt.sound_speed
    n_chunk = max(1, int(math.ceil(plan.dt_frame / (plan.section["wavemaker"]["update_steps"]
                                                     * dt_est))))
    dt_chunk = plan.dt_frame / n_chunk
    n_frames_total = int(round(plan.t_end / plan.dt_frame))
    i_store0 = int(round(plan.t_store0 / plan.dt_frame))
    log.info("flume %s: T=%.4g s H=%.4g m h=%.4g m L=%.4g m; paddle at %.4g m (stroke %.4g m); "
             "%d particles (%d fluid), dp=%.4g m, h_sph=%.4g m, c0=%.4g m/s; grid %d x %d; "
             "%d gauges; chunk %.3g s (%d per frame, ~%d steps); t_end %.4g s -> %s",
             plan.case_name, plan.T, plan.H, plan.h, plan.L, plan.paddle_x, wm.stroke,
             info["n_particles"], info["n_fluid"], plan.dp, opt.smoothing_length,
             opt.sound_speed, plan.grid_x.size, plan.grid_z.size, plan.gauge_x.size, dt_chunk,
             n_chunk, dt_chunk / dt_est, plan.t_end, out)
    rec = FieldRecorder(out, plan.grid_x, plan.grid_z, gauges, probes, attrs, plan.t_store0,
                        plan.t_end, plan.dt_frame, plan.section["run"]["frames_per_period"])
    old = signal.signal(signal.SIGTERM, _sigterm) if _in_main_thread() else None
    solver_wall = 0.0
    t_last_log = _time.perf_counter()
    interval = plan.section["progress_interval_s"]
    try:
        rec.record(sim, 0.0, wm.xi, store=(i_store0 == 0))
        loop0 = _time.perf_counter()       # the time loop: set-up and the first frame excluded
        for i_frame in range(1, n_frames_total + 1):
            for j in range(n_chunk):
                t_now = sim.t
                eta_m, gauge_d = None, None
                if wm.absorption == "awas":
                    if follow:      # ride in front of the face; distance from the mean face
                        awas_gauge.x[0] = wm.face_x(plan.paddle_x) - plan.awas_gauge_distance
                        gauge_d = plan.paddle_x - awas_gauge.x[0]
                    eta_m = float(awas_gauge.measure(sim)[0])
                t_next = ((i_frame - 1) * n_chunk + j + 1) * dt_chunk
                if j == n_chunk - 1:
                    t_next = i_frame * plan.dt_frame
                dtc = t_next - t_now
                u_in = wm.command(t_now, dtc, eta_m, gauge_distance=gauge_d)
                sim.set_body_velocity(0, -u_in, 0.0)      # into the fluid = -x
                w0 = _time.perf_counter()
                sim.advance(t_stop=t_next)
                solver_wall += _time.perf_counter() - w0
                wm.moved(dtc)
            rec.record(sim, sim.t, wm.xi, store=(i_frame >= i_store0))
            now = _time.perf_counter()
            if now - t_last_log >= interval or i_frame == n_frames_total:
                t_last_log = now
                wall = now - wall0
                hs = sim.health_summary()
                eta_txt = ""
                if rec.history_eta:
                    e0 = rec.history_eta[-1][0]
                    eta_txt = f"eta(wall) {e0:+.4f} m"
                log.info("step %d  t %.4f/%.4f s (%.1f %%)  dt %.3g s  wall %.0f s  ETA %.0f s  "
                         "max|u| %.3g m/s  rho [%.1f, %.1f]  paddle xi %+.4f m  awas err %+.4f m"
                         "  %s", sim.steps, sim.t, plan.t_end, 100 * sim.t / plan.t_end,
                         sim.last_dt, wall, wall / max(sim.t, 1e-12) * (plan.t_end - sim.t),
                         hs["max_speed"], hs["rho_min"], hs["rho_max"], wm.xi,
                         wm.last_eta_error, eta_txt)
            if max_wall_s is not None and _time.perf_counter() - wall0 > max_wall_s:
                raise TimeoutError(f"flume: wall-time budget {max_wall_s} s exhausted at "
                                   f"t = {sim.t:.4g} s")
        wall_total = _time.perf_counter() - wall0
        loop_wall = _time.perf_counter() - loop0
        summary = dict(path=str(out), n_particles=info["n_particles"], n_fluid=info["n_fluid"],
                       steps=sim.steps, t_end=sim.t, wall_s=wall_total, solver_wall_s=solver_wall,
                       wall_per_sim_s=wall_total / sim.t,
                       solver_wall_per_sim_s=solver_wall / sim.t,
                       loop_wall_s=loop_wall,
                       # the paddle loop's Python share: wall of the time loop outside the compiled
                       # advance calls (set-up, particle generation and the recorder's first
                       # frame, with their numba compiles, are not in it)
                       python_overhead_fraction=1.0 - solver_wall / loop_wall,
                       chunks_per_frame=n_chunk, steps_per_chunk=sim.steps /
                       (n_frames_total * n_chunk), threads=sim.threads,
                       paddle_max_abs_xi=float(wm.max_abs_xi),
                       neighbour_pairs=float(sim.pair_interactions),
                       ns_per_neighbour_pair=1e9 * solver_wall / max(sim.pair_interactions, 1.0),
                       ns_per_particle_step=1e9 * solver_wall / max(sim.steps, 1)
                       / info["n_particles"])
        rec.finish({"wall_s": wall_total, "steps": sim.steps,
                    "wall_per_sim_s": wall_total / sim.t, "threads": sim.threads})
        return summary
    except BaseException:
        rec.abort()
        raise
    finally:
        if old is not None:
            signal.signal(signal.SIGTERM, old)


def _in_main_thread():
    import threading
    return threading.current_thread() is threading.main_thread()


# =============================================================================================
# config and CLI
# =============================================================================================
def read_config(path):
    """(flume section, extra cases) of a YAML config file (section ``flume:`` or whole file)."""
    return read_section(path, "flume", FlumeConfigError)


def plan_from_args(config_path, case_name, overrides=None, cases_path=None) -> FlumePlan:
    section, extra = read_config(config_path) if config_path else ({}, {})
    section = _deep_update(section, overrides or {})
    try:
        cases = load_cases(cases_path, extra)
        case = wave_case(case_name, cases)
    except AnalyticConfigError as e:
        raise FlumeConfigError(str(e)) from None
    return make_plan(case_name, case, section, known_cases=cases)


def _deep_update(base: dict, upd: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in upd.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _deep_update(out[k], v)
        else:
            out[k] = v
    return out


def _check_out(out: Path, flag: str = "--out"):
    from fluid_stage.io import check_out_path
    check_out_path(out, FlumeConfigError, flag)


def _setup_logging(level="INFO"):
    if not logging.getLogger().handlers:
        logging.basicConfig(level=level, stream=sys.stderr,
                            format="%(asctime)s %(name)s %(levelname)s %(message)s")
    logging.getLogger("fluid_stage").setLevel(level)


def cli_run(argv=None) -> int:
    """``run --config YAML --case NAME --out FILE.nc [--threads N] [--periods N]``.
    Exit 0 on success, 2 on bad input (nothing written), 3 on a health stop (as every stage)."""
    ap = argparse.ArgumentParser(prog="python -m fluid_stage run",
                                 description="WCSPH wave flume -> fluid-field file")
    ap.add_argument("--config", default=str(DEFAULT_CONFIG_PATH),
                    help="YAML with a 'flume:' section (default config/flume/default.yaml)")
    ap.add_argument("--case", required=True, help="wave case name (config/cases.yaml)")
    ap.add_argument("--out", required=True, help="output NetCDF path")
    ap.add_argument("--cases", help="cases YAML (default config/cases.yaml)")
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--spinup-periods", type=int, help="override flume.run.spinup_periods")
    ap.add_argument("--stored-periods", type=int, help="override flume.run.stored_periods")
    ap.add_argument("--log-level", default="INFO",
                    choices=["DEBUG", "INFO", "WARNING", "ERROR"])
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return int(e.code or 0) and 2
    _setup_logging(args.log_level)
    ov = {}
    if args.spinup_periods is not None:
        ov.setdefault("run", {})["spinup_periods"] = args.spinup_periods
    if args.stored_periods is not None:
        ov.setdefault("run", {})["stored_periods"] = args.stored_periods
    try:
        if args.threads is not None and args.threads < 1:
            raise FlumeConfigError(f"--threads = {args.threads}: allowed an integer >= 1")
        out = Path(args.out)
        _check_out(out)
        plan = plan_from_args(args.config, args.case, ov, args.cases)
    except FlumeConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    from fluid_stage.simulation import HealthError
    try:
        summary = run_flume(plan, out, threads=args.threads)
    except HealthError as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    log.info("wrote %s: %s", out, json.dumps({k: v for k, v in summary.items() if k != "path"}))
    return 0


def cli_validate(argv=None) -> int:
    from fluid_stage.flume_validation import cli_validate as _cv
    return _cv(argv)


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in ("run", "validate"):
        print("usage: python -m fluid_stage.flume {run|validate} ...", file=sys.stderr)
        return 2
    return cli_run(argv[1:]) if argv[0] == "run" else cli_validate(argv[1:])


if __name__ == "__main__":    # pragma: no cover
    sys.exit(main())


def is_flume_invocation(argv) -> bool:
    """True when ``python -m fluid_stage run ARGS`` means the flume: ``--case`` is given, or
    the ``--config`` file has a top-level ``flume:`` section."""
    argv = list(argv)
    if any(a == "--case" or a.startswith("--case=") for a in argv):
        return True
    for i, a in enumerate(argv):
        path = a.split("=", 1)[1] if a.startswith("--config=") else (
            argv[i + 1] if a == "--config" and i + 1 < len(argv) else None)
        if path:
            try:
                from field_contract.yaml12 import yaml_load
                doc = yaml_load(Path(path).read_text())
                return isinstance(doc, dict) and "flume" in doc
            except Exception:
                return False
    return False
