"""Analysis: wave-theory formulas (REFERENCE W1, W2, W5, S1, S2, X1, M1, M2) and the bed profile
functions on synthetic disc beds with known answers (sinusoidal bed of known amplitude, phase,
period; hexagonal packing fraction)."""
import math

import numpy as np
import pytest

from analysis import bed, synthetic, wave_theory

D = 0.004
# REFERENCE §1 table / §9: T, H, L (linear), kh, U_b node, A node (mm), S_Xie (cm), LH max (cm/s),
# delta (mm)
CASES = [(1.17, 0.050, 1.7118, 1.1012, 0.2007, 37.4, 1.350, 1.03, 0.610),
         (1.32, 0.075, 2.0020, 0.9415, 0.3284, 69.0, 2.681, 2.67, 0.648),
         (1.53, 0.055, 2.3981, 0.7860, 0.2598, 63.3, 2.657, 1.61, 0.698),
         (1.86, 0.055, 3.0045, 0.6274, 0.2776, 82.2, 3.783, 1.79, 0.769)]


@pytest.mark.parametrize("T,H,L,kh,Ub,A_mm,S_cm,lh_cm,delta_mm", CASES)
def test_wave_formulas_against_reference(T, H, L, kh, Ub, A_mm, S_cm, lh_cm, delta_mm):
    h = 0.30
    k = wave_theory.wavenumber(T, h)
    # W1, W2: tabulated to 5 significant figures -> 1e-4 relative
    assert wave_theory.wavelength(T, h) == pytest.approx(L, rel=1e-4)
    assert k * h == pytest.approx(kh, rel=1e-4)
    assert (2 * math.pi / T) ** 2 == pytest.approx(9.81 * k * math.tanh(k * h), rel=1e-12)
    # W5: near-bed velocity amplitude at the node, tabulated to 4 digits
    assert float(wave_theory.near_bed_velocity_amplitude(L / 4, H, T, h)) == pytest.approx(Ub, rel=1e-3)
    # the node excursion A = U_b/omega = H/sinh(kh), tabulated to 0.1 mm
    A = wave_theory.node_excursion_amplitude(H, T, h)
    assert A * 1e3 == pytest.approx(A_mm, abs=0.051)
    assert A * 2 * math.pi / T == pytest.approx(float(wave_theory.near_bed_velocity_amplitude(L / 4, H, T, h)),
                                                rel=1e-9)
    # X1: Xie formula, exact to 1e-3 cm
    assert wave_theory.xie_max_scour(H, T, h) * 100 == pytest.approx(S_cm, abs=1e-3)
    # S1: max |u_s| at L/8, negative there (toward the wall = the antinode), 3 significant digits
    u8 = float(wave_theory.longuet_higgins_streaming(L / 8, H, T, h))
    assert u8 < 0 and -u8 * 100 == pytest.approx(lh_cm, abs=0.006)
    assert float(wave_theory.longuet_higgins_streaming(3 * L / 8, H, T, h)) > 0   # toward L/2
    # S2: Stokes length
    assert wave_theory.stokes_length(T) * 1e3 == pytest.approx(delta_mm, abs=1e-3)


def test_bed_flux_mpm_reference_values():
    # REFERENCE M1 (a=8.5, n=1.5) and M2 (a=7.5, n=1.1), tau*_c = 0.055, 1e-5 relative
    ts = [0.2, 0.4, 0.6, 0.8]
    np.testing.assert_allclose(wave_theory.bed_flux_mpm(ts, 8.5, 1.5), [0.46932, 1.72245, 3.41990, 5.46579],
                               rtol=1e-5)
    np.testing.assert_allclose(wave_theory.bed_flux_mpm(ts, 7.5, 1.1), [0.89653, 2.32628, 3.84678, 5.42542],
                               rtol=1e-5)
    assert wave_theory.bed_flux_mpm(0.05) == 0.0


def test_disc_area_below_is_the_exact_segment_area():
    r = 0.002
    assert bed.disc_area_below(-r, r) == pytest.approx(0.0, abs=1e-18)
    assert bed.disc_area_below(0.0, r) == pytest.approx(0.5 * math.pi * r * r, rel=1e-14)
    assert bed.disc_area_below(2 * r, r) == pytest.approx(math.pi * r * r, rel=1e-14)
    y = 0.3 * r      # numerical integral of the chord 2 sqrt(r^2 - s^2) from -r to y
    s = np.linspace(-r, y, 200001)
    num = np.trapezoid(2 * np.sqrt(np.maximum(r * r - s * s, 0)), s)
    assert bed.disc_area_below(y, r) == pytest.approx(num, rel=1e-6)


