"""The shared Pareto front of the speed-accuracy studies (benchmarks.tradeoff): round-off is not
a trade-off."""
import math

from benchmarks import tradeoff as TR


def test_pareto_front_basic():
    # lower cost and lower error are better; NaN (failed) never on the front
    cost = [1, 2, 3, 4, 0.5]
    err = [0.5, 0.2, 0.3, 0.1, math.nan]
    assert TR.pareto_front(cost, err) == [0, 1, 3]


def test_pareto_front_near_equal_errors_are_equal():
    """Errors that differ by round-off (the restitution study's stiffness rows: 0.151141985616…
    differing by ~1e-15) are one error: only the cheapest of them is on the front."""
    # the committed docs/studies/dem_tradeoff.csv restitution / stiffness rows (cpu_s, error)
    cost = [0.005666425999997671, 0.002944859000002964, 0.0015048980000003098,
            0.0008662080000032546, 0.0004988609999987403]
    err = [0.1511419856168872, 0.15114198561692505, 0.15114198561678294,
           0.15114198561686087, 0.15114198561686154]
    e = err[0]
    assert TR.pareto_front(cost, err) == [4]
    # a strict comparison would keep every point whose error is lower by round-off
    assert TR.pareto_front(cost, err, rel_tol=0.0) == [4, 3, 2]
    # a real improvement (beyond the tolerance) at a higher cost stays on the front
    err[0] = e * (1 - 1e-6)
    assert TR.pareto_front(cost, err) == [4, 0]


def test_pareto_front_near_equal_costs_and_ties():
    # equal cost within the tolerance: the lower error dominates
    assert TR.pareto_front([1.0, 1.0 + 1e-12], [0.2, 0.1]) == [1]
    # equal within the tolerance in both: neither dominates, both are kept
    assert sorted(TR.pareto_front([1.0, 1.0 + 1e-12], [0.1, 0.1 - 1e-12])) == [0, 1]
    # zero errors compare exactly (no absolute tolerance)
    assert TR.pareto_front([1.0, 2.0], [0.0, 0.0]) == [0]
    assert TR.dominates((1.0, 0.1), (2.0, 0.1)) and not TR.dominates((2.0, 0.1), (1.0, 0.1))


def test_mark_pareto_per_group():
    rows = [dict(study="a", cpu_s=1.0, error=0.3), dict(study="a", cpu_s=2.0, error=0.3 + 1e-17),
            dict(study="b", cpu_s=5.0, error=0.1), dict(study="b", cpu_s=1.0, error="nan")]
    TR.mark_pareto(rows)
    assert [r["pareto"] for r in rows] == [True, False, True, False]
