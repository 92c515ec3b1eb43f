"""Wave theory (fluid_stage.wave_theory) against REFERENCE.md numbers and analytic identities.

REFERENCE = shared/reference/REFERENCE.md; ids (W1, G1, S1, X1, ...) are its §9 table.
"""
import math

import numpy as np
import pytest

from fluid_stage import wave_theory as wt

H_DEPTH = 0.30
# Xie (1981) tests 1-4, paper Table 2: (T, H)
XIE = [(1.17, 0.05), (1.32, 0.075), (1.53, 0.055), (1.86, 0.055)]


def _wave(i):
    T, H = XIE[i]
    return T, H, H_DEPTH, wt.wavenumber(T, H_DEPTH), wt.angular_frequency(T)


# ------------------------------------------------------------------ dispersion (REFERENCE §1)
@pytest.mark.parametrize("i,L_ref,kh_ref,c_ref,cg_ref,k_ref", [
    (0, 1.7118, 1.1012, 1.463, 1.092, 3.6706),
    (1, 2.0020, 0.9415, 1.517, 1.203, 3.1384),
    (2, 2.3981, 0.7860, 1.567, 1.318, 2.6200),
    (3, 3.0045, 0.6274, 1.615, 1.437, 2.0912),
])
def test_dispersion_matches_reference_W1_W2(i, L_ref, kh_ref, c_ref, cg_ref, k_ref):
    T, H, h, k, om = _wave(i)
    # REFERENCE W1/W2: 1e-4 relative (the tabulated values carry 5 significant digits)
    assert wt.wavelength(T, h) == pytest.approx(L_ref, rel=1e-4)
    assert k * h == pytest.approx(kh_ref, rel=1e-4)
    assert k == pytest.approx(k_ref, rel=1e-4)
    # REFERENCE §1 'Additional values' (3 decimals): half a unit of the last digit
    assert wt.phase_speed(T, h) == pytest.approx(c_ref, abs=6e-4)
    assert wt.group_speed(T, h) == pytest.approx(cg_ref, abs=6e-4)
    lw = wt.LinearWave(T=T, H=H, h=h)
    assert (lw.L, lw.k, lw.kh, lw.omega) == (wt.wavelength(T, h), k, k * h, om)


def test_dispersion_newton_is_converged_over_all_depths():
    # omega^2 = g k tanh(kh) must hold to ~1e-12 from very shallow to very deep water
    for T in (0.3, 0.8, 1.17, 2.0, 5.0, 20.0):
        for h in (0.01, 0.3, 3.0, 100.0):
            k = wt.wavenumber(T, h)
            om = wt.angular_frequency(T)
            assert wt.GRAVITY * k * math.tanh(k * h) == pytest.approx(om * om, rel=1e-12)
    with pytest.raises(ValueError, match="period"):
        wt.wavenumber(-1.0, 0.3)
    with pytest.raises(ValueError, match="depth"):
        wt.wavenumber(1.0, 0.0)


