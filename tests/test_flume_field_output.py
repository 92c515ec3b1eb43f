"""Field file of the flume and its validation analysis, on a known-answer field.

A stand-in for the SPH simulation returns the linear standing wave of REFERENCE §1 (optionally
a partial standing wave with reflection coefficient K, plus the Longuet-Higgins edge streaming
of REFERENCE S1 in the lowest rows), through the same two probes the flume uses
(``surface_height``, ``interpolate_grid``). The recorder must write a file that passes the
contract checker, with u_cycle equal to the phase average, and the analysis must recover
W3 (node at L/4), W4 (range 2H at the wall), W5 (U_b at the node), W6 (K_r) and S1
(streaming ratio 1) to tight tolerances, and fail each check where the input is built to fail
it (partial reflection; node moved, u scaled, streaming reversed, wall range 0.8 x 2H) while
the checks whose input is untouched still pass.
"""
import math

import netCDF4
import numpy as np
import pytest

from field_contract import check_field_file
from fluid_stage import flume as F
from fluid_stage.field_output import FieldRecorder, Gauges, PhaseAverager, Probes
from fluid_stage import wave_theory as wt
from fluid_stage.flume_validation import analyse, wall_range_tolerance


class StandingWaveSim:
    """Analytic stand-in for Simulation: incident (toward -x) + K x reflected linear wave.

    Knobs that spoil one input of the analysis at a time (fail branches): ``eta_scale`` scales
    the surface (gauges) only, ``eta_wavelength_factor`` stretches the surface's wavelength
    only (moves its node), ``u_wave_scale`` scales the oscillatory u only, ``streaming_sign``
    flips the added edge streaming."""

    def __init__(self, H, T, h, k, K=1.0, streaming=True, eta_scale=1.0,
                 eta_wavelength_factor=1.0, u_wave_scale=1.0, streaming_sign=1.0):
        self.H, self.T, self.h, self.k, self.K = H, T, h, k, K
        self.om = 2 * math.pi / T
        self.t = 0.0
        self.streaming = streaming
        self.eta_scale = eta_scale
        self.k_eta = k / eta_wavelength_factor
        self.u_wave_scale = u_wave_scale
        self.streaming_sign = streaming_sign

    def eta(self, x):
        a = 0.5 * self.H * self.eta_scale
        k = self.k_eta
        return a * np.cos(k * x + self.om * self.t) + self.K * a * np.cos(k * x - self.om * self.t)

    def surface_height(self, gauge_x, z_bottom=None, z_top=None, dz_sample=None,
                       from_bottom=False):
        # one connected water column: the scan from the bed (AWAS follow gauge) and the scan
        # from the top see the same surface
        return self.h + self.eta(np.asarray(gauge_x))

    def interpolate_grid(self, gx, gz):
        k, om, h, a = self.k, self.om, self.h, 0.5 * self.H
        X, Z = np.meshgrid(gx, gz)
        # linear progressive wave eta = a cos(theta) (z from the bed): u = a w cosh kz / sinh kh
        # cos(theta), w = a w sinh kz / sinh kh sin(theta) for theta = kx - wt (toward +x);
        # toward -x (theta = kx + wt) both u and w change sign. Sum with K = 1: REFERENCE §1,
        # u = H w cosh kz/sinh kh sin kx sin wt, w = -H w sinh kz/sinh kh cos kx sin wt.
        fac = om / math.sinh(k * h) * np.cosh(k * Z)
        u = -a * fac * np.cos(k * X + om * self.t) + self.K * a * fac * np.cos(k * X - om * self.t)
        u = self.u_wave_scale * u
        fw = om / math.sinh(k * h) * np.sinh(k * Z)
        w = -a * fw * np.sin(k * X + om * self.t) + self.K * a * fw * np.sin(k * X - om * self.t)
        if self.streaming:
            us = -0.375 * self.H ** 2 * om * k / math.sinh(k * h) ** 2 * np.sin(2 * k * X)
            u = u + self.streaming_sign * np.where(Z < 0.05 * h, us, 0.0)
        frac = np.clip(0.5 + (h + self.eta(X) - Z) / 0.005, 0.0, 1.0)
        u = np.where(frac > 0, u, 0.0)
        w = np.where(frac > 0, w, 0.0)
        return u, w, frac


