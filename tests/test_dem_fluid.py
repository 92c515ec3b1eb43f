"""Fluid forcing: settling (REFERENCE F1–F3), exposure (DESIGN §5.1), Shields similarity (§5.2)."""
import math

import numpy as np
import pytest

from sediment_stage import config
from sediment_stage.bed import make_system
from sediment_stage.contact import grain_mass
from sediment_stage.engine import DemSystem, Domain, FluidParams
from sediment_stage.fluid_forces import settling_velocity
from sediment_stage.forcing import FluidSource
from sediment_stage.similarity import (bed_clock_factor, effective_parameters, shields_number,
                                       similarity_report)
from sediment_stage.synthetic import uniform_field

D = 0.004


def _settle_one(drag_law="paper", c_m=0.5, gravity=9.81, nu=1e-6, diameter=D, t_end=0.5):
    cfg = config.validate({"grain": {"diameter": diameter}})
    cp = config.contact_parameters(cfg)
    fl = FluidParams(on=True, submerged=True, nu=nu, c_added_mass=c_m, lift_model="none",
                     drag_law=drag_law, exposure="none")
    s = DemSystem([0.0], [0.0], diameter, [0], 2650.0, cp, Domain(-1, 1, -10), 4.5e-6,
                  gravity=gravity, fluid=fl)
    ts, ws = [], []
    chunk = 200
    while s.time < t_end:
        s.advance(chunk)
        ts.append(s.time)
        ws.append(-s.vz[0])
    return np.array(ts), np.array(ws)


def test_settling_velocity_F1_and_time_to_99_percent_F3():
    # REFERENCE F1: w_s = 0.4571 m/s with C_D = 0.4 + 24/Re (4 mm, s = 2.65), ±1 %
    assert settling_velocity(D, 2650.0) == pytest.approx(0.4571, rel=1e-3)
    for c_m, t99_ref in ((0.5, 0.24), (0.0, 0.20)):
        t, w = _settle_one(c_m=c_m)
        assert w[-1] == pytest.approx(0.4571, rel=0.01)
        # F3: time from rest to 99 % of w_s: 0.24 s with C_M = 0.5 (0.20 s without), ±5 %
        t99 = np.interp(0.99 * 0.4571, w, t)
        assert t99 == pytest.approx(t99_ref, rel=0.05), c_m


def test_settling_schiller_naumann_reference():
    # REFERENCE §6 table: Schiller–Naumann (0.44 above Re = 1000): 0.4429 m/s
    assert settling_velocity(D, 2650.0, drag_law="schiller_naumann") == pytest.approx(0.4429,
                                                                                      rel=2e-3)
    _, w = _settle_one(drag_law="schiller_naumann", c_m=0.5)
    assert w[-1] == pytest.approx(0.4429, rel=0.01)


def _packed_bed(layers=6, ncol=10):
    xs, zs, fx = [], [], []
    for r in range(layers):
        for c in range(ncol):
            xs.append((c + 0.5 * (r % 2) + 0.25) * D * 1.0000001)
            zs.append(r * D * math.sqrt(3) / 2 * 1.0000001)
            fx.append(1 if r == 0 else 0)
    z = np.array(zs)
    z -= z.max() + D / 2                 # top of the bed at z = 0
    return np.array(xs), z, np.array(fx, np.int8)


def test_exposure_buried_grain_gets_under_5_percent_of_exposed_drag(tmp_path):
    """DESIGN §5.1: a grain under three layers gets < 5 % of the drag of an exposed one in the
    same (uniform, 0.3 m/s) flow with the bed-following exposure model; without it, equal."""
    f = uniform_field(tmp_path / "u.nc", U=0.3, x=(-0.01, 0.05), z=(-0.05, 0.05))
    x, z, fixed = _packed_bed()
    cfg = config.validate({"bed": {"x0": 0.0, "x1": 10 * D, "far_end": "periodic"},
                           "fluid": {"source": "series"}})
    src = FluidSource(f, cfg, 0.0, 10 * D, D)
    top = np.isclose(z, z.max())
    rows = np.unique(np.round(z / (D * math.sqrt(3) / 2)).astype(int))
    row = np.round(z / (D * math.sqrt(3) / 2)).astype(int)
    buried = row == rows.max() - 3                         # three layers above it
    for model, expect_small in (("bed_following", True), ("none", False)):
        fl = FluidParams(on=True, submerged=True, lift_model="none", exposure=model)
        s = make_system(cfg, x, z, fixed, z.min() - D / 2, fluid=fl, gravity=0.0)
        fx, _ = s.probe_fluid_force(src.bracket(0.0))
        ratio = np.mean(fx[buried]) / np.mean(fx[top])
        if expect_small:
            assert np.all(fx[top] > 0) and ratio < 0.05
        else:
            assert ratio == pytest.approx(1.0, rel=1e-9)
    src.close()


