"""The Snakemake workflow (issue 5): dry runs of every config, a tiny end-to-end run through every
rule, a sediment change that reruns sediment and analysis but never the fluid, and bad input that
fails before any job runs. Each test works on a copy of the workflow in a temporary directory."""
import csv
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
# every workflow config shipped in config/ (cases.yaml is the case table the others name)
WORKFLOW_CONFIGS = sorted(p.name for p in (ROOT / "config").glob("*.yaml") if p.name != "cases.yaml")
assert {"config.yaml", "paper.yaml", "sweep.yaml"} <= set(WORKFLOW_CONFIGS)

TINY = {
    "cases": ["xie1"],
    "threads": {"fluid": 1, "bed": 1, "sediment": 1},
    "fluid": {"source": "analytic",
              "analytic": {"periods": 1, "frames_per_period": 20,
                         "grid": {"dx": 0.02, "dz": 0.02, "x_max": 0.5}}},
    "sediment": {
        "config": {
            "grain": {"diameter": 0.004},
            "bed": {"x0": 0.0, "x1": 0.05, "thickness": 0.008, "max_settle_time": 0.3,
                    "ke_threshold": 1.0e-8},
            "fluid": {"source": "cycle", "duration": 0.02},
            "output": {"snapshot_interval": 0.005, "diag_interval": 0.005, "sections": [0.025]},
        },
        "bed_extent_wavelengths": None,
        "duration_periods": None,
        "sections_wavelengths": None,      # the config's own sections, on the 5 cm bed
        "sets": {"base": {}},
    },
    "analysis": {"options": {}, "paraview": True},
    "demo_dambreak": 0.01,      # 10 particles across the column: the fluid core's demo rule
}


def _copy_workflow(dst: Path):
    for name in ("Snakefile", "rules", "config", "report", "profiles"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dst / name)


def _snakemake(cwd, *args, timeout=600):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout, env=env)


def _job_counts(out: str) -> dict:
    """Rule -> job count from the 'Job stats' table of a (dry) run."""
    m = re.search(r"Job stats:\n(.*?)\n\s*total", out, re.S)
    assert m, out[-3000:]
    counts = {}
    for line in m.group(1).splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    return counts


@pytest.fixture
def workdir(tmp_path):
    _copy_workflow(tmp_path)
    return tmp_path


def _write_cfg(workdir, cfg, name="test.yaml"):
    p = workdir / name
    p.write_text(yaml.safe_dump(cfg))
    return name


def _prepare_dry_run(workdir, name):
    """A copy of the workflow for config/<name>'s dry run."""
    _copy_workflow(workdir)
    cfg = yaml.safe_load((ROOT / "config" / name).read_text()) or {}
    if (cfg.get("fluid") or {}).get("source") == "file":
        # a config that names existing field files (e.g. config/attribution_xie4.yaml) is dry-run
        # against stand-ins of the right wave, which pass the contract and case checks
        from analysis import synthetic
        table = yaml.safe_load((ROOT / "config" / "cases.yaml").read_text())["cases"]
        for case, path in cfg["fluid"]["files"].items():
            c = dict(table[case], name=case)
            dst = workdir / path
            dst.parent.mkdir(parents=True, exist_ok=True)
            synthetic.write_fluid_file(dst, c, np.arange(0.0, 1.0, 0.05), np.arange(0.0, 0.36, 0.05),
                                       np.arange(0, 11) * c["T"] / 10, converged=(0.0, c["T"]),
                                       cycle_phases=10)


