"""The fluid-field file contract between the fluid and the sediment stage (DESIGN.md §4).

This is the one module the stages share. The fluid stage (WCSPH or the analytic source) writes
through :class:`FieldWriter`; the sediment stage and the analysis read files that pass
:func:`check_field_file`.

Layout (NetCDF-4, CF-style, written incrementally along an unlimited ``time``):

* coordinates ``time(time)`` [s], ``z(z)`` [m, above the initial bed], ``x(x)`` [m, from the wall,
  seaward], ``gauge_x(gauge)`` [m];
* ``u(time, z, x)``, ``w(time, z, x)`` [m s-1], ``fluid_fraction(time, z, x)`` in [0, 1];
* ``eta(time, gauge)`` [m] free-surface elevation above still water level;
* optional ``u_cycle(phase, z, x)``, ``w_cycle(phase, z, x)``, ``fluid_fraction_cycle`` with
  ``phase(phase)`` in [0, 1): the wave cycle averaged over the converged periods;
* global attributes: ``wave_T, wave_H, wave_h, wave_L, wave_k`` (SI), ``dp, h_sph, c0``,
  ``solver_options`` (JSON), ``paddle_x``, ``spinup_periods``, ``converged_t0``,
  ``converged_t1`` (the time window whose periods are usable for cycling), ``source``
  (``"wcsph"`` or ``"analytic"``), ``case``, plus provenance (see :func:`provenance_attrs`).

Frames are chunked ``(1, nz, nx)``. The writer works on ``<out>.part`` and renames on
:meth:`FieldWriter.close`; an exception inside the ``with`` block deletes the partial file, so a
killed run never leaves a file that looks complete.
"""
from __future__ import annotations

import datetime as _dt
import json
import os
import subprocess
from pathlib import Path

import numpy as np

CONTRACT_VERSION = "1.0"

REQUIRED_CASE_ATTRS = ("wave_T", "wave_H", "wave_h", "wave_L", "wave_k")
REQUIRED_ATTRS = REQUIRED_CASE_ATTRS + (
    "dp", "h_sph", "c0", "solver_options", "paddle_x", "spinup_periods",
    "converged_t0", "converged_t1", "source", "case", "contract_version",
    "software_version", "git_commit", "config_json", "created",
)
FIELD_VARS = ("u", "w", "fluid_fraction")
CYCLE_VARS = ("u_cycle", "w_cycle")
# the units the checker requires, spelt as FieldWriter writes them (the cycle's where present)
UNITS = {"time": "s", "x": "m", "z": "m", "u": "m s-1", "w": "m s-1", "fluid_fraction": "1",
         "u_cycle": "m s-1", "w_cycle": "m s-1"}
SOURCES = ("wcsph", "analytic")


class FieldFileError(ValueError):
    """A file does not satisfy the fluid-field contract; the message says what and where."""


