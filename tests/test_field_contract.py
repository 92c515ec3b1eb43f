"""The fluid-field file contract (DESIGN §4): writer is atomic, checker catches defects."""
import os

import numpy as np
import pytest

from field_contract import FieldFileError, FieldWriter, check_case_matches, check_field_file


def _attrs(**over):
    a = dict(wave_T=1.17, wave_H=0.05, wave_h=0.3, wave_L=1.7118, wave_k=3.6706, dp=0.01,
             h_sph=0.0141, c0=17.2, solver_options={"kernel": "none"}, paddle_x=3.5,
             spinup_periods=0, converged_t0=0.0, converged_t1=1.17, source="analytic",
             case="test", software_version="0", git_commit="x", config_json="{}",
             created="now")
    a.update(over)
    return a


def _write(path, nt=5, bad=None, **over):
    x = np.linspace(0, 1, 11)
    z = np.linspace(0, 0.3, 7)
    with FieldWriter(path, x, z, [0.0, 0.5], _attrs(**over)) as fw:
        for i in range(nt):
            u = np.full((7, 11), 0.1 * i)
            if bad == "nan" and i == nt - 1:
                u[0, 0] = np.nan
            fw.append(i * 0.02, u, -u, np.ones((7, 11)), [0.01, -0.01])
        fw.write_cycle(np.arange(4) / 4, np.zeros((4, 7, 11)), np.zeros((4, 7, 11)))


def test_roundtrip_and_summary(tmp_path):
    p = tmp_path / "f.nc"
    _write(p)
    s = check_field_file(p, require_cycle=True)
    assert s["n_frames"] == 5 and s["nx"] == 11 and s["nz"] == 7 and s["has_cycle"]
    assert s["dt_frame"] == pytest.approx(0.02)
    assert not (tmp_path / "f.nc.part").exists()


def test_exception_leaves_nothing(tmp_path):
    p = tmp_path / "f.nc"
    with pytest.raises(RuntimeError):
        with FieldWriter(p, np.arange(3.0), np.arange(3.0), [], _attrs()) as fw:
            fw.append(0.0, np.zeros((3, 3)), np.zeros((3, 3)), np.ones((3, 3)))
            raise RuntimeError("killed")
    assert not p.exists() and not (tmp_path / "f.nc.part").exists()


def test_checker_rejects_nan_and_foreign_case(tmp_path):
    p = tmp_path / "nan.nc"
    _write(p, bad="nan")
    with pytest.raises(FieldFileError, match="non-finite"):
        check_field_file(p)
    q = tmp_path / "ok.nc"
    _write(q)
    with pytest.raises(FieldFileError, match="different case"):
        check_case_matches(check_field_file(q), {"T": 1.32, "H": 0.075, "h": 0.3})
    with pytest.raises(FieldFileError, match="does not exist"):
        check_field_file(tmp_path / "missing.nc")


def test_checker_rejects_coarse_frames(tmp_path):
    p = tmp_path / "coarse.nc"
    x = np.linspace(0, 1, 3)
    with FieldWriter(p, x, x, [], _attrs()) as fw:
        for i in range(3):
            fw.append(i * 0.5, np.zeros((3, 3)), np.zeros((3, 3)), np.ones((3, 3)))
    with pytest.raises(FieldFileError, match="coarser than T/10"):
        check_field_file(p)


def test_provenance_records_the_environment_and_downstream_records_carry_it(tmp_path):
    """Same code and config on another CPU or numba build can give other bits (fastmath
    reassociation on a chaotic flow): every file records what compiled it, and a downstream
    file's record of its inputs carries that too."""
    import json
    import llvmlite.binding as llvm
    import numba
    from field_contract import provenance_attrs, read_provenance
    a = provenance_attrs("test", {"k": 1})
    env = json.loads(a["environment_json"])
    assert env["numba"] == numba.__version__ and env["numpy"] == np.__version__
    assert env["host_cpu"] == llvm.get_host_cpu_name() and env["python"].count(".") == 2
    p = tmp_path / "f.nc"
    _write(p, **{k: v for k, v in a.items() if k != "Conventions"})
    rec = read_provenance(p)
    assert json.loads(rec["environment_json"]) == env and rec["stage"] == "test"


