"""Compiled DEM loops: contacts, walls, fluid forcing, neighbour lists, ``advance(n_steps)``.

The whole call graph of the compiled loop lives in this file (numba's cache does not notice edits
to callees in other files).

Verlet table: half table, each pair once, in the row of its lower index (pairs with at least one
free grain); the tangential spring is stored once per pair (seen from either grain it is the same
number: n and t both flip). A substep is two passes over contiguous blocks of particles: the pair
pass (``pair_forces_range``) computes each pair once and adds it to both grains' sums (Newton's
third law) in the block's own accumulator, then the update pass (``particle_range``) gathers the
sums and adds walls, gravity, fluid forces, integration and diagnostics. One block per thread,
one accumulator per block: the blocks never write the same memory, and the parallel result
equals the serial one to round-off (only the order of the sums differs). A full table (each pair
in both rows, gather form, ``half`` 0) and a fused one-pass variant (``half`` 1) stay available,
without rolling resistance (its pair moments are added in the pair pass; the engine refuses them).

Integration: leapfrog (kick–drift) on an owned half-step velocity h: h^{n+1/2} = h^{n−1/2} + a^n Δt,
x^{n+1} = x^n + h^{n+1/2} Δt. Velocity-dependent forces (dashpots, drag) use the full-step
predictor v^n = h^{n−1/2} + a^{n−1} Δt/2, which makes the damping time-centred (restitution
within 0.1 % at Δt = t_c/50, where a lagged dashpot is 3 % off).
Reads come from buffer A, writes go to buffer B, and the roles swap every substep (two parallel
regions per substep in the prange kernel: pair pass, then update).
Indices into the particle arrays are unsigned (uint32 table, uint64 loop counters): numba emits
negative-index wraparound code for signed indices, a measurable cost on every gather.

Sign conventions: for particle i and a partner j, ``n`` is the unit vector from i to j,
``t = (-n_z, n_x)``. ``omega`` is positive counter-clockwise in the (x, z) plane (x right, z up):
the velocity of a surface point at offset r is ``omega * (-r_z, r_x)``. Torque τ = r_x F_z − r_z F_x.

Parameter arrays (all float64, unpacked into named locals at the top of ``particle_range``):
  cp  contact: kn, ks, cn_gg, cs_gg, cn_gw, cs_gw, mu, clip_tension (0/1), mu_r (rolling, 0 off)
  dom domain: x_left, x_right, z_bottom, periodic (0/1), period, skin, cell_size
  fp  fluid: on (0/1), rho_f, nu, A2, C_L, lift_model (0 none, 1 paper, 2 vorticity),
      drag_law (0 paper, 1 schiller_naumann), velocity_scale, exposure (0 none, 1 bed_following),
      hindrance_length, sample_height, z_ref, t_a, t_b, xg0, dxg, zg0, dzg, suspension_height,
      solid_fraction_max, dispersion (0 none, 1 langevin), sigma_w/u*, z0 of the dispersion's
      log law (m), dispersion seed, fluid-update interval (s)
  ff  held fluid force per grain (fx, fz) and the grain's normalised vertical fluctuation ζ
  hb  health bounds: max_overlap (m), max_speed (m/s)

History per contact: ``spring[i, k]`` the tangential displacement (Eq. 13) of row i's k-th pair and
``spring[i, M + k]`` (M = ``nbr.shape[1]``) the rolling-resistance moment on grain i
(``rolling_torque``; zero while μ_r = 0); ``wall_spring[i, w]`` and ``wall_spring[i, 3 + w]`` the same
per wall slot. The moments sit after the tangential springs, not beside them, so each row's
tangential springs stay contiguous as before (the 35 % slowdown once seen with the moment came from a
live branch in ``advance_*``, not from this layout: see ``advance_serial``'s ``roll``).
"""
import math

import numpy as np
from numba import njit, prange

from ._jit import JIT_INLINE, JIT_INNER, JIT_PARALLEL, JIT_SERIAL

ERR_NONE, ERR_NAN, ERR_OVERLAP, ERR_SPEED, ERR_TABLE = 0, 1, 2, 3, 4


# ---------------------------------------------------------------------------------------------
# formulas (small pure functions, paper equation numbers)
# ---------------------------------------------------------------------------------------------
@njit(**JIT_INNER)
def contact_force(nx, nz, overlap, dvx, dvz, wsum, spring, kn, ks, cn, cs, mu, clip, dt):
    """Linear spring–dashpot contact on particle i (Eqs. 12–15).

    n = (nx, nz) unit vector from i to j, dv = v_j − v_i, wsum = ω_i R_i + ω_j R_j,
    spring = stored tangential displacement (incremental spring, Eq. 13).
    Returns (fx, fz, ft, spring_new, fn_elastic): force on i, tangential force (for torque R_i·ft).
    Eq. 14: no contact when the elastic force e_n ≤ 0 (caller checks overlap > 0); the dashpot may
    pull while overlapped unless ``clip`` (then F_n ≥ 0). Eq. 15: Coulomb slip |F_s| ≤ μ e_n; on
    slip the spring is reset to the slip force (the dashpot carries no force while sliding), so a
    sliding contact can only dissipate.
    """
    tx = -nz
    tz = nx
    vn = dvx * nx + dvz * nz                 # > 0: separating
    vt = (dvx * tx + dvz * tz) - wsum        # slip of j's contact point relative to i's, along t
    fn_el = kn * overlap
    fn = fn_el - cn * vn                     # repulsive magnitude, Eq. 13 (e_n + d_n)
    if clip != 0 and fn < 0.0:
        fn = 0.0
    s = spring + vt * dt                     # incremental tangential spring, Eq. 13
    ft = ks * s + cs * vt
    fmax = mu * fn_el                        # Eq. 15
    if abs(ft) > fmax:
        ft = math.copysign(fmax, ft)
        if ks > 0.0:
            s = ft / ks
        else:
            s = 0.0
    fx = -fn * nx + ft * tx
    fz = -fn * nz + ft * tz
    return fx, fz, ft, s, fn_el


@njit(**JIT_INNER)
def rolling_torque(moment, om_rel, kr, m_max, dt):
    """Rolling resistance, elastic–plastic spring (EPSD2 of Ai et al. 2011 after Iwashita & Oda
    1998; LIGGGHTS' ``rolling_friction epsd2``). Not in the paper (its discs roll freely): off at
    μ_r = 0.

    ``moment`` = stored moment on grain i, ``om_rel`` = ω_i − ω_j (ω_j = 0 for a wall or a fixed
    grain), k_r = k_s R_r² with R_r = R_i R_j/(R_i + R_j) (R_i at a wall), m_max = μ_r R_r e_n.
    Incremental spring M ← M − k_r ω_rel Δt, capped at full mobilisation |M| ≤ μ_r R_r e_n (no
    viscous part, as EPSD2). Returns the new moment on i; the partner gets −M."""
    m = moment - kr * om_rel * dt
    if abs(m) > m_max:
        m = math.copysign(m_max, m)
    return m


