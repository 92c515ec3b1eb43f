"""Piston wavemaker: Biesel stroke (G1/G2), Madsen second order (G3), AWAS (G4), ramp, drift.

References: REFERENCE.md §4 and §9 (G1-G4). The absorption is also tested on a linear
long-wave channel (kh -> 0), where AWAS is exact (u = sqrt(g/h) eta for a wave leaving the
domain, REFERENCE §4 'Theory'): a wave sent at the paddle must leave with < 5 % reflection,
against full reflection without absorption.
"""
import math

import numpy as np
import pytest

from fluid_stage import wave_theory as wt
from fluid_stage.wavemaker import (PistonWavemaker, paddle_signal, ramp_cosine,
                                   stokes2_bound_elevation)

G1 = {1.17: 1.07294, 1.32: 0.92774, 1.53: 0.78011, 1.86: 0.62537}      # REFERENCE G1
G2 = {1.17: 0.04660, 1.32: 0.08084, 1.53: 0.07050, 1.86: 0.08795}      # REFERENCE G2 [m]
G3 = {1.17: 0.060e-3, 1.32: 0.759e-3, 1.53: 1.098e-3, 1.86: 2.786e-3}  # REFERENCE G3 [m]
HS = {1.17: 0.05, 1.32: 0.075, 1.53: 0.055, 1.86: 0.055}


@pytest.mark.parametrize("T", sorted(G1))
def test_first_order_signal_is_biesel_after_the_ramp(T):
    wm = PistonWavemaker(H=HS[T], T=T, h=0.30, ramp_periods=2)
    assert wm.stroke == pytest.approx(G2[T], abs=5e-6)                  # G2, 0.005 mm
    assert HS[T] / wm.stroke == pytest.approx(G1[T], rel=1e-5)           # G1, exact to 1e-5
    t = np.linspace(2 * T, 4 * T, 101)
    expected = 0.5 * G2[T] * np.sin(2 * math.pi * t / T)
    assert np.allclose(paddle_signal(wm, t), expected, atol=5e-6)
    # ramp: zero displacement and zero slope at t = 0, half amplitude factor at mid-ramp
    assert wm.target_displacement(0.0) == 0.0
    assert wm.ramp_factor(T) == pytest.approx(0.5) and ramp_cosine(1.0) == 1.0


@pytest.mark.parametrize("T", sorted(G3))
def test_madsen_second_order_amplitude(T):
    wm = PistonWavemaker(H=HS[T], T=T, h=0.30, order=2, ramp_periods=0)
    assert wm.x2 == pytest.approx(G3[T], abs=2e-6)                       # G3 (0.002 mm)
    # the signal has exactly that second harmonic
    t = np.linspace(0, T, 400, endpoint=False)
    xi = paddle_signal(wm, t)
    c2 = 2 / t.size * np.sum(xi * np.sin(4 * math.pi * t / T))
    assert c2 == pytest.approx(wm.x2, rel=1e-6)


def test_second_order_terms_ramp_with_the_square_of_the_ramp():
    """Second-order terms scale with the amplitude squared: while the first-order stroke and
    wave are ramped by r(t), the Madsen stroke X2 and the bound harmonic go with r(t)^2."""
    T = 1.86
    wm = PistonWavemaker(H=HS[T], T=T, h=0.30, order=2, ramp_periods=2)
    t = np.linspace(0.1 * T, 1.9 * T, 37)                 # inside the ramp
    r = np.array([wm.ramp_factor(x) for x in t])
    a = 2 * math.pi * t / T
    expected = r * 0.5 * wm.stroke * np.sin(a) + r ** 2 * wm.x2 * np.sin(2 * a)
    assert np.allclose(paddle_signal(wm, t), expected, rtol=0, atol=1e-12)
    first = PistonWavemaker(H=HS[T], T=T, h=0.30, order=1, ramp_periods=2)
    for x in t:
        eta1 = first.target_elevation(x, 0.0)
        r0 = wm.ramp_factor(x)
        bound = stokes2_bound_elevation(HS[T], wm.k, 0.30, wm.omega * x)
        assert wm.target_elevation(x, 0.0) == pytest.approx(eta1 + r0 ** 2 * bound, abs=1e-12)


def test_stokes2_bound_harmonic_ratio_reference():
    # REFERENCE §1: a2/a1 = 0.105 (Xie 1) and 0.225 (Xie 4) for the incident wave
    for T, ratio in ((1.17, 0.105), (1.86, 0.225)):
        k = wt.wavenumber(T, 0.3)
        a2 = stokes2_bound_elevation(HS[T], k, 0.3, 0.0)
        assert a2 / (HS[T] / 2) == pytest.approx(ratio, abs=0.002)


