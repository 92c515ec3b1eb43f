"""Physics formulas of the WCSPH model (paper §2–3.1), small pure functions, SI units.

Equation numbers are those of the paper (shared/paper/wcsph-dem-scour-paper.txt). The pair
functions take r_ab = r_a - r_b (``dx, dz``), u_ab = u_a - u_b (``du, dw``) and the kernel
gradient factor F = (dW/dr)/r, so grad_a W_ab = (dx, dz) F.
"""
from __future__ import annotations

import math

from numba import njit

from ._jit import JIT

# ---------------------------------------------------------------------------------------------
# equation of state (Eq. 10, Tait; Monaghan 1994)
# ---------------------------------------------------------------------------------------------


def reference_sound_speed(coefsound, gravity, water_depth):
    """c0 = coefsound * sqrt(g h_water) (DualSPHysics convention, issue 2)."""
    return coefsound * math.sqrt(gravity * water_depth)


def tait_stiffness(rho0, sound_speed0, gamma):
    """B = rho0 c0^2 / gamma (Eq. 10)."""
    return rho0 * sound_speed0 * sound_speed0 / gamma


@njit(**JIT)
def tait_pressure(rho, rho0, stiffness_b, gamma):
    """Eq. 10: P = B [(rho/rho0)^gamma - 1] (gamma = 7 by multiplications, no pow call)."""
    r = rho / rho0
    if gamma == 7.0:
        r2 = r * r
        return stiffness_b * (r2 * r2 * r2 * r - 1.0)
    return stiffness_b * (r ** gamma - 1.0)


@njit(**JIT)
def tait_density(pressure, rho0, stiffness_b, gamma):
    """Inverse of Eq. 10: rho = rho0 (1 + P/B)^(1/gamma)."""
    return rho0 * (1.0 + pressure / stiffness_b) ** (1.0 / gamma)


@njit(**JIT)
def tait_sound_speed(rho, rho0, sound_speed0, gamma):
    """c = sqrt(dP/drho) = c0 (rho/rho0)^((gamma-1)/2) (gamma = 7: a cube, no pow call)."""
    r = rho / rho0
    if gamma == 7.0:
        return sound_speed0 * r * r * r
    return sound_speed0 * r ** (0.5 * (gamma - 1.0))


# ---------------------------------------------------------------------------------------------
# viscous terms of the momentum equation (Eq. 9)
# ---------------------------------------------------------------------------------------------
@njit(**JIT)
def laminar_viscosity_factor(nu0, inv_rho_sum, r2, F, inv_r2_eta2):
    """Lo & Shao (2002) laminar term of Eq. 9 per unit m_b and per unit u_ab:
    4 nu0 (r_ab . grad W) / ((rho_a + rho_b)(r^2 + eta^2)), eta = 0.1 h; r_ab . grad W = r^2 F.
    The reciprocals 1/(rho_a + rho_b) and 1/(r^2 + eta^2) are shared with other pair terms."""
    return 4.0 * nu0 * r2 * F * inv_rho_sum * inv_r2_eta2


@njit(**JIT)
def artificial_viscosity_pi(alpha, sound_speed_mean, inv_rho_mean, h, vr, inv_r2_eta2):
    """Monaghan (1992) artificial viscosity Pi_ab = -alpha c_mean mu_ab / rho_mean,
    mu_ab = h v_ab.r_ab / (r^2 + eta^2), acting only for approaching pairs (vr < 0);
    momentum contribution is -m_b Pi_ab grad_a W_ab."""
    if vr >= 0.0:
        return 0.0
    mu = h * vr * inv_r2_eta2
    return -alpha * sound_speed_mean * mu * inv_rho_mean


