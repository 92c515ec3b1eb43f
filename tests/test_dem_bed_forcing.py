"""Bed preparation and the forcing's frame reading (a review of 2026-12-21).

Bed: the lattice's last, partial row is spread over the whole width (filled from the wall it
ended part-way and left a step of about one grain, ~0.9 D, in the settled surface), and the
packing fraction is the free grains' area over the free layer's measured height (it used the top
of the highest fixed grain, 3 % high against the area fraction measured inside the bed).
Forcing: fill or non-finite values in a frame, and times outside a series, are errors.
"""
import math

import netCDF4
import numpy as np
import pytest

from sediment_stage import config
from sediment_stage.bed import initial_packing, settle
from sediment_stage.config import ConfigError
from sediment_stage.forcing import FluidSource
from sediment_stage.synthetic import write_field

D = 0.004
# 0.3 m x 1.2 cm: 5 full lattice rows and a last row of about half the sites
BED = {"grain": {"diameter": D}, "bed": {"x1": 0.3, "thickness": 0.012, "seed": 3,
                                         "ke_threshold": 1e-9}}


@pytest.mark.parametrize("length", [0.0459, 0.06, 0.12])
def test_a_periodic_fixed_row_closes_across_the_seam(length):
    """Gaps between neighbouring fixed grains, the seam included, well under D (0.0459 m left
    a 1.025 D seam gap with the walled bed's centred spacing)."""
    cfg = config.validate({"grain": {"diameter": D}, "bed": {"x1": length, "thickness": 0.008,
                                                             "far_end": "periodic"}})
    x, _, fixed, _ = initial_packing(cfg)
    xf = np.sort(x[fixed == 1])
    gaps = np.diff(np.r_[xf, xf[0] + length]) - D
    assert gaps.max() < 0.15 * D and gaps.min() >= 0.05 * D - 1e-12, gaps / D


def test_the_last_lattice_row_spans_the_whole_bed():
    x, z, fixed, _ = initial_packing(config.validate(BED))
    free = fixed == 0
    top = free & (z > z[free].max() - 0.3 * D)            # the highest lattice row
    n_full = np.sum(free & (np.abs(z - np.median(z[free])) < 0.3 * D))
    assert 0.2 * n_full < top.sum() < 0.8 * n_full        # it is a partial row
    assert x[top].min() < 0.05 * 0.3 and x[top].max() > 0.95 * 0.3
    gaps = np.diff(np.sort(x[top]))
    assert gaps.max() < 2.5 * gaps.min() + 1e-12          # evenly spread, not a filled block


@pytest.fixture(scope="module")
def settled():
    return settle(config.validate(BED))


def test_settled_surface_is_flat_to_a_fraction_of_a_grain(settled):
    s, _ = settled
    cols = s.col_x0 + (np.arange(s.zs.size) + 0.5) * s.col_dx
    inner = (cols > 2 * D) & (cols < 0.3 - 2 * D)
    # mean surface over each sixth of the bed: a range under 0.5 D (measured on three beds:
    # 0.15-0.35 D; with the partial row filled from the wall 0.92-1.06 D, one end a grain
    # higher than the other)
    parts = np.array_split(np.flatnonzero(inner), 6)
    means = [float(np.mean(s.zs[p])) for p in parts]
    assert max(means) - min(means) < 0.5 * D, np.round(np.array(means) / D, 2)


def test_packing_fraction_is_the_area_fraction_measured_inside_the_bed(settled):
    """Against the area fraction sampled on a fine grid in an interior band (a grain above the
    fixed row's mean top to 1.5 D below the surface, and 2 D from the ends): within 1.5 %."""
    s, info = settled
    free = s.free != 0
    top_fixed = float(np.mean(s.z[~free]) + D / 2)
    xs = np.linspace(2 * D, 0.3 - 2 * D, 1200)
    zs = np.linspace(top_fixed + D, -1.5 * D, 60)
    X, Z = np.meshgrid(xs, zs)
    inside = np.zeros(X.shape, bool)
    for xi, zi, ri in zip(s.x[free], s.z[free], s.radius[free]):
        inside |= (X - xi) ** 2 + (Z - zi) ** 2 < ri ** 2
    measured = inside.mean()
    assert info["packing_fraction"] == pytest.approx(measured, rel=0.015), measured
    assert info["free_thickness"] == pytest.approx(0.0 - top_fixed, rel=1e-9)