def test_solid_fraction_of_hexagonal_packing():
    # hexagonal packing of equal discs fills pi / (2 sqrt 3) = 0.9069 of the plane
    x, z, _ = synthetic.lattice_bed(lambda xx: 0 * xx, 0.0, 0.4, D, n_rows=8)
    g = bed.ProfileGrid.for_grains(x, z, np.full(x.size, D), 2.0, 0.25)
    phi = bed.solid_fraction(g, x, z, np.full(x.size, D))
    interior = phi[5:-5, :][:, (g.z_centres > z.min() + 2 * D) & (g.z_centres < z.max() - 2 * D)]
    assert interior.mean() == pytest.approx(math.pi / (2 * math.sqrt(3)), rel=0.01)
    # total area is conserved exactly
    assert phi.sum() * g.bin_width * g.slab_height == pytest.approx(x.size * math.pi * D * D / 4, rel=1e-12)


def _sinusoidal_bed(amplitude, L, phase_x=0.0, length=1.25):
    surf = lambda xx: amplitude * np.cos(4 * np.pi * (xx - phase_x) / L)  # noqa: E731
    x, z, fixed = synthetic.lattice_bed(surf, 0.0, length * L, D, n_rows=5)
    return surf, x, z


def test_bed_profile_of_a_sinusoidal_bed():
    L = 1.7118
    A = 0.015
    flat, x0, z0 = _sinusoidal_bed(0.0, L)
    surf, x1, z1 = _sinusoidal_bed(A, L)
    g = bed.ProfileGrid.for_grains(x1, z1, np.full(x1.size, D), 2.0, 0.25)
    zb0, _ = bed.bed_surface(g, x0, z0, np.full(x0.size, D))
    zb1, _ = bed.bed_surface(g, x1, z1, np.full(x1.size, D))
    zb0, zb1 = bed.smooth_profile(zb0, 3), bed.smooth_profile(zb1, 3)
    inner = (g.x_centres > 3 * D) & (g.x_centres < 1.25 * L - 3 * D)
    # z_b follows the surface to a constant offset; the residual is well below a grain (0.15 D)
    err = (zb1 - surf(g.x_centres))[inner]
    assert np.max(np.abs(err - err.mean())) < 0.15 * D
    assert abs(err.mean()) < 0.25 * D
    erosion = zb0 - zb1
    # Zs in the window [L/8, 3L/8]: the trough depth A at x = L/4 (0.15 D tolerance, as above)
    zs, xs = bed.scour_depth_in_window(g.x_centres, erosion, L / 8, 3 * L / 8)
    assert zs == pytest.approx(A, abs=0.15 * D)
    assert xs == pytest.approx(L / 4, abs=2 * g.bin_width)
    sd = bed.scour_and_deposition(g.x_centres[inner], erosion[inner], 1.1 * L)
    assert sd["deposition_height"] == pytest.approx(A, abs=0.15 * D)
    assert min(abs(sd["deposition_x"] - q) for q in (0.0, 0.5 * L, L)) < 3 * g.bin_width
    # pattern period L/2: sinusoid fit to 1 %, first minimum at L/4; extrema spacing to 3 %
    lam, amp, xmin, ev = bed.pattern_period_fit(g.x_centres[inner], zb1[inner], 0.2 * L, 1.2 * L)
    assert lam == pytest.approx(L / 2, rel=0.01)
    assert amp == pytest.approx(A, rel=0.05)
    assert xmin == pytest.approx(L / 4, abs=0.01 * L)
    assert ev > 0.99
    per, minima = bed.extrema_spacing(g.x_centres[inner], zb1[inner], 0.5 * A)
    assert per == pytest.approx(L / 2, rel=0.03)
    assert minima[0] == pytest.approx(L / 4, abs=3 * g.bin_width)


def test_shifted_pattern_phase_and_a_coarser_period():
    # a bed-load-like pattern: minima at L/8 + n L/2 (shift L/8) -> the fit finds phase and period
    L = 2.0
    surf, x, z = _sinusoidal_bed(0.01, L, phase_x=L / 8 + L / 4)
    g = bed.ProfileGrid.for_grains(x, z, np.full(x.size, D), 2.0, 0.25)
    zb, _ = bed.bed_surface(g, x, z, np.full(x.size, D))
    lam, amp, xmin, ev = bed.pattern_period_fit(g.x_centres, zb, 0.2 * L, 1.2 * L)
    assert lam == pytest.approx(L / 2, rel=0.01)
    assert xmin == pytest.approx(L / 8, abs=0.01 * L)


