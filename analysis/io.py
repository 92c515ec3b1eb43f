"""Reading and checking the analysis inputs: the case, the options, the fluid, bed and sediment files.

Everything is checked before any compute and before anything is written; a bad input raises
:class:`AnalysisInputError` with one line naming the file or key, the value and what is allowed.

* fluid-field file: checked with ``field_contract.check_field_file`` (the shared contract) and
  ``check_case_matches`` against the case;
* sediment file: the CF trajectory layout of ``docs/file_formats.md`` (``featureType =
  "trajectory"``, ``x, z, u, w, omega (time, particle)``, ``diameter, fixed (particle)``, the wave
  attributes copied from the fluid file), checked here;
* bed file: ``x, z, diameter, fixed (particle)`` and ``grain_diameter`` (docs/file_formats.md).
"""
from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from field_contract import FieldFileError, check_case_matches, check_field_file, read_provenance

from . import wave_theory


class AnalysisInputError(ValueError):
    """Bad input to the analysis (file, case or option); the message names it."""


# --------------------------------------------------------------------------------------------
# case and options
# --------------------------------------------------------------------------------------------
CASE_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["T", "H", "h"],
    "properties": {
        "name": {"type": "string", "description": "case name, e.g. xie1"},
        "T": {"type": "number", "exclusiveMinimum": 0, "description": "wave period [s]"},
        "H": {"type": "number", "exclusiveMinimum": 0, "description": "incident wave height [m]"},
        "h": {"type": "number", "exclusiveMinimum": 0, "description": "still water depth [m]"},
        "L": {"type": "number", "exclusiveMinimum": 0,
              "description": "wavelength quoted by the experiment [m] (reported only; the analysis "
                             "uses linear dispersion)"},
        "D50": {"type": "number", "exclusiveMinimum": 0, "description": "lab median grain size [m]"},
        "measured_Zs_m": {"type": "number", "minimum": 0,
                          "description": "measured maximum scour depth Zs,m [m] (Xie 1981, paper Table 2)"},
        "measured_profile": {
            "type": "object", "additionalProperties": False, "required": ["x", "z"],
            "properties": {"x": {"type": "array", "items": {"type": "number"}},
                           "z": {"type": "array", "items": {"type": "number"}}},
            "description": "measured bed profile z(x) [m] (optional; drawn in Fig. 8)"},
        "simulation_periods": {"type": "number", "exclusiveMinimum": 0,
                               "description": "planned simulation length in periods (reported only)"},
    },
}

