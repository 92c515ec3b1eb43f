"""The WCSPH simulation object: particle state, solver options, compiled stepping, probes.

>>> sim = Simulation(particles, SolverOptions(dp=0.01, water_depth=0.3), domain)  # doctest: +SKIP
>>> sim.advance(t_stop=1.0)                 # compiled loop; returns at t_stop exactly
>>> sim.set_body_velocity(0, u=0.1, w=0.0)  # prescribed velocity of moving boundary body 0
>>> sim.surface_height([0.5])               # free-surface height at gauges (m above z = 0)
"""
from __future__ import annotations

import dataclasses
import logging
import math
import time

import numba
import numpy as np

from . import sph_loops as L
from ._jit import distinct_threads_seen, set_threads
from .kernels import KERNEL_IDS, SUPPORT_RADIUS_IN_H
from .physics import reference_sound_speed, tait_stiffness

log = logging.getLogger("fluid_stage")

VISCOSITY_MODELS = {"laminar_sps": L.VISC_LAMINAR_SPS, "artificial": L.VISC_ARTIFICIAL,
                    "laminar": L.VISC_LAMINAR}
DENSITY_DIFFUSION = {"none": 0, "molteni": 1, "fourtakas": 2}
INTEGRATORS = {"predictor_corrector": L.INTEGRATOR_PC, "symplectic": L.INTEGRATOR_SYMPLECTIC,
               "verlet": L.INTEGRATOR_VERLET}
HEALTH_NAMES = {L.ERR_NAN: "non-finite value (NaN/inf) in position, velocity or density",
                L.ERR_DENSITY: "density outside the allowed band",
                L.ERR_LEFT_DOMAIN: "fluid particle left the domain",
                L.ERR_DT_FLOOR: "time step collapsed below the floor",
                L.ERR_MOVED_TOO_FAR: "particle moved farther than the neighbour-list margin in "
                                     "half a step (velocity out of bounds)"}


class HealthError(RuntimeError):
    """The solver stopped on a failed health check; the message names step, time, particle,
    position and value. Attributes: code, step, time, particle, position, value."""

    def __init__(self, message, **info):
        super().__init__(message)
        for k, v in info.items():
            setattr(self, k, v)


@dataclasses.dataclass
class SolverOptions:
    """Numerical and physical options of the WCSPH model (SI units; defaults = the paper)."""
    dp: float                                  # initial particle spacing [m] (= SPS Delta)
    water_depth: float                         # depth used for c0 = coefsound sqrt(g h) [m]
    coefh: float = 1.3                         # h = coefh * dp
    kernel: str = "cubic"                      # "cubic" (paper) | "wendland"
    rho0: float = 1000.0
    gravity: float = 9.81
    gamma: float = 7.0
    coefsound: float = 10.0
    nu0: float = 1.0e-6
    viscosity: str = "laminar_sps"             # "laminar_sps" (paper) | "artificial" | "laminar"
    alpha: float = 0.01                        # artificial viscosity
    sps_cs: float = 0.12                       # Smagorinsky constant (Eq. 4)
    sps_ci: float = 0.0066                     # Blin constant (Eq. 3)
    xsph_eps: float = 0.5                      # Eq. 11; 0 switches XSPH off
    density_diffusion: str = "none"            # "none" (paper) | "molteni" | "fourtakas"
    delta: float = 0.1                         # density diffusion coefficient
    integrator: str = "predictor_corrector"    # (Monaghan 1995, paper) | "symplectic" | "verlet"
    verlet_steps: int = 40                     # Verlet: one Euler step every this many steps
    cfl: float = 0.2
    dt_min_factor: float = 1.0e-3              # dt floor = factor * CFL h / c0
    density_band: float = 0.1                  # allowed |rho/rho0 - 1| (fluid)
    cells_per_support: int = 1                 # neighbour cells of side (2h+margin)/this

    @property
    def smoothing_length(self):
        return self.coefh * self.dp

    @property
    def sound_speed(self):
        return reference_sound_speed(self.coefsound, self.gravity, self.water_depth)

    @property
    def tait_b(self):
        return tait_stiffness(self.rho0, self.sound_speed, self.gamma)

    @property
    def particle_mass(self):
        return self.rho0 * self.dp * self.dp

    def as_dict(self):
        return dataclasses.asdict(self)


