"""Turbulent dispersion (``fluid.turbulent_dispersion``, kernels.dispersion_update): the random walk
of the vertical fluid velocity a grain sees, checked against its own definition (normal numbers,
σ_w, Lagrangian time scale), the Rouse (1937) profile of settling tracers, and the run-level
contracts (off = unchanged, one thread = two threads, resume = uninterrupted)."""
import math
import numpy as np
import pytest

from sediment_stage import config
from sediment_stage.config import ConfigError
from sediment_stage.engine import FluidParams
from sediment_stage.forcing import FluidSource
from sediment_stage.kernels import KAPPA, dispersion_update, hashed_normal
from sediment_stage.synthetic import uniform_field
from sediment_stage.validation_dispersion import (log_slope, profile, profile_exponent,
                                                  rouse_cloud, rouse_clouds,
                                                  uniform_flow_profile)

D = 0.004


def test_hashed_normal_is_a_standard_normal_and_a_pure_function():
    """Counter-based normals: N(0, 1) over grains and steps (mean, variance, kurtosis, tails), no
    correlation between neighbouring grains or steps, and the same number for the same
    (seed, grain, step) whatever was drawn before (what makes resume and threads exact)."""
    n_i, n_s = 400, 500
    xi = np.array([[hashed_normal(7, i, 10 * k) for k in range(n_s)] for i in range(n_i)])
    v = xi.ravel()
    assert abs(v.mean()) < 0.01                       # 200,000 draws: σ of the mean 0.0022
    assert v.var() == pytest.approx(1.0, abs=0.015)
    assert np.mean(v ** 4) == pytest.approx(3.0, abs=0.08)
    assert np.mean(np.abs(v) > 1.96) == pytest.approx(0.05, abs=0.003)
    assert abs(np.mean(xi[1:] * xi[:-1])) < 0.01      # grain i against grain i + 1
    assert abs(np.mean(xi[:, 1:] * xi[:, :-1])) < 0.01  # step k against step k + 1
    assert hashed_normal(7, 3, 40) == xi[3, 4]
    assert hashed_normal(8, 3, 40) != xi[3, 4]


def test_langevin_process_has_sigma_w_and_the_lagrangian_time_scale():
    """ζ is a unit Ornstein–Uhlenbeck process: variance 1 and autocorrelation e^(−τ/T_L) with
    T_L = κ z/(c_σ² u*), and σ_w = c_σ u*, u* = κ|U|/ln(1 + z/z0) (the log law read back)."""
    u_star, z, z0, c_sigma = 0.02, 0.01, 2.5 * D / 30.0, 1.27
    speed = u_star / KAPPA * math.log(1.0 + z / z0)
    dspeed = u_star / (KAPPA * (z0 + z))              # the log law's shear: σ_w uniform, no drift
    t_l = KAPPA * z / (c_sigma ** 2 * u_star)
    dt = t_l / 50.0
    n = 400_000
    zeta = np.empty(n)
    zt = 0.0
    for k in range(n):
        zt, sigma = dispersion_update(zt, speed, dspeed, z, 0.5 * D, z0, c_sigma, dt,
                                      hashed_normal(1, 0, k))
        zeta[k] = zt
    assert sigma == pytest.approx(c_sigma * u_star, rel=1e-12)
    assert zeta.var() == pytest.approx(1.0, abs=0.05)   # 8,000 T_L of record
    for lag in (25, 50, 100):
        r = np.mean(zeta[lag:] * zeta[:-lag]) / zeta.var()
        assert r == pytest.approx(math.exp(-lag * dt / t_l), abs=0.03), lag
    # no flow, no fluctuation (and ζ is left as it was)
    assert dispersion_update(0.7, 0.0, 0.0, z, 0.5 * D, z0, c_sigma, dt, 1.0) == (0.7, 0.0)


