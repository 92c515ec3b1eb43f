"""DEM contact physics: restitution, contact time, energy, friction, damping stability, threads.

References: REFERENCE.md §6 (E1, E2, E4); the stability claims of issue 3 item 2.
"""
import math

import numpy as np
import pytest

from benchmarks.study_dem import hex_patch
from sediment_stage import config
from sediment_stage.bed import make_system
from sediment_stage.contact import (contact_time_linear, damping_coefficient, grain_mass,
                                    paper_damping, restitution_linear)
from sediment_stage.engine import ContactParams, DemSystem, Domain, HealthError

D = 0.004
RHO_S = 2650.0
M = grain_mass(D, RHO_S)


def test_grain_mass_E4():
    # REFERENCE §6 E4: 4 mm grain mass 8.880e-5 kg, 1e-4 relative
    assert M == pytest.approx(8.880e-5, rel=1e-4)


def _collide(zeta, kn=1e4):
    """Head-on pair, no gravity; returns (restitution, contact time) with sub-step timing."""
    m_eff = M / 2
    cn = damping_coefficient(zeta, m_eff, kn)
    tc = contact_time_linear(kn, m_eff, zeta)
    dt = tc / 50                                   # REFERENCE E1: dt <= t_c/50
    s = DemSystem([0.0, 1.002 * D], [0.0, 0.0], D, [0, 0], RHO_S,
                  ContactParams(kn, 0.0, cn, 0.0, 0.0, 0.0, 0.0), Domain(-1, 1, -1), dt,
                  gravity=0.0)
    v0 = 0.1
    s.set_velocity(vx=[v0, -v0])
    gap = lambda: s.x[1] - s.x[0] - D
    times, gaps = [], []
    for _ in range(400):
        g0, t0 = gap(), s.time
        s.advance(1)
        g1, t1 = gap(), s.time
        if (g0 > 0) != (g1 > 0):            # sign change: interpolate the crossing
            times.append(t0 + (t1 - t0) * g0 / (g0 - g1))
        if len(times) == 2:
            break
    s.advance(3)
    e = (s.vx[1] - s.vx[0]) / (2 * v0)
    return e, times[1] - times[0], tc


@pytest.mark.parametrize("zeta", [0.1, 0.2155, 0.3, 0.45, 0.6])
def test_restitution_E1(zeta):
    e, _, _ = _collide(zeta)
    # REFERENCE E1: e = exp(-pi zeta / sqrt(1 - zeta^2)) within 1 %
    assert e == pytest.approx(restitution_linear(zeta), rel=0.01)


def _collide_clipped(zeta, kn=1e4):
    """Head-on pair with ``clip_tension`` (normal force F >= 0: the contact ends when F = 0,
    before the overlap is gone); restitution from the velocities once both are apart."""
    m_eff = M / 2
    cn = damping_coefficient(zeta, m_eff, kn)
    w0 = math.sqrt(kn / m_eff)
    s = DemSystem([0.0, 1.002 * D], [0.0, 0.0], D, [0, 0], RHO_S,
                  ContactParams(kn, 0.0, cn, 0.0, 0.0, 0.0, 0.0, clip_tension=True),
                  Domain(-1, 1, -1), (2.0 / w0) / 200, gravity=0.0)
    v0 = 0.1
    s.set_velocity(vx=[v0, -v0])
    touched = False
    for _ in range(20000):
        s.advance(1)
        gap = s.x[1] - s.x[0] - D
        touched |= gap < 0
        if touched and gap > 0:
            break
    assert touched and gap > 0, "the pair never separated"
    return (s.vx[1] - s.vx[0]) / (2 * v0)


@pytest.mark.parametrize("zeta, e_ref", [(0.3, 0.4510), (0.5, 0.2984), (1.0, 0.1353),
                                         (math.sqrt(2), 0.0827)])
def test_restitution_with_clipped_tension_E3(zeta, e_ref):
    # REFERENCE E3 and its "ends at F = 0" row: e = exp(-2) = 0.1353 at critical damping,
    # 0.0827 at zeta = sqrt(2) (the paper's alpha = 1 pair), 0.2984 at 0.5, 0.4510 at 0.3; +-0.005
    assert _collide_clipped(zeta) == pytest.approx(e_ref, abs=0.005)


