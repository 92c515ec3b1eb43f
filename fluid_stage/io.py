"""Particle snapshot files: NetCDF-4, CF trajectory layout ``(time, particle)``, atomic.

Variables: ``time(time)`` [s]; per snapshot ``x, z`` [m], ``u, w`` [m s-1], ``rho`` [kg m-3],
``p`` [Pa] with dimensions ``(time, particle)`` (float32, particles in their original order);
per particle ``kind(particle)`` (0 fluid, 1 fixed boundary, 2 moving boundary) and
``particle(particle)`` ids. Global attributes: the scene's realised geometry and solver
constants, ``featureType = "trajectory"`` and provenance (``field_contract.provenance_attrs``).

The file is written to ``<out>.part`` and renamed on :meth:`ParticleWriter.close`; an exception
inside the ``with`` block deletes the partial file (nothing that looks complete is left).
"""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

from field_contract import AtomicNetCDF, provenance_attrs

SNAPSHOT_VARS = (
    ("x", "m", "horizontal position", "projection_x_coordinate"),
    ("z", "m", "height above the tank bottom", "height"),
    ("u", "m s-1", "horizontal velocity", "x_velocity"),
    ("w", "m s-1", "vertical velocity", "upward_velocity"),
    ("rho", "kg m-3", "SPH density", None),
    ("p", "Pa", "pressure (Tait equation of state, Eq. 10)", None),
)


def check_out_path(out, error: type[Exception], flag: str = "--out") -> Path:
    """Refuse, before any work, an output path that cannot be written: an existing directory,
    a path under a file, or a directory that cannot be written (checked by creating and at once
    removing a temporary file in the nearest existing directory, so that it holds for root and
    read-only or special file systems too). Raises ``error`` naming ``flag`` and the path."""
    out = Path(out)
    name = f"{flag} = {str(out)!r}"
    if out.is_dir():
        raise error(f"{name}: is a directory; allowed a file path")
    probe = out.parent
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir():
        raise error(f"{name}: {str(probe)!r} is not a directory; allowed a file path in a "
                    f"writable directory")
    try:
        fd, tmp = tempfile.mkstemp(prefix=".write_probe_", dir=probe)
    except OSError as e:
        raise error(f"{name}: cannot write in {str(probe)!r} ({e.strerror}); allowed a file path "
                    f"in a writable directory") from None
    os.close(fd)
    os.unlink(tmp)
    return out


def refuse_same_file(out, inputs: dict, error: type[Exception], flag: str = "--out"):
    """Raise ``error`` when ``out`` is (resolves to, or is a hard link of) one of ``inputs``
    ({flag: path}): writing it would overwrite that input."""
    out = Path(out)
    for in_flag, src in inputs.items():
        src = Path(src)
        try:
            same = os.path.samefile(src, out)
        except OSError:                   # one of them does not exist (yet)
            same = src.resolve() == out.resolve()
        if same:
            raise error(f"{flag} = {str(out)!r}: the same file as {in_flag} = {str(src)!r}; "
                        f"allowed an output path other than the input (it would be overwritten)")


class ParticleWriter(AtomicNetCDF):
    def __init__(self, path, pid, kind, config: dict, attrs: dict):
        order = np.argsort(pid)
        n = pid.size
        ds = self._open(path)
        ds.createDimension("time", None)
        ds.createDimension("particle", n)
        v = ds.createVariable("time", "f8", ("time",))
        v.units, v.standard_name, v.long_name, v.axis = "s", "time", "simulated time", "T"
        v = ds.createVariable("particle", "i4", ("particle",))
        v.long_name, v.cf_role = "particle id (initial order)", "trajectory_id"
        v[:] = np.asarray(pid)[order]
        v = ds.createVariable("kind", "i1", ("particle",))
        v.long_name = "particle kind"
        v.flag_values = np.array([0, 1, 2], dtype=np.int8)
        v.flag_meanings = "fluid fixed_boundary moving_boundary"
        v[:] = np.asarray(kind)[order]
        for name, units, long_name, std in SNAPSHOT_VARS:
            var = ds.createVariable(name, "f4", ("time", "particle"), zlib=True, complevel=1,
                                    chunksizes=(1, n))
            var.units, var.long_name = units, long_name
            if std:
                var.standard_name = std
        all_attrs = dict(provenance_attrs("fluid_stage", config))
        all_attrs.update(featureType="trajectory", source="wcsph")
        all_attrs.update(attrs)
        for k, val in all_attrs.items():
            if isinstance(val, (dict, list, tuple)):
                val = json.dumps(val, sort_keys=True)
            if isinstance(val, bool):
                val = int(val)
            ds.setncattr(k, val)
        self.n = 0

    def append(self, t, state: dict):
        """Append one snapshot; ``state`` from :meth:`Simulation.state` (id order)."""
        i = self.n
        self.ds["time"][i] = t
        for name, *_ in SNAPSHOT_VARS:
            self.ds[name][i, :] = np.asarray(state[name], dtype=np.float32)
        self.n += 1
        if self.n % 10 == 0:
            self.ds.sync()

    def set_attrs(self, **attrs):
        for k, val in attrs.items():
            if isinstance(val, (dict, list, tuple)):
                val = json.dumps(val, sort_keys=True)
            self.ds.setncattr(k, val)



def read_snapshots(path):
    """All snapshots of a particle file as a dict of numpy arrays plus ``attrs``."""
    import netCDF4

    with netCDF4.Dataset(path) as ds:
        out = {name: np.asarray(ds[name][:]) for name in ("time", "particle", "kind")}
        for name, *_ in SNAPSHOT_VARS:
            out[name] = np.asarray(ds[name][:], dtype=np.float64)
        out["attrs"] = {k: ds.getncattr(k) for k in ds.ncattrs()}
    return out
