"""Analytic fluid source: linear standing-wave theory written as a fluid-field file.

The exact reference for verifying the WCSPH flume and a fast driver for sediment studies
(DESIGN §4, §7; issue 4 item 5). It writes the SAME contract as the SPH solver, through
:class:`field_contract.FieldWriter`, so anything that reads a fluid-field file can use it.

What is in the file (all in project coordinates, x from the wall, z above the bed):

* ``u, w``: the linear standing wave of REFERENCE §1 (:mod:`fluid_stage.wave_theory`), plus
  - ``streaming: longuet_higgins`` (default): the steady Eulerian streaming, equal to the
    Longuet-Higgins edge value -(3/8) H^2 w k / sinh^2(kh) sin 2kx (REFERENCE S1) at the bed and
    carried up by the documented conduction (Stokes-flow) cell solution of
    :func:`wave_theory.streaming_interior_streamfunction` (stream function, so continuity holds
    exactly and every water column carries zero net flux: the return flow is spread over
    the depth, stress-free at the mean surface);
  - ``stokes_layer: true``: the no-slip bottom Stokes layer, both the oscillatory defect
    ``U0 [sin wt - e^-zeta sin(wt - zeta)]`` and the inner steady streaming (drift reversal
    below ~1.2 delta, REFERENCE §2), with their continuity-consistent vertical velocities.
    delta = sqrt(2 nu / w) ~ 0.6-0.8 mm, so this matters only on grids with dz << 1 mm;
    off by default (then u at z = 0 is the potential-flow slip velocity plus the S1 drift).
    The layer's displacement effect leaves w ~ U0' delta (O(k delta) ~ 0.2 % of the orbital w)
    at the surface: continuity is kept exactly, the kinematic surface condition to O(k delta).
* ``fluid_fraction``: 1 below the instantaneous surface h + eta(x, t), 0 above, linear across one
  grid cell: ``clip(0.5 + (h + eta - z)/dz, 0, 1)``. Where it is 0 (air) u = w = 0; inside the
  crest (z > h) the linear-theory formulas are evaluated as they stand (extended linear
  kinematics).
* frames at ``t_start + i T / frames_per_period`` for i = 0 .. periods * frames_per_period: the
  record spans exactly ``periods`` periods and its last frame repeats the phase of the first
  (average over ``frames[:-1]`` for a period mean);
* ``eta(time, gauge)`` at the gauges; ``u_cycle, w_cycle, fluid_fraction_cycle`` for one period
  (the steady part included): phase j of N is the field at t_start + (j/N) T.
* attributes per contract: ``source="analytic"``, ``dp = h_sph = c0 = 0.0`` (no particles,
  no sound speed: 0.0 means "not applicable"; NaN is not allowed by the contract),
  ``paddle_x = 0.0`` (no paddle), ``spinup_periods = 0``, converged window = the whole record.
  Extra attributes ``wave_omega``, ``gravity``, ``stokes_layer_thickness``,
  ``streaming_edge_amplitude`` hold everything needed to recompute the fields.

Configuration (YAML). ``--config FILE`` reads the section ``analytic:`` if the file has one
(other top-level keys belong to other stages and are ignored, except ``cases:``, which is merged
over config/cases.yaml); otherwise the whole file is the section. Keys, defaults and allowed
values are in :data:`ANALYTIC_SCHEMA` (a JSON schema, usable with ``snakemake.utils.validate``).
A bad value stops before any computation with one line naming the key, the value and what is
allowed; nothing is written.

CLI (delegated to by ``python -m fluid_stage analytic``)::

    python -c "from fluid_stage.analytic import cli_main; cli_main(['--case', 'xie1', '--out', 'f.nc'])"
    cli_main(["--case", "xie1", "--out", "f.nc", "--config", "cfg.yaml", "--periods", "3"])
"""
from __future__ import annotations

import argparse
import copy
import logging
import math
import os
import sys
import time as _time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from field_contract import FieldWriter, provenance_attrs
from fluid_stage.config_file import read_section
from fluid_stage import wave_theory as wt

log = logging.getLogger("fluid_stage.analytic")

