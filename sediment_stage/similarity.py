"""Representative grains: Shields-similarity scaling (DESIGN §5.2).

The model grain (D_m = 4 mm in the paper) stands for a finer lab grain D_l (default 0.12 mm, the
size that the paper's Table 1 u* values imply: u*²/τ* = (s−1) g D_l, REFERENCE §0.2). The fluid
file carries the lab flow. A scaling changes what the model grain feels so that its Shields number
θ = u*²/((s−1) g D) equals the lab grain's:

* ``off``                no scaling (θ_m = θ_l D_l/D_m);
* ``velocity``           fluid velocities × √(D_m/D_l): θ kept, u*/w_s not (0.25 instead of ≈ 2);
* ``gravity``            g × D_l/D_m (weight and buoyancy): θ kept, u*/w_s not;
* ``gravity_viscosity``  g × D_l/D_m and ν × D_m/D_l (default): θ, the grain Reynolds number
  u* D/ν and the dimensionless grain size D* = D((s−1)g/ν²)^(1/3) all equal the lab's, hence
  also w_s/√((s−1)gD) and u*/w_s. This is the scaling that keeps both numbers, so the model
  grains go into suspension where the lab sand does (w_s,model = w_s,lab).
  What it does not keep: the grain response time relative to the wave period (D_m/D_l longer),
  and so the bed's clock (``bed_clock_factor``).

The bed's clock. Every scaling that keeps θ gives, at one dimensionless flux
q* = q/√((s−1) g' D³) (the lab's exactly under ``gravity_viscosity``, whose fluid forcing has
every grain-scale number of the lab's), a flux per unit width q ∝ √(g' D_m³), where the lab
grain has √(g D_l³). The hole is the same size in
metres, so the model bed evolves bed_clock_factor = √(g'/g) (D_m/D_l)^(3/2) times faster per wave
period than the lab bed: D_m/D_l (33 for 4 mm against 0.12 mm) under ``gravity`` and
``gravity_viscosity``, (D_m/D_l)^(3/2) (192) under ``velocity``. One model period of bed-load work
stands for that many lab periods (tests/test_dem_fluid.py measures q(8 mm)/q(4 mm) in the engine).

Contacts are unchanged by every scaling (stiffness, friction and Δt depend on the model grain).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .fluid_forces import settling_velocity

SCALINGS = ("off", "velocity", "gravity", "gravity_viscosity")


@dataclass(frozen=True)
class Effective:
    velocity_scale: float
    gravity: float
    nu: float


def effective_parameters(scaling, model_diameter, lab_diameter, g=9.81, nu=1.0e-6):
    """What the model grain feels: (velocity scale, gravity, kinematic viscosity)."""
    if scaling == "off" or not lab_diameter:
        return Effective(1.0, g, nu)
    r = model_diameter / lab_diameter
    if scaling == "velocity":
        return Effective(math.sqrt(r), g, nu)
    if scaling == "gravity":
        return Effective(1.0, g / r, nu)
    if scaling == "gravity_viscosity":
        return Effective(1.0, g / r, nu * r)
    raise ValueError(f"shields_scaling={scaling!r}, allowed {SCALINGS}")


def bed_clock_factor(scaling, model_diameter, lab_diameter, g=9.81, nu=1.0e-6):
    """Lab wave periods per model period of bed-load work, √(g'/g) (D_m/D_l)^(3/2) (module
    docstring); NaN where no lab grain is represented (``off``, or no lab diameter)."""
    if scaling == "off" or not lab_diameter:
        return math.nan
    eff = effective_parameters(scaling, model_diameter, lab_diameter, g, nu)
    return math.sqrt(eff.gravity / g) * (model_diameter / lab_diameter) ** 1.5


def shields_number(u_star, diameter, grain_density, fluid_density=1000.0, g=9.81):
    """θ = u*²/((s−1) g D) (Eq. 23)."""
    return u_star ** 2 / ((grain_density / fluid_density - 1.0) * g * diameter)


def similarity_report(u_star, model_diameter, lab_diameter, grain_density, scaling,
                      fluid_density=1000.0, g=9.81, nu=1.0e-6, drag_law="paper"):
    """θ and u*/w_s for the lab grain and the model grain under the chosen scaling."""
    eff = effective_parameters(scaling, model_diameter, lab_diameter, g, nu)
    lab_d = lab_diameter or model_diameter
    ws_lab = settling_velocity(lab_d, grain_density, fluid_density, nu, g, drag_law)
    ws_model = settling_velocity(model_diameter, grain_density, fluid_density, eff.nu,
                                 eff.gravity, drag_law)
    us_model = u_star * eff.velocity_scale
    return {
        "scaling": scaling, "u_star": u_star, "lab_diameter": lab_d,
        "model_diameter": model_diameter,
        "shields_lab": shields_number(u_star, lab_d, grain_density, fluid_density, g),
        "shields_model": shields_number(us_model, model_diameter, grain_density, fluid_density,
                                        eff.gravity),
        "settling_velocity_lab": ws_lab, "settling_velocity_model": ws_model,
        "ustar_over_ws_lab": u_star / ws_lab, "ustar_over_ws_model": us_model / ws_model,
        "velocity_scale": eff.velocity_scale, "gravity_model": eff.gravity, "nu_model": eff.nu,
        "bed_clock_factor": bed_clock_factor(scaling, model_diameter, lab_diameter, g, nu),
    }
