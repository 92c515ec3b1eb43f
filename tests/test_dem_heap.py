"""Heap of polydisperse discs (±10 %, loose random start, 30° pile) on a rough fixed floor.

Documented range: frictional discs without rolling resistance (μ = 0.55, Eq. 15) stand at a
flank slope of 12°–28° (2D repose of sliding-friction discs is ~15–25°; ours measured 16–21°);
frictionless discs (μ = 0) keep spreading (slope below 0.6× the frictional one, wider base).
A 30° start compacts (the lattice is 1.2 D apart) to about 19° whatever the contact law, so the
rolling-resistance test starts at 60°: there μ_r = 0 gives 16.5–18.3° (seeds 0–3, the same
repose) and the EPSD2 moment with μ_r = 0.2 25–29° (mean 27.4°), 0.3 30–36° (32.2°), 0.5 32–42°
(36.0°): about the repose of natural sand (30–34°) from μ_r ≈ 0.2 on (Ai et al. 2011 report the
same rise, no number taken from them here).

The bands are regression bounds around these measurements, not a literature tolerance: no source
at hand gives a repose angle for this disc heap's set-up, so what the tests can fail on is a
heap outside a generous band around the recorded seeds (12–28° and 12–24° hold seeds 0–3 of
μ_r = 0 with margin; 22–40° and the 1.3× rise hold seed 0 of μ_r = 0.2, 29.1° against 16.5°),
a heap that spreads with friction, or one that does not spread without it. (With the moment in a pass of its own, before it moved into the pair pass, the
round-off order differed and the four heaps gave 24–36°, 27–32°, 29–44°, means 28.1, 29.5, 36.9°.)
"""
import math

import numpy as np
import pytest

from sediment_stage import config
from sediment_stage.engine import DemSystem, Domain

D = 0.004


def _heap(mu, t_end=0.6, slope=30.0, seed=0, mu_r=0.0):
    rng = np.random.default_rng(seed)
    L = 100 * D
    xf = np.arange(0.5 * D, L, D)
    zf = rng.uniform(-0.2, 0.2, xf.size) * D
    xs, zs = [], []
    a = 1.2 * D
    dz = a * math.sqrt(3) / 2
    for r in range(14):
        half = 30 * D - r * dz / math.tan(math.radians(slope))
        for c in range(-40, 41):
            xc = L / 2 + (c + 0.5 * (r % 2)) * a
            if abs(xc - L / 2) <= half:
                xs.append(xc + rng.uniform(-0.08, 0.08) * D)
                zs.append(1.25 * D + r * dz + rng.uniform(-0.08, 0.08) * D)
    x = np.r_[xf, xs]
    z = np.r_[zf, zs]
    fixed = np.r_[np.ones(xf.size), np.zeros(len(xs))].astype(np.int8)
    d = np.r_[np.full(xf.size, D), D * rng.uniform(0.8, 1.0, len(xs))]
    cp = config.contact_parameters(config.validate({"contact": {"friction": mu, "rolling_friction": mu_r}}))
    s = DemSystem(x, z, d, fixed, 2650.0, cp, Domain(0, L, -0.8 * D), 4.5e-6, gravity=9.81)
    s.advance(int(t_end / s.dt))
    free = s.free == 1
    floor = z[~free].max()
    top = s.z[free] + s.radius[free]
    H = top.max() - floor
    bins = np.arange(0, L + D, 2 * D)
    idx = np.digitize(s.x[free], bins)
    col = np.full(bins.size + 1, np.nan)
    for i, zz in zip(idx, top):
        col[i] = zz if np.isnan(col[i]) else max(col[i], zz)
    xc = bins - D
    h = col[1:bins.size + 1] - floor
    ok = ~np.isnan(h)
    xc, h = xc[ok], h[ok]
    sel = (h > 0.2 * H) & (h < 0.8 * H)
    angles = []
    for m in (sel & (xc < L / 2), sel & (xc > L / 2)):
        angles.append(abs(math.degrees(math.atan(np.polyfit(xc[m], h[m], 1)[0]))))
    spread = s.x[free].max() - s.x[free].min()
    return float(np.mean(angles)), spread, s.kinetic_energy() / free.sum()


def test_heap_stands_with_friction_and_spreads_without():
    ang_f, spread_f, ke_f = _heap(0.55)
    ang_0, spread_0, _ = _heap(0.0)
    assert 12.0 <= ang_f <= 28.0
    assert ke_f < 1e-15                         # at rest
    assert ang_0 < 0.6 * ang_f
    assert spread_0 > 1.1 * spread_f


def test_heap_stands_steeper_with_rolling_resistance():
    ang_r, _, ke_r = _heap(0.55, slope=60.0, mu_r=0.2)
    ang_0, _, _ = _heap(0.55, slope=60.0)
    assert 12.0 <= ang_0 <= 24.0
    assert 22.0 <= ang_r <= 40.0 and ang_r > 1.3 * ang_0      # seed 0: 29.1° against 16.5°
    assert ke_r < 1e-15
