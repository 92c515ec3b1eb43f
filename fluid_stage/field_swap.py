"""Mean-flow swap between two fluid-field files: an attribution instrument for one-way coupling.

Why. When two fields of the same wave drive the same DEM to different scour (docs/results.md:
the calibrated SPH flume against the linear analytic field, Xie test 4), the difference lies in
the oscillation the grains feel, in the steady streaming, or in both. Swapping the period mean
between the two files, with everything else kept, runs that experiment without touching either
solver: ``A`` gives the oscillation (every frame and the cycle less its period mean) and the
fluid fraction, ``B`` gives the period mean.

What, on A's grid (B's period mean interpolated bilinearly onto it; A's grid must lie inside B's,
except above the still-water depth h, where the two sources' freeboards differ: there rows of A
above B's top row take B's top row, and how many wet cells that touches is recorded):

    u_new = u_A - <u_A> + <u_B>,    w_new = w_A - <w_A> + <w_B>

where <.> is the mean over the phases of the file's cycle (``u_cycle``, DESIGN §4), the mean the
streaming analysis and the closure use. The same steady increment <u_B> - <u_A> is added to every
frame and to every phase of the cycle; dry cells of A (fluid_fraction 0) are left unchanged. The
file keeps A's attributes, records both inputs' provenance (``field_swap*`` attributes), is written
through ``<out>.part`` and renamed once it passes :func:`field_contract.check_field_file`.

The two files must describe the same wave (T, H, h equal to 1e-9 relative); anything else is
refused before any output is written.

The second instrument, :func:`keep_harmonics`, splits the oscillation itself: it keeps the
period mean and the first ``n`` harmonics of the cycle (a discrete Fourier series over its phases)
and removes the rest from the cycle and, at each frame's phase ((t - converged_t0)/T mod 1,
DESIGN §4; linear between the cycle's phases, periodic), from every frame. With ``n = 1`` the
bound second harmonic of a nonlinear standing wave (and anything faster) is gone while the first
harmonic, the mean and the frames' aperiodic part stay as they were.

CLI: ``python -m fluid_stage swap-mean --oscillation A.nc --mean B.nc --out C.nc``;
``python -m fluid_stage keep-harmonics --in A.nc --keep 1 --out A1.nc``.
"""
from __future__ import annotations

import argparse
import json
import logging
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from field_contract import FieldFileError, check_field_file, provenance_attrs, read_provenance

from .io import check_out_path, refuse_same_file
from .streaming_closure import add_steady_increment

log = logging.getLogger("fluid_stage.field_swap")


class SwapError(ValueError):
    """Input files the swap cannot combine (exit status 2)."""


def _cycle_means(path):
    import netCDF4
    with netCDF4.Dataset(path) as ds:
        x = np.asarray(ds["x"][:], float)
        z = np.asarray(ds["z"][:], float)
        u = np.ma.filled(ds["u_cycle"][:], 0.0).astype(float).mean(axis=0)
        w = np.ma.filled(ds["w_cycle"][:], 0.0).astype(float).mean(axis=0)
    return x, z, u, w


def _bilinear(xs, zs, field, xq, zq):
    """``field`` (z, x) on (zs, xs) sampled at the grid (zq, xq) (both 1-D, inside)."""
    ix = np.clip(np.searchsorted(xs, xq) - 1, 0, xs.size - 2)
    iz = np.clip(np.searchsorted(zs, zq) - 1, 0, zs.size - 2)
    fx = np.clip((xq - xs[ix]) / (xs[ix + 1] - xs[ix]), 0.0, 1.0)
    fz = np.clip((zq - zs[iz]) / (zs[iz + 1] - zs[iz]), 0.0, 1.0)
    f00 = field[np.ix_(iz, ix)]
    f01 = field[np.ix_(iz, ix + 1)]
    f10 = field[np.ix_(iz + 1, ix)]
    f11 = field[np.ix_(iz + 1, ix + 1)]
    fx = fx[None, :]
    fz = fz[:, None]
    return (1 - fz) * ((1 - fx) * f00 + fx * f01) + fz * ((1 - fx) * f10 + fx * f11)


