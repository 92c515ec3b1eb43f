"""Analysis: period means and streaming on a fluid field with a known mean flow (REFERENCE S1),
transport modes and the suspended-load ratio on grains at known heights and speeds."""
import math

import numpy as np
import pytest

from analysis import bed, streaming, synthetic, transport, wave_theory
from analysis.io import open_fluid, parse_case

CASE = {"name": "xie1", "T": 1.17, "H": 0.05, "h": 0.30}
D = 0.004


def test_time_weights_integrate_linear_and_periodic_signals():
    T = 1.17
    t = np.arange(0, 4 * T + 1e-12, T / 17.3)          # frames not aligned with the window ends
    a, b, n = streaming.whole_period_window(t[0], t[-1], T, 0.3, None)
    assert n == 3 and b - a == pytest.approx(3 * T) and b == pytest.approx(t[-1])
    w = streaming.time_weights(t, a, b)
    assert w.sum() == pytest.approx(1.0, rel=1e-12)
    assert np.sum(w * (2.0 + 3.0 * t)) == pytest.approx(2.0 + 3.0 * 0.5 * (a + b), rel=1e-12)  # exact
    # the mean of a sinusoid over whole periods vanishes (piecewise-linear quadrature, 17 frames/T)
    assert abs(np.sum(w * np.sin(2 * np.pi * t / T + 0.4))) < 5e-3
    assert streaming.whole_period_window(0.0, 0.9 * T, T) is None


@pytest.fixture(scope="module")
def fluid_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("fluid")
    case = parse_case(CASE)
    T, H, h, k = case["T"], case["H"], case["h"], case["k"]
    L = 2 * math.pi / k
    x = np.linspace(0, 1.2 * L, 49)
    z = np.arange(0, h + 2 * H, 0.01)
    times = np.arange(0, 3 * T + 1e-9, T / 16)
    out = {}
    for name, factor in (("toward", 0.7), ("reversed", -0.5)):
        out[name] = synthetic.write_fluid_file(
            d / f"{name}.nc", case, x, z, times,
            mean_u=lambda X, Z, f=factor: f * wave_theory.longuet_higgins_streaming(X, H, T, h, k),
            converged=(T / 2, 3 * T))
    return case, out


def test_period_mean_recovers_the_known_mean_flow(fluid_files):
    case, files = fluid_files
    T, H, h = case["T"], case["H"], case["h"]
    f = open_fluid(files["toward"], case)
    try:
        a, b, n = streaming.whole_period_window(f.time[0], f.time[-1], T, f.summary["converged_t0"],
                                                f.summary["converged_t1"])
        assert n == 2
        mean_u, wet = streaming.period_mean(f, "u", a, b, 0.9)
        X, Z = np.meshgrid(f.x, f.z)
        expect = 0.7 * wave_theory.longuet_higgins_streaming(X, H, T, h)
        # the oscillation averages out over whole periods: residual < 1 % of |u_s| max (1.03 cm/s)
        err = np.nanmax(np.abs(mean_u - expect))
        assert err < 1e-4
        # masked: the bed row (kernel-truncated fluid_fraction 0.5) and cells that dry in troughs
        assert not wet[0].any()
        assert wet[1].all()
        # at the wall (antinode, trough at h - H) the cells above the trough dry out once a period
        assert not wet[f.z > h - H, 0].any()
        assert wet[(f.z < h - H - 0.02) & (f.z > 0), 0].all()
        assert np.isnan(mean_u[f.z > h + H]).all()
        u_nb, z_used = streaming.near_bed_profile(f.z, mean_u)
        np.testing.assert_allclose(z_used, f.z[1])
        cmp = streaming.compare_with_longuet_higgins(f.x, u_nb, H, T, h)
        assert cmp["ratio"] == pytest.approx(0.7, abs=2e-3)
        assert cmp["direction_agreement"] == 1.0
        assert cmp["max_theory"] == pytest.approx(0.0103, abs=6e-5)          # REFERENCE S1 case 1
        u_h, z_h = streaming.near_bed_profile(f.z, mean_u, height=0.05)
        np.testing.assert_allclose(z_h, 0.05)
        np.testing.assert_allclose(u_h, u_nb, atol=1e-4)                    # uniform in z
    finally:
        f.close()