def _record(tmp_path, K=1.0, name="f.nc", spinup=1, stored=5, fpp=20, case="xie1", **spoil):
    sec = {"run": {"spinup_periods": spinup, "stored_periods": stored, "frames_per_period": fpp},
           "grid": {"dx": 0.02, "dz": 0.01}}
    plan = F.plan_from_args(None, case, sec)
    opt = F.solver_options_for(plan.section, plan.h)
    wm = F.make_wavemaker(plan)
    attrs = F.file_attributes(plan, opt, wm, {"n_fluid": 0, "n_particles": 0},
                              {"flume": plan.section})
    sim = StandingWaveSim(plan.H, plan.T, plan.h, plan.k, K=K, **spoil)
    gauges = Gauges(plan.gauge_x, plan.h, 0.0, plan.h + 2 * plan.H)
    probes = Probes(plan.probe_x, plan.probe_z)
    out = tmp_path / name
    rec = FieldRecorder(out, plan.grid_x, plan.grid_z, gauges, probes, attrs, plan.t_store0,
                        plan.t_end, plan.dt_frame, fpp)
    n = int(round(plan.t_end / plan.dt_frame))
    i0 = int(round(plan.t_store0 / plan.dt_frame))
    for i in range(n + 1):
        sim.t = i * plan.dt_frame
        rec.record(sim, sim.t, 0.0, store=i >= i0)
        assert not out.exists()                      # nothing at the output path until done
    rec.finish({"wall_s": 1.0})
    return plan, sim, out


def test_recorder_writes_a_contract_file_with_the_phase_average(tmp_path):
    plan, sim, out = _record(tmp_path)
    s = check_field_file(out, require_cycle=True)
    assert s["source"] == "wcsph" and s["dt_frame"] == pytest.approx(plan.T / 20)
    assert s["converged_t0"] == pytest.approx(plan.T) and s["t1"] == pytest.approx(6 * plan.T)
    assert not (tmp_path / "f.nc.part").exists()
    with netCDF4.Dataset(out) as ds:
        ds.set_auto_mask(False)
        assert ds["u"].chunking() == [1, plan.grid_z.size, plan.grid_x.size]
        assert ds.dimensions["time"].isunlimited()
        uc = ds["u_cycle"][:]
        wc = ds["w_cycle"][:]
        nh = ds["eta_history"].shape[0]
        assert nh == 6 * 20 + 1                        # whole run, spin-up included
        # phase j of the cycle equals the (periodic) field at t0 + j T / N
        X, Z = np.meshgrid(plan.grid_x, plan.grid_z)
        for j in (0, 5, 7):                            # sin(wt) = 0, 1, 0.81 for w
            sim.t = plan.t_store0 + j * plan.T / 20
            u, w, frac = sim.interpolate_grid(plan.grid_x, plan.grid_z)
            assert np.allclose(uc[j], u, atol=2e-6)
            assert np.allclose(wc[j], w, atol=2e-6)
            # and w is REFERENCE §1's standing wave, -H w sinh kz/sinh kh cos kx sin wt (x
            # from the wall, z from the bed), wherever the stand-in has water
            w_th = wt.standing_wave_w(X, Z, sim.t, plan.H, plan.k, 2 * math.pi / plan.T, plan.h)
            wet = frac > 0
            assert np.count_nonzero(wet) > 0.5 * wet.size
            assert j == 0 or np.abs(w_th[wet]).max() > 0.01   # not a comparison of zeros
            assert np.allclose(wc[j][wet], w_th[wet], atol=2e-6)
        assert ds["probe_u"].shape == (5 * 20 + 1, plan.probe_x.size)


def test_phase_averager_counts_equal_and_refuses_missing_phases():
    pa = PhaseAverager(4, (1, 1))
    for j in range(8):
        pa.add(j, np.full((1, 1), j % 4), np.zeros((1, 1)), np.ones((1, 1)))
    u, _, f = pa.result()
    assert u.ravel().tolist() == [0, 1, 2, 3] and np.all(f == 1)
    pb = PhaseAverager(3, (1, 1))
    pb.add(0, *(np.zeros((1, 1)),) * 3)
    with pytest.raises(RuntimeError, match="no frame"):
        pb.result()