# ------------------------------------------------------------------ standing wave (REFERENCE §1)
def test_standing_wave_satisfies_boundary_conditions_continuity_and_momentum():
    T, H, h, k, om = _wave(0)
    L = 2 * math.pi / k
    x = np.linspace(0.0, 1.2 * L, 241)[:, None]
    z = np.linspace(0.0, h, 61)[None, :]
    t = 0.3 * T
    d = 1e-6
    # bottom: w = 0 at z = 0 (exactly)
    assert np.max(np.abs(wt.standing_wave_w(x, 0.0, t, H, k, om, h))) < 1e-15
    # linearised kinematic free-surface condition d(eta)/dt = w(z = h): central difference
    deta_dt = (wt.standing_wave_eta(x, t + d, H, k, om) - wt.standing_wave_eta(x, t - d, H, k, om)) / (2 * d)
    w_top = wt.standing_wave_w(x, h, t, H, k, om, h)
    scale = H * om
    assert np.max(np.abs(deta_dt - w_top)) < 1e-7 * scale
    # dynamic condition: gauge pressure at z = h equals rho g eta (linearised p = 0 at the surface)
    p_top = wt.standing_wave_pressure(x, h, t, H, k, om, h)
    rho_g_eta = wt.WATER_DENSITY * wt.GRAVITY * wt.standing_wave_eta(x, t, H, k, om)
    assert np.max(np.abs(p_top - rho_g_eta)) < 1e-9 * wt.WATER_DENSITY * wt.GRAVITY * H
    # continuity du/dx + dw/dz = 0
    dudx = (wt.standing_wave_u(x + d, z, t, H, k, om, h) - wt.standing_wave_u(x - d, z, t, H, k, om, h)) / (2 * d)
    dwdz = (wt.standing_wave_w(x, z + d, t, H, k, om, h) - wt.standing_wave_w(x, z - d, t, H, k, om, h)) / (2 * d)
    assert np.max(np.abs(dudx + dwdz)) < 1e-6 * scale * k
    # linearised Euler: du/dt = -(1/rho) dp/dx, dw/dt = -(1/rho) dp/dz - g
    dudt = (wt.standing_wave_u(x, z, t + d, H, k, om, h) - wt.standing_wave_u(x, z, t - d, H, k, om, h)) / (2 * d)
    dpdx = (wt.standing_wave_pressure(x + d, z, t, H, k, om, h)
            - wt.standing_wave_pressure(x - d, z, t, H, k, om, h)) / (2 * d)
    assert np.max(np.abs(dudt + dpdx / wt.WATER_DENSITY)) < 1e-5 * scale * om
    dwdt = (wt.standing_wave_w(x, z, t + d, H, k, om, h) - wt.standing_wave_w(x, z, t - d, H, k, om, h)) / (2 * d)
    dpdz = (wt.standing_wave_pressure(x, z + d, t, H, k, om, h)
            - wt.standing_wave_pressure(x, z - d, t, H, k, om, h)) / (2 * d)
    assert np.max(np.abs(dwdt + dpdz / wt.WATER_DENSITY + wt.GRAVITY)) < 1e-5 * scale * om


def test_standing_wave_signs_nodes_and_antinodes():
    T, H, h, k, om = _wave(0)
    L = 2 * math.pi / k
    # REFERENCE §1: crest at the wall at t = 0, range 2H; u > 0 near the wall just after t = 0
    assert wt.standing_wave_eta(0.0, 0.0, H, k, om) == pytest.approx(H)
    assert wt.standing_wave_eta(0.0, T / 2, H, k, om) == pytest.approx(-H)
    assert wt.standing_wave_u(0.05, 0.1, 0.01, H, k, om, h) > 0
    nodes = wt.node_positions(L, 2.0 * L)
    anti = wt.antinode_positions(L, 2.0 * L)
    np.testing.assert_allclose(nodes, [L / 4, 3 * L / 4, 5 * L / 4, 7 * L / 4], rtol=1e-14)
    np.testing.assert_allclose(anti, [0, L / 2, L, 3 * L / 2, 2 * L], rtol=1e-14)
    assert np.max(np.abs(wt.standing_wave_eta(nodes, 0.0, H, k, om))) < 1e-15
    assert np.max(np.abs(wt.bed_orbital_velocity_amplitude(anti, H, k, om, h))) < 1e-14


@pytest.mark.parametrize("i,Ub_ref,A_ref_mm", [(0, 0.2007, 37.4), (1, 0.3284, 69.0),
                                                (2, 0.2598, 63.3), (3, 0.2776, 82.2)])
def test_near_bed_amplitudes_at_node_W5(i, Ub_ref, A_ref_mm):
    T, H, h, k, om = _wave(i)
    L = 2 * math.pi / k
    # REFERENCE W5 (4 decimals) and the A column (0.1 mm)
    assert wt.bed_orbital_velocity_amplitude(L / 4, H, k, om, h) == pytest.approx(Ub_ref, abs=6e-5)
    assert 1e3 * wt.bed_orbital_excursion_amplitude(L / 4, H, k, h) == pytest.approx(A_ref_mm, abs=0.06)
    # the velocity just above the bed is U0 sin(wt)
    t = 0.37 * T
    assert wt.standing_wave_u(L / 4, 0.0, t, H, k, om, h) == pytest.approx(Ub_ref * math.sin(om * t), abs=1e-4)