DEFAULT_CASES_PATH = Path(__file__).resolve().parents[1] / "config" / "cases.yaml"
MAX_POINTS_PER_FRAME = 5_000_000
STREAMING_MODELS = ("none", "longuet_higgins")


class AnalyticConfigError(ValueError):
    """Bad input for the analytic source; the message names the key, the value and what is allowed."""


class AnalyticHealthError(RuntimeError):
    """A computed frame is not finite; the message names frame, time, grid point and value."""


# =============================================================================================
# configuration schema (a JSON schema; validated by the small walker below for clear messages)
# =============================================================================================
_POS = {"type": "number", "exclusiveMinimum": 0}
_NUM_OR_NULL = {"type": ["number", "null"]}

ANALYTIC_SCHEMA = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "title": "analytic fluid source (fluid_stage.analytic)",
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "periods": {"type": "integer", "minimum": 1, "default": 3,
                    "description": "number of wave periods written"},
        "frames_per_period": {"type": "integer", "minimum": 10, "maximum": 2000, "default": 50,
                              "description": "frames per period (>= 10: frames no coarser than T/10)"},
        "phases_per_period": {"type": ["integer", "null"], "minimum": 2, "maximum": 2000,
                              "default": None,
                              "description": "phases of u_cycle (default: frames_per_period)"},
        "t_start": {"type": "number", "minimum": 0, "default": 0.0,
                    "description": "time of the first frame [s]"},
        "grid": {
            "type": "object", "additionalProperties": False, "default": {},
            "properties": {
                "x_min": {"type": "number", "default": 0.0, "description": "[m] from the wall, >= 0"},
                "x_max": dict(_NUM_OR_NULL, default=None,
                              description="[m]; default dx*ceil(1.1 L/dx) (one wavelength + 10 %)"),
                "dx": dict(_POS, default=0.01, description="[m]"),
                "z_min": {"type": "number", "default": 0.0, "description": "[m] above the bed, >= 0"},
                "z_max": dict(_NUM_OR_NULL, default=None,
                              description="[m]; default h + H (the crest), at most h + 2H"),
                "dz": dict(_POS, default=0.005, description="[m]"),
            },
        },
        "gauges": {"type": ["array", "null"], "items": {"type": "number"}, "minItems": 1,
                   "default": None,
                   "description": "gauge x [m]; default 0, L/8, L/4, 3L/8, L/2 inside the grid"},
        "streaming": {"enum": list(STREAMING_MODELS), "default": "longuet_higgins",
                      "description": "steady streaming model"},
        "stokes_layer": {"type": "boolean", "default": False,
                         "description": "no-slip bottom Stokes layer (oscillatory + steady)"},
        "viscosity": dict(_POS, default=wt.KINEMATIC_VISCOSITY, description="[m2 s-1]"),
        "gravity": dict(_POS, default=wt.GRAVITY, description="[m s-2]"),
        "progress_interval_s": dict(_POS, default=5.0, description="wall seconds between log lines"),
    },
}

CASE_SCHEMA = {
    "type": "object",
    "required": ["T", "H", "h"],
    "additionalProperties": False,
    "properties": {
        "name": {"type": "string", "description": "the case's name (the workflow adds it)"},
        "T": dict(_POS, description="wave period [s]"),
        "H": dict(_POS, description="incident wave height [m]"),
        "h": dict(_POS, description="still-water depth [m]"),
        "D": dict(_POS, description="grain diameter the experiment's table lists [m] (for the record: "
                                    "the model grain is the sediment stage's grain.diameter)"),
        "rho_s": dict(_POS, description="grain density the experiment's table lists [kg m-3] (for the "
                                        "record: the model grain is the sediment stage's grain.density)"),
        "L_xie": dict(_POS, description="wavelength the experiment quotes [m] (reported only)"),
        "Zs_measured": dict(_POS, description="measured maximum scour depth Zs,m [m] (the analysis "
                                              "compares with it)"),
        "description": {"type": "string"},
    },
}

_TYPES = {"number": (int, float), "integer": (int,), "boolean": (bool,), "string": (str,),
          "array": (list, tuple), "object": (dict,), "null": (type(None),)}