@njit(**JIT_INNER)
def drag_coefficient_factor(speed, diameter, nu, drag_law):
    """C_D·|u_r| (so that F_D = ρ/2 A2 D² (C_D |u_r|) u_r stays finite at u_r → 0).

    drag_law 0 (paper, Eqs. 19–20): C_D = 0.4 + 24/Re_s, Re_s = |u_r| D/ν.
    drag_law 1 (Schiller–Naumann): C_D = 24/Re (1 + 0.15 Re^0.687), 0.44 above Re = 1000.
    """
    if drag_law == 0:
        return 0.4 * speed + 24.0 * nu / diameter
    re = speed * diameter / nu
    if re > 1000.0:
        return 0.44 * speed
    return 24.0 * nu / diameter * (1.0 + 0.15 * re ** 0.687)


@njit(**JIT_INLINE)
def bilinear(f, px, pz, ix, iz):
    return ((1.0 - px) * (1.0 - pz) * f[iz, ix] + px * (1.0 - pz) * f[iz, ix + 1]
            + (1.0 - px) * pz * f[iz + 1, ix] + px * pz * f[iz + 1, ix + 1])


@njit(**JIT_INLINE)
def sample_field(u0, w0, u1, w1, a, xq, zq, xg0, dxg, zg0, dzg):
    """u, w, ∂u/∂z, ∂w/∂x at (xq, zq): bilinear in space, linear in time (weight a on frame 1).

    Outside the grid the point is clamped to its edge (constant extrapolation).
    """
    nzg, nxg = u0.shape
    fx = (xq - xg0) / dxg
    fz = (zq - zg0) / dzg
    if fx < 0.0:
        fx = 0.0
    if fx > nxg - 1.0:
        fx = nxg - 1.0
    if fz < 0.0:
        fz = 0.0
    if fz > nzg - 1.0:
        fz = nzg - 1.0
    ix = min(int(fx), nxg - 2)
    iz = min(int(fz), nzg - 2)
    px = fx - ix
    pz = fz - iz
    b = 1.0 - a
    u = b * bilinear(u0, px, pz, ix, iz) + a * bilinear(u1, px, pz, ix, iz)
    w = b * bilinear(w0, px, pz, ix, iz) + a * bilinear(w1, px, pz, ix, iz)
    dudz = (b * ((1.0 - px) * (u0[iz + 1, ix] - u0[iz, ix]) + px * (u0[iz + 1, ix + 1] - u0[iz, ix + 1]))
            + a * ((1.0 - px) * (u1[iz + 1, ix] - u1[iz, ix]) + px * (u1[iz + 1, ix + 1] - u1[iz, ix + 1]))) / dzg
    dwdx = (b * ((1.0 - pz) * (w0[iz, ix + 1] - w0[iz, ix]) + pz * (w0[iz + 1, ix + 1] - w0[iz + 1, ix]))
            + a * ((1.0 - pz) * (w1[iz, ix + 1] - w1[iz, ix]) + pz * (w1[iz + 1, ix + 1] - w1[iz + 1, ix]))) / dxg
    return u, w, dudz, dwdx


@njit(**JIT_INLINE)
def surface_height(xq, zs, col_x0, col_dx):
    """Local bed surface at xq, linear between column centres."""
    nc = zs.size
    f = (xq - col_x0) / col_dx - 0.5
    if f <= 0.0:
        return zs[0]
    if f >= nc - 1.0:
        return zs[nc - 1]
    ic = int(f)
    p = f - ic
    return (1.0 - p) * zs[ic] + p * zs[ic + 1]


@njit(**JIT_INLINE)
def solid_fraction_at(xq, zq, phi, x0, z0, h, own_area):
    """Local 2D solid (area) fraction of the *other* moving grains at (xq, zq): bilinear gather
    from the cloud-in-cell grid minus the grain's own deposit (own_area·Σw², 0 if not moving)."""
    nz, nx = phi.shape
    fx = (xq - x0) / h - 0.5
    fz = (zq - z0) / h - 0.5
    fx = min(max(fx, 0.0), nx - 1.0)
    fz = min(max(fz, 0.0), nz - 1.0)
    ix = min(int(fx), nx - 2)
    iz = min(int(fz), nz - 2)
    px = fx - ix
    pz = fz - iz
    wsq = ((1.0 - px) ** 2 + px * px) * ((1.0 - pz) ** 2 + pz * pz)
    return max(bilinear(phi, px, pz, ix, iz) - own_area * wsq, 0.0)


KAPPA = 0.41                 # von Kármán constant (same as the synthetic log-law fields)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX_A = np.uint64(0xBF58476D1CE4E5B9)
_MIX_B = np.uint64(0x94D049BB133111EB)
_PRIME_STEP = np.uint64(0xD6E8FEB86659FD93)


@njit(**JIT_INLINE)
def _mix64(z):
    """splitmix64 finaliser: a bijective 64-bit hash (Steele, Lea & Flood 2014)."""
    z = (z ^ (z >> np.uint64(30))) * _MIX_A
    z = (z ^ (z >> np.uint64(27))) * _MIX_B
    return z ^ (z >> np.uint64(31))


@njit(**JIT_INLINE)
def hashed_normal(seed, i, step):
    """A standard normal number that is a pure function of (seed, grain, global step).

    Counter-based (no generator state): the same for one thread or many, and after a resume, so a
    run with the random walk stays bit-reproducible and ``--resume`` still equals an uninterrupted
    run. Two splitmix64 hashes give two uniforms, Box–Muller gives the normal."""
    h1 = _mix64(np.uint64(seed) * _GOLDEN + np.uint64(i))
    h1 = _mix64(h1 ^ (np.uint64(step) * _PRIME_STEP))
    h2 = _mix64(h1 + _GOLDEN)
    u1 = (np.float64(h1 >> np.uint64(11)) + 1.0) * 1.1102230246251565e-16     # (0, 1]
    u2 = np.float64(h2 >> np.uint64(11)) * 1.1102230246251565e-16             # [0, 1)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@njit(**JIT_INLINE)
