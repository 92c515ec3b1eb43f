"""benchmarks.flume: the warm-up before the timed run_flume runs every kernel the timed run
calls, so that on a cold numba cache nothing compiles inside the timed wall (the recorder's
first frame, the gauges' surface_height and the grid's interpolate_grid are timed)."""
import sys

import numba

from benchmarks import flume as B
from fluid_stage import flume as F


def _signatures():
    return {f"{name}.{k}": len(v.signatures)
            for name, mod in list(sys.modules.items())
            if name.startswith("fluid_stage") and mod is not None
            for k, v in vars(mod).items() if isinstance(v, numba.core.registry.CPUDispatcher)}


def test_warm_up_leaves_nothing_to_compile_in_the_timed_run(tmp_path):
    plan = F.plan_from_args(None, "xie1", B.scene_section(0.025, quick=True))
    plan.t_end = plan.dt_frame                 # one frame after the first: the whole loop
    sim, _ = F.build_flume(plan, threads=1)
    sim.advance(n_steps=3)
    B.warm_up_recorder(sim, plan)
    before = _signatures()
    F.run_flume(plan, tmp_path / "f.nc", threads=1)
    after = _signatures()
    assert {k: n for k, n in after.items() if n != before.get(k, 0)} == {}