def check_options(opt: SolverOptions):
    """One clear error naming the option, its value and what is allowed."""
    def bad(key, allowed):
        raise ValueError(f"solver option {key} = {getattr(opt, key)!r}: allowed {allowed}")
    for key in ("dp", "water_depth", "coefh", "rho0", "gravity", "gamma", "cfl",
                "dt_min_factor", "density_band"):
        v = getattr(opt, key)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            bad(key, "a finite number > 0")
    for key in ("nu0", "alpha", "sps_cs", "sps_ci", "xsph_eps", "delta"):
        v = getattr(opt, key)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            bad(key, "a finite number >= 0")
    if opt.kernel not in KERNEL_IDS:
        bad("kernel", sorted(KERNEL_IDS))
    if opt.viscosity not in VISCOSITY_MODELS:
        bad("viscosity", sorted(VISCOSITY_MODELS))
    if opt.density_diffusion not in DENSITY_DIFFUSION:
        bad("density_diffusion", sorted(DENSITY_DIFFUSION))
    if opt.integrator not in INTEGRATORS:
        bad("integrator", sorted(INTEGRATORS))
    if not (isinstance(opt.verlet_steps, int) and opt.verlet_steps >= 2):
        bad("verlet_steps", "an integer >= 2 (DualSPHysics' default: 40)")
    if opt.coefsound < 5:
        bad("coefsound", "a number >= 5 (weak compressibility needs c0 >= 5 sqrt(g h))")
    if opt.cfl >= 1:
        bad("cfl", "a number in (0, 1)")
    if opt.xsph_eps > 1:
        bad("xsph_eps", "a number in [0, 1]")
    if opt.cells_per_support not in (1, 2, 3):
        bad("cells_per_support", "1, 2 or 3")


def pack_parameters(opt: SolverOptions, domain, cell_margin_in_h=0.1):
    """Fill the float/int parameter arrays of the compiled loops; also return the grid shape."""
    h = opt.smoothing_length
    x_min, x_max, z_min, z_max = (float(v) for v in domain)
    margin = cell_margin_in_h * h
    reach = int(opt.cells_per_support)
    cell_size = (SUPPORT_RADIUS_IN_H * h + margin) / reach
    # the cell grid covers the domain plus one support of padding
    pad = SUPPORT_RADIUS_IN_H * h + margin
    gx0, gz0 = x_min - pad, z_min - pad
    ncx = int(math.ceil((x_max - x_min + 2 * pad) / cell_size)) + 1
    ncz = int(math.ceil((z_max - z_min + 2 * pad) / cell_size)) + 1
    fp = np.zeros(L.N_FPARAMS)
    ip = np.zeros(L.N_IPARAMS, dtype=np.int64)
    c0 = opt.sound_speed
    fp[L.F_H] = h
    fp[L.F_MASS] = opt.particle_mass
    fp[L.F_RHO0] = opt.rho0
    fp[L.F_B] = opt.tait_b
    fp[L.F_GAMMA] = opt.gamma
    fp[L.F_C0] = c0
    fp[L.F_GRAVITY] = opt.gravity
    fp[L.F_NU0] = opt.nu0
    fp[L.F_ALPHA] = opt.alpha
    fp[L.F_SPS_CS] = opt.sps_cs
    fp[L.F_SPS_CI] = opt.sps_ci
    fp[L.F_SPACING] = opt.dp
    fp[L.F_XSPH_EPS] = opt.xsph_eps
    fp[L.F_DELTA] = opt.delta if opt.density_diffusion != "none" else 0.0
    fp[L.F_CFL] = opt.cfl
    fp[L.F_DT_MIN] = opt.dt_min_factor * opt.cfl * h / c0
    fp[L.F_DENSITY_BAND] = opt.density_band
    fp[L.F_X_MIN], fp[L.F_X_MAX], fp[L.F_Z_MIN], fp[L.F_Z_MAX] = x_min, x_max, z_min, z_max
    fp[L.F_GRID_X0] = gx0
    fp[L.F_GRID_Z0] = gz0
    fp[L.F_CELL_SIZE] = cell_size
    fp[L.F_ETA2] = (0.1 * h) ** 2
    fp[L.F_MARGIN] = margin
    ip[L.I_KERNEL] = KERNEL_IDS[opt.kernel]
    ip[L.I_VISCOSITY] = VISCOSITY_MODELS[opt.viscosity]
    ip[L.I_DIFFUSION] = DENSITY_DIFFUSION[opt.density_diffusion]
    ip[L.I_INTEGRATOR] = INTEGRATORS[opt.integrator]
    ip[L.I_VERLET_STEPS] = opt.verlet_steps
    ip[L.I_NCX] = ncx
    ip[L.I_NCZ] = ncz
    ip[L.I_REACH] = reach
    return fp, ip