def dispersion_update(zeta, speed, dspeed_dz, z_above, z_min, z0, c_sigma, dt_f, xi):
    """Turbulent dispersion, ``fluid.turbulent_dispersion.model: langevin`` (the one place).

    The vertical fluid velocity a grain sees is w + w', w' = σ_w(z) ζ, with ζ a Langevin process
    along the grain's path (continuous random walk; Thomson 1987, the well-mixed 1-D Gaussian
    model written for the normalised velocity ζ = w'/σ_w):
      u* = κ |U| / ln(1 + z/z0)      the rough-wall log law read at the sample point (z above the
                                     local bed, |U| the sampled speed; z0 = k_s/30), z = max(z_above,
                                     z_min): a sample point nearer the bed than z_min (D/2, a partly
                                     buried grain) is read at z_min;
      σ_w = c_σ u*                   (c_σ = 1.27 near the bed, Nezu & Nakagawa 1993);
      T_L = κ u* z / σ_w²            so that σ_w² T_L = κ u* z, the log layer's eddy viscosity;
      dζ = (−ζ/T_L + ∂σ_w/∂z) dt + √(2/T_L) dW, taken exactly over the fluid-update interval Δt:
      ζ ← ζ f + (1 − f) T_L ∂σ_w/∂z + √(1 − f²) ξ,  f = e^(−Δt/T_L),  ξ ~ N(0, 1).
    The drift ∂σ_w/∂z is Thomson's well-mixed term ½ ∂σ_w²/∂z (1 + w'²/σ_w²) once the part that
    the change of σ_w along the path already gives is taken out; without it tracers pile up where
    σ_w is small (above the bed in a field without a log layer, as the SPH flume's near the bed).
    ∂|U|/∂z is the caller's (from ∂u/∂z of the field). In a log layer σ_w is uniform and the
    drift vanishes: settling tracers keep the Rouse profile (tests/test_dem_dispersion.py).
    The drift is the z-derivative of the σ_w(z) used here, clamp included: below z_min the log
    term is held at z_min, so only ∂|U|/∂z is left (taking the log law's ∂/∂z there too would pull
    a partly buried grain's ζ down by up to 0.14 σ_w; the finite-difference test checks both sides).
    Returns (ζ, σ_w).
    """
    z = max(z_above, z_min)
    if speed <= 0.0 or z <= 0.0:
        return zeta, 0.0
    lam = math.log(1.0 + z / z0)
    u_star = KAPPA * speed / lam
    sigma = c_sigma * u_star
    dsigma_dz = c_sigma * KAPPA * dspeed_dz / lam
    if z_above > z_min:                      # the log law's own height dependence
        dsigma_dz -= c_sigma * KAPPA * speed / (lam * lam * (z0 + z))
    t_l = KAPPA * z / (c_sigma * c_sigma * u_star)
    f = math.exp(-dt_f / t_l)
    zeta = f * zeta + (1.0 - f) * t_l * dsigma_dz + math.sqrt(max(1.0 - f * f, 0.0)) * xi
    return zeta, sigma


@njit(**JIT_INNER)
def exposure_bed_following(zi, ri, zsurf, z_ref, hindrance_length, sample_height):
    """Exposure model 'bed_following' (DESIGN §5.1): (z at which the field is sampled, hindrance).

    The field's z = z_ref (its bed) is mapped onto the local bed surface from the grains, so the
    near-bed flow follows the evolving bed; the sample height is the grain's top above the local
    surface plus ``sample_height``. A grain whose top lies a depth d below the surface feels the
    velocity times exp(−d/ℓ) (porous-bed hindrance, ℓ = hindrance_length).
    """
    top = zi + ri
    depth = zsurf - top
    if depth <= 0.0:
        hind = 1.0
    elif depth > 20.0 * hindrance_length:
        hind = 0.0
    else:
        hind = math.exp(-depth / hindrance_length)
    zq = z_ref + (top - zsurf) + sample_height
    return zq, hind


@njit(**JIT_INNER)  # not IR-inlined (numba refuses this many arguments); evaluated every 10 steps
def fluid_force(xi, zi, vxi, vzi, ri, u0, w0, u1, w1, a, xg0, dxg, zg0, dzg, rho_f, nu, area2,
                c_lift, lift_model, drag_law, vscale, exposure, zsurf, z_ref, hind_len, sample_h,
                phi, phi_x0, phi_z0, phi_h, phi_max, is_moving, zeta, disp_on, c_sigma, z0_disp,
                dt_f, xi_n):
    """Drag, lift (Eqs. 19–20) on grain i; returns (fx, fz, ζ).

    Drag: ρ/2 C_D A2 D² |u_r| u_r. Lift 'paper' (Eqs. 19–20 as we read them: the text does not show
    the variable of either derivative; with the length D that the printed term lacks for dimensions):
    F_x = ρ/2 C_L A2 D³ w_r ∂u_r/∂z, F_z = ρ/2 C_L A2 D³ u_r ∂w_r/∂x.
    Lift 'vorticity': F = ρ/2 C_L A2 D³ u_r × Ω, Ω = ∂u/∂z − ∂w/∂x (F_x = −w_r Ω, F_z = u_r Ω).
    Grain velocity gradients are taken as zero (rigid grain). Buoyancy and added mass are in the
    caller (net weight and inertial mass). With phi_max > 0 the fluid velocity is further hindered
    by the local solid fraction φ of grains in motion (cloud-in-cell, cells of 2D):
    × max(0, 1 − φ/φ_max), a stand-in for the momentum the moving layer takes from the flow.
    With ``disp_on`` the vertical velocity gains the random-walk fluctuation of
    :func:`dispersion_update` (hindered like the mean flow); ζ is returned updated.
    """
    d = 2.0 * ri
    if exposure == 1:
        zq, hind = exposure_bed_following(zi, ri, zsurf, z_ref, hind_len, sample_h)
    else:
        zq = zi
        hind = 1.0
    if phi_max > 0.0 and hind > 1e-6:
        own = math.pi * ri * ri / (phi_h * phi_h) if is_moving != 0 else 0.0
        hphi = 1.0 - solid_fraction_at(xi, zi, phi, phi_x0, phi_z0, phi_h, own) / phi_max
        hind *= max(hphi, 0.0)
    if hind > 1e-6:
        u, w, dudz, dwdx = sample_field(u0, w0, u1, w1, a, xi, zq, xg0, dxg, zg0, dzg)
    else:               # deep in the bed (> 13.8 hindrance lengths): still pore water
        u = 0.0
        w = 0.0
        dudz = 0.0
        dwdx = 0.0
    s = vscale * hind
    ur = s * u - vxi
    wr = s * w - vzi
    if disp_on != 0 and hind > 1e-6:
        spd = math.sqrt(u * u + w * w)
        # ∂|U|/∂z from ∂u/∂z (the field gives no ∂w/∂z; near the bed w ≪ u)
        dspd = u * dudz / spd if spd > 0.0 else 0.0
        zeta, sigma_w = dispersion_update(zeta, vscale * spd, vscale * dspd, zq - z_ref, 0.5 * d,
                                          z0_disp, c_sigma, dt_f, xi_n)
        wr += hind * sigma_w * zeta
    speed = math.sqrt(ur * ur + wr * wr)
    cdu = drag_coefficient_factor(speed, d, nu, drag_law)
    coef = 0.5 * rho_f * area2 * d * d * cdu
    fx = coef * ur
    fz = coef * wr
    if lift_model != 0:
        cl = 0.5 * rho_f * c_lift * area2 * d * d * d
        if lift_model == 1:
            fx += cl * wr * (s * dudz)
            fz += cl * ur * (s * dwdx)
        else:
            om = s * (dudz - dwdx)
            fx -= cl * wr * om
            fz += cl * ur * om
    return fx, fz, zeta