OPTIONS_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "bin_width_diameters": {"type": "number", "exclusiveMinimum": 0, "default": 2.0,
                                "description": "x-bin width of the bed profile, in grain diameters"},
        "slab_height_diameters": {"type": "number", "exclusiveMinimum": 0, "default": 0.25,
                                  "description": "height of the solid-fraction slabs, in grain diameters"},
        "solid_fraction_threshold": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1,
                                     "default": 0.4,
                                     "description": "bed surface: top of the dense layer where the 2D "
                                                    "solid (area) fraction first drops below this"},
        "smoothing_diameters": {"type": "number", "minimum": 0, "default": 5.0,
                                "description": "moving-average width along x of z_b, in diameters"},
        "scour_window": {"type": "array", "items": {"type": "number", "minimum": 0}, "minItems": 2,
                         "maxItems": 2, "default": [0.125, 0.375],
                         "description": "x-window [x0/L, x1/L] around the first node for Zs(t)"},
        "final_window_periods": {"type": "number", "exclusiveMinimum": 0, "default": 1.0,
                                 "description": "Zs,m = the largest erosion, in the scour window, of the bed "
                                                "profile averaged over the snapshots of the last "
                                                "this-many periods (analysis/bed.py)"},
        "fit_start_periods": {"type": "number", "minimum": 0, "default": 1.0,
                              "description": "power-law fit of Zs/H vs t/T uses t/T >= this"},
        "fluid_fraction_threshold": {"type": "number", "exclusiveMinimum": 0, "maximum": 1,
                                     "default": 0.9,
                                     "description": "Eulerian means use only cells whose fluid_fraction "
                                                    "stays >= this over the whole averaging window"},
        "near_bed_height": {"type": ["number", "null"], "minimum": 0, "default": None,
                            "description": "height above the bed [m] of the near-bed streaming "
                                           "profile; null = lowest fully wet grid row"},
        "rest_speed": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
                       "description": "grains slower than this [m/s] inside the bed are deposited"},
        "bed_layer_diameters": {"type": "number", "default": 0.5,
                                "description": "grains with centre below z_b + this·D may be deposited"},
        "sheet_top_diameters": {"type": "number", "exclusiveMinimum": 0, "default": 4.0,
                                "description": "top of the sheet (hyper-concentrated) layer above z_b, "
                                               "in D (paper Fig. 13: 7-11 dp over a 7 dp bed)"},
        "saltation_top_diameters": {"type": "number", "exclusiveMinimum": 0, "default": 6.0,
                                    "description": "top of the saltation layer above z_b, in D "
                                                   "(paper Fig. 13: 11-13 dp); above: suspended"},
        "sheet_solid_fraction": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.25,
                                 "description": "a moving grain in a cell denser than this is sheet "
                                                "flow whatever its height"},
        "floor_margin_diameters": {"type": "number", "minimum": 0, "default": 5.0,
                                   "description": "the bed is deep enough for a measured Zs,m when its "
                                                  "free grains over the fixed bottom are at least Zs,m "
                                                  "plus this-many D thick: the mobile layer under a "
                                                  "scour hole (4.4-5.4 D in the 180 T test-4 run)"},
        "section_width_wavelengths": {"type": "number", "exclusiveMinimum": 0, "default": 0.05,
                                      "description": "width of the sampling window around L/8 (Fig. 16) "
                                                     "and L/4, in wavelengths"},
        "cycle_window_periods": {"type": "number", "exclusiveMinimum": 0, "default": 5.0,
                                 "description": "cycle statistics (suspended ratio, period-averaged "
                                                "sediment velocity, Figs. 12-14, 16) use the snapshots "
                                                "of the last this-many periods"},
        "phase_bins": {"type": "integer", "minimum": 2, "default": 12,
                       "description": "phase bins per wave period for cycle statistics"},
        "grid_cell_diameters": {"type": "number", "exclusiveMinimum": 0, "default": 2.0,
                                "description": "cell size of the period-averaged sediment velocity grid"},
        "fig4_height": {"type": "number", "minimum": 0, "default": 0.25,
                        "description": "height above the bed [m] of the Fig. 4 velocity record"},
        "fig4_x_over_L": {"type": "number", "minimum": 0, "default": 0.25,
                          "description": "position x/L of the Fig. 4 velocity record (first node)"},
        "animation_frames": {"type": "integer", "minimum": 2, "default": 24,
                             "description": "most frames in the one-cycle animation"},
        "figures": {"type": "boolean", "default": True, "description": "draw the figures"},
        "figure_formats": {"type": "array", "minItems": 1, "uniqueItems": True,
                           "items": {"enum": ["png", "pdf", "svg"]}, "default": ["png", "pdf"],
                           "description": "file formats of each figure"},
        "animation": {"type": "boolean", "default": True, "description": "write the GIF animation"},
    },
}


def _validate(obj, schema, what):
    import jsonschema
    try:
        jsonschema.validate(obj, schema)
    except jsonschema.ValidationError as e:
        key = ".".join(str(p) for p in e.absolute_path) or "(top level)"
        allowed = e.schema.get("description", "")
        if e.validator == "additionalProperties":
            extra = sorted(set(e.instance) - set(e.schema.get("properties", {})))
            raise AnalysisInputError(
                f"{what}: unknown key(s) {extra}; allowed: {sorted(e.schema.get('properties', {}))}"
            ) from None
        if e.validator == "required":
            missing = [k for k in e.validator_value if k not in e.instance]
            raise AnalysisInputError(f"{what}: missing required key(s) {missing} at {key}; required: "
                                     f"{list(e.validator_value)}") from None
        raise AnalysisInputError(
            f"{what}: key {key!r} = {e.instance!r}: {e.message}"
            + (f" (expected: {allowed})" if allowed else "")) from None


