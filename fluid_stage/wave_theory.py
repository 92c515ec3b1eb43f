"""Linear wave theory for the standing-wave flume, in PROJECT coordinates.

Coordinates (DESIGN.md §3): ``x`` is the distance from the breakwater face (wall at x = 0,
water at x > 0), ``z`` is the height above the initial bed (bed at z = 0, still water level at
z = h), ``t`` is time since the wavemaker started. REFERENCE.md §1 writes the same formulas with
z measured from the still water level; here ``z_here = z_REFERENCE + h``, so the REFERENCE factor
``cosh k(z+h)`` becomes ``cosh(k z)``.

Every function is a small pure formula with SI arguments and no global state; the source of
each formula is cited in its docstring (REFERENCE = ``shared/reference/REFERENCE.md``; the item
ids W1, G1, S1, X1, ... are its §9 table). Only numpy is used: the module is safe to import from
the sediment stage or a notebook (it does not import the WCSPH solver).

Sign conventions (REFERENCE §1): ``H`` is the INCIDENT wave height, the standing wave is
``eta = H cos(kx) cos(wt)`` (range 2H at the wall), ``u = H w cosh(kz)/sinh(kh) sin(kx) sin(wt)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81            # m s-2   (REFERENCE "constants used in every computation")
WATER_DENSITY = 1000.0    # kg m-3
SEDIMENT_DENSITY = 2650.0  # kg m-3 (quartz)
KINEMATIC_VISCOSITY = 1.0e-6  # m2 s-1


# =============================================================================================
# dispersion (REFERENCE §1, W1, W2)
# =============================================================================================
def angular_frequency(period):
    """omega = 2 pi / T [rad s-1]."""
    return 2.0 * math.pi / period


def wavenumber(period, depth, g=GRAVITY, rtol=1e-12, max_iter=60):
    """Wavenumber k [rad m-1] from the linear dispersion relation omega^2 = g k tanh(k h).

    REFERENCE §1 (Airy). Solved for y = k h in ``y tanh y = omega^2 h / g`` by Newton's method,
    started from the explicit Fenton & McKee (1990) approximation
    ``y0 = k0h coth(k0h^(3/4))^(2/3)`` (k0 = omega^2/g), which is within 2 % everywhere, so
    Newton converges monotonically in a handful of steps. Stops when the step is below
    ``rtol`` relative (default 1e-12); raises ``ValueError`` for non-positive input and
    ``RuntimeError`` if it does not converge (it always does for finite positive input).
    """
    period = float(period)
    depth = float(depth)
    if not (math.isfinite(period) and period > 0):
        raise ValueError(f"wavenumber: period T={period!r} s must be finite and > 0")
    if not (math.isfinite(depth) and depth > 0):
        raise ValueError(f"wavenumber: depth h={depth!r} m must be finite and > 0")
    omega = angular_frequency(period)
    nu = omega * omega * depth / g                       # = k0 h, deep-water kh
    y = nu / math.tanh(nu ** 0.75) ** (2.0 / 3.0)         # Fenton & McKee (1990)
    for _ in range(max_iter):
        t = math.tanh(y)
        f = y * t - nu
        df = t + y * (1.0 - t * t)
        step = f / df
        y -= step
        if abs(step) <= rtol * y:
            return y / depth
    raise RuntimeError(f"wavenumber: Newton did not converge for T={period}, h={depth}")


def wavelength(period, depth, g=GRAVITY):
    """L = 2 pi / k [m] (REFERENCE W1)."""
    return 2.0 * math.pi / wavenumber(period, depth, g)


def phase_speed(period, depth, g=GRAVITY):
    """c = omega / k [m s-1] (REFERENCE §1 'Additional values')."""
    return angular_frequency(period) / wavenumber(period, depth, g)


def group_speed(period, depth, g=GRAVITY):
    """c_g = (c/2) (1 + 2kh / sinh 2kh) [m s-1] (linear theory; REFERENCE §1)."""
    kh = wavenumber(period, depth, g) * depth
    return 0.5 * phase_speed(period, depth, g) * (1.0 + 2.0 * kh / math.sinh(2.0 * kh))


@dataclass(frozen=True)
class LinearWave:
    """A regular wave case (incident height ``H``, period ``T``, still-water depth ``h``).

    Convenience holder of the derived linear quantities; all physics is in the functions.
    """
    T: float
    H: float
    h: float
    g: float = GRAVITY

    @property
    def omega(self) -> float:
        return angular_frequency(self.T)

    @property
    def k(self) -> float:
        return wavenumber(self.T, self.h, self.g)

    @property
    def L(self) -> float:
        return 2.0 * math.pi / self.k

    @property
    def kh(self) -> float:
        return self.k * self.h


# =============================================================================================
# standing wave in front of a fully reflecting wall (REFERENCE §1), project coordinates
# =============================================================================================
def standing_wave_eta(x, t, H, k, omega):
    """Free-surface elevation above still water: eta = H cos(kx) cos(wt) [m] (REFERENCE §1)."""
    return H * np.cos(k * np.asarray(x)) * np.cos(omega * np.asarray(t))


def standing_wave_u(x, z, t, H, k, omega, h):
    """Horizontal velocity u = H w cosh(kz)/sinh(kh) sin(kx) sin(wt) [m s-1].

    REFERENCE §1 with z from the bed (cosh k(z_SWL + h) = cosh kz). u > 0 (seaward) just after
    the crest at the wall (t = 0+), as REFERENCE §1 states.
    """
    return (H * omega / math.sinh(k * h)) * np.cosh(k * np.asarray(z)) \
        * np.sin(k * np.asarray(x)) * np.sin(omega * np.asarray(t))


def standing_wave_w(x, z, t, H, k, omega, h):
    """Vertical velocity w = -H w sinh(kz)/sinh(kh) cos(kx) sin(wt) [m s-1] (REFERENCE §1)."""
    return -(H * omega / math.sinh(k * h)) * np.sinh(k * np.asarray(z)) \
        * np.cos(k * np.asarray(x)) * np.sin(omega * np.asarray(t))


def standing_wave_pressure(x, z, t, H, k, omega, h, rho=WATER_DENSITY, g=GRAVITY):
    """Gauge pressure p = rho g (h - z) + rho g H cosh(kz)/cosh(kh) cos(kx) cos(wt) [Pa].

    REFERENCE §1 (p = -rho g z_SWL + dynamic part), z from the bed. At z = h it equals
    rho g eta: the linearised dynamic free-surface condition.
    """
    z = np.asarray(z)
    return rho * g * (h - z) + rho * g * H * np.cosh(k * z) / math.cosh(k * h) \
        * np.cos(k * np.asarray(x)) * np.cos(omega * np.asarray(t))


def bed_orbital_velocity_amplitude(x, H, k, omega, h):
    """Signed near-bed orbital velocity amplitude U0(x) = H w sin(kx)/sinh(kh) [m s-1].

    REFERENCE §1; the potential-flow velocity just above the bed is ``U0(x) sin(wt)``. Its
    magnitude at the first node x = L/4 is U_b (REFERENCE W5).
    """
    return H * omega * np.sin(k * np.asarray(x)) / math.sinh(k * h)


def bed_orbital_excursion_amplitude(x, H, k, h):
    """Signed near-bed orbital excursion amplitude A(x) = H sin(kx)/sinh(kh) [m] (REFERENCE §1)."""
    return H * np.sin(k * np.asarray(x)) / math.sinh(k * h)


def node_positions(wavelength_m, x_max):
    """Nodes of eta (|u| largest at the bed): x = (2n+1) L/4 <= x_max (REFERENCE W3)."""
    n = np.arange(0, int(math.floor((x_max / wavelength_m - 0.25) * 2.0)) + 1)
    return (2 * n + 1) * wavelength_m / 4.0


def antinode_positions(wavelength_m, x_max):
    """Antinodes of eta (range 2H, u = 0): x = n L/2 <= x_max, the wall included (REFERENCE W3)."""
    n = np.arange(0, int(math.floor(x_max / wavelength_m * 2.0)) + 1)
    return n * wavelength_m / 2.0


def partial_standing_wave_height(x, H_incident, reflection_coefficient, k):
    """Local wave height of a partial standing wave: H_i sqrt(1 + K^2 + 2K cos 2kx) [m].

    Superposition of an incident and a reflected linear wave of amplitude ratio K with the
    reflected crest at the wall; at K = 1 it is 2H|cos kx| (REFERENCE §1, 'Partial reflection').
    """
    K = reflection_coefficient
    return H_incident * np.sqrt(1.0 + K * K + 2.0 * K * np.cos(2.0 * k * np.asarray(x)))


def reflection_coefficient_from_envelope(wave_height_along_x):
    """K_r = (H_max - H_min) / (H_max + H_min) from the envelope of local wave heights.

    REFERENCE §1 'Partial reflection' and W6 (target >= 0.9). The input must sample at least
    half a wavelength (one envelope maximum and one minimum).
    """
    env = np.asarray(wave_height_along_x, dtype=float)
    if env.size < 2 or not np.all(np.isfinite(env)):
        raise ValueError("reflection_coefficient_from_envelope: need >= 2 finite heights")
    h_max, h_min = float(env.max()), float(env.min())
    return (h_max - h_min) / (h_max + h_min)


def incident_reflected_split(x, t, eta, k, omega):
    """Separate incident and reflected waves from gauge records by least squares.

    The first harmonic of each record, ``Z(x) = (2/N) sum_n eta(t_n, x) exp(-i w t_n)``
    (t_n uniform over whole periods), is fitted by ``A_i exp(ikx) + A_r exp(-ikx)``: the wave
    travelling toward the wall (-x) plus the reflected one (+x) (Goda & Suzuki 1976;
    Mansard & Funke 1980 for more than two gauges). Linear in (A_i, A_r), so it is well
    conditioned at any K (max/min of an envelope needs a gauge on a node; a gauge 0.03 L off
    the node already biases it ~10 % low). Gauges must not all be L/2 apart.

    ``eta`` has shape (n_time, n_gauge). Returns ``dict(H_incident, H_reflected,
    reflection_coefficient, residual)``; residual is the rms misfit relative to |Z|.
    For the project's standing wave eta = H cos kx cos wt: A_i = A_r = H/2, K = 1, H_i = H.
    """
    x = np.asarray(x, dtype=float).ravel()
    t = np.asarray(t, dtype=float).ravel()
    eta = np.asarray(eta, dtype=float)
    if eta.shape != (t.size, x.size) or x.size < 2 or t.size < 4:
        raise ValueError("incident_reflected_split: eta must be (n_time >= 4, n_gauge >= 2)")
    Z = 2.0 / t.size * (np.exp(-1j * omega * t) @ eta)
    M = np.column_stack([np.exp(1j * k * x), np.exp(-1j * k * x)])
    (A_i, A_r), *_ = np.linalg.lstsq(M, Z, rcond=None)
    resid = np.linalg.norm(M @ np.array([A_i, A_r]) - Z) / max(np.linalg.norm(Z), 1e-300)
    return {"H_incident": 2.0 * abs(A_i), "H_reflected": 2.0 * abs(A_r),
            "reflection_coefficient": abs(A_r) / abs(A_i), "residual": float(resid)}


def local_wave_height(eta_record, axis=0):
    """Local wave height (crest-to-trough range) max(eta) - min(eta) along the time ``axis`` [m].

    Applied to a record eta(t, x) covering whole periods, it gives the envelope whose
    :func:`reflection_coefficient_from_envelope` is K_r (REFERENCE W4, W6).
    """
    eta = np.asarray(eta_record, dtype=float)
    return eta.max(axis=axis) - eta.min(axis=axis)


def ursell_number(H, wavelength_m, h):
    """Ursell number H L^2 / h^3 (REFERENCE §1 table)."""
    return H * wavelength_m ** 2 / h ** 3


# =============================================================================================
# piston wavemaker (REFERENCE §4, G1-G4)
# =============================================================================================
def piston_height_to_stroke(kh):
    """Biesel transfer function of a piston, H/S = 4 sinh^2(kh) / (sinh 2kh + 2kh).

    REFERENCE §4 (= 2(cosh 2kh - 1)/(sinh 2kh + 2kh)), G1. S is the full stroke; the paddle
    motion is X(t) = (S/2) sin(wt). Limits: kh (shallow) and 2 (deep).
    """
    return 4.0 * np.sinh(kh) ** 2 / (np.sinh(2.0 * kh) + 2.0 * kh)


def flap_height_to_stroke(kh):
    """Hinged flap (hinge at the bed), H/S = 4 sinh kh (kh sinh kh - cosh kh + 1)/(kh(sinh 2kh + 2kh)).

    REFERENCE §4 (for comparison only; the flume uses a piston).
    """
    return 4.0 * np.sinh(kh) * (kh * np.sinh(kh) - np.cosh(kh) + 1.0) \
        / (kh * (np.sinh(2.0 * kh) + 2.0 * kh))


def piston_stroke(H, period, depth, g=GRAVITY):
    """Full piston stroke S = H / (H/S) [m] for a target incident height H (REFERENCE G2)."""
    kh = wavenumber(period, depth, g) * depth
    return H / piston_height_to_stroke(kh)


def piston_second_order_amplitude(H, period, depth, g=GRAVITY):
    """Amplitude [m] of the second-harmonic piston motion that cancels the free 2nd harmonic.

    X2 = H^2 / (32 h) * (3 cosh kh / sinh^3 kh - 2 / m1),  m1 = H/S (Biesel, first order),
    to be added as ``X2 sin(2wt + 2 phase)`` to the first-order ``(S/2) sin(wt + phase)``
    (Madsen 1971, "On the generation of long waves", J. Geophys. Res. 76(36)).

    Coefficient check (REFERENCE §4 marks it [M]): the same expression,
    ``o2 = (H^2)/(32*d)*(3*cosh(k*d)/(sinh(k*d)^3) - 2/m1)`` with
    ``m1 = 4 sinh^2(kd)/(sinh 2kd + 2kd)``, is used as the "2nd order term (Madsen, 1971)" of
    the piston signal in a public MATLAB script that generates DualSPHysics piston motion for a
    comparison with the CIEM flume (found with the project's code search; the script also
    checks Madsen's validity limit H L^2/h^3 < 8 pi^2/3, see :func:`madsen_validity_limit`).
    That is the formulation DualSPHysics documents for second-order piston generation
    (Altomare et al. 2017, Coastal Eng. 127; wiki §3.9). It reproduces REFERENCE G3
    (0.060 / 0.759 / 1.098 / 2.786 mm for Xie 1-4), tested in tests/test_wave_theory.py.
    """
    kh = wavenumber(period, depth, g) * depth
    m1 = piston_height_to_stroke(kh)
    return H * H / (32.0 * depth) * (3.0 * math.cosh(kh) / math.sinh(kh) ** 3 - 2.0 / m1)


def madsen_validity_limit():
    """Madsen (1971) second-order theory applies for Ursell H L^2/h^3 < 8 pi^2 / 3 (~26.3)."""
    return 8.0 * math.pi ** 2 / 3.0


def piston_displacement(t, H, period, depth, order=1, phase=0.0, g=GRAVITY):
    """Paddle position X(t) [m] about its mean: (S/2) sin(wt+phase) [+ X2 sin(2wt+2 phase)].

    First order: Biesel (REFERENCE G1/G2); ``order=2`` adds the Madsen (1971) correction
    (:func:`piston_second_order_amplitude`). No ramp: the solver multiplies by its own ramp.
    """
    if order not in (1, 2):
        raise ValueError(f"piston_displacement: order={order!r}, allowed 1 or 2")
    omega = angular_frequency(period)
    arg = omega * np.asarray(t) + phase
    x = 0.5 * piston_stroke(H, period, depth, g) * np.sin(arg)
    if order == 2:
        x = x + piston_second_order_amplitude(H, period, depth, g) * np.sin(2.0 * arg)
    return x


def piston_velocity(t, H, period, depth, order=1, phase=0.0, g=GRAVITY):
    """Paddle velocity dX/dt [m s-1] of :func:`piston_displacement`."""
    if order not in (1, 2):
        raise ValueError(f"piston_velocity: order={order!r}, allowed 1 or 2")
    omega = angular_frequency(period)
    arg = omega * np.asarray(t) + phase
    v = 0.5 * piston_stroke(H, period, depth, g) * omega * np.cos(arg)
    if order == 2:
        v = v + 2.0 * omega * piston_second_order_amplitude(H, period, depth, g) * np.cos(2.0 * arg)
    return v


def awas_gain(depth, g=GRAVITY):
    """Active-absorption gain sqrt(g/h) [s-1] (REFERENCE §4 AWAS, G4: 5.718 s-1 at h = 0.3 m)."""
    return math.sqrt(g / depth)


def awas_velocity_correction(eta_target, eta_measured, depth, g=GRAVITY):
    """Paddle velocity correction du = sqrt(g/h) (eta_target - eta_measured) [m s-1] (REFERENCE G4).

    Linear shallow-water absorption (Schaffer & Klopman 2000 in spirit) as DualSPHysics AWAS.
    """
    return awas_gain(depth, g) * (np.asarray(eta_target) - np.asarray(eta_measured))


# =============================================================================================
# bottom boundary layer: Stokes layer and steady streaming (REFERENCE §2, S1, S2)
# =============================================================================================
def stokes_layer_thickness(period, nu=KINEMATIC_VISCOSITY):
    """Stokes length delta = sqrt(2 nu / w) [m] (REFERENCE §2, S2: 0.610 mm at T = 1.17 s)."""
    return math.sqrt(2.0 * nu / angular_frequency(period))


def stokes_layer_velocity_defect(U0, z, t, omega, delta):
    """Oscillatory Stokes-layer defect u_d = -U0 exp(-zeta) sin(wt - zeta), zeta = z/delta.

    Stokes' second problem under a free stream ``U0 sin(wt)`` (the project's near-bed
    potential velocity, :func:`bed_orbital_velocity_amplitude`): the total near-bed velocity
    is ``u = U0 [sin wt - exp(-zeta) sin(wt - zeta)]``; it vanishes at the bed (no slip) and
    tends to ``U0 sin wt`` above a few delta. The defect solves du/dt = nu d2u/dz2 exactly.
    Broadcasting: U0 (x), z and t arrays combine as numpy broadcasting does.
    """
    zeta = np.asarray(z) / delta
    return -np.asarray(U0) * np.exp(-zeta) * np.sin(omega * np.asarray(t) - zeta)


def stokes_layer_vertical_defect(dU0_dx, z, t, omega, delta):
    """Vertical velocity of the Stokes-layer defect from continuity [m s-1].

    w_d = -d/dx int_0^z u_d dz' = dU0/dx * delta * Im[exp(iwt) (1 - exp(-(1+i) zeta)) / (1+i)].
    Zero at the bed; tends to dU0/dx delta (sin wt - cos wt)/2 (the displacement effect).
    """
    zeta = np.asarray(z) / delta
    beta = 1.0 + 1.0j
    val = np.exp(1j * omega * np.asarray(t)) * (1.0 - np.exp(-beta * zeta)) / beta
    return np.asarray(dU0_dx) * delta * val.imag


def streaming_velocity_edge(x, H, k, omega, h):
    """Steady streaming at the edge of the bottom boundary layer [m s-1] (REFERENCE S1):

    u_s(x) = -(3/8) H^2 w k / sinh^2(kh) sin(2kx) = -(3/(4w)) U0 dU0/dx
    (Rayleigh/Schlichting/Longuet-Higgins 1953 for a standing oscillation). Negative for
    0 < x < L/4: the near-bed drift runs from nodes toward antinodes.
    """
    return -0.375 * H * H * omega * k / math.sinh(k * h) ** 2 * np.sin(2.0 * k * np.asarray(x))


def streaming_velocity_edge_general(U_hat, dU_hat_dx, omega):
    """Steady Eulerian streaming at the edge of a laminar Stokes layer under any free stream
    ``U(x, t) = Re[U_hat(x) exp(i w t)]`` [m s-1] (REFERENCE §2, S1; boundary-layer theory):

        u_s = -(3/(4w)) Re[(1 - i) conj(U_hat) dU_hat/dx].

    Second-order streaming is a real bilinear, phase-free form in U_hat with one x-derivative,
    so it is ``Re[A conj(U_hat) U_hat']/w`` for one complex A, fixed by its two classical limits:
    a standing oscillation (U_hat = U0(x) real) gives -(3/(4w)) U0 U0' (Rayleigh 1884,
    Longuet-Higgins 1953; :func:`streaming_velocity_edge`), a progressive wave
    (U_hat = U0 exp(-ikx)) gives +(3/4) U0^2 k / w (the Eulerian part of Longuet-Higgins'
    5/4 U0^2/c mass transport, the Stokes drift being the other 1/2). A partial standing wave
    (reflection K_r < 1) carries both. tests/test_streaming_closure.py checks both limits.
    """
    u_stand, u_prog = streaming_velocity_edge_parts(U_hat, dU_hat_dx, omega)
    return u_stand + u_prog


def streaming_velocity_edge_parts(U_hat, dU_hat_dx, omega):
    """The two parts of :func:`streaming_velocity_edge_general`, ``(standing, progressive)``
    [m s-1]: with ``q = conj(U_hat) U_hat'`` and ``U_hat = |U| e^{i theta}``, the standing part
    ``-(3/(4w)) Re q = -(3/(4w)) |U| d|U|/dx`` (the amplitude gradient, zero in a progressive
    wave) and the progressive part ``-(3/(4w)) Im q = -(3/(4w)) |U|^2 dtheta/dx`` (the phase
    gradient: proportional to the wave's energy flux, zero in a pure standing wave and uniform
    in any two-wave partial standing wave ``a e^{-ikx} + b e^{ikx}``, where it is
    ``(3/4) k (|a|^2 - |b|^2) / w``)."""
    q = np.conj(np.asarray(U_hat)) * np.asarray(dU_hat_dx)
    return -0.75 / omega * q.real, -0.75 / omega * q.imag


def streaming_inner_profile(zeta):
    """Dimensionless steady Eulerian streaming inside the Stokes layer, f(zeta), zeta = z/delta.

    u_mean(x, z) = (U0 dU0/dx / w) f(z/delta) for the free stream U0(x) sin(wt) over a flat,
    no-slip bed: the second-order boundary-layer solution of Schlichting (1932) /
    Longuet-Higgins (1953), derived here from nu d2u/dz2 = <u1 du1/dx + w1 du1/dz> - <U dU/dx>
    with the first-order Stokes solution (closed form; tests/test_wave_theory.py re-derives it
    numerically from the first-order fields):

        f(zeta) = -3/4 + (1/4) e^(-2 zeta)
                  + e^(-zeta) [ (1 - zeta)/2 cos(zeta) + (zeta + 4)/2 sin(zeta) ].

    f(0) = 0 (no slip), f(inf) = -3/4 (the edge value of S1); f > 0 (toward the nodes) below
    zeta ~ 1.2 with a peak ~ +0.13 at zeta ~ 0.54 (REFERENCE §2 'Inside the Stokes layer').
    """
    zeta = np.asarray(zeta, dtype=float)
    e1 = np.exp(-zeta)
    return -0.75 + 0.25 * np.exp(-2.0 * zeta) \
        + e1 * (0.5 * (1.0 - zeta) * np.cos(zeta) + 0.5 * (zeta + 4.0) * np.sin(zeta))


def streaming_inner_displacement(zeta):
    """J(zeta) = int_0^zeta (f + 3/4) dzeta' for :func:`streaming_inner_profile`; J(inf) = 13/8.

    The volume flux of the inner-layer streaming defect is ``(U0 U0'/w) delta J``; it enters
    the continuity-consistent vertical velocity of the steady field.
    """
    zeta = np.asarray(zeta, dtype=float)
    alpha = 1.0 - 1.0j
    c0, c1 = -1.0 + 4.0j, 1.0 + 1.0j
    ea = np.exp(-alpha * zeta)
    K = c0 * (1.0 - ea) / alpha + c1 * (1.0 / alpha ** 2 - ea * (zeta / alpha + 1.0 / alpha ** 2))
    return (1.0 - np.exp(-2.0 * zeta)) / 8.0 - 0.5 * K.real


STREAMING_INNER_DISPLACEMENT_INF = 13.0 / 8.0


def _conduction_coefficients(m, h, slip, flux_top):
    """Coefficients (a, b, c, d) of Psi(z) = (a + b z) cosh(mz) + (c + d z) sinh(mz).

    Conditions: Psi(0) = 0, Psi'(0) = slip, Psi(h) = flux_top, Psi''(h) = 0.
    """
    ch, sh = math.cosh(m * h), math.sinh(m * h)
    rows = np.array([
        [1.0, 0.0, 0.0, 0.0],                                  # Psi(0)
        [0.0, 1.0, m, 0.0],                                    # Psi'(0)
        [ch, h * ch, sh, h * sh],                              # Psi(h)
        [m * m * ch, 2 * m * sh + m * m * h * ch,              # Psi''(h)
         m * m * sh, 2 * m * ch + m * m * h * sh],
    ])
    return np.linalg.solve(rows, np.array([0.0, slip, flux_top, 0.0]))


def streaming_interior_streamfunction(z, H, k, omega, h, flux_top=0.0):
    """Vertical structure Psi(z) [m2 s-1] of the steady streaming above the Stokes layer.

    The project's documented choice (REFERENCE §2 gives only the edge value): the slow
    viscous ("conduction") solution of Longuet-Higgins (1953) type, a Stokes flow in cells,
    stream function psi = Psi(z) sin(2kx), u = Psi'(z) sin(2kx), w = -2k Psi(z) cos(2kx), with
    Psi'''' - 2m^2 Psi'' + m^4 Psi = 0 (m = 2k, biharmonic) and
      * Psi(0) = 0, Psi'(0) = -(3/8) H^2 w k / sinh^2 kh (w = 0 and the S1 slip at the layer edge),
      * Psi(h) = flux_top (w = 0 at the mean surface; the column carries no net flux),
      * Psi''(h) = 0 (stress-free mean surface; the surface-layer vorticity of LH 1953 is
        neglected, which is the documented simplification).
    Because u derives from a stream function, continuity holds exactly and the return flow
    that balances the near-bed drift is distributed over the depth. For a pure standing wave
    the second-order Stokes drift vanishes outside the boundary layers (particle displacement
    and velocity gradient are in quadrature), so above the bottom layer this field is both the
    Eulerian and the Lagrangian mean. ``flux_top`` lets the
    inner Stokes-layer flux be compensated (see :func:`steady_streaming_u`).
    """
    m = 2.0 * k
    slip = -0.375 * H * H * omega * k / math.sinh(k * h) ** 2
    a, b, c, d = _conduction_coefficients(m, h, slip, flux_top)
    z = np.asarray(z, dtype=float)
    return (a + b * z) * np.cosh(m * z) + (c + d * z) * np.sinh(m * z)


def streaming_interior_streamfunction_dz(z, H, k, omega, h, flux_top=0.0):
    """Psi'(z) [m s-1]: the horizontal steady velocity amplitude (times sin 2kx) of the interior."""
    m = 2.0 * k
    slip = -0.375 * H * H * omega * k / math.sinh(k * h) ** 2
    a, b, c, d = _conduction_coefficients(m, h, slip, flux_top)
    z = np.asarray(z, dtype=float)
    ch, sh = np.cosh(m * z), np.sinh(m * z)
    return b * ch + (a + b * z) * m * sh + d * sh + (c + d * z) * m * ch


def steady_streaming_u(x, z, H, k, omega, h, delta=None):
    """Period-averaged Eulerian velocity u_mean(x, z) [m s-1] of the standing wave.

    Interior: :func:`streaming_interior_streamfunction_dz` sin(2kx), equal to the S1 edge value
    at z -> 0. With ``delta`` (the Stokes length) the inner layer is added,
    ``(U0 U0'/w) [f(z/delta) + 3/4]`` (:func:`streaming_inner_profile`), which makes u_mean = 0
    at the bed and reverses the drift below ~1.2 delta; the interior is then given the top
    flux that cancels the inner layer's volume flux, so every column still carries none.
    """
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    s2 = np.sin(2.0 * k * x)
    if delta is None:
        return streaming_interior_streamfunction_dz(z, H, k, omega, h) * s2
    amp = 0.5 * H * H * omega * k / math.sinh(k * h) ** 2    # U0 U0'/w = amp sin 2kx
    flux_top = -amp * delta * STREAMING_INNER_DISPLACEMENT_INF
    interior = streaming_interior_streamfunction_dz(z, H, k, omega, h, flux_top)
    inner = amp * (streaming_inner_profile(z / delta) + 0.75)
    return (interior + inner) * s2


def steady_streaming_w(x, z, H, k, omega, h, delta=None):
    """Period-averaged vertical velocity w_mean = -d psi/dx [m s-1], consistent with
    :func:`steady_streaming_u` (continuity exact; zero at the bed and at the mean surface)."""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    c2 = np.cos(2.0 * k * x)
    if delta is None:
        return -2.0 * k * streaming_interior_streamfunction(z, H, k, omega, h) * c2
    amp = 0.5 * H * H * omega * k / math.sinh(k * h) ** 2
    flux_top = -amp * delta * STREAMING_INNER_DISPLACEMENT_INF
    psi = streaming_interior_streamfunction(z, H, k, omega, h, flux_top) \
        + amp * delta * streaming_inner_displacement(z / delta)
    return -2.0 * k * psi * c2


# =============================================================================================
# sediment mobility helpers (REFERENCE §0, §3 'Mobility', §6 settling) - for sediment/analysis
# =============================================================================================
def nikuradse_roughness(grain_diameter):
    """Equivalent sand roughness k_s = 2.5 D [m] (REFERENCE §0)."""
    return 2.5 * grain_diameter


def wave_friction_factor_swart(excursion_amplitude, roughness):
    """Swart (1974) rough-turbulent wave friction factor.

    f_w = exp(5.213 (k_s/A)^0.194 - 5.977), capped at 0.3 for A/k_s <= 1.57 (REFERENCE §0/§3,
    the 'Swart f_w' column of the mobility table).
    """
    r = np.asarray(excursion_amplitude, dtype=float) / roughness
    fw = np.exp(5.213 * np.power(1.0 / r, 0.194) - 5.977)
    return np.where(r > 1.57, fw, 0.3)


def wave_friction_factor_soulsby(excursion_amplitude, roughness):
    """Soulsby (1997) rough-bed wave friction factor f_w = 1.39 (A/z0)^-0.52, z0 = k_s/30
    (REFERENCE §3 'Soulsby f_w' column)."""
    z0 = roughness / 30.0
    return 1.39 * np.power(np.asarray(excursion_amplitude, dtype=float) / z0, -0.52)


WAVE_FRICTION_FACTORS = {"swart": wave_friction_factor_swart,
                         "soulsby": wave_friction_factor_soulsby}


def max_bed_shear_stress(velocity_amplitude, friction_factor, rho=WATER_DENSITY):
    """tau_max = (1/2) rho f_w U_b^2 [Pa] (quadratic wave friction law)."""
    return 0.5 * rho * friction_factor * np.asarray(velocity_amplitude) ** 2


def shields_number(bed_shear_stress, grain_diameter, rho=WATER_DENSITY,
                   rho_s=SEDIMENT_DENSITY, g=GRAVITY):
    """theta = tau / ((rho_s - rho) g D) (paper Eq. 23 in stress form; REFERENCE §0)."""
    return np.asarray(bed_shear_stress) / ((rho_s - rho) * g * grain_diameter)


def wave_shields_number_max(velocity_amplitude, excursion_amplitude, grain_diameter,
                            friction="swart", rho=WATER_DENSITY, rho_s=SEDIMENT_DENSITY, g=GRAVITY):
    """Peak Shields number under a wave of near-bed amplitudes (U_b, A) on a bed of grains D.

    theta_max = (1/2) f_w U_b^2 / ((s - 1) g D), f_w from ``friction`` ('swart' or 'soulsby')
    with k_s = 2.5 D. REFERENCE X6: 0.045/0.076/0.051/0.048 at the node for Xie 1-4 (Swart).
    """
    if friction not in WAVE_FRICTION_FACTORS:
        raise ValueError(f"friction={friction!r}, allowed {sorted(WAVE_FRICTION_FACTORS)}")
    fw = WAVE_FRICTION_FACTORS[friction](excursion_amplitude, nikuradse_roughness(grain_diameter))
    tau = max_bed_shear_stress(velocity_amplitude, fw, rho)
    return shields_number(tau, grain_diameter, rho, rho_s, g)


def shear_velocity(bed_shear_stress, rho=WATER_DENSITY):
    """u* = sqrt(tau / rho) [m s-1]."""
    return np.sqrt(np.asarray(bed_shear_stress) / rho)


def dimensionless_grain_size(grain_diameter, rho=WATER_DENSITY, rho_s=SEDIMENT_DENSITY,
                             g=GRAVITY, nu=KINEMATIC_VISCOSITY):
    """D* = D ((s-1) g / nu^2)^(1/3) (REFERENCE §6: 101.2 for D = 4 mm)."""
    s = rho_s / rho
    return grain_diameter * ((s - 1.0) * g / nu ** 2) ** (1.0 / 3.0)


def critical_shields_soulsby_whitehouse(grain_diameter, rho=WATER_DENSITY,
                                        rho_s=SEDIMENT_DENSITY, g=GRAVITY, nu=KINEMATIC_VISCOSITY):
    """theta_cr = 0.30/(1 + 1.2 D*) + 0.055 (1 - exp(-0.020 D*)) (Soulsby & Whitehouse 1997;
    REFERENCE §0: ~0.050 for D = 4 mm)."""
    d_star = dimensionless_grain_size(grain_diameter, rho, rho_s, g, nu)
    return 0.30 / (1.0 + 1.2 * d_star) + 0.055 * (1.0 - math.exp(-0.020 * d_star))


def drag_coefficient_project(reynolds):
    """C_D = 0.4 + 24/Re_s: the project's sphere drag law (DESIGN §5, paper Eq. 19-21)."""
    return 0.4 + 24.0 / np.asarray(reynolds)


def settling_velocity(grain_diameter, rho=WATER_DENSITY, rho_s=SEDIMENT_DENSITY, g=GRAVITY,
                      nu=KINEMATIC_VISCOSITY, drag=drag_coefficient_project, tol=1e-12):
    """Terminal settling velocity of a sphere, w = sqrt(4 g D (s-1) / (3 C_D(Re))), Re = w D/nu.

    Solved by fixed-point iteration on w (contracting: C_D decreases slowly with Re). With the
    project's drag law, D = 4 mm gives 0.4571 m/s at Re = 1829 (REFERENCE §6, F1).
    """
    s = rho_s / rho
    arg = 4.0 * g * grain_diameter * (s - 1.0) / 3.0
    w = math.sqrt(arg / 0.4)
    for _ in range(500):
        w_new = math.sqrt(arg / float(drag(w * grain_diameter / nu)))
        if abs(w_new - w) <= tol * w_new:
            return w_new
        w = w_new
    raise RuntimeError("settling_velocity: fixed-point iteration did not converge")


def settling_velocity_ferguson_church(grain_diameter, c1=18.0, c2=1.0, rho=WATER_DENSITY,
                                      rho_s=SEDIMENT_DENSITY, g=GRAVITY, nu=KINEMATIC_VISCOSITY):
    """Ferguson & Church (2004): w = R g D^2 / (C1 nu + sqrt(0.75 C2 R g D^3)), R = s - 1.

    C1, C2 = 18, 1.0 natural grains (sieve D), 18, 0.4 smooth spheres (REFERENCE §6, F2).
    """
    R = rho_s / rho - 1.0
    D = grain_diameter
    return R * g * D * D / (c1 * nu + math.sqrt(0.75 * c2 * R * g * D ** 3))


# =============================================================================================
# scour (REFERENCE §3, X1)
# =============================================================================================
def xie_scour_depth(H, k, h):
    """Xie (1981) equilibrium maximum scour depth, S = 0.4 H / sinh(kh)^1.35 [m] (REFERENCE X1).

    Regular waves, full reflection, 'relatively fine sand' data; k from linear dispersion.
    """
    return 0.4 * H / math.sinh(k * h) ** 1.35


# =============================================================================================
# one case at a glance (REFERENCE §0-§4 numbers); `python -m fluid_stage.wave_theory`
# =============================================================================================
def case_summary(T, H, h, D=0.004, rho_s=SEDIMENT_DENSITY, rho=WATER_DENSITY, g=GRAVITY,
                 nu=KINEMATIC_VISCOSITY) -> dict:
    """Derived linear-theory, wavemaker, streaming and mobility numbers of one wave case (SI).

    The values REFERENCE.md tabulates for Xie 1-4 (W1-W6, G1-G3, S1-S2, X1, X6, F1), from
    the functions of this module; the mobility figures are at the first node x = L/4.
    """
    k = wavenumber(T, h, g)
    omega = angular_frequency(T)
    L = 2.0 * math.pi / k
    Ub = float(bed_orbital_velocity_amplitude(L / 4, H, k, omega, h))
    A = float(bed_orbital_excursion_amplitude(L / 4, H, k, h))
    ks = nikuradse_roughness(D)
    fw = float(wave_friction_factor_swart(A, ks))
    tau = float(max_bed_shear_stress(Ub, fw, rho))
    ws = settling_velocity(D, rho, rho_s, g, nu)
    ws_natural = settling_velocity_ferguson_church(D, 18.0, 1.0, rho, rho_s, g, nu)
    u_star = float(shear_velocity(tau, rho))
    return {
        "T": T, "H": H, "h": h, "D": D, "L": L, "k": k, "kh": k * h, "h_over_L": h / L,
        "H_over_L": H / L, "ursell": ursell_number(H, L, h),
        "phase_speed": phase_speed(T, h, g), "group_speed": group_speed(T, h, g),
        "first_node_x": L / 4, "bed_velocity_amplitude_node": Ub,
        "bed_excursion_amplitude_node": A,
        "piston_H_over_S": float(piston_height_to_stroke(k * h)),
        "piston_stroke": float(piston_stroke(H, T, h, g)),
        "piston_second_order_amplitude": piston_second_order_amplitude(H, T, h, g),
        "awas_gain": awas_gain(h, g),
        "stokes_layer_thickness": stokes_layer_thickness(T, nu),
        "streaming_edge_max": 0.375 * H * H * omega * k / math.sinh(k * h) ** 2,
        "friction_factor_swart": fw,
        "shields_max_node_swart": float(shields_number(tau, D, rho, rho_s, g)),
        "shields_max_node_soulsby": float(wave_shields_number_max(Ub, A, D, "soulsby", rho, rho_s, g)),
        "shields_critical_soulsby_whitehouse": critical_shields_soulsby_whitehouse(D, rho, rho_s, g, nu),
        "shear_velocity_max_node": u_star,
        "settling_velocity_project_drag": ws,
        "settling_velocity_ferguson_church_natural": ws_natural,
        "u_star_over_w_s_natural": u_star / ws_natural,
        "xie_scour_depth": xie_scour_depth(H, k, h),
    }


def _main(argv=None) -> int:
    """Print :func:`case_summary` of the named cases (config/cases.yaml) as JSON."""
    import argparse
    import json
    from pathlib import Path

    from field_contract.yaml12 import yaml_load
    ap = argparse.ArgumentParser(prog="python -m fluid_stage.wave_theory",
                                 description="linear-theory numbers of the wave cases (JSON)")
    ap.add_argument("--cases", default=str(Path(__file__).resolve().parents[1] / "config" / "cases.yaml"))
    ap.add_argument("names", nargs="*", help="case names (default: all)")
    args = ap.parse_args(argv)
    with open(args.cases) as f:
        cases = (yaml_load(f.read()) or {}).get("cases", {})
    names = args.names or sorted(cases)
    unknown = [n for n in names if n not in cases]
    if unknown:
        print(f"error: case = {unknown[0]!r}: unknown; known cases: {', '.join(sorted(cases))}")
        return 2
    out = {n: case_summary(cases[n]["T"], cases[n]["H"], cases[n]["h"], cases[n].get("D", 0.004),
                           cases[n].get("rho_s", SEDIMENT_DENSITY)) for n in names}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":      # pragma: no cover
    raise SystemExit(_main())