# ---------------------------------------------------------------------------------------------
# one particle, one substep (force + update fused)
# ---------------------------------------------------------------------------------------------
@njit(**JIT_INNER)
def particle_range(i0, i1, dt, t, fluid_now, gstep, ff, xr, zr, vxr, vzr, omr, xw, zw, vxw, vzw, omw,
                   hx, hz, ho,
                  radius, inv_mt, inv_inertia, weight, mass, inertia, vol_w, free,
                  nbr, nnbr, spring, wall_spring, xref, zref, disp2,
                  cp, dom, fp, u0, w0, u1, w1, zs, col_x0, col_dx, phi, moving,
                  sections, flux_acc, rate_acc, ke_acc, maxov, ncont, err_code, err_val, hb,
                   half, acc):
    kn = cp[0]
    ks = cp[1]
    cn_gg = cp[2]
    cs_gg = cp[3]
    cn_gw = cp[4]
    cs_gw = cp[5]
    mu = cp[6]
    clip = int(cp[7])
    x_left = dom[0]
    x_right = dom[1]
    z_bottom = dom[2]
    periodic = int(dom[3])
    period = dom[4]
    half_period = 0.5 * period
    fluid_on = fp[0] != 0.0
    t_a = fp[13]
    tspan = fp[14] - fp[13]
    xg0 = fp[15]
    dxg = fp[16]
    zg0 = fp[17]
    dzg = fp[18]
    rho_f = fp[1]
    nu = fp[2]
    area2 = fp[3]
    c_lift = fp[4]
    lift_model = int(fp[5])
    drag_law = int(fp[6])
    vscale = fp[7]
    exposure = int(fp[8])
    hind_len = fp[9]
    sample_h = fp[10]
    z_ref = fp[12]
    susp_h = fp[19]
    phi_max = fp[20]
    disp_on = int(fp[21])
    c_sigma = fp[22]
    z0_disp = fp[23]
    disp_seed = np.int64(fp[24])
    dt_f = fp[25]
    ov_bound = hb[0]
    speed_bound2 = hb[1] * hb[1]
    nsec = sections.size
    a = 0.0
    if tspan > 0.0:
        a = (t - t_a) / tspan
        if a < 0.0:
            a = 0.0
        elif a > 1.0:
            a = 1.0
    lim2 = (0.5 * dom[5]) ** 2
    bad = -1
    need = False
    for i_signed in range(i0, i1):
        i = np.uint64(i_signed)          # unsigned index: no negative-index wraparound code
        xi = xr[i]
        zi = zr[i]
        vxi = vxr[i]
        vzi = vzr[i]
        omi = omr[i]
        ri = radius[i]
        freei = free[i] != 0
        if half != 0:
            # half table: the sums of the pairs (j, i), j < i, were scattered into acc[i]
            fx = acc[i, 0]
            fz = acc[i, 1]
            tq = acc[i, 2]
            ovmax = acc[i, 3]
            nc = int(acc[i, 4])
            acc[i, 0] = 0.0
            acc[i, 1] = 0.0
            acc[i, 2] = 0.0
            acc[i, 3] = 0.0
            acc[i, 4] = 0.0
        else:
            fx = 0.0
            fz = 0.0
            tq = 0.0
            ovmax = 0.0
            nc = 0
        if (freei or half == 1) and half != 2:
            for k_signed in range(nnbr[i]):
                k = np.uint64(k_signed)
                j = nbr[i, k]
                dx = xr[j] - xi
                if periodic != 0:
                    if dx > half_period:
                        dx -= period
                    elif dx < -half_period:
                        dx += period
                dz = zr[j] - zi
                rj = radius[j]
                rs = ri + rj
                d2 = dx * dx + dz * dz
                if d2 >= rs * rs:
                    spring[i, k] = 0.0
                    continue
                dist = math.sqrt(d2)
                inv = 1.0 / dist
                nx = dx * inv
                nz = dz * inv
                ov = rs - dist
                freej = free[j] != 0
                if freei and freej:
                    cn = cn_gg
                    cs = cs_gg
                else:          # a fixed bottom grain acts like a wall: m_eff = m
                    cn = cn_gw
                    cs = cs_gw
                wsum = omi * ri + omr[j] * rj
                cfx, cfz, ft, s, fel = contact_force(nx, nz, ov, vxr[j] - vxi, vzr[j] - vzi,
                                                     wsum, spring[i, k], kn, ks, cn, cs, mu,
                                                     clip, dt)
                spring[i, k] = s
                fx += cfx
                fz += cfz
                tq += ri * ft
                nc += 1
                if ov > ovmax:
                    ovmax = ov
                if half != 0:
                    # Newton's third law: n and t flip, the slip (hence ft) is the same,
                    # torque R_j ft (same sign as on i)
                    acc[j, 0] -= cfx
                    acc[j, 1] -= cfz
                    acc[j, 2] += rj * ft
                    acc[j, 4] += 1.0
                    if ov > acc[j, 3]:
                        acc[j, 3] = ov
        if not freei:
            xw[i] = xi
            zw[i] = zi
            hx[i] = 0.0
            hz[i] = 0.0
            ho[i] = 0.0
            vxw[i] = 0.0
            vzw[i] = 0.0
            omw[i] = 0.0
            disp2[i] = 0.0
            if err_code[i] != 0 and bad < 0:
                bad = i_signed
            continue
        # walls: breakwater face x = x_left (slot 0), bottom z = z_bottom (1), far end x = x_right (2)
        wsum = omi * ri
        ov = x_left - (xi - ri)
        if ov > 0.0 and periodic == 0:
            cfx, cfz, ft, s, fel = contact_force(-1.0, 0.0, ov, -vxi, -vzi, wsum, wall_spring[i, 0],
                                                 kn, ks, cn_gw, cs_gw, mu, clip, dt)
            wall_spring[i, 0] = s
            fx += cfx
            fz += cfz
            tq += ri * ft
            nc += 1
            ovmax = max(ovmax, ov)
        else:
            wall_spring[i, 0] = 0.0
        ov = z_bottom - (zi - ri)
        if ov > 0.0:
            cfx, cfz, ft, s, fel = contact_force(0.0, -1.0, ov, -vxi, -vzi, wsum, wall_spring[i, 1],
                                                 kn, ks, cn_gw, cs_gw, mu, clip, dt)
            wall_spring[i, 1] = s
            fx += cfx
            fz += cfz
            tq += ri * ft
            nc += 1
            ovmax = max(ovmax, ov)
        else:
            wall_spring[i, 1] = 0.0
        if periodic == 0:
            ov = (xi + ri) - x_right
            if ov > 0.0:
                cfx, cfz, ft, s, fel = contact_force(1.0, 0.0, ov, -vxi, -vzi, wsum, wall_spring[i, 2],
                                                     kn, ks, cn_gw, cs_gw, mu, clip, dt)
                wall_spring[i, 2] = s
                fx += cfx
                fz += cfz
                tq += ri * ft
                nc += 1
                ovmax = max(ovmax, ov)
            else:
                wall_spring[i, 2] = 0.0
        # gravity with buoyancy (net weight, Eq. 20) and fluid forces (Eqs. 19–20)
        fz -= weight[i]
        zsurf = 0.0
        if fluid_on:
            if fluid_now:     # multiple time stepping: fluid force held for update_interval steps
                zsurf = surface_height(xi, zs, col_x0, col_dx)
                xi_n = hashed_normal(disp_seed, i, gstep) if disp_on != 0 else 0.0
                ffx, ffz, zeta = fluid_force(xi, zi, vxi, vzi, ri, u0, w0, u1, w1, a, xg0, dxg,
                                             zg0, dzg, rho_f, nu, area2, c_lift, lift_model,
                                             drag_law, vscale, exposure, zsurf, z_ref, hind_len,
                                             sample_h, phi, col_x0, z_bottom, 2.0 * col_dx,
                                             phi_max, moving[i], ff[i, 2], disp_on, c_sigma,
                                             z0_disp, dt_f, xi_n)
                ff[i, 0] = ffx
                ff[i, 1] = ffz
                ff[i, 2] = zeta
            fx += ff[i, 0]
            fz += ff[i, 1]
        # update (inertial mass includes added mass C_M ρ V, Eq. 19; rotation Eq. 21):
        # leapfrog on the owned half-step velocity h, then the full-step predictor read by the
        # dashpots and drag of the next substep (time-centred damping, second order)
        axi = fx * inv_mt[i]
        azi = fz * inv_mt[i]
        ali = tq * inv_inertia[i]
        hxn = hx[i] + axi * dt
        hzn = hz[i] + azi * dt
        hon = ho[i] + ali * dt
        hx[i] = hxn
        hz[i] = hzn
        ho[i] = hon
        xn = xi + hxn * dt
        zn = zi + hzn * dt
        vxn = hxn + 0.5 * dt * axi
        vzn = hzn + 0.5 * dt * azi
        omn = hon + 0.5 * dt * ali
        # diagnostics: flux through sections by transport mode, transport rate, KE, overlap
        if nc == 0 and fluid_on and not fluid_now:
            zsurf = surface_height(xi, zs, col_x0, col_dx)   # only needed here
        if nc > 0:
            mode = 0                       # bed load: in contact
        elif zi - zsurf < susp_h:
            mode = 1                       # saltation: free flight near the bed
        else:
            mode = 2                       # suspended
        vol = vol_w[i]
        for s_ in range(nsec):
            xs = sections[s_]
            if xi < xs and xn >= xs:
                flux_acc[i, s_, mode] += vol
            elif xn < xs and xi >= xs:
                flux_acc[i, s_, mode] -= vol
        rate_acc[i, mode] += vol * hxn
        ke_acc[i] += 0.5 * mass[i] * (vxn * vxn + vzn * vzn) + 0.5 * inertia[i] * omn * omn
        if ovmax > maxov[i]:
            maxov[i] = ovmax
        ncont[i] = nc
        if periodic != 0:
            if xn >= x_left + period:
                xn -= period
            elif xn < x_left:
                xn += period
        xw[i] = xn
        zw[i] = zn
        vxw[i] = vxn
        vzw[i] = vzn
        omw[i] = omn
        ddx = xn - xref[i]
        if periodic != 0:
            if ddx > half_period:
                ddx -= period
            elif ddx < -half_period:
                ddx += period
        ddz = zn - zref[i]
        disp2[i] = ddx * ddx + ddz * ddz
        # health guard
        sp2 = vxn * vxn + vzn * vzn
        # one test in the common path: a sum is finite only if every term is (inf - inf = nan)
        if not math.isfinite(xn + zn + sp2 + omn):
            err_code[i] = ERR_NAN
            err_val[i] = sp2
        elif ovmax > ov_bound:
            err_code[i] = ERR_OVERLAP
            err_val[i] = ovmax
        elif sp2 > speed_bound2:
            err_code[i] = ERR_SPEED
            err_val[i] = math.sqrt(sp2)
        if disp2[i] > lim2:
            need = True
        if err_code[i] != 0 and bad < 0:
            bad = i_signed
    return bad, need


