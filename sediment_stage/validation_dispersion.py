"""Turbulent-dispersion validation: the Rouse (1937) profile of settling grains in a log layer.

``python -m sediment_stage validate-dispersion --out results/validation/dispersion_rouse.json``
writes JSON and a PNG (same stem). Dilute grains (5 mm apart along x, no contacts between them)
over a wall in a steady rough-wall log law u(z) = (u*/κ) ln(1 + z/z0), with the random walk of
``fluid.turbulent_dispersion.model: langevin`` (kernels.dispersion_update). Its diffusivity is
σ_w² T_L = κ u* z, so settling tracers keep c ∝ z^(−P), P = w_s/(κ u*): the grains start on that
profile (0.5 D to 25 D) and the exponent of the time-averaged profile between 2 D and 20 D is
compared with P. Three regimes, each on two seeds, u* = 0.0197 m/s (the paper's Table 1):

* ``tracer``: ν = 1e-3 m²/s, real g: w_s = 0.0144 m/s, P = 1.78, Stokes number τ_p/T_L = 0.011
  at 5 D: the limit the Rouse profile is for (the test in tests/test_dem_dispersion.py);
* ``representative_grain``: the flume's 4 mm grain under ``gravity_viscosity`` scaling for the
  0.12 mm lab sand (g' = g D_l/D_m, ν' = ν D_m/D_l): w_s = the lab's 0.0126 m/s, P = 1.56, and
  τ_p/T_L = 0.33 at 5 D (the lab sand's own value at the same height in grains: the scaling keeps
  it). Grains that do not follow the fluid's fluctuations diffuse less near the bed, where T_L is
  short, so the profile is expected steeper than Rouse's; this measures by how much;
* ``tracer_uniform_flow``: the tracers in a uniform U = 0.15 m/s, where σ_w falls with height and
  the well-mixed drift matters; the reference is :func:`uniform_flow_profile`.
"""
from __future__ import annotations

import json
import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from . import config
from .engine import DemSystem, Domain, FluidParams
from .fluid_forces import settling_velocity
from .forcing import FluidSource
from .kernels import KAPPA
from .similarity import effective_parameters
from .synthetic import log_law_field

D = 0.004
BIN_EDGES_D = (2, 3, 4, 6, 8, 11, 15, 20)


def uniform_flow_profile(z, U, w_s, diameter=D, roughness=2.5, c_sigma=1.27):
    """Steady profile of settling tracers under the random walk in a *uniform* flow U (no log
    layer): zero net flux, w_s c + K dc/dz = 0, with the walk's diffusivity
    K(z) = σ_w² T_L = κ u*(z) z and u*(z) = κ U/ln(1 + z/z0) (kernels.dispersion_update, z the
    centre height, at least D/2): c(z)/c(z[0]) = exp(−∫ w_s/K dz). σ_w falls with height here, so
    only the well-mixed drift keeps the walk on this profile."""
    z0 = roughness * diameter / 30.0
    zz = np.linspace(0.5 * diameter, float(np.max(z)), 20001)
    k = KAPPA * (KAPPA * U / np.log1p(zz / z0)) * zz
    integ = np.concatenate([[0.0], np.cumsum(0.5 * (1 / k[1:] + 1 / k[:-1]) * np.diff(zz))])
    c = np.exp(-w_s * integ)
    return np.interp(z, zz, c) / np.interp(z[0], zz, c)


