"""Gauges, velocity probes and the fluid-field file of the SPH flume (DESIGN §4).

* :class:`Gauges`: free-surface elevation eta = z_s - h at fixed x from the SPH particles
  (``Simulation.surface_height``: kernel-sum threshold 0.5, as DualSPHysics gauges).
* :class:`Probes`: Shepard-normalised velocity at fixed points (x, z).
* :class:`FieldRecorder`: frames of u, w, fluid_fraction on the regular grid
  (``Simulation.interpolate_grid``, Shepard-normalised) written incrementally through
  :class:`field_contract.FieldWriter` (``<out>.part``, renamed on success, chunks (1, nz, nx)),
  plus the phase average ``u_cycle, w_cycle, fluid_fraction_cycle`` over the converged
  periods and extra records:

  - ``eta_history(history_time, gauge)``: the gauges over the WHOLE run (spin-up included), at
    the frame interval, for the wave-height diagnostics of :mod:`fluid_stage.flume_validation`;
  - ``probe_x, probe_z (probe)``, ``probe_u, probe_w (time, probe)``: velocity probes;
  - ``paddle_xi(history_time)``: paddle displacement into the fluid.

Frames are stored from ``converged_t0 = spinup_periods T`` to ``converged_t1`` (both ends
included, so the record spans whole periods and its last frame repeats the first phase).
"""
from __future__ import annotations

import numpy as np

from field_contract import FieldWriter


class Gauges:
    """Free-surface gauges at x positions; eta [m] above still water level ``h``."""

    def __init__(self, x, still_water_level, z_bottom, z_top, dz_sample=None,
                 from_bottom=False):
        self.x = np.ascontiguousarray(x, dtype=np.float64)
        self.h = float(still_water_level)
        self.z_bottom = float(z_bottom)
        self.z_top = float(z_top)
        self.dz_sample = dz_sample
        self.from_bottom = bool(from_bottom)

    def measure(self, sim):
        zs = sim.surface_height(self.x, z_bottom=self.z_bottom, z_top=self.z_top,
                                dz_sample=self.dz_sample, from_bottom=self.from_bottom)
        return zs - self.h


class Probes:
    """Velocity probes at points (x, z): Shepard-normalised SPH interpolation."""

    def __init__(self, x, z):
        self.x = np.ascontiguousarray(x, dtype=np.float64)
        self.z = np.ascontiguousarray(z, dtype=np.float64)

    def measure(self, sim):
        u = np.zeros(self.x.size)
        w = np.zeros(self.x.size)
        for i in range(self.x.size):   # a 1 x 1 grid per probe (probes are few)
            uu, ww, _ = sim.interpolate_grid(self.x[i:i + 1], self.z[i:i + 1])
            u[i], w[i] = uu[0, 0], ww[0, 0]
        return u, w


class PhaseAverager:
    """Running sums of frames by phase index j = round((t - t0)/dt_frame) mod n_phase."""

    def __init__(self, n_phase, shape):
        self.n_phase = int(n_phase)
        self.sum_u = np.zeros((n_phase,) + shape)
        self.sum_w = np.zeros((n_phase,) + shape)
        self.sum_f = np.zeros((n_phase,) + shape)
        self.count = np.zeros(n_phase, dtype=np.int64)

    def add(self, j, u, w, f):
        j = int(j) % self.n_phase
        self.sum_u[j] += u
        self.sum_w[j] += w
        self.sum_f[j] += f
        self.count[j] += 1

    def result(self):
        if np.any(self.count == 0):
            missing = np.flatnonzero(self.count == 0)
            raise RuntimeError(f"phase average: phases {missing.tolist()} have no frame")
        c = self.count[:, None, None]
        return self.sum_u / c, self.sum_w / c, self.sum_f / c