@pytest.mark.parametrize("scaling", ["velocity", "gravity", "gravity_viscosity"])
def test_model_grain_shields_number_equals_lab_grain(scaling, tmp_path):
    """DESIGN §5.2: for the same flow (u*), the 4 mm model grain's Shields number under the
    scaling equals the 0.12 mm lab grain's, from the engine's own parameters: the shear force
    rho (s_v u*)^2 on the grain's projected area over the net weight the engine integrates is
    3/2 theta. That the engine applies s_v and the scaled nu to the flow it samples is checked
    first: the drag it puts on a grain at rest in a uniform flow U is rho/2 C_D(Re) (pi/4) D^2
    (s_v U)^2 with Re = s_v U D / nu_model and the paper's C_D = 0.4 + 24/Re (Eqs. 19-21)."""
    lab = 1.2e-4
    U = 0.2
    eff0 = effective_parameters(scaling, D, lab)
    f = uniform_field(tmp_path / "u.nc", U=U, x=(-0.01, 0.05), z=(-0.05, 0.05))
    cfg0 = config.validate({"bed": {"x0": 0.0, "x1": 10 * D, "far_end": "periodic"},
                            "fluid": {"source": "series"}})
    src = FluidSource(f, cfg0, 0.0, 10 * D, D)
    probe = DemSystem([0.02], [0.0], D, [0], 2650.0, config.contact_parameters(cfg0),
                      Domain(0.0, 10 * D, -1), 4.5e-6, gravity=eff0.gravity,
                      fluid=FluidParams(on=True, submerged=True, nu=eff0.nu, lift_model="none",
                                        exposure="none", velocity_scale=eff0.velocity_scale))
    fx, _ = probe.probe_fluid_force(src.bracket(0.0))
    src.close()
    u_m = eff0.velocity_scale * U
    re = u_m * D / eff0.nu
    assert fx[0] == pytest.approx(500.0 * (0.4 + 24.0 / re) * math.pi / 4 * D ** 2 * u_m ** 2,
                                  rel=1e-6)
    eff = effective_parameters(scaling, D, lab)
    fl = FluidParams(on=True, submerged=True, nu=eff.nu, velocity_scale=eff.velocity_scale)
    cp = config.contact_parameters(config.validate({}))
    s = DemSystem([0.0], [0.0], D, [0], 2650.0, cp, Domain(-1, 1, -1), 4.5e-6,
                  gravity=eff.gravity, fluid=fl)
    for u_star in (0.0197, 0.0278, 0.0341, 0.0394):      # paper Table 1 (REFERENCE §0.2)
        theta_lab = shields_number(u_star, lab, 2650.0)
        shear_force = 1000.0 * (s.fluid.velocity_scale * u_star) ** 2 * math.pi * D ** 2 / 4
        theta_model = shear_force / s.weight[0] / 1.5
        assert theta_model == pytest.approx(theta_lab, rel=1e-9)
        rep = similarity_report(u_star, D, lab, 2650.0, scaling)
        assert rep["shields_model"] == pytest.approx(rep["shields_lab"], rel=1e-12)
    # REFERENCE §0.2: tau* = 0.2 ... 0.8 for these u* at D = 0.120 mm
    assert shields_number(0.0197, 1.2e-4, 2650.0) == pytest.approx(0.2, rel=0.02)


def test_gravity_viscosity_scaling_keeps_ustar_over_ws():
    """With g x D_l/D_m and nu x D_m/D_l the model grain settles (in the engine) at the lab
    grain's w_s, so u*/w_s is kept too; the velocity scaling does not keep it."""
    lab = 1.2e-4
    ws_lab = settling_velocity(lab, 2650.0)
    eff = effective_parameters("gravity_viscosity", D, lab)
    # response time (2650 + 500) D²/(18 rho nu_eff) = 0.084 s: run 10 of them
    _, w = _settle_one(gravity=eff.gravity, nu=eff.nu, t_end=0.85)
    assert w[-1] == pytest.approx(ws_lab, rel=0.01)
    rv = similarity_report(0.0197, D, lab, 2650.0, "velocity")
    rg = similarity_report(0.0197, D, lab, 2650.0, "gravity_viscosity")
    assert rg["ustar_over_ws_model"] == pytest.approx(rg["ustar_over_ws_lab"], rel=1e-3)
    assert rv["ustar_over_ws_model"] < 0.5 * rv["ustar_over_ws_lab"]


