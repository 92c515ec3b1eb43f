"""The DEM state and its compiled stepping: a thin Python wrapper around :mod:`kernels`.

``DemSystem`` holds the particle arrays (float64, contiguous, fixed at construction so every
kernel compiles once), the Verlet table, the per-grain diagnostics accumulators, and calls
``advance_serial`` (1 thread: no threading runtime) or ``advance_parallel``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .contact import contact_step_limit, grain_inertia, grain_mass, grain_volume

MAX_NEIGHBOURS = 10
LIFT_CODE = {"none": 0, "paper": 1, "vorticity": 2}
DRAG_CODE = {"paper": 0, "schiller_naumann": 1}
EXPOSURE_CODE = {"none": 0, "bed_following": 1}
DISPERSION_CODE = {"none": 0, "langevin": 1}
MODE_NAMES = ("bed_load", "saltation", "suspended")


class HealthError(RuntimeError):
    """A health guard stopped the run; the message names step, time, particle, position, value."""


@dataclass
class ContactParams:
    kn: float
    ks: float
    cn_gg: float
    cs_gg: float
    cn_gw: float
    cs_gw: float
    mu: float
    clip_tension: bool = False
    mu_r: float = 0.0           # rolling resistance (kernels.rolling_torque); 0: free rolling

    def array(self):
        return np.array([self.kn, self.ks, self.cn_gg, self.cs_gg, self.cn_gw, self.cs_gw,
                         self.mu, float(self.clip_tension), self.mu_r], dtype=np.float64)


@dataclass
class Domain:
    x_left: float = 0.0
    x_right: float = 1.0
    z_bottom: float = -1.0
    periodic: bool = False
    skin: float = 0.0

    @property
    def period(self):
        return self.x_right - self.x_left


@dataclass
class FluidParams:
    on: bool = False
    submerged: bool = False
    rho_f: float = 1000.0
    nu: float = 1.0e-6
    c_lift: float = 4.0 / 3.0
    c_added_mass: float = 0.5
    lift_model: str = "paper"
    drag_law: str = "paper"
    velocity_scale: float = 1.0
    exposure: str = "bed_following"
    hindrance_length: float = 0.5      # in grain diameters
    sample_height: float = 0.5         # in grain diameters
    z_ref: float = 0.0
    suspension_height: float = 3.0     # in grain diameters (mode classification)
    update_interval: int = 10          # substeps between fluid-force evaluations
    solid_fraction_max: float = 0.0    # > 0: hinder by the local solid fraction, 1 - phi/phi_max
    dispersion: str = "none"           # turbulent dispersion: none | langevin (kernels.dispersion_update)
    dispersion_sigma_w: float = 1.27   # sigma_w / u*
    dispersion_roughness: float = 2.5  # k_s / D of the log law that gives u*
    dispersion_seed: int = 1


@dataclass
class HealthBounds:
    max_overlap: float = 0.05          # fraction of the diameter
    max_speed: float = 10.0            # m/s


class DemSystem:
    def __init__(self, x, z, diameter, fixed, density, contact: ContactParams, domain: Domain,
                 dt, gravity=9.81, fluid: FluidParams | None = None, shape="sphere",
                 sections=(), health: HealthBounds | None = None, threads=1,
                 max_neighbours=MAX_NEIGHBOURS):
        n = len(x)
        f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64)
        self.n = n
        self.x, self.z = f64(x).copy(), f64(z).copy()
        self.vx, self.vz, self.om = np.zeros(n), np.zeros(n), np.zeros(n)
        self.xb, self.zb = self.x.copy(), self.z.copy()
        self.vxb, self.vzb, self.omb = np.zeros(n), np.zeros(n), np.zeros(n)
        self.hx, self.hz, self.ho = np.zeros(n), np.zeros(n), np.zeros(n)
        self.ff = np.zeros((n, 3))          # held fluid force (multiple time stepping), ζ
        d = f64(np.broadcast_to(diameter, (n,)))
        self.diameter = d.copy()
        self.radius = 0.5 * d
        self.free = np.ascontiguousarray(1 - np.asarray(fixed, dtype=np.int8).reshape(n), np.int8)
        # free0: free by construction (never changes); free = free0 and not frozen (the freeze
        # shortcut, :meth:`update_frozen`); slow: below the freeze speed at the last check
        self.free0 = self.free.copy()
        self.frozen = np.zeros(n, np.int8)
        self.slow = np.zeros(n, np.int8)
        self.fluid = fluid or FluidParams()
        fl = self.fluid
        self.shape = shape
        self.mass = np.array([grain_mass(di, density, shape) for di in d])
        self.inertia = np.array([grain_inertia(m, di, shape) for m, di in zip(self.mass, d)])
        vol = np.array([grain_volume(di, shape) for di in d])
        rho_sub = fl.rho_f if fl.submerged else 0.0
        self.weight = (self.mass - rho_sub * vol) * gravity
        self.inv_mt = 1.0 / (self.mass + fl.c_added_mass * rho_sub * vol)
        self.inv_inertia = 1.0 / self.inertia
        # volume per unit width [m2]: the grain's volume over its out-of-plane width D
        self.vol_w = vol / d
        self.contact = contact
        self.domain = domain
        self.dt = float(dt)
        self._check_step_limit()
        self.gravity = gravity
        self.density = density
        dmax = float(d.max())
        if domain.skin <= 0:
            domain.skin = 0.1 * dmax
        self.cell_size = 2 * float(self.radius.max()) + domain.skin
        if domain.periodic and domain.period < 3 * self.cell_size:
            raise ValueError(f"periodic length {domain.period} m must be at least 3 cells "
                             f"({3 * self.cell_size:.4g} m)")
        self.cp = contact.array()
        self.dom = np.array([domain.x_left, domain.x_right, domain.z_bottom,
                             float(domain.periodic), domain.period, domain.skin,
                             self.cell_size], dtype=np.float64)
        self.health = health or HealthBounds()
        self.hb = np.array([self.health.max_overlap * dmax, self.health.max_speed])
        self.sections = f64(np.asarray(sections, dtype=np.float64).reshape(-1))
        ns = max(self.sections.size, 0)
        self.flux_acc = np.zeros((n, ns, 3))
        self.rate_acc = np.zeros((n, 3))
        self.ke_acc = np.zeros(n)
        self.maxov = np.zeros(n)
        self.ncont = np.zeros(n, np.int64)
        self.err_code = np.zeros(n, np.int32)
        self.err_val = np.zeros(n)
        self.disp2 = np.zeros(n)
        # unsigned: numba emits no negative-index wraparound for the gathers through it
        self.nbr = np.zeros((n, max_neighbours), np.uint32)
        self.nnbr = np.zeros(n, np.int32)
        # per contact: [:, k] tangential spring (Eq. 13), [:, M + k] rolling moment on the row's grain
        self.spring = np.zeros((n, 2 * max_neighbours))
        # half table (each pair once; a full table only from older checkpoints)
        self.half_list = False
        self.acc = np.zeros((n, 5))         # half table: scattered pair sums (zero between substeps)
        self.wall_spring = np.zeros((n, 6))  # [:, w] tangential, [:, 3 + w] rolling, per wall
        self.xref, self.zref = self.x.copy(), self.z.copy()
        # bed-surface columns of width D over the domain
        x0 = domain.x_left
        width = max(domain.x_right - domain.x_left, dmax)
        self.col_dx = dmax
        self.col_x0 = x0
        self.zs = np.full(max(1, int(math.ceil(width / dmax))), domain.z_bottom)
        # solid-fraction grid: cells of 2D, up to 40 D above the highest initial grain
        # (periodic in x needs a whole number of cells: the period is a multiple of 2D or close)
        nxp = max(2, int(round(width / (2 * dmax))))
        nzp = max(2, int(math.ceil((float(np.max(self.z)) - domain.z_bottom) / (2 * dmax))) + 20)
        self.phi = np.zeros((nzp, nxp))
        self.moving = np.zeros(n, np.int8)
        self.status = np.zeros(3, np.int64)
        self.threads = int(threads)
        self.serial_passes = 2              # serial kernel: 1 fused pass, 2 pair pass + update pass
        self.force_parallel = False         # benchmark: parallel kernel on one thread
        self.step = 0               # global step counter (time = t_start + step*dt)
        self.t_start = 0.0
        self.n_rebuilds = 0
        self.diag_steps = 0
        zero = np.zeros((2, 2))
        self._still = (zero, zero, zero, zero, np.array([-1e9, 2e9, -1e9, 2e9]))
        self.rebuild()

    def _check_step_limit(self):
        """Refuse a dt above the single-contact stability limit of the lightest free grain
        (:func:`contact.contact_step_limit`): there the leapfrog amplifies every contact
        oscillation, and a lone bouncing grain gains energy at each bounce without ever
        tripping the speed or overlap guards (benchmarks/study_dem.py map, wall-impact rows).
        The config check does the same for runs from a config; this covers every other way
        of building the system."""
        free = self.free != 0
        if not np.any(free):
            return
        i = int(np.flatnonzero(free)[np.argmin(self.mass[free])])
        c = self.contact
        limit, which = contact_step_limit(float(self.mass[i]), float(self.inertia[i]),
                                          float(self.radius[i]), c.kn, c.ks, c.cn_gg, c.cs_gg,
                                          c.cn_gw, c.cs_gw, rolling=c.mu_r > 0)
        if self.dt > limit * (1.0 + 1e-12):
            raise HealthError(
                f"DEM health check failed before step 1: dt = {self.dt:.4g} s is above the "
                f"stability limit {limit:.4g} s of the {which} contact (k_n = {c.kn:.4g} N/m, "
                f"lightest grain {self.mass[i]:.4g} kg, particle {i}; the limit "
                f"2(sqrt(1+4 zeta^2) - 2 zeta)/omega falls with the dashpot's damping ratio zeta, "
                f"over-critical with damping='paper'); allowed: dt <= {limit:.4g} s")

    # ------------------------------------------------------------------ neighbour table
    def rebuild(self, surface=True):
        fn = kernels.rebuild_serial if self._serial else kernels.rebuild_parallel
        self.half_list = True               # both kernels run on the half table
        fn(self.x, self.z, self.radius, self.free, self.dom, self.nbr, self.nnbr, self.spring,
           self.xref, self.zref, self.err_code, self.err_val, int(self.half_list), self.zs,
           self.col_x0, self.col_dx, self.phi, self.moving, surface)
        self._check(0)

    def _match_table(self):
        """Both kernels run on the half table: rebuild a full table (an older checkpoint) into
        it; springs carry over, the bed surface is left as it is."""
        if not self.half_list:              # a checkpoint written with a full table
            self.rebuild(surface=False)

    def fluid_array(self, t_a=0.0, t_b=0.0, grid=None):
        fl = self.fluid
        g = grid if grid is not None else self._still[4]
        d = float(self.diameter.max())
        return np.array([float(fl.on), fl.rho_f, fl.nu, math.pi / 4.0, fl.c_lift,
                         LIFT_CODE[fl.lift_model], DRAG_CODE[fl.drag_law], fl.velocity_scale,
                         EXPOSURE_CODE[fl.exposure], fl.hindrance_length * d,
                         fl.sample_height * d, fl.z_ref, 0.0, t_a, t_b, g[0], g[1], g[2], g[3],
                         fl.suspension_height * d, fl.solid_fraction_max,
                         float(DISPERSION_CODE[fl.dispersion]), fl.dispersion_sigma_w,
                         fl.dispersion_roughness * d / 30.0, float(fl.dispersion_seed),
                         max(1, int(fl.update_interval)) * self.dt], dtype=np.float64)

    @property
    def _roll(self):
        """The kernels' rolling switch: None compiles the pair pass without the moment."""
        return self.cp if self.cp[8] > 0.0 else None

    @property
    def rolling_moment(self):
        """View of the rolling moments [N m] on each row's grain, per Verlet slot (kernels.pair_forces_range)."""
        return self.spring[:, self.nbr.shape[1]:]

    @property
    def _serial(self):
        return self.threads == 1 and not self.force_parallel

    @property
    def time(self):
        return self.t_start + self.step * self.dt

    # ------------------------------------------------------------------ stepping
    def set_velocity(self, vx=None, vz=None, om=None):
        """Set the velocities (full step and half step: a first-order start)."""
        for a, h, v in ((self.vx, self.hx, vx), (self.vz, self.hz, vz), (self.om, self.ho, om)):
            if v is not None:
                a[:] = v
                h[:] = v

    def advance(self, n_steps, frames=None):
        """Advance n_steps substeps in compiled code.

        ``frames`` = (u0, w0, u1, w1, t_a, t_b, grid) with grid = (x0, dx, z0, dz): the two fluid
        frames bracketing this interval (linear in time between t_a and t_b).
        """
        if n_steps <= 0:
            return
        if frames is None:
            u0, w0, u1, w1, grid = self._still
            fp = self.fluid_array(0.0, 0.0, grid)
        else:
            u0, w0, u1, w1, t_a, t_b, grid = frames
            fp = self.fluid_array(t_a, t_b, grid)
        args = (int(n_steps), int(self.step), max(1, int(self.fluid.update_interval)),
                self.ff, self.dt, self.time, self.x, self.z, self.vx, self.vz, self.om,
           self.xb, self.zb, self.vxb, self.vzb, self.omb, self.hx, self.hz, self.ho, self.radius, self.inv_mt,
           self.inv_inertia, self.weight, self.mass, self.inertia, self.vol_w, self.free,
           self.nbr, self.nnbr, self.spring, self.wall_spring, self.xref, self.zref, self.disp2,
           self.cp, self.dom, fp, u0, w0, u1, w1, self.zs, self.col_x0, self.col_dx, self.phi,
           self.moving,
           self.sections, self.flux_acc, self.rate_acc, self.ke_acc, self.maxov, self.ncont,
           self.err_code, self.err_val, self.hb, self.status)
        self._match_table()
        if self._serial:
            if self._roll is not None and self.serial_passes != 2:
                raise ValueError(f"serial_passes = {self.serial_passes} with rolling resistance "
                                 f"(mu_r = {self.cp[8]}): the moments are added in the pair pass, "
                                 f"allowed: serial_passes = 2")
            kernels.advance_serial(*args, self.serial_passes, self.acc, self._roll)
        else:
            # one contiguous block per thread, each with its own pair-sum accumulator
            nblk = max(self.threads, 1)
            if getattr(self, "_acc_t", None) is None or self._acc_t.shape[0] != nblk:
                self._acc_t = np.zeros((nblk, self.n, 5))
            kernels.advance_parallel(*args, self.acc, self._acc_t, self._roll)
        done = int(self.status[0])
        self.step += done
        self.diag_steps += done
        self.n_rebuilds += int(self.status[1])
        self._check(int(self.status[2]))

    def probe_fluid_force(self, frames):
        """Fluid force on every grain at the current state (one substep of a copy with
        contacts and gravity switched off): returns (Fx, Fz) [N]."""
        import copy
        c = copy.deepcopy(self)
        c.cp[:] = 0.0
        c.weight[:] = 0.0
        c.set_velocity(c.vx.copy(), c.vz.copy(), c.om.copy())
        c.step = 0                          # evaluate the fluid force in this substep
        vx0, vz0 = c.vx.copy(), c.vz.copy()
        c.advance(1, frames)
        # one kick: h = v0 + a dt, predictor v = h + a dt/2
        ax = (c.hx - vx0) / c.dt
        az = (c.hz - vz0) / c.dt
        return ax / c.inv_mt, az / c.inv_mt

    def _check(self, bad):
        if bad < 0:
            return
        codes = np.nonzero(self.err_code)[0]
        if codes.size == 0:
            return
        i = int(codes[0])
        code, val = int(self.err_code[i]), float(self.err_val[i])
        where = (f"step {self.step}, t = {self.time:.6g} s, particle {i} at "
                 f"(x, z) = ({self.x[i]:.5g}, {self.z[i]:.5g}) m")
        d = float(self.diameter[i])
        if code == kernels.ERR_NAN:
            msg = f"non-finite state ({val}); likely Δt above the stability limit or bad forcing"
        elif code == kernels.ERR_OVERLAP:
            msg = (f"overlap {val:.4g} m = {val / d:.3g} D exceeds the bound "
                   f"{self.health.max_overlap} D: contacts too soft for the load or energy "
                   f"growing (unstable damping set, e.g. damping='paper' in a packed bed, or Δt "
                   f"too large)")
        elif code == kernels.ERR_SPEED:
            msg = (f"grain speed {val:.4g} m/s exceeds the bound {self.health.max_speed} m/s: "
                   f"kinetic energy blow-up; likely an unstable damping set (damping='paper' is "
                   f"unstable in packed beds at Δt = Δt_c/20) or Δt above the stability limit")
        else:
            msg = (f"neighbour table full ({int(val)} entries, width {self.nbr.shape[1]}): grains "
                   f"crushed together (overlap blow-up) or skin too large")
        raise HealthError(f"DEM health guard at {where}: {msg}")

    # ------------------------------------------------------------------ freeze shortcut
    def update_frozen(self, depth, thaw_depth, speed, columns=3):
        """The freeze shortcut (issue 6): grains buried in a bed at rest are frozen, the rest
        thawed; returns (frozen now, changed).

        A free grain freezes when its top lies more than ``depth`` diameters below the local
        bed surface (the LOWEST column surface within ±``columns`` columns of width D, so a
        scour slope next to it counts) and its speed |v| + |ω| r was below ``speed`` [m/s] at
        this check and the previous one. A frozen grain thaws when its top comes within
        ``thaw_depth`` (< depth) diameters of that surface, i.e. before the scour reaches
        it. A frozen grain is a fixed grain of the kernels: it is not integrated, its velocity
        is zero, it gets no fluid force, pairs of two frozen or fixed grains leave the Verlet
        table (their tangential springs restart from zero after a thaw; the normal overlap,
        hence the force, is kept by the unchanged positions), and a contact with a moving grain
        is damped as a contact with a fixed grain. The table is rebuilt when a flag changes.
        """
        if not 0.0 <= thaw_depth < depth:
            raise ValueError(f"freeze: thaw_depth = {thaw_depth} must be >= 0 and below "
                             f"depth = {depth}")
        nc = self.zs.size
        pad = np.pad(self.zs, columns, mode="edge")
        zmin = np.lib.stride_tricks.sliding_window_view(pad, 2 * columns + 1).min(axis=1)
        col = np.clip(((self.x - self.col_x0) / self.col_dx).astype(np.int64), 0, nc - 1)
        below = (zmin[col] - (self.z + self.radius)) / self.diameter
        slow = (np.hypot(self.vx, self.vz) + np.abs(self.om) * self.radius) < speed
        movable = self.free0 != 0
        freeze = movable & (self.frozen == 0) & slow & (self.slow != 0) & (below > depth)
        thaw = (self.frozen != 0) & (below < thaw_depth)
        self.slow[:] = slow
        changed = int(freeze.sum() + thaw.sum())
        if changed:
            self.frozen[freeze] = 1
            self.frozen[thaw] = 0
            for a in (self.vx, self.vz, self.om, self.hx, self.hz, self.ho,
                      self.vxb, self.vzb, self.omb):
                a[freeze] = 0.0
            self.ff[freeze] = 0.0
            self.free[:] = movable & (self.frozen == 0)
            self.rebuild()
        return int(self.frozen.sum()), changed

    # ------------------------------------------------------------------ diagnostics
    def kinetic_energy(self):
        f = self.free0 != 0
        return float(np.sum(0.5 * self.mass[f] * (self.vx[f] ** 2 + self.vz[f] ** 2)
                            + 0.5 * self.inertia[f] * self.om[f] ** 2))

    def elastic_energy(self):
        """Spring energy of the current contacts (normal + tangential + rolling), each pair once."""
        e = 0.0
        kn, ks = self.contact.kn, self.contact.ks
        for i in range(self.n):
            for k in range(self.nnbr[i]):
                j = self.nbr[i, k]
                dx, dz = self.x[j] - self.x[i], self.z[j] - self.z[i]
                if self.domain.periodic:
                    dx -= self.domain.period * round(dx / self.domain.period)
                ov = self.radius[i] + self.radius[j] - math.hypot(dx, dz)
                if ov > 0:
                    # full table: a grain pair appears in both rows
                    w = 0.5 if (self.free[j] and not self.half_list) else 1.0
                    e += w * (0.5 * kn * ov ** 2 + 0.5 * ks * self.spring[i, k] ** 2)
                    if self.contact.mu_r > 0:
                        rr = self.radius[i] * self.radius[j] / (self.radius[i] + self.radius[j])
                        e += w * 0.5 * self.rolling_moment[i, k] ** 2 / (ks * rr * rr)
            if not self.free0[i]:
                continue
            r = self.radius[i]
            ws = self.wall_spring[i]
            for ov, s, mr in ((self.domain.x_left - (self.x[i] - r), ws[0], ws[3]),
                              (self.domain.z_bottom - (self.z[i] - r), ws[1], ws[4]),
                              ((self.x[i] + r) - self.domain.x_right if not self.domain.periodic
                               else -1.0, ws[2], ws[5])):
                if ov > 0:
                    e += 0.5 * kn * ov ** 2 + 0.5 * ks * s ** 2
                    if self.contact.mu_r > 0:
                        e += 0.5 * mr ** 2 / (ks * r * r)
        return e

    def potential_energy(self):
        f = self.free0 != 0
        return float(np.sum(self.weight[f] * self.z[f]))

    def reset_diagnostics(self):
        self.flux_acc[:] = 0.0
        self.rate_acc[:] = 0.0
        self.ke_acc[:] = 0.0
        self.maxov[:] = 0.0
        self.diag_steps = 0

    # ------------------------------------------------------------------ checkpoint
    STATE = ("x", "z", "vx", "vz", "om", "hx", "hz", "ho", "ff", "nbr", "nnbr", "spring", "wall_spring", "xref", "zref",
             "zs", "phi", "moving", "flux_acc", "rate_acc", "ke_acc", "maxov", "ncont",
             "free", "frozen", "slow")

    def state_dict(self):
        out = {k: getattr(self, k).copy() for k in self.STATE}
        out.update(step=self.step, t_start=self.t_start, n_rebuilds=self.n_rebuilds,
                   diag_steps=self.diag_steps, half_list=self.half_list)
        return out

    def load_state(self, st):
        for k in self.STATE:
            if k in ("free", "frozen", "slow") and k not in st:
                continue                    # a checkpoint from before the freeze shortcut
            if k in ("spring", "wall_spring") and np.shape(st[k])[1] * 2 == getattr(self, k).shape[1]:
                a = getattr(self, k)                # from before the rolling moment
                a[:, :a.shape[1] // 2] = st[k]
                a[:, a.shape[1] // 2:] = 0.0
                continue
            if k == "ff" and np.shape(st[k])[1] == 2:   # from before the dispersion's ζ
                self.ff[:, :2] = st[k]
                self.ff[:, 2] = 0.0
                continue
            getattr(self, k)[...] = st[k]
        self.step = int(st["step"])
        self.t_start = float(st["t_start"])
        self.n_rebuilds = int(st["n_rebuilds"])
        self.diag_steps = int(st["diag_steps"])
        self.half_list = bool(st.get("half_list", False))
        self._match_table()