@pytest.fixture(scope="module")
def dry_runs(tmp_path_factory):
    """Every config's dry run, each in its own workflow copy: the copies (and the stand-in field
    files, netCDF4 being unsafe across threads) made one after the other here, then the snakemake
    processes run as many at once as the machine has cores (each one single-threaded, about 2.5 s,
    mostly start-up and DAG); name -> (workdir, CompletedProcess, or the exception preparing it)."""
    from concurrent.futures import ThreadPoolExecutor
    dirs, ready = {}, {}
    for n in WORKFLOW_CONFIGS:
        dirs[n] = tmp_path_factory.mktemp("dry_" + n.replace(".", "_"))
        try:
            _prepare_dry_run(dirs[n], n)
            ready[n] = None
        except Exception as e:                  # raised by that config's test, not here
            ready[n] = e
    with ThreadPoolExecutor(max_workers=max(1, os.cpu_count() or 1)) as pool:
        futures = {n: pool.submit(_snakemake, dirs[n], "-n", "--configfile", f"config/{n}")
                   for n in WORKFLOW_CONFIGS if ready[n] is None}
        return {n: (dirs[n], ready[n] or futures[n].result()) for n in WORKFLOW_CONFIGS}


@pytest.mark.parametrize("name", WORKFLOW_CONFIGS)
def test_dry_run_of_every_config(dry_runs, name):
    if not (ROOT / "config" / name).exists():
        pytest.fail(f"config/{name} is missing")
    workdir, r = dry_runs[name]
    if isinstance(r, BaseException):
        raise r
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    counts = _job_counts(r.stdout + r.stderr)
    assert counts.get("sediment", 0) >= 1 and counts.get("analysis_case", 0) >= 1
    assert not (workdir / "results" / "fluid").exists()


