"""Formula tests: Tait EOS round trip (Eq. 10), REFERENCE §5 H2, SPS stress (Eqs. 3-4),
time-step criteria and the density-diffusion terms."""
import math

import numpy as np
import pytest

from fluid_stage.physics import (density_diffusion_rate, hydrostatic_density_difference,
                                 reference_sound_speed, sps_stress_over_rho2, tait_density,
                                 tait_pressure, tait_sound_speed, tait_stiffness, time_step)


def test_eos_round_trip_and_reference_numbers():
    # REFERENCE §5: h = 0.3 m, c0 = 10 sqrt(g h) = 17.155 m/s, B = 4.204e4 Pa,
    # rho_bed/rho0 - 1 = 0.00971 (H2, tolerance 5 %); c0 = 20 sqrt(gh): 0.00248
    c0 = reference_sound_speed(10.0, 9.81, 0.3)
    assert c0 == pytest.approx(17.155, abs=1e-3)
    B = tait_stiffness(1000.0, c0, 7.0)
    assert B == pytest.approx(4.204e4, rel=1e-3)
    for rho in (990.0, 1000.0, 1003.3, 1050.0):
        p = tait_pressure(rho, 1000.0, B, 7.0)
        assert tait_density(p, 1000.0, B, 7.0) == pytest.approx(rho, rel=1e-13)
    rho_bed = tait_density(1000.0 * 9.81 * 0.3, 1000.0, B, 7.0)
    assert rho_bed / 1000.0 - 1 == pytest.approx(0.00971, rel=0.05)
    B20 = tait_stiffness(1000.0, reference_sound_speed(20.0, 9.81, 0.3), 7.0)
    assert tait_density(2943.0, 1000.0, B20, 7.0) / 1000 - 1 == pytest.approx(0.00248, rel=0.05)
    # c^2 = dP/drho (finite difference), c(rho0) = c0
    assert tait_sound_speed(1000.0, 1000.0, c0, 7.0) == pytest.approx(c0, rel=1e-14)
    r, d = 1010.0, 1e-4
    dpdr = (tait_pressure(r + d, 1000.0, B, 7.0) - tait_pressure(r - d, 1000.0, B, 7.0)) / (2 * d)
    assert tait_sound_speed(r, 1000.0, c0, 7.0) == pytest.approx(math.sqrt(dpdr), rel=1e-8)


def test_sps_stress_simple_shear():
    """u = G z: S_xz = G/2, |S| = sqrt(2 S_ij S_ij) = G, nu_t = (Cs Delta)^2 G (Eq. 4),
    tau_xz/rho = 2 nu_t S_xz = nu_t G, tau_xx/rho = tau_zz/rho = -2/3 C_I Delta^2 G^2 (Eq. 3)."""
    G, cs, ci, delta, rho = 3.0, 0.12, 0.0066, 0.01, 1000.0
    txx, txz, tzz, nu_t = sps_stress_over_rho2(0.0, G, 0.0, 0.0, rho, cs, ci, delta)
    assert nu_t == pytest.approx((cs * delta) ** 2 * G, rel=1e-14)
    assert txz * rho == pytest.approx(nu_t * G, rel=1e-14)
    assert txx * rho == pytest.approx(-2 / 3 * ci * delta ** 2 * G ** 2, rel=1e-14)
    assert tzz == txx


def test_time_step_criteria():
    # Monaghan & Kos (1999): dt = CFL min(sqrt(h/f), h/(c + mu), h^2/(8 nu))
    assert time_step(0.2, 0.01, 20.0, 0.0, 9.81, 1e-6) == pytest.approx(0.2 * 0.01 / 20.0)
    assert time_step(0.2, 0.01, 20.0, 5.0, 9.81, 0.0) == pytest.approx(0.2 * 0.01 / 25.0)
    assert time_step(0.2, 0.01, 20.0, 0.0, 1e6, 0.0) == pytest.approx(0.2 * math.sqrt(1e-8))
    assert time_step(0.2, 0.01, 20.0, 0.0, 1.0, 1.0) == pytest.approx(0.2 * 1e-4 / 8)


def test_density_diffusion_terms():
    """Molteni & Colagrossi (2009): flux from high to low density; Fourtakas et al. (2019):
    the hydrostatic density difference between two depths is removed (first order in dz)."""
    F = -1.0e5        # (dW/dr)/r < 0
    r2, eta2 = 1e-4, 1e-8
    up = density_diffusion_rate(0.1, 0.013, 17.0, 1e-4, +2.0, r2, F, 1 / (r2 + eta2))  # rho_b > rho_a
    assert up > 0
    assert density_diffusion_rate(0.1, 0.013, 17.0, 1e-4, -2.0, r2, F, 1 / (r2 + eta2)) == -up
    B = tait_stiffness(1000.0, 17.155, 7.0)
    dz = 0.01   # b 1 cm below a: hydrostatic rho_b - rho_a = rho0 g dz / c0^2 to first order
    d_h = hydrostatic_density_difference(1000.0, B, 7.0, 9.81, dz)
    exact = tait_density(1000 * 9.81 * 0.11, 1000.0, B, 7.0) - tait_density(1000 * 9.81 * 0.10,
                                                                           1000.0, B, 7.0)
    assert d_h == pytest.approx(1000 * 9.81 * dz / 17.155 ** 2, rel=0.01)
    # Fourtakas' form is linearised about rho0: off by ~(1 - 1/gamma) rho0 g depth / B = 2 %
    # at 0.1 m depth
    assert d_h == pytest.approx(exact, rel=0.03)


def test_hydrostatic_density_difference_series_equals_power():
    """The binomial series used for |x| <= 0.02 (speed: no pow per pair) equals the exact
    rho0 [(1 + x)^(1/gamma) - 1] of Fourtakas et al. (2019) to 3e-8 relative (the x^5 term), on both sides of
    the switch and for both signs of dz; gamma = 7 (Eq. 10) and a non-default 3."""
    for gamma in (7.0, 3.0):
        for c0 in (17.155, 34.3, 5.0):
            B = tait_stiffness(1000.0, c0, gamma)
            for dz in (-0.05, -0.028, -0.01, -1e-4, 0.0, 1e-4, 0.01, 0.028, 0.05):
                x = 1000.0 * 9.81 * dz / B
                exact = 1000.0 * ((1.0 + x) ** (1.0 / gamma) - 1.0)
                got = hydrostatic_density_difference(1000.0, B, gamma, 9.81, dz)
                assert got == pytest.approx(exact, rel=3e-8, abs=1e-12), (gamma, c0, dz)