@njit(**JIT_INNER)
def pair_forces_range(i0, i1, dt, xr, zr, vxr, vzr, omr, radius, free, nbr, nnbr, spring, cp,
                      dom, accb, roll=None):
    """Half-table pair forces of rows i0..i1 (first pass of a substep, serial and parallel): each pair
    once, both partners' sums (Newton's third law) added into this block's own accumulator
    ``accb`` (fx, fz, torque, max overlap, contacts), so blocks never write the same memory.

    ``roll``: None (μ_r = 0: numba prunes the branches at compile time, so the default path is
    the arithmetic without them, bit for bit), else any array: each touching pair's
    rolling-resistance moment (``rolling_torque``, stored at ``spring[i, M + k]``) is added in the
    same loop, +M on i and −M on j; the walls' moments are ``rolling_walls_range``."""
    kn = cp[0]
    ks = cp[1]
    cn_gg = cp[2]
    cs_gg = cp[3]
    cn_gw = cp[4]
    cs_gw = cp[5]
    mu = cp[6]
    clip = int(cp[7])
    periodic = int(dom[3])
    period = dom[4]
    half_period = 0.5 * period
    mur = cp[8]
    roff = nbr.shape[1]                  # the rolling moments' columns follow the tangential ones
    for i_signed in range(i0, i1):
        i = np.uint64(i_signed)
        xi = xr[i]
        zi = zr[i]
        vxi = vxr[i]
        vzi = vzr[i]
        omi = omr[i]
        ri = radius[i]
        freei = free[i] != 0
        fx = 0.0
        fz = 0.0
        tq = 0.0
        ovmax = 0.0
        nc = 0
        for k_signed in range(nnbr[i]):
            k = np.uint64(k_signed)
            j = nbr[i, k]
            dx = xr[j] - xi
            if periodic != 0:
                if dx > half_period:
                    dx -= period
                elif dx < -half_period:
                    dx += period
            dz = zr[j] - zi
            rj = radius[j]
            rs = ri + rj
            d2 = dx * dx + dz * dz
            if d2 >= rs * rs:
                spring[i, k] = 0.0
                if roll is not None:
                    spring[i, roff + k] = 0.0
                continue
            dist = math.sqrt(d2)
            inv = 1.0 / dist
            nx = dx * inv
            nz = dz * inv
            ov = rs - dist
            if freei and free[j] != 0:
                cn = cn_gg
                cs = cs_gg
            else:          # a fixed bottom grain acts like a wall: m_eff = m
                cn = cn_gw
                cs = cs_gw
            wsum = omi * ri + omr[j] * rj
            cfx, cfz, ft, sp, fel = contact_force(nx, nz, ov, vxr[j] - vxi, vzr[j] - vzi, wsum,
                                                  spring[i, k], kn, ks, cn, cs, mu, clip, dt)
            spring[i, k] = sp
            fx += cfx
            fz += cfz
            tq += ri * ft
            nc += 1
            if ov > ovmax:
                ovmax = ov
            accb[j, 0] -= cfx
            accb[j, 1] -= cfz
            accb[j, 2] += rj * ft
            if roll is not None:
                rr = ri * rj / rs
                m = rolling_torque(spring[i, roff + k], omi - omr[j], ks * rr * rr,
                                   mur * rr * kn * ov, dt)
                spring[i, roff + k] = m
                tq += m
                accb[j, 2] -= m
            accb[j, 4] += 1.0
            if ov > accb[j, 3]:
                accb[j, 3] = ov
        accb[i, 0] += fx
        accb[i, 1] += fz
        accb[i, 2] += tq
        accb[i, 4] += nc
        if ovmax > accb[i, 3]:
            accb[i, 3] = ovmax