def test_tiny_end_to_end_and_sediment_change_does_not_rerun_fluid(workdir):
    cfg = _write_cfg(workdir, TINY)
    r = _snakemake(workdir, "--configfile", cfg)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    done = _job_counts(r.stdout + r.stderr)
    for rule in ("fluid", "bed", "sediment", "analysis_case", "table", "paraview", "dambreak",
                 "all"):
        assert done.get(rule) == 1, (rule, done)
    res = workdir / "results"
    metrics = json.loads((res / "analysis/xie1/base/metrics.json").read_text())
    assert metrics["case"] == "xie1" and metrics["wave"]["T"] == pytest.approx(1.17)
    # the sediment file's bed clock travels into the metrics (sediment_stage/similarity.py:
    # D_m/D_l under the default gravity_viscosity scaling, 4 mm for the lab's 0.12 mm)
    assert metrics["bed"]["bed_clock_factor"] == pytest.approx(0.004 / 1.2e-4, rel=1e-9)
    assert (res / "analysis/table.csv").read_text().count("\n") >= 2
    assert any((res / "analysis/xie1/base/figures").glob("*.png"))
    assert (res / "paraview/xie1/base/grains.pvd").exists()
    for log in ("logs/fluid/xie1.log", "logs/sediment/xie1/base.log"):
        assert (workdir / log).exists()
    assert json.loads((res / "dambreak/dambreak.json").read_text())["ritter_bound_respected"]
    # nothing left to do
    r = _snakemake(workdir, "-n", "--configfile", cfg)
    assert "Nothing to be done" in r.stdout + r.stderr, r.stdout[-2000:]
    # the report collects the figures
    r = _snakemake(workdir, "--configfile", cfg, "--report", "report.html")
    assert r.returncode == 0 and (workdir / "report.html").stat().st_size > 10_000, r.stderr[-2000:]

    # a sediment parameter that does not shape the bed: sediment + analysis rerun, fluid and bed not
    changed = json.loads(json.dumps(TINY))
    changed["sediment"]["config"]["fluid"]["lab_grain_diameter"] = 2.0e-4
    cfg2 = _write_cfg(workdir, changed, "changed.yaml")
    counts = _job_counts(_snakemake(workdir, "-n", "--configfile", cfg2).stdout)
    assert "fluid" not in counts and "bed" not in counts, counts
    assert counts.get("sediment") == 1 and counts.get("analysis_case") == 1, counts

    # a sweep over three values reuses the one fluid file
    sweep = json.loads(json.dumps(TINY))
    sweep["sweep"] = {"key": "contact.friction", "values": [0.4, 0.55, 0.7]}
    sweep["sediment"]["sets"] = None
    cfg3 = _write_cfg(workdir, sweep, "sweep.yaml")
    counts = _job_counts(_snakemake(workdir, "-n", "--configfile", cfg3).stdout)
    assert "fluid" not in counts, counts
    assert counts.get("sediment") == 3, counts

    # every file records the compile target of the code that wrote it (field_contract.environment)
    from field_contract import codegen_target
    for role in ("fluid", "bed", "sediment"):
        env = json.loads(metrics["inputs"][role]["environment_json"])
        assert env["codegen_cpu"] == codegen_target()["codegen_cpu"], (role, env)
    # a pinned compile target (codegen_cpu) reruns the solver rules, in its environment; x86-64-v2
    # runs on every x86-64 host this suite meets (v3, AVX2, is what a pinned paper run would use)
    if codegen_target()["codegen_cpu"] and os.uname().machine == "x86_64":
        pin = json.loads(json.dumps(TINY))
        pin["codegen_cpu"] = "x86-64-v2"
        r = _snakemake(workdir, "-n", "-p", "--configfile", _write_cfg(workdir, pin, "pin.yaml"))
        counts = _job_counts(r.stdout)
        assert all(counts.get(rule) == 1 for rule in ("fluid", "bed", "sediment", "dambreak",
                                                       "analysis_case")), counts
        cmds = [ln for ln in (r.stdout + r.stderr).splitlines() if " -m fluid_stage " in ln
                or " -m sediment_stage " in ln or " -m analysis case " in ln]
        assert len(cmds) == 5, cmds
        from field_contract import numpy_dispatch_above
        import shlex
        npy = shlex.quote(" ".join(numpy_dispatch_above("x86-64-v2")))
        pre = f"NUMBA_CPU_NAME=x86-64-v2 NUMBA_CPU_FEATURES='' NPY_DISABLE_CPU_FEATURES={npy} "
        assert all(pre in c for c in cmds), (pre, cmds)

    # a fluid parameter reruns the fluid and everything downstream
    fl = json.loads(json.dumps(TINY))
    fl["fluid"]["analytic"]["frames_per_period"] = 25
    cfg4 = _write_cfg(workdir, fl, "fluid.yaml")
    counts = _job_counts(_snakemake(workdir, "-n", "--configfile", cfg4).stdout)
    assert counts.get("fluid") == 1 and counts.get("sediment") == 1, counts

    # the near-bed streaming closure is its own rule on the cached fluid file: it runs, and the
    # sediment and analysis after it, never the fluid; the metrics say the closure drove them
    nb = json.loads(json.dumps(TINY))
    nb["fluid"]["near_bed_streaming"] = {"model": "longuet_higgins", "band_dp": 1.0}
    cfg5 = _write_cfg(workdir, nb, "closure.yaml")
    r = _snakemake(workdir, "--configfile", cfg5)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    done = _job_counts(r.stdout + r.stderr)
    assert "fluid" not in done and "bed" not in done, done
    assert done.get("streaming_closure") == 1 and done.get("sediment") == 1, done
    closed = list((res / "fluid_closed").glob("xie1-lh*.nc"))
    assert len(closed) == 1
    metrics = json.loads((res / "analysis/xie1/base/metrics.json").read_text())
    assert metrics["fluid"]["streaming_closure"] == "longuet_higgins_edge"
    # the closure's parameters, schema defaults filled in, travel into the metrics
    assert metrics["fluid"]["streaming_closure_params"]["progressive_smoothing_wavelengths"] == 0.25
    # a changed closure parameter: closure, sediment, analysis again; still no fluid
    nb["fluid"]["near_bed_streaming"]["band_dp"] = 1.5
    counts = _job_counts(_snakemake(workdir, "-n", "--configfile",
                                    _write_cfg(workdir, nb, "closure2.yaml")).stdout)
    assert "fluid" not in counts and counts.get("streaming_closure") == 1, counts
    assert counts.get("sediment") == 1 and counts.get("analysis_case") == 1, counts


def _bad(workdir, over, expect):
    cfg = json.loads(json.dumps(TINY))
    for key, value in over.items():
        cur = cfg
        parts = key.split(".")
        for p in parts[:-1]:
            cur = cur.setdefault(p, {})
        cur[parts[-1]] = value
    name = _write_cfg(workdir, cfg, "bad.yaml")
    r = _snakemake(workdir, "--configfile", name)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    assert re.search(expect, out), out[-3000:]
    assert not (workdir / "results" / "fluid").exists()
    assert not (workdir / "results" / "sediment").exists()
    return out