def _type_ok(value, typ) -> bool:
    for t in ([typ] if isinstance(typ, str) else typ):
        if t in ("number", "integer") and isinstance(value, bool):
            continue
        if isinstance(value, _TYPES[t]):
            if t == "number" and isinstance(value, float) and not math.isfinite(value):
                continue
            return True
    return False


def _allowed(schema) -> str:
    parts = []
    if "enum" in schema:
        return "one of " + ", ".join(repr(e) for e in schema["enum"])
    typ = schema.get("type")
    if typ:
        parts.append(" or ".join([typ] if isinstance(typ, str) else typ))
    if "exclusiveMinimum" in schema:
        parts.append(f"> {schema['exclusiveMinimum']}")
    if "minimum" in schema:
        parts.append(f">= {schema['minimum']}")
    if "maximum" in schema:
        parts.append(f"<= {schema['maximum']}")
    return " ".join(parts)


def validate(value, schema, path: str):
    """Validate ``value`` against a JSON-schema subset; return it with defaults filled in.

    Raises :class:`AnalyticConfigError` naming the key path, the value and what is allowed.
    """
    def fail(msg):
        raise AnalyticConfigError(f"{path} = {value!r}: {msg}")

    if "enum" in schema:
        if value not in schema["enum"]:
            fail(f"not allowed; allowed: {_allowed(schema)}")
        return value
    typ = schema.get("type")
    if typ and not _type_ok(value, typ):
        fail(f"wrong type; allowed: {_allowed(schema)}")
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if "exclusiveMinimum" in schema and not value > schema["exclusiveMinimum"]:
            fail(f"out of range; allowed: {_allowed(schema)}")
        if "minimum" in schema and not value >= schema["minimum"]:
            fail(f"out of range; allowed: {_allowed(schema)}")
        if "maximum" in schema and not value <= schema["maximum"]:
            fail(f"out of range; allowed: {_allowed(schema)}")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        for req in schema.get("required", []):
            if req not in value:
                raise AnalyticConfigError(f"{path}: missing required key {req!r}")
        out = {}
        for key, val in value.items():
            if not isinstance(key, str):
                raise AnalyticConfigError(f"{path}: key {key!r} is not a string")
            if key not in props:
                if schema.get("additionalProperties", True) is False:
                    raise AnalyticConfigError(
                        f"{path}.{key} = {val!r}: unknown key; allowed keys: {', '.join(props)}")
                out[key] = val
                continue
            out[key] = validate(val, props[key], f"{path}.{key}")
        for key, sub in props.items():
            if key not in out and "default" in sub:
                default = copy.deepcopy(sub["default"])
                out[key] = validate(default, sub, f"{path}.{key}") if isinstance(default, dict) \
                    else default
        return out
    if isinstance(value, (list, tuple)) and len(value) < schema.get("minItems", 0):
        fail(f"too few items; allowed: a list of at least {schema['minItems']}")
    if isinstance(value, (list, tuple)) and "items" in schema:
        return [validate(v, schema["items"], f"{path}[{i}]") for i, v in enumerate(value)]
    return value


# =============================================================================================
# cases
# =============================================================================================
def load_cases(path=None, extra: dict | None = None) -> dict:
    """Named wave cases from ``config/cases.yaml`` (or ``path``), merged with ``extra``."""
    path = Path(path) if path is not None else DEFAULT_CASES_PATH
    if not path.exists():
        raise AnalyticConfigError(f"cases file {path}: does not exist (give --cases PATH)")
    from field_contract.yaml12 import yaml_load
    with open(path) as f:
        doc = yaml_load(f.read()) or {}
    if not isinstance(doc, dict) or not isinstance(doc.get("cases", {}), dict):
        raise AnalyticConfigError(f"cases file {path}: expected a mapping 'cases: {{name: {{T, H, h}}}}'")
    cases = dict(doc.get("cases", {}))
    if extra:
        cases.update(extra)
    return cases


def wave_case(name: str, cases: dict) -> dict:
    """The validated case ``name``; an unknown name lists the known ones."""
    if name not in cases:
        raise AnalyticConfigError(
            f"case = {name!r}: unknown wave case; known cases: {', '.join(sorted(cases))}")
    case = validate(cases[name], CASE_SCHEMA, f"cases.{name}")
    return {k: (float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v)
            for k, v in case.items()}


