"""Scenes from YAML: schema validation and particle generation (hydrostatic tank, dam break).

A scene file (see ``config/scenes/*.yaml``)::

    scene: dambreak            # dambreak | hydrostatic
    name: dambreak_coarse      # optional label
    geometry:                  # tank interior x in [0, tank_length], z in [0, tank_height]
      tank_length: 0.6         # m
      tank_height: 0.3         # m (height of the side walls)
      water_width: 0.1         # m, column against the left wall (dam break: a); default tank_length
      water_height: 0.2        # m (dam break: n^2 a, Martin & Moyce n^2 = 2)
      dp: 0.005                # m, particle spacing
      wall_layers: 3           # optional, default ceil(2 coefh): boundary layers (>= support)
      domain_top: 0.6          # optional, default 2 tank_height: a fluid particle above it is lost
    physics: {...}             # any SolverOptions field: kernel, coefh, coefsound, viscosity, ...
    solver:
      t_end: 0.25              # s
      cfl: 0.2
      integrator: predictor_corrector
    output:
      interval: 0.01           # s between particle snapshots

Validation happens before anything is computed or written: an unknown key, a wrong type, a
non-positive length or time, a NaN or infinite number, water outside the tank, coefsound < 5 or cfl >= 1 raise one
:class:`ConfigError` naming the key, the value and what is allowed.

Particles sit at the centres of dp x dp squares: fluid at ((i+1/2) dp, (j+1/2) dp), so the
water column fills exactly [0, W] x [0, H]; boundary layers at -(k+1/2) dp outside the walls
(the wall surfaces are x = 0, x = tank_length, z = 0). Initial density hydrostatic (inverse of
Eq. 10) for fluid and boundary particles, mass rho0 dp^2 (DualSPHysics convention).
"""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np

from .simulation import SolverOptions, check_options, hydrostatic_density
from .sph_loops import FIXED_BOUNDARY, FLUID


class ConfigError(ValueError):
    """Invalid scene configuration; the message names the key, the value and what is allowed."""


_NUM = {"type": "number"}
_POS = {"type": "number", "exclusiveMinimum": 0}
_NONNEG = {"type": "number", "minimum": 0}

SCHEMA = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "title": "fluid_stage scene",
    "type": "object",
    "additionalProperties": False,
    "required": ["scene", "geometry", "solver"],
    "properties": {
        "scene": {"enum": ["dambreak", "hydrostatic"],
                  "description": "which scene to build"},
        "name": {"type": "string"},
        "geometry": {
            "type": "object", "additionalProperties": False,
            "required": ["tank_length", "tank_height", "water_height", "dp"],
            "properties": {
                "tank_length": _POS, "tank_height": _POS, "water_width": _POS,
                "water_height": _POS, "dp": _POS,
                "wall_layers": {"type": "integer", "minimum": 1, "maximum": 8},
                "domain_top": _POS,
            },
        },
        "physics": {
            "type": "object", "additionalProperties": False,
            "properties": {
                "kernel": {"enum": ["cubic", "wendland"]},
                "coefh": {"type": "number", "minimum": 0.9, "maximum": 2.5},
                "rho0": _POS, "gravity": _POS, "gamma": _POS,
                "coefsound": {"type": "number", "minimum": 5,
                              "description": "c0 = coefsound sqrt(g water_height)"},
                "nu0": _NONNEG,
                "viscosity": {"enum": ["laminar_sps", "artificial", "laminar"]},
                "alpha": _NONNEG, "sps_cs": _NONNEG, "sps_ci": _NONNEG,
                "xsph_eps": {"type": "number", "minimum": 0, "maximum": 1},
                "density_diffusion": {"enum": ["none", "molteni", "fourtakas"]},
                "delta": _NONNEG,
            },
        },
        "solver": {
            "type": "object", "additionalProperties": False,
            "required": ["t_end"],
            "properties": {
                "t_end": _POS,
                "cfl": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1},
                "integrator": {"enum": ["predictor_corrector", "symplectic", "verlet"]},
                "verlet_steps": {"type": "integer", "minimum": 2},
                "dt_min_factor": _POS,
                "density_band": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
                "cells_per_support": {"enum": [1, 2, 3]},
            },
        },
        "output": {
            "type": "object", "additionalProperties": False,
            "properties": {"interval": _POS},
        },
    },
}