def test_grains_above_a_gap_do_not_raise_the_bed():
    x, z, _ = synthetic.lattice_bed(lambda xx: 0 * xx, 0.0, 0.2, D, n_rows=4)
    g = bed.ProfileGrid.for_grains(x, z, np.full(x.size, D), 2.0, 0.25)
    zb_ref, _ = bed.bed_surface(g, x, z, np.full(x.size, D))
    xs = np.concatenate([x, [0.05, 0.1, 0.1]])
    zs = np.concatenate([z, [3 * D, 6 * D, 10 * D]])     # saltating / suspended grains
    zb, _ = bed.bed_surface(g, xs, zs, np.full(xs.size, D))
    np.testing.assert_allclose(zb, zb_ref, atol=1e-12)
    # an empty bin is NaN (no bed), not zero
    g2 = bed.ProfileGrid(-0.1, 0.2, g.z0, g.z_edges[-1], 2 * D, 0.25 * D)
    zb2, _ = bed.bed_surface(g2, x, z, np.full(x.size, D))
    assert np.isnan(zb2[0]) and np.isfinite(zb2[-3])


def test_power_law_fit_recovers_exponent():
    t = np.linspace(0.5, 60, 80)
    y = 0.08 * t ** 0.37
    fit = bed.power_law_fit(t, y, t_min=1.0)
    assert fit["a"] == pytest.approx(0.08, rel=1e-10)
    assert fit["b"] == pytest.approx(0.37, rel=1e-10)
    assert fit["n"] == int(np.sum(t >= 1.0))
    assert bed.power_law_fit([1, 2], [0.1, 0.2]) is None
    assert bed.power_law_fit(t, -y) is None          # no positive scour: no fit


def test_saturation_fit_recovers_a_known_equilibrium_and_refuses_a_growing_run():
    """S(t) = S_eq (1 - e^(-t/T_s)) (REFERENCE §3, time development): exact data with T_s = 12 T
    over 60 T give S_eq and T_s back; with T_s = 400 T the 60 T record is still in its growth
    phase, so S_eq is not identified (None, with the reason) although the fit itself is close."""
    t = np.linspace(0.1, 60, 600)
    y = 0.45 * -np.expm1(-t / 12.0)
    fit = bed.saturation_fit(t, y, t_min=2.0)
    assert fit["identified"] and fit["reason"] is None
    assert fit["s_eq"] == pytest.approx(0.45, rel=1e-6)
    assert fit["tau"] == pytest.approx(12.0, rel=1e-6)
    assert fit["r2"] == pytest.approx(1.0, abs=1e-10) and fit["n"] == int(np.sum(t >= 2.0))
    # noise of 2 % of S_eq: still within 3 %
    rng = np.random.default_rng(3)
    noisy = bed.saturation_fit(t, y + 0.009 * rng.standard_normal(t.size), t_min=2.0)
    assert noisy["s_eq"] == pytest.approx(0.45, rel=0.03)
    grow = bed.saturation_fit(t, 2.0 * -np.expm1(-t / 400.0), t_min=2.0)
    assert not grow["identified"] and grow["s_eq"] is None and "still growing" in grow["reason"]
    assert grow["tau_fit"] > 30.0                      # the record: T_s beyond half the run
    assert bed.saturation_fit(t[:3], y[:3]) is None
    assert bed.saturation_fit(t, -y) is None
    # fewer than 4 points of positive scour: no fit (ten points, three positive)
    few = np.r_[-np.ones(7), 0.1, 0.2, 0.3]
    assert bed.saturation_fit(np.arange(1.0, 11.0), few) is None
    assert bed.saturation_fit(np.arange(1.0, 12.0), np.r_[few, 0.4]) is not None


def test_first_hole_is_the_one_in_front_of_the_wall():
    """REFERENCE X3 tests the hole in front of the wall: on a bed 1.25 L long whose second
    hole (3L/4) is 10 % deeper than the first (L/4), the deepest scour of the whole bed is the
    second, and bed.first_hole finds the first (within the first half wavelength)."""
    L = 1.7118
    x = np.linspace(0.0, 1.25 * L, 2001)
    erosion = 0.01 * np.sin(2 * np.pi * (x - L / 8) / (L / 2)) * np.where(x > L / 2, 1.1, 1.0)
    whole = bed.scour_and_deposition(x, erosion, 1.2 * L)
    first = bed.first_hole(x, erosion, L, 1.2 * L)
    assert whole["scour_x"] == pytest.approx(0.75 * L, abs=1e-3 * L)
    assert whole["scour_depth"] == pytest.approx(0.011, rel=1e-4)
    assert first["scour_x"] == pytest.approx(0.25 * L, abs=1e-3 * L)
    assert first["scour_depth"] == pytest.approx(0.010, rel=1e-4)
    # a bed shorter than L/2 ends the search at its interior
    short = bed.first_hole(x, erosion, L, 0.2 * L)
    assert short["scour_x"] <= 0.2 * L