# =============================================================================================
# plan: validated case + section with every default resolved (all checks before compute)
# =============================================================================================
@dataclass
class AnalyticPlan:
    case_name: str
    case: dict
    section: dict
    T: float
    H: float
    h: float
    g: float
    omega: float
    k: float
    L: float
    x: np.ndarray
    z: np.ndarray
    gauge_x: np.ndarray
    times: np.ndarray
    phases: np.ndarray
    streaming: str
    stokes_layer: bool
    delta: float


def _grid_count(lo, hi, step, name):
    """Number of grid points lo + i*step <= hi (the last point may fall short of hi)."""
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if n < 2:
        raise AnalyticConfigError(
            f"analytic.grid.d{name} = {step!r}: larger than the extent {name}_max - {name}_min = "
            f"{hi - lo:.6g} m; allowed 0 < d{name} <= {hi - lo:.6g} m")
    return n


def make_plan(case_name: str, case: dict, section: dict | None) -> AnalyticPlan:
    """Validate the section against :data:`ANALYTIC_SCHEMA` and the case, check the cross-field
    rules of issue 4 (H < h, grid inside the domain, gauges in the water, frames no coarser than
    T/10) and resolve all defaults. Raises :class:`AnalyticConfigError`; computes nothing big."""
    sec = validate(dict(section or {}), ANALYTIC_SCHEMA, "analytic")
    T, H, h = case["T"], case["H"], case["h"]
    g = sec["gravity"]
    if not H < h:
        raise AnalyticConfigError(
            f"cases.{case_name}.H = {H!r}: wave height must be below the depth h = {h} m; "
            f"allowed 0 < H < {h}")
    k = wt.wavenumber(T, h, g)
    L = 2.0 * math.pi / k
    omega = wt.angular_frequency(T)
    h_break = 0.142 * L * math.tanh(k * h)        # Miche (1944) limiting steepness
    if not H < h_break:
        raise AnalyticConfigError(
            f"cases.{case_name}.H = {H!r}: exceeds the Miche breaking limit 0.142 L tanh(kh) = "
            f"{h_break:.4g} m for T = {T} s, h = {h} m; allowed 0 < H < {h_break:.4g}")
    grid = sec["grid"]
    dx, dz = grid["dx"], grid["dz"]
    x_min, z_min = grid["x_min"], grid["z_min"]
    x_max = grid["x_max"] if grid["x_max"] is not None else dx * math.ceil(1.1 * L / dx - 1e-9)
    z_top = h + 2.0 * H
    z_max = grid["z_max"] if grid["z_max"] is not None else h + H
    if x_min < 0:
        raise AnalyticConfigError(
            f"analytic.grid.x_min = {x_min!r}: behind the wall (outside the domain); allowed x_min >= 0")
    if not x_max > x_min:
        raise AnalyticConfigError(
            f"analytic.grid.x_max = {x_max!r}: must exceed x_min = {x_min}; allowed x_max > {x_min}")
    if z_min < 0:
        raise AnalyticConfigError(
            f"analytic.grid.z_min = {z_min!r}: below the bed (outside the domain); allowed z_min >= 0")
    if not z_max > z_min:
        raise AnalyticConfigError(
            f"analytic.grid.z_max = {z_max!r}: must exceed z_min = {z_min}; allowed z_max > {z_min}")
    if z_max > z_top + 1e-12:
        raise AnalyticConfigError(
            f"analytic.grid.z_max = {z_max!r}: above the domain top h + 2H = {z_top:.6g} m; "
            f"allowed {z_min} < z_max <= {z_top:.6g}")
    nx = _grid_count(x_min, x_max, dx, "x")
    nz = _grid_count(z_min, z_max, dz, "z")
    if nx * nz > MAX_POINTS_PER_FRAME:
        raise AnalyticConfigError(
            f"analytic.grid = {nx} x {nz} points (dx = {dx}, dz = {dz}): too many per frame; "
            f"allowed at most {MAX_POINTS_PER_FRAME} (coarsen dx/dz or shrink the extent)")
    x = x_min + dx * np.arange(nx)
    z = z_min + dz * np.arange(nz)
    if sec["gauges"] is None:
        gauge_x = np.array([gx for gx in (0.0, L / 8, L / 4, 3 * L / 8, L / 2)
                            if 0.0 <= gx <= x[-1] + 1e-12])
    else:
        gauge_x = np.asarray(sec["gauges"], dtype=float)
        for i, gx in enumerate(sec["gauges"]):
            if not (0.0 <= gx <= x[-1] + 1e-12):
                raise AnalyticConfigError(
                    f"analytic.gauges[{i}] = {gx!r}: outside the water; allowed 0 <= x <= "
                    f"{x[-1]:.6g} m (from the wall face to the end of the grid)")
    fpp = sec["frames_per_period"]
    nph = sec["phases_per_period"] or fpp
    n_frames = sec["periods"] * fpp + 1
    times = sec["t_start"] + T * np.arange(n_frames) / fpp
    phases = np.arange(nph) / nph
    nu = sec["viscosity"]
    delta = wt.stokes_layer_thickness(T, nu)
    sec_resolved = dict(sec, grid=dict(grid, x_max=float(x[-1]), z_max=float(z[-1])),
                        phases_per_period=nph, gauges=[float(v) for v in gauge_x])
    return AnalyticPlan(case_name=case_name, case=case, section=sec_resolved, T=T, H=H, h=h, g=g,
                        omega=omega, k=k, L=L, x=x, z=z, gauge_x=gauge_x, times=times,
                        phases=phases, streaming=sec["streaming"],
                        stokes_layer=bool(sec["stokes_layer"]), delta=delta)