_TYPE_WORDS = {"number": "a number", "integer": "an integer", "string": "a string",
               "object": "a mapping", "array": "a list", "boolean": "true/false"}


def _is_finite_number(checker, instance) -> bool:
    """JSON-schema "number" for a scene: a finite int or float, never a bool, NaN or +-inf."""
    if isinstance(instance, bool) or not isinstance(instance, (int, float)):
        return False
    return isinstance(instance, int) or math.isfinite(instance)


def _scene_validator():
    import jsonschema
    checker = jsonschema.Draft7Validator.TYPE_CHECKER.redefine("number", _is_finite_number)
    return jsonschema.validators.extend(jsonschema.Draft7Validator, type_checker=checker)(SCHEMA)


def _describe_allowed(err) -> str:
    v, val = err.validator, err.validator_value
    if v == "type":
        if isinstance(err.instance, float) and not math.isfinite(err.instance):
            bounds = [f"{op} {err.schema[k]}" for k, op in (("exclusiveMinimum", ">"),
                      ("minimum", ">="), ("exclusiveMaximum", "<"), ("maximum", "<="))
                      if k in err.schema]
            return " ".join(["a finite number"] + bounds)
        return _TYPE_WORDS.get(val, str(val))
    if v == "enum":
        return "one of " + ", ".join(repr(e) for e in val)
    if v == "exclusiveMinimum":
        return f"a number > {val}"
    if v == "minimum":
        return f"a number >= {val}"
    if v == "exclusiveMaximum":
        return f"a number < {val}"
    if v == "maximum":
        return f"a number <= {val}"
    return err.message


def validate_scene(cfg, source="scene") -> dict:
    """Validate a scene mapping; return it with defaults filled in; raise ConfigError."""
    if not isinstance(cfg, dict):
        raise ConfigError(f"{source}: the file must hold a mapping (got {type(cfg).__name__})")
    validator = _scene_validator()
    errors = sorted(validator.iter_errors(cfg), key=lambda e: (len(e.absolute_path), str(e.path)))
    for err in errors:
        path = ".".join(str(p) for p in err.absolute_path)
        if err.validator == "additionalProperties":
            allowed = sorted(err.schema.get("properties", {}))
            extra = sorted(set(err.instance) - set(allowed))
            key = (path + "." if path else "") + extra[0]
            raise ConfigError(f"{source}: unknown key '{key}' = {err.instance[extra[0]]!r}; "
                              f"allowed keys here: {', '.join(allowed)}")
        if err.validator == "required":
            missing = [k for k in err.validator_value if k not in err.instance]
            key = (path + "." if path else "") + missing[0]
            raise ConfigError(f"{source}: missing key '{key}' (required)")
        # a bool is not a number for us (jsonschema agrees), make that explicit
        raise ConfigError(f"{source}: key '{path}' = {err.instance!r}; allowed "
                          f"{_describe_allowed(err)}")
    cfg = copy.deepcopy(cfg)
    g = cfg["geometry"]
    g.setdefault("water_width", g["tank_length"])
    g.setdefault("domain_top", 2.0 * g["tank_height"])
    cfg.setdefault("physics", {})
    cfg.setdefault("output", {})
    cfg["output"].setdefault("interval", cfg["solver"]["t_end"] / 20.0)
    cfg.setdefault("name", cfg["scene"])
    # semantic checks
    if g["water_width"] > g["tank_length"] * (1 + 1e-12):
        raise ConfigError(f"{source}: key 'geometry.water_width' = {g['water_width']!r}: the water "
                          f"column lies outside the tank; allowed <= tank_length = {g['tank_length']}")
    if g["water_height"] > g["tank_height"] * (1 + 1e-12):
        raise ConfigError(f"{source}: key 'geometry.water_height' = {g['water_height']!r}: the water "
                          f"column lies outside the tank; allowed <= tank_height = {g['tank_height']}")
    if g["domain_top"] < g["tank_height"]:
        raise ConfigError(f"{source}: key 'geometry.domain_top' = {g['domain_top']!r}; allowed "
                          f">= tank_height = {g['tank_height']}")
    for key in ("water_width", "water_height"):
        n = g[key] / g["dp"]
        if round(n) < 2:
            raise ConfigError(f"{source}: key 'geometry.{key}' = {g[key]!r} holds {n:.3g} particle "
                              f"spacings dp = {g['dp']}; allowed >= 2 dp")
    if g["tank_length"] / g["dp"] > 1e5 or g["tank_height"] / g["dp"] > 1e5:
        raise ConfigError(f"{source}: key 'geometry.dp' = {g['dp']!r} is too small for the tank "
                          f"(more than 1e5 spacings); allowed >= tank size / 1e5")
    try:
        check_options(solver_options(cfg))
    except ValueError as e:
        raise ConfigError(f"{source}: {e}") from None
    return cfg


