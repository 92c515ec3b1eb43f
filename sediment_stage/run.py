"""Orchestration: the ``bed`` and ``run`` commands (time loop, I/O, progress, checkpoints).

The time loop returns to Python only at fluid-frame boundaries, diagnostics/snapshot times and
for progress: all DEM substeps between two fluid frames run in one compiled ``advance`` call.
Checkpoints (``<out>.checkpoint.npz``, written atomically next to ``<out>.part``) hold the full
state (positions, both velocity buffers, Verlet table with the tangential springs, bed surface,
diagnostics accumulators, step counter), two hashes (of the run's configuration and of its inputs'
provenance: the fluid and bed files) and the compile target (the CPU name and features numba
compiled for). ``--resume`` continues from it and gives the result of an uninterrupted run; a
checkpoint whose hashes or target differ is refused. ``--resume-auto`` (what the
workflow's sediment rule passes, so a killed 60 T job restarts from its last checkpoint) resumes
from a matching checkpoint and otherwise discards the stale one with a warning saying why and
starts from the beginning.

A finished run keeps its final state in ``<out>.restart.npz`` (``output.restart``, on by default; the
checkpoint format plus the configuration without ``fluid.duration``), so it can be **extended**:
``run --extend-from old.nc`` with the same configuration but a longer ``fluid.duration`` copies
``old.nc`` and continues it from its last step, like a LIGGGHTS ``read_restart`` or a DualSPHysics
restart from the last part. The result equals an uninterrupted run of the longer duration (tested);
anything that would break that (another configuration or input files, the freeze shortcut) is
refused before any compute. A run whose duration ends between snapshots wrote its final state as an
extra snapshot; the extension overwrites it with its next regular one.
"""
from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import shutil
import time
from pathlib import Path

import numpy as np

from field_contract import codegen_target, read_provenance

from . import bed as bedmod
from . import config as cfgmod
from ._jit import set_threads
from .config import ConfigError
from .engine import FluidParams
from .forcing import FluidSource
from .io import SedimentWriter, check_output_path, read_bed, write_bed
from .similarity import bed_clock_factor, effective_parameters

log = logging.getLogger("sediment_stage")


def prepare_bed(cfg, out, threads=1):
    out = Path(out)
    check_output_path(out)                 # before the settling, not at its rename
    set_threads(threads)
    s, info = bedmod.settle(cfg, threads=threads,
                            progress_interval=cfg["output"]["progress_interval"])
    g, b = cfg["grain"], cfg["bed"]
    attrs = dict(grain_diameter=g["diameter"], grain_density=g["density"], grain_shape=g["shape"],
                 bed_x0=b["x0"], bed_x1=b["x1"], bed_thickness=b["thickness"],
                 bed_surface_z=0.0, packing_fraction=info["packing_fraction"],
                 free_thickness=info["free_thickness"], seed=b["seed"], n_free=info["n_free"], n_fixed=info["n_fixed"],
                 kinetic_energy_per_grain=info["kinetic_energy_per_grain"],
                 z_bottom=info["z_bottom"], far_end=b["far_end"],
                 settle_time=info["settle_time"])
    write_bed(out, s.x, s.z, s.diameter, 1 - s.free, attrs,
              cfgmod.section(cfg, "grain", "contact", "bed", "health"))
    log.info("bed: %d free + %d fixed grains, packing %.3f, KE/grain %.3g J, written %s",
             info["n_free"], info["n_fixed"], info["packing_fraction"],
             info["kinetic_energy_per_grain"], out)
    return info


def _config_json(cfg):
    """The canonical JSON of a validated configuration (what its hash and checkpoints record)."""
    return json.dumps(cfgmod.canonical(cfg), sort_keys=True)


def _config_hash(cfg):
    return hashlib.sha256(_config_json(cfg).encode()).hexdigest()[:16]