# =============================================================================================
# fields
# =============================================================================================
class AnalyticField:
    """Evaluates the analytic fields of a plan on its grid, one frame at a time.

    Separable factors (functions of x only, of z only) are computed once; a frame is a few
    outer products. ``frame(t)`` returns ``(u, w, fluid_fraction)`` of shape (nz, nx) and
    ``eta_at(x, t)`` the surface elevation.
    """

    def __init__(self, plan: AnalyticPlan):
        p = plan
        self.plan = p
        x, z = p.x, p.z
        H, k, om, h = p.H, p.k, p.omega, p.h
        amp = H * om / math.sinh(k * h)
        self.u_zx = amp * np.outer(np.cosh(k * z), np.sin(k * x))      # times sin(wt)
        self.w_zx = -amp * np.outer(np.sinh(k * z), np.cos(k * x))     # times sin(wt)
        self.cos_kx = np.cos(k * x)
        self.dz = float(z[1] - z[0])
        nz, nx = z.size, x.size
        if p.stokes_layer:
            U0 = amp * np.sin(k * x)          # = wt.bed_orbital_velocity_amplitude
            dU0 = amp * k * np.cos(k * x)
            zeta = z / p.delta
            e = np.exp(-zeta)
            # u_d = -U0 e^-zeta [sin wt cos zeta - cos wt sin zeta]
            self.ud_sin = -np.outer(e * np.cos(zeta), U0)
            self.ud_cos = np.outer(e * np.sin(zeta), U0)
            # w_d = dU0 delta Im[e^{iwt} (1 - e^{-(1+i)zeta})/(1+i)] = dU0 delta (a sin wt + b cos wt)
            q = (1.0 - np.exp(-(1.0 + 1.0j) * zeta)) / (1.0 + 1.0j)
            self.wd_sin = p.delta * np.outer(q.real, dU0)
            self.wd_cos = p.delta * np.outer(q.imag, dU0)
        if p.streaming == "longuet_higgins":
            delta = p.delta if p.stokes_layer else None
            xx, zz = np.meshgrid(x, z)
            self.u_steady = wt.steady_streaming_u(xx, zz, H, k, om, h, delta)
            self.w_steady = wt.steady_streaming_w(xx, zz, H, k, om, h, delta)
        else:
            self.u_steady = np.zeros((nz, nx))
            self.w_steady = np.zeros((nz, nx))

    def eta_at(self, x, t):
        p = self.plan
        return wt.standing_wave_eta(x, t, p.H, p.k, p.omega)

    def frame(self, t):
        p = self.plan
        s, c = math.sin(p.omega * t), math.cos(p.omega * t)
        u = self.u_zx * s + self.u_steady
        w = self.w_zx * s + self.w_steady
        if p.stokes_layer:
            u = u + self.ud_sin * s + self.ud_cos * c
            w = w + self.wd_sin * s + self.wd_cos * c
        eta = p.H * self.cos_kx * c
        frac = np.clip(0.5 + (p.h + eta[None, :] - p.z[:, None]) / self.dz, 0.0, 1.0)
        air = frac <= 0.0
        u[air] = 0.0
        w[air] = 0.0
        return u, w, frac