def test_hole_flanks_of_a_known_asymmetric_hole_and_a_sinusoid():
    """bed.hole_flanks on profiles with known slopes: a V-shaped hole (wall side 0.20, seaward
    0.30, crests 2 cm and 3 cm above the hole) on 2 D bins with ±0.3 mm noise, smoothed as the
    pipeline's profile, and a sinusoidal bed
    z = a cos(2π x/λ), whose steepest slope is 2π a/λ and whose slope over the middle 80 % of the
    rise is 1.6 a / (Δθ λ/2π), Δθ = acos(−0.8) − acos(0.8)."""
    D = 0.004
    x = np.arange(0.0, 0.6, 2 * D) + D
    xh = 0.25
    z = np.where(x < xh, 0.20 * (xh - x), 0.30 * (x - xh))
    z = np.minimum(z, np.where(x < xh, 0.02, 0.03)) - 0.02
    z = z + np.random.default_rng(3).uniform(-3e-4, 3e-4, x.size)
    z = bed.smooth_profile(z, 3)                 # as the pipeline: 5 D moving average on 2 D bins
    k = int(np.argmin(z))
    f = bed.hole_flanks(x, z, x[k], 0.0, 0.6, 10 * D)
    assert f["wall"]["steepest"] == pytest.approx(0.20, rel=0.08)
    assert f["sea"]["steepest"] == pytest.approx(0.30, rel=0.08)
    # the 3-bin average fills the V's tip by (0.20 + 0.30) 2D / 3 = 1.3 mm
    assert f["wall"]["crest_height"] == pytest.approx(0.02, abs=2e-3)
    assert f["sea"]["crest_height"] == pytest.approx(0.03, abs=2e-3)
    assert f["wall"]["mean"] == pytest.approx(0.20, rel=0.1)
    assert f["sea"]["mean"] == pytest.approx(0.30, rel=0.1)
    # a sinusoid: hole at λ/2, crests at 0 and λ
    lam, a = 0.8, 0.01
    xs = np.linspace(0.0, lam, 401)
    zs = a * np.cos(2 * np.pi * xs / lam)
    g = bed.hole_flanks(xs, zs, lam / 2, 0.0, lam, 10 * D)
    for side in ("wall", "sea"):
        assert g[side]["steepest"] == pytest.approx(2 * np.pi * a / lam, rel=0.01)
        dth = math.acos(-0.8) - math.acos(0.8)
        assert g[side]["mean"] == pytest.approx(1.6 * a / (dth * lam / (2 * np.pi)), rel=0.01)
        assert g[side]["crest_height"] == pytest.approx(2 * a, rel=1e-6)
    # no crest above the hole on one side (the hole at the end of the profile): None, not 0
    mono = bed.hole_flanks(xs[:201], zs[:201], lam / 2, 0.0, lam, 10 * D)
    assert mono["sea"] is None and mono["wall"]["crest_height"] == pytest.approx(2 * a, rel=1e-6)


def test_a_loose_pocket_inside_the_bed_is_told_by_the_solid_above_its_surface():
    """A pocket of two missing grain layers (1.7 D) near the bottom of a twenty-layer hexagonal bed
    (synthetic.lattice_bed, ten grains a column), over the surface's one-grain gap, is read as the surface (the lowest dense layer with a gap above it: the
    definition of surface_from_solid_fraction, kept as it is); solid_above_surface tells it from
    the bed: the rows above the pocket (more than 5 D of solid) against less than half a grain
    on the intact bed and under a grain hopping above it (one disc in a 2 D bin: π/8 D)."""
    x, z, _ = synthetic.lattice_bed(lambda xx: 0 * xx, 0.0, 0.2, D, n_rows=10)
    rows = np.unique(np.round(z, 9))
    pocket = (x > 0.08) & (x < 0.12) & np.isin(np.round(z, 9), rows[1:3])
    xs = np.concatenate([x[~pocket], [0.03]])
    zs = np.concatenate([z[~pocket], [z.max() + 3 * D]])     # one grain hopping above the bed
    d = np.full(xs.size, D)
    g = bed.ProfileGrid.for_grains(xs, zs, d, 2.0, 0.25)
    zb, phi = bed.bed_surface(g, xs, zs, d)
    above = bed.solid_above_surface(g, phi, zb) / D
    inside = (g.x_centres > 0.09) & (g.x_centres < 0.11)
    intact = ((g.x_centres > 2 * D) & (g.x_centres < 0.07)) | ((g.x_centres > 0.13) & (g.x_centres < 0.2 - 2 * D))
    assert np.all(zb[inside] < rows[4]) and np.all(zb[intact] > rows[-1])     # fell to the pocket
    assert np.all(above[inside] > 5.0)
    assert np.nanmax(above[intact]) < 0.5
    # the slabs summed are exactly the ones at or above z_b
    i = int(np.flatnonzero(inside)[0])
    j0 = int(np.ceil((zb[i] - g.z0) / g.slab_height))
    assert above[i] * D == pytest.approx(phi[i, j0:].sum() * g.slab_height, rel=1e-12)