def hydrostatic_density(z, surface_z, opt: SolverOptions):
    """rho(z) = rho0 (1 + rho0 g (surface - z)/B)^(1/gamma) (inverse Eq. 10, REFERENCE §5)."""
    p = opt.rho0 * opt.gravity * np.maximum(surface_z - np.asarray(z, float), 0.0)
    return opt.rho0 * (1.0 + p / opt.tait_b) ** (1.0 / opt.gamma)


class Simulation:
    """A running WCSPH simulation.

    ``particles``: dict with arrays ``x, z`` [m] and optionally ``u, w`` [m/s], ``rho``
    [kg/m3] (default rho0), ``kind`` (0 fluid, 1 fixed boundary, 2 moving boundary),
    ``body`` (moving-body index for kind 2, else -1). ``domain``: (x_min, x_max, z_min, z_max)
    box a fluid particle must stay in. Arrays are copied and converted once (float64,
    contiguous) here, so each compiled loop is compiled exactly once.
    """

    def __init__(self, particles: dict, options: SolverOptions, domain, n_bodies: int = 0,
                 threads: int | None = None, t0: float = 0.0):
        check_options(options)
        self.options = options
        self.threads = set_threads(threads)
        if self.threads > 1 and distinct_threads_seen() < 2:
            log.warning("numba runs prange on one thread although %d were asked for "
                        "(threading layer %s)", self.threads, numba.threading_layer())
        x = np.ascontiguousarray(particles["x"], dtype=np.float64).copy()
        n = x.size
        if n == 0:
            raise ValueError("particles: no particles")

        def arr(name, default, dtype):
            if name in particles and particles[name] is not None:
                a = np.ascontiguousarray(particles[name], dtype=dtype).copy()
                if a.shape != (n,):
                    raise ValueError(f"particles[{name!r}] has shape {a.shape}, expected ({n},)")
                return a
            return np.full(n, default, dtype=dtype)

        self.x = x
        self.z = arr("z", 0.0, np.float64)
        self.u = arr("u", 0.0, np.float64)
        self.w = arr("w", 0.0, np.float64)
        self.rho = arr("rho", options.rho0, np.float64)
        self.kind = arr("kind", L.FLUID, np.int8)
        self.body = arr("body", -1, np.int32)
        self.pid = np.arange(n, dtype=np.int64)
        if not set(np.unique(self.kind)) <= {L.FLUID, L.FIXED_BOUNDARY, L.MOVING_BOUNDARY}:
            raise ValueError("particles['kind']: allowed values 0 (fluid), 1 (fixed), 2 (moving)")
        moving = self.kind == L.MOVING_BOUNDARY
        if np.any(moving) and (self.body[moving].min() < 0 or self.body[moving].max() >= n_bodies):
            raise ValueError(f"particles['body'] of moving boundary particles must be in "
                             f"[0, n_bodies={n_bodies})")
        self.n_bodies = int(n_bodies)
        self.body_velocity = np.zeros((max(n_bodies, 1), 2))
        self.domain = tuple(float(v) for v in domain)
        self.fp, self.ip = pack_parameters(options, self.domain)
        self.t = float(t0)
        self.steps = 0
        self.force_evaluations = 0
        self.pair_interactions = 0.0
        self.last_dt = float("nan")
        n_cells = int(self.ip[L.I_NCX] * self.ip[L.I_NCZ])
        f = lambda: np.zeros(n)  # noqa: E731
        self.tau_xx, self.tau_xz, self.tau_zz = f(), f(), f()
        # Verlet's phi^{n-1} (one element each when another integrator runs)
        nv = n if options.integrator == "verlet" else 1
        self.u_m1, self.w_m1, self.rho_m1 = np.zeros(nv), np.zeros(nv), np.zeros(nv)
        self._ws = dict(
            x0=f(), z0=f(), u0=f(), w0=f(), rho0_arr=f(), ax=f(), az=f(), drho=f(),
            u_xsph=f(), w_xsph=f(), tau_xx_new=f(), tau_xz_new=f(), tau_zz_new=f(),
            p_over_rho2=f(), n_neighbours=np.zeros(n, np.int64), mu_max=f(), visc_total=f(),
            flag=np.zeros(n, np.int8), cell_id=np.zeros(n, np.int64),
            cell_start=np.zeros(n_cells + 1, np.int64), order=np.zeros(n, np.int64),
            tmp_i8=np.zeros(n, np.int8), tmp_i32=np.zeros(n, np.int32),
            tmp_i64=np.zeros(n, np.int64))
        self._istatus = np.zeros(L.N_ISTATUS, np.int64)
        self._fstatus = np.zeros(L.N_FSTATUS)
        self._check_inside_domain()
        self._sort()

    # ------------------------------------------------------------------ state
    @property
    def n_particles(self):
        return self.x.size

    @property
    def n_fluid(self):
        return int(np.count_nonzero(self.kind == L.FLUID))

    def _check_inside_domain(self):
        fl = self.kind == L.FLUID
        x0, x1, z0, z1 = self.domain
        out = fl & ~((self.x >= x0) & (self.x <= x1) & (self.z >= z0) & (self.z <= z1))
        if np.any(out):
            i = int(np.flatnonzero(out)[0])
            raise ValueError(f"particle {i} at (x={self.x[i]:.6g}, z={self.z[i]:.6g}) m is outside "
                             f"the domain x in [{x0}, {x1}], z in [{z0}, {z1}]")

    def _sort(self):
        ws = self._ws
        bad = L.sort_by_cell(self.x, self.z, self.u, self.w, self.rho, ws["p_over_rho2"],
                             self.kind, self.body, self.pid, self.tau_xx, self.tau_xz,
                             self.tau_zz, self.fp, self.ip, ws["cell_id"], ws["cell_start"],
                             ws["order"], ws["x0"], ws["z0"], ws["u0"], ws["w0"],
                             ws["rho0_arr"], ws["ax"], ws["az"], ws["drho"], ws["u_xsph"],
                             ws["tmp_i8"], ws["tmp_i32"], ws["tmp_i64"])
        if bad >= 0:
            raise ValueError(f"particle {bad} at (x={self.x[bad]:.6g}, z={self.z[bad]:.6g}) m is "
                             f"outside the cell grid")

    def set_body_velocity(self, body: int, u: float, w: float = 0.0):
        """Prescribed velocity [m/s] of moving boundary body ``body`` from the next advance on."""
        if not 0 <= body < self.n_bodies:
            raise ValueError(f"body = {body}: allowed 0..{self.n_bodies - 1}")
        self.body_velocity[body, 0] = u
        self.body_velocity[body, 1] = w

    def state(self, order_by_id=True):
        """Copy of the particle state as a dict of arrays (in original particle order)."""
        idx = np.argsort(self.pid) if order_by_id else slice(None)
        p = {k: getattr(self, k)[idx].copy() for k in ("x", "z", "u", "w", "rho", "kind", "body")}
        opt = self.options
        p["p"] = opt.tait_b * ((p["rho"] / opt.rho0) ** opt.gamma - 1.0)
        p["pid"] = self.pid[idx].copy()
        return p

    def health_summary(self):
        fl = self.kind == L.FLUID
        speed = np.sqrt(self.u[fl] ** 2 + self.w[fl] ** 2)
        return dict(max_speed=float(speed.max()) if speed.size else 0.0,
                    rho_min=float(self.rho[fl].min()), rho_max=float(self.rho[fl].max()))

    # ------------------------------------------------------------------ stepping
    def advance(self, n_steps: int = 2**62, t_stop: float = math.inf) -> float:
        """Run the compiled loop for up to ``n_steps`` steps or until ``t_stop`` (hit exactly);
        raise :class:`HealthError` on a failed health check. Returns the new time."""
        ws = self._ws
        steps_before = self.steps
        old_chunk = numba.set_parallel_chunksize(L.PARALLEL_CHUNK)
        try:
            t = L.advance(int(n_steps), float(self.t), float(t_stop), self.x, self.z, self.u, self.w,
                          self.rho, self.kind, self.body, self.pid, self.tau_xx, self.tau_xz,
                          self.tau_zz, self.body_velocity, self.fp, self.ip,
                          ws["x0"], ws["z0"], ws["u0"], ws["w0"], ws["rho0_arr"], ws["ax"],
                          ws["az"], ws["drho"], ws["u_xsph"], ws["w_xsph"], ws["tau_xx_new"],
                          ws["tau_xz_new"], ws["tau_zz_new"], ws["p_over_rho2"],
                          ws["n_neighbours"], ws["mu_max"], ws["visc_total"], ws["flag"],
                          ws["cell_id"], ws["cell_start"], ws["order"], ws["tmp_i8"],
                          ws["tmp_i32"], ws["tmp_i64"], self.u_m1, self.w_m1, self.rho_m1,
                          self._istatus, self._fstatus)
        finally:
            numba.set_parallel_chunksize(old_chunk)
        ist, fst = self._istatus, self._fstatus
        self.t = float(t)
        self.steps += int(ist[L.S_STEPS_DONE])
        self.force_evaluations += int(ist[L.S_EVALS_DONE])
        self.pair_interactions += float(fst[L.S_PAIRS])
        if ist[L.S_STEPS_DONE] > 0:
            self.last_dt = float(fst[L.S_DT])
        if ist[L.S_CODE] != L.OK:
            self._raise_health(steps_before + int(self._istatus[L.S_STEP]) + 1)
        return self.t

    def _raise_health(self, step):
        ist, fst = self._istatus, self._fstatus
        code = int(ist[L.S_CODE])
        i = int(ist[L.S_INDEX])
        pid = int(self.pid[i])
        kind = {0: "fluid", 1: "fixed boundary", 2: "moving boundary"}[int(self.kind[i])]
        value = float(fst[L.S_VALUE])
        if code == L.ERR_DENSITY:
            what = (f"density {value:.6g} kg/m3 (rho/rho0 - 1 = {value / self.options.rho0 - 1:+.4f},"
                    f" allowed +-{self.options.density_band})")
        elif code == L.ERR_LEFT_DOMAIN:
            x0, x1, z0, z1 = self.domain
            what = f"coordinate {value:.6g} m outside the domain x [{x0}, {x1}], z [{z0}, {z1}] m"
        elif code == L.ERR_DT_FLOOR:
            what = (f"dt = {value:.4g} s below the floor {self.fp[L.F_DT_MIN]:.4g} s (particle "
                    f"with the largest acceleration named)")
        elif code == L.ERR_MOVED_TOO_FAR:
            what = f"transport speed {value:.6g} m/s"
        else:
            what = "value non-finite"
        msg = (f"WCSPH health check failed: {HEALTH_NAMES[code]} at step {step} "
               f"(t = {fst[L.S_TIME]:.6g} s): {kind} particle {pid} at "
               f"(x={self.x[i]:.6g}, z={self.z[i]:.6g}) m, u=({self.u[i]:.4g}, {self.w[i]:.4g}) "
               f"m/s: {what}")
        raise HealthError(msg, code=code, step=step, time=float(fst[L.S_TIME]), particle=pid,
                          position=(float(self.x[i]), float(self.z[i])), value=value)

    def run(self, t_end: float, callback=None, callback_interval: float | None = None,
            progress=None):
        """Advance to ``t_end``. ``callback(sim)`` is called now, at every multiple of
        ``callback_interval`` after the current time (hit exactly) and at ``t_end``;
        ``progress`` (a :class:`~fluid_stage.progress.Progress`) is updated after each call."""
        tol = 1e-9 * max(1.0, abs(t_end))
        next_cb = math.inf
        if callback is not None:
            callback(self)
            next_cb = self.t + callback_interval if callback_interval else math.inf
        chunk = 20
        while self.t < t_end - tol:
            t_stop = min(t_end, next_cb)
            w0 = time.perf_counter()
            s0 = self.steps
            self.advance(chunk, t_stop)
            wall = time.perf_counter() - w0
            if self.steps > s0:   # aim at ~0.5 s of wall per compiled call
                chunk = int(min(max(chunk * 0.5 / max(wall, 1e-4), 1), 100000))
            if progress is not None:
                progress.update(self)
            if callback is not None and self.t >= next_cb - tol and self.t < t_end - tol:
                callback(self)
                next_cb += callback_interval
        if callback is not None:
            callback(self)

    # ------------------------------------------------------------------ probes
    def interpolate_grid(self, grid_x, grid_z, min_fraction=0.1):
        """Shepard-normalised (u, w) and fluid_fraction on the regular grid (z, x):
        arrays of shape (nz, nx). u = w = 0 where fluid_fraction < min_fraction."""
        gx = np.ascontiguousarray(grid_x, dtype=np.float64)
        gz = np.ascontiguousarray(grid_z, dtype=np.float64)
        u = np.zeros((gz.size, gx.size))
        w = np.zeros_like(u)
        frac = np.zeros_like(u)
        L.interpolate_grid(self.x, self.z, self.u, self.w, self.rho, self.kind,
                           self._ws["cell_start"], self.fp, self.ip, gx, gz, float(min_fraction),
                           u, w, frac)
        return u, w, frac

    def surface_height(self, gauge_x, z_bottom=None, z_top=None, dz_sample=None, threshold=0.5,
                       from_bottom=False):
        """Free-surface height z_s [m] at each gauge x (kernel-sum threshold 0.5, scanned down
        from z_top in steps of dp/4, or with ``from_bottom`` up from z_bottom + 2h: the top of
        the water column connected to the bed, blind to splashes above it); NaN where dry.
        The elevation is z_s - still water level."""
        gx = np.ascontiguousarray(np.atleast_1d(gauge_x), dtype=np.float64)
        out = np.empty(gx.size)
        z0 = self.domain[2] if z_bottom is None else z_bottom
        z1 = self.domain[3] if z_top is None else z_top
        dz = 0.25 * self.options.dp if dz_sample is None else dz_sample
        L.surface_height(self.x, self.z, self.rho, self.kind, self._ws["cell_start"], self.fp,
                         self.ip, gx, float(z0), float(z1), float(dz), float(threshold),
                         bool(from_bottom), out)
        return out