def test_reflection_coefficient_from_envelope_W6():
    T, H, h, k, om = _wave(0)
    L = 2 * math.pi / k
    x = np.linspace(0, L, 2001)
    for K in (1.0, 0.9, 0.5, 0.0):
        env = wt.partial_standing_wave_height(x, H, K, k)
        assert wt.reflection_coefficient_from_envelope(env) == pytest.approx(K, abs=1e-9)
    # from a record: incident + reflected (K = 0.8) progressive waves, one period of samples
    t = np.linspace(0, T, 401)[:, None]
    eta = 0.5 * H * np.cos(k * x[None, :] + om * t) + 0.4 * H * np.cos(k * x[None, :] - om * t)
    env = wt.local_wave_height(eta, axis=0)
    assert wt.reflection_coefficient_from_envelope(env) == pytest.approx(0.8, abs=1e-4)
    # incident/reflected split from sparse gauges that miss the nodes (Goda & Suzuki 1976)
    xg = np.arange(0.0, 1.65, 0.1)
    tt = np.arange(200) / 200 * 2 * T                       # two whole periods, endpoint excluded
    rng = np.random.default_rng(1)
    for K in (1.0, 0.85, 0.3):
        rec = (0.5 * H * np.cos(k * xg[None, :] + om * tt[:, None] + 0.4)
               + 0.5 * K * H * np.cos(k * xg[None, :] - om * tt[:, None] - 1.1))
        res = wt.incident_reflected_split(xg, tt, rec, k, om)
        assert res["reflection_coefficient"] == pytest.approx(K, abs=1e-12)
        assert res["H_incident"] == pytest.approx(H, rel=1e-12) and res["residual"] < 1e-12
        noisy = wt.incident_reflected_split(xg, tt, rec + 0.01 * H * rng.standard_normal(rec.shape), k, om)
        assert noisy["reflection_coefficient"] == pytest.approx(K, abs=0.01)    # linear in the noise
    # ... where max/min of the same sparse envelope is biased low at full reflection
    assert wt.reflection_coefficient_from_envelope(wt.partial_standing_wave_height(xg, H, 1.0, k)) < 0.9
    # full reflection: the envelope is 2H |cos kx| (range 2H at the wall, REFERENCE W4)
    np.testing.assert_allclose(wt.partial_standing_wave_height(x, H, 1.0, k),
                               2 * H * np.abs(np.cos(k * x)), atol=1e-8)


# ------------------------------------------------------------------ piston (REFERENCE §4)
@pytest.mark.parametrize("i,hs_ref,stroke_cm,x2_mm,flap_ref", [
    (0, 1.07294, 4.660, 0.060, 0.585), (1, 0.92774, 8.084, 0.759, 0.495),
    (2, 0.78011, 7.050, 1.098, 0.409), (3, 0.62537, 8.795, 2.786, 0.323)])
def test_biesel_piston_G1_G2_and_madsen_G3(i, hs_ref, stroke_cm, x2_mm, flap_ref):
    T, H, h, k, om = _wave(i)
    # G1: exact to 1e-5 relative (the reference carries 6 significant digits)
    assert wt.piston_height_to_stroke(k * h) == pytest.approx(hs_ref, rel=1e-5)
    # G2: stroke for the target H (reference to 0.001 cm) and S * (H/S) = H exactly
    S = wt.piston_stroke(H, T, h)
    assert 100 * S == pytest.approx(stroke_cm, abs=6e-4)
    assert S * wt.piston_height_to_stroke(k * h) == pytest.approx(H, rel=1e-14)
    # G3: Madsen (1971) second-order amplitude (reference to 0.001 mm)
    assert 1e3 * wt.piston_second_order_amplitude(H, T, h) == pytest.approx(x2_mm, abs=6e-4)
    # the Xie cases are inside Madsen's validity range (Ursell < 8 pi^2/3)
    assert wt.ursell_number(H, 2 * math.pi / k, h) < wt.madsen_validity_limit()
    assert wt.flap_height_to_stroke(k * h) == pytest.approx(flap_ref, abs=6e-4)