def build_run_system(cfg, bedd, threads=1):
    g, fl, o = cfg["grain"], cfg["fluid"], cfg["output"]
    a = bedd["attrs"]
    eff = effective_parameters(fl["shields_scaling"], g["diameter"], fl["lab_grain_diameter"],
                               fl["gravity"], fl["nu"])
    fluid = FluidParams(on=True, submerged=True, rho_f=fl["rho"], nu=eff.nu,
                        c_lift=fl["c_lift"], c_added_mass=fl["c_added_mass"],
                        lift_model=fl["lift_model"], drag_law=fl["drag_law"],
                        velocity_scale=eff.velocity_scale, exposure=fl["exposure"],
                        hindrance_length=fl["hindrance_length"],
                        sample_height=fl["sample_height"], z_ref=float(a["bed_surface_z"]),
                        suspension_height=o["suspension_height"],
                        update_interval=fl["update_interval"],
                        solid_fraction_max=fl["solid_fraction_max"],
                        dispersion=fl["turbulent_dispersion"]["model"],
                        dispersion_sigma_w=fl["turbulent_dispersion"]["sigma_w_over_ustar"],
                        dispersion_roughness=fl["turbulent_dispersion"]["roughness"],
                        dispersion_seed=fl["turbulent_dispersion"]["seed"])
    run_cfg = dict(cfg)
    run_cfg["bed"] = dict(cfg["bed"], x0=float(a["bed_x0"]), x1=float(a["bed_x1"]),
                          far_end=str(a["far_end"]))
    s = bedmod.make_system(run_cfg, bedd["x"], bedd["z"], bedd["fixed"], float(a["z_bottom"]),
                           threads=threads, fluid=fluid, sections=o["sections"],
                           gravity=eff.gravity)
    return s, eff


