"""Synthetic input files with known answers, for the tests and for a demo of the analysis.

* :func:`write_fluid_file` — a fluid-field file (through ``field_contract.FieldWriter``) holding the
  linear standing wave of a case (REFERENCE §1) plus a prescribed steady current, e.g.
  Longuet-Higgins streaming (S1) times a factor; the free surface sets ``fluid_fraction``; the
  lowest row is given a truncated kernel sum (0.5) as an SPH file would have at the bed.
* :func:`lattice_bed` — a hexagonal packing of discs whose top follows a prescribed surface
  z_b(x): every lattice column is shifted so that its top grain touches the surface.
* :func:`write_sediment_file` / :func:`write_bed_file` — the layouts of docs/file_formats.md.

Nothing here is used by the analysis itself.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from field_contract import FieldWriter, provenance_attrs

from . import wave_theory


def fluid_attrs(case, name="synthetic", source="analytic", converged=(None, None), **extra):
    k = wave_theory.wavenumber(case["T"], case["h"])
    t0, t1 = converged
    attrs = dict(wave_T=case["T"], wave_H=case["H"], wave_h=case["h"], wave_L=2 * math.pi / k,
                 wave_k=k, dp=0.01, h_sph=0.013, c0=17.155, solver_options={"synthetic": True},
                 paddle_x=5.0, spinup_periods=1, converged_t0=t0 if t0 is not None else 0.0,
                 converged_t1=t1 if t1 is not None else 1e9, source=source, case=name)
    attrs.update(provenance_attrs("fluid", {"synthetic": True}))
    attrs.update(extra)
    return attrs


def write_fluid_file(path, case, x, z, times, mean_u=None, mean_w=None, gauge_x=(0.0,),
                     name="synthetic", converged=(None, None), cycle_phases=0, bed_row_fraction=0.5,
                     u2=None, eta2=None):
    """Standing wave + steady current ``mean_u(x, z)`` (callables on meshgrids) on the grid.

    ``u2(x, z)``, if given, adds a second harmonic ``u2 cos(2 w t)`` to u only (the first harmonic
    goes as sin(w t)): a known-answer input for harmonic and skewness diagnostics, not a
    divergence-free flow. ``eta2(gauge_x)``, if given, adds ``eta2 cos(2 w t)`` to the gauges'
    elevation (whose first harmonic is ``H cos(kx) cos(w t)``), for the surface-harmonic diagnostic.
    """
    T, H, h = case["T"], case["H"], case["h"]
    k = wave_theory.wavenumber(T, h)
    om = 2 * math.pi / T
    X, Z = np.meshgrid(np.asarray(x, float), np.asarray(z, float))
    ubar = np.zeros_like(X) if mean_u is None else mean_u(X, Z)
    wbar = np.zeros_like(X) if mean_w is None else mean_w(X, Z)
    u2a = np.zeros_like(X) if u2 is None else u2(X, Z)
    dz = z[1] - z[0]

    def frame(t):
        u = H * om * np.cosh(k * Z) / np.sinh(k * h) * np.sin(k * X) * np.sin(om * t) + ubar
        u = u + u2a * np.cos(2 * om * t)
        w = -H * om * np.sinh(k * Z) / np.sinh(k * h) * np.cos(k * X) * np.sin(om * t) + wbar
        eta_x = H * np.cos(k * X) * np.cos(om * t)
        frac = np.clip(0.5 + (h + eta_x - Z) / dz, 0.0, 1.0)
        frac[0, :] = np.minimum(frac[0, :], bed_row_fraction)
        return u, w, frac

    gx = np.asarray(gauge_x, float)
    e2 = np.zeros_like(gx) if eta2 is None else np.asarray(eta2(gx), float)
    with FieldWriter(path, x, z, gx, fluid_attrs(case, name, converged=converged)) as fw:
        for t in times:
            u, w, frac = frame(t)
            fw.append(t, u, w, frac, H * np.cos(k * gx) * np.cos(om * t) + e2 * np.cos(2 * om * t))
        if cycle_phases:
            t0 = converged[0] or 0.0
            ph = np.arange(cycle_phases) / cycle_phases
            frames = [frame(t0 + p * T) for p in ph]
            fw.write_cycle(ph, [f[0] for f in frames], [f[1] for f in frames], [f[2] for f in frames])
    return Path(path)


def lattice_bed(surface, x0, x1, diameter, n_rows=6):
    """Hexagonal disc packing under ``surface(x)``: (x, z, fixed) with a constant grain count.

    Lattice columns sit at x = x0 + D/2 + jD/2; column j holds ``n_rows`` grains spaced √3 D
    (so neighbouring columns interleave as a hexagonal packing); each column's top grain centre is
    at surface(x) − D/2 and its bottom grain is marked fixed.
    """
    D = float(diameter)
    xs = np.arange(x0 + 0.5 * D, x1 - 0.5 * D + 1e-12, 0.5 * D)
    zs_top = np.asarray(surface(xs), float) - 0.5 * D
    stagger = np.where(np.arange(xs.size) % 2 == 1, 0.5 * math.sqrt(3) * D, 0.0)
    rows = np.arange(n_rows)
    x = np.repeat(xs, n_rows)
    z = (zs_top[:, None] - stagger[:, None] - math.sqrt(3) * D * rows[None, :]).ravel()
    fixed = np.tile((rows == n_rows - 1).astype(np.int8), xs.size)
    return x, z, fixed


def write_sediment_file(path, case, times, snapshots, diameter, fixed, name="synthetic",
                        grain_density=2650.0, extra_attrs=None):
    """Write a sediment file; ``snapshots`` yields dicts with x, z, u, w, omega per time."""
    import netCDF4
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    d = np.asarray(diameter, float)
    n = d.size
    k = wave_theory.wavenumber(case["T"], case["h"])
    with netCDF4.Dataset(tmp, "w") as ds:
        ds.createDimension("time", None)
        ds.createDimension("particle", n)
        v = ds.createVariable("time", "f8", ("time",))
        v.units, v.standard_name = "s", "time"
        v = ds.createVariable("particle", "i4", ("particle",))
        v.cf_role = "trajectory_id"
        v[:] = np.arange(n)
        v = ds.createVariable("diameter", "f8", ("particle",))
        v.units = "m"
        v[:] = d
        v = ds.createVariable("fixed", "i1", ("particle",))
        v[:] = np.asarray(fixed, np.int8)
        for nm, units in (("x", "m"), ("z", "m"), ("u", "m s-1"), ("w", "m s-1"), ("omega", "rad s-1")):
            v = ds.createVariable(nm, "f4", ("time", "particle"), chunksizes=(1, n))
            v.units = units
        attrs = dict(featureType="trajectory", wave_T=case["T"], wave_H=case["H"], wave_h=case["h"],
                     wave_L=2 * math.pi / k, wave_k=k, case=name, grain_diameter=float(np.median(d)),
                     grain_density=grain_density, lab_grain_diameter=0.0, shields_scaling="none",
                     exposure_model="synthetic", bed_x0=0.0, bed_x1=0.0, bed_surface_z=0.0,
                     packing_fraction=0.8, dt_dem=1e-5, snapshot_interval=float(np.diff(times).mean())
                     if len(times) > 1 else 0.0)
        attrs.update(provenance_attrs("sediment", {"synthetic": True}))
        attrs.update(extra_attrs or {})
        for kk, vv in attrs.items():
            ds.setncattr(kk, vv)
        for i, (t, snap) in enumerate(zip(times, snapshots)):
            ds["time"][i] = t
            for nm in ("x", "z", "u", "w", "omega"):
                ds[nm][i] = np.asarray(snap.get(nm, np.zeros(n)), np.float32) * np.ones(n, np.float32)
    os.replace(tmp, path)
    return path


def write_bed_file(path, x, z, diameter, fixed, **attrs):
    import netCDF4
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    with netCDF4.Dataset(tmp, "w") as ds:
        ds.createDimension("particle", len(x))
        for nm, arr, typ in (("x", x, "f8"), ("z", z, "f8"), ("diameter", diameter, "f8"),
                             ("fixed", fixed, "i1")):
            v = ds.createVariable(nm, typ, ("particle",))
            v[:] = np.asarray(arr) * np.ones(len(x))
        base = dict(grain_diameter=float(np.median(diameter)), grain_density=2650.0,
                    bed_x0=float(np.min(x)), bed_x1=float(np.max(x)), bed_thickness=0.05,
                    bed_surface_z=0.0, packing_fraction=0.8, seed=0, n_free=int(np.sum(fixed == 0)),
                    n_fixed=int(np.sum(fixed == 1)), kinetic_energy_per_grain=0.0)
        base.update(provenance_attrs("bed", {"synthetic": True}))
        base.update(attrs)
        for kk, vv in base.items():
            ds.setncattr(kk, vv)
    os.replace(tmp, path)
    return path