# --------------------------------------------------------------------------------------------
# provenance (DESIGN §3)
# --------------------------------------------------------------------------------------------
def git_commit() -> str:
    """Commit of the source tree this package was imported from ('unknown' outside git)."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                             text=True, timeout=5)
        commit = out.stdout.strip() if out.returncode == 0 else "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=here, capture_output=True, text=True, timeout=5)
        if commit != "unknown" and dirty.stdout.strip():
            commit += "-dirty"
        return commit
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def software_version() -> str:
    try:
        from importlib.metadata import version
        return version("breakwater-scour")
    except Exception:  # not installed (running from a source tree)
        return "0+unknown"


def environment() -> dict:
    """What else decides a file's bits besides the code and the config: the Python, numpy, numba
    and llvmlite versions and the host CPU numba compiles for (llvmlite's name, e.g. ``znver4``).

    The solvers compile with ``fastmath`` reassociation (``fluid_stage._jit``), so the vector
    width of the host CPU and the LLVM build can change the order of floating-point sums, and a
    chaotic SPH flow amplifies last-bit differences over 10^5 steps. The same code and config gave
    the same bits in three sessions and another realisation in a fourth, whose environment was
    not recorded (docs/results.md § Reproducibility across machines)."""
    import platform

    import llvmlite
    import llvmlite.binding as llvm
    import numba
    env = {"python": platform.python_version(), "machine": platform.machine(),
           "numpy": np.__version__, "numba": numba.__version__,
           "llvmlite": llvmlite.__version__, "host_cpu": llvm.get_host_cpu_name()}
    env.update(codegen_target())
    targets, have = _numpy_simd()
    env["numpy_simd"] = ",".join(t for t in targets if have.get(t))
    return env


def codegen_target() -> dict:
    """The target numba's LLVM compiles the solvers for, which is what decides the bits (not the
    host as such): ``codegen_cpu`` (``NUMBA_CPU_NAME`` or the host's name) and ``codegen_features``
    (the enabled ``+`` features passed to LLVM: ``NUMBA_CPU_FEATURES`` if set, else the host's;
    an empty string means the named CPU's own default set).

    Setting both variables to a target every host can run (e.g. ``NUMBA_CPU_NAME=x86-64-v3
    NUMBA_CPU_FEATURES=""``: AVX2 and FMA, no AVX-512) makes numba emit the same instructions on
    an AVX2 and an AVX-512 host; ``codegen_pinned`` records that a target was named."""
    import llvmlite.binding as llvm
    from numba.core import config as nb_config
    feats = (nb_config.CPU_FEATURES if nb_config.CPU_FEATURES is not None
             else llvm.get_host_cpu_features().flatten())
    enabled = ",".join(f for f in feats.split(",") if f.startswith("+"))
    return {"codegen_cpu": nb_config.CPU_NAME or llvm.get_host_cpu_name(),
            "codegen_features": enabled,
            "codegen_pinned": nb_config.CPU_NAME is not None or nb_config.CPU_FEATURES is not None}


# The x86-64 micro-architecture levels (x86-64 psABI) a run may pin numba's target to, with the
# LLVM features each needs of the host: a pinned level compiles the same instructions on every
# host that has them, e.g. x86-64-v3 (AVX2 + FMA) on an AVX2 and on an AVX-512 machine.
CODEGEN_LEVELS = {
    "x86-64-v2": ("cx16", "sahf", "popcnt", "sse3", "sse4.1", "sse4.2", "ssse3"),
}
CODEGEN_LEVELS["x86-64-v3"] = CODEGEN_LEVELS["x86-64-v2"] + (
    "avx", "avx2", "bmi", "bmi2", "f16c", "fma", "lzcnt", "movbe", "xsave")
CODEGEN_LEVELS["x86-64-v4"] = CODEGEN_LEVELS["x86-64-v3"] + (
    "avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl")


def codegen_pin_env(level: str | None, host_features: str | None = None,
                    machine: str | None = None) -> dict:
    """The environment that pins numba's compile target to ``level`` (workflow key
    ``codegen_cpu``): ``NUMBA_CPU_NAME=<level>`` and an empty ``NUMBA_CPU_FEATURES`` (the level's
    own feature set, not the host's), and numpy's SIMD dispatch above the level switched off
    (``NPY_DISABLE_CPU_FEATURES``, :func:`numpy_dispatch_above`); ``{}`` for ``None`` (compile
    for the host).

    Refuses, before any job runs, a level that is not one of :data:`CODEGEN_LEVELS` or that this
    host cannot execute (naming the missing features). ``host_features`` is LLVM's feature string
    (``+avx2,-avx512f,...``) and ``machine`` ``platform.machine()``; both default to this host's."""
    if level is None:
        return {}
    allowed = ", ".join(sorted(CODEGEN_LEVELS)) + " or null (the host's own CPU)"
    if level not in CODEGEN_LEVELS:
        raise ValueError(f"config key codegen_cpu: {level!r} is not a pinnable target; allowed: {allowed}")
    if machine is None:
        import platform
        machine = platform.machine()
    if machine not in ("x86_64", "AMD64"):
        raise ValueError(f"config key codegen_cpu: {level!r} is an x86-64 level and this host is "
                         f"{machine}; allowed here: null (the host's own CPU)")
    if host_features is None:
        import llvmlite.binding as llvm
        host_features = llvm.get_host_cpu_features().flatten()
    have = {f[1:] for f in host_features.split(",") if f.startswith("+")}
    missing = [f for f in CODEGEN_LEVELS[level] if f not in have]
    if missing:
        ok = [lv for lv in sorted(CODEGEN_LEVELS) if all(f in have for f in CODEGEN_LEVELS[lv])]
        raise ValueError(f"config key codegen_cpu: {level!r} needs CPU features this host lacks "
                         f"({', '.join(missing)}); allowed on this host: "
                         f"{', '.join(ok) or 'none of the levels'} or null")
    return {"NUMBA_CPU_NAME": level, "NUMBA_CPU_FEATURES": "",
            "NPY_DISABLE_CPU_FEATURES": " ".join(numpy_dispatch_above(level))}


# numpy's runtime-dispatched SIMD kernels (np.exp, np.sin, sorts, ...) pick the widest the host
# has, e.g. AVX-512 ones on znver4, which round differently in the last bit: a pinned level also
# switches those above it off (NPY_DISABLE_CPU_FEATURES). numpy 2 names its targets by level,
# numpy 1 by extension; the AVX-512 groups past x86-64-v4's baseline count as above every level.
_NUMPY_TARGET_LEVEL = {"X86_V2": 2, "X86_V3": 3, "X86_V4": 4,
                       "SSE3": 2, "SSSE3": 2, "SSE41": 2, "POPCNT": 2, "SSE42": 2,
                       "AVX": 3, "F16C": 3, "FMA3": 3, "AVX2": 3,
                       "AVX512F": 4, "AVX512CD": 4, "AVX512_SKX": 4}


def _numpy_simd():
    """(numpy's dispatch targets, the host features numpy sees); empty where a numpy build does
    not expose them (a private module: the record and the pin then leave numpy's part out rather
    than stopping every stage)."""
    try:
        from numpy._core import _multiarray_umath as mu
    except ImportError:                       # numpy 1
        try:
            from numpy.core import _multiarray_umath as mu
        except ImportError:
            return [], {}
    return list(getattr(mu, "__cpu_dispatch__", [])), dict(getattr(mu, "__cpu_features__", {}))


def numpy_dispatch_above(level: str) -> list:
    """numpy's dispatch targets that need more than x86-64 ``level`` (disabled under a pin)."""
    lv = int(level.rsplit("v", 1)[1])
    return [t for t in _numpy_simd()[0] if _NUMPY_TARGET_LEVEL.get(t, 5) > lv]


def provenance_attrs(stage: str, config: dict, inputs: dict | None = None) -> dict:
    """Global attributes every output file carries: version, commit, config, time, inputs, and
    the environment that compiled the solver (:func:`environment`, JSON in ``environment_json``).

    ``inputs`` maps a role ("fluid", "bed") to the provenance dict of that input file
    (see :func:`read_provenance`).
    """
    attrs = {
        "stage": stage,
        "software_version": software_version(),
        "git_commit": git_commit(),
        "config_json": json.dumps(config, sort_keys=True, default=_json_default),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "environment_json": json.dumps(environment(), sort_keys=True),
        "Conventions": "CF-1.8",
    }
    if inputs:
        attrs["inputs_provenance"] = json.dumps(inputs, sort_keys=True, default=_json_default)
    return attrs


def read_provenance(path) -> dict:
    """The provenance attributes of an existing NetCDF file, for a downstream file's record.

    Besides the attributes the writing stage set, this carries the record of every step that
    rewrote the file in place afterwards (``<step>_provenance``: the streaming closure, a field
    swap, a harmonic filter). Those steps copy the file they start from, attributes and all, so
    without their records a closed field would read exactly like its raw field, or like the same
    raw field closed with other parameters: a DEM checkpoint or extension base made on one would
    be resumed on the other (sediment_stage.run._inputs_hash).
    """
    import netCDF4
    with netCDF4.Dataset(path) as ds:
        keys = ("stage", "software_version", "git_commit", "config_json", "created",
                "environment_json", "inputs_provenance", "case", "source")
        names = ds.ncattrs()
        out = {k: ds.getncattr(k) for k in keys if k in names}
        out.update({k: ds.getncattr(k) for k in sorted(names)
                    if k.endswith("_provenance") and k not in out})
    out["path"] = str(path)
    return out


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


# --------------------------------------------------------------------------------------------
# writer
# --------------------------------------------------------------------------------------------
class AtomicNetCDF:
    """A NetCDF-4 file written as ``<path>.part`` and renamed onto ``path`` only on :meth:`close`.

    Subclasses open ``self.ds`` on ``self.tmp`` (see :meth:`_open`). Leaving a ``with`` block by an
    exception calls :meth:`abort`, which deletes the partial file: a failed or killed run never
    leaves a file that looks complete (DESIGN §4, §8).
    """

    def _open(self, path):
        import netCDF4
        self.path = Path(path)
        self.tmp = self.path.with_name(self.path.name + ".part")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.tmp.exists():
            self.tmp.unlink()
        self.ds = netCDF4.Dataset(self.tmp, "w", format="NETCDF4")
        return self.ds

    def close(self):
        """Finish: close and rename the temporary file onto the output path."""
        self.ds.close()
        os.replace(self.tmp, self.path)

    def abort(self):
        try:
            self.ds.close()
        except Exception:
            pass
        if self.tmp.exists():
            self.tmp.unlink()

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.close()
        else:
            self.abort()
        return False


class FieldWriter(AtomicNetCDF):
    """Incremental, atomic writer of a fluid-field file.

    >>> with FieldWriter(out, x, z, gauge_x, attrs) as fw:     # doctest: +SKIP
    ...     fw.append(t, u, w, frac, eta)
    ...     fw.write_cycle(phase, u_cycle, w_cycle, frac_cycle)
    """

    def __init__(self, path, x, z, gauge_x, attrs: dict):
        missing = [k for k in REQUIRED_ATTRS if k not in attrs and k != "contract_version"]
        if missing:
            raise FieldFileError(f"FieldWriter: missing global attributes {missing}")
        x = np.asarray(x, dtype=np.float64)
        z = np.asarray(z, dtype=np.float64)
        gauge_x = np.asarray(gauge_x, dtype=np.float64)
        self.nx, self.nz = x.size, z.size
        ds = self._open(path)
        ds.createDimension("time", None)
        ds.createDimension("z", self.nz)
        ds.createDimension("x", self.nx)
        ds.createDimension("gauge", gauge_x.size)
        v = ds.createVariable("time", "f8", ("time",))
        v.units, v.long_name, v.standard_name, v.axis = "s", "time since wavemaker start", "time", "T"
        v = ds.createVariable("x", "f8", ("x",))
        v.units, v.long_name, v.axis = "m", "horizontal distance from the breakwater face, seaward", "X"
        v[:] = x
        v = ds.createVariable("z", "f8", ("z",))
        v.units, v.long_name, v.axis, v.positive = "m", "height above the initial bed", "Z", "up"
        v[:] = z
        v = ds.createVariable("gauge_x", "f8", ("gauge",))
        v.units, v.long_name = "m", "wave gauge position"
        v[:] = gauge_x
        chunks = (1, self.nz, self.nx)
        for name, long_name, units in (
                ("u", "horizontal fluid velocity (Shepard-normalised SPH interpolation)", "m s-1"),
                ("w", "vertical fluid velocity (Shepard-normalised SPH interpolation)", "m s-1"),
                ("fluid_fraction", "kernel sum of fluid particles (1 in water, 0 in air/wall)", "1")):
            var = ds.createVariable(name, "f4", ("time", "z", "x"), chunksizes=chunks,
                                    zlib=True, complevel=1)
            var.units, var.long_name = units, long_name
        var = ds.createVariable("eta", "f4", ("time", "gauge"))
        var.units, var.long_name = "m", "free-surface elevation above still water level"
        attrs = dict(attrs)
        attrs["contract_version"] = CONTRACT_VERSION
        for k, val in attrs.items():
            if isinstance(val, (dict, list, tuple)) and not (
                    isinstance(val, (list, tuple)) and all(isinstance(e, (int, float)) for e in val)):
                val = json.dumps(val, sort_keys=True, default=_json_default)
            if isinstance(val, bool):
                val = int(val)
            ds.setncattr(k, val)
        self.n = 0

    def append(self, t, u, w, fluid_fraction, eta=None):
        """Append one frame; ``u, w, fluid_fraction`` have shape (nz, nx)."""
        ds = self.ds
        i = self.n
        ds["time"][i] = t
        ds["u"][i] = np.asarray(u, dtype=np.float32)
        ds["w"][i] = np.asarray(w, dtype=np.float32)
        ds["fluid_fraction"][i] = np.asarray(fluid_fraction, dtype=np.float32)
        if eta is not None and ds.dimensions["gauge"].size:
            ds["eta"][i] = np.asarray(eta, dtype=np.float32)
        self.n += 1
        if self.n % 20 == 0:
            ds.sync()

    def write_cycle(self, phase, u_cycle, w_cycle, fluid_fraction_cycle=None):
        """Phase-averaged wave cycle, ``phase`` in [0, 1) of one period from ``converged_t0``."""
        ds = self.ds
        phase = np.asarray(phase, dtype=np.float64)
        ds.createDimension("phase", phase.size)
        v = ds.createVariable("phase", "f8", ("phase",))
        v.units, v.long_name = "1", "wave phase (t - converged_t0)/T modulo 1"
        v[:] = phase
        chunks = (1, self.nz, self.nx)
        pairs = [("u_cycle", u_cycle), ("w_cycle", w_cycle)]
        if fluid_fraction_cycle is not None:
            pairs.append(("fluid_fraction_cycle", fluid_fraction_cycle))
        for name, arr in pairs:
            var = ds.createVariable(name, "f4", ("phase", "z", "x"), chunksizes=chunks,
                                    zlib=True, complevel=1)
            var.units = "1" if name.startswith("fluid") else "m s-1"
            var.long_name = f"{name[:-6]} averaged by phase over the converged periods"
            var[:] = np.asarray(arr, dtype=np.float32)

    def set_attrs(self, **attrs):
        for k, val in attrs.items():
            self.ds.setncattr(k, val)


# --------------------------------------------------------------------------------------------
# checker
# --------------------------------------------------------------------------------------------
def check_field_file(path, require_cycle: bool = False) -> dict:
    """Check a file against the contract; return a summary dict, or raise FieldFileError.

    The summary holds the case attributes, grid extent and spacing, the time range and frame
    interval, and whether a cycle is present. Every failure names the file and what is wrong.
    """
    import netCDF4
    path = Path(path)
    if not path.exists():
        raise FieldFileError(f"fluid field file {path}: does not exist")
    try:
        ds = netCDF4.Dataset(path)
    except OSError as e:
        raise FieldFileError(f"fluid field file {path}: not a NetCDF-4 file ({e})") from None
    try:
        def fail(msg):
            raise FieldFileError(f"fluid field file {path}: {msg}")

        attrs = set(ds.ncattrs())
        missing = [k for k in REQUIRED_ATTRS if k not in attrs]
        if missing:
            fail(f"missing global attributes {missing} (is it a fluid-field file?)")
        if ds.getncattr("source") not in SOURCES:
            fail(f"attribute source={ds.getncattr('source')!r}, allowed {SOURCES}")
        for name in ("time", "x", "z", "gauge_x") + FIELD_VARS + ("eta",):
            if name not in ds.variables:
                fail(f"missing variable {name!r}")
        for name in FIELD_VARS:
            dims = ds[name].dimensions
            if dims != ("time", "z", "x"):
                fail(f"variable {name} has dimensions {dims}, expected ('time', 'z', 'x')")
        if not ds.dimensions["time"].isunlimited():
            fail("dimension time is not unlimited")
        t = ds["time"][:].filled(np.nan) if np.ma.isMaskedArray(ds["time"][:]) else ds["time"][:]
        x = np.asarray(ds["x"][:])
        z = np.asarray(ds["z"][:])
        if t.size < 2:
            fail(f"only {t.size} time frame(s); at least 2 needed")
        for nm, arr in (("time", t), ("x", x), ("z", z)):
            if not np.all(np.isfinite(arr)):
                fail(f"coordinate {nm} has non-finite values")
            if arr.size > 1 and not np.all(np.diff(arr) > 0):
                fail(f"coordinate {nm} is not strictly increasing")
        for nm, arr in (("x", x), ("z", z)):
            if arr.size < 2:
                fail(f"coordinate {nm} has {arr.size} points; at least 2 needed")
            d = np.diff(arr)
            if np.max(np.abs(d - d.mean())) > 1e-6 * max(abs(d.mean()), 1e-12) + 1e-9:
                fail(f"coordinate {nm} is not a regular grid")
        for name, want in UNITS.items():
            if name not in ds.variables:
                continue                 # a missing required variable was refused above
            what = "coordinate" if name in ("time", "x", "z") else "variable"
            units = getattr(ds[name], "units", None)
            if units is None:
                fail(f"{what} {name} has no units attribute; allowed: units = {want!r}")
            if units != want:
                fail(f"{what} {name} has units {units!r}; allowed: {want!r}")
        # sample frames: first, middle, last (whole frames are read by the sediment stage)
        for i in sorted({0, t.size // 2, t.size - 1}):
            for name in FIELD_VARS:
                a = np.ma.filled(ds[name][i], np.nan)
                if not np.all(np.isfinite(a)):
                    fail(f"variable {name} frame {i} (t={t[i]:.4g} s) has non-finite values")
            ff = np.ma.filled(ds["fluid_fraction"][i], np.nan)
            if ff.min() < -1e-6 or ff.max() > 1 + 1e-6:
                fail(f"fluid_fraction frame {i} outside [0, 1]: [{ff.min()}, {ff.max()}]")
        has_cycle = all(n in ds.variables for n in CYCLE_VARS)
        if require_cycle and not has_cycle:
            fail("no u_cycle/w_cycle (the phase-averaged cycle) but the configuration loops the cycle")
        if has_cycle:
            if "phase" not in ds.variables:
                fail("u_cycle present but no phase coordinate")
            ph = np.asarray(ds["phase"][:])
            if ph.size < 2 or ph.min() < 0 or ph.max() >= 1 or np.any(np.diff(ph) <= 0):
                fail("phase must be strictly increasing in [0, 1)")
            for name in CYCLE_VARS:
                if ds[name].dimensions != ("phase", "z", "x"):
                    fail(f"variable {name} has dimensions {ds[name].dimensions}")
                a = np.ma.filled(ds[name][:], np.nan)
                if not np.all(np.isfinite(a)):
                    fail(f"variable {name} has non-finite values")
        summary = {k: ds.getncattr(k) for k in REQUIRED_ATTRS}
        for k in REQUIRED_CASE_ATTRS + ("dp", "h_sph", "c0", "paddle_x", "spinup_periods",
                                        "converged_t0", "converged_t1"):
            summary[k] = float(summary[k])
        T = summary["wave_T"]
        dt_frame = float(np.median(np.diff(t)))
        summary.update(
            path=str(path), n_frames=int(t.size), t0=float(t[0]), t1=float(t[-1]),
            dt_frame=dt_frame, x0=float(x[0]), x1=float(x[-1]), dx=float(x[1] - x[0]),
            z0=float(z[0]), z1=float(z[-1]), dz=float(z[1] - z[0]), nx=int(x.size),
            nz=int(z.size), has_cycle=bool(has_cycle),
            n_phase=int(ds.dimensions["phase"].size) if has_cycle else 0,
        )
        if dt_frame > T / 10 + 1e-12:
            fail(f"frame interval {dt_frame:.4g} s is coarser than T/10 = {T / 10:.4g} s")
        return summary
    finally:
        ds.close()


def check_case_matches(summary: dict, case: dict, rtol: float = 1e-6, path="") -> None:
    """Refuse a field file made for another wave case (T, H, h)."""
    for key in ("T", "H", "h"):
        if key in case:
            a, b = float(summary[f"wave_{key}"]), float(case[key])
            if abs(a - b) > rtol * max(abs(b), 1e-12):
                raise FieldFileError(
                    f"fluid field file {path or summary.get('path')}: made for wave_{key}={a}, "
                    f"but the configuration asks for {key}={b} (a file of a different case)")