def _series(tmp_path):
    p = tmp_path / "f.nc"
    xs, zs = np.linspace(-0.01, 0.1, 12), np.linspace(-0.02, 0.06, 9)
    write_field(p, xs, zs, np.arange(21) * 0.1, lambda t, X, Z: np.sin(2 * math.pi * t) + 0 * X,
                lambda t, X, Z: 0 * X, T=1.0, cycle_phases=np.arange(10) / 10)
    return p


def _source(p, mode="series"):
    return FluidSource(p, config.validate({"fluid": {"source": mode}}), 0.0, 0.05, D)


def test_a_frame_with_a_nan_or_fill_values_is_an_error_naming_it(tmp_path):
    p = _series(tmp_path)
    with netCDF4.Dataset(p, "a") as ds:        # frames the file checker does not sample
        ds["u"][3, 4, 5] = np.nan
        ds["w"][7, :, :] = netCDF4.default_fillvals["f4"]
    src = _source(p)
    src.bracket(0.15)                            # frames 1, 2: fine
    with pytest.raises(ConfigError, match=r"u\[3\] \(t = 0\.3 s\) has 1 fill or non-finite"):
        src.bracket(0.25)
    with pytest.raises(ConfigError, match=r"w\[7\] \(t = 0\.7 s\) has 108 fill or non-finite"):
        src.bracket(0.65)
    src.close()
    # the cycle is small and the file checker reads all of it: refused before any frame is used
    with netCDF4.Dataset(p, "a") as ds:
        ds["u_cycle"][2, :, :] = netCDF4.default_fillvals["f4"]
    with pytest.raises(ConfigError, match=r"variable u_cycle has non-finite values"):
        _source(p, "cycle")


def test_a_time_outside_the_series_is_an_error_not_its_end_frames_held(tmp_path):
    src = _source(_series(tmp_path))
    assert src.bracket(2.0)[4:6] == pytest.approx((1.9, 2.0))    # the last frame is inside
    for t in (2.5, -0.5):
        with pytest.raises(ConfigError, match=r"outside its time series \[0\.0, 2\.0\] s"):
            src.bracket(t)
    src.close()


def test_the_far_end_wall_supports_a_grain_as_the_breakwater_face_does():
    """The bed surface (kernels.compute_surface) counts a grain as supported when it nearly
    touches two partners; walls are partners. A grain leaning on one floor grain and a wall is
    on the surface, not moving, at either end of a walled bed: the support rule is mirror
    symmetric (the far-end wall was not counted before, so such a grain there was 'moving' and
    its top missing from the surface)."""
    from sediment_stage.engine import DemSystem, Domain
    cfg = config.validate({"grain": {"diameter": D}, "bed": {"x0": 0.0, "x1": 0.04}})
    r = 0.5 * D
    # floor grain a little off the wall; the upper grain touches it and the wall (the 5 % gap)
    xa = r + 0.3 * r
    xb = r + 0.01 * r
    zb = r + math.sqrt((2 * r) ** 2 - (xa - xb) ** 2)
    out = {}
    for end, sign, x_edge in (("face", +1, 0.0), ("far", -1, 0.04)):
        x = np.array([x_edge + sign * xa, x_edge + sign * xb])
        z = np.array([r, zb])
        s = DemSystem(x, z, D, np.zeros(2, np.int8), 2650.0, config.contact_parameters(cfg),
                      Domain(0.0, 0.04, 0.0, periodic=False, skin=0.4 * D), 1e-5)
        col = int((x[1] - s.col_x0) / s.col_dx)
        out[end] = (s.moving.tolist(), s.zs[col])
        assert s.moving.tolist() == [0, 0], (end, s.moving)
        assert s.zs[col] == pytest.approx(zb + r, rel=1e-12), end
    assert out["face"] == out["far"]