def _check_finite(name, arr, i, t, plan):
    if not np.all(np.isfinite(arr)):
        iz, ix = np.argwhere(~np.isfinite(arr))[0]
        raise AnalyticHealthError(
            f"frame {i} (t = {t:.6g} s): {name} is {float(arr[iz, ix])!r} at grid point "
            f"x = {plan.x[ix]:.6g} m, z = {plan.z[iz]:.6g} m (index z={iz}, x={ix}); nothing written")


# =============================================================================================
# writing
# =============================================================================================
def file_attributes(plan: AnalyticPlan) -> dict:
    """Global attributes of the field file (contract REQUIRED_ATTRS plus verification extras)."""
    p = plan
    options = {
        "theory": "linear standing wave in front of a fully reflecting wall (REFERENCE §1)",
        "streaming": p.streaming, "stokes_layer": p.stokes_layer,
        "viscosity": p.section["viscosity"], "gravity": p.g,
        "fluid_fraction": "clip(0.5 + (h + eta - z)/dz, 0, 1): linear across one grid cell",
        "air_velocity": "u = w = 0 where fluid_fraction == 0",
        "dp_h_sph_c0": "0.0 = not applicable (no particles)",
    }
    config = {"case_name": p.case_name, "case": p.case, "analytic": p.section}
    attrs = dict(
        wave_T=p.T, wave_H=p.H, wave_h=p.h, wave_L=p.L, wave_k=p.k,
        dp=0.0, h_sph=0.0, c0=0.0, solver_options=options, paddle_x=0.0, spinup_periods=0,
        converged_t0=float(p.times[0]), converged_t1=float(p.times[-1]),
        source="analytic", case=p.case_name,
        wave_omega=p.omega, gravity=p.g, stokes_layer_thickness=p.delta,
        streaming_edge_amplitude=-0.375 * p.H ** 2 * p.omega * p.k / math.sinh(p.k * p.h) ** 2,
        title=f"analytic standing-wave field, case {p.case_name}",
    )
    attrs.update(provenance_attrs("fluid_stage.analytic", config))
    return attrs


def write_field_file(plan: AnalyticPlan, out) -> dict:
    """Write the field file of ``plan`` to ``out`` (atomic: ``out.part`` renamed on success).

    Logs one progress line every ``progress_interval_s`` wall seconds. Returns a summary.
    """
    p = plan
    fld = AnalyticField(p)
    attrs = file_attributes(p)
    n = p.times.size
    dt_frame = p.T / p.section["frames_per_period"]
    interval = p.section["progress_interval_s"]
    wall0 = _time.perf_counter()
    last_log = -math.inf
    with FieldWriter(out, p.x, p.z, p.gauge_x, attrs) as fw:
        for i, t in enumerate(p.times):
            u, w, frac = fld.frame(float(t))
            for name, arr in (("u", u), ("w", w), ("fluid_fraction", frac)):
                _check_finite(name, arr, i, float(t), p)
            fw.append(float(t), u, w, frac, fld.eta_at(p.gauge_x, float(t)))
            wall = _time.perf_counter() - wall0
            if wall - last_log >= interval or i == n - 1:
                last_log = wall
                eta_max = float(np.max(np.abs(fld.eta_at(p.x, float(t)))))
                eta_txt = f"max|eta| {eta_max:.4g} m"
                eta_txt += f" ({eta_max / p.H:.3f} H)" if p.H > 0 else ""
                log.info("frame %d/%d t %.4f/%.4f s dt %.4g s wall %.1f s ETA %.1f s "
                         "max|u| %.4g m/s %s", i + 1, n, t, p.times[-1], dt_frame, wall,
                         wall / (i + 1) * (n - 1 - i), float(np.max(np.abs(u))), eta_txt)
        cyc = [fld.frame(float(p.times[0] + ph * p.T)) for ph in p.phases]
        u_c = np.stack([c[0] for c in cyc])
        w_c = np.stack([c[1] for c in cyc])
        f_c = np.stack([c[2] for c in cyc])
        for j, (a, b, c) in enumerate(cyc):
            for name, arr in (("u_cycle", a), ("w_cycle", b)):
                _check_finite(name, arr, j, float(p.times[0] + p.phases[j] * p.T), p)
        fw.write_cycle(p.phases, u_c, w_c, f_c)
    return {"path": str(out), "n_frames": int(n), "nx": int(p.x.size), "nz": int(p.z.size),
            "wall_s": _time.perf_counter() - wall0}