def test_reversed_streaming_is_reported_as_wrong_direction(fluid_files):
    case, files = fluid_files
    f = open_fluid(files["reversed"], case)
    try:
        a, b, _ = streaming.whole_period_window(f.time[0], f.time[-1], case["T"], 0, None)
        mean_u, _ = streaming.period_mean(f, "u", a, b, 0.9)
        u_nb, _ = streaming.near_bed_profile(f.z, mean_u)
        cmp = streaming.compare_with_longuet_higgins(f.x, u_nb, case["H"], case["T"], case["h"])
        assert cmp["ratio"] == pytest.approx(-0.5, abs=2e-3)
        assert cmp["direction_agreement"] == 0.0
    finally:
        f.close()


def test_point_series_and_sinusoid_fit_match_linear_theory(fluid_files):
    case, files = fluid_files
    T, H, h, k = case["T"], case["H"], case["h"], case["k"]
    f = open_fluid(files["toward"], case)
    try:
        L = 2 * math.pi / k
        u, wet, x_used = streaming.point_series(f, "u", L / 4, 0.25)
        amp, psi, mean = streaming.fit_sinusoid(f.time, u, T)
        theory = H * 2 * math.pi / T * math.cosh(k * 0.25) / math.sinh(k * h) * abs(math.sin(k * x_used))
        # linear interpolation of cosh(kz) over dz = 1 cm: relative error < k^2 dz^2 / 8 ~ 2e-4
        assert amp == pytest.approx(theory, rel=1e-3)
        assert psi == pytest.approx(0.0, abs=1e-3)        # u ∝ sin(ωt): crest at the wall at t = 0
    finally:
        f.close()


def test_classify_modes_by_height_speed_and_solid_fraction():
    # heights just either side of each bound (0.5, 4, 6 D) and of the speed / density thresholds
    zeta = np.array([-2.0, 0.2, 0.2, 2.0, 3.9, 5.0, 5.0, 8.0, 8.0, 20.0, -1.0, 0.45, 0.55, 4.1, 5.9, 6.1])
    speed = np.array([0.0, 0.005, 0.05, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.0, 0.3, 0.009, 0.009, 0.2, 0.2, 0.2])
    phi = np.array([0.8, 0.8, 0.8, 0.1, 0.0, 0.0, 0.4, 0.0, 0.3, 0.0, 0.8, 0.5, 0.1, 0.24, 0.0, 0.0])
    fixed = np.array([0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0])
    mode = transport.classify_modes(zeta, speed, phi, fixed, rest_speed=0.01, bed_layer=0.5,
                                    sheet_top=4.0, saltation_top=6.0, sheet_solid_fraction=0.25)
    S, H, A, U = transport.SHEET, transport.SALTATION, transport.SUSPENDED, transport.DEPOSITED
    assert mode.tolist() == [U, U, S, S, S, H, S, A, S, A, U, U, S, H, H, A]
    assert H == A - 1


def test_local_solid_fraction_excludes_the_grain_itself():
    x, z, _ = synthetic.lattice_bed(lambda xx: 0 * xx, 0.0, 0.2, D, n_rows=6)
    xs = np.concatenate([x, [0.1]])
    zs = np.concatenate([z, [12 * D]])
    d = np.full(xs.size, D)
    g = bed.ProfileGrid.for_grains(xs, zs, d, 2.0, 0.25)
    phi = bed.solid_fraction(g, xs, zs, d)
    loc = transport.local_solid_fraction(g, phi, xs, zs, d)
    assert loc[-1] == pytest.approx(0.0, abs=1e-12)                  # isolated grain
    deep = (z < z.max() - 3 * D) & (z > z.min() + 3 * D) & (x > 0.02) & (x < 0.18)
    # a grain inside a hexagonal packing (0.907) sees the others' fraction of its 2D x 2D box,
    # about 0.907 - (pi/4)/(2*2.25) = 0.73 (the box spans 9 quarter-diameter slabs)
    assert np.median(loc[:-1][deep]) == pytest.approx(0.907 - 0.25 * math.pi / (2 * 2.25), abs=0.06)


def test_suspended_ratio_and_loads_of_known_grains():
    # window of width 0.1 m at x = 0.2: 4 suspended grains at 0.3 m/s, 3 saltating at -0.2 m/s,
    # 6 sheet grains at 0.1 m/s, one suspended grain outside the window, and a fixed grain
    x = np.array([0.2] * 4 + [0.21] * 3 + [0.19] * 6 + [0.5, 0.2])
    u = np.array([0.3] * 4 + [-0.2] * 3 + [0.1] * 6 + [1.0, 5.0])
    mode = np.array([3] * 4 + [2] * 3 + [1] * 6 + [3, 0])
    fixed = np.array([0] * 14 + [1])
    loads = transport.mode_loads(x, u, np.full(x.size, D), mode, fixed, 0.2, 0.1)
    area = math.pi * D * D / 4
    np.testing.assert_allclose(loads, np.array([0, 6 * 0.1, 3 * 0.2, 4 * 0.3]) * area / 0.1, rtol=1e-12)
    assert transport.suspended_ratio(loads) == pytest.approx(1.2 / 2.4, rel=1e-12)
    assert math.isnan(transport.suspended_ratio(np.zeros(4)))


