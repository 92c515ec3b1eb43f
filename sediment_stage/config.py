"""Configuration: JSON schema with defaults and descriptions, validation, derived parameters.

A bad value gives one :class:`ConfigError` line naming the key, the value and what is allowed,
before anything is computed or written (DESIGN §8).
"""
from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import jsonschema
import yaml

from field_contract.yaml12 import yaml_load

from . import contact as C
from .engine import ContactParams, HealthBounds
from .fluid_forces import DRAG_LAWS, LIFT_MODELS
from .similarity import SCALINGS


class ConfigError(ValueError):
    """Bad configuration or input file; the message names the key, the value and what is allowed."""


POS = {"type": "number", "exclusiveMinimum": 0}
NONNEG = {"type": "number", "minimum": 0}


def _finite_number(checker, instance):
    """JSON-schema type "number" without NaN and ±inf: YAML's .nan and .inf are floats, and
    jsonschema's bounds let them through (NaN compares false to every bound, inf passes a minimum).
    An integer too large for a float64 is not finite either (the solvers compute in float64)."""
    if not jsonschema.Draft7Validator.TYPE_CHECKER.is_type(instance, "number"):
        return False
    try:
        return math.isfinite(instance)
    except OverflowError:
        return False


# Draft 7 with finite numbers only (every "number" of SCHEMA is a physical value or an interval)
_Validator = jsonschema.validators.extend(
    jsonschema.Draft7Validator,
    type_checker=jsonschema.Draft7Validator.TYPE_CHECKER.redefine("number", _finite_number))

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "grain": {"type": "object", "additionalProperties": False, "default": {}, "properties": {
            "diameter": {**POS, "default": 0.004, "description": "model grain diameter D [m]"},
            "density": {**POS, "default": 2650.0, "description": "grain density [kg m-3]"},
            "shape": {"enum": ["sphere", "disc"], "default": "sphere",
                      "description": "mass/inertia of a sphere (default) or a disc of thickness D"},
        }},
        "contact": {"type": "object", "additionalProperties": False, "default": {}, "properties": {
            "dt": {**POS, "default": 4.5e-6, "description": "DEM time step [s] (paper 4.5e-6)"},
            "dt_ratio": {**POS, "default": 20.0, "description": "Δt_c/Δt for Eq. 16"},
            "stiffness_normal": {"oneOf": [POS, {"type": "null"}], "default": None,
                                 "description": "k_n [N/m]; null: Eq. 16 from dt and dt_ratio"},
            "stiffness_tangential": {"oneOf": [POS, {"type": "null"}], "default": None,
                                     "description": "k_s [N/m]; null: Eq. 17 k_n/(2(1+ν))"},
            "poisson": {"type": "number", "minimum": 0, "maximum": 0.5, "default": 0.3},
            "friction": {**NONNEG, "default": 0.55, "description": "Coulomb μ (Eq. 15)"},
            "rolling_friction": {**NONNEG, "default": 0.0,
                                 "description": "rolling resistance μ_r (EPSD2: |M_r| ≤ μ_r R_r e_n, "
                                                "k_r = k_s R_r²; kernels.rolling_torque); 0 = off, "
                                                "the paper's free-rolling discs"},
            "damping": {"enum": list(C.DAMPING_SETS), "default": "ratio",
                        "description": "ratio: c = 2ζ√(m_eff k); paper: Eq. 17 literal"},
            "damping_ratio_normal": {**NONNEG, "default": 0.3},
            "damping_ratio_tangential": {**NONNEG, "default": 0.0},
            "clip_tension": {"type": "boolean", "default": False,
                             "description": "clip the dashpot so that F_n ≥ 0"},
            "skin": {**POS, "default": 0.1, "description": "Verlet skin [D]"},
        }},
        "health": {"type": "object", "additionalProperties": False, "default": {}, "properties": {
            "max_overlap": {**POS, "default": 0.05, "description": "[D]"},
            "max_speed": {**POS, "default": 10.0, "description": "[m/s]"},
        }},
        "bed": {"type": "object", "additionalProperties": False, "default": {}, "properties": {
            "x0": {"type": "number", "default": 0.0, "description": "bed start (wall side) [m]"},
            "x1": {**POS, "default": 0.2, "description": "bed end [m]"},
            "thickness": {**POS, "default": 0.03, "description": "[m]"},
            "far_end": {"enum": ["wall", "periodic"], "default": "wall"},
            "seed": {"type": "integer", "default": 1},
            "ke_threshold": {**POS, "default": 1e-10, "description": "J per grain"},
            "max_settle_time": {**POS, "default": 3.0, "description": "[s]"},
            "in_water": {"type": "boolean", "default": True},
        }},
        "fluid": {"type": "object", "additionalProperties": False, "default": {}, "properties": {
            "rho": {**POS, "default": 1000.0},
            "nu": {**POS, "default": 1.0e-6},
            "gravity": {**POS, "default": 9.81},
            "drag_law": {"enum": list(DRAG_LAWS), "default": "paper"},
            "lift_model": {"enum": list(LIFT_MODELS), "default": "paper"},
            "c_lift": {**NONNEG, "default": 4.0 / 3.0},
            "c_added_mass": {**NONNEG, "default": 0.5},
            "source": {"enum": ["series", "cycle"], "default": "cycle",
                       "description": "the file's time series, or its cycle looped"},
            "t_start": {"oneOf": [{"type": "number"}, {"type": "null"}], "default": None},
            "duration": {**POS, "default": 1.0, "description": "simulated time [s]"},
            "exposure": {"enum": ["none", "bed_following"], "default": "bed_following"},
            "hindrance_length": {**POS, "default": 0.5, "description": "[D]"},
            "sample_height": {**NONNEG, "default": 0.5, "description": "[D] above grain top"},
            "solid_fraction_max": {**NONNEG, "default": 0.6,
                                   "description": "> 0: fluid velocity x max(0, 1 - phi/phi_max) "
                                                  "with phi the local 2D solid fraction (cells of "
                                                  "2D); 0: off"},
            "shields_scaling": {"enum": list(SCALINGS), "default": "gravity_viscosity"},
            "update_interval": {"type": "integer", "minimum": 1, "default": 10,
                                "description": "DEM substeps between fluid-force evaluations "
                                               "(multiple time stepping; 1 = every substep)"},
            "lab_grain_diameter": {**POS, "default": 1.2e-4, "description": "[m]"},
            "turbulent_dispersion": {
                "type": "object", "additionalProperties": False, "default": {},
                "description": "random walk of the vertical fluid velocity a grain sees "
                               "(kernels.dispersion_update): the stored field has no "
                               "turbulence below its resolution, so without it no grain "
                               "can be suspended",
                "properties": {
                    "model": {"enum": ["none", "langevin"], "default": "none",
                              "description": "none: the stored field only; langevin: "
                                             "w' = sigma_w zeta, zeta a unit Langevin process "
                                             "with T_L = kappa u* z / sigma_w^2 and the "
                                             "well-mixed drift d sigma_w / dz"},
                    "sigma_w_over_ustar": {**POS, "default": 1.27,
                                           "description": "sigma_w / u* (Nezu & Nakagawa 1993, "
                                                          "near the bed)"},
                    "roughness": {**POS, "default": 2.5,
                                  "description": "[D] k_s of the log law u* = kappa |U| / "
                                                 "ln(1 + z/z0), z0 = k_s/30, read at the "
                                                 "sample point"},
                    "seed": {"type": "integer", "minimum": 0, "default": 1,
                             "description": "seed of the counter-based normal numbers"},
                }},
            "case": {"type": "object", "additionalProperties": False, "default": {},
                     "description": "the wave case the fluid file must have been made for "
                                    "(field_contract.check_case_matches); {}: not checked",
                     "properties": {"T": {**POS, "description": "wave period [s]"},
                                    "H": {**POS, "description": "wave height [m]"},
                                    "h": {**POS, "description": "still water depth [m]"}}},
        }},
        "freeze": {"type": "object", "additionalProperties": False, "default": {}, "properties": {
            "enabled": {"type": "boolean", "default": False,
                        "description": "freeze shortcut: grains buried deeper than `depth` below "
                                       "the local bed surface and at rest are not integrated "
                                       "(engine.DemSystem.update_frozen); off = every grain moves"},
            "depth": {**POS, "default": 4.0,
                      "description": "[D] grain top below the local surface to freeze"},
            "thaw_depth": {**NONNEG, "default": 3.0,
                           "description": "[D] a frozen grain thaws when its top comes this "
                                          "close to the local surface (< depth)"},
            "speed": {**POS, "default": 0.002,
                      "description": "[m/s] |v| + |omega| r below which a grain is at rest "
                                     "(at two consecutive checks)"},
            "interval": {**POS, "default": 0.1,
                         "description": "[s] simulated time between freeze/thaw checks "
                                        "(rounded to whole diagnostic intervals)"},
        }},
        "output": {"type": "object", "additionalProperties": False, "default": {}, "properties": {
            "snapshot_interval": {**POS, "default": 0.05},
            "diag_interval": {**POS, "default": 0.01},
            "sections": {"type": "array", "items": {"type": "number"}, "default": []},
            "suspension_height": {**POS, "default": 3.0, "description": "[D] above the surface"},
            "checkpoint_interval": {**POS, "default": 60.0, "description": "wall seconds"},
            "restart": {"type": "boolean", "default": True,
                        "description": "keep the final state in <out>.restart.npz, so the run "
                                       "can be extended to a longer duration (run --extend-from)"},
            "progress_interval": {**POS, "default": 5.0, "description": "wall seconds"},
        }},
    },
}


