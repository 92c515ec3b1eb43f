"""Speed against accuracy and the stability map of the DEM sediment stage (issue 6, DEM half).

    python -m benchmarks study_dem --what {tradeoff,stability,all} --out DIR [--quick] [--threads 1]
    python -m benchmarks study_dem --what figures --out DIR     # charts from DIR/dem_tradeoff.csv

Writes ``DIR/dem_stability.csv`` + ``.png/.pdf`` and ``DIR/dem_tradeoff.csv`` +
``DIR/dem_tradeoff_<study>.png/.pdf`` (one chart per reference), through the shared helpers of
:mod:`benchmarks.tradeoff` (row layout, CSV, Pareto front, charts). All runs use the 4 mm grain
(ρ_s = 2650 kg/m³, sphere mass and inertia), μ = 0.55, ν = 0.3. The paper's contact set is
Δt = 4.5e-6 s with k_n from Eq. 16 at Δt_c = 20 Δt (k_n = 2.164e5 N/m, Δt_c = 9e-5 s).

**Stability map.** Axes: Δt/Δt_c (Δt_c = 2π√(m/(2k_n)), :func:`contact.critical_time_step`,
Eq. 16, at the paper's k_n) × normal damping ratio ζ_n × tangential damping off (ζ_s = 0) / on
(ζ_s = ζ_n), the default ``damping: ratio`` set (c = 2ζ√(m_eff k), m_eff = m/2 grain–grain, m
grain–wall), plus the paper's literal set (``damping: paper``: c_n = 2√(m k_n),
c_s = c_n/√(2(1+ν))) over the same Δt/Δt_c, whose Δt/Δt_c = 0.05 row (Δt = 4.5e-6 s) is
labelled ``paper exact set``. Two cases:

* ``packed_patch``: the 12 × 8 hexagonal patch of ``tests/test_dem_contact.py`` (bottom row
  fixed, periodic in x, touching at zero overlap) loaded by gravity from rest;
* ``wall_impact``: one grain hitting the bottom wall at 0.5 m/s, 60° from the wall (30° from the normal), under
  gravity (v_t/v_n = 0.58 < 7μ(1+e)/2: the contact sticks, so the tangential spring, its
  damping and the rotation take part, not just Coulomb slip).

Each run is a fixed ``STAB_STEPS`` = 2e4 steps, stepped directly (``DemSystem`` with the
contact set from :func:`config.contact_parameters`), so the dynamics' own health guards (NaN,
overlap > 0.05 D, speed > 10 m/s, neighbour table full) are what is tested. A run is
*unstable* when a guard raises :class:`engine.HealthError` (``guard`` = the class, ``t_fail``,
``step``, ``diagnostic`` = its message), or when it finishes but the oscillation energy
KE + elastic grew (max over the last quarter of the run > 2 × max over the first quarter:
``guard = "none"``, a failure the guards missed); otherwise *stable*. ``config_guard``
records whether :func:`config.validate` would have refused the Δt up front (the one-contact
limit of :func:`contact.contact_step_limit`, columns ``dt_limit_over_dtc``,
``dt_over_limit``): the map shows what happens when that check is bypassed or is not
sufficient (the packed bed). ``stopped_by`` sums it up for an unstable run: ``HealthError``
(a runtime guard fired), ``config.validate`` (no runtime guard fired within the run, but the
configuration would have been refused up front) or ``nothing`` (a solver defect). The impact
case also records the normal restitution of its first bounce (``restitution_wall_first``)
against e_lin of the grain–wall ζ (``restitution_wall_ref``): bounded is not the same as right.

**Speed–accuracy** (one row per setting; ``cpu_s`` = ``time.process_time`` of the stepping,
``wall_s`` likewise; errors dimensionless):

* ``restitution``: a head-on grain pair (no gravity, the config's grain–grain dashpot) at
  v₀ = 0.2 m/s, the contact starting at 8 fractions of a step (the numerical restitution
  depends on that phase); each run covers 5 ms of simulated time, so the cost is that of a
  fixed physical time (∝ 1/Δt). ``error`` = max over the phases of |e / e_lin − 1| with
  e_lin = exp(−πζ/√(1−ζ²)) (:func:`contact.restitution_linear`, REFERENCE §6 E1;
  ``error_mean`` the mean). The paper's set (ζ = √2 for a pair, e_lin undefined) has no
  restitution row.
* ``settling``: one grain from rest in still water (C_D = 0.4 + 24/Re, C_M = 0.5, no lift,
  no exposure), 0.5 s; ``error`` = |w(0.5 s) / w_s − 1|, w_s = 0.4571 m/s
  (:func:`fluid_forces.settling_velocity`, REFERENCE §6 F1); ``t99`` reported (F3: 0.24 s).
  Contacts play no part: only Δt matters. The run carries the setting's k_n all the same,
  because k_n decides which Δt the one-contact guard admits: the ``stiffness`` rows are the
  settling error at the Δt a softer contact set runs at (up to 7.2e-5 s, beyond the paper
  k_n's limit of 1.62e-5 s), the drag coupling's share of that knob's cost.
* ``bedload``: a reduced version of :mod:`sediment_stage.validation` (same log-law channel,
  real pipeline: ``prepare_bed`` + ``run``): periodic bed 0.08 m long, 0.024 m thick, τ* = 0.4
  and 0.6, 1.5 s with 0.3 s spin-up; ``error`` = mean over τ* of |q*/q*_MPM − 1| with
  q*_MPM = 8.5(τ* − 0.055)^1.5 (REFERENCE §7, M1). ``cpu_s`` = both runs (bed preparation
  separately in ``prep_cpu_s``). A short, small bed is noisy: the ``seed`` knob (default
  setting, other bed seeds) gives the scatter a setting's error has to beat to mean anything.

Knobs: ``stiffness`` (Δt = Δt_c/20 as in the paper, k_n from Eq. 16 — softer contacts allow a
larger Δt; Δt = 4.5e-6 s is the paper's), ``dt_over_dtc`` (the paper's k_n, Δt/Δt_c from 0.01
to 0.2), ``damping`` (ζ_n; ``paper`` = the literal set), ``exposure`` (``fluid.exposure``:
``none`` / ``bed_following``) and ``hindrance`` (``fluid.solid_fraction_max`` 0 / 0.6).
A failed run has ``error`` NaN and ``status`` = the guard's message. The ``seed`` rows
(``role = noise``) repeat the default setting on other beds: they are left off the Pareto
front and the chart, whose title gives their error range instead.

``--quick``: a handful of stability points (the edge cases the test samples) and two
speed–accuracy points (restitution and settling at the default set), for the tests.
"""
from __future__ import annotations