def test_phase_average_and_period_averaged_sediment_velocity():
    T = 1.17
    t = np.arange(0, 3 * T, T / 24)
    ph = transport.phase_of(t, T)
    centres, mean, cnt = transport.phase_bin_average(ph, np.sin(2 * np.pi * t / T), 4)
    assert cnt.tolist() == [18, 18, 18, 18]
    # each quarter holds the phases (6j + i)/24, i = 0..5, of three periods: its mean is the mean of
    # sin at those six phases (0.5496, 0.7163, -0.5496, -0.7163; the quarter-period integral 2/pi =
    # 0.637 lies between the first two, the samples being left-aligned)
    expected = [np.mean(np.sin(2 * np.pi * (6 * j + np.arange(6)) / 24)) for j in range(4)]
    np.testing.assert_allclose(mean, expected, rtol=1e-12, atol=1e-14)
    assert mean[0] == pytest.approx(0.5496, abs=1e-4) and mean[1] == pytest.approx(0.7163, abs=1e-4)
    g = transport.VelocityGrid(0.0, 0.1, 0.0, 0.05, 0.01)
    xg = np.array([0.015, 0.055])
    zg = np.array([0.015, 0.035])
    for tt in t:
        osc = 0.3 * np.sin(2 * np.pi * tt / T)
        g.add(xg, zg, np.array([osc + 0.02, osc - 0.01]), np.array([0.0, 0.005]))
    um, wm, c = g.mean()
    assert um[1, 1] == pytest.approx(0.02, abs=1e-12) and um[3, 5] == pytest.approx(-0.01, abs=1e-12)
    assert wm[3, 5] == pytest.approx(0.005, abs=1e-15)
    assert c[1, 1] == t.size and np.isnan(um[0, 0])


def test_suspended_ratio_from_stage_flux_diagnostics():
    T = 1.17
    t = np.arange(0, 4 * T, T / 20)
    s = np.sin(2 * np.pi * t / T)
    # bed load 3x, saltation 1x, suspended 1x the oscillating flux; first two periods excluded
    flux = np.column_stack([3 * s, 1 * s, 1 * s])
    mean, centres, per_bin = transport.flux_suspended_ratio(t, flux, ["bed_load", "saltation", "suspended"],
                                                            2 * T, T, 4)
    assert mean == pytest.approx(0.2, rel=1e-12)
    np.testing.assert_allclose(per_bin, 0.2, rtol=1e-12)
    # suspension in the first half period only: 1/5 in the first two phase bins, 0 in the last two,
    # and 1/9 over the cycle (the suspended |flux| is half of one mode's, of 4 + 1/2 modes')
    flux = np.column_stack([3 * s, 1 * s, np.maximum(s, 0.0)])
    mean, centres, per_bin = transport.flux_suspended_ratio(t, flux, ["bed_load", "saltation", "suspended"],
                                                            2 * T, T, 4)
    np.testing.assert_allclose(centres, [0.125, 0.375, 0.625, 0.875])
    np.testing.assert_allclose(per_bin, [0.2, 0.2, 0.0, 0.0], rtol=1e-12, atol=1e-12)
    assert mean == pytest.approx(1 / 9, rel=1e-12)
    assert transport.flux_suspended_ratio(t, flux, ["bed_load", "saltation", "x"], 0, T, 4) is None


def test_streaming_falls_back_to_the_stored_cycle(tmp_path):
    # frames cover half a period only; the file carries the phase-averaged cycle (16 phases)
    from analysis.case import run_case
    case = parse_case(CASE)
    T, H, h, k = case["T"], case["H"], case["h"], case["k"]
    L = 2 * math.pi / k
    f = synthetic.write_fluid_file(
        tmp_path / "f.nc", case, np.linspace(0, L, 41), np.arange(0, h + 2 * H, 0.01),
        np.arange(0, 0.5 * T, T / 20),
        mean_u=lambda X, Z: 0.7 * wave_theory.longuet_higgins_streaming(X, H, T, h, k),
        converged=(0.0, 0.5 * T), cycle_phases=16)
    m = run_case(tmp_path / "out", CASE, {"figures": False}, fluid_path=f)
    assert m["fluid"]["streaming_source"] == "u_cycle"
    assert m["fluid"]["streaming_ratio"] == pytest.approx(0.7, abs=2e-3)
    assert m["fluid"]["periods"] == 0 and "fig4_point" not in m["fluid"]