def test_unknown_case_is_refused_before_any_job(workdir):
    _bad(workdir, {"cases": ["xie9"]}, r"unknown case 'xie9'.*xie1")


def test_unknown_sweep_key_is_refused(workdir):
    _bad(workdir, {"sweep": {"key": "contact.frictoin", "values": [0.4]}},
         r"sweep.key.*'contact.frictoin' does not exist")
    _bad(workdir, {"sediment.sets": {"a": {"contact.frictoin": 0.4}}},
         r"sediment.sets.a: 'contact.frictoin' does not exist.*allowed: a workflow key "
         r"\(bed_extent_wavelengths, duration_periods, extends\) or a dotted key such as [a-z_]+\.[a-z_]+, ")


def test_schema_violation_is_refused(workdir):
    # jsonschema's message names the value, the bound and the key's path in the schema, in one
    # line (snakemake's own went on to print the whole schema and config, ~950 lines)
    out = _bad(workdir, {"threads.fluid": 0},
               r"config key threads.fluid: 0 is less than the minimum of 1 .*"
               r"\['properties'\]\['threads'\]\['properties'\]\['fluid'\]")
    assert len(out.splitlines()) < 15, out
    _bad(workdir, {"analysis.animation": True},
         r"config key analysis: Additional properties are not allowed \('animation' was unexpected\)")


def test_bad_codegen_cpu_is_refused(workdir):
    # a host CPU name would pin nothing portable; the levels a host lacks are refused by
    # field_contract.codegen_pin_env (tests/test_field_contract.py, with a stand-in host)
    _bad(workdir, {"codegen_cpu": "znver4"},
         r"config key codegen_cpu: 'znver4' is not one of \[None, 'x86-64-v2', 'x86-64-v3', "
         r"'x86-64-v4'\]")


def test_bad_analysis_option_is_refused_at_parse_time(workdir):
    # analysis/io.py's own check, before the fluid and sediment jobs (it ran in the analysis job)
    _bad(workdir, {"analysis.options": {"bogus": 1}}, r"analysis.options.*unknown key\(s\) \['bogus'\]")
    _bad(workdir, {"analysis.options": {"phase_bins": 1}}, r"analysis.options.*'phase_bins' = 1")


def test_analysis_only_case_fields_leave_the_fluid_config_as_it_was(workdir):
    """The fluid stage reads T, H, h of a case: a changed measured depth or description is the
    analysis's alone, so the fluid config (and its cached file) stays byte-identical."""
    fluid_cfg = workdir / "results" / "configs" / "fluid" / "xie1.yaml"
    r = _snakemake(workdir, "-n")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    before = fluid_cfg.read_text()
    assert set(yaml.safe_load(before)["cases"]["xie1"]) <= {"name", "T", "H", "h"}
    name = _write_cfg(workdir, {"case_overrides": {"xie1": {"Zs_measured": 0.02,
                                                              "description": "changed"}}})
    r = _snakemake(workdir, "-n", "--configfile", "config/config.yaml", name)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert fluid_cfg.read_text() == before
    case_json = json.loads((workdir / "results" / "configs" / "case" / "xie1.json").read_text())
    assert case_json["measured_Zs_m"] == 0.02


def test_given_fluid_file_under_results_fluid_has_no_fluid_rule(workdir):
    """source = file with a path where the fluid rule would write (results/fluid/): the given file
    is used as it is (the rule matched it and failed with a KeyError)."""
    from analysis import synthetic
    c = dict(yaml.safe_load((ROOT / "config" / "cases.yaml").read_text())["cases"]["xie1"], name="xie1")
    dst = workdir / "results" / "fluid" / "xie1.nc"
    dst.parent.mkdir(parents=True)
    synthetic.write_fluid_file(dst, c, np.arange(0.0, 1.0, 0.05), np.arange(0.0, 0.36, 0.05),
                               np.arange(0, 11) * c["T"] / 10, converged=(0.0, c["T"]), cycle_phases=10)
    cfg = json.loads(json.dumps(TINY))
    cfg["fluid"] = {"source": "file", "files": {"xie1": "results/fluid/xie1.nc"}}
    r = _snakemake(workdir, "-n", "--configfile", _write_cfg(workdir, cfg))
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    counts = _job_counts(r.stdout + r.stderr)
    assert "fluid" not in counts and counts["sediment"] == 1