def run(cfg, fluid_path, bed_path, out, threads=1, resume=False, extend_from=None):
    """Run the DEM forced by ``fluid_path`` from the bed ``bed_path``, writing ``out``.

    ``resume``: False (start from the beginning), True (continue from ``<out>.checkpoint.npz``;
    a checkpoint of another configuration or other inputs is an error) or ``"auto"`` (continue
    from a matching checkpoint, otherwise discard it with a warning and start over).
    ``extend_from``: a finished run (with its ``.restart.npz``) of this configuration with a
    shorter ``fluid.duration``, on the same fluid and bed files: ``out`` starts as a copy of it
    and continues from its last step (a matching checkpoint of ``out`` is resumed first).
    """
    if resume not in (False, True, "auto"):
        raise ConfigError(f"resume = {resume!r}; allowed: False, True, 'auto'")
    out = Path(out)
    g, fl, o = cfg["grain"], cfg["fluid"], cfg["output"]
    # --- all input checks before any compute or write
    check_output_path(out, {"--fluid": fluid_path, "--bed": bed_path})
    bedd = read_bed(bed_path, grain_diameter=g["diameter"])
    a = bedd["attrs"]
    off = [s for s in o["sections"] if not float(a["bed_x0"]) <= s <= float(a["bed_x1"])]
    if off:
        # a flux section off the bed would record zero flux for the whole run
        raise ConfigError(f"config key output.sections = {o['sections']}: {off} lie off the bed; "
                          f"allowed: x within the bed file's [{float(a['bed_x0']):.6g}, "
                          f"{float(a['bed_x1']):.6g}] m")
    src = FluidSource(fluid_path, cfg, float(a["bed_x0"]), float(a["bed_x1"]), g["diameter"])
    t_begin = src.t_begin(fl["t_start"])
    dt = cfg["contact"]["dt"]
    # diagnostics every diag_every steps; snapshots and the duration rounded to whole
    # diagnostic intervals (so a snapshot/checkpoint always falls on a diagnostics boundary)
    diag_every = max(1, int(round(o["diag_interval"] / dt)))
    snap_every = diag_every * max(1, int(round(o["snapshot_interval"] / (diag_every * dt))))
    n_total = diag_every * max(1, int(round(fl["duration"] / (diag_every * dt))))
    fz = cfg["freeze"]
    freeze_every = diag_every * max(1, int(round(fz["interval"] / (diag_every * dt))))
    src.check_time(t_begin, t_begin + n_total * dt)
    threads = set_threads(threads)
    s, eff = build_run_system(cfg, bedd, threads)
    s.t_start = t_begin
    ckpt = out.with_name(out.name + ".checkpoint.npz")
    chash = _config_hash(cfg)
    ihash = _inputs_hash(fluid_path, bed_path)
    base = None
    if extend_from is not None:
        base = _extension_base(Path(extend_from), out, cfg, ihash, n_total, snap_every,
                               fluid_path, bed_path)
    sm = src.summary
    attrs = {k: sm[k] for k in ("wave_T", "wave_H", "wave_h", "wave_L", "wave_k")}
    attrs.update(case=str(sm["case"]), grain_diameter=g["diameter"], grain_density=g["density"],
                 lab_grain_diameter=fl["lab_grain_diameter"] if fl["shields_scaling"] != "off"
                 else 0.0, shields_scaling=fl["shields_scaling"], exposure_model=fl["exposure"],
                 bed_x0=float(a["bed_x0"]), bed_x1=float(a["bed_x1"]),
                 bed_surface_z=float(a["bed_surface_z"]),
                 packing_fraction=float(a["packing_fraction"]), dt_dem=dt,
                 snapshot_interval=snap_every * dt, diag_interval=diag_every * dt,
                 fluid_source=fl["source"], velocity_scale=eff.velocity_scale,
                 gravity_model=eff.gravity, nu_model=eff.nu, threads=threads,
                 bed_clock_factor=bed_clock_factor(fl["shields_scaling"], g["diameter"],
                                                   fl["lab_grain_diameter"], fl["gravity"], fl["nu"]),
                 turbulent_dispersion=fl["turbulent_dispersion"]["model"],
                 turbulent_dispersion_params=json.dumps(fl["turbulent_dispersion"], sort_keys=True),
                 freeze=int(fz["enabled"]), freeze_depth=fz["depth"],
                 freeze_thaw_depth=fz["thaw_depth"], freeze_speed=fz["speed"])
    attrs.update(cfgmod_provenance(cfg, fluid_path, bed_path))
    k_snap = k_diag = 0
    resumed = False
    part = out.with_name(out.name + ".part")
    st = None
    if resume and ckpt.exists() and part.exists():
        st = dict(np.load(ckpt, allow_pickle=False))
        stale = _checkpoint_mismatch(st, chash, ihash, cfg, part, fluid_path, bed_path)
        if stale and resume == "auto":
            log.warning("resume: discarding checkpoint %s (made with %s); starting from the "
                        "beginning", ckpt, stale)
            ckpt.unlink()
            part.unlink()
            st = None
        elif stale:
            raise ConfigError(f"--resume: checkpoint {ckpt} was made with {stale}; remove it "
                              f"and {part.name} to start over, or rerun with --resume-auto")
    extended = st is None and base is not None      # a matching checkpoint of out goes first
    if extended:
        st = base[1]
        shutil.copyfile(base[0], part)
    if st is not None:
        s.load_state(st)
        k_snap, k_diag = int(st["k_snap"]), int(st["k_diag"])
        if extended and s.step % snap_every:
            # the old run ended between snapshots and wrote its final state as an extra one,
            # which a longer uninterrupted run has not: the next snapshot overwrites it
            k_snap -= 1
        resumed = True
        what = (f"extending {base[0]} to step {n_total}: continuing from its final state"
                if extended else f"resumed from {ckpt}")
        log.info("%s at step %d (t = %.6g s)", what, s.step, s.time)
    elif resume is True:
        log.warning("--resume: no checkpoint %s; starting from the beginning", ckpt)
    if st is None and ckpt.exists():
        # a fresh start: an older checkpoint must not survive next to the new .part (an
        # interrupted fresh start would keep both, and a later resume join them)
        log.warning("starting from the beginning: removing the earlier checkpoint %s", ckpt)
        ckpt.unlink()
    writer = SedimentWriter(out, s.n, s.diameter, 1 - s.free, o["sections"], attrs,
                            resume=resumed)
    if extended:
        # the copy carries the old run's provenance: record this run's, and what it extends
        writer.set_attrs(dict(attrs, extended_from=json.dumps(
            {"path": str(base[0]), "created": str(st["created"]), "step": int(s.step),
             "time": float(s.time)})))
    bed_length = float(a["bed_x1"]) - float(a["bed_x0"])
    ok = False
    try:
        if not resumed:
            writer.snapshot(k_snap, s.time, s)
            k_snap += 1
        wall0 = time.time()
        last_log = last_ckpt = wall0
        last_maxov = 0.0
        step0 = s.step
        while s.step < n_total:
            nxt = min((s.step // snap_every + 1) * snap_every,
                      (s.step // diag_every + 1) * diag_every, n_total)
            frames = src.bracket(s.time)
            to_frame = max(1, int(math.ceil((frames[5] - s.time) / dt - 1e-6)))
            s.advance(min(nxt - s.step, to_frame), frames)
            if fz["enabled"] and s.step % freeze_every == 0 and s.step < n_total:
                s.update_frozen(fz["depth"], fz["thaw_depth"], fz["speed"])
            if s.step % diag_every == 0 or s.step == n_total:
                # the progress line reports the last completed interval (reset just below)
                last_maxov = float(np.max(s.maxov)) if s.n else 0.0
                writer.diagnostics(k_diag, s.time, s, bed_length)
                k_diag += 1
                s.reset_diagnostics()
            if s.step % snap_every == 0 or s.step == n_total:
                writer.snapshot(k_snap, s.time, s)
                k_snap += 1
                now = time.time()
                if now - last_ckpt >= o["checkpoint_interval"] and s.step < n_total:
                    writer.sync()
                    _write_checkpoint(ckpt, s, k_snap, k_diag, chash, ihash, cfg,
                                      part_created=str(writer.ds.getncattr("created")))
                    last_ckpt = now
            now = time.time()
            if now - last_log >= o["progress_interval"]:
                last_log = now
                rate = (s.step - step0) / max(now - wall0, 1e-9)
                eta = (n_total - s.step) / max(rate, 1e-9)
                log.info("step %d, t %.5g/%.5g s, dt %.3g s, wall %.1f s, ETA %.1f s, max overlap "
                         "%.3g D, KE %.3g J, frozen %d/%d", s.step, s.time,
                         t_begin + n_total * dt, dt, now - wall0, eta,
                         max(last_maxov, float(np.max(s.maxov))) / g["diameter"],
                         s.kinetic_energy(),
                         int(s.frozen.sum()), int(s.free0.sum()))
        ok = True
    finally:
        src.close()
        if ok:
            # the run's cost in solver terms, from t = 0 (a resumed or extended run counts what it
            # continues): a DEM user's first question about a slow run is how often the list rebuilt
            writer.set_attrs({"n_steps": int(s.step), "n_verlet_rebuilds": int(s.n_rebuilds),
                              "steps_per_verlet_rebuild": float(s.step / max(s.n_rebuilds, 1))})
            created = str(writer.ds.getncattr("created"))
            writer.close()                       # renames the .part onto out
            # only now the final state, for --extend-from (a restart beside a failed rename would
            # belong to no file); tied to this output by its creation stamp
            restart = out.with_name(out.name + ".restart.npz")
            if o["restart"]:
                _write_checkpoint(restart, s, k_snap, k_diag, chash, ihash, cfg,
                                  sans_duration=config_sans_duration(cfg), created=created,
                                  snap_every=snap_every, freeze=int(fz["enabled"]))
            elif restart.exists():
                restart.unlink()                 # a previous run's: it would not match this one
            if ckpt.exists():
                ckpt.unlink()
        else:
            # keep the partial file only when a checkpoint exists to resume from
            writer.abort(keep=ckpt.exists())
    log.info("run: %d steps, %d rebuilds, written %s", s.step, s.n_rebuilds, out)
    return s


def cfgmod_provenance(cfg, fluid_path, bed_path):
    from field_contract import provenance_attrs
    return provenance_attrs(
        "sediment_stage.run", cfgmod.section(cfg, "grain", "contact", "fluid", "output", "health",
                                             "freeze"),
        inputs={"fluid": read_provenance(fluid_path), "bed": read_provenance(bed_path)})


def _provenance_sans_path(path):
    """An input file's provenance record without its path (a moved or renamed file is the same input)."""
    return {k: v for k, v in read_provenance(path).items() if k != "path"}


def _inputs_hash(fluid_path, bed_path):
    """Hash of the input files' provenance (stage, config, commit, creation time; not the path):
    a checkpoint is only resumed against the very fluid and bed files it was made from."""
    prov = [_provenance_sans_path(p) for p in (fluid_path, bed_path)]
    return hashlib.sha256(json.dumps(prov, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _codegen_json():
    """The compile target of this process's solver code (``field_contract.codegen_target``: CPU
    name and enabled features, not whether it was pinned). A checkpoint continues bit for bit
    only under the same target: another one fuses (FMA) or vectorises the fastmath arithmetic
    otherwise, and the grain contacts amplify a last-bit difference to a new trajectory within
    one snapshot interval
    (docs/results.md § Which bits decide a test-1 record)."""
    t = codegen_target()
    return json.dumps({"cpu": t["codegen_cpu"], "features": t["codegen_features"]}, sort_keys=True)


def _codegen_difference(recorded):
    """'' when the recorded target (JSON from :func:`_codegen_json`) is this process's, else a
    phrase naming both CPU names (and that the features differ, when the names agree)."""
    mine = json.loads(_codegen_json())
    theirs = json.loads(str(recorded))
    if theirs == mine:
        return ""
    what = f"{theirs['cpu']} -> {mine['cpu']}"
    if theirs["cpu"] == mine["cpu"]:
        what += ", other CPU features"
    return f"another compile target ({what})"


def _checkpoint_mismatch(st, chash, ihash, cfg, part, fluid_path, bed_path):
    """Why a checkpoint cannot be resumed (a phrase naming what differs), or '' when it can.

    The configuration keys come from the canonical configuration the checkpoint records, the
    inputs from the provenance the ``.part`` file next to it records (a checkpoint written before
    either was recorded gets the bare phrase)."""
    if str(st["config_hash"]) != chash:
        if "config_json" not in st:
            return "another configuration"
        diff = changed_keys(json.loads(str(st["config_json"])), json.loads(_config_json(cfg)))
        return "another configuration" + (f": {', '.join(diff)}" if diff else "")
    if "inputs_hash" not in st:
        return "inputs it does not record (an older checkpoint)"
    if str(st["inputs_hash"]) != ihash:
        return "other fluid or bed files" + _inputs_difference(part, fluid_path, bed_path)
    if "codegen" not in st:
        return "a compile target it does not record (an older checkpoint)"
    other_target = _codegen_difference(st["codegen"])
    if other_target:
        return other_target
    import netCDF4
    with netCDF4.Dataset(part) as ds:
        created = str(ds.getncattr("created")) if "created" in ds.ncattrs() else None
        n_written = len(ds.dimensions["time"]) if "time" in ds.dimensions else 0
    if "part_created" in st and str(st["part_created"]) != created:
        # a later start of the same run wrote a new .part beside an older checkpoint
        return (f"another partial output ({part.name} created {created}, the checkpoint's "
                f"{st['part_created']})")
    if n_written < int(st["k_snap"]):
        return f"more snapshots ({int(st['k_snap'])}) than {part.name} holds ({n_written})"
    return ""


def _write_checkpoint(path, s, k_snap, k_diag, chash, ihash, cfg, **extra):
    st = s.state_dict()
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, k_snap=k_snap, k_diag=k_diag, config_hash=chash, inputs_hash=ihash,
             config_json=_config_json(cfg), codegen=_codegen_json(), **extra,
             **st)
    os.replace(tmp, path)


def config_sans_duration(cfg):
    """The configuration an extension must share with the run it extends (canonical JSON): all
    but fluid.duration and the output keys that do not change results (wall-clock intervals of
    checkpoints and progress lines, whether a restart is kept)."""
    c = cfgmod.canonical(cfg)
    c["fluid"].pop("duration", None)
    for k in ("checkpoint_interval", "progress_interval", "restart"):
        c.get("output", {}).pop(k, None)
    return json.dumps(c, sort_keys=True)


def changed_keys(a, b, prefix=""):
    """Dotted keys whose values differ between two nested dicts (for the refusal message)."""
    out = []
    for k in sorted(set(a) | set(b)):
        va, vb = a.get(k), b.get(k)
        if isinstance(va, dict) and isinstance(vb, dict):
            out += changed_keys(va, vb, f"{prefix}{k}.")
        elif va != vb:
            out.append(f"{prefix}{k} ({va!r} -> {vb!r})")
    return out


def _inputs_difference(old, fluid_path, bed_path):
    """Which input's provenance differs between the run ``old`` and this one, and in which keys:
    '' when ``old`` has no record to compare, else ': fluid differs in created (A -> B), ...'.

    A key in only one record is named as such: a file made by a version that did not record a
    post-processing step's ``<step>_provenance`` cannot be proven to have used that step's output,
    and is refused like any other input (start such a run over instead of extending it)."""
    import netCDF4
    with netCDF4.Dataset(old) as ds:
        if "inputs_provenance" not in ds.ncattrs():
            return ""
        recorded = json.loads(str(ds.getncattr("inputs_provenance")))
    parts = []
    for name, path in (("fluid", fluid_path), ("bed", bed_path)):
        was = {k: v for k, v in recorded.get(name, {}).items() if k != "path"}
        now = _provenance_sans_path(path)
        keys = []
        for k in sorted(set(was) | set(now)):
            if k not in was:
                keys.append(f"{k} (not in the record of {old.name})")
            elif k not in now:
                keys.append(f"{k} (not in {Path(path).name})")
            elif str(was[k]) != str(now[k]):
                a, b = str(was[k]), str(now[k])
                keys.append(f"{k} ({a} -> {b})" if len(a) + len(b) < 80 else k)
        if keys:
            parts.append(f"{name} differs in {', '.join(keys)}")
    return (": " + "; ".join(parts)) if parts else ""


def _extension_base(old, out, cfg, ihash, n_total, snap_every, fluid_path, bed_path):
    """Check that ``old`` can be extended to ``n_total`` steps by this run; return (old, state).

    Every refusal is a ConfigError naming what differs, raised before any compute or write."""
    import netCDF4
    if old.resolve() == out.resolve():
        raise ConfigError(f"--extend-from {old}: must be another file than --out")
    restart = old.with_name(old.name + ".restart.npz")
    if not old.exists():
        raise ConfigError(f"--extend-from {old}: no such file")
    if not restart.exists():
        raise ConfigError(f"--extend-from {old}: no {restart.name} next to it (a run keeps its "
                          f"final state there when output.restart is true, the default)")
    st = dict(np.load(restart, allow_pickle=False))
    with netCDF4.Dataset(old) as ds:
        created = str(ds.getncattr("created")) if "created" in ds.ncattrs() else ""
    if str(st.get("created", "")) != created:
        raise ConfigError(f"--extend-from {old}: {restart.name} belongs to another run of that "
                          f"name (made {st.get('created')}, file made {created})")
    mine = config_sans_duration(cfg)
    if str(st["sans_duration"]) != mine:
        diff = changed_keys(json.loads(str(st["sans_duration"])), json.loads(mine))
        raise ConfigError(f"--extend-from {old}: the configuration differs in "
                          f"{', '.join(diff)}; an extension may change fluid.duration only")
    if str(st["inputs_hash"]) != ihash:
        raise ConfigError(f"--extend-from {old}: it was made with other fluid or bed files"
                          f"{_inputs_difference(old, fluid_path, bed_path)}")
    step = int(st["step"])
    if step >= n_total:
        raise ConfigError(f"--extend-from {old}: it already ran {step} steps; fluid.duration "
                          f"= {cfg['fluid']['duration']!r} gives {n_total}: allowed is a longer "
                          f"duration")
    if int(st["snap_every"]) != snap_every:
        raise ConfigError(f"--extend-from {old}: it wrote a snapshot every {int(st['snap_every'])} "
                          f"steps, this run every {snap_every}, so the extension would not equal "
                          f"one uninterrupted run; allowed: the same output.snapshot_interval and "
                          f"contact.dt")
    # another compile target (the run moved to another host): the extension is a valid
    # continuation of the physics but not the bits of one uninterrupted run on either target
    cg = (_codegen_difference(st["codegen"]) if "codegen" in st
          else "a compile target its restart does not record (an older run)")
    if cg:
        log.warning("--extend-from %s: it was made with %s; the extension continues its state, "
                    "but the result is not bit for bit one uninterrupted run", old, cg)
    if int(st["freeze"]):
        raise ConfigError(f"--extend-from {old}: runs with the freeze shortcut cannot be extended "
                          f"exactly (its update at the last step is skipped); allowed: "
                          f"freeze.enabled false")
    return old, st
