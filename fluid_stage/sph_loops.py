"""Compiled loops of the WCSPH solver: cell sort, force evaluation, time stepping, probes.

Everything here is numba in gather form: each particle owns its sums and reads its neighbours,
so ``prange`` never races and the result does not depend on the thread count.

Layout of the particle state (structure of arrays, float64, kept sorted by cell):
``x, z`` position [m], ``u, w`` velocity [m/s], ``rho`` density [kg/m3], ``kind`` (int8:
:data:`FLUID`, :data:`FIXED_BOUNDARY`, :data:`MOVING_BOUNDARY`), ``body`` (int32, index into
``body_velocity`` for moving boundary particles, -1 otherwise), ``pid`` (int64 original index),
``tau_xx, tau_xz, tau_zz`` SPS stress / rho^2 of the previous force evaluation.

Neighbour search: square cells of side ``cell_size = (2h + margin)/reach`` in row-major
(z-row, x) order, particles counting-sorted by cell at the start of every step; the ``2*reach+1``
cells of a row around a particle are contiguous in memory. The ``margin`` covers the motion
of particles between the sort and the second force evaluation of the step (guarded).

Parameters are passed as two arrays ``fp`` (float64) and ``ip`` (int64) indexed by the
constants below; :func:`fluid_stage.simulation.pack_parameters` fills them.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ._jit import JIT, JIT_PARALLEL
from .kernels import kernel_gradient_factor, kernel_value, kernel_value_and_gradient_factor
from .physics import (artificial_viscosity_pi, density_diffusion_rate,
                      hydrostatic_density_difference, laminar_viscosity_factor,
                      sps_stress_over_rho2, tait_pressure, tait_sound_speed, time_step)

# particle kinds
FLUID = 0
FIXED_BOUNDARY = 1
MOVING_BOUNDARY = 2

# float parameters
F_H = 0              # smoothing length h [m]
F_MASS = 1           # particle mass [kg/m] (2D: rho0 dp^2)
F_RHO0 = 2
F_B = 3              # Tait stiffness B [Pa]
F_GAMMA = 4
F_C0 = 5             # reference sound speed [m/s]
F_GRAVITY = 6        # g [m/s2], acting in -z
F_NU0 = 7            # kinematic viscosity [m2/s]
F_ALPHA = 8          # artificial viscosity alpha
F_SPS_CS = 9         # Smagorinsky constant
F_SPS_CI = 10        # Blin constant C_I
F_SPACING = 11       # dp = Delta [m]
F_XSPH_EPS = 12
F_DELTA = 13         # density diffusion coefficient
F_CFL = 14
F_DT_MIN = 15        # time-step floor [s]
F_DENSITY_BAND = 16  # allowed |rho/rho0 - 1| for fluid
F_X_MIN = 17         # domain box for fluid particles [m]
F_X_MAX = 18
F_Z_MIN = 19
F_Z_MAX = 20
F_GRID_X0 = 21       # origin of the cell grid
F_GRID_Z0 = 22
F_CELL_SIZE = 23
F_ETA2 = 24          # (0.1 h)^2
F_MARGIN = 25        # allowed displacement since the last sort [m]
N_FPARAMS = 26

# integer parameters
I_KERNEL = 0         # 0 cubic, 1 wendland
I_VISCOSITY = 1      # 0 laminar+SPS, 1 artificial, 2 laminar
I_DIFFUSION = 2      # 0 none, 1 Molteni-Colagrossi 2009, 2 Fourtakas 2019
I_INTEGRATOR = 3     # 0 predictor-corrector (Monaghan 1995), 1 symplectic, 2 Verlet
I_NCX = 4
I_NCZ = 5
I_REACH = 6
I_VERLET_STEPS = 7   # Verlet: every this many steps one Euler step (Monaghan 1989; DualSPHysics 40)
N_IPARAMS = 8

INTEGRATOR_PC = 0
INTEGRATOR_SYMPLECTIC = 1
INTEGRATOR_VERLET = 2

VISC_LAMINAR_SPS = 0
VISC_ARTIFICIAL = 1
VISC_LAMINAR = 2

# health codes
OK = 0
ERR_NAN = 1
ERR_DENSITY = 2
ERR_LEFT_DOMAIN = 3
ERR_DT_FLOOR = 4
ERR_MOVED_TOO_FAR = 5

# status arrays returned by advance
S_CODE = 0
S_STEP = 1
S_INDEX = 2
S_STEPS_DONE = 3
S_EVALS_DONE = 4
S_VERLET_COUNT = 5   # steps since the last Euler step of the Verlet scheme (kept across calls)
N_ISTATUS = 6
S_TIME = 0
S_VALUE = 1
S_DT = 2
S_PAIRS = 3          # neighbour pairs summed over all force evaluations of the call
S_DT_MIN_SEEN = 4
S_DT_PREV = 5        # Verlet: the previous step's dt (kept across calls)
N_FSTATUS = 6


# =============================================================================================
# cell sort
# =============================================================================================
@njit(**JIT)
def cell_of(x, z, grid_x0, grid_z0, cell_size, ncx, ncz):
    """Row-major cell index of a point, or -1 outside the grid."""
    fx = (x - grid_x0) / cell_size
    fz = (z - grid_z0) / cell_size
    if not (fx >= 0.0 and fz >= 0.0):      # also catches NaN
        return -1
    ix = int(fx)
    iz = int(fz)
    if ix >= ncx or iz >= ncz:
        return -1
    return iz * ncx + ix


@njit(**JIT_PARALLEL)
def compute_cells(x, z, fp, ip, cell_id):
    """Cell index of every particle; returns the first particle outside the grid or -1."""
    n = x.size
    gx0 = fp[F_GRID_X0]
    gz0 = fp[F_GRID_Z0]
    s = fp[F_CELL_SIZE]
    ncx = ip[I_NCX]
    ncz = ip[I_NCZ]
    for a in prange(n):
        cell_id[a] = cell_of(x[a], z[a], gx0, gz0, s, ncx, ncz)
    bad = -1
    for a in range(n):
        if cell_id[a] < 0:
            bad = a
            break
    return bad


@njit(**JIT)
def counting_sort(cell_id, n_cells, cell_start, order):
    """Stable counting sort: order[i] = old index of the particle at new place i;
    cell_start[c]..cell_start[c+1] is the range of cell c."""
    n = cell_id.size
    cell_start[:] = 0
    for a in range(n):
        cell_start[cell_id[a] + 1] += 1
    for c in range(n_cells):
        cell_start[c + 1] += cell_start[c]
    # scatter with a running cursor (reuse cell_start shifted: cursor = start of each cell)
    cursor = cell_start[:-1].copy()
    for a in range(n):
        c = cell_id[a]
        order[cursor[c]] = a
        cursor[c] += 1


@njit(**JIT_PARALLEL)
def permute_state(order, x, z, u, w, rho, p_over_rho2, tau_xx, tau_xz, tau_zz, kind, body, pid,
                  t_x, t_z, t_u, t_w, t_rho, t_p, t_txx, t_txz, t_tzz, t_kind, t_body, t_pid):
    """Reorder the particle state by ``order`` in two parallel sweeps (gather into the
    scratch arrays ``t_*``, copy back)."""
    n = x.size
    for i in prange(n):
        j = order[i]
        t_x[i] = x[j]
        t_z[i] = z[j]
        t_u[i] = u[j]
        t_w[i] = w[j]
        t_rho[i] = rho[j]
        t_p[i] = p_over_rho2[j]
        t_txx[i] = tau_xx[j]
        t_txz[i] = tau_xz[j]
        t_tzz[i] = tau_zz[j]
        t_kind[i] = kind[j]
        t_body[i] = body[j]
        t_pid[i] = pid[j]
    for i in prange(n):
        x[i] = t_x[i]
        z[i] = t_z[i]
        u[i] = t_u[i]
        w[i] = t_w[i]
        rho[i] = t_rho[i]
        p_over_rho2[i] = t_p[i]
        tau_xx[i] = t_txx[i]
        tau_xz[i] = t_txz[i]
        tau_zz[i] = t_tzz[i]
        kind[i] = t_kind[i]
        body[i] = t_body[i]
        pid[i] = t_pid[i]


@njit(**JIT)
def sort_by_cell(x, z, u, w, rho, p_over_rho2, kind, body, pid, tau_xx, tau_xz, tau_zz,
                 fp, ip, cell_id, cell_start, order, s1, s2, s3, s4, s5, s6, s7, s8, s9,
                 tmp_i8, tmp_i32, tmp_i64):
    """Sort the particle state by cell (``s1..s9``: float scratch arrays); returns the
    (pre-sort) index of a particle outside the cell grid, or -1."""
    bad = compute_cells(x, z, fp, ip, cell_id)
    if bad >= 0:
        return bad
    return sort_by_known_cells(x, z, u, w, rho, p_over_rho2, kind, body, pid, tau_xx, tau_xz,
                               tau_zz, ip, cell_id, cell_start, order, s1, s2, s3, s4, s5, s6,
                               s7, s8, s9, tmp_i8, tmp_i32, tmp_i64)


@njit(**JIT)
def sort_by_known_cells(x, z, u, w, rho, p_over_rho2, kind, body, pid, tau_xx, tau_xz, tau_zz,
                        ip, cell_id, cell_start, order, s1, s2, s3, s4, s5, s6, s7, s8, s9,
                        tmp_i8, tmp_i32, tmp_i64):
    """As :func:`sort_by_cell` with ``cell_id`` already computed (by the last full step)."""
    for a in range(cell_id.size):
        if cell_id[a] < 0:
            return a
    counting_sort(cell_id, ip[I_NCX] * ip[I_NCZ], cell_start, order)
    permute_state(order, x, z, u, w, rho, p_over_rho2, tau_xx, tau_xz, tau_zz, kind, body, pid,
                  s1, s2, s3, s4, s5, s6, s7, s8, s9, tmp_i8, tmp_i32, tmp_i64)
    return -1


@njit(**JIT_PARALLEL)
def update_pressure_term(rho, fp, p_over_rho2):
    """P/rho^2 with P from Eq. 10, for all particles."""
    rho0 = fp[F_RHO0]
    stiffness_b = fp[F_B]
    gamma = fp[F_GAMMA]
    for a in prange(rho.size):
        p_over_rho2[a] = tait_pressure(rho[a], rho0, stiffness_b, gamma) / (rho[a] * rho[a])


# =============================================================================================
# force evaluation (Eqs. 8, 9, 11 and the SPS stress, Eqs. 3-4)
# =============================================================================================
@njit(**JIT_PARALLEL)
def evaluate_rates(x, z, u, w, rho, kind, tau_xx, tau_xz, tau_zz, cell_start, fp, ip,
                   ax, az, drho, u_xsph, w_xsph, tau_xx_new, tau_xz_new, tau_zz_new,
                   p_over_rho2, n_neighbours, mu_max, visc_total):
    """One force evaluation at the current state (``p_over_rho2`` must be up to date).

    Returns the maxima of the time-step criteria over fluid particles (sound speed,
    |h v.r/(r^2+eta^2)|, |a|, nu0 + nu_t) and the number of neighbour pairs (gather count).

    Outputs per particle: acceleration (ax, az) incl. gravity, d rho/dt, XSPH transport velocity
    (u_xsph, w_xsph), the SPS stress from this evaluation's velocity gradient (used by the next
    evaluation, as in DualSPHysics), neighbour count, max |h v.r/(r^2+eta^2)| and nu0 + nu_t.
    Boundary particles get only d rho/dt from their fluid neighbours (dynamic boundary
    condition, Crespo et al. 2007).
    """
    n = x.size
    h = fp[F_H]
    mass = fp[F_MASS]
    rho0 = fp[F_RHO0]
    stiffness_b = fp[F_B]
    gamma = fp[F_GAMMA]
    c0 = fp[F_C0]
    gravity = fp[F_GRAVITY]
    nu0 = fp[F_NU0]
    alpha = fp[F_ALPHA]
    sps_cs = fp[F_SPS_CS]
    sps_ci = fp[F_SPS_CI]
    spacing = fp[F_SPACING]
    eps = fp[F_XSPH_EPS]
    delta = fp[F_DELTA]
    eta2 = fp[F_ETA2]
    gx0 = fp[F_GRID_X0]
    gz0 = fp[F_GRID_Z0]
    cs = fp[F_CELL_SIZE]
    kid = ip[I_KERNEL]
    visc = ip[I_VISCOSITY]
    diffusion = ip[I_DIFFUSION]
    ncx = ip[I_NCX]
    ncz = ip[I_NCZ]
    reach = ip[I_REACH]
    support2 = 4.0 * h * h
    use_sps = visc == VISC_LAMINAR_SPS
    use_laminar = visc == VISC_LAMINAR_SPS or visc == VISC_LAMINAR
    use_av = visc == VISC_ARTIFICIAL
    use_xsph = eps != 0.0
    rho_max = 0.0
    mu_all = 0.0
    a2_max = 0.0
    visc_max = 0.0
    pairs = 0

    for a in prange(n):
        xa = x[a]
        za = z[a]
        ua = u[a]
        wa = w[a]
        rhoa = rho[a]
        ka = kind[a]
        fx = (xa - gx0) / cs
        fz = (za - gz0) / cs
        if not (abs(fx) < 1.0e9 and abs(fz) < 1.0e9):
            # a non-finite (or absurd) position, e.g. a NaN velocity moved by the symplectic
            # predictor: float -> int of it is undefined (it crashed a test run with a segfault),
            # so give the particle no neighbours; the step's health check reports it
            fx = -1.0e9
            fz = -1.0e9
        ix = int(fx)
        iz = int(fz)
        ix0 = max(ix - reach, 0)
        ix1 = min(ix + reach, ncx - 1)
        iz0 = max(iz - reach, 0)
        iz1 = min(iz + reach, ncz - 1)
        count = 0
        sum_drho = 0.0
        if ka != FLUID:
            # dynamic boundary particle: continuity from fluid neighbours only (Eq. 8)
            for rz in range(iz0, iz1 + 1):
                b_start = cell_start[rz * ncx + ix0]
                b_end = cell_start[rz * ncx + ix1 + 1]
                for b in range(b_start, b_end):
                    if kind[b] != FLUID:
                        continue
                    dx = xa - x[b]
                    dz = za - z[b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    r = math.sqrt(r2)
                    F = kernel_gradient_factor(kid, r, h)
                    sum_drho += mass * ((ua - u[b]) * dx + (wa - w[b]) * dz) * F
                    count += 1
            ax[a] = 0.0
            az[a] = 0.0
            drho[a] = sum_drho
            u_xsph[a] = ua
            w_xsph[a] = wa
            tau_xx_new[a] = 0.0
            tau_xz_new[a] = 0.0
            tau_zz_new[a] = 0.0
            n_neighbours[a] = count
            mu_max[a] = 0.0
            visc_total[a] = 0.0
            pairs += count
            continue

        pa = p_over_rho2[a]
        txx_a = tau_xx[a]
        txz_a = tau_xz[a]
        tzz_a = tau_zz[a]
        ca = tait_sound_speed(rhoa, rho0, c0, gamma)
        sum_ax = 0.0
        sum_az = 0.0
        sum_xu = 0.0
        sum_xw = 0.0
        g_uxx = 0.0
        g_uxz = 0.0
        g_wxx = 0.0
        g_wxz = 0.0
        max_mu = 0.0
        for rz in range(iz0, iz1 + 1):
            b_start = cell_start[rz * ncx + ix0]
            b_end = cell_start[rz * ncx + ix1 + 1]
            for b in range(b_start, b_end):
                dx = xa - x[b]
                dz = za - z[b]
                r2 = dx * dx + dz * dz
                if r2 >= support2 or b == a:
                    continue
                count += 1
                r = math.sqrt(r2)
                wk, F = kernel_value_and_gradient_factor(kid, r, h)
                rhob = rho[b]
                du = ua - u[b]
                dw = wa - w[b]
                vr = du * dx + dw * dz
                fluid_b = kind[b] == FLUID
                # continuity, Eq. 8
                sum_drho += mass * vr * F
                # pressure, Eq. 9 first term
                pres = -mass * (pa + p_over_rho2[b]) * F
                sum_ax += pres * dx
                sum_az += pres * dz
                inv_re = 1.0 / (r2 + eta2)
                inv_rho_sum = 1.0 / (rhoa + rhob)
                mu = h * vr * inv_re
                if -mu > max_mu:
                    max_mu = -mu
                if use_laminar:
                    # Lo & Shao laminar term, Eq. 9 second term
                    lam = mass * laminar_viscosity_factor(nu0, inv_rho_sum, r2, F, inv_re)
                    sum_ax += lam * du
                    sum_az += lam * dw
                if use_av:
                    cb = tait_sound_speed(rhob, rho0, c0, gamma)
                    pi_ab = artificial_viscosity_pi(alpha, 0.5 * (ca + cb), 2.0 * inv_rho_sum,
                                                    h, vr, inv_re)
                    sum_ax -= mass * pi_ab * F * dx
                    sum_az -= mass * pi_ab * F * dz
                if use_sps:
                    # SPS stress divergence, Eq. 9 third term (tau/rho^2 stored; boundary tau = 0)
                    sxx = txx_a + tau_xx[b]
                    sxz = txz_a + tau_xz[b]
                    szz = tzz_a + tau_zz[b]
                    sum_ax += mass * (sxx * dx + sxz * dz) * F
                    sum_az += mass * (sxz * dx + szz * dz) * F
                    # velocity gradient for the next SPS stress: du_i/dx_j = sum V_b (u_b-u_a)_i dW/dx_j
                    vol_f = mass / rhob * F
                    g_uxx -= vol_f * du * dx
                    g_uxz -= vol_f * du * dz
                    g_wxx -= vol_f * dw * dx
                    g_wxz -= vol_f * dw * dz
                if fluid_b:
                    if use_xsph:
                        # XSPH, Eq. 11
                        coef = 2.0 * eps * mass * wk * inv_rho_sum      # rho_bar = (rho_a+rho_b)/2
                        sum_xu -= coef * du
                        sum_xw -= coef * dw
                    if diffusion != 0:
                        drho_ba = rhob - rhoa
                        if diffusion == 2:
                            drho_ba -= hydrostatic_density_difference(rho0, stiffness_b, gamma,
                                                                      gravity, dz)
                        sum_drho += density_diffusion_rate(delta, h, c0, mass / rhob, drho_ba,
                                                           r2, F, inv_re)
        ax[a] = sum_ax
        az[a] = sum_az - gravity
        drho[a] = sum_drho
        u_xsph[a] = ua + sum_xu
        w_xsph[a] = wa + sum_xw
        n_neighbours[a] = count
        mu_max[a] = max_mu
        if use_sps:
            txx, txz, tzz, nu_t = sps_stress_over_rho2(g_uxx, g_uxz, g_wxx, g_wxz, rhoa,
                                                       sps_cs, sps_ci, spacing)
            tau_xx_new[a] = txx
            tau_xz_new[a] = txz
            tau_zz_new[a] = tzz
            nu_a = nu0 + nu_t
        else:
            tau_xx_new[a] = 0.0
            tau_xz_new[a] = 0.0
            tau_zz_new[a] = 0.0
            nu_a = nu0 if use_laminar else 0.0
        visc_total[a] = nu_a
        # reductions for the time step (exact: maxima; the pair count is an integer sum)
        pairs += count
        rho_max = max(rho_max, rhoa)
        mu_all = max(mu_all, max_mu)
        a2_max = max(a2_max, sum_ax * sum_ax + (sum_az - gravity) * (sum_az - gravity))
        visc_max = max(visc_max, nu_a)
    # c grows with rho (Eq. 10): the largest sound speed is that of the densest fluid particle
    c_max = tait_sound_speed(rho_max, rho0, c0, gamma) if rho_max > 0.0 else c0
    return c_max, mu_all, math.sqrt(a2_max), visc_max, pairs


# =============================================================================================
# time integration
# =============================================================================================
@njit(**JIT_PARALLEL)
def first_half_step(dt, x, z, u, w, rho, kind, x0, z0, u0, w0, rho0_arr,
                    ax, az, drho, u_xsph, w_xsph, tau_xx, tau_xz, tau_zz,
                    tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2, fp, flag):
    """Half step to t + dt/2 from the rates at t (the predictor of both schemes):
    v* = v + dt/2 a, rho* = rho + dt/2 drho, r* = r + dt/2 v_xsph (boundaries: prescribed v).
    Also takes over the new SPS stress and updates P/rho^2 (Eq. 10)."""
    n = x.size
    half = 0.5 * dt
    rho_ref = fp[F_RHO0]
    stiffness_b = fp[F_B]
    gamma = fp[F_GAMMA]
    margin = fp[F_MARGIN]
    for a in prange(n):
        x0[a] = x[a]
        z0[a] = z[a]
        u0[a] = u[a]
        w0[a] = w[a]
        rho0_arr[a] = rho[a]
        tau_xx[a] = tau_xx_new[a]
        tau_xz[a] = tau_xz_new[a]
        tau_zz[a] = tau_zz_new[a]
        flag[a] = OK
        if kind[a] == FLUID:
            u[a] = u0[a] + half * ax[a]
            w[a] = w0[a] + half * az[a]
            r = rho0_arr[a] + half * drho[a]
            dxa = half * u_xsph[a]
            dza = half * w_xsph[a]
            if not (abs(dxa) <= margin and abs(dza) <= margin):
                flag[a] = ERR_MOVED_TOO_FAR
            x[a] = x0[a] + dxa
            z[a] = z0[a] + dza
        else:
            r = rho0_arr[a] + half * drho[a]
            r = r if r > rho_ref else rho_ref   # DBC: no suction at walls (DualSPHysics)
            if kind[a] == MOVING_BOUNDARY:
                x[a] = x0[a] + half * u[a]
                z[a] = z0[a] + half * w[a]
        rho[a] = r
        p_over_rho2[a] = tait_pressure(r, rho_ref, stiffness_b, gamma) / (r * r)


@njit(**JIT)
def fluid_health(xa, za, ua, wa, ra, xmin, xmax, zmin, zmax, rho_ref, band):
    """Health code of a fluid particle after a step: NaN/inf, outside the domain box, density
    outside rho0 (1 +- band), in that order (OK = 0)."""
    if not (math.isfinite(xa) and math.isfinite(za) and math.isfinite(ua)
            and math.isfinite(wa) and math.isfinite(ra)):
        return ERR_NAN
    if xa < xmin or xa > xmax or za < zmin or za > zmax:
        return ERR_LEFT_DOMAIN
    if abs(ra / rho_ref - 1.0) > band:
        return ERR_DENSITY
    return OK


@njit(**JIT_PARALLEL)
def second_half_step(dt, x, z, u, w, rho, kind, x0, z0, u0, w0, rho0_arr,
                     ax, az, drho, u_xsph, w_xsph, tau_xx, tau_xz, tau_zz,
                     tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2, cell_id, fp, ip, flag):
    """Complete the step from the rates at t + dt/2 and compute the cell index of every
    particle for the next sort (-1 outside the cell grid).

    Predictor-corrector (Monaghan 1995, as SPHysics): phi^{n+1/2} = phi^n + dt/2 R^{n+1/2},
    phi^{n+1} = 2 phi^{n+1/2} - phi^n, i.e. phi^{n+1} = phi^n + dt R^{n+1/2}.
    Symplectic (DualSPHysics): v^{n+1} = v^n + dt a^{n+1/2};
    r^{n+1} = r^{n+1/2} + dt/2 (v^{n+1} + v_xsph^{n+1/2} - v^{n+1/2});
    rho^{n+1} = rho^n (2 - e)/(2 + e), e = -dt drho^{n+1/2}/rho^{n+1/2}.
    Sets flag[a] for NaN, density out of band, leaving the domain.
    """
    n = x.size
    rho_ref = fp[F_RHO0]
    stiffness_b = fp[F_B]
    gamma = fp[F_GAMMA]
    band = fp[F_DENSITY_BAND]
    xmin = fp[F_X_MIN]
    xmax = fp[F_X_MAX]
    zmin = fp[F_Z_MIN]
    zmax = fp[F_Z_MAX]
    symplectic = ip[I_INTEGRATOR] == 1
    gx0 = fp[F_GRID_X0]
    gz0 = fp[F_GRID_Z0]
    cs = fp[F_CELL_SIZE]
    ncx = ip[I_NCX]
    ncz = ip[I_NCZ]
    for a in prange(n):
        tau_xx[a] = tau_xx_new[a]
        tau_xz[a] = tau_xz_new[a]
        tau_zz[a] = tau_zz_new[a]
        if kind[a] == FLUID:
            if symplectic:
                u_half = u[a]
                w_half = w[a]
                un = u0[a] + dt * ax[a]
                wn = w0[a] + dt * az[a]
                x[a] = x[a] + 0.5 * dt * (un + u_xsph[a] - u_half)
                z[a] = z[a] + 0.5 * dt * (wn + w_xsph[a] - w_half)
                u[a] = un
                w[a] = wn
                e = -dt * drho[a] / rho[a]
                ra = rho0_arr[a] * (2.0 - e) / (2.0 + e)
            else:
                u[a] = u0[a] + dt * ax[a]
                w[a] = w0[a] + dt * az[a]
                x[a] = x0[a] + dt * u_xsph[a]
                z[a] = z0[a] + dt * w_xsph[a]
                ra = rho0_arr[a] + dt * drho[a]
            rho[a] = ra
            xa = x[a]
            za = z[a]
            if flag[a] == OK:
                flag[a] = fluid_health(xa, za, u[a], w[a], ra, xmin, xmax, zmin, zmax,
                                       rho_ref, band)
        else:
            if symplectic:
                e = -dt * drho[a] / rho[a]
                ra = rho0_arr[a] * (2.0 - e) / (2.0 + e)
            else:
                ra = rho0_arr[a] + dt * drho[a]
            ra = ra if ra > rho_ref else rho_ref
            rho[a] = ra
            if kind[a] == MOVING_BOUNDARY:
                x[a] = x0[a] + dt * u[a]
                z[a] = z0[a] + dt * w[a]
            if not math.isfinite(ra):
                flag[a] = ERR_NAN
        p_over_rho2[a] = tait_pressure(ra, rho_ref, stiffness_b, gamma) / (ra * ra)
        cell_id[a] = cell_of(x[a], z[a], gx0, gz0, cs, ncx, ncz)


@njit(**JIT_PARALLEL)
def verlet_step(dt, dt_leap, euler, x, z, u, w, rho, kind, u_m1, w_m1, rho_m1,
                ax, az, drho, u_xsph, w_xsph, tau_xx, tau_xz, tau_zz,
                tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2, cell_id, fp, ip, flag):
    """One step of the Verlet scheme (Verlet 1967; Monaghan 1989; DualSPHysics'
    ``StepAlgorithm`` 1): one force evaluation per step, from the rates at t^n,

        v^{n+1} = v^{n-1} + (dt_{n-1} + dt_n) a^n,  rho^{n+1} = rho^{n-1} + (dt_{n-1} + dt_n) drho^n,
        r^{n+1} = r^n + dt_n v_xsph^n + dt_n^2/2 a^n,

    and, when ``euler`` (every ``verlet_steps`` steps and on the first), the first-order
    v^{n+1} = v^n + dt a^n, rho^{n+1} = rho^n + dt drho^n that decouples the odd and even
    sequences of the leapfrog. ``u_m1, w_m1, rho_m1`` hold phi^{n-1} on entry and phi^n on
    exit. ``dt_leap`` = dt_{n-1} + dt_n is the centred difference over unequal steps (2 dt for
    equal ones, DualSPHysics' form): a step shortened to land on an output time would otherwise
    kick the next leapfrog step by a whole extra dt a^n (a flume chunk ends every ~10 steps;
    with 2 dt the standing-wave flume blew up within 0.2 s). Boundaries: density as the
    fluid, clipped at rho0 (no suction); moving boundaries at the prescribed velocity. Takes
    over the SPS stress of this evaluation, updates P/rho^2 and the cell index, sets the
    health flags (as :func:`second_half_step`)."""
    n = x.size
    rho_ref = fp[F_RHO0]
    stiffness_b = fp[F_B]
    gamma = fp[F_GAMMA]
    band = fp[F_DENSITY_BAND]
    margin = fp[F_MARGIN]
    xmin = fp[F_X_MIN]
    xmax = fp[F_X_MAX]
    zmin = fp[F_Z_MIN]
    zmax = fp[F_Z_MAX]
    gx0 = fp[F_GRID_X0]
    gz0 = fp[F_GRID_Z0]
    cs = fp[F_CELL_SIZE]
    ncx = ip[I_NCX]
    ncz = ip[I_NCZ]
    two_dt = dt_leap
    half_dt2 = 0.5 * dt * dt
    for a in prange(n):
        tau_xx[a] = tau_xx_new[a]
        tau_xz[a] = tau_xz_new[a]
        tau_zz[a] = tau_zz_new[a]
        flag[a] = OK
        un = u[a]
        wn = w[a]
        rn = rho[a]
        if kind[a] == FLUID:
            if euler:
                u[a] = un + dt * ax[a]
                w[a] = wn + dt * az[a]
                ra = rn + dt * drho[a]
            else:
                u[a] = u_m1[a] + two_dt * ax[a]
                w[a] = w_m1[a] + two_dt * az[a]
                ra = rho_m1[a] + two_dt * drho[a]
            dxa = dt * u_xsph[a] + half_dt2 * ax[a]
            dza = dt * w_xsph[a] + half_dt2 * az[a]
            x[a] = x[a] + dxa
            z[a] = z[a] + dza
            rho[a] = ra
            xa = x[a]
            za = z[a]
            code = fluid_health(xa, za, u[a], w[a], ra, xmin, xmax, zmin, zmax, rho_ref, band)
            if code == ERR_NAN or (abs(dxa) <= margin and abs(dza) <= margin):
                flag[a] = code
            else:
                flag[a] = ERR_MOVED_TOO_FAR
        else:
            if euler:
                ra = rn + dt * drho[a]
            else:
                ra = rho_m1[a] + two_dt * drho[a]
            ra = ra if ra > rho_ref else rho_ref
            rho[a] = ra
            if kind[a] == MOVING_BOUNDARY:
                x[a] = x[a] + dt * un
                z[a] = z[a] + dt * wn
            if not math.isfinite(ra):
                flag[a] = ERR_NAN
        u_m1[a] = un
        w_m1[a] = wn
        rho_m1[a] = rn
        p_over_rho2[a] = tait_pressure(ra, rho_ref, stiffness_b, gamma) / (ra * ra)
        cell_id[a] = cell_of(x[a], z[a], gx0, gz0, cs, ncx, ncz)


@njit(**JIT_PARALLEL)
def permute_three(order, a1, a2, a3, t1, t2, t3):
    """Reorder three more float arrays by ``order`` (the Verlet phi^{n-1})."""
    n = a1.size
    for i in prange(n):
        j = order[i]
        t1[i] = a1[j]
        t2[i] = a2[j]
        t3[i] = a3[j]
    for i in prange(n):
        a1[i] = t1[i]
        a2[i] = t2[i]
        a3[i] = t3[i]


@njit(**JIT)
def first_flagged(flag):
    for a in range(flag.size):
        if flag[a] != OK:
            return a
    return -1


# prange iterations handed out at a time (set around advance by Simulation.advance, from
# Python: inside jitted code set_parallel_chunksize would make advance uncachable). Dynamic
# chunks balance the cheap boundary rows against the fluid.
PARALLEL_CHUNK = 512


@njit(**JIT)
def advance(n_steps, t, t_stop, x, z, u, w, rho, kind, body, pid, tau_xx, tau_xz, tau_zz,
            body_velocity, fp, ip,
            x0, z0, u0, w0, rho0_arr, ax, az, drho, u_xsph, w_xsph,
            tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2, n_neighbours, mu_max,
            visc_total, flag, cell_id, cell_start, order, tmp_i8, tmp_i32, tmp_i64,
            u_m1, w_m1, rho_m1, istatus, fstatus):
    """Run up to ``n_steps`` steps or until ``t >= t_stop``; return the new time.

    Moving boundary particles take the velocity ``body_velocity[body]`` (held for the call).
    Every step: sort by cell, rates at t, dt (Monaghan & Kos 1999), half step, rates at
    t + dt/2, full step, health scan (predictor-corrector, symplectic); or sort, rates at t, dt,
    :func:`verlet_step`, health scan (Verlet: one force evaluation per step; ``u_m1, w_m1,
    rho_m1`` carry phi^{n-1}, ``istatus[S_VERLET_COUNT]`` the steps since the last Euler
    step). The last step is shortened to land exactly on ``t_stop``.
    On a failed health check the loop stops and ``istatus/fstatus`` name step, particle, value.
    Six parallel regions per step (each a barrier: the cost at small N on a loaded machine).
    """
    n = x.size
    istatus[S_CODE] = OK
    istatus[S_STEPS_DONE] = 0
    istatus[S_EVALS_DONE] = 0
    fstatus[S_PAIRS] = 0.0
    fstatus[S_DT_MIN_SEEN] = np.inf
    for a in range(n):
        if kind[a] == MOVING_BOUNDARY:
            u[a] = body_velocity[body[a], 0]
            w[a] = body_velocity[body[a], 1]
    update_pressure_term(rho, fp, p_over_rho2)
    compute_cells(x, z, fp, ip, cell_id)
    h = fp[F_H]
    cfl = fp[F_CFL]
    verlet = ip[I_INTEGRATOR] == INTEGRATOR_VERLET
    verlet_every = ip[I_VERLET_STEPS]
    for step in range(n_steps):
        if t >= t_stop:
            break
        # scratch arrays of the sort: the rate arrays, all rewritten before they are read
        bad = sort_by_known_cells(x, z, u, w, rho, p_over_rho2, kind, body, pid, tau_xx,
                                  tau_xz, tau_zz, ip, cell_id, cell_start, order, x0, z0, u0,
                                  w0, rho0_arr, ax, az, drho, u_xsph, tmp_i8, tmp_i32, tmp_i64)
        if bad >= 0:
            istatus[S_CODE] = ERR_LEFT_DOMAIN
            istatus[S_STEP] = step
            istatus[S_INDEX] = bad
            fstatus[S_TIME] = t
            fstatus[S_VALUE] = x[bad]
            return t
        if verlet:      # the sort scratch (x0 ...) is free again; tau_*_new too (taken over)
            permute_three(order, u_m1, w_m1, rho_m1, tau_xx_new, tau_xz_new, tau_zz_new)
        c_max, m_max, a_max, v_max, pairs = evaluate_rates(
            x, z, u, w, rho, kind, tau_xx, tau_xz, tau_zz, cell_start, fp, ip,
            ax, az, drho, u_xsph, w_xsph, tau_xx_new, tau_xz_new, tau_zz_new,
            p_over_rho2, n_neighbours, mu_max, visc_total)
        fstatus[S_PAIRS] += pairs
        dt = time_step(cfl, h, c_max, m_max, a_max, v_max)
        if dt < fstatus[S_DT_MIN_SEEN]:
            fstatus[S_DT_MIN_SEEN] = dt
        if not (dt >= fp[F_DT_MIN]):
            istatus[S_CODE] = ERR_DT_FLOOR
            istatus[S_STEP] = step
            # name the particle with the largest acceleration (the usual culprit)
            worst = 0
            worst_a = -1.0
            for a in range(n):
                if kind[a] == FLUID:
                    am = ax[a] * ax[a] + az[a] * az[a]
                    if am > worst_a or not (am == am):
                        worst_a = am
                        worst = a
            istatus[S_INDEX] = worst
            fstatus[S_TIME] = t
            fstatus[S_VALUE] = dt
            return t
        fstatus[S_DT] = dt                # the criterion's dt (before landing on t_stop)
        if t + dt > t_stop:
            dt = t_stop - t
        if verlet:
            count = istatus[S_VERLET_COUNT]
            euler = count == 0 or count >= verlet_every
            dt_leap = fstatus[S_DT_PREV] + dt
            fstatus[S_DT_PREV] = dt
            verlet_step(dt, dt_leap, euler, x, z, u, w, rho, kind, u_m1, w_m1, rho_m1,
                        ax, az, drho, u_xsph, w_xsph, tau_xx, tau_xz, tau_zz,
                        tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2, cell_id, fp, ip, flag)
            istatus[S_VERLET_COUNT] = 1 if euler else count + 1
            istatus[S_EVALS_DONE] += 1
        else:
            _two_evaluation_step(dt, x, z, u, w, rho, kind, tau_xx, tau_xz, tau_zz,
                                     fp, ip, x0, z0, u0, w0, rho0_arr, ax, az, drho, u_xsph,
                                     w_xsph, tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2,
                                     n_neighbours, mu_max, visc_total, flag, cell_id,
                                     cell_start, fstatus)
            istatus[S_EVALS_DONE] += 2
        t = t + dt
        istatus[S_STEPS_DONE] += 1
        bad = first_flagged(flag)
        if bad >= 0:
            code = flag[bad]
            istatus[S_CODE] = code
            istatus[S_STEP] = step
            istatus[S_INDEX] = bad
            fstatus[S_TIME] = t
            if code == ERR_DENSITY:
                fstatus[S_VALUE] = rho[bad]
            elif code == ERR_LEFT_DOMAIN:
                fstatus[S_VALUE] = x[bad] if (x[bad] < fp[F_X_MIN] or x[bad] > fp[F_X_MAX]) else z[bad]
            elif code == ERR_MOVED_TOO_FAR:
                fstatus[S_VALUE] = math.sqrt(u_xsph[bad] ** 2 + w_xsph[bad] ** 2)
            else:
                fstatus[S_VALUE] = np.nan
            return t
    return t


@njit(**JIT)
def _two_evaluation_step(dt, x, z, u, w, rho, kind, tau_xx, tau_xz, tau_zz, fp, ip,
                         x0, z0, u0, w0, rho0_arr, ax, az, drho, u_xsph, w_xsph,
                         tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2, n_neighbours,
                         mu_max, visc_total, flag, cell_id, cell_start, fstatus):
    """Predictor-corrector or symplectic step from the rates at t (already evaluated):
    half step, rates at t + dt/2, full step."""
    first_half_step(dt, x, z, u, w, rho, kind, x0, z0, u0, w0, rho0_arr,
                    ax, az, drho, u_xsph, w_xsph, tau_xx, tau_xz, tau_zz,
                    tau_xx_new, tau_xz_new, tau_zz_new, p_over_rho2, fp, flag)
    c2, m2, a2, v2, pairs = evaluate_rates(
        x, z, u, w, rho, kind, tau_xx, tau_xz, tau_zz, cell_start, fp, ip,
        ax, az, drho, u_xsph, w_xsph, tau_xx_new, tau_xz_new, tau_zz_new,
        p_over_rho2, n_neighbours, mu_max, visc_total)
    fstatus[S_PAIRS] += pairs
    second_half_step(dt, x, z, u, w, rho, kind, x0, z0, u0, w0, rho0_arr, ax, az, drho,
                     u_xsph, w_xsph, tau_xx, tau_xz, tau_zz, tau_xx_new, tau_xz_new,
                     tau_zz_new, p_over_rho2, cell_id, fp, ip, flag)


# =============================================================================================
# probes (on the state as left by advance: sorted by the cell grid of the last step's start)
# =============================================================================================
@njit(**JIT_PARALLEL)
def interpolate_grid(x, z, u, w, rho, kind, cell_start, fp, ip, grid_x, grid_z, min_fraction,
                     u_grid, w_grid, fraction_grid):
    """Shepard-normalised u, w and the fluid kernel sum sum_b (m/rho_b) W on a (z, x) grid.

    fraction = min(sum V_b W, 1) over fluid particles (~1 inside water, 0 in air and walls);
    u = sum V_b W u_b / sum V_b W where fraction >= min_fraction, else 0. The cell window is one
    cell wider than for forces, because particles moved since the last sort.
    """
    h = fp[F_H]
    mass = fp[F_MASS]
    gx0 = fp[F_GRID_X0]
    gz0 = fp[F_GRID_Z0]
    cs = fp[F_CELL_SIZE]
    kid = ip[I_KERNEL]
    ncx = ip[I_NCX]
    ncz = ip[I_NCZ]
    reach = ip[I_REACH] + 1
    support2 = 4.0 * h * h
    nz = grid_z.size
    nx = grid_x.size
    for k in prange(nz * nx):
        iz_g = k // nx
        ix_g = k - iz_g * nx
        xg = grid_x[ix_g]
        zg = grid_z[iz_g]
        sw = 0.0
        su = 0.0
        sv = 0.0
        fx = (xg - gx0) / cs
        fz = (zg - gz0) / cs
        ix = int(math.floor(fx))
        iz = int(math.floor(fz))
        ix0 = max(ix - reach, 0)
        ix1 = min(ix + reach, ncx - 1)
        iz0 = max(iz - reach, 0)
        iz1 = min(iz + reach, ncz - 1)
        if ix0 <= ix1:
            for rz in range(iz0, iz1 + 1):
                for b in range(cell_start[rz * ncx + ix0], cell_start[rz * ncx + ix1 + 1]):
                    if kind[b] != FLUID:
                        continue
                    dx = xg - x[b]
                    dz = zg - z[b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    wk = kernel_value(kid, math.sqrt(r2), h) * mass / rho[b]
                    sw += wk
                    su += wk * u[b]
                    sv += wk * w[b]
        fraction_grid[iz_g, ix_g] = min(sw, 1.0)
        if sw >= min_fraction and sw > 0.0:
            u_grid[iz_g, ix_g] = su / sw
            w_grid[iz_g, ix_g] = sv / sw
        else:
            u_grid[iz_g, ix_g] = 0.0
            w_grid[iz_g, ix_g] = 0.0


@njit(**JIT)
def fluid_kernel_sum(x, z, rho, kind, cell_start, fp, ip, xp, zp):
    """sum_b (m/rho_b) W(|r_p - r_b|) over fluid particles at one point."""
    h = fp[F_H]
    mass = fp[F_MASS]
    gx0 = fp[F_GRID_X0]
    gz0 = fp[F_GRID_Z0]
    cs = fp[F_CELL_SIZE]
    kid = ip[I_KERNEL]
    ncx = ip[I_NCX]
    ncz = ip[I_NCZ]
    reach = ip[I_REACH] + 1
    support2 = 4.0 * h * h
    ix = int(math.floor((xp - gx0) / cs))
    iz = int(math.floor((zp - gz0) / cs))
    ix0 = max(ix - reach, 0)
    ix1 = min(ix + reach, ncx - 1)
    iz0 = max(iz - reach, 0)
    iz1 = min(iz + reach, ncz - 1)
    s = 0.0
    if ix0 > ix1:
        return 0.0
    for rz in range(iz0, iz1 + 1):
        for b in range(cell_start[rz * ncx + ix0], cell_start[rz * ncx + ix1 + 1]):
            if kind[b] != FLUID:
                continue
            dx = xp - x[b]
            dz = zp - z[b]
            r2 = dx * dx + dz * dz
            if r2 < support2:
                s += kernel_value(kid, math.sqrt(r2), h) * mass / rho[b]
    return s


@njit(**JIT)
def surface_height(x, z, rho, kind, cell_start, fp, ip, gauge_x, z_bottom, z_top, dz_sample,
                   threshold, from_bottom, out):
    """Free-surface height at each gauge x: scanning down from z_top, the first height where
    the fluid kernel sum reaches ``threshold`` (0.5: half support in water, as the
    DualSPHysics gauges), linearly interpolated between samples; NaN if dry down to z_bottom.
    ``from_bottom``: scanning UP from z_bottom + 2h (full support in water above a bed at
    z_bottom), the first height where the sum falls below ``threshold``: the top of the water
    column connected to the bed (a drop or a splash above it is not seen); NaN if the sum is
    below the threshold already at the start (dry or thinner than 2h), z_top if never."""
    h2 = 2.0 * fp[F_H]
    for g in range(gauge_x.size):
        xg = gauge_x[g]
        if from_bottom:
            zp = z_bottom + h2
            s_below = fluid_kernel_sum(x, z, rho, kind, cell_start, fp, ip, xg, zp)
            out[g] = np.nan
            if s_below < threshold:
                continue
            out[g] = z_top
            while zp < z_top:
                zn = zp + dz_sample
                s = fluid_kernel_sum(x, z, rho, kind, cell_start, fp, ip, xg, zn)
                if s < threshold:
                    out[g] = zp + dz_sample * (s_below - threshold) / (s_below - s)
                    break
                zp = zn
                s_below = s
            continue
        zp = z_top
        s_above = fluid_kernel_sum(x, z, rho, kind, cell_start, fp, ip, xg, zp)
        out[g] = np.nan
        if s_above >= threshold:
            out[g] = z_top
            continue
        while zp > z_bottom:
            zn = zp - dz_sample
            s = fluid_kernel_sum(x, z, rho, kind, cell_start, fp, ip, xg, zn)
            if s >= threshold:
                out[g] = zn + dz_sample * (s - threshold) / (s - s_above)
                break
            zp = zn
            s_above = s