def load_scene(path) -> dict:
    """Read and validate a scene YAML file (raises ConfigError)."""
    from .config_file import read_yaml

    path = Path(path)
    cfg = read_yaml(path, ConfigError, f"config file {path}")
    return validate_scene(cfg, source=str(path))


def solver_options(cfg: dict) -> SolverOptions:
    g, s = cfg["geometry"], cfg["solver"]
    kw = dict(cfg.get("physics", {}))
    for key in ("cfl", "integrator", "verlet_steps", "dt_min_factor", "density_band",
                "cells_per_support"):
        if key in s:
            kw[key] = s[key]
    return SolverOptions(dp=float(g["dp"]), water_depth=float(g["water_height"]), **kw)


def tank_particles(tank_length, tank_height, water_width, water_height, dp, wall_layers,
                   opt: SolverOptions):
    """Fluid block [0, W] x [0, H] against the left wall of an open-top tank with dynamic
    boundary walls (left, right, bottom); returns (particles dict, domain box)."""
    nxw = max(int(round(water_width / dp)), 1)
    nzw = max(int(round(water_height / dp)), 1)
    xf, zf = np.meshgrid((np.arange(nxw) + 0.5) * dp, (np.arange(nzw) + 0.5) * dp)
    xf, zf = xf.ravel(), zf.ravel()
    surface = nzw * dp
    nxt = int(round(tank_length / dp))
    nzt = int(round(tank_height / dp))
    length = nxt * dp
    height = nzt * dp
    layers = (np.arange(wall_layers) + 0.5) * dp
    bx, bz = [], []
    # bottom, spanning under the side walls too
    xs = (np.arange(-wall_layers, nxt + wall_layers) + 0.5) * dp
    for zl in layers:
        bx.append(xs)
        bz.append(np.full(xs.size, -zl))
    zs = (np.arange(nzt) + 0.5) * dp
    for xl in layers:
        bx += [np.full(zs.size, -xl), np.full(zs.size, length + xl)]
        bz += [zs, zs]
    bx, bz = np.concatenate(bx), np.concatenate(bz)
    x = np.concatenate([xf, bx])
    z = np.concatenate([zf, bz])
    kind = np.concatenate([np.full(xf.size, FLUID, np.int8), np.full(bx.size, FIXED_BOUNDARY,
                                                                      np.int8)])
    # hydrostatic initial density; boundary particles take the pressure of their depth
    rho = hydrostatic_density(np.where(kind == FLUID, z, np.minimum(z, surface)), surface, opt)
    rho = np.where((kind != FLUID) & (z > surface), opt.rho0, rho)
    particles = dict(x=x, z=z, rho=rho, kind=kind)
    info = dict(tank_length=length, tank_height=height, water_width=nxw * dp,
                water_height=surface, n_fluid=int(xf.size), n_boundary=int(bx.size))
    return particles, info


def build_scene(cfg: dict):
    """Particles, options and domain box of a validated scene.

    Returns (particles, SolverOptions, domain, info); ``info`` holds the realised dimensions
    (multiples of dp) and particle counts.
    """
    g = cfg["geometry"]
    opt = solver_options(cfg)
    layers = g.get("wall_layers") or int(math.ceil(2.0 * opt.coefh - 1e-9))
    particles, info = tank_particles(g["tank_length"], g["tank_height"], g["water_width"],
                                     g["water_height"], g["dp"], layers, opt)
    dp = g["dp"]
    domain = (-layers * dp, info["tank_length"] + layers * dp, -layers * dp, g["domain_top"])
    info.update(scene=cfg["scene"], name=cfg["name"], wall_layers=layers,
                smoothing_length=opt.smoothing_length, sound_speed=opt.sound_speed,
                particle_mass=opt.particle_mass, domain=list(domain))
    return particles, opt, domain, info