# =============================================================================================
# CLI
# =============================================================================================
def _read_config(path):
    """(section, extra cases) from a YAML config file; see the module docstring."""
    return read_section(path, "analytic", AnalyticConfigError)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m fluid_stage analytic",
        description="Write a fluid-field file from linear standing-wave theory "
                    "(+ Longuet-Higgins streaming, optional Stokes layer).")
    ap.add_argument("--case", required=True, help="wave case name (config/cases.yaml)")
    ap.add_argument("--out", required=True, help="output NetCDF path")
    ap.add_argument("--config", help="YAML config (section 'analytic:' or the whole file)")
    ap.add_argument("--cases", help="cases YAML (default: config/cases.yaml of the source tree)")
    ap.add_argument("--periods", type=int, help="override analytic.periods")
    ap.add_argument("--frames-per-period", type=int, help="override analytic.frames_per_period")
    ap.add_argument("--threads", type=int, default=1,
                    help="accepted for CLI uniformity with 'run' (numpy only, no threads used)")
    ap.add_argument("--log-level", default="INFO", choices=["DEBUG", "INFO", "WARNING", "ERROR"])
    return ap


def cli_main(argv: list[str] | None = None) -> int:
    """Entry point: returns 0 on success, 2 on bad input (nothing written), 1 on a health stop."""
    ap = build_parser()
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:       # argparse already printed its message
        return int(e.code or 0) and 2
    if not logging.getLogger().handlers:
        logging.basicConfig(level=args.log_level, stream=sys.stderr,
                            format="%(asctime)s %(name)s %(levelname)s %(message)s")
    log.setLevel(args.log_level)
    try:
        section, extra_cases = _read_config(args.config) if args.config else ({}, {})
        section = dict(section)
        if args.periods is not None:
            section["periods"] = args.periods
        if args.frames_per_period is not None:
            section["frames_per_period"] = args.frames_per_period
        if args.threads < 1:
            raise AnalyticConfigError(f"--threads = {args.threads}: allowed an integer >= 1")
        out = Path(args.out)
        if out.exists() and out.is_dir():
            raise AnalyticConfigError(f"--out = {str(out)!r}: is a directory; allowed a file path")
        cases = load_cases(args.cases, extra_cases)
        case = wave_case(args.case, cases)
        plan = make_plan(args.case, case, section)
        try:       # last check, after all the input is known to be good
            out.parent.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise AnalyticConfigError(
                f"--out = {str(out)!r}: cannot create its directory ({e.strerror})") from None
        if not os.access(out.parent, os.W_OK):
            raise AnalyticConfigError(f"--out = {str(out)!r}: directory is not writable")
    except AnalyticConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    log.info("analytic source: case %s T=%.4g s H=%.4g m h=%.4g m L=%.5g m kh=%.5g; grid %d x %d; "
             "%d frames; streaming=%s stokes_layer=%s -> %s", plan.case_name, plan.T, plan.H,
             plan.h, plan.L, plan.k * plan.h, plan.x.size, plan.z.size, plan.times.size,
             plan.streaming, plan.stokes_layer, out)
    try:
        summary = write_field_file(plan, out)
    except AnalyticHealthError as e:
        print(f"error: {e}", file=sys.stderr)
        return 3                          # a health stop: the exit status of every stage
    log.info("wrote %s (%d frames, %.1f s)", summary["path"], summary["n_frames"], summary["wall_s"])
    return 0


if __name__ == "__main__":     # pragma: no cover
    sys.exit(cli_main())