def test_biesel_limits_and_paddle_signal():
    # shallow water H/S -> kh, deep water -> 2 (REFERENCE §4)
    assert wt.piston_height_to_stroke(1e-3) == pytest.approx(1e-3, rel=1e-3)
    assert wt.piston_height_to_stroke(30.0) == pytest.approx(2.0, rel=1e-6)
    T, H, h, k, om = _wave(3)
    t = np.linspace(0, 2 * T, 4001)
    for order in (1, 2):
        X = wt.piston_displacement(t, H, T, h, order=order, phase=0.3)
        V = wt.piston_velocity(t, H, T, h, order=order, phase=0.3)
        np.testing.assert_allclose(np.gradient(X, t)[1:-1], V[1:-1], atol=2e-4 * np.max(np.abs(V)))
    X1 = wt.piston_displacement(t, H, T, h)
    assert np.max(X1) == pytest.approx(0.5 * wt.piston_stroke(H, T, h), rel=1e-5)
    with pytest.raises(ValueError, match="order"):
        wt.piston_displacement(t, H, T, h, order=3)


def test_awas_gain_G4():
    assert wt.awas_gain(0.30) == pytest.approx(5.718, abs=5e-4)     # REFERENCE G4
    assert wt.awas_velocity_correction(0.01, 0.004, 0.30) == pytest.approx(0.006 * math.sqrt(9.81 / 0.3))


# ------------------------------------------------------------------ boundary layer (REFERENCE §2)
@pytest.mark.parametrize("i,delta_mm", [(0, 0.610), (1, 0.648), (2, 0.698), (3, 0.769)])
def test_stokes_length_S2(i, delta_mm):
    assert 1e3 * wt.stokes_layer_thickness(XIE[i][0]) == pytest.approx(delta_mm, abs=6e-4)


def test_stokes_layer_profile_solves_diffusion_and_matches_free_stream():
    T, H, h, k, om = _wave(0)
    L = 2 * math.pi / k
    delta = wt.stokes_layer_thickness(T)
    U0 = wt.bed_orbital_velocity_amplitude(L / 4, H, k, om, h)
    z = np.linspace(0, 12 * delta, 2401)
    t = 0.21 * T
    d_t, dz = 1e-5, z[1] - z[0]

    def u_total(tt):   # U0 [sin wt - e^-zeta sin(wt - zeta)]
        return U0 * np.sin(om * tt) + wt.stokes_layer_velocity_defect(U0, z, tt, om, delta)

    u = u_total(t)
    assert u[0] == pytest.approx(0.0, abs=1e-15)                          # no slip
    assert u[-1] == pytest.approx(U0 * math.sin(om * t), abs=1e-5 * U0)   # free stream
    # the defect obeys du/dt = nu d2u/dz2 (Stokes' second problem)
    nu = wt.KINEMATIC_VISCOSITY
    ud = lambda tt: wt.stokes_layer_velocity_defect(U0, z, tt, om, delta)
    lhs = (ud(t + d_t) - ud(t - d_t)) / (2 * d_t)
    rhs = nu * np.gradient(np.gradient(ud(t), dz), dz)
    assert np.max(np.abs(lhs[5:-5] - rhs[5:-5])) < 2e-4 * U0 * om
    # vertical defect from continuity: dw_d/dz = -du_d/dx
    x0, dx = L / 8, 1e-6
    dU0 = H * om * k * math.cos(k * x0) / math.sinh(k * h)
    wd = wt.stokes_layer_vertical_defect(dU0, z, t, om, delta)
    dudx = (wt.stokes_layer_velocity_defect(wt.bed_orbital_velocity_amplitude(x0 + dx, H, k, om, h), z, t, om, delta)
            - wt.stokes_layer_velocity_defect(wt.bed_orbital_velocity_amplitude(x0 - dx, H, k, om, h), z, t, om, delta)) / (2 * dx)
    assert wd[0] == 0.0
    np.testing.assert_allclose(np.gradient(wd, dz)[2:-2], -dudx[2:-2], atol=1e-3 * np.max(np.abs(dudx)))