@njit(**JIT)
def sps_stress_over_rho2(dudx, dudz, dwdx, dwdz, rho, smagorinsky_cs, blin_ci, spacing):
    """SPS stress tau/rho^2 (Eqs. 3-4; Dalrymple & Rogers 2006; the DualSPHysics form).

    nu_t = (Cs Delta)^2 |S| with |S| = sqrt(2 S_ij S_ij) (Eq. 4);
    tau_ij/rho = 2 nu_t S_ij - 2/3 k delta_ij - 2/3 C_I Delta^2 |S|^2 delta_ij (Eq. 3), with
    k = nu_t * div(u) as in DualSPHysics. Returns (tau_xx, tau_xz, tau_zz)/rho^2 and nu_t.
    """
    s_xx = dudx
    s_zz = dwdz
    two_s_xz = dudz + dwdx
    s_norm2 = 2.0 * (s_xx * s_xx + s_zz * s_zz) + two_s_xz * two_s_xz   # |S|^2 = 2 S_ij S_ij
    nu_t = (smagorinsky_cs * spacing) ** 2 * math.sqrt(s_norm2)
    div_u = s_xx + s_zz
    isotropic = -(2.0 / 3.0) * nu_t * div_u - (2.0 / 3.0) * blin_ci * spacing * spacing * s_norm2
    inv_rho = 1.0 / rho
    return ((2.0 * nu_t * s_xx + isotropic) * inv_rho,
            nu_t * two_s_xz * inv_rho,
            (2.0 * nu_t * s_zz + isotropic) * inv_rho,
            nu_t)


# ---------------------------------------------------------------------------------------------
# density diffusion (continuity-equation term; not in the paper: off in SolverOptions, so in a scene that
# names none; Fourtakas in the flume, config/flume/default.yaml, docs/flume.md)
# ---------------------------------------------------------------------------------------------
@njit(**JIT)
def hydrostatic_density_difference(rho0, stiffness_b, gamma, gravity, dz_ab):
    """rho^H_b - rho^H_a for a hydrostatic column, dz_ab = z_a - z_b (Fourtakas et al. 2019):
    rho0 [(1 + x)^(1/gamma) - 1], x = rho0 g (z_a - z_b) / B.

    A pair never spans more than the kernel support, so |x| = gamma g |dz| / c0^2 is ~1e-3 in
    every scene here; there the binomial series to x^4 is used (truncation < 3e-8 relative
    for |x| <= 0.02), because a ``pow`` per pair more than doubled the cost of a force
    evaluation (44 vs 19 ns per pair, ``python -m benchmarks flume --profile``). Larger |x|
    falls back to the exact power."""
    x = rho0 * gravity * dz_ab / stiffness_b
    if abs(x) > 0.02:
        return rho0 * ((1.0 + x) ** (1.0 / gamma) - 1.0)
    m = 1.0 / gamma
    # (1+x)^m - 1 = m x [1 + (m-1) x/2 (1 + (m-2) x/3 (1 + (m-3) x/4))]
    return rho0 * m * x * (1.0 + 0.5 * (m - 1.0) * x * (1.0 + (m - 2.0) * x / 3.0
                                                        * (1.0 + 0.25 * (m - 3.0) * x)))


@njit(**JIT)
def density_diffusion_rate(delta, h, sound_speed0, volume_b, drho_ba, r2, F, inv_r2_eta2):
    """Molteni & Colagrossi (2009) term of d(rho_a)/dt:
    delta h c0 psi_ab . grad_a W_ab V_b, psi_ab = 2 (rho_b - rho_a) r_ba / r^2 (r^2 + eta^2 in
    the denominator keeps it finite). With Fourtakas et al. (2019) ``drho_ba`` is the dynamic
    part (rho_b - rho_a) - (rho^H_b - rho^H_a). r_ba . grad_a W = -r^2 F."""
    return -2.0 * delta * h * sound_speed0 * drho_ba * r2 * F * inv_r2_eta2 * volume_b


# ---------------------------------------------------------------------------------------------
# time-step criteria (Monaghan & Kos 1999, as in DualSPHysics)
# ---------------------------------------------------------------------------------------------
@njit(**JIT)
def time_step(cfl, h, sound_speed_max, max_mu, max_force_per_mass, max_viscosity):
    """dt = CFL min(dt_f, dt_cv, dt_nu): dt_f = sqrt(h/|f|max), dt_cv = h/(c + max_mu) with max_mu
    the largest h|v.r|/(r^2+eta^2) over approaching pairs (v.r < 0: Monaghan's mu, as
    sph_loops.evaluate_rates collects it), dt_nu = h^2 / (8 nu) (viscous diffusion limit)."""
    dt_cv = h / (sound_speed_max + max_mu)
    dt = dt_cv
    if max_force_per_mass > 0.0:
        dt_f = math.sqrt(h / max_force_per_mass)
        if dt_f < dt:
            dt = dt_f
    if max_viscosity > 0.0:
        dt_nu = 0.125 * h * h / max_viscosity
        if dt_nu < dt:
            dt = dt_nu
    return cfl * dt
