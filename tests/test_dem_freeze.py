"""The freeze shortcut (issue 6 item 2: "grains that never move frozen"), against the full run.

A bed 7 D deep under a strong uniform current (u = 0.25 m/s: the top layers move). With the
shortcut the grains buried more than 3 D below the local surface stop being integrated; the
surface grains must move as in the full run (the shortcut's error), and the grains it freezes
must be ones the full run keeps still (its premise).
"""
import netCDF4
import numpy as np
import pytest

from sediment_stage import config, run as runmod
from sediment_stage.config import ConfigError
from sediment_stage.io import read_bed
from sediment_stage.synthetic import uniform_field

D = 0.004
BED = {"grain": {"diameter": D}, "bed": {"x1": 0.08, "thickness": 7 * D, "seed": 3,
                                         "ke_threshold": 1e-9}}
RUN = {"grain": {"diameter": D},
       "fluid": {"source": "cycle", "duration": 0.06},
       "output": {"snapshot_interval": 0.01, "diag_interval": 0.002, "sections": [0.04]}}
FREEZE = {"enabled": True, "depth": 3.0, "thaw_depth": 2.0, "speed": 0.002, "interval": 0.004}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("freeze")
    uniform_field(d / "fluid.nc", U=0.25, x=(-0.01, 0.1), z=(-0.04, 0.05), t1=1.0)
    s, info = runmod.bedmod.settle(config.validate(BED))
    from sediment_stage.io import write_bed
    write_bed(d / "bed.nc", s.x, s.z, s.diameter, 1 - s.free,
              dict(grain_diameter=D, grain_density=2650.0, grain_shape="sphere", bed_x0=0.0,
                   bed_x1=0.08, bed_thickness=7 * D, bed_surface_z=0.0,
                   packing_fraction=info["packing_fraction"], seed=3, n_free=info["n_free"],
                   n_fixed=info["n_fixed"], kinetic_energy_per_grain=0.0,
                   z_bottom=info["z_bottom"], far_end="wall", settle_time=0.0), {})
    full = runmod.run(config.validate(RUN), d / "fluid.nc", d / "bed.nc", d / "full.nc")
    cfg = config.validate({**RUN, "freeze": FREEZE})
    short = runmod.run(cfg, d / "fluid.nc", d / "bed.nc", d / "frozen.nc")
    bed = read_bed(d / "bed.nc", grain_diameter=D)
    return d, full, short, bed


def test_frozen_grains_are_still_in_the_full_run_and_surface_transport_unchanged(runs):
    d, full, short, bed = runs
    x0, z0 = bed["x"], bed["z"]
    movable = short.free0 != 0
    with netCDF4.Dataset(d / "frozen.nc") as ds:
        n_frozen = ds["frozen_grains"][:]
        xs_, zs_ = ds["x"][-1], ds["z"][-1]
        flux_s = float(np.sum(ds["flux"][:]))
    with netCDF4.Dataset(d / "full.nc") as ds:
        assert int(np.max(ds["frozen_grains"][:])) == 0          # the shortcut is off
        xf_, zf_ = ds["x"][-1], ds["z"][-1]
        flux_f = float(np.sum(ds["flux"][:]))
    # the shortcut engages: a large share of the movable grains frozen by the end
    assert n_frozen[-1] > 0.25 * movable.sum(), n_frozen
    frozen = short.frozen != 0
    # premise: in the full run the grains the shortcut froze only creep (the bed compacts
    # under the moving layers: measured median 0.9 %, max 4 % of D over 0.06 s), while the
    # surface layer moves about 1 D
    disp_full = np.ma.filled(np.hypot(xf_ - x0, zf_ - z0), np.nan)   # netCDF4 gives masked arrays
    assert np.all(np.isfinite(disp_full))
    assert np.median(disp_full[frozen]) < 0.02 * D, np.median(disp_full[frozen]) / D
    assert np.max(disp_full[frozen]) < 0.10 * D, np.max(disp_full[frozen]) / D
    # frozen grains did not move at all with the shortcut (not integrated)
    assert np.max(np.hypot(xs_ - x0, zs_ - z0)[frozen]) < 0.01 * D
    # the error of the shortcut: the moving surface transports the same within 10 %
    # (measured -4 %)
    moved_f = np.sum(np.abs(xf_ - x0)[movable])
    moved_s = np.sum(np.abs(xs_ - x0)[movable])
    assert moved_f > 10 * D                               # the current moves grains (26 D)
    assert abs(moved_s / moved_f - 1.0) < 0.10, (moved_s, moved_f)
    assert abs(flux_s - flux_f) <= 0.10 * abs(flux_f) + 1e-12, (flux_s, flux_f)


def test_thaw_when_the_surface_comes_down_and_checkpoint_keeps_flags(runs):
    d, full, short, bed = runs
    s, _ = runmod.build_run_system(config.validate({**RUN, "freeze": FREEZE}), bed)
    s.update_frozen(3.0, 2.0, 0.002)                  # first check: only marks slow grains
    assert int(s.frozen.sum()) == 0
    n, changed = s.update_frozen(3.0, 2.0, 0.002)
    assert n > 0 and changed == n
    assert np.all(s.free[s.frozen != 0] == 0) and np.all(s.free0[s.frozen != 0] == 1)
    st = s.state_dict()
    # scour: the local surface falls by 4 D -> every grain within 2 D of it thaws
    s.zs[:] -= 4 * D
    n2, changed2 = s.update_frozen(3.0, 2.0, 0.002)
    assert n2 < n and changed2 > 0
    s.load_state(st)
    assert int(s.frozen.sum()) == n
    assert np.array_equal(s.free, s.free0 * (1 - s.frozen))
    s.zs[:] -= 100 * D
    assert s.update_frozen(3.0, 2.0, 0.002)[0] == 0
    assert np.array_equal(s.free, s.free0)


def test_freeze_config_errors_name_the_key():
    with pytest.raises(ConfigError, match="freeze.thaw_depth"):
        config.validate({"freeze": {"enabled": True, "depth": 2.0, "thaw_depth": 2.0}})
    with pytest.raises(ConfigError, match="freeze.speed"):
        config.validate({"freeze": {"speed": 0.0}})
    with pytest.raises(ConfigError, match="freeze"):
        config.validate({"freeze": {"colder": 1}})