@pytest.mark.parametrize("i,umax_cm", [(0, 1.03), (1, 2.67), (2, 1.61), (3, 1.79)])
def test_streaming_edge_value_S1(i, umax_cm):
    T, H, h, k, om = _wave(i)
    L = 2 * math.pi / k
    # REFERENCE S1: max |u_s| at L/8 (cm/s, 2 decimals); toward the wall (negative) for 0 < x < L/4
    assert 100 * abs(wt.streaming_velocity_edge(L / 8, H, k, om, h)) == pytest.approx(umax_cm, abs=6e-3)
    x = np.linspace(0.01 * L, 0.24 * L, 50)
    assert np.all(wt.streaming_velocity_edge(x, H, k, om, h) < 0)
    assert np.all(wt.streaming_velocity_edge(x + L / 4, H, k, om, h) > 0)   # node -> antinode at L/2
    # equals -(3/(4w)) U0 dU0/dx
    dx = 1e-6
    U0 = wt.bed_orbital_velocity_amplitude(x, H, k, om, h)
    dU0 = (wt.bed_orbital_velocity_amplitude(x + dx, H, k, om, h)
           - wt.bed_orbital_velocity_amplitude(x - dx, H, k, om, h)) / (2 * dx)
    np.testing.assert_allclose(wt.streaming_velocity_edge(x, H, k, om, h), -0.75 * U0 * dU0 / om,
                               rtol=1e-7)


def test_inner_streaming_profile_rederived_numerically():
    """Re-derive the second-order mean flow in the Stokes layer from the first-order fields.

    nu d2(u_mean)/dz2 = <u1 du1/dx + w1 du1/dz> - <U dU/dx>, u_mean(0) = 0, du_mean/dz(inf) = 0,
    with u1 from the Stokes solution under U = U0(x) sin wt and w1 from continuity (both
    computed numerically here). The result must equal (U0 U0'/w) f(z/delta) and reach the S1
    edge value -3/4 U0 U0'/w; REFERENCE §2: reversal below ~1.2 delta, peak ~ +0.13 at ~0.54 delta.
    """
    T, H, h, k, om = _wave(0)
    L = 2 * math.pi / k
    nu = wt.KINEMATIC_VISCOSITY
    delta = wt.stokes_layer_thickness(T, nu)
    x0, dx = L / 8, 1e-5 * L
    z = np.linspace(0.0, 25 * delta, 5001)
    tt = np.arange(64) / 64 * T
    U = lambda x: wt.bed_orbital_velocity_amplitude(x, H, k, om, h)

    def u1(x):   # (nt, nz)
        return U(x) * np.sin(om * tt)[:, None] + wt.stokes_layer_velocity_defect(U(x), z[None, :], tt[:, None], om, delta)

    ua, ub, uc = u1(x0 - dx), u1(x0), u1(x0 + dx)
    dudx = (uc - ua) / (2 * dx)
    dudz = np.gradient(ub, z, axis=1)
    w1 = -np.concatenate([np.zeros((tt.size, 1)),
                          np.cumsum(0.5 * (dudx[:, 1:] + dudx[:, :-1]) * np.diff(z), axis=1)], axis=1)
    Ux = U(x0) * np.sin(om * tt)
    dUx = (U(x0 + dx) - U(x0 - dx)) / (2 * dx) * np.sin(om * tt)
    rhs = (np.mean(ub * dudx + w1 * dudz, axis=0) - np.mean(Ux * dUx)) / nu
    # integrate twice: du/dz = -int_z^inf rhs, u = int_0^z du/dz
    seg = 0.5 * (rhs[1:] + rhs[:-1]) * np.diff(z)
    dudz_mean = -np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
    u_mean = np.concatenate([[0.0], np.cumsum(0.5 * (dudz_mean[1:] + dudz_mean[:-1]) * np.diff(z))])
    scale = U(x0) * (U(x0 + dx) - U(x0 - dx)) / (2 * dx) / om
    f_num = u_mean / scale
    zeta = z / delta
    np.testing.assert_allclose(f_num, wt.streaming_inner_profile(zeta), atol=3e-3)
    assert f_num[-1] == pytest.approx(-0.75, abs=3e-3)
    f = wt.streaming_inner_profile(np.linspace(0, 3, 30001))
    zz = np.linspace(0, 3, 30001)
    assert wt.streaming_inner_profile(0.0) == pytest.approx(0.0, abs=1e-15)
    assert wt.streaming_inner_profile(60.0) == pytest.approx(-0.75, abs=1e-15)
    crossing = zz[1:][np.diff(np.sign(f)) < 0][0]
    assert 1.1 < crossing < 1.3
    assert f.max() == pytest.approx(0.13, abs=0.005)
    assert zz[np.argmax(f)] == pytest.approx(0.54, abs=0.02)
    # J(zeta) = int_0^zeta (f + 3/4)
    J_num = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1] + 1.5) * np.diff(zz))])
    np.testing.assert_allclose(wt.streaming_inner_displacement(zz), J_num, atol=1e-7)
    assert wt.streaming_inner_displacement(80.0) == pytest.approx(13 / 8, abs=1e-12)


