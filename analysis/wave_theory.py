"""The few wave-theory formulas the analysis compares against (SI units, small pure functions).

Written locally on purpose: the analysis reads files and never imports a solver package.
Coordinates as in DESIGN §3: x from the breakwater face, seaward; z above the initial bed;
H is the *incident* wave height (the standing-wave envelope at an antinode is 2H).

References (REFERENCE.md tags in brackets):
* linear dispersion ω² = g k tanh(kh)                                     [W1, W2]
* standing wave near-bed velocity u = Hω cosh k z / sinh kh · sin kx sin ωt  [§1]
* Longuet-Higgins (1953) streaming at the edge of the bottom boundary layer
  ū_s(x) = −(3/8) H² ω k / sinh²(kh) · sin 2kx (toward the antinodes)       [S1]
* Stokes length δ = √(2ν/ω)                                               [S2]
* Xie (1981) equilibrium maximum scour S/H = 0.4 / sinh(kh)^1.35          [X1]
* Meyer-Peter & Müller type bed flux q* = a (τ* − τ*_c)^n (paper Eqs. 22–23) [M1, M2]
"""
from __future__ import annotations

import math

import numpy as np

GRAVITY = 9.81  # m s-2, the constant REFERENCE.md uses throughout


def wavenumber(period, depth, g=GRAVITY):
    """Wave number k [1/m] from the linear dispersion relation ω² = g k tanh(k h).

    Newton iteration from the Eckart/Fenton explicit start; converges to machine precision.
    """
    omega = 2.0 * math.pi / float(period)
    depth = float(depth)
    if not (period > 0 and depth > 0):
        raise ValueError(f"wavenumber: need period > 0 and depth > 0, got T={period}, h={depth}")
    k0 = omega * omega / g
    # Fenton & McKee (1990) explicit approximation as the start value
    k = k0 / math.tanh((k0 * depth) ** 0.75) ** (2.0 / 3.0)
    for _ in range(50):
        t = math.tanh(k * depth)
        f = g * k * t - omega * omega
        df = g * t + g * k * depth * (1.0 - t * t)
        dk = f / df
        k -= dk
        if abs(dk) < 1e-15 * k:
            break
    return k


def wavelength(period, depth, g=GRAVITY):
    """L = 2π/k [m] from linear dispersion (REFERENCE W1: 1.7118 m for T = 1.17 s, h = 0.30 m)."""
    return 2.0 * math.pi / wavenumber(period, depth, g)


def standing_wave_u(x, z, t, H, period, depth, k=None):
    """Horizontal velocity of the linear standing wave [m/s] (REFERENCE §1, z above the bed).

    u = Hω cosh(k z)/sinh(k h) · sin(k x) · sin(ω t); crest at the wall at t = 0.
    """
    if k is None:
        k = wavenumber(period, depth)
    omega = 2.0 * np.pi / period
    return H * omega * np.cosh(k * np.asarray(z)) / np.sinh(k * depth) * np.sin(k * np.asarray(x)) \
        * np.sin(omega * np.asarray(t))


def near_bed_velocity_amplitude(x, H, period, depth, k=None):
    """U_0(x) = Hω sin(kx)/sinh(kh) [m/s] (REFERENCE §1; W5: 0.2007 m/s at the node of test 1)."""
    if k is None:
        k = wavenumber(period, depth)
    omega = 2.0 * np.pi / period
    return H * omega * np.sin(k * np.asarray(x)) / np.sinh(k * depth)


def node_excursion_amplitude(H, period, depth, k=None):
    """A = U_0(node)/ω = H/sinh(kh) [m]: the linear first-harmonic amplitude of the water
    particles' horizontal excursion at the bed under the node (REFERENCE §1's dispersion table:
    37.4, 69.0, 63.3, 82.2 mm for Xie tests 1-4): half the stroke of the near-bed flow's back and
    forth at the hole; docs/results.md compares S_eq/A across the tests."""
    if k is None:
        k = wavenumber(period, depth)
    return H / math.sinh(k * depth)


def longuet_higgins_streaming(x, H, period, depth, k=None):
    """Steady streaming at the edge of the bottom boundary layer [m/s] (REFERENCE S1).

    ū_s(x) = −(3/8) H² ω k / sinh²(kh) · sin(2kx); negative (toward the wall) on 0 < x < L/4,
    i.e. from the nodes toward the antinodes. Maximum |ū_s| at x = L/8 + nL/4.
    """
    if k is None:
        k = wavenumber(period, depth)
    omega = 2.0 * np.pi / period
    return -0.375 * H * H * omega * k / np.sinh(k * depth) ** 2 * np.sin(2.0 * k * np.asarray(x))


def stokes_length(period, kinematic_viscosity=1.0e-6):
    """δ = √(2ν/ω) [m] (REFERENCE S2: 0.610 mm for T = 1.17 s)."""
    return math.sqrt(2.0 * kinematic_viscosity / (2.0 * math.pi / period))


def xie_max_scour(H, period, depth, k=None):
    """Xie (1981) equilibrium maximum scour depth S = 0.4 H / sinh(kh)^1.35 [m] (REFERENCE X1).

    Test 1 (T = 1.17 s, H = 0.05 m, h = 0.30 m): 1.350 cm.
    """
    if k is None:
        k = wavenumber(period, depth)
    return 0.4 * H / math.sinh(k * depth) ** 1.35


def bed_flux_mpm(shields, a=8.5, n=1.5, shields_critical=0.055):
    """Dimensionless bed flux q* = a (τ* − τ*_c)^n, zero below τ*_c (paper Eq. 22; REFERENCE M1/M2).

    Paper: a = 8.5, n = 1.5 (bed load); a = 7.5, n = 1.1 for sheet flow at τ* ≥ 0.4.
    """
    excess = np.clip(np.asarray(shields, dtype=float) - shields_critical, 0.0, None)
    return a * excess ** n
