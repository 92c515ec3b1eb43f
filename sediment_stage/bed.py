"""Bed preparation (issue 3 item 3): grains settled under gravity over a fixed rough bottom.

* A rough bottom: one row of fixed grains spaced 1.05 D (periodic: the period split into whole
  spacings of at least 1.05 D, so the row closes across the seam) with a random vertical jitter
  of ±D/8 (gaps < D, so no free grain falls through), resting on the flume bottom wall.
* Free grains start on a loose lattice (spacing 1.1 D, random jitter 0.05 D, seeded) over the
  x-extent [x0, x1], in rows until the target thickness (at ~0.82 packing) is reached; the last,
  partial row takes evenly spaced sites across the whole width (filled from the wall it left a
  step of about one grain in the settled surface where it ended), and settle under gravity (in still water by default: buoyancy, drag, added mass) between
  the breakwater face and the far end (wall or periodic) until the kinetic energy per grain is
  below ``bed.ke_threshold``.
* The bed is then shifted so that the mean local surface (top of the highest supported grain per
  column of width D, :func:`kernels.compute_surface`) is at z = 0 (DESIGN §3).
Reproducible: the same config and seed give the same file (serial and parallel alike).
"""
from __future__ import annotations

import logging
import math
import time

import numpy as np

from . import config as cfgmod
from .engine import DemSystem, Domain, FluidParams

log = logging.getLogger("sediment_stage.bed")


def initial_packing(cfg):
    g, b = cfg["grain"], cfg["bed"]
    d = g["diameter"]
    r = d / 2
    rng = np.random.default_rng(b["seed"])
    x0, x1 = b["x0"], b["x1"]
    # fixed rough bottom, centre row at z = 0 (shifted later)
    if b["far_end"] == "periodic":
        # the row closes on itself across the seam: a whole number of spacings >= 1.05 D over
        # the period (centred spacing with end slack left a seam gap of up to 1.05 D there)
        nfix = max(1, int((x1 - x0) / (1.05 * d)))
        sp = (x1 - x0) / nfix
        xf = x0 + 0.5 * sp + sp * np.arange(nfix)
    else:
        sp = 1.05 * d
        nfix = max(1, int((x1 - x0 - d) / sp) + 1)
        xf = x0 + r + sp * np.arange(nfix) + 0.5 * ((x1 - x0 - d) - sp * (nfix - 1))
    zf = rng.uniform(-0.25 * r, 0.25 * r, nfix)
    z_bottom = float(zf.min() - r)
    # free grains on a loose lattice
    target = 0.82 * (x1 - x0) * b["thickness"] / (math.pi * r * r)
    n_target = max(1, int(round(target)))
    lat = 1.1 * d
    ncol = max(1, int((x1 - x0 - d) / lat) + 1)
    xs, zs = [], []
    row = 0
    while len(xs) < n_target:
        off = 0.5 * lat if row % 2 else 0.0
        sites = [x0 + r + 0.02 * d + off + c * lat for c in range(ncol)]
        sites = [xc for xc in sites if xc <= x1 - r - 0.02 * d]
        need = n_target - len(xs)
        if need < len(sites):        # the last row: its grains spread over the whole width
            sites = [sites[i] for i in np.round(np.linspace(0, len(sites) - 1, need)).astype(int)]
        xs.extend(sites)
        zs.extend([float(zf.max()) + 1.2 * d + row * lat] * len(sites))
        row += 1
    xs = np.array(xs) + rng.uniform(-0.05, 0.05, len(xs)) * d
    zs = np.array(zs) + rng.uniform(-0.05, 0.05, len(zs)) * d
    xs = np.clip(xs, x0 + r * 1.001, x1 - r * 1.001)
    x = np.concatenate([xf, xs])
    z = np.concatenate([zf, zs])
    fixed = np.concatenate([np.ones(nfix, np.int8), np.zeros(len(xs), np.int8)])
    return x, z, fixed, z_bottom


def make_system(cfg, x, z, fixed, z_bottom, threads=1, fluid=None, sections=(), gravity=None):
    g, b, c = cfg["grain"], cfg["bed"], cfg["contact"]
    cp = cfgmod.contact_parameters(cfg)
    dom = Domain(x_left=b["x0"], x_right=b["x1"], z_bottom=z_bottom,
                 periodic=b["far_end"] == "periodic", skin=c["skin"] * g["diameter"])
    return DemSystem(x, z, g["diameter"], fixed, g["density"], cp, dom, c["dt"],
                     gravity=cfg["fluid"]["gravity"] if gravity is None else gravity,
                     fluid=fluid, shape=g["shape"], sections=sections,
                     health=cfgmod.health_bounds(cfg), threads=threads)


def settle(cfg, threads=1, progress_interval=5.0):
    """Settle a bed; return (system, info dict)."""
    b, fl = cfg["bed"], cfg["fluid"]
    x, z, fixed, z_bottom = initial_packing(cfg)
    fluid = FluidParams(on=b["in_water"], submerged=b["in_water"], rho_f=fl["rho"], nu=fl["nu"],
                        c_added_mass=fl["c_added_mass"], lift_model="none",
                        drag_law=fl["drag_law"], exposure="none")
    s = make_system(cfg, x, z, fixed, z_bottom, threads=threads, fluid=fluid)
    nfree = int(np.sum(s.free))
    chunk = max(1, int(round(0.005 / s.dt)))
    t_wall0 = time.time()
    last = t_wall0
    n_max = int(math.ceil(b["max_settle_time"] / s.dt))
    ke = math.inf
    while s.step < n_max:
        s.advance(min(chunk, n_max - s.step))
        ke = s.kinetic_energy() / max(nfree, 1)
        now = time.time()
        if now - last >= progress_interval:
            last = now
            log.info("bed: step %d, t %.4g/%.4g s, dt %.3g s, wall %.1f s, KE/grain %.3g J "
                     "(threshold %.3g)", s.step, s.time, b["max_settle_time"], s.dt,
                     now - t_wall0, ke, b["ke_threshold"])
        if s.time > 0.05 and ke < b["ke_threshold"]:
            break
    else:
        raise cfgmod.ConfigError(
            f"bed did not settle: KE per grain {ke:.3g} J after bed.max_settle_time = "
            f"{b['max_settle_time']} s (threshold bed.ke_threshold = {b['ke_threshold']} J)")
    s.rebuild()
    d = cfg["grain"]["diameter"]
    cols = (s.col_x0 + (np.arange(s.zs.size) + 0.5) * s.col_dx)
    inner = (cols > b["x0"] + d) & (cols < b["x1"] - d)
    if not inner.any():
        inner[:] = True
    surface = float(np.mean(s.zs[inner]))
    # the free layer lies between the MEAN top of the fixed row (free grains nest between the
    # fixed ones, below the highest of them) and the mean surface
    top_fixed = float(np.mean(s.z[s.free == 0]) + d / 2) if np.any(s.free == 0) else z_bottom
    free = s.free != 0
    area = np.sum(math.pi * s.radius[free] ** 2)
    free_thickness = max(surface - top_fixed, d)
    packing = float(area / ((b["x1"] - b["x0"]) * free_thickness))
    info = dict(bed_surface_z_before_shift=surface, packing_fraction=packing,
                free_thickness=surface - top_fixed,
                kinetic_energy_per_grain=ke, n_free=nfree, n_fixed=int(s.n - nfree),
                settle_time=s.time, z_bottom=z_bottom - surface, steps=s.step,
                wall_seconds=time.time() - t_wall0)
    s.z -= surface
    return s, info
