"""Bed and sediment files (docs/file_formats.md): NetCDF-4, CF-style, written to ``<name>.part``
and renamed on success.

Units of the diagnostics (refining docs/file_formats.md):
* ``kinetic_energy(diag)`` [J]: Σ over free grains of ½ m v² + ½ I ω² with the grain's own
  (sphere) mass, averaged over the substeps of the diagnostic interval;
* ``max_overlap(diag)`` [m]: largest contact overlap in the interval (attribute ``grain_diameter``
  to make it relative);
* ``flux(diag, section, mode)`` [m2 s-1]: net grain volume per unit width crossing x = section_x,
  positive seaward, per second, averaged over the interval. A grain's volume per unit width is its
  volume over its out-of-plane width D (π D²/6 for a sphere);
* ``transport_rate(diag, mode)`` [m2 s-1]: Σ_i V_i u_i / (D (x1 − x0)), the bed-averaged volumetric
  transport rate per unit width by mode (used by the bed-load validation).
Transport modes: ``bed_load`` = in contact with a grain or wall; ``saltation`` = free flight with the
centre less than ``suspension_height`` D above the local bed surface; ``suspended`` = free flight
higher than that.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import netCDF4
import numpy as np

from field_contract import provenance_attrs

from .config import ConfigError
from .engine import MODE_NAMES

MODE_DEFINITION = ("bed_load: in contact with another grain or a wall; saltation: free flight, "
                   "centre less than suspension_height*D above the local bed surface; "
                   "suspended: free flight above that")


def _set_attrs(ds, attrs):
    for k, v in attrs.items():
        if isinstance(v, bool):
            v = int(v)
        if isinstance(v, (dict, list, tuple)):
            v = json.dumps(v, sort_keys=True)
        ds.setncattr(k, v)


def check_output_path(out, inputs=None, option="--out"):
    """Refuse an output path that could only fail or do harm after the compute (DESIGN §8):
    an existing directory, a parent that is not a directory or cannot be written in, or a path
    that is one of the inputs (``inputs`` maps an option name to its path). Creates nothing: the
    writers make a missing parent themselves; here only its nearest existing ancestor is probed."""
    import tempfile
    out = Path(out)
    if out.is_dir():
        raise ConfigError(f"{option} {out}: is an existing directory; allowed: a file path "
                          f"(e.g. {out / 'out.nc'})")
    for name, path in (inputs or {}).items():
        if path is None:
            continue
        path = Path(path)
        same = out.resolve() == path.resolve()
        if not same and out.exists() and path.exists():
            same = os.path.samefile(out, path)
        if same:
            raise ConfigError(f"{option} {out}: is the input {name} {path}; allowed: a path other "
                              f"than the inputs (the output would overwrite it)")
    anc = out.resolve().parent
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        raise ConfigError(f"{option} {out}: {anc} is not a directory; allowed: a path whose "
                          f"parent is (or can be made) a writable directory")
    try:
        with tempfile.TemporaryFile(dir=anc, prefix=f".{out.name}.", suffix=".probe"):
            pass
    except OSError as e:
        what = "its parent" if anc == out.resolve().parent else f"its parent's ancestor {anc}"
        raise ConfigError(f"{option} {out}: cannot create a file in {what} ({e.strerror or e}); "
                          f"allowed: a path in a writable directory") from None


def write_bed(path, x, z, diameter, fixed, attrs, config):
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        with netCDF4.Dataset(tmp, "w", format="NETCDF4") as ds:
            ds.createDimension("particle", len(x))
            for name, data, units, ln in (
                    ("x", x, "m", "grain centre, distance from the breakwater face"),
                    ("z", z, "m", "grain centre, height above the initial bed surface"),
                    ("diameter", diameter, "m", "model grain diameter")):
                v = ds.createVariable(name, "f8", ("particle",))
                v.units, v.long_name = units, ln
                v[:] = data
            v = ds.createVariable("fixed", "i1", ("particle",))
            v.long_name = "1 = grain of the fixed rough bottom, 0 = free grain"
            v[:] = np.asarray(fixed, np.int8)
            _set_attrs(ds, provenance_attrs("sediment_stage.bed", config))
            _set_attrs(ds, attrs)
        os.replace(tmp, path)
    except BaseException:
        if tmp.exists():
            tmp.unlink()
        raise


def read_bed(path, grain_diameter=None):
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"bed file {path}: does not exist")
    try:
        ds = netCDF4.Dataset(path)
    except OSError as e:
        raise ConfigError(f"bed file {path}: not a NetCDF-4 file ({e})") from None
    with ds:
        need = ("grain_diameter", "bed_x0", "bed_x1", "bed_surface_z", "z_bottom", "far_end")
        miss = [k for k in need if k not in ds.ncattrs()]
        if miss or any(v not in ds.variables for v in ("x", "z", "diameter", "fixed")):
            raise ConfigError(f"bed file {path}: missing attributes {miss} or variables "
                              f"(is it a bed file from `python -m sediment_stage bed`?)")
        attrs = {k: ds.getncattr(k) for k in ds.ncattrs()}
        out = {k: np.asarray(ds[k][:]) for k in ("x", "z", "diameter", "fixed")}
    if grain_diameter is not None:
        d = float(attrs["grain_diameter"])
        if abs(d - grain_diameter) > 1e-9 * grain_diameter:
            raise ConfigError(
                f"bed file {path}: made for grain_diameter = {d} m, but the configuration has "
                f"grain.diameter = {grain_diameter} m (prepare a bed for this grain size)")
    out["attrs"] = attrs
    return out


class SedimentWriter:
    """Incremental CF-trajectory writer; ``resume=True`` reopens the ``.part`` file."""

    def __init__(self, path, n_particle, diameter, fixed, sections, attrs, resume=False):
        self.path = Path(path)
        self.tmp = self.path.with_name(self.path.name + ".part")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if resume:
            self.ds = netCDF4.Dataset(self.tmp, "a")
            return
        if self.tmp.exists():
            self.tmp.unlink()
        ds = netCDF4.Dataset(self.tmp, "w", format="NETCDF4")
        self.ds = ds
        ds.createDimension("time", None)
        ds.createDimension("particle", n_particle)
        ds.createDimension("diag", None)
        ds.createDimension("section", len(sections))
        ds.createDimension("mode", len(MODE_NAMES))
        v = ds.createVariable("time", "f8", ("time",))
        v.units, v.standard_name, v.long_name = "s", "time", "time since wavemaker start"
        v = ds.createVariable("particle", "i4", ("particle",))
        v.cf_role, v.long_name = "trajectory_id", "grain id"
        v[:] = np.arange(n_particle)
        chunks = (1, n_particle)
        for name, units, ln in (("x", "m", "grain centre, distance from the breakwater face"),
                                ("z", "m", "grain centre, height above the initial bed"),
                                ("u", "m s-1", "grain horizontal velocity"),
                                ("w", "m s-1", "grain vertical velocity"),
                                ("omega", "rad s-1",
                                 "grain angular velocity, counter-clockwise in (x, z) positive")):
            v = ds.createVariable(name, "f4", ("time", "particle"), chunksizes=chunks,
                                  zlib=True, complevel=1)
            v.units, v.long_name = units, ln
        v = ds.createVariable("diameter", "f8", ("particle",))
        v.units, v.long_name = "m", "model grain diameter"
        v[:] = diameter
        v = ds.createVariable("fixed", "i1", ("particle",))
        v.long_name = "1 = grain of the fixed rough bottom"
        v[:] = np.asarray(fixed, np.int8)
        v = ds.createVariable("diag_time", "f8", ("diag",))
        v.units, v.long_name = "s", "end of the diagnostic interval"
        v = ds.createVariable("kinetic_energy", "f8", ("diag",))
        v.units = "J"
        v.long_name = "kinetic energy of the free grains (sphere masses), mean over the interval"
        v = ds.createVariable("max_overlap", "f8", ("diag",))
        v.units, v.long_name = "m", "largest contact overlap in the interval"
        v.grain_diameter = float(np.max(diameter))
        v = ds.createVariable("section_x", "f8", ("section",))
        v.units, v.long_name = "m", "x of the vertical flux sections"
        v[:] = np.asarray(sections, dtype=np.float64)
        v = ds.createVariable("flux", "f8", ("diag", "section", "mode"))
        v.units = "m2 s-1"
        v.long_name = "net volumetric grain flux per unit width through the section, seaward positive"
        v = ds.createVariable("frozen_grains", "i4", ("diag",))
        v.long_name = ("grains frozen by the freeze shortcut at the end of the interval "
                       "(0 when the shortcut is off)")
        v = ds.createVariable("transport_rate", "f8", ("diag", "mode"))
        v.units = "m2 s-1"
        v.long_name = "bed-averaged volumetric transport rate per unit width"
        attrs = dict(attrs)
        attrs.update(featureType="trajectory", mode_names=",".join(MODE_NAMES),
                     mode_definition=MODE_DEFINITION)
        _set_attrs(ds, attrs)

    def snapshot(self, k, t, s):
        ds = self.ds
        ds["time"][k] = t
        ds["x"][k] = s.x.astype(np.float32)
        ds["z"][k] = s.z.astype(np.float32)
        ds["u"][k] = s.vx.astype(np.float32)
        ds["w"][k] = s.vz.astype(np.float32)
        ds["omega"][k] = s.om.astype(np.float32)

    def diagnostics(self, k, t, s, bed_length):
        ds = self.ds
        n = max(s.diag_steps, 1)
        dur = n * s.dt
        ds["diag_time"][k] = t
        ds["kinetic_energy"][k] = float(np.sum(s.ke_acc[s.free0 != 0])) / n
        if "frozen_grains" in ds.variables:      # absent in a .part from an older version
            ds["frozen_grains"][k] = int(s.frozen.sum())
        ds["max_overlap"][k] = float(np.max(s.maxov)) if s.n else 0.0
        if s.sections.size:
            ds["flux"][k] = np.sum(s.flux_acc, axis=0) / dur
        ds["transport_rate"][k] = np.sum(s.rate_acc, axis=0) / n / bed_length

    def set_attrs(self, attrs):
        _set_attrs(self.ds, attrs)

    def sync(self):
        self.ds.sync()

    def close(self):
        self.ds.close()
        os.replace(self.tmp, self.path)

    def abort(self, keep=False):
        try:
            self.ds.close()
        except Exception:
            pass
        if not keep and self.tmp.exists():
            self.tmp.unlink()