def test_provenance_records_the_compile_target_and_a_pin(tmp_path):
    """What decides the bits is the target numba compiles for: the host's CPU unless
    NUMBA_CPU_NAME / NUMBA_CPU_FEATURES name one (the workflow's codegen_cpu sets both)."""
    import json
    import subprocess
    import sys
    code = ("import json; from field_contract import environment; "
            "e = environment(); print(json.dumps({k: e[k] for k in e if k.startswith('codegen')}))")
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CPU")}
    host = json.loads(subprocess.run([sys.executable, "-c", code], env=env, check=True,
                                     capture_output=True, text=True).stdout)
    import llvmlite.binding as llvm
    assert host["codegen_cpu"] == llvm.get_host_cpu_name() and not host["codegen_pinned"]
    assert host["codegen_features"] and all(f.startswith("+") for f in host["codegen_features"].split(","))
    env.update(NUMBA_CPU_NAME="x86-64-v3", NUMBA_CPU_FEATURES="")
    pinned = json.loads(subprocess.run([sys.executable, "-c", code], env=env, check=True,
                                       capture_output=True, text=True).stdout)
    assert pinned == {"codegen_cpu": "x86-64-v3", "codegen_features": "", "codegen_pinned": True}


@pytest.mark.parametrize("dispatch, level, off", [
    # numpy 2.x names its targets by level; numpy 1.x by extension (the AVX-512 groups past the
    # v4 baseline, e.g. AVX512_ICL, count as above every level)
    (["X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR"], "x86-64-v3", ["X86_V4", "AVX512_ICL", "AVX512_SPR"]),
    (["X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR"], "x86-64-v2", ["X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR"]),
    (["X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR"], "x86-64-v4", ["AVX512_ICL", "AVX512_SPR"]),
    (["SSE41", "AVX2", "FMA3", "AVX512F", "AVX512_SKX"], "x86-64-v3", ["AVX512F", "AVX512_SKX"]),
])
def test_a_pinned_level_switches_off_numpy_dispatch_above_it(monkeypatch, dispatch, level, off):
    import field_contract
    monkeypatch.setattr(field_contract, "_numpy_simd", lambda: (dispatch, {}))
    assert field_contract.numpy_dispatch_above(level) == off


def test_codegen_pin_env_refuses_what_the_host_cannot_run():
    from field_contract import CODEGEN_LEVELS, codegen_pin_env
    avx2 = "+" + ",+".join(CODEGEN_LEVELS["x86-64-v3"]) + ",-avx512f,-avx512bw"
    assert codegen_pin_env(None) == {}
    env = codegen_pin_env("x86-64-v3", avx2, "x86_64")
    assert (env["NUMBA_CPU_NAME"], env["NUMBA_CPU_FEATURES"]) == ("x86-64-v3", "")
    # numpy's dispatch above the level is switched off: its AVX-512 kernels round otherwise
    from field_contract import numpy_dispatch_above
    assert env["NPY_DISABLE_CPU_FEATURES"].split() == numpy_dispatch_above("x86-64-v3")
    with pytest.raises(ValueError, match=r"config key codegen_cpu: 'x86-64-v4' needs CPU features "
                                         r"this host lacks \(avx512f, avx512bw, avx512cd, "
                                         r"avx512dq, avx512vl\); allowed on this host: "
                                         r"x86-64-v2, x86-64-v3 or null"):
        codegen_pin_env("x86-64-v4", avx2, "x86_64")
    with pytest.raises(ValueError, match=r"'znver4' is not a pinnable target; allowed: "
                                         r"x86-64-v2, x86-64-v3, x86-64-v4 or null"):
        codegen_pin_env("znver4", avx2, "x86_64")
    with pytest.raises(ValueError, match=r"'x86-64-v3' is an x86-64 level and this host is aarch64"):
        codegen_pin_env("x86-64-v3", avx2, "aarch64")