def _drift(speed, dspeed, z, z_min, z0, c_sigma):
    """Thomson's drift term as dispersion_update applies it, read back from one update with ζ = 0
    and ξ = 0: ζ' = (1 − f) T_L ∂σ_w/∂z, with T_L = κ z_eff/(c_σ σ_w) from the σ_w it returns."""
    dt = 1e-9
    zeta, sigma = dispersion_update(0.0, speed, dspeed, z, z_min, z0, c_sigma, dt, 0.0)
    t_l = KAPPA * max(z, z_min) / (c_sigma * sigma)
    return zeta / ((1.0 - math.exp(-dt / t_l)) * t_l), sigma


@pytest.mark.parametrize("profile_kind", ["uniform", "sheared"])
def test_drift_is_the_height_derivative_of_sigma_w_on_both_sides_of_the_clamp(profile_kind):
    """Well-mixed condition (Thomson 1987): the drift must be ∂σ_w/∂z of the σ_w(z) the walk
    uses. Below z_min = D/2 (partly buried grains) σ_w is read at z_min, so only the change of
    |U| with height is left; above it the log law's height dependence adds. Checked against a
    central finite difference of the returned σ_w (rel. 1e-5, the difference's truncation) at
    heights on both sides of the clamp, for a uniform U and a sheared one."""
    z0, c_sigma, z_min = 2.5 * D / 30.0, 1.27, 0.5 * D
    U0, shear = 0.15, (0.0 if profile_kind == "uniform" else 8.0)   # U(z) = U0 + shear z

    def sig(z):
        return dispersion_update(0.0, U0 + shear * z, shear, z, z_min, z0, c_sigma, 1.0, 0.0)[1]

    for z in (0.2 * z_min, 0.7 * z_min, 1.5 * z_min, 3.0 * z_min, 10.0 * z_min):
        h = 1e-4 * z
        fd = (sig(z + h) - sig(z - h)) / (2.0 * h)
        drift, sigma = _drift(U0 + shear * z, shear, z, z_min, z0, c_sigma)
        assert sigma == pytest.approx(sig(z), rel=1e-12)
        assert drift == pytest.approx(fd, rel=1e-5, abs=1e-9 * sigma / z_min), z
    # uniform U below the clamp: σ_w does not change with height, so no drift at all
    assert _drift(U0, 0.0, 0.5 * z_min, z_min, z0, c_sigma)[0] == 0.0


def test_profile_slope_is_exact_on_a_power_law_and_weighted_by_counts():
    """log_slope: a pure power law gives its exponent with or without weights; with counts, the top
    bin (1/60 of the bottom bin's grains on z^−1.78 over 2–20 D) off by a factor 2 moves the fit
    a quarter as much as unweighted (weights √count; −0.046 against −0.194)."""
    zc = np.geomspace(2 * D, 20 * D, 7)
    c = zc ** -1.78
    cnt = 1e6 * c / c[0]
    assert log_slope(zc, c) == pytest.approx(1.78, rel=1e-12)
    assert log_slope(zc, c, cnt) == pytest.approx(1.78, rel=1e-12)
    bent = c.copy()
    bent[-1] *= 2.0                       # the top bin off by a factor 2
    unweighted, weighted = log_slope(zc, bent) - 1.78, log_slope(zc, bent, cnt) - 1.78
    assert unweighted < -0.15 and abs(weighted) < 0.3 * abs(unweighted), (unweighted, weighted)


SEEDS = (1, 2, 3, 4)
CLOUD_DT = 1e-4     # s; the dilute tracers' step (rouse_cloud: no difference from 2e-5 beyond noise)


@pytest.fixture(scope="module")
def clouds(tmp_path_factory):
    """The eight 40 s clouds of the two profile tests below (400 grains each: the tracer log layer
    and the uniform flow, noise seeds 1–4, DEM step 1e-4 s), run side by side, one process per
    core (validation_dispersion.rouse_clouds): (regime, seed) -> (heights, P, info)."""
    keys = [(kind, seed) for kind in ("log", "uniform") for seed in SEEDS]
    jobs = [dict(u_star=0.0197, nu=1e-3, gravity=9.81, duration=40.0, seed=seed, dt=CLOUD_DT,
                 uniform_U=(0.15 if kind == "uniform" else None)) for kind, seed in keys]
    return dict(zip(keys, rouse_clouds(tmp_path_factory.mktemp("clouds"), jobs)))