def _fill_defaults(schema, cfg):
    for key, sub in schema.get("properties", {}).items():
        if key not in cfg and "default" in sub:
            cfg[key] = copy.deepcopy(sub["default"])
        if sub.get("type") == "object" and isinstance(cfg.get(key), dict):
            _fill_defaults(sub, cfg[key])
    return cfg


def validate(cfg: dict) -> dict:
    """Fill defaults and validate; raise ConfigError naming key, value and what is allowed."""
    cfg = copy.deepcopy(cfg or {})
    v = _Validator(SCHEMA)
    errors = sorted(v.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        key = ".".join(str(p) for p in e.absolute_path) or "<top>"
        sch = e.schema
        if e.validator == "additionalProperties":
            allowed = sorted(sch.get("properties", {}))
            extra = sorted((k for k in e.instance if k not in sch.get("properties", {})), key=str)
            name = str(extra[0]) if key == "<top>" else f"{key}.{extra[0]}"
            raise ConfigError(f"config key {name} = {e.instance[extra[0]]!r} is not allowed: "
                              f"unknown key ({e.message}); allowed keys at "
                              f"{'the top level' if key == '<top>' else key}: {allowed}")
        allowed = []
        for s in ([sch] + sch.get("oneOf", [])):
            bounds = []
            if "exclusiveMinimum" in s:
                bounds.append(f"> {s['exclusiveMinimum']}")
            if "minimum" in s:
                bounds.append(f">= {s['minimum']}")
            if "maximum" in s:
                bounds.append(f"<= {s['maximum']}")
            if s.get("type") in ("number", "integer") or bounds:
                kind = "an integer" if s.get("type") == "integer" else "a finite number"
                allowed.append(f"{kind} {' and '.join(bounds)}" if bounds else kind)
            if "enum" in s:
                allowed.append(f"one of {s['enum']}")
            if s.get("type") == "null":
                allowed.append("null")
        desc = sch.get("description", "")
        raise ConfigError(f"config key {key} = {e.instance!r} is not allowed: "
                          f"{' or '.join(allowed) or e.message}" + (f" ({desc})" if desc else ""))
    _fill_defaults(SCHEMA, cfg)
    b = cfg["bed"]
    if b["x1"] <= b["x0"]:
        raise ConfigError(f"config key bed.x1 = {b['x1']} must exceed bed.x0 = {b['x0']}")
    if b["thickness"] < 2 * cfg["grain"]["diameter"]:
        # a bed thinner than two grains is no packing (one row of grains over the fixed layer)
        raise ConfigError(f"config key bed.thickness = {b['thickness']} is not allowed: at least 2 "
                          f"grain diameters, {2 * cfg['grain']['diameter']:.4g} m (grain.diameter = "
                          f"{cfg['grain']['diameter']})")
    # the engine's cell-linked list wraps a periodic bed: it needs 3 cells of D (1 + skin) each
    min_period = 3 * cfg["grain"]["diameter"] * (1 + cfg["contact"]["skin"])
    if b["far_end"] == "periodic" and b["x1"] - b["x0"] < min_period:
        raise ConfigError(f"config key bed.x1 = {b['x1']} is not allowed with bed.far_end = periodic: "
                          f"bed.x1 - bed.x0 must be at least 3 contact cells, {min_period:.4g} m "
                          f"(3 D (1 + contact.skin)); bed.x0 = {b['x0']}")
    fz = cfg["freeze"]
    if fz["thaw_depth"] >= fz["depth"]:
        raise ConfigError(f"config key freeze.thaw_depth = {fz['thaw_depth']} is not allowed: "
                          f"a number below freeze.depth = {fz['depth']} (hysteresis: a grain "
                          f"thaws before the surface reaches the depth where it froze)")
    contact_parameters(cfg)      # raises on Δt above the stability limit
    return cfg


def load(path) -> dict:
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"config file {path}: is a directory; allowed: a YAML file")
    try:
        raw = yaml_load(path.read_text(encoding="utf-8")) or {}
    except FileNotFoundError:
        raise ConfigError(f"config file {path}: does not exist") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"config file {path}: not a text (UTF-8 YAML) file ({e.reason} at byte "
                          f"{e.start}); allowed: a YAML file") from None
    except OSError as e:
        raise ConfigError(f"config file {path}: cannot be read ({e.strerror or e})") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"config file {path}: not valid YAML ({e})") from None
    if not isinstance(raw, dict):
        raise ConfigError(f"config file {path}: top level must be a mapping")
    return validate(raw)


