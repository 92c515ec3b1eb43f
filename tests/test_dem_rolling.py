"""Rolling resistance (``contact.rolling_friction`` μ_r; EPSD2, ``kernels.rolling_torque``).

Not in the paper (its discs roll freely, μ_r = 0, the default). Analytic check: a sphere rolling
without slip on a flat wall under a fully mobilised moment M = μ_r R N (R_r = R at a wall)
decelerates at a = μ_r N / (m + I/R²) (m a = F_t, I dω/dt = R F_t + M with v = −ωR; derived
here, the constant-torque model of Ai et al. 2011, Powder Technol. 206, 269, §2.2), i.e.
a = μ_r g / 1.4 for a dry sphere (I = m D²/10).
"""
import math

import numpy as np
import pytest

from sediment_stage import config
from sediment_stage.bed import initial_packing, make_system
from sediment_stage.contact import contact_step_limit, grain_inertia, grain_mass
from sediment_stage.engine import DemSystem, Domain

D = 0.004
RHO_S = 2650.0
G = 9.81


def _rolling_sphere(mu_r, v0=0.05, t_end=0.1, n_out=50):
    cfg = config.validate({"contact": {"rolling_friction": mu_r}})
    cp = config.contact_parameters(cfg)
    m = grain_mass(D, RHO_S)
    r = D / 2
    z0 = r - m * G / cp.kn                   # resting on the floor z = 0 at its static overlap
    s = DemSystem([0.0], [z0], D, [0], RHO_S, cp, Domain(-1.0, 1.0, 0.0), cfg["contact"]["dt"],
                  gravity=G)
    s.set_velocity(vx=[v0], om=[-v0 / r])    # rolling without slip to the right
    n = int(t_end / s.dt / n_out)
    t, v = [0.0], [v0]
    for _ in range(n_out):
        s.advance(n)
        t.append(s.time)
        v.append(float(s.vx[0]))
    return np.array(t), np.array(v), s


def test_rolling_sphere_decelerates_at_the_constant_moment_rate_and_stops():
    mu_r = 0.1
    t, v, s = _rolling_sphere(mu_r)
    m = grain_mass(D, RHO_S)
    a_exact = mu_r * m * G / (m + grain_inertia(m, D) / (D / 2) ** 2)     # 0.7007 m/s²
    t_stop = 0.05 / a_exact
    sel = (t > 0.1 * t_stop) & (t < 0.8 * t_stop)
    a_fit = -np.polyfit(t[sel], v[sel], 1)[0]
    assert a_fit == pytest.approx(a_exact, rel=0.01)
    # it stopped and stays stopped (the rolling spring holds it)
    assert abs(s.vx[0]) < 1e-3 * 0.05 and abs(s.om[0]) * D / 2 < 1e-3 * 0.05
    assert s.x[0] == pytest.approx(0.05 ** 2 / (2 * a_exact), rel=0.02)


@pytest.mark.parametrize("mu_r, stands", [(0.5, True), (0.2, False), (0.0, False)])
def test_grain_perched_on_a_fixed_grain_stands_while_tan_theta_below_mu_r_over_2(mu_r, stands):
    """A sphere on one fixed equal sphere, its contact θ = 10° off the vertical: static balance
    needs a moment R m g sin θ (torque about the centre, R F_t + M = 0 with F_t = m g sin θ) no
    larger than μ_r R_r N = μ_r (R/2) m g cos θ, i.e. tan θ ≤ μ_r/2 (0.176 against 0.25 and
    0.1; sliding needs tan θ > μ = 0.55). Without the moment it rolls off."""
    cfg = config.validate({"contact": {"rolling_friction": mu_r}})
    r = D / 2
    th = math.radians(10.0)
    s = DemSystem([0.0, 2 * r * math.sin(th)], [0.0, 2 * r * math.cos(th)], D, [1, 0], RHO_S,
                  config.contact_parameters(cfg), Domain(-1.0, 1.0, -1.0),
                  cfg["contact"]["dt"], gravity=G)
    s.advance(int(0.05 / s.dt))
    angle = math.degrees(math.atan2(s.x[1] - s.x[0], s.z[1] - s.z[0]))
    if stands:
        assert angle == pytest.approx(10.0, abs=0.01) and abs(s.om[1]) < 1e-3
    else:
        assert angle > 20.0                    # rolled off the top


def test_free_rolling_sphere_keeps_its_speed():
    t, v, s = _rolling_sphere(0.0)
    assert np.all(np.abs(v - 0.05) < 1e-4 * 0.05)