def test_analysis_recovers_the_standing_wave_numbers(tmp_path):
    plan, _, out = _record(tmp_path)
    r = analyse(out, figure=tmp_path / "v.png")
    assert (tmp_path / "v.png").stat().st_size > 10_000
    # W4: range at the wall gauge 2H|cos k x_g| -> ratio 1 (frames T/20 sample the crest)
    assert r["wall_range_ratio_converged_mean"] == pytest.approx(1.0, abs=2e-3)
    assert r["W4_pass"] and r["steadiness_pass"] and r["steadiness_variation"] < 1e-3
    assert r["W4_tolerance"] == 0.10                  # xie1, REFERENCE §9 W4
    # W3: envelope node at L/4 (gauges every L/20, parabolic refinement)
    assert abs(r["first_node_error_in_L"]) < 0.01 and r["W3_pass"]
    # W6: K_r = 1 and incident H = H
    assert r["reflection"]["reflection_coefficient"] == pytest.approx(1.0, abs=1e-3)
    assert r["incident_H_over_H"] == pytest.approx(1.0, abs=1e-3)
    assert abs(r["incident_decay_per_wavelength"]) < 1e-3
    # W5: first-harmonic amplitude at (L/4, 0.1 h) vs H w cosh kz / sinh kh sin kx
    assert r["node_velocity_ratio"] == pytest.approx(1.0, abs=2e-3) and r["W5_pass"]
    # S1: streaming in the lowest wet rows equals Longuet-Higgins
    assert r["streaming_ratio_to_LH"] == pytest.approx(1.0, abs=5e-3) and r["S1_sign_pass"]


def test_analysis_measures_partial_reflection_and_fails_W6(tmp_path):
    _, _, out = _record(tmp_path, K=0.8, name="k08.nc")
    r = analyse(out)
    assert r["reflection"]["reflection_coefficient"] == pytest.approx(0.8, abs=2e-3)
    assert not r["W6_pass"]
    # the wall range is H (1 + K) = 0.9 x 2H: exactly on W4's +-10 % edge (xie1), so W4_pass
    # is not asserted here (its verdict rests on rounding; see the 0.8 x 2H test below)
    assert r["wall_range_ratio_converged_mean"] == pytest.approx(0.9, abs=3e-3)
    assert r["W4_tolerance"] == 0.10
    assert abs(abs(r["wall_range_ratio_converged_mean"] - 1) - r["W4_tolerance"]) < 3e-3
    # the node is no longer at zero: envelope H (1 - K) / 2H = 0.1 (a gauge sits at L/4)
    assert min(r["envelope_H_over_2H"]) == pytest.approx(0.1, abs=3e-3)


VERDICTS = ("W3_pass", "W4_pass", "W5_pass", "W6_pass", "S1_sign_pass", "S1_factor2_pass",
            "steadiness_pass")


@pytest.mark.parametrize("spoil, failing, number, expected", [
    # surface wavelength 1.32 L: its first node at 0.33 L, 0.08 L off L/4 (W3: +-0.05 L); the
    # wall range (gauge at 0.018 L) stays within 0.3 % of 2H and u is untouched
    (dict(eta_wavelength_factor=1.32), ("W3_pass",), "first_node_error_in_L", 0.08),
    # oscillatory u x 0.8 (streaming untouched): node velocity ratio 0.8 (W5: +-15 %)
    (dict(u_wave_scale=0.8), ("W5_pass",), "node_velocity_ratio", 0.8),
    # edge streaming reversed: away from the antinodes, ratio -1 (S1 sign and factor 2)
    (dict(streaming_sign=-1.0), ("S1_sign_pass", "S1_factor2_pass"), "streaming_ratio_to_LH",
     -1.0),
    # surface x 0.8: range at the wall 0.8 x 2H (W4 for xie1: +-10 %); node and K_r unchanged
    (dict(eta_scale=0.8), ("W4_pass",), "wall_range_ratio_converged_mean", 0.8),
], ids=["W3_node_moved", "W5_u_scaled", "S1_sign_reversed", "W4_wall_range_0.8"])
def test_analysis_fails_the_check_whose_input_is_spoiled(tmp_path, spoil, failing, number,
                                                         expected):
    _, _, out = _record(tmp_path, name="spoiled.nc", **spoil)
    r = analyse(out)
    # 0.004: the parabolic node refinement on gauges every L/20 (measured 0.0835 for 0.08 L);
    # the other three are exact to < 1e-3
    assert r[number] == pytest.approx(expected, abs=0.004)
    for v in VERDICTS:
        assert r[v] is (v not in failing), (v, r[v])


