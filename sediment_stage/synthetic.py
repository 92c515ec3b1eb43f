"""Synthetic fluid-field files written through ``field_contract.FieldWriter`` (tests, validation).

* :func:`uniform_field`: u = U, w = W everywhere (optionally with a cycle).
* :func:`log_law_field`: steady log-law u(z) = (u*/κ) ln(1 + z/z0), z0 = k_s/30 (rough wall,
  k_s = 2.5 D by default), w = 0, for the bed-load validation (paper §3.4; REFERENCE §0.2, M4).
"""
from __future__ import annotations

import math

import numpy as np

from field_contract import FieldWriter

from .kernels import KAPPA       # one von Kármán constant for the fields and the DEM's walk


def _attrs(case, T, H, h, source="analytic"):
    k = 2 * math.pi / max(T * math.sqrt(9.81 * h), 1e-9)
    return dict(wave_T=T, wave_H=H, wave_h=h, wave_L=2 * math.pi / k, wave_k=k, dp=0.005,
                h_sph=0.0065, c0=17.0, solver_options={"synthetic": True}, paddle_x=5.0,
                spinup_periods=0, converged_t0=0.0, converged_t1=T, source=source, case=case,
                software_version="test", git_commit="test", config_json="{}", created="now")


def write_field(path, x, z, times, u_fn, w_fn, case="synthetic", T=1.0, H=0.05, h=0.3,
                cycle_phases=None):
    x = np.asarray(x, float)
    z = np.asarray(z, float)
    X, Z = np.meshgrid(x, z)
    with FieldWriter(path, x, z, [1.0], _attrs(case, T, H, h)) as fw:
        for t in times:
            fw.append(t, u_fn(t, X, Z), w_fn(t, X, Z), np.ones_like(X), [0.0])
        if cycle_phases is not None:
            ph = np.asarray(cycle_phases, float)
            uc = np.stack([u_fn(p * T, X, Z) for p in ph])
            wc = np.stack([w_fn(p * T, X, Z) for p in ph])
            fw.write_cycle(ph, uc, wc, np.ones_like(uc))
    return path


def uniform_field(path, U=0.0, W=0.0, x=(-0.05, 1.0), z=(-0.1, 0.3), n=(21, 41), t1=1.0,
                  nt=11, **kw):
    xs = np.linspace(x[0], x[1], n[0])
    zs = np.linspace(z[0], z[1], n[1])
    return write_field(path, xs, zs, np.linspace(0.0, t1, nt),
                       lambda t, X, Z: np.full_like(X, U), lambda t, X, Z: np.full_like(X, W),
                       T=t1 if "T" not in kw else kw.pop("T"),
                       cycle_phases=np.linspace(0, 1, 10, endpoint=False), **kw)


def log_law_velocity(zq, u_star, z0):
    """u(z) = (u*/κ) ln(1 + z/z0) above the bed surface z = 0, zero below."""
    zq = np.maximum(zq, 0.0)
    return u_star / KAPPA * np.log1p(zq / z0)


def log_law_field(path, u_star, diameter, x=(-0.01, 0.2), z_top=0.1, dz=0.0005, ks_over_d=2.5,
                  t1=1.0, nt=11):
    z0 = ks_over_d * diameter / 30.0
    xs = np.linspace(x[0], x[1], 3)
    zs = np.arange(0.0, z_top + 0.5 * dz, dz)
    return write_field(path, xs, zs, np.linspace(0.0, t1, nt),
                       lambda t, X, Z: log_law_velocity(Z, u_star, z0),
                       lambda t, X, Z: np.zeros_like(X), case="steady_channel", T=t1,
                       cycle_phases=np.linspace(0, 1, 4, endpoint=False))