def swap_mean(osc_src, mean_src, out) -> dict:
    """Write ``out``: the oscillation of ``osc_src`` with the period mean of ``mean_src``."""
    import netCDF4
    osc_src, mean_src, out = Path(osc_src), Path(mean_src), Path(out)
    refuse_same_file(out, {"--oscillation": osc_src, "--mean": mean_src}, SwapError)
    check_out_path(out, SwapError)
    try:
        sa = check_field_file(osc_src, require_cycle=True)
        sb = check_field_file(mean_src, require_cycle=True)
    except FieldFileError as e:
        raise SwapError(str(e)) from None
    for key in ("wave_T", "wave_H", "wave_h"):
        a, b = float(sa[key]), float(sb[key])
        if abs(a - b) > 1e-9 * max(abs(a), abs(b)):
            raise SwapError(f"swap-mean: {key} = {a} in {osc_src} but {b} in {mean_src}: the two "
                            f"files must describe the same wave")
    xa, za, ua, wa = _cycle_means(osc_src)
    xb, zb, ub, wb = _cycle_means(mean_src)
    tol = 1e-9
    h = float(sa["wave_h"])
    z_top = zb[-1] if zb[-1] >= h else zb[-1] + tol
    if xa[0] < xb[0] - tol or xa[-1] > xb[-1] + tol or za[0] < zb[0] - tol or \
            (za[-1] > zb[-1] + tol and zb[-1] < h):
        raise SwapError(f"swap-mean: the grid of {osc_src} (x [{xa[0]:.4g}, {xa[-1]:.4g}], z "
                        f"[{za[0]:.4g}, {za[-1]:.4g}] m) is not inside that of {mean_src} (x "
                        f"[{xb[0]:.4g}, {xb[-1]:.4g}], z [{zb[0]:.4g}, {zb[-1]:.4g}] m)")
    zq = np.minimum(za, z_top)
    du = _bilinear(xb, zb, ub, xa, zq) - ua
    dw = _bilinear(xb, zb, wb, xa, zq) - wa
    above = za > zb[-1] + tol
    with netCDF4.Dataset(osc_src) as ds:
        ffc = np.ma.filled(ds["fluid_fraction_cycle"][:], 0.0) if "fluid_fraction_cycle" in \
            ds.variables else np.ones((1,) + ua.shape)
    n_extended = int(np.count_nonzero(ffc.max(axis=0)[above] > 0))
    out.parent.mkdir(parents=True, exist_ok=True)
    part = out.with_name(out.name + ".part")
    t0 = time.time()
    shutil.copyfile(osc_src, part)
    try:
        with netCDF4.Dataset(part, "a") as ds:
            add_steady_increment(ds, du, dw)
            prov = provenance_attrs("fluid_stage.field_swap", {},
                                    inputs={"oscillation_file": read_provenance(osc_src),
                                            "mean_file": read_provenance(mean_src)})
            ds.setncattr("field_swap", "oscillation of field_swap_oscillation_file, period mean "
                                       "of field_swap_mean_file")
            ds.setncattr("field_swap_oscillation_file", str(osc_src))
            ds.setncattr("field_swap_mean_file", str(mean_src))
            ds.setncattr("field_swap_wet_cells_above_mean_grid", n_extended)
            ds.setncattr("field_swap_provenance", json.dumps(prov, sort_keys=True))
        check_field_file(part, require_cycle=True)
    except BaseException:
        part.unlink(missing_ok=True)
        raise
    os.replace(part, out)
    return dict(du_rms=float(np.sqrt(np.mean(du ** 2))), du_max=float(np.max(np.abs(du))),
                wet_cells_above_mean_grid=n_extended, wall_s=time.time() - t0)


def _higher_part(cycle, n_keep):
    """The part of ``cycle`` (phase, ...) above harmonic ``n_keep`` (FFT along phase)."""
    spec = np.fft.rfft(cycle, axis=0)
    spec[: n_keep + 1] = 0.0
    return np.fft.irfft(spec, n=cycle.shape[0], axis=0)