def test_W4_tolerance_is_per_case():
    # REFERENCE §9 W4: +-10 % (+-15 % for cases 2-4, nonlinear)
    assert wall_range_tolerance("xie1", 1.17, 0.05, 0.30)[0] == 0.10
    for name in ("xie2", "xie3", "xie4"):
        assert wall_range_tolerance(name, 0, 0, 0)[0] == 0.15
    # no REFERENCE name: matched by (T, H, h) of REFERENCE §1's table
    assert wall_range_tolerance("my_case", 1.53, 0.055, 0.30) == (0.15, "T, H, h of REFERENCE xie3")
    assert wall_range_tolerance("my_case", 1.17, 0.05, 0.30)[0] == 0.10
    assert wall_range_tolerance("my_case", 1.53, 0.06, 0.30)[0] == 0.10     # no match: strict


def test_W4_uses_the_nonlinear_tolerance_for_xie2(tmp_path):
    # range at the wall 0.88 x 2H: outside xie1's +-10 %, inside xie2's +-15 %
    _, _, out = _record(tmp_path, name="xie2.nc", case="xie2", eta_scale=0.88)
    r = analyse(out)
    assert r["W4_tolerance"] == 0.15 and r["tolerances"]["wall_range_rel"] == 0.15
    assert r["wall_range_ratio_converged_mean"] == pytest.approx(0.88, abs=1e-3)
    assert r["W4_pass"] and r["steady_tail_W4_pass"]


def test_sph_and_analytic_files_pass_the_same_checker(tmp_path):
    from fluid_stage.analytic import cli_main
    _, _, out = _record(tmp_path, name="sph_like.nc")
    a = tmp_path / "analytic.nc"
    assert cli_main(["--case", "xie1", "--out", str(a), "--periods", "1"]) == 0
    sa, ss = check_field_file(a, require_cycle=True), check_field_file(out, require_cycle=True)
    for key in ("wave_T", "wave_H", "wave_h", "wave_L", "wave_k"):
        assert sa[key] == pytest.approx(ss[key], rel=1e-12)


def test_interim_analysis_of_a_running_part_file(tmp_path):
    import shutil
    sec = {"run": {"spinup_periods": 1, "stored_periods": 5, "frames_per_period": 20},
           "grid": {"dx": 0.02, "dz": 0.01}}
    plan = F.plan_from_args(None, "xie1", sec)
    opt = F.solver_options_for(plan.section, plan.h)
    attrs = F.file_attributes(plan, opt, F.make_wavemaker(plan),
                              {"n_fluid": 0, "n_particles": 0}, {"flume": plan.section})
    sim = StandingWaveSim(plan.H, plan.T, plan.h, plan.k)
    out = tmp_path / "run.nc"
    rec = FieldRecorder(out, plan.grid_x, plan.grid_z,
                        Gauges(plan.gauge_x, plan.h, 0.0, plan.h + 2 * plan.H),
                        Probes(plan.probe_x, plan.probe_z), attrs, plan.t_store0, plan.t_end,
                        plan.dt_frame, 20)
    for i in range(20 * 3 + 5):              # 3.25 periods of a 6-period run
        sim.t = i * plan.dt_frame
        rec.record(sim, sim.t, 0.0, store=i >= 20)
    rec.writer.ds.sync()
    shutil.copy(out.with_name("run.nc.part"), tmp_path / "copy.nc")
    rec.abort()
    r = analyse(tmp_path / "copy.nc", partial=True)
    assert r["converged_t1"] == pytest.approx(3 * plan.T)       # last whole period recorded
    assert r["wall_range_ratio_converged_mean"] == pytest.approx(1.0, abs=2e-3)
    assert abs(r["first_node_error_in_L"]) < 0.01
    assert r["reflection"]["reflection_coefficient"] == pytest.approx(1.0, abs=1e-3)
    assert r["node_velocity_ratio"] == pytest.approx(1.0, abs=5e-3)