def _bed_load_flux(tmp_path, diameter, scaling, U=0.2, lab=1.2e-4, n_grain_times=40, spinup=10):
    """Bed-averaged transport rate q [m²/s] (all modes) of a periodic 24 D x 5 D bed under a
    uniform lab flow U, after a spin-up; times and the contact step in the grain's own time
    D_m/sqrt(g D_l) (= sqrt(D/g') under gravity scaling), so that two sizes are similar."""
    import netCDF4
    from sediment_stage.run import prepare_bed, run
    t_grain = diameter / math.sqrt(9.81 * lab)
    duration = n_grain_times * t_grain
    length = 24 * diameter
    base = {"grain": {"diameter": diameter, "density": 2650.0},
            "contact": {"dt": 1.8e-5 * diameter / D},
            "bed": {"x0": 0.0, "x1": length, "thickness": 5 * diameter, "far_end": "periodic",
                    "seed": 3, "ke_threshold": 1e-9}}
    bed = tmp_path / f"bed_{diameter}.nc"
    if not bed.exists():
        prepare_bed(config.validate(base), bed, 1)
    f = uniform_field(tmp_path / "u.nc", U=U, x=(-0.1, 0.5), z=(-0.1, 0.3), t1=20.0, nt=21)
    cfg = config.validate(dict(base, fluid={
        "source": "series", "t_start": 0.0, "duration": duration, "shields_scaling": scaling,
        "lab_grain_diameter": lab, "exposure": "bed_following"},
        output={"snapshot_interval": duration / 2, "diag_interval": t_grain / 4,
                "sections": [length / 2], "progress_interval": 60.0}))
    out = tmp_path / f"sed_{diameter}_{scaling}.nc"
    run(cfg, f, bed, out, 1)
    with netCDF4.Dataset(out) as ds:
        t = ds["diag_time"][:]
        rate = ds["transport_rate"][:].sum(axis=1)
        clock = float(ds.getncattr("bed_clock_factor"))
    return float(rate[t > spinup * t_grain].mean()), clock


def test_representative_grain_bed_clock_runs_D_m_over_D_l_faster(tmp_path):
    """The bed's clock (sediment_stage/similarity.py): at the lab's Shields number the model
    grain's flux per width is q* sqrt(g' D_m³), so under gravity_viscosity (every grain-scale
    number the lab's) q grows as D_m, and under velocity scaling (real g) as D_m^1.5: a model
    period stands for bed_clock_factor lab periods. Measured in the engine with 4 and 8 mm
    grains in one uniform lab flow: q(8)/q(4) = 1.98 and 2.80 (dimensional analysis: 2 and
    2^1.5 = 2.83; +-10 %, the two halves of one run differ by 1-2 %)."""
    lab = 1.2e-4
    for scaling, exponent, measured in (("gravity_viscosity", 1.0, 1.98), ("velocity", 1.5, 2.80)):
        q4, c4 = _bed_load_flux(tmp_path, 0.004, scaling)
        q8, c8 = _bed_load_flux(tmp_path, 0.008, scaling)
        assert q4 > 0.0 and q8 > 0.0
        assert q8 / q4 == pytest.approx(2.0 ** exponent, rel=0.10), (scaling, q8 / q4, measured)
        assert c8 / c4 == pytest.approx(2.0 ** exponent, rel=1e-12)
    # the file's factor is the module's: 33.3 lab periods per model period for 4 mm / 0.12 mm
    assert c4 == pytest.approx((0.004 / lab) ** 1.5, rel=1e-12)               # velocity, last
    assert bed_clock_factor("gravity_viscosity", 0.004, lab) == pytest.approx(0.004 / lab, rel=1e-12)
    assert math.isnan(bed_clock_factor("off", 0.004, lab))