def keep_harmonics(src, out, n_keep: int) -> dict:
    """Write ``out``: ``src`` with the harmonics above ``n_keep`` removed (module docstring)."""
    import netCDF4
    src, out = Path(src), Path(out)
    if isinstance(n_keep, bool) or not isinstance(n_keep, int) or n_keep < 1:
        raise SwapError(f"keep-harmonics: --keep = {n_keep!r}: allowed an integer >= 1")
    refuse_same_file(out, {"--in": src}, SwapError)
    check_out_path(out, SwapError)
    try:
        summ = check_field_file(src, require_cycle=True)
    except FieldFileError as e:
        raise SwapError(str(e)) from None
    with netCDF4.Dataset(src) as ds:
        n_ph = ds.dimensions["phase"].size
        if n_ph < 2 * n_keep + 2:
            raise SwapError(f"keep-harmonics: {src} has {n_ph} phases; keeping {n_keep} harmonics "
                            f"and removing the next needs at least {2 * n_keep + 2}")
        phase = np.asarray(ds["phase"][:], float)
        hu = _higher_part(np.ma.filled(ds["u_cycle"][:], 0.0).astype(float), n_keep)
        hw = _higher_part(np.ma.filled(ds["w_cycle"][:], 0.0).astype(float), n_keep)
    T, t0 = float(summ["wave_T"]), float(summ["converged_t0"])
    out.parent.mkdir(parents=True, exist_ok=True)
    part = out.with_name(out.name + ".part")
    t_start = time.time()
    shutil.copyfile(src, part)
    try:
        with netCDF4.Dataset(part, "a") as ds:
            times = np.asarray(ds["time"][:], float)
            for i, t in enumerate(times):
                ph = ((t - t0) / T) % 1.0
                j = int(np.searchsorted(phase, ph, side="right")) - 1
                j0, j1 = j % n_ph, (j + 1) % n_ph
                p1 = phase[j1] + (1.0 if j1 <= j0 else 0.0)
                f = (ph - phase[j0]) / (p1 - phase[j0])
                wet = np.ma.filled(ds["fluid_fraction"][i], 0.0) > 0
                for name, hp in (("u", hu), ("w", hw)):
                    dv = (1 - f) * hp[j0] + f * hp[j1]
                    ds[name][i] = (np.ma.filled(ds[name][i], 0.0) - dv * wet).astype(np.float32)
            for j in range(n_ph):
                wet = (np.ma.filled(ds["fluid_fraction_cycle"][j], 0.0) > 0) \
                    if "fluid_fraction_cycle" in ds.variables else True
                ds["u_cycle"][j] = (np.ma.filled(ds["u_cycle"][j], 0.0) - hu[j] * wet).astype(np.float32)
                ds["w_cycle"][j] = (np.ma.filled(ds["w_cycle"][j], 0.0) - hw[j] * wet).astype(np.float32)
            prov = provenance_attrs("fluid_stage.field_swap", {"keep_harmonics": n_keep},
                                    inputs={"field_file": read_provenance(src)})
            ds.setncattr("keep_harmonics", n_keep)
            ds.setncattr("keep_harmonics_file", str(src))
            ds.setncattr("keep_harmonics_provenance", json.dumps(prov, sort_keys=True))
        check_field_file(part, require_cycle=True)
    except BaseException:
        part.unlink(missing_ok=True)
        raise
    os.replace(part, out)
    return dict(removed_rms=float(np.sqrt(np.mean(hu ** 2))), removed_max=float(np.max(np.abs(hu))),
                wall_s=time.time() - t_start)


def cli_keep_harmonics(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m fluid_stage keep-harmonics",
        description="Keep the period mean and the first N harmonics of a fluid-field file's cycle, "
                    "in the cycle and in every frame (fluid_stage/field_swap.py).")
    ap.add_argument("--in", dest="src", required=True, help="fluid-field file with a cycle")
    ap.add_argument("--keep", type=int, required=True, help="harmonics kept (>= 1)")
    ap.add_argument("--out", required=True, help="output fluid-field file")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    try:
        info = keep_harmonics(args.src, args.out, args.keep)
    except SwapError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    log.info("keep-harmonics %d: removed u rms %.4f m/s, max %.4f m/s, %.1f s -> %s", args.keep,
             info["removed_rms"], info["removed_max"], info["wall_s"], args.out)
    return 0


def cli_main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m fluid_stage swap-mean",
        description="Oscillation of one fluid-field file with the period mean of another "
                    "(fluid_stage/field_swap.py): which part of a field drives a scour difference.")
    ap.add_argument("--oscillation", required=True, help="file A: oscillation and fluid fraction")
    ap.add_argument("--mean", required=True, help="file B: period mean (same wave)")
    ap.add_argument("--out", required=True, help="output fluid-field file")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    try:
        info = swap_mean(args.oscillation, args.mean, args.out)
    except SwapError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    log.info("swap-mean: period-mean increment rms %.4f m/s, max %.4f m/s, %d wet cells above "
             "the mean file's grid (its top row used), %.1f s -> %s", info["du_rms"],
             info["du_max"], info["wet_cells_above_mean_grid"], info["wall_s"], args.out)
    return 0
