"""Piston wavemaker: Biesel first order, ramp-up, optional Madsen second order, AWAS absorption.

Coordinates (DESIGN §3): the wall is at x = 0, the piston's mean face at x = X_p > 0, so the
piston generates waves travelling in -x. ``xi`` below is the paddle displacement INTO the
fluid (toward the wall), so the paddle face is at ``X_p - xi(t)``.

Target motion (REFERENCE §4, G1-G3; formulas in :mod:`fluid_stage.wave_theory`)::

    xi_target(t) = r(t) [ (S/2) sin(w t) + X2 sin(2 w t) ]        (X2 = 0 for order 1)
    r(t)         = ramp_function(t / (ramp_periods T))            (smooth 0 -> 1)

With ``xi = (S/2) sin wt`` the progressive wave at distance d in front of the paddle is
``eta = (H/2) cos(w t - k d)`` (in phase with the paddle velocity; linear wavemaker theory,
Dean & Dalrymple 1991 §6.3), plus for order 2 the bound Stokes-2 harmonic
:func:`stokes2_bound_elevation`.

Active absorption, AWAS type (REFERENCE §4 and G4; DualSPHysics ``JWaveAwasZsurf``)::

    u_paddle = u_target + sqrt(g/h) (eta_target - eta_measured)           (velocity into fluid)

at a gauge just in front of the paddle. The correction is integrated into a displacement
``xi_awas``; drift correction is a leaky integrator ``d xi_awas/dt = sqrt(g/h)(...) -
xi_awas / (drift_periods T)``: it removes the slow drift of the paddle's mean position (the
absorbed mass flux of the return current) and, for drift_periods = 5, changes the correction at
the wave frequency by 1/(2 pi 5) = 3 % in phase only. With ``drift_filter="highpass"`` the
running mean of the elevation error (same time constant) is also removed before integration,
so a constant elevation bias at the gauge (e.g. ~1 mm of SPH surface-detection offset or
set-down) leaves no steady paddle offset (with the leak alone and no feedback it would settle at
sqrt(g/h) * bias * drift_periods T, 5 cm per mm of bias for Xie 4; the piston's displaced volume
raises the mean level by xi h / X_p, which feeds back and leaves about 6 mm per mm for Xie 1 and
10 mm per mm for Xie 4, from a linear model of the loop).

The paddle velocity is held constant over a chunk of ``update_steps`` solver steps (the core's
moving-boundary velocity is held per ``advance`` call) and chosen so that the paddle lands on
the commanded position at the end of the chunk: ``u = (X_cmd(t + Dt) - X_now)/Dt``. The
position error therefore never accumulates.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import wave_theory as wt

RAMPS = ("cosine", "linear", "none")


def ramp_cosine(s):
    """Smooth ramp 0.5 (1 - cos(pi s)) for 0 <= s <= 1, 1 beyond (zero slope at both ends)."""
    s = min(max(s, 0.0), 1.0)
    return 0.5 * (1.0 - math.cos(math.pi * s))


def ramp_linear(s):
    """Linear ramp s clipped to [0, 1]."""
    return min(max(s, 0.0), 1.0)


def ramp_none(s):
    return 1.0


RAMP_FUNCTIONS = {"cosine": ramp_cosine, "linear": ramp_linear, "none": ramp_none}


def stokes2_bound_elevation(H, k, h, phase):
    """Bound second harmonic of a Stokes-2 progressive wave,
    eta_2 = (H^2 k / 16) cosh(kh) (2 + cosh 2kh) / sinh^3(kh) cos(2 phase)
    (Dean & Dalrymple 1991, Eq. 11.25; REFERENCE §1 'a2/a1'), phase = w t - k d."""
    return (H * H * k / 16.0) * math.cosh(k * h) * (2.0 + math.cosh(2.0 * k * h)) \
        / math.sinh(k * h) ** 3 * math.cos(2.0 * phase)


@dataclass
class PistonWavemaker:
    """State of the piston: commanded and actual displacement, AWAS integral, diagnostics.

    Parameters: ``H, T, h`` (incident height, period, depth), ``order`` 1 or 2, ``ramp`` name
    and ``ramp_periods``, ``absorption`` (``"awas"`` or ``"none"``), ``gauge_distance`` [m]
    from the mean paddle face to the AWAS gauge, ``drift_periods``, ``gravity``.
    """
    H: float
    T: float
    h: float
    order: int = 1
    ramp: str = "cosine"
    ramp_periods: float = 2.0
    absorption: str = "awas"
    gauge_distance: float = 0.05
    drift_periods: float = 5.0
    gravity: float = wt.GRAVITY
    max_correction_stroke: float = 1.0     # |xi_awas| bound in units of the full stroke S
    drift_filter: str = "leak"             # "leak" | "highpass" (also remove the mean error)

    def __post_init__(self):
        if self.order not in (1, 2):
            raise ValueError(f"wavemaker.order = {self.order!r}: allowed 1 or 2")
        if self.ramp not in RAMPS:
            raise ValueError(f"wavemaker.ramp = {self.ramp!r}: allowed {RAMPS}")
        if self.drift_filter not in ("leak", "highpass"):
            raise ValueError(f"wavemaker.drift_filter = {self.drift_filter!r}: allowed "
                             f"'leak', 'highpass'")
        if self.absorption not in ("awas", "none"):
            raise ValueError(f"wavemaker.absorption = {self.absorption!r}: allowed 'awas', 'none'")
        self.omega = wt.angular_frequency(self.T)
        self.k = wt.wavenumber(self.T, self.h, self.gravity)
        self.stroke = wt.piston_stroke(self.H, self.T, self.h, self.gravity)
        self.x2 = (wt.piston_second_order_amplitude(self.H, self.T, self.h, self.gravity)
                   if self.order == 2 else 0.0)
        self.gain = wt.awas_gain(self.h, self.gravity)
        self._ramp = RAMP_FUNCTIONS[self.ramp]
        self.xi = 0.0             # actual displacement into the fluid [m]
        self.xi_awas = 0.0        # integrated absorption correction [m]
        self.velocity = 0.0       # velocity into the fluid held over the current chunk [m/s]
        self.last_eta_error = 0.0
        self.mean_eta_error = 0.0  # running mean of the error (drift_filter "highpass")
        self.max_abs_xi = 0.0

    # ---------------------------------------------------------------- target signal
    def ramp_factor(self, t):
        if self.ramp_periods <= 0:
            return 1.0
        return self._ramp(t / (self.ramp_periods * self.T))

    def target_displacement(self, t):
        """xi_target(t) [m] (ramped Biesel [+ Madsen])."""
        a = self.omega * t
        r = self.ramp_factor(t)
        # the second-order stroke goes with the amplitude squared, so with the ramp squared
        return r * 0.5 * self.stroke * math.sin(a) + r * r * self.x2 * math.sin(2 * a)

    def target_elevation(self, t, distance):
        """Target incident elevation [m] at ``distance`` in front of the mean paddle face."""
        phase = self.omega * t - self.k * distance
        # the ramp reaches the gauge after the travel time distance / c (small: d << L); the
        # bound harmonic goes with the amplitude squared, so with the ramp squared
        r = self.ramp_factor(t - distance * self.k / self.omega)
        eta = r * 0.5 * self.H * math.cos(phase)
        if self.order == 2:
            eta += r * r * stokes2_bound_elevation(self.H, self.k, self.h, phase)
        return eta

    # ---------------------------------------------------------------- control step
    def command(self, t, dt_chunk, eta_measured=None, gauge_distance=None):
        """Velocity into the fluid [m/s] to hold over [t, t + dt_chunk].

        ``eta_measured``: elevation at the AWAS gauge at time t (ignored without absorption;
        NaN, e.g. a dry gauge, is treated as no information: no correction this chunk).
        ``gauge_distance``: the gauge's distance from the MEAN face at time t when it moves
        with the paddle (default: the fixed ``self.gauge_distance``).
        """
        if self.absorption == "awas" and eta_measured is not None and math.isfinite(eta_measured):
            d = self.gauge_distance if gauge_distance is None else gauge_distance
            err = self.target_elevation(t, d) - eta_measured
            self.last_eta_error = err
            # leaky integral of the AWAS velocity correction (drift correction)
            leak = dt_chunk / (self.drift_periods * self.T) if self.drift_periods > 0 else 0.0
            if self.drift_filter == "highpass":
                # a constant elevation bias (gauge offset, set-down) must not move the paddle:
                # integrate the error minus its running mean (same time constant as the leak)
                self.mean_eta_error += leak * (err - self.mean_eta_error)
                err = err - self.mean_eta_error
            self.xi_awas += self.gain * err * dt_chunk - leak * self.xi_awas
            bound = self.max_correction_stroke * self.stroke
            self.xi_awas = min(max(self.xi_awas, -bound), bound)
        x_cmd = self.target_displacement(t + dt_chunk) + self.xi_awas
        self.velocity = (x_cmd - self.xi) / dt_chunk
        return self.velocity

    def moved(self, dt_chunk):
        """Book-keeping after the solver advanced the paddle by dt_chunk at self.velocity."""
        self.xi += self.velocity * dt_chunk
        self.max_abs_xi = max(self.max_abs_xi, abs(self.xi))

    def face_x(self, paddle_x):
        """Current x of the paddle face [m] for mean face ``paddle_x``."""
        return paddle_x - self.xi

    def max_excursion(self):
        """Largest |xi| the paddle may reach [m]: target amplitude plus the correction bound."""
        return 0.5 * self.stroke + abs(self.x2) + self.max_correction_stroke * self.stroke

    def describe(self):
        return dict(order=self.order, ramp=self.ramp, ramp_periods=self.ramp_periods,
                    absorption=self.absorption, gauge_distance=self.gauge_distance,
                    drift_periods=self.drift_periods, drift_filter=self.drift_filter,
                    stroke=self.stroke,
                    second_order_amplitude=self.x2, awas_gain=self.gain,
                    omega=self.omega, k=self.k)


def paddle_signal(wm: PistonWavemaker, times):
    """Target displacement xi(t) on an array of times (for plots and tests)."""
    return np.array([wm.target_displacement(float(t)) for t in np.atleast_1d(times)])