def test_solid_fraction_hindrance_excludes_self_and_slows_a_cloud(tmp_path):
    """fluid.solid_fraction_max: the fluid velocity seen by a grain is x (1 - phi/phi_max) with phi
    the area fraction of the *other* grains in motion (a lone saltating grain is unhindered); in a
    uniform cloud of moving grains the drag (quadratic in the slip) drops by (1 - phi_o/phi_max)^2,
    where the others' fraction phi_o seen through the cloud-in-cell kernel (cells of 2D) lies
    between the cloud's mean fraction minus one grain's share of a cell and the mean itself."""
    from sediment_stage.kernels import solid_fraction_at
    grid = np.full((6, 6), 0.3)
    own = math.pi * (D / 2) ** 2 / (2 * D) ** 2
    # grain at a cell centre of the gather: weights (1, 0) → Σw² = 1
    assert solid_fraction_at(2.5 * 2 * D, 2.5 * 2 * D, grid, 0.0, 0.0, 2 * D, own) == \
        pytest.approx(0.3 - own, rel=1e-12)
    f = uniform_field(tmp_path / "u.nc", U=0.3, x=(-0.01, 0.2), z=(-0.05, 0.1))
    cfg = config.validate({"bed": {"x0": 0.0, "x1": 0.16, "far_end": "periodic"},
                           "fluid": {"source": "series"}})
    src = FluidSource(f, cfg, 0.0, 0.16, D)
    a = 1.6 * D                                   # loose square cloud, no contacts
    xs, zs = np.meshgrid(np.arange(0.5 * a, 0.16, a), 0.02 + np.arange(12) * a)
    x, z = xs.ravel(), zs.ravel()
    phi_mean = math.pi * (D / 2) ** 2 / a ** 2
    fx = {}
    for pm in (0.0, 0.6):
        fl = FluidParams(on=True, submerged=True, lift_model="none", exposure="none",
                         solid_fraction_max=pm)
        s = make_system(cfg, x, z, np.zeros(x.size, np.int8), -0.01, fluid=fl, gravity=0.0)
        fx[pm], _ = s.probe_fluid_force(src.bracket(0.0))
    inner = (zs.ravel() > 0.02 + 2 * a) & (zs.ravel() < 0.02 + 9 * a)
    ratio = np.mean(fx[0.6][inner]) / np.mean(fx[0.0][inner])
    assert (1 - phi_mean / 0.6) ** 2 <= ratio <= (1 - (phi_mean - own) / 0.6) ** 2
    # a lone grain in motion does not hinder itself
    one = make_system(cfg, [0.08], [0.03], [0], -0.01, gravity=0.0,
                      fluid=FluidParams(on=True, submerged=True, lift_model="none",
                                        exposure="none", solid_fraction_max=0.6))
    assert one.moving[0] == 1
    f_one, _ = one.probe_fluid_force(src.bracket(0.0))
    assert f_one[0] == pytest.approx(fx[0.0][0], rel=1e-9)
    src.close()


def test_field_sampling_bilinear_linear_in_time_and_periodic_cycle(tmp_path):
    """Issue 3 item 4: bilinear in space (exact for u = a + bx + cz + dxz), linear in time
    between frames, and the cycle looped with periodic phase (last phase → phase 0 of the next
    period)."""
    from sediment_stage.kernels import sample_field
    from sediment_stage.synthetic import write_field
    T = 1.2
    xs = np.linspace(-0.01, 0.1, 12)
    zs = np.linspace(-0.02, 0.06, 9)
    uf = lambda t, X, Z: (0.1 + 2.0 * X - 3.0 * Z + 40.0 * X * Z) * (1.0 + t)
    wf = lambda t, X, Z: 0.05 * np.cos(2 * np.pi * t / T) + 0 * X
    path = write_field(tmp_path / "f.nc", xs, zs, np.arange(0, 2.41, 0.12), uf, wf, T=T,
                       cycle_phases=np.arange(10) / 10)
    cfg = config.validate({"fluid": {"source": "series"}})
    src = FluidSource(path, cfg, 0.0, 0.05, D)
    t, xq, zq = 0.5, 0.0371, 0.0123
    u0, w0, u1, w1, ta, tb, g = src.bracket(t)
    assert ta <= t < tb
    a = (t - ta) / (tb - ta)
    u, w, dudz, dwdx = sample_field(u0, w0, u1, w1, a, xq, zq, g[0], g[1], g[2], g[3])
    base = 0.1 + 2.0 * xq - 3.0 * zq + 40.0 * xq * zq
    assert u == pytest.approx(base * (1.0 + t), rel=1e-5)            # float32 frames
    assert dudz == pytest.approx((-3.0 + 40.0 * xq) * (1.0 + t), rel=1e-4)
    src.close()
    cyc = FluidSource(path, config.validate({"fluid": {"source": "cycle"}}), 0.0, 0.05, D)
    for t in (0.05, 1.15, 1.19, 7.3):     # 1.15, 1.19 lie between phase 0.9 and phase 1.0 ≡ 0
        u0, w0, u1, w1, ta, tb, g = cyc.bracket(t)
        assert ta <= t < tb and tb - ta == pytest.approx(0.12)
        a = (t - ta) / (tb - ta)
        _, w, _, _ = sample_field(u0, w0, u1, w1, a, xq, zq, g[0], g[1], g[2], g[3])
        w_lin = (1 - a) * 0.05 * np.cos(2 * np.pi * ta / T) + a * 0.05 * np.cos(2 * np.pi * tb / T)
        assert w == pytest.approx(w_lin, abs=1e-7)
    cyc.close()