def test_bad_study_point_is_refused_at_parse_time(workdir):
    """Each SPH study point's flume plan is built at parse time: an unknown knob names the point."""
    _bad(workdir, {"studies": {"sph": {"stability": {"axes": {"solver.nope": [1, 2]}}}}},
         r"studies.sph: point stability__nope-1 .*solver.nope = 1: unknown key")


def test_misspelt_case_key_is_refused(workdir):
    # a misspelt Zs_measured would leave the comparison with Xie out of metrics.json without a word
    _bad(workdir, {"case_overrides": {"xie1": {"Zs_measurd": 0.013}}},
         r"cases\.xie1.*Zs_measurd = 0\.013: unknown key; allowed keys: .*Zs_measured")


def test_grain_as_a_case_override_is_refused(workdir):
    # the model grain is the sediment stage's; a case D would otherwise be ignored without a word
    _bad(workdir, {"case_overrides": {"xie1": {"D": 0.003}}},
         r"case_overrides\.xie1\.D = 0\.003: the model grain is not a case key.*"
         r"sediment\.config\.grain\.diameter")


def test_bad_streaming_closure_is_refused(workdir):
    _bad(workdir, {"fluid.near_bed_streaming": {"model": "longuet_higgins", "band_dp": 0}},
         r"band_dp|exclusiveMinimum|0 is less than or equal")
    _bad(workdir, {"fluid.near_bed_streaming": {"model": "wall_function"}}, r"wall_function")


def test_stage_config_violation_is_refused(workdir):
    _bad(workdir, {"sediment.config.grain.diameter": -0.004}, r"grain.diameter")


def test_missing_and_foreign_fluid_files_are_refused(workdir):
    _bad(workdir, {"fluid": {"source": "file", "files": {"xie1": "nope.nc"}}}, r"nope.nc.*does not exist")
    # a file of another case (made with the analytic source for xie2)
    from fluid_stage.analytic import cli_main
    assert cli_main(["--case", "xie2", "--out", str(workdir / "xie2.nc"), "--periods", "1",
                     "--frames-per-period", "10"]) == 0
    _bad(workdir, {"fluid": {"source": "file", "files": {"xie1": str(workdir / "xie2.nc")}}},
         r"different case")