# Keys added after runs were recorded, with the value at which the code runs bit for bit as it
# did before them (tests/test_dem_rolling.py checks the rolling moment's).
NEUTRAL_DEFAULTS = {("contact", "rolling_friction"): 0.0}


def canonical(cfg):
    """The configuration as records compare it (config hash, extension check, bed name): a key of
    NEUTRAL_DEFAULTS at its neutral value leaves it, so runs recorded before the key existed keep
    their beds' names and can still be resumed and extended."""
    c = json.loads(json.dumps(cfg))
    for path, neutral in NEUTRAL_DEFAULTS.items():
        d = c
        for k in path[:-1]:
            d = d.get(k) if isinstance(d, dict) else None
        if isinstance(d, dict) and d.get(path[-1], neutral) == neutral:
            d.pop(path[-1], None)
    return c


def contact_parameters(cfg):
    """ContactParams from the config (Eqs. 16–17, damping set); refuses Δt above the limit."""
    g, c = cfg["grain"], cfg["contact"]
    m = C.grain_mass(g["diameter"], g["density"], g["shape"])
    inertia = C.grain_inertia(m, g["diameter"], g["shape"])
    kn = c["stiffness_normal"] or C.normal_stiffness_from_time_step(m, c["dt"], c["dt_ratio"])
    ks = c["stiffness_tangential"] or C.shear_stiffness(kn, c["poisson"])
    if c["damping"] == "paper":
        cn, cs = C.paper_damping(m, kn, c["poisson"])
        cn_gg, cs_gg, cn_gw, cs_gw = cn, cs, cn, cs
    else:
        zn, zt = c["damping_ratio_normal"], c["damping_ratio_tangential"]
        cn_gg = C.damping_coefficient(zn, m / 2.0, kn)
        cs_gg = C.damping_coefficient(zt, m / 2.0, ks)
        cn_gw = C.damping_coefficient(zn, m, kn)
        cs_gw = C.damping_coefficient(zt, m, ks)
    limit, which = C.contact_step_limit(m, inertia, g["diameter"] / 2, kn, ks, cn_gg, cs_gg,
                                        cn_gw, cs_gw, rolling=c["rolling_friction"] > 0)
    if c["dt"] > limit:
        why = (" (damping = 'paper' makes the dashpots over-critical, zeta = sqrt(2) for a pair, "
               "and the limit 2(sqrt(1+4 zeta^2) - 2 zeta)/omega falls with zeta: use damping: ratio, "
               "or a larger contact.dt_ratio)" if c["damping"] == "paper" else "")
        raise ConfigError(
            f"config key contact.dt = {c['dt']} s is above the stability limit {limit:.4g} s of "
            f"the chosen parameters (k_n = {kn:.4g} N/m, {which} contact){why}; allowed: dt <= "
            f"{limit:.4g} s")
    mu = c["friction"]
    return ContactParams(kn, ks, cn_gg, cs_gg, cn_gw, cs_gw, mu, c["clip_tension"],
                         c["rolling_friction"])


def health_bounds(cfg):
    return HealthBounds(cfg["health"]["max_overlap"], cfg["health"]["max_speed"])


def section(cfg, *names):
    """The config sections a file's provenance records (JSON-serialisable)."""
    return json.loads(json.dumps({n: cfg[n] for n in names}))