def test_settling_tracers_keep_the_rouse_profile(clouds):
    """Rouse (1937): in a log layer, eddy diffusivity K = κ u* z, grains settling at w_s have the
    steady profile c ∝ z^(−P), P = w_s/(κ u*). The random walk's diffusivity is σ_w² T_L = κ u* z
    by construction; here it is checked end to end through the engine (drag, settling, the wall;
    sediment_stage/validation_dispersion.py, which also runs the flume's grain) with grains light
    enough to follow the fluid (Stokes number τ_p/T_L = 0.011 at 5 D; a viscous fluid
    ν = 1e-3 m²/s, w_s = 0.0144 m/s, P = 1.78 at u* = 0.0197 m/s, the paper's Table 1 u*).
    Measured (40 s, 400 grains, dt 1e-4 s, count-weighted fit between 2 and 20 D): exponent +5.1,
    +12.5, +1.7 and +6.7 % of P on noise seeds 1–4, mean +6.5 % (+5.8 % over seeds 1–12, s.d.
    3.6 % a seed; at dt 2e-5 s +8.5 % over seeds 1–4): a little steeper than the diffusion limit,
    since a grain settles 0.9 D in one T_L at 5 D. Tolerance on the mean of the four seeds ±15 %
    (over four times the s.d. of that mean)."""
    e = []
    for seed in SEEDS:
        heights, P, info = clouds[("log", seed)]
        assert P == pytest.approx(1.78, abs=0.01) and info["stokes_at_5D"] < 0.02
        e.append(profile_exponent(heights))
    assert np.mean(e) == pytest.approx(P, rel=0.15), e


def test_tracers_in_a_uniform_flow_follow_the_well_mixed_profile(clouds):
    """Where the flow has no log layer (a uniform U, as the SPH flume's near the bed), σ_w = c_σ u*
    falls with height, and only Thomson's well-mixed drift (kernels.dispersion_update) keeps
    settling tracers on the zero-flux profile of the walk's own diffusivity K = κ u*(z) z:
    c ∝ exp(−∫ w_s/K dz) (validation_dispersion.uniform_flow_profile; its unweighted slope between
    2 and 20 D is 2.49). U = 0.15 m/s (u* 0.019 m/s at 2 D, 0.011 at 20 D). Measured (40 s, dt
    1e-4 s, the count-weighted fit of the cloud and of the profile on the cloud's counts): +5.2,
    +15.3, +8.1 and +9.0 % of the profile's exponent on seeds 1–4, mean +9.4 % (+7.3 % over seeds
    1–12, s.d. 4.2 % a seed; at dt 2e-5 s +6.4 % over seeds 1–4; without the drift −5.9 % on
    seed 1, unweighted, measured before the clamp's drift was made exact). Tolerance on the mean
    of the four seeds ±15 %."""
    slopes, refs = [], []
    for seed in SEEDS:
        heights, _, info = clouds[("uniform", seed)]
        zc, c, cnt = profile(heights)
        assert np.all(cnt > 50), (seed, cnt)
        ref = uniform_flow_profile(zc, 0.15, info["w_s"])
        assert log_slope(zc, ref) == pytest.approx(2.49, abs=0.01)
        slopes.append(log_slope(zc, c, cnt))
        refs.append(log_slope(zc, ref, cnt))
    assert np.mean(slopes) == pytest.approx(np.mean(refs), rel=0.15), (slopes, refs)