@njit(**JIT_INNER)
def gather_blocks(i0, i1, acc_t, acc):
    """acc[i] = the blocks' pair sums for grain i (max for the overlap); the block sums reset."""
    nb = acc_t.shape[0]
    for i in range(i0, i1):
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        f3 = 0.0
        f4 = 0.0
        for b in range(nb):
            f0 += acc_t[b, i, 0]
            f1 += acc_t[b, i, 1]
            f2 += acc_t[b, i, 2]
            f3 = max(f3, acc_t[b, i, 3])
            f4 += acc_t[b, i, 4]
            for c in range(5):
                acc_t[b, i, c] = 0.0
        acc[i, 0] = f0
        acc[i, 1] = f1
        acc[i, 2] = f2
        acc[i, 3] = f3
        acc[i, 4] = f4


@njit(**JIT_INNER)
def rolling_walls_range(i0, i1, dt, xr, zr, omr, radius, free, wall_spring, cp, dom, accb):
    """Rolling-resistance moments (``rolling_torque``) of the free grains i0..i1 against the walls
    (the wall slots of ``particle_range``), into ``accb``'s torque column; run only when μ_r > 0
    (the pairs' moments are in ``pair_forces_range``). A wall left drops its moment."""
    kn = cp[0]
    ks = cp[1]
    mur = cp[8]
    x_left = dom[0]
    x_right = dom[1]
    z_bottom = dom[2]
    periodic = int(dom[3])
    for i_signed in range(i0, i1):
        i = np.uint64(i_signed)
        if free[i] == 0:
            continue
        xi = xr[i]
        zi = zr[i]
        omi = omr[i]
        ri = radius[i]
        kr = ks * ri * ri
        for w in range(3):
            if w == 0:
                ov = x_left - (xi - ri) if periodic == 0 else -1.0
            elif w == 1:
                ov = z_bottom - (zi - ri)
            else:
                ov = (xi + ri) - x_right if periodic == 0 else -1.0
            if ov > 0.0:
                m = rolling_torque(wall_spring[i, 3 + w], omi, kr, mur * ri * kn * ov, dt)
                wall_spring[i, 3 + w] = m
                accb[i, 2] += m
            else:
                wall_spring[i, 3 + w] = 0.0


# ---------------------------------------------------------------------------------------------
# neighbour list (Verlet list with skin, cell-linked list), bed surface
# ---------------------------------------------------------------------------------------------
@njit(**JIT_INNER)
def build_cells(x, z, dom, cell):
    """Counting-sort cell list; returns (cell_start, cell_idx, ncx, ncz, z_lo)."""
    n = x.size
    periodic = int(dom[3])
    z_lo = z[0]
    z_hi = z[0]
    x_lo = x[0]
    x_hi = x[0]
    for i in range(n):
        z_lo = min(z_lo, z[i])
        z_hi = max(z_hi, z[i])
        x_lo = min(x_lo, x[i])
        x_hi = max(x_hi, x[i])
    if periodic != 0:
        x_left = dom[0]
        width = dom[4]
    else:
        x_left = x_lo
        width = max(x_hi - x_lo, cell)
    ncx = max(1, int(width / cell))
    ncz = max(1, int((z_hi - z_lo) / cell) + 1)
    cell_of = np.empty(n, np.int64)
    count = np.zeros(ncx * ncz + 1, np.int64)
    for i in range(n):
        cx = int((x[i] - x_left) / (width / ncx))
        cz = int((z[i] - z_lo) / cell)
        cx = min(max(cx, 0), ncx - 1)
        cz = min(max(cz, 0), ncz - 1)
        c = cz * ncx + cx
        cell_of[i] = c
        count[c + 1] += 1
    for c in range(ncx * ncz):
        count[c + 1] += count[c]
    start = count.copy()
    idx = np.empty(n, np.int64)
    fill = count[:-1].copy()
    for i in range(n):
        c = cell_of[i]
        idx[fill[c]] = i
        fill[c] += 1
    return start, idx, cell_of, ncx, ncz


@njit(**JIT_INNER)
def neighbours_of(i, x, z, radius, free, dom, start, idx, cell_of, ncx, ncz,
                  nbr, nnbr, spring, old_nbr, old_nnbr, old_spring, err_code, err_val, half_table):
    """Rebuild row i of the Verlet table; carry each surviving pair's springs (tangential, rolling).

    Full table (``half_table`` 0, gather form for prange): row i of a free grain lists every
    partner. Half table (1, serial): row i lists the partners j > i of pairs with at least one
    free grain, each pair once. The spring of a pair is the same number seen from either side
    (n and t both flip), so it is looked up in the old row i, else in the old row j (either
    layout may precede the other)."""
    if free[i] == 0 and half_table == 0:
        nnbr[i] = 0
        return
    periodic = int(dom[3])
    period = dom[4]
    half = 0.5 * period
    skin = dom[5]
    maxn = nbr.shape[1]
    c = cell_of[i]
    cx0 = c % ncx
    cz0 = c // ncx
    cnt = 0
    xi = x[i]
    zi = z[i]
    for ddz in range(-1, 2):
        cz = cz0 + ddz
        if cz < 0 or cz >= ncz:
            continue
        for ddx in range(-1, 2):
            cx = cx0 + ddx
            if periodic != 0:          # the caller guarantees ncx >= 3 when periodic
                cx = cx % ncx
            elif cx < 0 or cx >= ncx:
                continue
            cc = cz * ncx + cx
            for p in range(start[cc], start[cc + 1]):
                j = idx[p]
                if j == i:
                    continue
                if half_table != 0 and (j < i or (free[i] == 0 and free[j] == 0)):
                    continue
                dx = x[j] - xi
                if periodic != 0:
                    if dx > half:
                        dx -= period
                    elif dx < -half:
                        dx += period
                dz = z[j] - zi
                rc = radius[i] + radius[j] + skin
                if dx * dx + dz * dz < rc * rc:
                    if cnt >= maxn:
                        err_code[i] = ERR_TABLE
                        err_val[i] = cnt
                        nnbr[i] = cnt
                        return
                    nbr[i, cnt] = j
                    sp = 0.0
                    sr = 0.0
                    found = False
                    for q in range(old_nnbr[i]):
                        if old_nbr[i, q] == j:
                            sp = old_spring[i, q]
                            sr = old_spring[i, maxn + q]
                            found = True
                            break
                    if not found:
                        for q in range(old_nnbr[j]):
                            if old_nbr[j, q] == i:
                                sp = old_spring[j, q]
                                sr = -old_spring[j, maxn + q]   # the moment on j is minus i's
                                break
                    spring[i, cnt] = sp
                    spring[i, maxn + cnt] = sr
                    cnt += 1
    nnbr[i] = cnt