def test_scour_study_target_and_per_set_bed_extent(workdir):
    """Issue 6 item 1 as a workflow target: `snakemake scour_study` runs the sets it names on
    one fluid file and writes the knob table (benchmarks/study_scour.py) and the shortcut pairs;
    a set's own bed_extent_wavelengths sets bed.x1 for that set only."""
    cfg = json.loads(json.dumps(TINY))
    L = 1.7118                                       # xie1, linear dispersion (REFERENCE W1)
    cfg["sediment"]["sets"] = {"a": {}, "b": {"bed_extent_wavelengths": 0.04}}
    cfg["scour_study"] = {"case": "xie1", "base": "a",
                          "points": {"a": ["bed_extent", "0.05 m"], "b": ["bed_extent", "0.04L"]},
                          "pairs": {"b vs a": ["a", "b"]}}
    name = _write_cfg(workdir, cfg, "scour.yaml")
    r = _snakemake(workdir, "scour_study", "--configfile", name)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    done = _job_counts(r.stdout + r.stderr)
    assert done.get("fluid") == 1 and done.get("sediment") == 2 and done.get("bed") == 2, done
    res = workdir / "results"
    xa = yaml.safe_load((res / "configs/sediment/xie1-a.yaml").read_text())["bed"]["x1"]
    xb = yaml.safe_load((res / "configs/sediment/xie1-b.yaml").read_text())["bed"]["x1"]
    assert xa == pytest.approx(0.05) and xb == pytest.approx(round(0.04 * L, 4), abs=2e-4)
    with open(res / "studies/scour_xie1.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["value"] for r in rows] == ["0.05 m", "0.04L"]
    assert all(float(r["cpu_s"]) > 0 and r["case"] == "xie1" for r in rows)
    assert (res / "studies/scour_xie1.png").exists()
    assert (res / "studies/shortcuts_xie1.csv").read_text().count("\n") == 2


def test_per_set_duration_puts_a_long_record_beside_the_short_one_on_one_fluid(workdir):
    """A set's own duration_periods sets the DEM record (fluid.duration = periods x T) for that
    set only, on the same fluid and bed; the case summary carries simulation_periods only when
    every set has the same record."""
    T = 1.17                                         # xie1, paper Table 2
    cfg = json.loads(json.dumps(TINY))
    cfg["sediment"]["duration_periods"] = 1
    cfg["sediment"]["sets"] = {"short": {}, "long": {"duration_periods": 3}}
    name = _write_cfg(workdir, cfg, "long.yaml")
    r = _snakemake(workdir, "-n", "--configfile", name)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    done = _job_counts(r.stdout + r.stderr)
    assert done.get("fluid") == 1 and done.get("bed") == 1 and done.get("sediment") == 2, done
    res = workdir / "results" / "configs"
    dur = {s: yaml.safe_load((res / f"sediment/xie1-{s}.yaml").read_text())["fluid"]["duration"]
           for s in ("short", "long")}
    assert dur == {"short": pytest.approx(T), "long": pytest.approx(3 * T)}
    assert "simulation_periods" not in json.loads((res / "case/xie1.json").read_text())
    cfg["sediment"]["sets"] = {"short": {}, "also_short": {"duration_periods": 1}}
    r = _snakemake(workdir, "-n", "--configfile", _write_cfg(workdir, cfg, "same.yaml"))
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert json.loads((res / "case/xie1.json").read_text())["simulation_periods"] == 1


def test_a_set_that_extends_another_continues_its_finished_run(workdir):
    """`extends: a` runs set b as sediment_stage run --extend-from a's file: one fluid, one bed,
    two sediment jobs, and b's file continues a's (its provenance says so)."""
    import netCDF4
    cfg = json.loads(json.dumps(TINY))
    cfg["sediment"]["sets"] = {"a": {}, "b": {"fluid.duration": 0.04, "extends": "a"}}
    cfg["sediment"]["snapshots_per_period"] = 234     # T/234 = 0.005 s: a's 0.02 s end on one
    name = _write_cfg(workdir, cfg, "ext.yaml")
    r = _snakemake(workdir, "results/sediment/xie1/b.nc", "--configfile", name)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    done = _job_counts(r.stdout + r.stderr)
    assert done.get("fluid") == 1 and done.get("bed") == 1 and done.get("sediment") == 2, done
    assert "extending" in (workdir / "logs/sediment/xie1/b.log").read_text()
    with netCDF4.Dataset(workdir / "results/sediment/xie1/a.nc") as a, \
            netCDF4.Dataset(workdir / "results/sediment/xie1/b.nc") as b:
        n = a["time"].shape[0]
        assert b["time"].shape[0] > n
        assert np.array_equal(a["x"][:], b["x"][:n])
        assert json.loads(b.extended_from)["path"] == "results/sediment/xie1/a.nc"


def test_bad_extensions_are_refused(workdir):
    _bad(workdir, {"sediment.sets": {"a": {}, "b": {"extends": "zz"}}},
         r"sediment.sets.b.extends = 'zz' is not allowed: the name of another set")
    _bad(workdir, {"sediment.sets": {"a": {}, "b": {"fluid.duration": 0.04,
                                                    "contact.friction": 0.3, "extends": "a"}}},
         r"set 'b' differs from 'a' in contact.friction \(0.55 -> 0.3\)")
    _bad(workdir, {"sediment.sets": {"a": {}, "b": {"extends": "a"}}},
         r"set 'b' runs 0.02 s, not longer than 'a'")
    _bad(workdir, {"sediment.sets": {"a": {"extends": "b"}, "b": {"extends": "a"}}},
         r"extend each other in a loop")


def test_per_case_bed_thickness_gives_that_case_its_own_bed(workdir):
    """sediment.bed_thickness {case: m} sets bed.thickness for the cases it names (their own bed
    files), leaves the others' configs as they were, and yields to a set's own bed.thickness."""
    res = workdir / "results" / "configs" / "sediment"
    cfg = json.loads(json.dumps(TINY))
    cfg["cases"] = ["xie1", "xie2"]
    cfg["sediment"]["sets"] = {"base": {}, "own": {"bed.thickness": 0.012}}
    r = _snakemake(workdir, "-n", "--configfile", _write_cfg(workdir, cfg, "plain.yaml"))
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    before = {p.name: p.read_text() for p in res.glob("*.yaml")}
    cfg["sediment"]["bed_thickness"] = {"xie2": 0.016}
    r = _snakemake(workdir, "-n", "--configfile", _write_cfg(workdir, cfg, "deep.yaml"))
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    after = {p.name: p.read_text() for p in res.glob("*.yaml")}
    thick = {n: yaml.safe_load(t)["bed"]["thickness"] for n, t in after.items()}
    assert thick == {"xie1-base.yaml": 0.008, "xie1-own.yaml": 0.012, "xie2-base.yaml": 0.016,
                     "xie2-own.yaml": 0.012}
    assert {n: after[n] == before[n] for n in after} == {"xie1-base.yaml": True, "xie1-own.yaml": True,
                                                         "xie2-base.yaml": False, "xie2-own.yaml": True}
    # one more bed: xie2's deeper one (the x-extent is the same for both cases here)
    assert _job_counts(r.stdout + r.stderr).get("bed") == 3


def test_bad_per_case_bed_thickness_is_refused(workdir):
    _bad(workdir, {"sediment.bed_thickness": {"xie9": 0.05}},
         r"sediment.bed_thickness: unknown case.*xie9")
    _bad(workdir, {"sediment.bed_thickness": {"xie1": -0.05}}, r"bed_thickness")


def test_bad_scour_study_and_set_extent_are_refused(workdir):
    _bad(workdir, {"sediment.sets": {"a": {"bed_extent_wavelengths": -1}}},
         r"sediment.sets.a.bed_extent_wavelengths = -1 is not allowed")
    _bad(workdir, {"sediment.sets": {"a": {"duration_periods": "long"}}},
         r"sediment.sets.a.duration_periods = 'long' is not allowed: a number > 0 \(wave periods\)")
    _bad(workdir, {"scour_study": {"case": "xie1", "points": {"zz": ["k", "v"]}}},
         r"scour_study: set 'zz' is not a sediment set")


def test_height_gain_for_one_case_leaves_the_other_cases_fluid_configs_as_they_were(workdir):
    """config/height_calibration.yaml gives xie3 and xie4 a paddle height gain: their fluid
    configs carry it as a number, and xie1/xie2's stay byte-identical (no fluid rerun)."""
    fluid_cfgs = workdir / "results" / "configs" / "fluid"
    r = _snakemake(workdir, "-n", "--configfile", "config/paper.yaml")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    before = {p.name: p.read_text() for p in fluid_cfgs.glob("*.yaml")}
    r = _snakemake(workdir, "-n", "--configfile", "config/paper.yaml",
                   "config/height_calibration.yaml")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    after = {p.name: p.read_text() for p in fluid_cfgs.glob("*.yaml")}
    assert after["xie1.yaml"] == before["xie1.yaml"] and after["xie2.yaml"] == before["xie2.yaml"]
    gains = {c: yaml.safe_load(after[f"{c}.yaml"])["flume"]["wavemaker"]["height_gain"]
             for c in ("xie3", "xie4")}
    assert gains == {"xie3": 1.076, "xie4": 1.121}
    assert "height_gain" not in before["xie3.yaml"]


def test_bad_height_gain_is_refused(workdir):
    _bad(workdir, {"fluid.source": "wcsph",
                   "fluid.wcsph": {"wavemaker": {"height_gain": {"xie9": 1.1}}}},
         r"height_gain: unknown case.*xie9")
    _bad(workdir, {"fluid.source": "wcsph",
                   "fluid.wcsph": {"wavemaker": {"height_gain": {"xie1": 5}}}},
         r"flume.wavemaker.height_gain = 5")


def _common_helpers():
    ns = {}
    exec(compile((ROOT / "rules/common.smk").read_text(), "rules/common.smk", "exec"), ns)
    return ns


def test_fluid_rule_hash_covers_the_solver_it_runs_and_not_the_other_tools():
    """The fluid rule's source hash is over the modules the flume (or analytic source) imports, lazy
    imports included: the SPH loops, the wavemaker, the field writer; not the post-processing tools
    beside them (field_swap) nor the CLI's dispatch table, so adding a tool keeps cached flume files."""
    closure = _common_helpers()["module_closure"](("fluid_stage.flume", "fluid_stage.analytic"),
                                                  ("fluid_stage", "field_contract"))
    for needed in ("fluid_stage", "fluid_stage.sph_loops", "fluid_stage.wavemaker", "fluid_stage.kernels",
                   "fluid_stage.field_output", "fluid_stage.simulation", "field_contract"):
        assert needed in closure, (needed, sorted(closure))
    for other in ("fluid_stage.field_swap", "fluid_stage.cli", "fluid_stage.streaming_closure"):
        assert other not in closure, (other, sorted(closure))


def test_module_source_hash_changes_with_an_imported_file_only(tmp_path, monkeypatch):
    """On a package made here: a.py imports b lazily (inside a function) and c.py's helper through
    `from . import`; d.py is imported by nothing. Editing b or the package __init__ changes a's hash,
    editing d does not; a root that does not exist is refused by name."""
    pkg = tmp_path / "hashpkg_t"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("X = 1\n")
    (pkg / "a.py").write_text("from . import c\n\ndef f():\n    from .b import g\n    return g()\n")
    (pkg / "b.py").write_text("def g():\n    return 1\n")
    (pkg / "c.py").write_text("Y = 2\n")
    (pkg / "d.py").write_text("Z = 3\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    ns = _common_helpers()
    roots, pkgs = ("hashpkg_t.a",), ("hashpkg_t",)
    assert sorted(ns["module_closure"](roots, pkgs)) == ["hashpkg_t", "hashpkg_t.a", "hashpkg_t.b",
                                                         "hashpkg_t.c"]
    h0 = ns["module_source_hash"](roots, pkgs)
    (pkg / "d.py").write_text("Z = 4\n")
    assert ns["module_source_hash"](roots, pkgs) == h0
    (pkg / "b.py").write_text("def g():\n    return 2\n")
    h1 = ns["module_source_hash"](roots, pkgs)
    assert h1 != h0
    (pkg / "__init__.py").write_text("X = 2\n")
    assert ns["module_source_hash"](roots, pkgs) != h1
    with pytest.raises(ns["ConfigError"], match="hashpkg_t.nope"):
        ns["module_closure"](("hashpkg_t.nope",), pkgs)


def test_a_yaml11_exponent_text_gets_a_hint(workdir):
    # Snakemake's PyYAML reads `dt: 1e-5` as the text '1e-5': the refusal says how to write it
    _bad(workdir, {"sediment.config": {"grain": {"diameter": 0.004}, "contact": {"dt": "2e-5"}}},
         r"contact.dt = '2e-5'.*write it with a decimal point, 2.0e-5")
    _bad(workdir, {"demo_dambreak": "1e-2"}, r"demo_dambreak: .*decimal point")


def test_flux_sections_off_the_bed_are_refused_at_parse_time(workdir):
    # config/config.yaml's sections at L/8 and L/4 lie off a 5 cm bed: their flux would be zero
    _bad(workdir, {"sediment.sections_wavelengths": [0.125, 0.25]},
         r"flux sections \[0.21397, 0.42795\] m lie off the bed \[0.0, 0.05\] m")
