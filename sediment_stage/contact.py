"""Contact parameters: stiffness (Eqs. 16–17), damping sets, stability limits, analytic checks.

Damping (DESIGN §5, issue 3 item 2). The paper's literal set, c_n = α·2√(m k_n) with α = 1 and
c_s = c_n/√(2(1+ν)) (Eq. 17), is over-critical for a grain pair (ζ = √2 with m_eff = m/2) and,
at Δt = Δt_c/20, unstable in a packed bed (a dashpot network integrated explicitly: the highest
mode of a packed patch has ζ·ω·Δt > 1). It stays available by name (``damping: paper``) and the
health guard catches it. The default ``damping: ratio`` sets c = 2ζ√(m_eff k) with
m_eff = m/2 grain–grain and m grain–wall (a fixed bottom grain counts as a wall), with
**ζ_n = 0.3, ζ_s = 0.0** (restitution e = 0.37 for a pair; the tests show a settled, packed patch
stays bounded with this set while the paper's set blows up). Sticking tangential springs are
damped through the normal dashpot coupling and Coulomb slip.
"""
from __future__ import annotations

import math

DAMPING_SETS = ("ratio", "paper")


def grain_mass(diameter, density, shape="sphere"):
    """Mass of one grain [kg]: sphere ρ_s π D³/6 (default) or a disc of thickness D, ρ_s π D³/4."""
    if shape == "sphere":
        return density * math.pi * diameter ** 3 / 6.0
    if shape == "disc":
        return density * math.pi * diameter ** 3 / 4.0
    raise ValueError(f"grain_shape={shape!r}, allowed 'sphere', 'disc'")


def grain_inertia(mass, diameter, shape="sphere"):
    """Moment of inertia [kg m²]: sphere m D²/10, disc m D²/8."""
    return mass * diameter ** 2 / (10.0 if shape == "sphere" else 8.0)


def grain_volume(diameter, shape="sphere"):
    """Grain volume [m³] (buoyancy and added mass, Eqs. 19–20): A3 D³ with A3 = π/6 (sphere)."""
    return math.pi * diameter ** 3 / (6.0 if shape == "sphere" else 4.0)


def critical_time_step(mass, kn):
    """Δt_c = 2π √(m/(2 k_n)) (Eq. 16)."""
    return 2.0 * math.pi * math.sqrt(mass / (2.0 * kn))


def normal_stiffness_from_time_step(mass, dt_dem, ratio=20.0):
    """k_n = (m/2)(2π/Δt_c)² with Δt_c = ratio·Δt_DEM (Eq. 16; paper ratio 20, Δt = 4.5e-6 s)."""
    dt_c = ratio * dt_dem
    return 0.5 * mass * (2.0 * math.pi / dt_c) ** 2


def shear_stiffness(kn, poisson):
    """k_s = k_n / (2(1+ν)) (Eq. 17)."""
    return kn / (2.0 * (1.0 + poisson))


def damping_coefficient(zeta, m_eff, k):
    """c = 2ζ√(m_eff k) (a damping ratio on the effective mass)."""
    return 2.0 * zeta * math.sqrt(m_eff * k)


def paper_damping(mass, kn, poisson, alpha=1.0):
    """The paper's literal set (Eq. 17): c_n = α 2√(m k_n), c_s = c_n/√(2(1+ν)); same for walls."""
    cn = alpha * 2.0 * math.sqrt(mass * kn)
    return cn, cn / math.sqrt(2.0 * (1.0 + poisson))


def restitution_linear(zeta):
    """e = exp(−πζ/√(1−ζ²)) for ζ < 1 (REFERENCE §6, E1); contact ends when δ = 0."""
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta ** 2))


def contact_time_linear(kn, m_eff, zeta):
    """t_c = π/(ω₀√(1−ζ²)), ω₀ = √(k_n/m_eff) (REFERENCE §6, E2)."""
    return math.pi / (math.sqrt(kn / m_eff) * math.sqrt(1.0 - zeta ** 2))


def oscillator_step_limit(omega, zeta):
    """Largest Δt for which the kernel's integrator keeps x'' = −ω²x − 2ζωx' bounded.

    The kernel (``kernels.particle_range``) is leapfrog whose dashpot takes the full-step
    predictor v^n = h^{n−1/2} + a^{n−1} Δt/2. On the state (x^n, h^{n−1/2}, a^{n−1}) its
    amplification matrix has the characteristic polynomial (h = ωΔt)
    λ³ + (h² + 3ζh − 2) λ² + (1 − 4ζh) λ + ζh = 0, whose root leaves the unit circle through
    λ = −1 at h = 2(√(1+4ζ²) − 2ζ) (derived here; ζ = 0 gives the classic ωΔt ≤ 2;
    tests/test_dem_contact.py checks it against the matrix's spectral radius). The lagged
    dashpot's 2(√(1+ζ²) − ζ), used before, is up to 1.8 times larger (ζ = 1: 0.828 against
    0.472): a grain bouncing on a wall between the two gained energy at every bounce.
    """
    return 2.0 * (math.sqrt(1.0 + 4.0 * zeta ** 2) - 2.0 * zeta) / omega


def contact_step_limit(mass, inertia, radius, kn, ks, cn_gg, cs_gg, cn_gw, cs_gw, rolling=False):
    """Stability limit of one contact: min over normal and tangential (with rotation) modes of
    the grain pair and the grain–wall contact. Returns (dt_limit, which).

    With rolling resistance (``rolling``; k_r = k_s R_r², kernels.rolling_torque) two more modes:
    the pair's counter-rotation (θ_i = −θ_j leaves the slip alone, so ω² = k_r/(I/2) with
    R_r = R/2), and at a wall the tangential spring and the rolling spring on one disc, a
    two-degree-of-freedom system (slip u, rotation θ; K = [[k_s, k_s R], [k_s R, k_s R² + k_r]],
    M = diag(m, I)) whose highest ω² is the larger eigenvalue of M^-1/2 K M^-1/2, taken with the
    tangential damping ratio."""
    out = []
    if rolling and ks > 0:
        w_pair = math.sqrt(ks * (radius / 2.0) ** 2 / (inertia / 2.0))
        out.append((oscillator_step_limit(w_pair, 0.0), "grain-grain rolling"))
        kr = ks * radius ** 2           # R_r = R at a wall
        a = ks / mass
        b = ks * radius / math.sqrt(mass * inertia)
        d = (ks * radius ** 2 + kr) / inertia
        lam = 0.5 * (a + d) + math.sqrt((0.5 * (a - d)) ** 2 + b * b)
        m_t = 1.0 / (1.0 / mass + radius ** 2 / inertia)
        z_t = cs_gw / (2.0 * math.sqrt(m_t * ks))
        out.append((oscillator_step_limit(math.sqrt(lam), z_t), "grain-wall tangential+rolling"))
    for label, m_n, inv_t, cn, cs in (
            ("grain-grain", mass / 2.0, 2.0 / mass + 2.0 * radius ** 2 / inertia, cn_gg, cs_gg),
            ("grain-wall", mass, 1.0 / mass + radius ** 2 / inertia, cn_gw, cs_gw)):
        w_n = math.sqrt(kn / m_n)
        z_n = cn / (2.0 * math.sqrt(m_n * kn))
        out.append((oscillator_step_limit(w_n, z_n), f"{label} normal"))
        if ks > 0:
            m_t = 1.0 / inv_t
            w_t = math.sqrt(ks / m_t)
            z_t = cs / (2.0 * math.sqrt(m_t * ks))
            out.append((oscillator_step_limit(w_t, z_t), f"{label} tangential+rotation"))
    return min(out)