@njit(**JIT_INNER)
def compute_surface(x, z, radius, free, nbr, nnbr, dom, zs, col_x0, col_dx, phi, moving,
                    half_table):
    """Local bed surface per column of width col_dx: top of the highest supported grain.

    A grain is supported if it nearly touches (gap < 5 % of its radius) at least two partners
    (grains, the floor, the breakwater face or a far-end wall) or is fixed. Suspended and
    saltating grains do not raise the surface; their area goes (cloud-in-cell) onto the grid
    ``phi`` of cells 2 col_dx: the solid fraction of grains in motion, used by the optional
    solid-fraction hindrance.
    """
    nc = zs.size
    periodic = int(dom[3])
    period = dom[4]
    half = 0.5 * period
    for c in range(nc):
        zs[c] = dom[2]
    h = 2.0 * col_dx
    nzp, nxp = phi.shape
    phi[:, :] = 0.0
    # supporting partners per grain (a half table counts each pair for both grains)
    support = np.zeros(x.size, np.int64)
    for i in range(x.size):
        ri = radius[i]
        if free[i] == 0:
            support[i] += 2
        else:
            if periodic == 0 and x[i] - ri < dom[0] + 0.05 * ri:      # breakwater face
                support[i] += 1
            if periodic == 0 and x[i] + ri > dom[1] - 0.05 * ri:      # far-end wall
                support[i] += 1
            if z[i] - ri < dom[2] + 0.05 * ri:
                support[i] += 1
        for k in range(nnbr[i]):
            j = nbr[i, k]
            dx = x[j] - x[i]
            if periodic != 0:
                if dx > half:
                    dx -= period
                elif dx < -half:
                    dx += period
            dz = z[j] - z[i]
            d2 = dx * dx + dz * dz
            g = ri + radius[j] + 0.05 * ri
            if d2 < g * g:
                support[i] += 1
            if half_table != 0:
                g = ri + radius[j] + 0.05 * radius[j]
                if d2 < g * g:
                    support[j] += 1
    for i in range(x.size):
        ri = radius[i]
        cnt = support[i]
        moving[i] = 1 if cnt < 2 else 0
        if cnt < 2:
            # moving grain: cloud-in-cell deposit of its area on cells of 2 col_dx
            fx = (x[i] - col_x0) / h - 0.5
            fz = (z[i] - dom[2]) / h - 0.5
            ix = int(math.floor(fx))
            iz = int(math.floor(fz))
            px = fx - ix
            pz = fz - iz
            area = math.pi * ri * ri / (h * h)
            for dz_ in range(2):
                jz = iz + dz_
                if jz < 0 or jz >= nzp:
                    continue
                wz = pz if dz_ == 1 else 1.0 - pz
                for dx_ in range(2):
                    jx = ix + dx_
                    if periodic != 0:
                        jx = jx % nxp
                    elif jx < 0 or jx >= nxp:
                        continue
                    wx = px if dx_ == 1 else 1.0 - px
                    phi[jz, jx] += area * wx * wz
        else:
            c = int((x[i] - col_x0) / col_dx)
            if 0 <= c < nc:
                top = z[i] + ri
                if top > zs[c]:
                    zs[c] = top


# ---------------------------------------------------------------------------------------------
# advance(n_steps): serial and parallel drivers of the same substep
# ---------------------------------------------------------------------------------------------
@njit(**JIT_INNER)
def _scan(n, err_code, disp2, lim2):
    """Serial scan after a substep: first particle in error, and whether to rebuild."""
    rebuild = False
    for i in range(n):
        if err_code[i] != 0:
            return i, rebuild
        if disp2[i] > lim2:
            rebuild = True
    return -1, rebuild




@njit(**JIT_SERIAL)
def rebuild_serial(x, z, radius, free, dom, nbr, nnbr, spring, xref, zref, err_code, err_val,
                   half_table,
                   zs, col_x0, col_dx, phi, moving, surface=True):
    start, idx, cell_of, ncx, ncz = build_cells(x, z, dom, dom[6])
    old_nbr = nbr.copy()
    old_nnbr = nnbr.copy()
    old_spring = spring.copy()
    for i in range(x.size):
        neighbours_of(i, x, z, radius, free, dom, start, idx, cell_of, ncx, ncz,
                      nbr, nnbr, spring, old_nbr, old_nnbr, old_spring, err_code, err_val,
                      half_table)
        xref[i] = x[i]
        zref[i] = z[i]
    if surface:
        compute_surface(x, z, radius, free, nbr, nnbr, dom, zs, col_x0, col_dx, phi, moving,
                        half_table)


@njit(**JIT_PARALLEL)
def rebuild_parallel(x, z, radius, free, dom, nbr, nnbr, spring, xref, zref, err_code, err_val,
                     half_table,
                     zs, col_x0, col_dx, phi, moving, surface=True):
    start, idx, cell_of, ncx, ncz = build_cells(x, z, dom, dom[6])
    old_nbr = nbr.copy()
    old_nnbr = nnbr.copy()
    old_spring = spring.copy()
    for i in prange(x.size):
        neighbours_of(i, x, z, radius, free, dom, start, idx, cell_of, ncx, ncz,
                      nbr, nnbr, spring, old_nbr, old_nnbr, old_spring, err_code, err_val,
                      half_table)
        xref[i] = x[i]
        zref[i] = z[i]
    if surface:
        compute_surface(x, z, radius, free, nbr, nnbr, dom, zs, col_x0, col_dx, phi, moving,
                        half_table)


