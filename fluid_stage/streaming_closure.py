"""Near-bed streaming closure: the Longuet-Higgins drift the SPH flume cannot resolve (issue 4, S1).

Why. The steady streaming that builds the scour pattern (REFERENCE §2, S1) is made inside the
bottom Stokes layer, delta = sqrt(2 nu / w) = 0.6 mm for Xie test 1, 1/16 of the default particle
spacing dp = 10 mm. At that dp the period-mean near-bed flow of the SPH field is cell-scale noise
of the dynamic boundary (docs/flume.md: ratio to Longuet-Higgins -0.25 .. +0.09, wrong sign over
most of the bed), while the oscillatory near-bed flow it drives is right (W5: 0.86-1.00 of linear
theory). This closure is a wall model, as wall functions are in RANS codes: in a thin band above
the bed, where the SPH cannot resolve the layer, the period mean of the field is replaced by the
boundary-layer theory's streaming, driven by the SPH's own oscillatory velocity just above the band.

What, step by step (all from the field file itself; nothing from the wave case but T, h, nu):

1. First harmonic of the phase-averaged cycle at the reference height z_ref (default 0.1 h, the
   W5 height): ``U_hat(x) = 2 <u_cycle e^{-2 pi i phase}>``, carried down to the bed with the
   potential-flow factor 1/cosh(k z_ref), smoothed along x with a Gaussian of width
   ``smoothing_wavelengths`` L (odd about the wall: u = 0 there), differentiated on the grid.
2. Edge streaming ``u_s(x) = -(3/(4w)) Re[(1 - i) conj(U_hat) U_hat']``
   (:func:`fluid_stage.wave_theory.streaming_velocity_edge_general`; standing and progressive
   parts, so a partial standing wave is handled). The two parts are taken apart
   (:func:`wave_theory.streaming_velocity_edge_parts`): the standing part ``-(3/(4w)) |U| |U|'``
   as it is, the progressive part ``-(3/(4w)) |U|^2 dtheta/dx`` smoothed again with a Gaussian of
   ``progressive_smoothing_wavelengths`` L (default 0.25 L; odd about the wall, where the energy
   flux it measures is zero). Why: the progressive part is the wave's energy flux toward the wall,
   uniform in a two-wave partial standing wave and slowly varying where the flume dissipates, so
   it has no physical structure on the pattern's L/2 scale; but it is made from the phase
   gradient of the SPH's first harmonic, which wanders by 0.05-0.1 rad over 0.06 L at dp = 10 mm,
   and |U|^2 dtheta/dx turned that into +-3 mm/s swings next to the node (1.45 of the theory's
   drift at 0.19 L on Xie test 1; docs/results.md, § The four tests with the fixed closure bed
   row). Smoothing U itself more would also flatten the standing part's peaks (0.70 of theory at
   0.08 L); smoothing only the progressive part keeps them. 0 is the closure before this key.
3. Vertical shape inside the Stokes layer: ``s(z) = f(z/delta) / (-3/4)``
   (:func:`wave_theory.streaming_inner_profile`: 0 at the bed, 1 above a few delta), the same
   profile the analytic source uses with ``stokes_layer``. With ``inner_profile = auto`` (the
   default) it is used only where the grid resolves the layer (lowest row spacing <= delta);
   otherwise s = 1 on every row, the bed row included. Why: the sediment samples the field
   bilinearly between rows, so a sub-grid layer (delta = 0.6 mm under a 5 mm row spacing)
   point-sampled as 0 at z = 0 would hand a grain at 2 mm (2.6-3.3 delta, where the layer has
   0.75-0.97 of its edge value) 0.4 of the drift, while the SPH's oscillation in that row is
   not slowed either (docs/flume.md, § The bed row). ``inner_profile = always`` point-samples s(z) on any grid (the closure before this
   option; every result in docs/results.md up to the test-4 attribution was made with it).
   An approximation where s(z) is used: f is the standing wave's inner profile, and it shapes the
   progressive part too, whose own second-order Stokes-layer solution has the same edge value
   (-3/4) but no reversal inside the layer (0.36, 0.76, 1.14 of the edge value at 0.5, 1.2 and
   3.3 delta, where f/(-3/4) is -0.17, 0.01, 0.97). With ``auto`` on the flume's 5 mm rows s = 1
   and this does not arise.
4. Replacement weight ``b(z)``: 1 up to ``band_dp`` dp above the bed, a cos^2 taper to 0 over
   ``taper_dp`` dp more. New mean = b u_s s + (1 - b) (the SPH mean). dp is the file's particle
   spacing; a file without one (the analytic source writes dp = 0) uses its lowest row spacing
   instead, so on a coarse analytic grid the band is a few rows and its taper may fall between
   rows. The Stokes-layer thickness delta uses nu = 1e-6 m^2/s (water), whatever the file.
5. The steady increment ``du = b (u_s s - u_mean_SPH)`` is added to every frame and to the
   cycle; ``dw = -int_0^z d(du)/dx dz'`` keeps the increment divergence-free on the grid.
   Air cells (fluid_fraction 0) stay zero.

The raw SPH file is left untouched; the closed file passes :func:`field_contract.check_field_file`
and records what was done (``streaming_closure*`` attributes). A file that already carries the
closure is refused. The raw file's S1 numbers are what SPH gives; the closed file's S1 numbers
show the closure, not SPH (docs/flume.md says which is which).

CLI: ``python -m fluid_stage streaming-closure --in raw.nc --out closed.nc [--band-dp 2]
[--taper-dp 1] [--reference-height 0.1] [--smoothing-wavelengths 0.02] [--inner-profile auto]``.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from field_contract import FieldFileError, check_field_file, provenance_attrs, read_provenance

from . import wave_theory as wt

log = logging.getLogger("fluid_stage.streaming_closure")

MODEL = "longuet_higgins_edge"
DEFAULTS = {"band_dp": 2.0, "taper_dp": 1.0, "reference_height": 0.1,
            "smoothing_wavelengths": 0.02, "progressive_smoothing_wavelengths": 0.25,
            "inner_profile": "auto"}
INNER_PROFILES = ("auto", "always")
# key: (check, what is allowed)
_ALLOWED = {
    "band_dp": (lambda v: v > 0, "a number > 0 [particle spacings above the bed]"),
    "taper_dp": (lambda v: v >= 0, "a number >= 0 [particle spacings]"),
    "reference_height": (lambda v: 0 < v < 1, "a number in (0, 1) [fraction of the depth h]"),
    "smoothing_wavelengths": (lambda v: 0 <= v <= 0.25, "a number in [0, 0.25] [wavelengths]"),
    "progressive_smoothing_wavelengths": (lambda v: 0 <= v <= 0.5,
                                          "a number in [0, 0.5] [wavelengths]"),
    "inner_profile": (lambda v: v in INNER_PROFILES,
                      "one of 'auto' (the Stokes-layer shape only where the grid resolves it) "
                      "or 'always'"),
}


class ClosureError(ValueError):
    """Bad closure parameters or an input file the closure cannot use (exit status 2)."""


def validate_params(params: dict | None) -> dict:
    """Defaults filled in; one clear error naming the key, the value and what is allowed."""
    out = dict(DEFAULTS)
    for key, val in (params or {}).items():
        if key not in _ALLOWED:
            raise ClosureError(f"streaming closure key {key!r} is not allowed; allowed keys: "
                               f"{sorted(_ALLOWED)}")
        ok, allowed = _ALLOWED[key]
        if key == "inner_profile":
            if not isinstance(val, str) or not ok(val):
                raise ClosureError(f"streaming closure key {key} = {val!r} is not allowed: "
                                   f"{allowed}")
            out[key] = val
            continue
        if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val) \
                or not ok(float(val)):
            raise ClosureError(f"streaming closure key {key} = {val!r} is not allowed: {allowed}")
        out[key] = float(val)
    return out


def _smooth_odd(a, sigma_cells):
    """Gaussian smoothing along the last axis, odd reflection about x = 0 (the wall) and
    edge-value extension at the far end."""
    if sigma_cells <= 0:
        return a
    r = min(int(math.ceil(3 * sigma_cells)), a.shape[-1] - 1)     # short grids: truncated kernel
    if r < 1:
        return a
    kern = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma_cells) ** 2)
    kern /= kern.sum()
    left = -a[..., 1:r + 1][..., ::-1]
    right = np.repeat(a[..., -1:], r, axis=-1)
    ext = np.concatenate([left, a, right], axis=-1)
    return np.apply_along_axis(lambda v: np.convolve(v, kern, mode="valid"), -1, ext)


def compute_increment(x, z, phase, u_cycle, ff_cycle, T, h, dp, params, nu=wt.KINEMATIC_VISCOSITY):
    """The steady increment (du, dw) on the (z, x) grid, and the numbers behind it.

    ``u_cycle``: (phase, z, x); ``ff_cycle``: the fluid fraction of the cycle, or None.
    """
    p = validate_params(params)
    x = np.asarray(x, float)
    z = np.asarray(z, float)
    omega = 2 * math.pi / T
    k = float(wt.wavenumber(T, h))
    L = 2 * math.pi / k
    delta = math.sqrt(2 * nu / omega)
    dx = float(x[1] - x[0])
    if abs(x[0]) > 1e-6 * dx:
        # _smooth_odd mirrors about the first grid point: it must be the wall
        raise ClosureError(f"field grid starts at x = {x[0]} m: the closure needs a grid point on "
                           "the wall (x = 0) to extend the amplitude oddly about it; allowed: "
                           "grid x_min = 0")
    # 1. first harmonic at the reference height, carried to the bed
    z_ref = p["reference_height"] * h
    if not (z[0] <= z_ref <= z[-1]):
        raise ClosureError(f"reference height {z_ref} m outside the grid z [{z[0]}, {z[-1]}] m")
    from .flume_validation import first_harmonic
    U_all = first_harmonic(np.asarray(phase, float) * T, np.asarray(u_cycle, float), omega)
    iz = int(np.searchsorted(z, z_ref))
    iz = min(max(iz, 1), z.size - 1)
    wz = (z_ref - z[iz - 1]) / (z[iz] - z[iz - 1])
    U_ref = (1 - wz) * U_all[iz - 1] + wz * U_all[iz]
    U_bed = U_ref / math.cosh(k * z_ref)
    sig = p["smoothing_wavelengths"] * L / dx
    U_s = _smooth_odd(U_bed.real, sig) + 1j * _smooth_odd(U_bed.imag, sig)
    dU = np.gradient(U_s, dx)
    # 2. edge streaming, -(3/(4w)) [Re q + Im q] with q = conj(U) U': Re q = |U| |U|' is the
    # standing part, Im q = |U|^2 dtheta/dx the progressive part (the energy flux toward the
    # wall; uniform in a two-wave partial standing wave, odd about the wall, where u = 0)
    u_stand, u_prog = wt.streaming_velocity_edge_parts(U_s, dU, omega)
    sig_p = p["progressive_smoothing_wavelengths"] * L / dx
    u_prog = _smooth_odd(u_prog, sig_p)
    u_edge = u_stand + u_prog                                                 # (x,)
    # 3. inner shape, 4. replacement weight
    dz_bed = float(z[1] - z[0])
    resolved = dz_bed <= delta
    if p["inner_profile"] == "always" or resolved:
        shape = wt.streaming_inner_profile(z / delta) / -0.75                # (z,)
    else:
        shape = np.ones_like(z)     # sub-grid layer: the bed row carries the edge streaming
    z_band = p["band_dp"] * dp
    z_taper = p["taper_dp"] * dp
    zz = z                          # heights above the bed (z = 0), as the band is defined
    b = np.where(zz <= z_band, 1.0, 0.0)
    if z_taper > 0:
        m = (zz > z_band) & (zz < z_band + z_taper)
        b[m] = np.cos(0.5 * math.pi * (zz[m] - z_band) / z_taper) ** 2
    u_mean = np.asarray(u_cycle, float).mean(axis=0)                         # (z, x)
    wet = np.ones_like(u_mean, dtype=bool) if ff_cycle is None else \
        np.asarray(ff_cycle, float).min(axis=0) > 0.0
    target = shape[:, None] * u_edge[None, :]
    du = b[:, None] * (target - u_mean)
    du[~wet] = 0.0
    # 5. continuity of the increment: dw = -int_0^z d(du)/dx dz'
    ddx = np.gradient(du, dx, axis=1)
    dw = np.zeros_like(du)
    dz = np.diff(z)
    dw[1:] = -np.cumsum(0.5 * (ddx[1:] + ddx[:-1]) * dz[:, None], axis=0)
    dw[~wet] = 0.0
    # what the log line and the file's streaming_closure_info report
    i_band = b > 0.999
    info = dict(model=MODEL, params=p, k=k, L=L, delta=delta, z_ref=z_ref,
                inner_profile_used=bool(p["inner_profile"] == "always" or resolved),
                band_height=z_band, taper_height=z_taper, n_band_rows=int(np.count_nonzero(i_band)),
                U_bed_max=float(np.max(np.abs(U_s))),
                u_edge_max=float(np.max(np.abs(u_edge))),
                u_progressive_max=float(np.max(np.abs(u_prog[x <= 0.5 * L]))),
                sph_mean_band_rms=float(np.sqrt(np.mean(u_mean[i_band][:, x <= 0.5 * L] ** 2)))
                if np.any(i_band) else float("nan"))
    return du, dw, u_edge, info


def add_steady_increment(ds, du, dw):
    """Add the steady (du, dw) (z, x) to every frame and every cycle phase of an open, writable
    field file, in wet cells only (fluid_fraction > 0); dry cells are left as they are."""
    for i in range(ds.dimensions["time"].size):
        wet = np.ma.filled(ds["fluid_fraction"][i], 0.0) > 0
        ds["u"][i] = (np.ma.filled(ds["u"][i], 0.0) + du * wet).astype(np.float32)
        ds["w"][i] = (np.ma.filled(ds["w"][i], 0.0) + dw * wet).astype(np.float32)
    for j in range(ds.dimensions["phase"].size):
        wet = (np.ma.filled(ds["fluid_fraction_cycle"][j], 0.0) > 0) \
            if "fluid_fraction_cycle" in ds.variables else True
        ds["u_cycle"][j] = (np.ma.filled(ds["u_cycle"][j], 0.0) + du * wet).astype(np.float32)
        ds["w_cycle"][j] = (np.ma.filled(ds["w_cycle"][j], 0.0) + dw * wet).astype(np.float32)


def apply_closure(src, out, params: dict | None = None) -> dict:
    """Write ``out``: the field file ``src`` with the near-bed streaming closure (module
    docstring). Through ``<out>.part``, renamed once the result passes the contract checker."""
    import netCDF4
    from fluid_stage.io import check_out_path, refuse_same_file
    p = validate_params(params)
    src, out = Path(src), Path(out)
    refuse_same_file(out, {"--in": src}, ClosureError)
    check_out_path(out, ClosureError)
    try:
        summ = check_field_file(src, require_cycle=True)
    except FieldFileError as e:
        raise ClosureError(str(e)) from None
    with netCDF4.Dataset(src) as ds:
        if "streaming_closure" in ds.ncattrs():
            raise ClosureError(f"fluid field file {src}: already carries the streaming closure "
                               f"({ds.getncattr('streaming_closure')}); apply it to the raw file")
        x = np.asarray(ds["x"][:], float)
        z = np.asarray(ds["z"][:], float)
        phase = np.asarray(ds["phase"][:], float)
        u_cycle = np.ma.filled(ds["u_cycle"][:], 0.0).astype(float)
        ff_cycle = np.ma.filled(ds["fluid_fraction_cycle"][:], 0.0).astype(float) \
            if "fluid_fraction_cycle" in ds.variables else None
    dp = summ["dp"] if summ["dp"] > 0 else float(z[1] - z[0])
    du, dw, u_edge, info = compute_increment(x, z, phase, u_cycle, ff_cycle, summ["wave_T"],
                                             summ["wave_h"], dp, p)
    out.parent.mkdir(parents=True, exist_ok=True)
    part = out.with_name(out.name + ".part")
    t0 = time.time()
    shutil.copyfile(src, part)
    try:
        with netCDF4.Dataset(part, "a") as ds:
            add_steady_increment(ds, du, dw)
            v = ds.createVariable("streaming_closure_u_edge", "f8", ("x",))
            v.units = "m s-1"
            v.long_name = "edge streaming of the near-bed closure, -(3/(4w)) Re[(1-i) conj(U) U']"
            v[:] = u_edge
            prov = provenance_attrs("fluid_stage.streaming_closure", p,
                                    inputs={"raw_field_file": read_provenance(src)})
            ds.setncattr("streaming_closure", MODEL)
            ds.setncattr("streaming_closure_params", json.dumps(p, sort_keys=True))
            ds.setncattr("streaming_closure_info", json.dumps(
                {k: v for k, v in info.items() if k != "params"}, sort_keys=True))
            ds.setncattr("streaming_closure_raw_file", str(src))
            ds.setncattr("streaming_closure_provenance", json.dumps(prov, sort_keys=True))
        check_field_file(part, require_cycle=True)
    except BaseException:
        part.unlink(missing_ok=True)
        raise
    os.replace(part, out)
    info["wall_s"] = time.time() - t0
    return info


def build_parser():
    ap = argparse.ArgumentParser(
        prog="python -m fluid_stage streaming-closure",
        description="Near-bed Longuet-Higgins streaming closure of a fluid-field file (wall model "
                    "for the unresolved Stokes layer; fluid_stage/streaming_closure.py).")
    ap.add_argument("--in", dest="src", required=True, help="raw fluid-field file (with cycle)")
    ap.add_argument("--out", required=True, help="closed fluid-field file")
    for key, val in DEFAULTS.items():
        ap.add_argument("--" + key.replace("_", "-"), type=type(val), default=val,
                        help=f"{_ALLOWED[key][1]} (default {val})")
    return ap


def cli_main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    params = {k: getattr(args, k) for k in DEFAULTS}
    try:
        info = apply_closure(args.src, args.out, params)
    except ClosureError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    log.info("closure %s: |U_bed| max %.4f m/s, |u_s| max %.4f m/s (progressive part max %.4f m/s "
             "within L/2 of the wall), band %.4f m (%d rows), SPH "
             "band mean rms %.4f m/s replaced, %.1f s -> %s", MODEL, info["U_bed_max"],
             info["u_edge_max"], info["u_progressive_max"], info["band_height"], info["n_band_rows"],
             info["sph_mean_band_rms"], info["wall_s"], args.out)
    return 0