def rouse_cloud(work, u_star, nu, gravity, duration, n=400, width=2.0, seed=1, diameter=D,
                uniform_U=None, dt=2e-5):
    """Run the cloud; returns (centre heights of a snapshot every 0.05 s after duration/4, P, info).

    ``uniform_U``: a uniform flow of that speed instead of the log law (u_star then unused but
    for P), the grains starting on :func:`uniform_flow_profile`. ``dt``: the DEM step (and
    contact.dt, from which k_n follows); 2e-5 s resolves a flume grain's contacts. The dilute
    tracers touch only the wall, and their own time scales are far longer (the Stokes time τ_p,
    2.8 ms at ν = 1e-3, and T_L, 0.1 s at 2 D). Measured (400 grains, 40 s, weighted fit): at
    1e-4 s = τ_p/28 the exponent is +5.8 % (log layer) and +7.3 % (uniform flow) of the reference
    over 12 seeds, at 2e-5 s +8.5 % and +6.4 % over 4: no difference beyond the seeds' (s.d. about
    4 % a seed). The snapshot interval is 0.05 s whatever dt."""
    from .synthetic import uniform_field
    work = Path(work)
    if uniform_U is None:
        f = log_law_field(work / f"rouse_{u_star}_{seed}.nc", u_star, diameter,
                          x=(-0.01, width + 0.01), z_top=0.5, dz=2.5e-4, t1=10.0, nt=11)
    else:
        f = uniform_field(work / f"uniform_{uniform_U}_{seed}.nc", U=uniform_U,
                          x=(-0.01, width + 0.01), z=(-0.01, 0.5), n=(3, 52), t1=10.0)
    cfg = config.validate({"grain": {"diameter": diameter}, "contact": {"dt": dt},
                           "bed": {"x0": 0.0, "x1": width, "far_end": "periodic"},
                           "fluid": {"source": "series"}})
    src = FluidSource(f, cfg, 0.0, width, diameter)
    ws = settling_velocity(diameter, 2650.0, nu=nu, g=gravity)
    P = ws / (KAPPA * u_star)
    rng = np.random.default_rng(seed)
    lo, hi = 0.5 * diameter, 25 * diameter
    q = rng.uniform(size=n)
    if uniform_U is None:                              # inverse CDF of c ∝ z^(−P) on [lo, hi]
        z = (lo ** (1 - P) + q * (hi ** (1 - P) - lo ** (1 - P))) ** (1 / (1 - P))
    else:
        zz = np.linspace(lo, hi, 4001)
        cdf = np.cumsum(uniform_flow_profile(zz, uniform_U, ws, diameter))
        z = np.interp(q, (cdf - cdf[0]) / (cdf[-1] - cdf[0]), zz)
    x = (np.arange(n) + 0.5) * width / n
    fl = FluidParams(on=True, submerged=True, nu=nu, exposure="none", lift_model="none",
                     dispersion="langevin", dispersion_seed=seed)
    s = DemSystem(x, z, diameter, np.zeros(n, np.int8), 2650.0, config.contact_parameters(cfg),
                  Domain(0.0, width, 0.0, periodic=True, skin=0.4 * diameter), dt,
                  gravity=gravity, fluid=fl)
    s.rebuild()
    frames = src.bracket(0.0)                         # steady field: one pair of frames
    heights = []
    per_snapshot = max(1, round(0.05 / dt))
    while s.time < duration:
        s.advance(per_snapshot, frames)
        if s.time > duration / 4:
            heights.append(s.z.copy())
    src.close()
    # Stokes response time with added mass, and T_L at 5 D (kernels.dispersion_update)
    tau_p = (2650.0 + 500.0) * diameter ** 2 / (18.0 * 1000.0 * nu)
    t_l5 = KAPPA * 5 * diameter / (fl.dispersion_sigma_w ** 2 * u_star)
    info = dict(w_s=ws, P=P, particle_reynolds=ws * diameter / nu, tau_p_stokes=tau_p,
                T_L_at_5D=t_l5, stokes_at_5D=tau_p / t_l5)
    return np.concatenate(heights), P, info


def _cloud_job(args):
    work, kwargs = args
    return rouse_cloud(work, **kwargs)


def rouse_clouds(work, jobs, processes=None):
    """:func:`rouse_cloud` for each keyword dict of ``jobs`` (u_star, nu, gravity, duration and the
    optional ones), in its own subdirectory of ``work``, up to ``processes`` at once (default: the
    machine's cores). One cloud is one serial DEM system (400 grains: the parallel kernel's
    per-step overhead makes two threads slower than one), so independent clouds in separate
    processes are what uses the cores. Processes are spawned, not forked (no numba threading layer
    inherited). Returns the results in the order of ``jobs``."""
    if processes is not None and int(processes) < 1:
        raise config.ConfigError(f"processes (--processes) = {processes} is not allowed: "
                                 "allowed: a whole number >= 1")
    work = Path(work)
    args = []
    for i, kw in enumerate(jobs):
        (work / f"cloud{i}").mkdir(parents=True, exist_ok=True)
        args.append((work / f"cloud{i}", dict(kw)))
    n = max(1, min(len(args), processes or os.cpu_count() or 1))
    if n == 1:
        return [_cloud_job(a) for a in args]
    with ProcessPoolExecutor(max_workers=n, mp_context=get_context("spawn")) as pool:
        return list(pool.map(_cloud_job, args))