@pytest.mark.parametrize("model", ["none", "paper", "vorticity"])
def test_lift_readings_in_a_linear_shear_flow(tmp_path, model):
    """Eqs. 19–20 with C_L = 4/3, in a steady field u = U0 + G z, w = K x (bilinear sampling is exact
    for it, so ∂u/∂z = G, ∂w/∂x = K): on a grain moving at (v_x, v_z), u_r = u − v_x, w_r = w − v_z,
    drag ρ/2 C_D A2 D² |u_r| (u_r, w_r), C_D = 0.4 + 24/Re (paper law), and the lift with
    c = ρ/2 C_L A2 D³: 'paper' (F_x += c w_r G, F_z += c u_r K), 'vorticity' (Saffman-type, Ω = G − K:
    F_x −= c w_r Ω, F_z += c u_r Ω), 'none'. Closed-form forces, to the field file's float32 (1e-6)."""
    from sediment_stage.synthetic import write_field
    U0, G, K = 0.1, 20.0, 3.0
    xs, zs = np.linspace(-0.01, 0.1, 12), np.linspace(-0.02, 0.06, 9)
    path = write_field(tmp_path / "shear.nc", xs, zs, np.linspace(0.0, 1.0, 11),
                       lambda t, X, Z: U0 + G * Z + 0 * X, lambda t, X, Z: K * X + 0 * Z)
    cfg = config.validate({"bed": {"x0": 0.0, "x1": 0.1}, "fluid": {"source": "series"}})
    src = FluidSource(path, cfg, 0.0, 0.1, D)
    x0, z0, vx, vz = np.array([0.03, 0.05]), np.array([0.01, 0.02]), np.array([0.02, -0.05]), \
        np.array([0.04, -0.03])
    fl = FluidParams(on=True, submerged=True, lift_model=model, exposure="none")
    s = make_system(cfg, x0, z0, np.zeros(2, np.int8), -0.02, fluid=fl, gravity=0.0)
    s.set_velocity(vx=vx, vz=vz)
    fx, fz = s.probe_fluid_force(src.bracket(0.5))
    src.close()
    ur, wr = U0 + G * z0 - vx, K * x0 - vz
    speed = np.hypot(ur, wr)
    cd = 0.4 + 24.0 * 1e-6 / (speed * D)                 # Re = |u_r| D / ν
    area2 = math.pi / 4
    drag = 0.5 * 1000.0 * cd * area2 * D ** 2 * speed
    c = 0.5 * 1000.0 * (4.0 / 3.0) * area2 * D ** 3
    ex, ez = drag * ur, drag * wr
    if model == "paper":
        ex, ez = ex + c * wr * G, ez + c * ur * K
    elif model == "vorticity":
        ex, ez = ex - c * wr * (G - K), ez + c * ur * (G - K)
    np.testing.assert_allclose(fx, ex, rtol=1e-6)
    np.testing.assert_allclose(fz, ez, rtol=1e-6)
    if model != "none":          # the lift is no round-off: it moves each force by more than 1 %
        drag_only = np.r_[drag * ur, drag * wr]
        assert np.max(np.abs(np.r_[fx, fz] - drag_only) / np.abs(drag_only)) > 0.01
    if model != "none":
        # over a bed (w = 0, so ∂w/∂x = 0) with the flow one way and then the other, grains at rest:
        # 'vorticity' lifts upward both ways (u_r and ∂u/∂z change sign together), 'paper' not at all
        lifts = []
        for sign in (1.0, -1.0):
            p2 = write_field(tmp_path / f"bed{sign:+.0f}.nc", xs, zs, np.linspace(0.0, 1.0, 11),
                             lambda t, X, Z: sign * (G * Z + 0 * X), lambda t, X, Z: 0 * X)
            src = FluidSource(p2, cfg, 0.0, 0.1, D)
            s2 = make_system(cfg, x0, z0, np.zeros(2, np.int8), -0.02, fluid=fl, gravity=0.0)
            lifts.append(s2.probe_fluid_force(src.bracket(0.5))[1])
            src.close()
        want = c * (G * z0) * G                       # c u_r Ω, the same for both signs
        for fz_bed in lifts:
            np.testing.assert_allclose(fz_bed, want if model == "vorticity" else 0.0, rtol=1e-6,
                                       atol=1e-15)