def test_awas_correction_is_sqrt_g_over_h_times_the_elevation_error():
    wm = PistonWavemaker(H=0.05, T=1.17, h=0.30, ramp_periods=0, drift_periods=0)
    t, dt = 3.0, 1e-3
    eta_t = wm.target_elevation(t, wm.gauge_distance)
    v_no = PistonWavemaker(H=0.05, T=1.17, h=0.30, ramp_periods=0,
                           absorption="none").command(t, dt, None)
    v = wm.command(t, dt, eta_t - 0.01)              # measured 1 cm below the target
    # G4: du = sqrt(g/h) (eta_target - eta_measured) = 5.718 * 0.01
    assert v - v_no == pytest.approx(5.718 * 0.01, rel=1e-3)
    assert wm.gain == pytest.approx(5.718, rel=1e-4)


def test_velocity_command_lands_on_the_commanded_position_and_drift_leaks():
    wm = PistonWavemaker(H=0.05, T=1.17, h=0.30, drift_periods=5)
    dt = 1e-3
    for i in range(3000):
        wm.command(i * dt, dt, None)
        wm.moved(dt)
    assert wm.xi == pytest.approx(wm.target_displacement(3000 * dt), abs=1e-12)
    # a constant elevation bias (e.g. set-down) would drift the paddle without the leak;
    # with the leak the AWAS offset settles at gain * bias * drift_time
    wm2 = PistonWavemaker(H=0.05, T=1.17, h=0.30, ramp_periods=0, drift_periods=5)
    bias = 0.001
    for i in range(40000):
        t = i * dt
        wm2.command(t, dt, wm2.target_elevation(t, wm2.gauge_distance) - bias)
        wm2.moved(dt)
    steady = wm2.gain * bias * 5 * 1.17
    assert wm2.xi_awas == pytest.approx(steady, rel=0.02)


def _long_wave_channel(absorption, n=800, length=40.0, depth=0.3, T=8.0, **wm_kw):
    """Linear shallow-water channel x in [0, length] (wall at 0, piston at length).

    A Gaussian hump starts travelling toward the paddle (eta = h u / c); the paddle is an
    AWAS wavemaker with zero target. Staggered leapfrog: eta at cell centres, u at faces;
    the paddle velocity (into the fluid = -x) is the boundary face velocity."""
    g = 9.81
    c = math.sqrt(g * depth)
    dx = length / n
    dt = 0.5 * dx / c
    xc = (np.arange(n) + 0.5) * dx
    eta = 0.01 * np.exp(-((xc - 0.5 * length) / 2.0) ** 2)
    xf = np.arange(n + 1) * dx
    u = (c / depth) * 0.01 * np.exp(-((xf - 0.5 * length - 0.5 * dt * c) / 2.0) ** 2)
    u[0] = 0.0
    wm = PistonWavemaker(H=1e-12, T=T, h=depth, ramp_periods=0, absorption=absorption,
                         gauge_distance=0.5 * dx, max_correction_stroke=1e12,
                         **dict(dict(drift_periods=0), **wm_kw))
    e0 = np.sum(eta ** 2)
    steps = int(2.0 * length / c / dt)       # the hump reaches the paddle and would come back
    for i in range(steps):
        v_in = wm.command(i * dt, dt, float(eta[-1]))
        wm.moved(dt)
        u[-1] = -v_in
        u[1:-1] -= dt * g * (eta[1:] - eta[:-1]) / dx
        eta -= dt * depth * (u[1:] - u[:-1]) / dx
    return np.sum(eta ** 2) / e0


def test_awas_absorbs_a_long_wave_at_the_paddle():
    remaining_none = _long_wave_channel("none")
    remaining_awas = _long_wave_channel("awas")
    assert remaining_none > 0.9          # a fixed paddle reflects (energy stays in the channel)
    assert remaining_awas < 0.05 ** 2      # reflected amplitude < 5 % (energy < 0.25 %); measured 0.3 %
    # with the drift leak (5 T = 40 s) the paddle returns slowly after absorbing the hump's
    # net volume and radiates that back as a long, low wave: still < 2 % of the energy
    assert _long_wave_channel("awas", drift_periods=5, drift_filter="leak") < 0.02


def test_highpass_drift_filter_removes_the_offset_of_a_constant_gauge_bias():
    dt, bias = 1e-3, 0.001
    out = {}
    for filt in ("leak", "highpass"):
        wm = PistonWavemaker(H=0.055, T=1.86, h=0.30, ramp_periods=0, drift_periods=5,
                             drift_filter=filt)
        for i in range(60000):                        # 32 periods
            t = i * dt
            wm.command(t, dt, wm.target_elevation(t, wm.gauge_distance) - bias)
            wm.moved(dt)
        out[filt] = wm.xi_awas
    # leak alone: sqrt(g/h) * bias * 5 T = 5.3 cm for Xie 4; high-pass: decays to ~0
    assert out["leak"] == pytest.approx(5.718 * bias * 5 * 1.86, rel=0.05)
    assert abs(out["highpass"]) < 0.05 * out["leak"]