def profile(heights, diameter=D):
    """(bin centres [m], concentration per unit height [1/m, summed over snapshots], counts)."""
    edges = diameter * np.asarray(BIN_EDGES_D, float)
    cnt, _ = np.histogram(heights, edges)
    return np.sqrt(edges[1:] * edges[:-1]), cnt / np.diff(edges), cnt


def log_slope(zc, c, counts=None):
    """−d ln c / d ln z, least squares over the bins; with ``counts`` (the grains counted in each
    bin) weighted by √count, the inverse of the counting error of ln c. Unweighted, the top bins
    (a few hundredths of the grains) set the slope's noise: over 12 noise seeds of the 400-grain,
    40 s uniform-flow cloud at dt = 1e-4 s its s.d. was 7.3 % of the exponent unweighted and
    4.2 % weighted, the means within the noise (+8.8 and +7.3 %)."""
    w = None if counts is None else np.sqrt(np.asarray(counts, float))
    return float(-np.polyfit(np.log(zc), np.log(c), 1, w=w)[0])


def profile_exponent(heights, diameter=D):
    """−d ln c / d ln z of the height histogram between 2 D and 20 D (log-spaced bins), the fit
    weighted by the bins' counts (:func:`log_slope`)."""
    zc, c, cnt = profile(heights, diameter)
    if np.any(cnt <= 50):
        raise ValueError(f"too few grains per height bin for a profile: {cnt.tolist()}")
    return log_slope(zc, c, cnt)


def main(out, duration=90.0, seeds=(1, 2), processes=None):
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    work = out.parent / (out.stem + "_work")
    work.mkdir(exist_ok=True)
    u_star = 0.0197
    eff = effective_parameters("gravity_viscosity", D, 1.2e-4)
    regimes = {"tracer": (1e-3, 9.81, None),
               "representative_grain": (eff.nu, eff.gravity, None),
               "tracer_uniform_flow": (1e-3, 9.81, 0.15)}
    rows, curves = [], {}
    t0 = time.time()
    keys = [(name, seed) for name in regimes for seed in seeds]
    jobs = [dict(u_star=u_star, nu=regimes[name][0], gravity=regimes[name][1], duration=duration,
                 seed=seed, uniform_U=regimes[name][2]) for name, seed in keys]
    for (name, seed), (h, P, info) in zip(keys, rouse_clouds(work, jobs, processes)):
        nu, g, U = regimes[name]
        e = profile_exponent(h)
        zc, c, cnt = profile(h)
        if U is None:              # the Rouse profile
            ref_e = P
            ref_c = c[0] * (zc / zc[0]) ** (-P)
        else:                      # the walk's own zero-flux profile in a uniform flow, same fit
            ref_c = c[0] * uniform_flow_profile(zc, U, info["w_s"])
            ref_e = log_slope(zc, ref_c, cnt)
        curves[(name, seed)] = (zc, c, ref_c, ref_e)
        rows.append(dict(regime=name, seed=seed, nu=nu, gravity=g, u_star=u_star,
                         uniform_U=U, exponent=e, expected_exponent=ref_e,
                         exponent_over_expected=e / ref_e, **info))
    res = dict(description=__doc__.strip().splitlines()[0], duration=duration,
               averaged_after=duration / 4, grains=400, bins_D=list(BIN_EDGES_D),
               fit="least squares of ln c on ln z, weighted by the square root of each bin's count",
               rows=rows,
               wall_seconds=time.time() - t0)
    out.write_text(json.dumps(res, indent=1))
    _figure(curves, out.with_suffix(".png"))
    return res


def _figure(curves, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(4.8, 3.8), dpi=110)
    colours = {"tracer": "C0", "representative_grain": "C3", "tracer_uniform_flow": "C2"}
    for (name, seed), (zc, c, ref_c, ref_e) in sorted(curves.items()):
        col = colours[name]
        ax.loglog(c / c[0], zc / D, "o" if seed == 1 else "s", color=col, mfc="none",
                  label=f"{name}, seed {seed}")
        if seed == 1:
            ax.loglog(ref_c / c[0], zc / D, "-", color=col, lw=1,
                      label=("Rouse" if "uniform" not in name else "zero-flux profile")
                      + f", exponent {ref_e:.2f}")
    ax.set_xlabel("c / c(2.4 D)")
    ax.set_ylabel("height of the grain centre [D]")
    ax.legend(fontsize=6)
    ax.set_title("Random walk over a wall, u* = 0.0197 m/s (log law) or U = 0.15 m/s", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