def test_rolling_moments_two_threads_equal_one(two_numba_threads):
    """From a bed settled with the moments on (the loose start's impacts would amplify the
    round-off difference of the two summation orders), 1 and 2 threads agree to round-off."""
    cfg = config.validate({"bed": {"x1": 0.06, "thickness": 0.012, "seed": 5},
                           "contact": {"rolling_friction": 0.2}})
    x, z, fixed, zb = initial_packing(cfg)
    s = make_system(cfg, x, z, fixed, zb, threads=1)
    s.advance(15000)
    assert np.count_nonzero(s.rolling_moment) > 40      # the resistance acts in the bed
    st = s.state_dict()
    out = []
    for th in (1, 2):
        s2 = make_system(cfg, x, z, fixed, zb, threads=th)
        s2.load_state(st)
        s2.advance(3000)
        out.append((np.r_[s2.x, s2.z, s2.vx, s2.vz, s2.om], s2.rolling_moment.ravel()))
    for a, b in zip(*out):
        assert np.max(np.abs(a - b)) <= 1e-10 * np.abs(a).max()


def test_checkpoint_from_before_the_rolling_moment_loads():
    cfg = config.validate({"bed": {"x1": 0.03, "thickness": 0.008, "seed": 2}})
    x, z, fixed, zb = initial_packing(cfg)
    s = make_system(cfg, x, z, fixed, zb)
    s.advance(500)
    st = s.state_dict()
    m = s.nbr.shape[1]
    st["spring"] = st["spring"][:, :m].copy()            # the layout of older checkpoints
    st["wall_spring"] = st["wall_spring"][:, :3].copy()
    s2 = make_system(cfg, x, z, fixed, zb)
    s2.load_state(st)
    assert np.array_equal(s2.spring[:, :m], s.spring[:, :m])
    assert not s2.rolling_moment.any() and not s2.wall_spring[:, 3:].any()


def test_wall_rolling_mode_is_the_largest_eigenvalue():
    """The grain–wall tangential+rolling limit: ω² = largest eigenvalue of K u = ω² M u with
    K = [[k_s, k_s R], [k_s R, 2 k_s R²]], M = diag(m, I) (contact.contact_step_limit)."""
    cp = config.contact_parameters(config.validate({}))
    m = grain_mass(D, RHO_S)
    inertia = grain_inertia(m, D)
    r = D / 2
    k = np.array([[cp.ks, cp.ks * r], [cp.ks * r, 2 * cp.ks * r * r]])
    w = math.sqrt(np.linalg.eigvals(np.linalg.solve(np.diag([m, inertia]), k)).real.max())
    limit_on, _ = contact_step_limit(m, inertia, r, cp.kn, cp.ks, 0.0, 0.0, 0.0, 0.0,
                                     rolling=True)
    assert limit_on <= 2.0 / w * (1 + 1e-12)
    limit_off, _ = contact_step_limit(m, inertia, r, cp.kn, cp.ks, 0.0, 0.0, 0.0, 0.0)
    assert limit_on <= limit_off


def test_negative_rolling_friction_is_refused_naming_the_key():
    with pytest.raises(config.ConfigError, match="rolling_friction"):
        config.validate({"contact": {"rolling_friction": -0.1}})


def test_rolling_friction_at_zero_leaves_the_recorded_configuration_unchanged():
    """Runs recorded before the key existed (no contact.rolling_friction) keep their config
    hash, extension record and bed name while it is 0 (the default: the same bits, above)."""
    from sediment_stage.run import _config_hash, config_sans_duration
    new = config.validate({})
    old = config.validate({})
    del old["contact"]["rolling_friction"]
    assert _config_hash(new) == _config_hash(old)
    assert config_sans_duration(new) == config_sans_duration(old)
    on = config.validate({"contact": {"rolling_friction": 0.2}})
    assert _config_hash(on) != _config_hash(new)
    assert config.canonical(on)["contact"]["rolling_friction"] == 0.2


def test_rolling_resistance_refuses_the_one_pass_serial_layout():
    """The pairs' moments are added in the two-pass layout's pair pass (kernels.pair_forces_range):
    the one-pass serial layout (``serial_passes = 1``, pairs inside the update) has no place for
    them, so a rolling system refuses it before stepping instead of running without the moment."""
    t, v, s = _rolling_sphere(0.1, t_end=1e-3, n_out=1)
    x0 = s.x.copy()
    s.serial_passes = 1
    with pytest.raises(ValueError, match="serial_passes = 1 with rolling resistance"):
        s.advance(10)
    assert np.array_equal(s.x, x0)