@pytest.mark.parametrize("zeta", [0.0, 0.3, 0.6])
def test_contact_time_E2(zeta):
    _, t_c, tc_exact = _collide(zeta)
    # REFERENCE E2: t_c = pi/(w0 sqrt(1-zeta^2)), 4 mm pair, k_n = 1e4: 0.2093 ms at zeta = 0
    if zeta == 0.0:
        assert tc_exact == pytest.approx(0.2093e-3, rel=2e-3)
    assert t_c == pytest.approx(tc_exact, rel=0.02)


def test_energy_conserved_without_damping_or_friction():
    """A gas of 12 grains under gravity in a walled box, 1e5 steps: total energy within 0.5 %."""
    rng = np.random.default_rng(3)
    kn = 1e4
    tc = contact_time_linear(kn, M / 2, 0.0)
    xs = 0.004 + 0.006 * np.arange(12) % 0.036
    zs = 0.004 + 0.006 * (np.arange(12) // 6)
    s = DemSystem(xs, zs, D, np.zeros(12), RHO_S, ContactParams(kn, 0.0, 0, 0, 0, 0, 0.0),
                  Domain(0.0, 0.04, 0.0), tc / 50, gravity=9.81)
    s.set_velocity(vx=rng.uniform(-0.3, 0.3, 12), vz=rng.uniform(-0.3, 0.3, 12))
    energy = lambda: s.kinetic_energy() + s.potential_energy() + s.elastic_energy()
    e0 = energy()
    worst = 0.0
    for _ in range(20):
        s.advance(5000)
        worst = max(worst, abs(energy() - e0) / e0)
    assert s.step == 100_000
    assert worst < 0.005


def test_grazing_frictional_wall_impact_never_gains_energy():
    """Spinning grains hitting the bottom wall at grazing angles with mu = 0.55 (Eq. 15), with
    and without normal damping: the translational + rotational energy after the impact never
    exceeds the energy before it (the incremental spring reset on slip can only dissipate)."""
    for zeta in (0.0, 0.3):
        cfg = config.validate({"contact": {"damping_ratio_normal": zeta}})
        cp = config.contact_parameters(cfg)
        for angle_deg in (0.5, 1.0, 2.0, 5.0, 10.0, 30.0):
            for spin in (-800.0, -300.0, 0.0, 300.0, 800.0):
                a = math.radians(angle_deg)
                s = DemSystem([0.0], [0.5 * D + 1e-6], D, [0], RHO_S, cp, Domain(-1, 1, 0.0),
                              4.5e-6, gravity=0.0)
                s.set_velocity(vx=[0.5 * math.cos(a)], vz=[-0.5 * math.sin(a)], om=[spin])
                e0 = s.kinetic_energy()
                s.advance(300)
                assert s.z[0] - 0.5 * D > 0 and s.vz[0] > 0          # bounced off, separated
                assert s.kinetic_energy() <= e0 * (1 + 1e-12), (zeta, angle_deg, spin)


def _patch_system(damping, threads=1):
    cfg = config.validate({"contact": {"damping": damping},
                           "bed": {"x0": 0.0, "x1": 12 * D, "far_end": "periodic"}})
    x, z, f = hex_patch()          # 12 x 8 hexagonal rows of D = 4 mm, bottom row fixed
    return make_system(cfg, x, z, f, -D / 2 - 1e-9, threads=threads)


def test_paper_damping_on_packed_patch_is_caught():
    """Issue 3 item 2: the paper's literal set (c_n = 2 sqrt(m k_n), c_s = c_n/sqrt(2(1+nu)))
    at dt = dt_c/20 is unstable. Its dashpots are over-critical (zeta = sqrt(2) for a pair), and
    dt = 4.5e-6 s is above the integrator's one-contact limit 2(sqrt(1+4 zeta^2) - 2 zeta)/omega
    (2.31e-6 s, the tangential+rotation mode): the config refuses it naming the damping set, and
    a system built without a config is refused before step 1. (Under the lagged-dashpot formula
    used before, 2(sqrt(1+zeta^2) - zeta)/omega, it passed at 0.998 of that limit and blew up on
    the patch at step ~190.) At dt_c/50 the same set is accepted."""
    with pytest.raises(config.ConfigError, match=r"contact.dt = 4.5e-06 s is above the stability "
                                                 r"limit 2.31\d*e-06 s.*damping = 'paper'"):
        _patch_system("paper")
    cfg = config.validate({"bed": {"x0": 0.0, "x1": 12 * D, "far_end": "periodic"}})
    cp = config.contact_parameters(cfg)
    cn, cs = paper_damping(M, cp.kn, 0.3)
    x, z, f = hex_patch()
    dom = Domain(x_left=0.0, x_right=12 * D, z_bottom=-D / 2 - 1e-9, periodic=True, skin=0.1 * D)
    with pytest.raises(HealthError, match=r"before step 1: dt = 4.5e-06 s is above the stability limit"):
        DemSystem(x, z, D, f, RHO_S, ContactParams(cp.kn, cp.ks, cn, cs, cn, cs, 0.55), dom,
                  cfg["contact"]["dt"])
    assert config.validate({"contact": {"damping": "paper", "dt_ratio": 50.0}})


def test_step_limit_is_the_predictor_leapfrog_s():
    """contact.oscillator_step_limit against the spectral radius of the kernel's scheme for
    x'' = -omega^2 x - 2 zeta omega v (leapfrog, dashpot on v^n = h^{n-1/2} + a^{n-1} dt/2): the
    amplification first exceeds 1 at the returned omega*dt, to the scan's 1e-3."""
    from sediment_stage.contact import oscillator_step_limit

    def radius(h, zeta):
        M = np.zeros((3, 3))
        for j in range(3):
            x, v, ap = np.eye(3)[j]
            a = -x - 2 * zeta * (v + 0.5 * h * ap)
            v2 = v + a * h
            M[:, j] = (x + v2 * h, v2, a)
        return np.max(np.abs(np.linalg.eigvals(M)))
    for zeta in (0.0, 0.1, 0.3, 0.6, 1.0, math.sqrt(2)):
        h = oscillator_step_limit(1.0, zeta)
        assert radius(0.999 * h, zeta) <= 1 + 1e-9 and radius(1.001 * h, zeta) > 1 + 1e-9, zeta
    assert oscillator_step_limit(1.0, 0.0) == pytest.approx(2.0)
    assert oscillator_step_limit(2.0, 1.0) == pytest.approx((math.sqrt(5) - 2) , rel=1e-12)


def test_default_damping_on_packed_patch_stays_bounded():
    s = _patch_system("ratio")
    ke = []
    for _ in range(10):
        s.advance(2000)
        ke.append(s.kinetic_energy())
    # a packed patch under gravity relaxes: KE decays to ~0 and never grows (each sample at
    # most the one before, to 1e-20 J of round-off)
    assert max(ke) < 1e-12 and np.all(np.diff(ke) <= 1e-20), ke


def test_parallel_equals_serial(two_numba_threads):
    cfg = config.validate({"bed": {"x1": 0.06, "thickness": 0.012, "seed": 5}})
    from sediment_stage.bed import initial_packing
    x, z, fixed, zb = initial_packing(cfg)
    out = []
    for th in (1, 2):
        s = make_system(cfg, x, z, fixed, zb, threads=th)
        s.advance(3000)
        out.append(np.r_[s.x, s.z, s.vx, s.vz, s.om])
    scale = np.abs(out[0]).max()
    assert np.max(np.abs(out[0] - out[1])) <= 1e-10 * scale


_LAYER_SCRIPT = r"""
import json, sys
import numpy as np, numba
from sediment_stage import config
from sediment_stage.bed import initial_packing, make_system
cfg = config.validate({"bed": {"x1": 0.06, "thickness": 0.012, "seed": 5}})
x, z, fixed, zb = initial_packing(cfg)
s = make_system(cfg, x, z, fixed, zb, threads=2)
s.advance(3000)
print(json.dumps(dict(layer=numba.threading_layer(),
                      state=np.r_[s.x, s.z, s.vx, s.vz, s.om].tolist())))
"""


def test_threading_layer_does_not_change_the_result():
    """The fluid CLI runs numba's workqueue layer, the sediment CLI numba's default (OpenMP);
    a user on a shared machine may switch the DEM to workqueue (5.7x faster there, 3.2x slower
    on a quiet one: fluid_stage._jit.prefer_workqueue_threading_layer). The DEM splits its loops
    into one block per thread whatever the layer, so the two layers give the same bits."""
    import json
    import os
    import subprocess
    import sys
    out = {}
    for layer in ("workqueue", "omp"):
        env = dict(os.environ, NUMBA_THREADING_LAYER=layer, NUMBA_NUM_THREADS="2")
        r = subprocess.run([sys.executable, "-c", _LAYER_SCRIPT], env=env, capture_output=True,
                           text=True, timeout=600)
        assert r.returncode == 0, r.stderr[-2000:]
        d = json.loads(r.stdout.strip().splitlines()[-1])
        assert d["layer"] == layer
        out[layer] = np.array(d["state"])
    assert np.array_equal(out["workqueue"], out["omp"])