@pytest.mark.parametrize("name, units, match", [
    ("u", None, r"variable u has no units attribute; allowed: units = 'm s-1'"),
    ("fluid_fraction", None, r"variable fluid_fraction has no units attribute"),
    ("x", None, r"coordinate x has no units attribute; allowed: units = 'm'"),
    ("x", "km", r"coordinate x has units 'km'; allowed: 'm'"),
    ("z", "cm", r"coordinate z has units 'cm'; allowed: 'm'"),
    ("time", "seconds since 2000-01-01", r"coordinate time has units 'seconds since 2000-01-01'; "
                                         r"allowed: 's'"),
    ("w", "m/s", r"variable w has units 'm/s'; allowed: 'm s-1'"),
    ("u_cycle", "cm s-1", r"variable u_cycle has units 'cm s-1'; allowed: 'm s-1'"),
    ("w_cycle", None, r"variable w_cycle has no units attribute"),
])
def test_checker_requires_the_contract_units(tmp_path, name, units, match):
    """A variable without units was an AttributeError in every consumer, and the coordinates'
    units were only required to exist: each is one FieldFileError naming the file and variable."""
    import netCDF4
    p = tmp_path / "f.nc"
    _write(p)
    check_field_file(p, require_cycle=True)      # the writer's spellings pass
    with netCDF4.Dataset(p, "a") as ds:
        if units is None:
            ds[name].delncattr("units")
        else:
            ds[name].units = units
    with pytest.raises(FieldFileError, match=rf"fluid field file {p}: {match}"):
        check_field_file(p)
    assert sorted(f.name for f in tmp_path.iterdir()) == ["f.nc"]


def test_compare_finds_the_first_record_that_differs(tmp_path, capsys):
    """`python -m field_contract.compare`: same bits -> 0; one value changed in record 2 -> 1,
    naming record 2 and the size of the change; a variable missing -> 2 (cannot compare)."""
    import json
    import shutil
    import netCDF4
    from field_contract.compare import main
    a = tmp_path / "a.nc"
    with netCDF4.Dataset(a, "w") as ds:
        ds.createDimension("time", 4)
        ds.createDimension("particle", 3)
        t = ds.createVariable("time", "f8", ("time",))
        t[:] = np.arange(4.0)
        x = ds.createVariable("x", "f4", ("time", "particle"))
        x[:] = np.arange(12, dtype="f4").reshape(4, 3)
        x[0, 0] = np.nan                                  # NaN at the same place is the same bits
        ds.created = "2026-12-25T00:00:00+00:00"
    b = tmp_path / "b.nc"
    shutil.copyfile(a, b)
    with netCDF4.Dataset(b, "a") as ds:
        ds.created = "2026-12-26T00:00:00+00:00"          # attributes are not compared
    assert main([str(a), str(b)]) == 0
    with netCDF4.Dataset(b, "a") as ds:
        ds["x"][2, 1] = ds["x"][2, 1] + 0.5
    assert main([str(a), str(b), "--json", str(tmp_path / "c.json")]) == 1
    assert "x                      differs from record 2 of 4: max |diff| 0.5 there, 0 at the last" \
        in capsys.readouterr().out
    rec = json.loads((tmp_path / "c.json").read_text())["variables"]
    assert rec["time"]["identical"] and rec["x"]["first_differing_index"] == 2
    with netCDF4.Dataset(b, "a") as ds:
        ds.createVariable("extra", "f4", ("time",))
    assert main([str(a), str(b)]) == 2
    assert main([str(a), str(tmp_path / "none.nc")]) == 2