import argparse
import copy
import logging
import math
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks import tradeoff

log = logging.getLogger("benchmarks.study_dem")

D = 0.004
RHO_S = 2650.0
PAPER_DT = 4.5e-6
PAPER_DT_RATIO = 20.0
STAB_STEPS = 20_000
STAB_SAMPLES = 100
ENERGY_GROWTH_LIMIT = 2.0

STAB_DT_OVER_DTC = (0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0)
STAB_ZETA = (0.0, 0.1, 0.3, 0.7, 1.0)

TRADE_STIFFNESS_DT = (4.5e-6, 9e-6, 1.8e-5, 3.6e-5, 7.2e-5)    # Δt at Δt_c = 20 Δt
TRADE_DT_OVER_DTC = (0.01, 0.02, 0.05, 0.1, 0.2)                # at the paper's k_n
TRADE_ZETA = (0.1, 0.3, 0.5, 0.7)
BEDLOAD_SHIELDS = (0.4, 0.6)
BEDLOAD = dict(length=0.08, thickness=0.024, duration=1.5, spinup=0.3, seed=11)
RESTITUTION_WINDOW = 5e-3          # s of pair dynamics per run (the softest contact: t_c 0.75 ms)


def _grain():
    from sediment_stage.contact import grain_inertia, grain_mass
    m = grain_mass(D, RHO_S)
    return m, grain_inertia(m, D)


def paper_stiffness():
    from sediment_stage.contact import normal_stiffness_from_time_step
    return normal_stiffness_from_time_step(_grain()[0], PAPER_DT, PAPER_DT_RATIO)


def paper_critical_time_step():
    from sediment_stage.contact import critical_time_step
    return critical_time_step(_grain()[0], paper_stiffness())


def contact_config(kn, dt, damping="ratio", zeta_n=0.3, zeta_t=0.0, extra=None):
    """A validated config with this contact set and Δt, and the config guard's verdict.

    Returns (cfg, cp, config_guard): ``cp`` are the ContactParams of the set (they do not
    depend on Δt when k_n is given), ``config_guard`` the ConfigError message when
    :func:`config.validate` refuses this Δt (empty when accepted)."""
    from sediment_stage import config
    raw = {"grain": {"diameter": D, "density": RHO_S},
           "contact": {"stiffness_normal": kn, "damping": damping,
                       "damping_ratio_normal": zeta_n, "damping_ratio_tangential": zeta_t,
                       "dt": dt}}
    for sec, vals in (extra or {}).items():
        raw.setdefault(sec, {}).update(vals)
    tiny = copy.deepcopy(raw)
    tiny["contact"]["dt"] = 1e-12             # below any limit: the set's parameters
    cfg = config.validate(tiny)
    cp = config.contact_parameters(cfg)
    guard = ""
    try:
        cfg = config.validate(raw)
    except config.ConfigError as e:
        guard = str(e)
        cfg["contact"]["dt"] = dt
    return cfg, cp, guard