def test_clouds_side_by_side_equal_one_at_a_time(tmp_path):
    """rouse_clouds in worker processes returns what rouse_cloud gives in this one, in the order
    of the jobs (each cloud in its own directory), and refuses a non-positive process count."""
    jobs = [dict(u_star=0.0197, nu=1e-3, gravity=9.81, duration=0.3, seed=s, n=40) for s in (1, 2)]
    side = rouse_clouds(tmp_path / "side", jobs, processes=2)
    alone = [rouse_cloud(tmp_path / f"alone{i}", **kw) for i, kw in enumerate(jobs)]
    for (h1, p1, _), (h2, p2, _) in zip(side, alone):
        assert p1 == p2 and np.array_equal(h1, h2)
    assert not np.array_equal(side[0][0], side[1][0])   # the seeds differ
    with pytest.raises(ConfigError, match=r"processes \(--processes\) = 0"):
        rouse_clouds(tmp_path / "bad", jobs, processes=0)


def test_dispersion_off_is_the_stored_field_and_bad_model_is_refused(tmp_path):
    """model none (the default) adds nothing: the fluid force equals the one of a system built
    without the dispersion fields; langevin changes only w (u, drag along x unchanged to first
    order); an unknown model is refused naming the key."""
    f = uniform_field(tmp_path / "u.nc", U=0.3, x=(-0.01, 0.2), z=(-0.05, 0.1))
    cfg = config.validate({"bed": {"x0": 0.0, "x1": 0.16, "far_end": "periodic"},
                           "fluid": {"source": "series"}})
    assert cfg["fluid"]["turbulent_dispersion"]["model"] == "none"
    src = FluidSource(f, cfg, 0.0, 0.16, D)
    from sediment_stage.bed import make_system
    x = np.arange(0.01, 0.15, 0.006)
    z = np.full(x.size, 0.03)
    forces = {}
    for model in ("none", "langevin"):
        s = make_system(cfg, x, z, np.zeros(x.size, np.int8), -0.01, gravity=0.0,
                        fluid=FluidParams(on=True, submerged=True, lift_model="none",
                                          exposure="none", dispersion=model))
        forces[model] = s.probe_fluid_force(src.bracket(0.0))
    plain = make_system(cfg, x, z, np.zeros(x.size, np.int8), -0.01, gravity=0.0,
                        fluid=FluidParams(on=True, submerged=True, lift_model="none",
                                          exposure="none"))
    fx0, fz0 = plain.probe_fluid_force(src.bracket(0.0))
    assert np.array_equal(forces["none"][0], fx0) and np.array_equal(forces["none"][1], fz0)
    assert np.all(fz0 == 0.0) and np.any(forces["langevin"][1] != 0.0)
    src.close()
    with pytest.raises(ConfigError, match="fluid.turbulent_dispersion.model"):
        config.validate({"fluid": {"turbulent_dispersion": {"model": "eddy"}}})


def test_dispersion_two_threads_equal_one(tmp_path, two_numba_threads):
    """The normals are a function of (seed, grain, step), not of a generator's state, so the
    parallel kernel gives the serial result (to the round-off of the pair sums' order)."""
    from sediment_stage.bed import initial_packing, make_system
    cfg = config.validate({"bed": {"x1": 0.06, "thickness": 0.012, "seed": 5},
                           "fluid": {"source": "series"}})
    x, z, fixed, zb = initial_packing(cfg)
    f = uniform_field(tmp_path / "u.nc", U=0.3, x=(-0.01, 0.07), z=(-0.05, 0.1))
    src = FluidSource(f, cfg, 0.0, 0.06, D)
    out = []
    for th in (1, 2):
        s = make_system(cfg, x, z, fixed, zb, threads=th,
                        fluid=FluidParams(on=True, submerged=True, dispersion="langevin",
                                          exposure="none"))
        s.advance(3000, src.bracket(0.0))
        out.append(np.r_[s.x, s.z, s.vx, s.vz, s.om, s.ff[:, 2]])
    scale = np.abs(out[0]).max()
    assert np.any(out[0][-x.size:] != 0.0)            # ζ moved
    assert np.max(np.abs(out[0] - out[1])) <= 1e-10 * scale
    src.close()