@pytest.mark.parametrize("with_layer", [False, True])
def test_steady_streaming_field_conserves_mass_and_meets_boundary_conditions(with_layer):
    T, H, h, k, om = _wave(0)
    L = 2 * math.pi / k
    delta = wt.stokes_layer_thickness(T) if with_layer else None
    us = wt.streaming_velocity_edge(L / 8, H, k, om, h)
    zeta_fine = np.linspace(0, 40, 8001) * wt.stokes_layer_thickness(T)
    z = np.unique(np.concatenate([zeta_fine, np.linspace(0, h, 30001)]))
    x = np.array([0.05, L / 8, 0.3, L / 4 + 0.1])[:, None]
    u = wt.steady_streaming_u(x, z[None, :], H, k, om, h, delta)
    w = wt.steady_streaming_w(x, z[None, :], H, k, om, h, delta)
    # zero net volume flux through every column (the return flow balances the near-bed drift)
    flux = np.trapezoid(u, z, axis=1)
    assert np.max(np.abs(flux)) < 1e-7 * abs(us) * h
    # w = 0 at the bed and at the mean surface
    assert np.max(np.abs(w[:, 0])) < 1e-12 and np.max(np.abs(w[:, -1])) < 1e-9 * abs(us)
    # continuity du/dx + dw/dz = 0
    d = 1e-6
    dudx = (wt.steady_streaming_u(x + d, z[None, :], H, k, om, h, delta)
            - wt.steady_streaming_u(x - d, z[None, :], H, k, om, h, delta)) / (2 * d)
    dwdz = np.gradient(w, z, axis=1)
    # relative to max|du/dx|: np.gradient is O(dz^2), with dz = delta/200 in the layer,
    # (1/200)^2 = 2.5e-5; measured 5.5e-6 with the layer and 7e-9 without (x-step 1e-6 to
    # 1e-4 alike); 1e-4 leaves a factor 18 and catches a 1 % error in w
    dudx_max = np.max(np.abs(dudx)[:, 2:-2])
    assert dudx_max > abs(us) * k                                       # ~2 |us| k here
    assert np.max(np.abs(dudx + dwdz)[:, 2:-2]) < 1e-4 * dudx_max
    # the edge value S1 at the bottom of the interior solution
    if delta is None:
        assert u[1, 0] == pytest.approx(us, rel=1e-9)
    else:
        assert u[1, 0] == pytest.approx(0.0, abs=1e-15)                      # no slip
        i_edge = np.searchsorted(z, 12 * delta)                               # layer edge
        # the interior carries the flux that cancels the inner layer's: -(U0U0'/w) delta 13/8
        amp = 0.5 * H * H * om * k / math.sinh(k * h) ** 2
        interior = wt.streaming_interior_streamfunction_dz(z[i_edge], H, k, om, h,
                                                            flux_top=-amp * delta * 13 / 8)
        # above the layer the total equals the interior solution (inner defect ~ 10 e^-12) ...
        assert u[1, i_edge] == pytest.approx(interior * math.sin(2 * k * L / 8), rel=2e-3)
        # ... whose value at the bottom is the S1 edge value
        assert wt.streaming_interior_streamfunction_dz(0.0, H, k, om, h) * math.sin(2 * k * L / 8) \
            == pytest.approx(us, rel=1e-9)
        i_in = np.searchsorted(z, 0.5 * delta)
        assert u[1, i_in] > 0                                                 # reversed drift inside
    # stress-free mean surface, biharmonic interior
    psi = wt.streaming_interior_streamfunction
    zz = np.linspace(0, h, 201)
    P = psi(zz, H, k, om, h)
    m = 2 * k
    dz = zz[1] - zz[0]
    d2 = (P[1:-1][1:-1] * -2 + P[1:-3] + P[3:-1]) / dz ** 2                     # central, O(dz^2)
    d4 = (P[4:] - 4 * P[3:-1] + 6 * P[2:-2] - 4 * P[1:-3] + P[:-4]) / dz ** 4
    resid = d4 - 2 * m * m * d2 + m ** 4 * P[2:-2]
    assert np.max(np.abs(resid)) < 1e-3 * m ** 4 * np.max(np.abs(P))
    dpsi = wt.streaming_interior_streamfunction_dz
    assert (dpsi(h, H, k, om, h) - dpsi(h - 1e-6, H, k, om, h)) / 1e-6 == pytest.approx(0.0, abs=1e-4 * abs(us) / h)