def _step_limit(cp):
    from sediment_stage.contact import contact_step_limit
    m, inertia = _grain()
    return contact_step_limit(m, inertia, D / 2, cp.kn, cp.ks, cp.cn_gg, cp.cs_gg, cp.cn_gw,
                              cp.cs_gw)


def _timed(fn):
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


# ---------------------------------------------------------------------------------------------
# stability map
# ---------------------------------------------------------------------------------------------
def hex_patch(nx=12, ny=8):
    """A packed patch of 4 mm grains (also used by tests/test_dem_contact.py): hexagonal rows
    touching at zero overlap, bottom row fixed."""
    xs, zs, fx = [], [], []
    for r in range(ny):
        for c in range(nx):
            xs.append((c + 0.5 * (r % 2) + 0.25) * D)
            zs.append(r * D * math.sqrt(3) / 2)
            fx.append(1 if r == 0 else 0)
    return np.array(xs), np.array(zs), np.array(fx, np.int8)


def _stability_system(case, cp, cfg, dt, threads):
    from sediment_stage import config
    from sediment_stage.engine import DemSystem, Domain
    health = config.health_bounds(cfg)
    if case == "packed_patch":
        x, z, fixed = hex_patch()
        dom = Domain(0.0, 12 * D, -D / 2 - 1e-9, periodic=True, skin=0.1 * D)
        return DemSystem(x, z, D, fixed, RHO_S, cp, dom, dt, gravity=9.81, health=health,
                         threads=threads)
    if case == "wall_impact":
        a = math.radians(60.0)
        s = DemSystem([0.0], [0.5 * D + 1e-6], D, [0], RHO_S, cp, Domain(-1.0, 1.0, 0.0), dt,
                      gravity=9.81, health=health, threads=threads)
        s.set_velocity(vx=[0.5 * math.cos(a)], vz=[-0.5 * math.sin(a)])
        return s
    raise ValueError(f"case = {case!r}: unknown stability case; allowed: packed_patch, wall_impact")


def _oscillation_energy(s, case):
    """KE + elastic energy (packed patch: the gravity-loaded static state plus oscillations);
    for the wall impact also the potential energy above resting on the wall, so that a
    bouncing grain's energy is conserved between bounces."""
    e = s.kinetic_energy() + s.elastic_energy()
    if case == "wall_impact":
        f = s.free != 0
        e += float(np.sum(s.weight[f] * (s.z[f] - s.radius[f] - s.domain.z_bottom)))
    return e


def _first_bounce(s, cp, n_steps):
    """Step the impact one step at a time until the grain leaves the wall (or 2000 steps):
    the normal restitution of the first bounce against e_lin of the grain–wall ζ (m_eff = m;
    gravity changes the rebound speed by g t_c ~ 1e-3 m/s, 0.4 %)."""
    from sediment_stage.contact import restitution_linear
    vz_in = -float(s.vz[0])
    touched = False
    for _ in range(min(2000, n_steps)):
        s.advance(1)
        gap = s.z[0] - s.radius[0] - s.domain.z_bottom
        touched = touched or gap < 0
        if touched and gap > 0:
            break
    zeta = cp.cn_gw / (2.0 * math.sqrt(float(s.mass[0]) * cp.kn))
    e_ref = restitution_linear(zeta) if zeta < 1 else 0.0
    e = float(s.vz[0]) / vz_in if touched and gap > 0 else 0.0     # still on the wall: e = 0
    return dict(restitution_wall_first=e, restitution_wall_ref=e_ref)