class FieldRecorder:
    """Writes the fluid-field file of a flume run (see the module docstring).

    ``grid_x, grid_z``: the regular grid; ``gauges``; ``probes``; ``attrs``: global attributes
    (contract REQUIRED_ATTRS); ``t_store0, t_store1``: first and last stored frame times;
    ``dt_frame``;
    ``frames_per_period`` (= phases of the cycle).
    """

    def __init__(self, out, grid_x, grid_z, gauges: Gauges, probes: Probes, attrs: dict,
                 t_store0: float, t_store1: float, dt_frame: float, frames_per_period: int):
        self.grid_x = np.asarray(grid_x, dtype=np.float64)
        self.grid_z = np.asarray(grid_z, dtype=np.float64)
        self.gauges = gauges
        self.probes = probes
        self.t_store0 = float(t_store0)
        self.t_store1 = float(t_store1)
        self.dt_frame = float(dt_frame)
        self.fpp = int(frames_per_period)
        self.writer = FieldWriter(out, self.grid_x, self.grid_z, gauges.x, attrs)
        ds = self.writer.ds
        ds.createDimension("history_time", None)
        ds.createDimension("probe", probes.x.size)
        v = ds.createVariable("history_time", "f8", ("history_time",))
        v.units, v.long_name = "s", "time of the whole-run gauge record (spin-up included)"
        v = ds.createVariable("eta_history", "f4", ("history_time", "gauge"))
        v.units, v.long_name = "m", "free-surface elevation at the gauges over the whole run"
        v = ds.createVariable("paddle_xi", "f4", ("history_time",))
        v.units, v.long_name = "m", "piston displacement into the fluid (face at paddle_x - xi)"
        for name, arr, ln in (("probe_x", probes.x, "probe x"), ("probe_z", probes.z, "probe z")):
            v = ds.createVariable(name, "f8", ("probe",))
            v.units, v.long_name = "m", ln
            v[:] = arr
        for name, ln in (("probe_u", "horizontal velocity at the probes"),
                         ("probe_w", "vertical velocity at the probes")):
            v = ds.createVariable(name, "f4", ("time", "probe"))
            v.units, v.long_name = "m s-1", ln + " (Shepard-normalised SPH)"
        self.averager = PhaseAverager(self.fpp, (self.grid_z.size, self.grid_x.size))
        self.n_history = 0
        self.n_frames = 0
        self.history_eta = []
        self.history_t = []

    def record(self, sim, t, paddle_xi, store: bool):
        """Sample the gauges (always, into the history) and, if ``store``, a field frame."""
        eta = self.gauges.measure(sim)
        ds = self.writer.ds
        i = self.n_history
        ds["history_time"][i] = t
        ds["eta_history"][i] = np.asarray(eta, dtype=np.float32)
        ds["paddle_xi"][i] = paddle_xi
        self.n_history += 1
        self.history_t.append(t)
        self.history_eta.append(np.asarray(eta, dtype=np.float64))
        if not store:
            return eta
        u, w, frac = sim.interpolate_grid(self.grid_x, self.grid_z)
        for name, arr in (("u", u), ("w", w), ("fluid_fraction", frac)):
            if not np.all(np.isfinite(arr)):
                iz, ix = np.argwhere(~np.isfinite(arr))[0]
                raise FloatingPointError(
                    f"field frame at t = {t:.6g} s: {name} = {arr[iz, ix]!r} at grid point "
                    f"x = {self.grid_x[ix]:.6g} m, z = {self.grid_z[iz]:.6g} m")
        pu, pw = self.probes.measure(sim)
        j = self.writer.n
        eta_f = np.where(np.isfinite(eta), eta, np.nan)
        self.writer.append(t, u, w, frac, eta_f)
        ds["probe_u"][j] = np.asarray(pu, dtype=np.float32)
        ds["probe_w"][j] = np.asarray(pw, dtype=np.float32)
        self.n_frames += 1
        phase_index = int(round((t - self.t_store0) / self.dt_frame))
        # the last frame (t = converged_t1) repeats phase 0 of the first: not averaged, so
        # every phase is averaged over the same number of periods
        if t < self.t_store1 - 0.5 * self.dt_frame:
            self.averager.add(phase_index, u, w, frac)
        return eta

    def finish(self, extra_attrs: dict | None = None):
        """Write the phase-averaged cycle and the final attributes; rename onto the output."""
        if np.any(self.averager.count == 0):
            # shorter than one stored period (benchmark / smoke runs): no cycle (optional in
            # the contract); a production run always stores whole periods
            u_c = w_c = f_c = None
        else:
            u_c, w_c, f_c = self.averager.result()
            phase = np.arange(self.fpp) / self.fpp
            self.writer.write_cycle(phase, u_c, w_c, f_c)
        if extra_attrs:
            self.writer.set_attrs(**extra_attrs)
        self.writer.close()
        return u_c, w_c, f_c

    def abort(self):
        self.writer.abort()