@njit(**JIT_SERIAL)
def advance_serial(n_steps, step0, n_fluid, ff, dt, t0, x, z, vx, vz, om, xb, zb, vxb, vzb, omb, hx, hz, ho,
                   radius, inv_mt, inv_inertia, weight, mass, inertia, vol_w, free,
                   nbr, nnbr, spring, wall_spring, xref, zref, disp2,
                   cp, dom, fp, u0, w0, u1, w1, zs, col_x0, col_dx, phi, moving,
                   sections, flux_acc, rate_acc, ke_acc, maxov, ncont, err_code, err_val, hb,
                   status, half, acc, roll=None):
    """Run n_steps substeps; status = [steps done, rebuilds, bad particle or -1].

    ``half``: 0 full Verlet table (gather form); 1 half table (each pair once, Newton's third law
    scattered through ``acc``, zero between substeps) in one fused pass; 2 half table in two
    passes, pair forces into ``acc`` then the update (fewer memory streams per loop: faster once
    the state outgrows L2). ``roll``: None (μ_r = 0; numba prunes the branch at compile time, so
    the default path compiles to the loop without it: a live branch, never taken, made it 35 %
    slower), else any array: the pairs' rolling moments are added in the pair pass (``half`` 2
    only; the engine refuses the others) and the walls' in ``rolling_walls_range``, both into
    ``acc`` before the update."""
    n = x.size
    lim2 = (0.5 * dom[5]) ** 2
    done = 0
    bad = -1
    nreb = 0
    for step in range(n_steps):
        t = t0 + step * dt
        fluid_now = (step0 + step) % n_fluid == 0
        if step % 2 == 0:
            if half == 2:
                pair_forces_range(0, n, dt, x, z, vx, vz, om, radius, free, nbr, nnbr, spring,
                                  cp, dom, acc, roll)
            if roll is not None:
                rolling_walls_range(0, n, dt, x, z, om, radius, free, wall_spring, cp, dom, acc)
            bad, need = particle_range(0, n, dt, t, fluid_now, step0 + step, ff,
                               x, z, vx, vz, om, xb, zb, vxb, vzb, omb, hx, hz, ho,
                              radius, inv_mt, inv_inertia, weight, mass, inertia, vol_w, free,
                              nbr, nnbr, spring, wall_spring, xref, zref, disp2,
                              cp, dom, fp, u0, w0, u1, w1, zs, col_x0, col_dx, phi, moving,
                              sections, flux_acc, rate_acc, ke_acc, maxov, ncont, err_code,
                              err_val, hb, half, acc)
        else:
            if half == 2:
                pair_forces_range(0, n, dt, xb, zb, vxb, vzb, omb, radius, free, nbr, nnbr, spring,
                                  cp, dom, acc, roll)
            if roll is not None:
                rolling_walls_range(0, n, dt, xb, zb, omb, radius, free, wall_spring, cp, dom, acc)
            bad, need = particle_range(0, n, dt, t, fluid_now, step0 + step, ff,
                               xb, zb, vxb, vzb, omb, x, z, vx, vz, om, hx, hz, ho,
                              radius, inv_mt, inv_inertia, weight, mass, inertia, vol_w, free,
                              nbr, nnbr, spring, wall_spring, xref, zref, disp2,
                              cp, dom, fp, u0, w0, u1, w1, zs, col_x0, col_dx, phi, moving,
                              sections, flux_acc, rate_acc, ke_acc, maxov, ncont, err_code,
                              err_val, hb, half, acc)
        done = step + 1
        if bad >= 0:
            break
        if need:
            if step % 2 == 0:
                rebuild_serial(xb, zb, radius, free, dom, nbr, nnbr, spring, xref, zref,
                               err_code, err_val, half, zs, col_x0, col_dx, phi, moving)
            else:
                rebuild_serial(x, z, radius, free, dom, nbr, nnbr, spring, xref, zref,
                               err_code, err_val, half, zs, col_x0, col_dx, phi, moving)
            nreb += 1
            bad, need = _scan(n, err_code, disp2, 1e300)
            if bad >= 0:
                break
    if done % 2 == 1:
        x[:] = xb
        z[:] = zb
        vx[:] = vxb
        vz[:] = vzb
        om[:] = omb
    status[0] = done
    status[1] = nreb
    status[2] = bad


@njit(**JIT_PARALLEL)
def advance_parallel(n_steps, step0, n_fluid, ff, dt, t0, x, z, vx, vz, om, xb, zb, vxb, vzb, omb, hx, hz, ho,
                     radius, inv_mt, inv_inertia, weight, mass, inertia, vol_w, free,
                     nbr, nnbr, spring, wall_spring, xref, zref, disp2,
                     cp, dom, fp, u0, w0, u1, w1, zs, col_x0, col_dx, phi, moving,
                     sections, flux_acc, rate_acc, ke_acc, maxov, ncont, err_code, err_val, hb,
                     status, acc, acc_t, roll=None):
    """Same as advance_serial on the same half table, with two prange passes per substep over
    one contiguous block per thread (``acc_t.shape[0]`` blocks): pair forces of the block's rows
    into the block's own accumulator ``acc_t[b]`` (no races, no allocation), then each block
    gathers its grains' sums and runs the update (walls, fluid, integration, diagnostics)."""
    n = x.size
    nblk = acc_t.shape[0]
    BLOCK = (n + nblk - 1) // nblk
    lim2 = (0.5 * dom[5]) ** 2
    done = 0
    bad = -1
    nreb = 0
    for step in range(n_steps):
        t = t0 + step * dt
        fluid_now = (step0 + step) % n_fluid == 0
        if step % 2 == 0:
            for b in prange(nblk):
                pair_forces_range(b * BLOCK, min(n, (b + 1) * BLOCK), dt, x, z, vx, vz, om,
                                  radius, free, nbr, nnbr, spring, cp, dom, acc_t[b], roll)
                if roll is not None:
                    rolling_walls_range(b * BLOCK, min(n, (b + 1) * BLOCK), dt, x, z, om, radius,
                                        free, wall_spring, cp, dom, acc_t[b])
            for b in prange(nblk):
                gather_blocks(b * BLOCK, min(n, (b + 1) * BLOCK), acc_t, acc)
                particle_range(b * BLOCK, min(n, (b + 1) * BLOCK), dt, t, fluid_now, step0 + step, ff,
                               x, z, vx, vz, om, xb, zb, vxb, vzb, omb, hx, hz, ho,
                              radius, inv_mt, inv_inertia, weight, mass, inertia, vol_w, free,
                              nbr, nnbr, spring, wall_spring, xref, zref, disp2,
                              cp, dom, fp, u0, w0, u1, w1, zs, col_x0, col_dx, phi, moving,
                              sections, flux_acc, rate_acc, ke_acc, maxov, ncont, err_code,
                              err_val, hb, 2, acc)
        else:
            for b in prange(nblk):
                pair_forces_range(b * BLOCK, min(n, (b + 1) * BLOCK), dt, xb, zb, vxb, vzb, omb,
                                  radius, free, nbr, nnbr, spring, cp, dom, acc_t[b], roll)
                if roll is not None:
                    rolling_walls_range(b * BLOCK, min(n, (b + 1) * BLOCK), dt, xb, zb, omb,
                                        radius, free, wall_spring, cp, dom, acc_t[b])
            for b in prange(nblk):
                gather_blocks(b * BLOCK, min(n, (b + 1) * BLOCK), acc_t, acc)
                particle_range(b * BLOCK, min(n, (b + 1) * BLOCK), dt, t, fluid_now, step0 + step, ff,
                               xb, zb, vxb, vzb, omb, x, z, vx, vz, om, hx, hz, ho,
                              radius, inv_mt, inv_inertia, weight, mass, inertia, vol_w, free,
                              nbr, nnbr, spring, wall_spring, xref, zref, disp2,
                              cp, dom, fp, u0, w0, u1, w1, zs, col_x0, col_dx, phi, moving,
                              sections, flux_acc, rate_acc, ke_acc, maxov, ncont, err_code,
                              err_val, hb, 2, acc)
        done = step + 1
        bad, need = _scan(n, err_code, disp2, lim2)
        if bad >= 0:
            break
        if need:
            if step % 2 == 0:
                rebuild_parallel(xb, zb, radius, free, dom, nbr, nnbr, spring, xref, zref,
                                 err_code, err_val, 1, zs, col_x0, col_dx, phi, moving)
            else:
                rebuild_parallel(x, z, radius, free, dom, nbr, nnbr, spring, xref, zref,
                                 err_code, err_val, 1, zs, col_x0, col_dx, phi, moving)
            nreb += 1
            bad, need = _scan(n, err_code, disp2, 1e300)
            if bad >= 0:
                break
    if done % 2 == 1:
        x[:] = xb
        z[:] = zb
        vx[:] = vxb
        vz[:] = vzb
        om[:] = omb
    status[0] = done
    status[1] = nreb
    status[2] = bad