def _load_json_arg(text_or_path, what):
    if isinstance(text_or_path, dict):
        return copy.deepcopy(text_or_path)
    s = str(text_or_path).strip()
    if not s.startswith("{"):
        p = Path(s)
        if not p.exists():
            raise AnalysisInputError(f"{what}: {s!r} is neither a JSON object nor an existing file")
        s = p.read_text()
    try:
        obj = json.loads(s)
    except json.JSONDecodeError as e:
        raise AnalysisInputError(f"{what}: not valid JSON ({e})") from None
    if not isinstance(obj, dict):
        raise AnalysisInputError(f"{what}: must be a JSON object, got {type(obj).__name__}")
    return obj


def parse_case(text_or_path) -> dict:
    """Validate the case JSON (T, H, h, optional measured Zs,m ...); add L and k from dispersion."""
    case = _load_json_arg(text_or_path, "case JSON")
    _validate(case, CASE_SCHEMA, "case JSON")
    case.setdefault("name", "case")
    case["k"] = wave_theory.wavenumber(case["T"], case["h"])
    case["L_linear"] = 2 * math.pi / case["k"]
    return case


def parse_options(text_or_path=None) -> dict:
    """Validate the analysis options; fill the defaults (each documented in OPTIONS_SCHEMA)."""
    opts = {} if text_or_path in (None, "") else _load_json_arg(text_or_path, "options JSON")
    _validate(opts, OPTIONS_SCHEMA, "options JSON")
    out = {k: v["default"] for k, v in OPTIONS_SCHEMA["properties"].items()}
    out.update(opts)
    if out["scour_window"][1] <= out["scour_window"][0]:
        raise AnalysisInputError(f"options JSON: key 'scour_window' = {out['scour_window']}: "
                                 "needs x0/L < x1/L")
    if out["saltation_top_diameters"] <= out["sheet_top_diameters"]:
        raise AnalysisInputError(
            f"options JSON: key 'saltation_top_diameters' = {out['saltation_top_diameters']}: must "
            f"exceed sheet_top_diameters = {out['sheet_top_diameters']}")
    return out


# --------------------------------------------------------------------------------------------
# files
# --------------------------------------------------------------------------------------------
def _open_netcdf(path, what):
    import netCDF4
    path = Path(path)
    if not path.exists():
        raise AnalysisInputError(f"{what} file {path}: does not exist")
    try:
        return netCDF4.Dataset(path)
    except OSError as e:
        raise AnalysisInputError(f"{what} file {path}: not a NetCDF-4 file ({e})") from None


def _check_case_attrs(ds, path, case, what, rtol=1e-6):
    for key in ("T", "H", "h"):
        att = f"wave_{key}"
        if att not in ds.ncattrs():
            raise AnalysisInputError(f"{what} file {path}: missing global attribute {att!r}")
        a, b = float(ds.getncattr(att)), float(case[key])
        if abs(a - b) > rtol * max(abs(b), 1e-12):
            raise AnalysisInputError(
                f"{what} file {path}: made for {att}={a}, but the case asks for {key}={b} "
                "(a file of a different case)")


@dataclass
class SedimentFile:
    """An opened, checked sediment file (snapshots are read one at a time)."""
    path: Path
    time: np.ndarray
    particle: np.ndarray
    diameter: np.ndarray
    fixed: np.ndarray
    attrs: dict
    ds: object = field(repr=False, default=None)

    @property
    def n_snapshots(self):
        return self.time.size

    def snapshot(self, i):
        """(x, z, u, w, omega) of snapshot i as float64 arrays."""
        ds = self.ds
        return tuple(np.asarray(np.ma.filled(ds[n][i], np.nan), dtype=np.float64)
                     for n in ("x", "z", "u", "w", "omega"))

    @property
    def grain_diameter(self):
        return float(self.attrs.get("grain_diameter", np.median(self.diameter)))

    def close(self):
        if self.ds is not None:
            self.ds.close()
            self.ds = None


SEDIMENT_VARS = ("x", "z", "u", "w", "omega")