# ------------------------------------------------------------------ sediment helpers (REFERENCE §0, §6)
@pytest.mark.parametrize("i,theta_swart,theta_soulsby", [(0, 0.045, 0.037), (1, 0.076, 0.072),
                                                         (2, 0.051, 0.047), (3, 0.048, 0.047)])
def test_shields_number_at_node_X6(i, theta_swart, theta_soulsby):
    T, H, h, k, om = _wave(i)
    L = 2 * math.pi / k
    Ub = wt.bed_orbital_velocity_amplitude(L / 4, H, k, om, h)
    A = wt.bed_orbital_excursion_amplitude(L / 4, H, k, h)
    th = wt.wave_shields_number_max(Ub, A, 0.004, "swart")
    # X6: +-20 % (friction-law spread); the REFERENCE numbers come from this very formula
    # (2 significant digits), so also hold them to their rounding
    assert th == pytest.approx(theta_swart, rel=0.20)
    assert th == pytest.approx(theta_swart, abs=6e-4)
    assert wt.wave_shields_number_max(Ub, A, 0.004, "soulsby") == pytest.approx(theta_soulsby, abs=6e-4)
    with pytest.raises(ValueError, match="friction"):
        wt.wave_shields_number_max(Ub, A, 0.004, "nikuradse")


def test_critical_shields_and_settling_velocity_F1_F2():
    assert wt.dimensionless_grain_size(0.004) == pytest.approx(101.2, abs=0.06)   # REFERENCE §6
    assert wt.critical_shields_soulsby_whitehouse(0.004) == pytest.approx(0.050, abs=6e-4)  # §0
    ws = wt.settling_velocity(0.004)
    assert ws == pytest.approx(0.4571, abs=6e-5)                                  # F1
    assert ws * 0.004 / wt.KINEMATIC_VISCOSITY == pytest.approx(1829, abs=1)       # Re
    assert float(wt.drag_coefficient_project(1829)) == pytest.approx(0.4131, abs=1e-4)
    assert wt.settling_velocity_ferguson_church(0.004, 18, 0.4) == pytest.approx(0.4500, abs=6e-5)  # F2
    assert wt.settling_velocity_ferguson_church(0.004, 18, 1.0) == pytest.approx(0.2879, abs=6e-5)


@pytest.mark.parametrize("i,S_cm", [(0, 1.350), (1, 2.681), (2, 2.657), (3, 3.783)])
def test_xie_scour_formula_X1(i, S_cm):
    T, H, h, k, om = _wave(i)
    assert 100 * wt.xie_scour_depth(H, k, h) == pytest.approx(S_cm, abs=1e-3)   # X1: 1e-3 cm


@pytest.mark.parametrize("i,ustar,ratio,ursell", [(0, 0.054, 0.19, 5.4), (1, 0.070, 0.24, 11.1),
                                                  (2, 0.057, 0.20, 11.7), (3, 0.056, 0.19, 18.4)])
def test_case_summary_mobility_and_ursell(i, ustar, ratio, ursell):
    T, H = XIE[i]
    s = wt.case_summary(T, H, H_DEPTH, D=0.004)
    # REFERENCE §3 mobility table (u*_max at the node, u*/w_s with Ferguson-Church natural w_s)
    assert s["shear_velocity_max_node"] == pytest.approx(ustar, abs=6e-4)
    assert s["u_star_over_w_s_natural"] == pytest.approx(ratio, abs=6e-3)
    assert s["ursell"] == pytest.approx(ursell, abs=0.06)                  # REFERENCE §1 table
    assert s["xie_scour_depth"] == wt.xie_scour_depth(H, s["k"], H_DEPTH)