def test_trailing_periods_hold_each_phase_once():
    """The cycle and final windows are half-open, (t_end − nT, t_end]: frames every T/8 give 8 per
    period. A closed window of n whole periods holds its first phase twice (both ends)."""
    T = 1.17
    t = 2 * T + np.arange(0, 6.25 * T + 1e-9, T / 8)
    for n in (1, 3, 5):
        sel = transport.trailing_periods(t, t[-1], n, T)
        assert sel.sum() == 8 * n
        assert len(set(np.round(transport.phase_of(t[sel], T) * 8).astype(int) % 8)) == 8
    # the mean of u = U sin ωt over the window is 0 (the closed window gave U/41 for n = 5)
    u = 0.2 * np.sin(2 * np.pi * t / T)
    assert abs(np.mean(u[transport.trailing_periods(t, t[-1], 5, T)])) < 1e-15


def test_case_windows_average_a_heaving_grain_to_zero(tmp_path):
    """End to end through analyze_sediment: one free grain above a lattice bed with u = U sin ωt,
    frames every T/8 over 6.25 periods ending at phase 1/4. The period-averaged grain velocity
    (Fig. 12) over the 5-period cycle window is 0 to round-off (the closed window of before gave
    U/41 = 4.9 mm/s, half of test 1's Longuet-Higgins streaming); 8 frames per period."""
    from analysis import case as case_mod
    from analysis.io import open_sediment, parse_options
    case = parse_case(CASE)
    T, L = case["T"], 2 * math.pi / case["k"]
    xb, zb, fixed = synthetic.lattice_bed(lambda xx: 0 * xx, 0.0, 0.6 * L, D, 5)
    nb = xb.size
    times = 2 * T + np.arange(0, 6.25 * T + 1e-9, T / 8)
    snaps = (dict(x=np.r_[xb, L / 8], z=np.r_[zb, 10 * D], u=np.r_[np.zeros(nb), 0.2 * math.sin(2 * math.pi * t / T)],
                  w=np.zeros(nb + 1), omega=np.zeros(nb + 1)) for t in times)
    p = synthetic.write_sediment_file(tmp_path / "s.nc", case, times, snaps, np.full(nb + 1, D), np.r_[fixed, 0])
    opts = parse_options({"smoothing_diameters": 0})
    s = case_mod.analyze_sediment(open_sediment(p, case), case, opts)
    assert s["n_cycle_snapshots"] == 8 * opts["cycle_window_periods"] == 40
    assert s["n_final_snapshots"] == 8
    vg = s["vgrid"]
    i, j = int((L / 8 - vg.x0) // vg.cell), int((10 * D - vg.z0) // vg.cell)
    assert s["vg_count"][j, i] == 40 and abs(s["vg_u"][j, i]) < 1e-12


def test_a_grain_at_rest_beyond_the_grid_end_is_deposited(tmp_path):
    """The profile grid covers the initial bed; a grain that slumps past its seaward end and rests
    on the bottom is measured from the nearest end bin's surface (ζ < 0, deposited), not from the
    grid floor (ζ = 1.5, which made it sheet load)."""
    from analysis.io import open_sediment, parse_options
    from analysis.snapshots import SnapshotAnalyzer
    case = parse_case(CASE)
    T, L = case["T"], 2 * math.pi / case["k"]
    xb, zb, fixed = synthetic.lattice_bed(lambda xx: 0 * xx, 0.0, 0.6 * L, D, 5)
    nb = xb.size
    times = np.array([2 * T, 2 * T + T / 8])
    ends = [(0.6 * L - D, zb.max()), (0.6 * L + 3 * D, zb.min())]
    snaps = (dict(x=np.r_[xb, xe], z=np.r_[zb, ze], u=np.zeros(nb + 1), w=np.zeros(nb + 1),
                  omega=np.zeros(nb + 1)) for xe, ze in ends)
    p = synthetic.write_sediment_file(tmp_path / "s.nc", case, times, snaps, np.full(nb + 1, D), np.r_[fixed, 0])
    an = SnapshotAnalyzer(open_sediment(p, case), parse_options({}))
    s = an.analyze(1)
    assert s.x[-1] > an.grid.x_edges[-1]
    assert s.zeta[-1] < 0 and s.mode[-1] == transport.DEPOSITED