def open_sediment(path, case=None) -> SedimentFile:
    """Open and check a sediment file (docs/file_formats.md); refuse a foreign or wrong-case file."""
    ds = _open_netcdf(path, "sediment")
    try:
        attrs = {k: ds.getncattr(k) for k in ds.ncattrs()}
        if attrs.get("featureType") != "trajectory":
            raise AnalysisInputError(
                f"sediment file {path}: featureType={attrs.get('featureType')!r}, expected 'trajectory' "
                "(is it a sediment file? docs/file_formats.md)")
        for name in SEDIMENT_VARS:
            if name not in ds.variables:
                raise AnalysisInputError(f"sediment file {path}: missing variable {name!r}")
            if ds[name].dimensions != ("time", "particle"):
                raise AnalysisInputError(f"sediment file {path}: variable {name} has dimensions "
                                         f"{ds[name].dimensions}, expected ('time', 'particle')")
        for name in ("time", "diameter", "fixed"):
            if name not in ds.variables:
                raise AnalysisInputError(f"sediment file {path}: missing variable {name!r}")
        t = np.asarray(ds["time"][:], dtype=np.float64)
        if t.size < 1:
            raise AnalysisInputError(f"sediment file {path}: no snapshots")
        if t.size > 1 and not np.all(np.diff(t) > 0):
            raise AnalysisInputError(f"sediment file {path}: time is not strictly increasing")
        d = np.asarray(ds["diameter"][:], dtype=np.float64)
        if not np.all(np.isfinite(d)) or np.any(d <= 0):
            raise AnalysisInputError(f"sediment file {path}: diameter must be finite and > 0")
        if case is not None:
            _check_case_attrs(ds, path, case, "sediment")
        particle = (np.asarray(ds["particle"][:]) if "particle" in ds.variables
                    else np.arange(d.size))
        fixed = np.asarray(ds["fixed"][:], dtype=np.int8)
    except AnalysisInputError:
        ds.close()
        raise
    return SedimentFile(Path(path), t, particle, d, fixed, attrs, ds)


@dataclass
class FluidFile:
    """An opened, checked fluid-field file (frames are read on demand)."""
    path: Path
    summary: dict
    time: np.ndarray
    x: np.ndarray
    z: np.ndarray
    ds: object = field(repr=False, default=None)

    def frame(self, name, i):
        return np.asarray(np.ma.filled(self.ds[name][i], np.nan), dtype=np.float64)

    @property
    def has_cycle(self):
        return bool(self.summary["has_cycle"])

    def close(self):
        if self.ds is not None:
            self.ds.close()
            self.ds = None


def open_fluid(path, case=None) -> FluidFile:
    """Open a fluid-field file after ``field_contract.check_field_file`` and the case check."""
    import netCDF4
    try:
        summary = check_field_file(path)
        if case is not None:
            check_case_matches(summary, case, path=path)
    except FieldFileError as e:
        raise AnalysisInputError(str(e)) from None
    ds = netCDF4.Dataset(path)
    return FluidFile(Path(path), summary, np.asarray(ds["time"][:], np.float64),
                     np.asarray(ds["x"][:], np.float64), np.asarray(ds["z"][:], np.float64), ds)


def check_bed(path) -> dict:
    """Check a bed file (docs/file_formats.md); return its attributes."""
    ds = _open_netcdf(path, "bed")
    try:
        for name in ("x", "z", "diameter", "fixed"):
            if name not in ds.variables:
                raise AnalysisInputError(f"bed file {path}: missing variable {name!r} "
                                         "(is it a bed file? docs/file_formats.md)")
            if ds[name].dimensions != ("particle",):
                raise AnalysisInputError(f"bed file {path}: variable {name} has dimensions "
                                         f"{ds[name].dimensions}, expected ('particle',)")
        if "grain_diameter" not in ds.ncattrs():
            raise AnalysisInputError(f"bed file {path}: missing global attribute 'grain_diameter'")
        return {k: ds.getncattr(k) for k in ds.ncattrs()}
    finally:
        ds.close()


def provenance_of(path):
    try:
        return read_provenance(path)
    except Exception:  # provenance is a record, never a reason to fail
        return {"path": str(path)}


def write_rows_csv(rows, out, columns):
    """Rows (dicts) as a CSV with these columns, floats to 6 significant digits; written to
    ``out.part`` and renamed, so the path never holds half a table."""
    import csv
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".part")
    with tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    tmp.replace(out)