def stability_run(case, dt_over_dtc, damping="ratio", zeta_n=0.3, zeta_t=0.0,
                  n_steps=STAB_STEPS, threads=1, label=""):
    """One point of the map; returns its row (see the module docstring)."""
    from sediment_stage.engine import HealthError
    kn = paper_stiffness()
    dt_c = paper_critical_time_step()
    dt = dt_over_dtc * dt_c
    cfg, cp, config_guard = contact_config(kn, dt, damping, zeta_n, zeta_t)
    limit, which = _step_limit(cp)
    m = _grain()[0]
    zeta_gg = cp.cn_gg / (2.0 * math.sqrt(0.5 * m * cp.kn))
    zeta_s_gg = cp.cs_gg / (2.0 * math.sqrt(0.5 * m * cp.ks)) if cp.ks > 0 else 0.0
    if damping == "paper":
        tang = "paper"
    else:
        tang = "on" if zeta_t > 0 else "off"
    row = dict(case=case, damping_set=damping, tangential_damping=tang,
               dt_over_dtc=dt_over_dtc, damping_ratio_normal=round(zeta_gg, 4),
               damping_ratio_tangential=round(zeta_s_gg, 4), label=label, dt=dt, kn=kn,
               dt_c=dt_c, dt_limit_over_dtc=limit / dt_c, dt_over_limit=dt / limit,
               dt_limit_mode=which,
               config_guard=config_guard, n_steps=n_steps)
    w0, c0 = time.perf_counter(), time.process_time()
    try:
        # DemSystem refuses a dt above the single-contact limit (a guard before step 1)
        s = _stability_system(case, cp, cfg, dt, threads)
    except HealthError as e:
        row.update(stable=False, t_fail=0.0, step=0, diagnostic=str(e),
                   guard=type(e).__name__, stopped_by="HealthError (before step 1)",
                   max_overlap_D=0.0, wall_s=time.perf_counter() - w0,
                   cpu_s=time.process_time() - c0)
        log.info("stability %s dt/dt_c=%g %s zeta_n=%.3g tang=%s: refused before step 1",
                 case, dt_over_dtc, damping, zeta_gg, tang)
        return row
    chunk = max(1, n_steps // STAB_SAMPLES)
    energy = []
    try:
        if case == "wall_impact":
            row.update(_first_bounce(s, cp, n_steps))
        while s.step < n_steps:
            s.advance(min(chunk, n_steps - s.step))
            energy.append(_oscillation_energy(s, case))
    except HealthError as e:
        row.update(stable=False, t_fail=s.time, step=s.step, diagnostic=str(e),
                   guard=type(e).__name__)
    else:
        q = max(1, len(energy) // 4)
        early, late = max(energy[:q]), max(energy[-q:])
        growth = late / early if early > 0 else (math.inf if late > 0 else 1.0)
        finite = all(math.isfinite(v) for v in energy)
        if finite and growth <= ENERGY_GROWTH_LIMIT:
            row.update(stable=True, t_fail=math.nan, step=s.step, diagnostic="", guard="")
        else:
            row.update(stable=False, t_fail=s.time, step=s.step, guard="none",
                       diagnostic=f"no guard fired; oscillation energy grew x{growth:.3g} "
                                  f"(last quarter vs first)")
        row["energy_growth"] = growth
    if row["stable"]:
        row["stopped_by"] = ""
    elif row["guard"] == "HealthError":
        row["stopped_by"] = "HealthError"
    else:
        row["stopped_by"] = "config.validate" if config_guard else "nothing"
    row.update(max_overlap_D=float(np.max(s.maxov)) / D if s.n else math.nan,
               wall_s=time.perf_counter() - w0, cpu_s=time.process_time() - c0)
    log.info("stability %s dt/dt_c=%g %s zeta_n=%.3g tang=%s: %s%s", case, dt_over_dtc,
             damping, zeta_gg, tang, "stable" if row["stable"] else "UNSTABLE",
             "" if row["stable"] else f" at step {row['step']} ({row['guard']})")
    return row


def stability_points(quick=False):
    """(case, dt/dt_c, damping set, ζ_n, ζ_s, label) of the map."""
    pts = []
    paper_x = round(PAPER_DT / paper_critical_time_step(), 12)     # 0.05
    if quick:
        for case in ("packed_patch", "wall_impact"):
            pts += [(case, 0.05, "ratio", 0.3, 0.0, "default set"),
                    (case, 1.0, "ratio", 0.0, 0.0, ""),
                    (case, 0.3, "ratio", 0.3, 0.3, ""),
                    (case, 0.2, "ratio", 1.0, 1.0, "")]
        pts.append(("packed_patch", 0.2, "ratio", 0.1, 0.0, ""))   # accepted by config, fails
        pts.append(("packed_patch", paper_x, "paper", 0.0, 0.0, "paper exact set"))
        return pts
    for case in ("packed_patch", "wall_impact"):
        for x in STAB_DT_OVER_DTC:
            for z in STAB_ZETA:
                for zt in (0.0, z) if z > 0 else (0.0,):
                    lab = "default set" if (x == 0.05 and z == 0.3 and zt == 0.0) else ""
                    pts.append((case, x, "ratio", z, zt, lab))
            pts.append((case, x, "paper", 0.0, 0.0,
                        "paper exact set" if abs(x - paper_x) < 1e-9 else ""))
    return pts


def stability_map(out, quick=False, threads=1):
    rows = [stability_run(c, x, dmp, zn, zt, threads=threads, label=lab)
            for c, x, dmp, zn, zt, lab in stability_points(quick)]
    out = Path(out)
    csv = tradeoff.write_csv(rows, out / "dem_stability.csv")
    tradeoff.stability_figure(
        rows, out / "dem_stability", "dt_over_dtc", "damping_ratio_normal",
        ("case", "tangential_damping"),
        "DEM stability: dt/dt_c x damping ratio (grain pair), paper k_n", t_key="t_fail",
        t_label="t_fail [s]")
    return rows, csv


# ---------------------------------------------------------------------------------------------
# speed-accuracy: the three references
# ---------------------------------------------------------------------------------------------
def restitution_point(kn, dt, damping="ratio", zeta_n=0.3, threads=1, v0=0.2, phases=8,
                      window=RESTITUTION_WINDOW):
    """Head-on pair with the config's grain–grain dashpot, the contact starting at ``phases``
    fractions of a step; each run covers ``window`` s of simulated time (the cost)."""
    from sediment_stage.contact import restitution_linear
    from sediment_stage.engine import DemSystem, Domain, HealthError
    cfg, cp, guard = contact_config(kn, dt, damping, zeta_n, 0.0)
    m = _grain()[0]
    zeta = cp.cn_gg / (2.0 * math.sqrt(0.5 * m * cp.kn))
    if zeta >= 1.0:
        raise ValueError("restitution reference e_lin needs zeta < 1")
    e_ref = restitution_linear(zeta)
    n = int(math.ceil(window / dt))
    wall = cpu = 0.0
    es = []
    status = "ok"
    for k in range(phases):
        gap = 2 * v0 * dt * (5 + k / phases)        # touches k/phases into the 6th step
        try:        # DemSystem refuses a dt above the one-contact limit (HealthError)
            s = DemSystem([0.0, D + gap], [0.0, 0.0], D, [0, 0], RHO_S, cp, Domain(-1, 1, -1),
                          dt, gravity=0.0, threads=threads)
            s.set_velocity(vx=[v0, -v0])
            _, w, c = _timed(lambda: s.advance(n))
        except HealthError as e:
            status = str(e)
            break
        wall, cpu = wall + w, cpu + c
        if s.x[1] - s.x[0] <= D:
            status = f"pair still in contact after {window} s"
            break
        es.append((s.vx[1] - s.vx[0]) / (2 * v0))
    ok = status == "ok"
    errs = [abs(e / e_ref - 1.0) for e in es]
    return dict(kn=kn, dt=dt, zeta_n=zeta, config_guard=guard, e_ref=e_ref,
                e_min=min(es) if es else math.nan, e_max=max(es) if es else math.nan,
                error_mean=float(np.mean(errs)) if ok else math.nan,
                error=max(errs) if ok else math.nan, status=status, wall_s=wall, cpu_s=cpu)


def settling_point(dt, kn=None, threads=1, t_end=0.5):
    """One grain settling from rest in still water (as tests/test_dem_fluid.py), with the
    contact set ``kn`` (default the paper's k_n) at ``dt``. The grain touches nothing (the
    bottom is 10 m below, it falls ~0.2 m), so k_n does not enter its motion; it only sets the
    one-contact Δt limit DemSystem checks, i.e. whether this Δt is admissible at all."""
    from sediment_stage.engine import DemSystem, Domain, FluidParams, HealthError
    from sediment_stage.fluid_forces import settling_velocity
    kn = paper_stiffness() if kn is None else kn
    cfg, cp, guard = contact_config(kn, dt)
    fl = FluidParams(on=True, submerged=True, c_added_mass=0.5, lift_model="none",
                     drag_law="paper", exposure="none")
    w_ref = settling_velocity(D, RHO_S)
    try:            # DemSystem refuses a dt above the one-contact limit (HealthError)
        s = DemSystem([0.0], [0.0], D, [0], RHO_S, cp, Domain(-1, 1, -10), dt, gravity=9.81,
                      fluid=fl, threads=threads)
    except HealthError as e:
        return dict(dt=dt, w_ref=w_ref, w_end=math.nan, t99=math.nan,
                    error=math.nan, status=str(e), wall_s=0.0, cpu_s=0.0)
    chunk = max(1, int(round(0.002 / dt)))
    n_total = int(round(t_end / dt))
    ts, ws = [], []
    status = "ok"
    wall = cpu = 0.0
    try:
        while s.step < n_total:
            _, w, c = _timed(lambda: s.advance(min(chunk, n_total - s.step)))
            wall, cpu = wall + w, cpu + c
            ts.append(s.time)
            ws.append(-s.vz[0])
    except HealthError as e:
        status = str(e)
    ok = status == "ok"
    w_end = ws[-1] if ws else math.nan
    t99 = float(np.interp(0.99 * w_ref, ws, ts)) if ok and max(ws) >= 0.99 * w_ref else math.nan
    return dict(dt=dt, w_ref=w_ref, w_end=w_end, t99=t99,
                error=abs(w_end / w_ref - 1.0) if ok else math.nan, status=status,
                wall_s=wall, cpu_s=cpu)


class BedloadBench:
    """The reduced bed-load check: beds cached per (contact, seed), fluid files per τ*."""

    def __init__(self, work, threads=1, shields=BEDLOAD_SHIELDS, **opts):
        self.work = Path(work)
        self.work.mkdir(parents=True, exist_ok=True)
        self.threads = threads
        self.shields = tuple(shields)
        self.o = dict(BEDLOAD, **opts)
        self._beds = {}
        self._fluid = {}

    def _base(self, contact, seed):
        o = self.o
        return {"grain": {"diameter": D, "density": RHO_S}, "contact": dict(contact),
                "bed": {"x0": 0.0, "x1": o["length"], "thickness": o["thickness"],
                        "far_end": "periodic", "seed": seed, "ke_threshold": 1e-9}}

    def _bed(self, contact, seed):
        from sediment_stage import config
        from sediment_stage.run import prepare_bed
        key = (tuple(sorted(contact.items())), seed)
        if key not in self._beds:
            path = self.work / f"bed_{len(self._beds)}.nc"
            info, w, c = _timed(lambda: prepare_bed(config.validate(self._base(contact, seed)),
                                                    path, self.threads))
            self._beds[key] = (path, info, w, c)
        return self._beds[key]

    def _fluid_file(self, tau):
        from sediment_stage.synthetic import log_law_field
        if tau not in self._fluid:
            s1 = RHO_S / 1000.0 - 1.0
            u_star = math.sqrt(tau * s1 * 9.81 * D)
            self._fluid[tau] = log_law_field(self.work / f"fluid_tau{tau}.nc", u_star, D,
                                             x=(-0.01, self.o["length"] + 0.01),
                                             t1=self.o["duration"] + 1.0)
        return self._fluid[tau]

    def point(self, contact, fluid=None, seed=None):
        """Row fields of one setting: ``contact``/``fluid`` are config-section overrides."""
        import netCDF4

        from sediment_stage import config
        from sediment_stage.engine import HealthError
        from sediment_stage.run import run
        from sediment_stage.validation import q_star_formula
        o = self.o
        seed = o["seed"] if seed is None else seed
        scale = math.sqrt((RHO_S / 1000.0 - 1.0) * 9.81 * D ** 3)
        fields = dict(dt=contact.get("dt"), kn=contact.get("stiffness_normal"),
                      seed=seed, shields=" ".join(f"{t:g}" for t in self.shields))
        try:
            bed_path, info, pw, pc = self._bed(contact, seed)
        except HealthError as e:
            fields.update(error=math.nan, status=str(e), wall_s=0.0, cpu_s=0.0)
            return fields
        fields.update(prep_wall_s=pw, prep_cpu_s=pc, n_free=info["n_free"],
                      packing_fraction=info["packing_fraction"])
        wall = cpu = 0.0
        ratios = []
        status = "ok"
        for tau in self.shields:
            fpath = self._fluid_file(tau)
            raw = self._base(contact, seed)
            raw["fluid"] = dict({"source": "series", "t_start": 0.0, "duration": o["duration"],
                                 "shields_scaling": "off", "exposure": "bed_following",
                                 "solid_fraction_max": 0.6}, **(fluid or {}))
            raw["output"] = {"snapshot_interval": o["duration"], "diag_interval": 0.05,
                             "sections": [o["length"] / 2], "progress_interval": 60.0}
            spath = self.work / f"sediment_{bed_path.stem}_tau{tau:g}.nc"
            try:
                _, w, c = _timed(lambda: run(config.validate(raw), fpath, bed_path, spath,
                                             self.threads))
            except HealthError as e:
                status = str(e)
                break
            wall, cpu = wall + w, cpu + c
            with netCDF4.Dataset(spath) as ds:
                t = ds["diag_time"][:]
                rate = ds["transport_rate"][:]
            spath.unlink()
            q_star = float(rate[t > o["spinup"]].mean(axis=0).sum()) / scale
            ratio = q_star / q_star_formula(tau, 8.5, 1.5)
            fields[f"ratio_mpm_tau{tau:g}"] = ratio
            ratios.append(ratio)
        ok = status == "ok"
        fields.update(error=float(np.mean([abs(r - 1.0) for r in ratios])) if ok else math.nan,
                      status=status, wall_s=wall, cpu_s=cpu)
        return fields


# ---------------------------------------------------------------------------------------------
# speed-accuracy: the knobs
# ---------------------------------------------------------------------------------------------
def _stiffness_value(dt):
    from sediment_stage.contact import normal_stiffness_from_time_step
    kn = normal_stiffness_from_time_step(_grain()[0], dt, PAPER_DT_RATIO)
    tag = " (paper)" if dt == PAPER_DT else ""
    return kn, f"k_n {kn:.3g}, dt {dt:.2g}{tag}"


def tradeoff_settings(quick=False):
    """(study, knob, value label, settings dict) of the chart."""
    kn_p = paper_stiffness()
    dt_c = paper_critical_time_step()
    out = []
    if quick:
        out.append(("restitution", "stiffness", _stiffness_value(PAPER_DT)[1],
                    dict(kn=kn_p, dt=PAPER_DT)))
        out.append(("settling", "stiffness", _stiffness_value(PAPER_DT)[1], dict(dt=PAPER_DT)))
        return out
    stiff = [(_stiffness_value(dt), dt) for dt in TRADE_STIFFNESS_DT]
    ratio = [(f"dt/dt_c {x:g}" + (" (paper)" if x == 0.05 else ""), x * dt_c)
             for x in TRADE_DT_OVER_DTC if x != 0.05]
    for study in ("restitution", "settling", "bedload"):
        for (kn, label), dt in stiff:
            out.append((study, "stiffness", label, dict(kn=kn, dt=dt)))
        for label, dt in ratio:
            out.append((study, "dt_over_dtc", label, dict(kn=kn_p, dt=dt)))
    for z in TRADE_ZETA:
        if z == 0.3:
            continue                                  # the default: the stiffness row (paper)
        for study in ("restitution", "bedload"):
            out.append((study, "damping", f"zeta_n {z:g}", dict(kn=kn_p, dt=PAPER_DT,
                                                                zeta_n=z)))
    out.append(("bedload", "damping", "paper set", dict(kn=kn_p, dt=PAPER_DT, damping="paper")))
    out.append(("bedload", "exposure", "none", dict(kn=kn_p, dt=PAPER_DT,
                                                    fluid={"exposure": "none"})))
    out.append(("bedload", "hindrance", "solid_fraction_max 0",
                dict(kn=kn_p, dt=PAPER_DT, fluid={"solid_fraction_max": 0.0})))
    for seed in (12, 13, 14, 15):
        out.append(("bedload", "seed", f"seed {seed}", dict(kn=kn_p, dt=PAPER_DT, seed=seed)))
    return out


def tradeoff_point(study, knob, value, st, bench=None, threads=1):
    kn, dt = st.get("kn", paper_stiffness()), st["dt"]
    damping, zeta_n = st.get("damping", "ratio"), st.get("zeta_n", 0.3)
    if study == "restitution":
        f = restitution_point(kn, dt, damping, zeta_n, threads=threads)
    elif study == "settling":
        f = settling_point(dt, kn, threads=threads)
    elif study == "bedload":
        from sediment_stage.config import ConfigError
        from sediment_stage.engine import HealthError
        contact = {"dt": dt, "stiffness_normal": kn, "damping": damping,
                   "damping_ratio_normal": zeta_n}
        try:
            f = bench.point(contact, st.get("fluid"), st.get("seed"))
        except (ConfigError, HealthError) as e:
            # a Δt above the one-contact limit: refused by the config check before any work,
            # a point on no chart (as the restitution study's refused points)
            f = dict(wall_s=0.0, cpu_s=0.0, error=math.nan, status=f"refused: {e}")
    else:
        raise ValueError(f"study = {study!r}: unknown DEM study; allowed: restitution, settling, bedload")
    row = dict(study=study, knob=knob, value=value, wall_s=f.pop("wall_s"),
               cpu_s=f.pop("cpu_s"), error=f.pop("error"), status=f.pop("status"))
    from sediment_stage.contact import critical_time_step
    row.update(dt=dt, kn=kn, dt_over_dtc=dt / critical_time_step(_grain()[0], kn),
               damping=damping, zeta_n=zeta_n if damping == "ratio" else "paper",
               exposure=(st.get("fluid") or {}).get("exposure", "bed_following"))
    row.update(f)
    log.info("tradeoff %s / %s = %s: error %.4g, cpu %.3g s (%s)", study, knob, value,
             row["error"], row["cpu_s"], row["status"][:60])
    return row


def _warm_up(studies, threads, work):
    """Load (or compile) every kernel a study uses before anything is timed."""
    if "restitution" in studies:
        restitution_point(paper_stiffness(), PAPER_DT, threads=threads, phases=1, window=2e-4)
    if "settling" in studies:
        settling_point(PAPER_DT, threads=threads, t_end=0.005)
    if "bedload" in studies:
        bench = BedloadBench(work, threads=threads, shields=BEDLOAD_SHIELDS[:1], length=0.03,
                             thickness=0.008, duration=0.05, spinup=0.0)
        bench.point({"dt": PAPER_DT, "stiffness_normal": paper_stiffness()})


def tradeoff_study(out, quick=False, threads=1):
    out = Path(out)
    settings = tradeoff_settings(quick)
    _warm_up({p[0] for p in settings}, threads, out / "dem_warmup_work")
    _cleanup(out / "dem_warmup_work")
    bench = BedloadBench(out / "dem_bedload_work", threads=threads)
    rows = [tradeoff_point(*p, bench=bench, threads=threads) for p in settings]
    for r in rows:
        r["role"] = "noise" if r["knob"] == "seed" else "setting"
    # the seed rows repeat the default setting: scatter, not settings, so not on the front
    tradeoff.mark_pareto(rows, group_keys=("study", "role"))
    for r in rows:
        r["pareto"] = r["pareto"] and r["role"] == "setting"
    csv = tradeoff.write_csv(rows, out / "dem_tradeoff.csv")
    tradeoff_figures(rows, out)
    _cleanup(bench.work)
    return rows, csv


TRADE_ERROR_LABELS = {"restitution": "restitution error max |e/e_lin - 1| (E1)",
                      "settling": "settling error |w/w_s - 1| (F1, 0.4571 m/s)",
                      "bedload": "bed load error mean |q*/q*_MPM - 1|, tau* 0.4, 0.6"}


def tradeoff_figures(rows, out):
    """``out/dem_tradeoff_<study>.png/.pdf`` from the speed-accuracy rows (as written, or as
    read back from ``dem_tradeoff.csv``: ``--what figures``). Returns the PNG paths."""
    def num(v):
        return float(v) if v not in ("", None) else math.nan
    out = Path(out)
    paths = []
    for study in dict.fromkeys(r["study"] for r in rows):
        grp = [r for r in rows if r["study"] == study and r["role"] == "setting"]
        noise = [num(r["error"]) for r in rows if r["study"] == study and r["role"] == "noise"]
        default = [num(r["error"]) for r in grp
                   if r["knob"] == "stiffness" and num(r["dt"]) == PAPER_DT]
        band_vals = [e for e in noise + default if e == e]
        band = (f"; seed scatter {min(band_vals):.3g}-{max(band_vals):.3g}"
                if any(e == e for e in noise) else "")
        paths.append(tradeoff.speed_accuracy_figure(grp, out / f"dem_tradeoff_{study}",
                                                    f"DEM {study}: cost vs error{band}",
                                                    error_label=TRADE_ERROR_LABELS[study]))
    return paths


def _cleanup(work):
    work = Path(work)
    if work.is_dir():
        for p in sorted(work.glob("*")):
            p.unlink()
        work.rmdir()


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m benchmarks study_dem",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--what", choices=("tradeoff", "stability", "all", "figures"),
                    default="all", help="figures: redraw the speed-accuracy charts from "
                    "OUT/dem_tradeoff.csv (no runs)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    from sediment_stage._jit import set_threads
    threads = set_threads(args.threads)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.what == "figures":
        for p in tradeoff_figures(tradeoff.read_csv(out / "dem_tradeoff.csv"), out):
            print(p)
        return 0
    t0, c0 = time.perf_counter(), time.process_time()
    if args.what in ("stability", "all"):
        rows, csv = stability_map(out, args.quick, threads)
        bad = [r for r in rows if not r["stable"] and r["guard"] == "none"]
        print(f"stability: {sum(r['stable'] for r in rows)}/{len(rows)} stable, "
              f"{len(bad)} unstable without a guard -> {csv}")
    if args.what in ("tradeoff", "all"):
        rows, csv = tradeoff_study(out, args.quick, threads)
        print(f"tradeoff: {len(rows)} rows, {sum(r['status'] == 'ok' for r in rows)} ok -> {csv}")
    print(f"study_dem: wall {time.perf_counter() - t0:.1f} s, cpu {time.process_time() - c0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
