"""Compiled (numba) physics of the descent models: one source of truth for every integrator.

The adaptive path (scipy ``solve_ivp``) and the vectorised Monte Carlo (fixed-step RK4 over
samples) call the same ``deriv`` function. Vectors are 3-tuples and matrices row-major
9-tuples so that nothing allocates inside a derivative call; the 12x12 system is solved in a
preallocated array by Gaussian elimination with partial pivoting.

Equations (docs/dynamics.md derives them): unknowns ``x = [dV_C/dt (NED), dw_s/dt (s axes),
dw_w/dt (w axes), F_c (NED, payload on canopy)]``; rows: canopy translation (s axes) with the
apparent-mass reaction of the complete Kirchhoff set attached at the centre of curvature,
canopy rotation about its CG, payload translation (NED), payload rotation about its CG.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

with warnings.catch_warnings():
    # numba's import installs global warning filters; the library must leave them as they were
    from numba import njit, prange

from .state import (
    I_QS,
    I_QW,
    I_WS,
    I_WW,
    MODEL_6DOF,
    MODEL_FIXED_HINGE,
    N_STATE,
    P_ATM_A,
    P_ATM_E,
    P_CDA_AX,
    P_CDA_CR,
    P_D0,
    P_FILL_N,
    P_G,
    P_HW,
    P_IS_A,
    P_IS_T,
    P_IW_A,
    P_IW_T,
    P_JA_A,
    P_JA_T,
    P_LS,
    P_LW,
    P_MA_AX,
    P_MA_LAT,
    P_MODEL,
    P_MS,
    P_MUNK,
    P_MW,
    P_QGAIN,
    P_RHO_G,
    P_RW,
    P_S0,
    P_T_FILL,
    P_T_LS,
    P_TAU_MAX,
    P_TURB_DH,
    P_Z0,
    P_Z_CM,
    P_Z_CN,
    P_Z_CT,
    P_Z_OPEN,
    P_ZA,
    P_ZC,
)

_JIT = {"cache": True, "nogil": True}

#: Stages of a descent.
STAGE_FREE_FALL = 0
STAGE_CANOPY = 1
#: Kinds of dynamics in the canopy stage (the 9-DOF family uses P_MODEL for its variants).
KIND_9DOF = 0
KIND_3DOF = 3
#: Triggers.
TRIGGER_DELAY = 0
TRIGGER_STATIC_LINE = 1
#: Monte Carlo output columns.
OUT_T = 0
OUT_POS = 1
OUT_VEL = 4
OUT_T_LS = 7
OUT_V_LS = 8
OUT_F_MAX = 9
OUT_STATUS = 10
OUT_T_FULL = 11
N_OUT = 12
STATUS_OK = 0
STATUS_TIMEOUT = 1
STATUS_NO_CANOPY = 2
STATUS_NONFINITE = 3


# ----------------------------------------------------------------- small vector algebra
@njit(**_JIT)
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(**_JIT)
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(**_JIT)
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(**_JIT)
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(**_JIT)
def scale(s, a):
    return (s * a[0], s * a[1], s * a[2])


@njit(**_JIT)
def diagmul(d, a):
    return (d[0] * a[0], d[1] * a[1], d[2] * a[2])


@njit(**_JIT)
def mv(m, v):
    """Row-major 3x3 (9-tuple) times vector."""
    return (m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
            m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
            m[6] * v[0] + m[7] * v[1] + m[8] * v[2])


@njit(**_JIT)
def mtv(m, v):
    """Transpose of a row-major 3x3 times vector."""
    return (m[0] * v[0] + m[3] * v[1] + m[6] * v[2],
            m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
            m[2] * v[0] + m[5] * v[1] + m[8] * v[2])


@njit(**_JIT)
def mm(a, b):
    """Row-major 3x3 product a @ b."""
    return (a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
            a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
            a[3] * b[0] + a[4] * b[3] + a[5] * b[6], a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
            a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
            a[6] * b[2] + a[7] * b[5] + a[8] * b[8])


@njit(**_JIT)
def transpose(a):
    return (a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8])


@njit(**_JIT)
def skew(v):
    """[v x] as a row-major 9-tuple."""
    return (0.0, -v[2], v[1], v[2], 0.0, -v[0], -v[1], v[0], 0.0)


@njit(**_JIT)
def diag(d):
    return (d[0], 0.0, 0.0, 0.0, d[1], 0.0, 0.0, 0.0, d[2])


@njit(**_JIT)
def madd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5],
            a[6] + b[6], a[7] + b[7], a[8] + b[8])


@njit(**_JIT)
def msub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3], a[4] - b[4], a[5] - b[5],
            a[6] - b[6], a[7] - b[7], a[8] - b[8])


@njit(**_JIT)
def quat_unit(y, i):
    w, x, yy, z = y[i], y[i + 1], y[i + 2], y[i + 3]
    n = math.sqrt(w * w + x * x + yy * yy + z * z)
    return (w / n, x / n, yy / n, z / n)


@njit(**_JIT)
def quat_to_matrix(q):
    """Body -> NED rotation of a unit scalar-first quaternion (row-major 9-tuple)."""
    w, x, y, z = q
    return (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
            2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
            2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y))


@njit(**_JIT)
def quat_rate(y, i, w, gain, dy):
    """dq/dt = q (x) (0, w) / 2 + gain (1 - |q|^2) q, written into dy[i:i+4]."""
    q0, q1, q2, q3 = y[i], y[i + 1], y[i + 2], y[i + 3]
    k = gain * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3))
    dy[i] = 0.5 * (-q1 * w[0] - q2 * w[1] - q3 * w[2]) + k * q0
    dy[i + 1] = 0.5 * (q0 * w[0] + q2 * w[2] - q3 * w[1]) + k * q1
    dy[i + 2] = 0.5 * (q0 * w[1] + q3 * w[0] - q1 * w[2]) + k * q2
    dy[i + 3] = 0.5 * (q0 * w[2] + q1 * w[1] - q2 * w[0]) + k * q3


@njit(**_JIT)
def quat_from_z_axis(z):
    """Unit quaternion of the smallest rotation taking body z onto the NED unit vector z."""
    c = 1.0 + z[2]
    if c < 1e-9:
        return (0.0, 1.0, 0.0, 0.0)
    n = math.sqrt(c * c + z[1] * z[1] + z[0] * z[0])
    return (c / n, -z[1] / n, z[0] / n, 0.0)


# ------------------------------------------------------------------ environment lookups
@njit(**_JIT)
def density(h, par):
    """Air density and d(rho)/dh at height h above ground."""
    rg, a, e = par[P_RHO_G], par[P_ATM_A], par[P_ATM_E]
    base = 1.0 - a * h
    if base < 1e-6:
        base = 1e-6
    rho = rg * base**e
    return rho, -rg * e * a * base ** (e - 1.0)


@njit(**_JIT)
def wind_at(h, wind_h, wind_ne, turb, par):
    """Wind (north, east, down) at height h: profile + perturbation field."""
    nl = wind_h.shape[0]
    h1 = wind_h[0]
    z0 = par[P_Z0]
    if h <= h1:
        f = 1.0
        if h1 > z0:
            f = math.log(max(h, z0) / z0) / math.log(h1 / z0)
        wn, we = wind_ne[0, 0] * f, wind_ne[1, 0] * f
    elif h >= wind_h[nl - 1]:
        wn, we = wind_ne[0, nl - 1], wind_ne[1, nl - 1]
    else:
        i = np.searchsorted(wind_h, h) - 1
        w = (h - wind_h[i]) / (wind_h[i + 1] - wind_h[i])
        wn = (1.0 - w) * wind_ne[0, i] + w * wind_ne[0, i + 1]
        we = (1.0 - w) * wind_ne[1, i] + w * wind_ne[1, i + 1]
    wd = 0.0
    dh = par[P_TURB_DH]
    ng = turb.shape[1]
    if dh > 0.0 and ng > 1:
        x = h / dh
        if x <= 0.0:
            i, w = 0, 0.0
        elif x >= ng - 1:
            i, w = ng - 2, 1.0
        else:
            i = int(x)
            w = x - i
        wn += (1.0 - w) * turb[0, i] + w * turb[0, i + 1]
        we += (1.0 - w) * turb[1, i] + w * turb[1, i + 1]
        wd += (1.0 - w) * turb[2, i] + w * turb[2, i + 1]
    return (wn, we, wd)


@njit(**_JIT)
def opening_at(t, par, opening):
    """(drag-area ratio incl. its perturbation, apparent-mass ratio, its time rate)."""
    t_fill = par[P_T_FILL]
    if t_fill <= 0.0:
        return 1.0, 1.0, 0.0
    tau = (t - par[P_T_LS]) / t_fill
    tau_max = par[P_TAU_MAX]
    n = opening.shape[1]
    rate = 1.0 / t_fill
    if tau <= 0.0:
        i, w = 0, 0.0
        rate = 0.0 if tau < 0.0 else rate
    elif tau >= tau_max:
        i, w = n - 2, 1.0
        rate = 0.0
    else:
        x = tau / tau_max * (n - 1)
        i = min(int(x), n - 2)
        w = x - i
    rd = (1.0 - w) * opening[0, i] + w * opening[0, i + 1]
    rds = (1.0 - w) * opening[2, i] + w * opening[2, i + 1]
    ra = (1.0 - w) * opening[3, i] + w * opening[3, i + 1]
    rad = (1.0 - w) * opening[4, i] + w * opening[4, i + 1]
    rd = max(rd + par[P_Z_OPEN] * rds, 0.0)
    return rd, ra, rad * rate


@njit(**_JIT)
def coefficients(alpha, qdyn, par, aero, aero_q):
    """(C_T, C_N, C_m) at alpha_T and dynamic pressure, with the sample's perturbations."""
    na = aero.shape[2]
    x = alpha / math.pi * (na - 1)
    if x < 0.0:
        x = 0.0
    i = min(int(x), na - 2)
    w = min(x - i, 1.0)
    nq = aero.shape[0]
    j, wq = 0, 0.0
    if nq > 1:
        if qdyn <= aero_q[0]:
            j, wq = 0, 0.0
        elif qdyn >= aero_q[nq - 1]:
            j, wq = nq - 2, 1.0
        else:
            j = np.searchsorted(aero_q, qdyn) - 1
            wq = (qdyn - aero_q[j]) / (aero_q[j + 1] - aero_q[j])
    ct = _lookup(aero, j, 0, i, w, nq, wq) + par[P_Z_CT] * _lookup(aero, j, 3, i, w, nq, wq)
    cn = _lookup(aero, j, 1, i, w, nq, wq) + par[P_Z_CN] * _lookup(aero, j, 4, i, w, nq, wq)
    cm = _lookup(aero, j, 2, i, w, nq, wq) + par[P_Z_CM] * _lookup(aero, j, 5, i, w, nq, wq)
    return ct, cn, cm


@njit(**_JIT)
def _lookup(aero, j, c, i, w, nq, wq):
    v = (1.0 - w) * aero[j, c, i] + w * aero[j, c, i + 1]
    if nq > 1:
        v1 = (1.0 - w) * aero[j + 1, c, i] + w * aero[j + 1, c, i + 1]
        v = (1.0 - wq) * v + wq * v1
    return v


@njit(**_JIT)
def payload_drag(rho, u, par):
    """Cylinder drag in payload axes for the air-relative velocity u (axial + cross flow)."""
    cax, ccr = par[P_CDA_AX], par[P_CDA_CR]
    lat = math.sqrt(u[0] * u[0] + u[1] * u[1])
    return (-0.5 * rho * ccr * lat * u[0], -0.5 * rho * ccr * lat * u[1],
            -0.5 * rho * cax * abs(u[2]) * u[2])


# ---------------------------------------------------------------------- linear solve
@njit(**_JIT)
def solve_inplace(a, b, n):
    """Solve a x = b (n x n) by Gaussian elimination with partial pivoting; x -> b."""
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for r in range(k + 1, n):
            v = abs(a[r, k])
            if v > big:
                big, p = v, r
        if big == 0.0:
            b[:] = np.nan
            return
        if p != k:
            for c in range(n):
                a[k, c], a[p, c] = a[p, c], a[k, c]
            b[k], b[p] = b[p], b[k]
        inv = 1.0 / a[k, k]
        for r in range(k + 1, n):
            f = a[r, k] * inv
            if f != 0.0:
                for c in range(k + 1, n):
                    a[r, c] -= f * a[k, c]
                b[r] -= f * b[k]
    for k in range(n - 1, -1, -1):
        s = b[k]
        for c in range(k + 1, n):
            s -= a[k, c] * b[c]
        b[k] = s / a[k, k]


@njit(**_JIT)
def setblk(a, r0, c0, m):
    for i in range(3):
        for j in range(3):
            a[r0 + i, c0 + j] = m[3 * i + j]


@njit(**_JIT)
def setvec(b, r0, v):
    b[r0], b[r0 + 1], b[r0 + 2] = v[0], v[1], v[2]


# -------------------------------------------------------------------------- dynamics
@njit(**_JIT)
def canopy_stage(t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, dy, a, b):
    """9-DOF (and its locked / fixed-hinge variants) derivative; returns F_c (NED) [N]."""
    model = int(par[P_MODEL])
    g = par[P_G]
    gain = par[P_QGAIN]
    vel = (y[3], y[4], y[5])
    qw = quat_unit(y, I_QW)
    qs = quat_unit(y, I_QS)
    rw = quat_to_matrix(qw)
    rs = quat_to_matrix(qs)
    ws = (y[I_WS], y[I_WS + 1], y[I_WS + 2])
    t_ws = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    if model == MODEL_6DOF:
        t_ws = mm(transpose(rw), rs)     # s-axes -> w-axes
        ww = mv(t_ws, ws)
    else:
        ww = (y[I_WW], y[I_WW + 1], y[I_WW + 2])
    rho_s = (0.0, 0.0, par[P_LS])
    rho_w = (0.0, 0.0, -par[P_LW])
    rho_c = (0.0, 0.0, par[P_ZC])
    ms, mw = par[P_MS], par[P_MW]

    # canopy CG kinematics and air-relative velocities; the air (density, wind) is taken at
    # the inflated cap's centroid rho_a from the CG (the CG itself when P_ZA = 0)
    rho_a = (0.0, 0.0, par[P_ZA])
    vs = sub(vel, mv(rs, cross(ws, rho_s)))
    va = add(vs, mv(rs, cross(ws, rho_a)))
    hs = -(y[2] - mv(rs, sub(rho_s, rho_a))[2])
    rho_air, drho_dh = density(hs, par)
    wind_s = wind_at(hs, wind_h, wind_ne, turb, par)
    u = mtv(rs, sub(vs, wind_s))
    uc = add(u, cross(ws, rho_c))

    # inflation: drag-area and apparent-mass ratios
    rd, ra, ra_dot = opening_at(t, par, opening)
    dfac = drho_dh * (-va[2]) * ra + rho_air * ra_dot
    m_ax, m_lat = rho_air * par[P_MA_AX] * ra, rho_air * par[P_MA_LAT] * ra
    j_t, j_a = rho_air * par[P_JA_T] * ra, rho_air * par[P_JA_A] * ra
    amass = (m_lat, m_lat, m_ax)
    amass_dot = (par[P_MA_LAT] * dfac, par[P_MA_LAT] * dfac, par[P_MA_AX] * dfac)
    jc = (j_t, j_t, j_a)
    jc_dot = (par[P_JA_T] * dfac, par[P_JA_T] * dfac, par[P_JA_A] * dfac)

    # canopy aerodynamics at the inflated cap's centroid (total angle of attack of its
    # air-relative velocity ua, rates included; ua = u when the CG is the cap's, P_ZA = 0)
    ua = add(u, cross(ws, rho_a))
    sp2 = dot(ua, ua)
    f_aero = (0.0, 0.0, 0.0)
    m_aero = (0.0, 0.0, 0.0)
    if sp2 > 0.0:
        speed = math.sqrt(sp2)
        lat = math.sqrt(ua[0] * ua[0] + ua[1] * ua[1])
        alpha = math.atan2(lat, ua[2])
        qdyn = 0.5 * rho_air * sp2
        ct, cn, cm = coefficients(alpha, qdyn, par, aero, aero_q)
        qs0 = qdyn * par[P_S0] * rd
        if lat > 1e-12 * speed:
            nx, ny = ua[0] / lat, ua[1] / lat
        else:
            nx, ny = 0.0, 0.0
        f_aero = (-qs0 * cn * nx, -qs0 * cn * ny, -qs0 * ct)
        mc = qs0 * par[P_D0] * cm
        m_aero = add((-mc * ny, mc * nx, 0.0), cross(rho_s, f_aero))
        if par[P_MUNK] != 0.0:
            m_aero = add(m_aero, cross(ua, diagmul(amass, ua)))

    # payload aerodynamics (optional) at its CG
    f_pay = (0.0, 0.0, 0.0)
    if par[P_CDA_AX] > 0.0 or par[P_CDA_CR] > 0.0:
        vw = sub(vel, mv(rw, cross(ww, rho_w)))
        hw = -(y[2] - mv(rw, rho_w)[2])
        rho_w_air, _ = density(hw, par)
        uw = mtv(rw, sub(vw, wind_at(hw, wind_h, wind_ne, turb, par)))
        f_pay = mv(rw, payload_drag(rho_w_air, uw, par))

    # Kirchhoff apparent-mass terms (air material acceleration taken as zero)
    au = diagmul(amass, uc)
    gf = add(scale(-1.0, diagmul(amass_dot, uc)),
             sub(diagmul(amass, cross(ws, u)), cross(ws, au)))
    kap_s = cross(ws, cross(ws, rho_s))
    kap_w = cross(ww, cross(ww, rho_w))
    msa = (ms + m_lat, ms + m_lat, ms + m_ax)
    rst = transpose(rs)
    sk_s, sk_c, sk_w = skew(rho_s), skew(rho_c), skew(rho_w)
    da = diag(amass)

    a[:, :] = 0.0
    # canopy translation (s axes)
    setblk(a, 0, 0, mm(diag(msa), rst))
    setblk(a, 0, 3, msub(mm(diag(msa), sk_s), mm(da, sk_c)))
    setblk(a, 0, 9, (-rst[0], -rst[1], -rst[2], -rst[3], -rst[4], -rst[5], -rst[6], -rst[7],
                     -rst[8]))
    setvec(b, 0, add(add(mtv(rs, (0.0, 0.0, ms * g)), f_aero), add(gf, diagmul(msa, kap_s))))
    # canopy rotation (s axes, about the CG)
    isj = (par[P_IS_T] + jc[0], par[P_IS_T] + jc[1], par[P_IS_A] + jc[2])
    ca = mm(sk_c, da)
    setblk(a, 3, 0, mm(ca, rst))
    setblk(a, 3, 3, madd(msub(diag(isj), mm(ca, sk_c)), mm(ca, sk_s)))
    m1 = mm(sk_s, rst)
    setblk(a, 3, 9, (-m1[0], -m1[1], -m1[2], -m1[3], -m1[4], -m1[5], -m1[6], -m1[7], -m1[8]))
    r2 = sub(m_aero, cross(ws, diagmul(isj, ws)))
    r2 = sub(r2, diagmul(jc_dot, ws))
    r2 = sub(r2, cross(uc, au))
    r2 = add(r2, add(cross(rho_c, gf), mv(ca, kap_s)))
    setvec(b, 3, r2)
    # payload translation (NED)
    setblk(a, 6, 0, (mw, 0.0, 0.0, 0.0, mw, 0.0, 0.0, 0.0, mw))
    m2 = mm(rw, sk_w)
    setblk(a, 6, 6, (mw * m2[0], mw * m2[1], mw * m2[2], mw * m2[3], mw * m2[4], mw * m2[5],
                     mw * m2[6], mw * m2[7], mw * m2[8]))
    setblk(a, 6, 9, (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
    setvec(b, 6, add(add((0.0, 0.0, mw * g), f_pay), scale(mw, mv(rw, kap_w))))
    # payload rotation (w axes, about the CG)
    iw = (par[P_IW_T], par[P_IW_T], par[P_IW_A])
    setblk(a, 9, 6, diag(iw))
    setblk(a, 9, 9, mm(sk_w, transpose(rw)))
    setvec(b, 9, scale(-1.0, cross(ww, diagmul(iw, ww))))

    if model == MODEL_FIXED_HINGE:
        # canopy rotation about the fixed hinge: rotation rows - [rho_s x] translation rows
        # (the support reaction, unknown here, then has no moment)
        for c in range(12):
            t0, t1, t2 = a[0, c], a[1, c], a[2, c]
            a[3, c] -= sk_s[0] * t0 + sk_s[1] * t1 + sk_s[2] * t2
            a[4, c] -= sk_s[3] * t0 + sk_s[4] * t1 + sk_s[5] * t2
            a[5, c] -= sk_s[6] * t0 + sk_s[7] * t1 + sk_s[8] * t2
        t0, t1, t2 = b[0], b[1], b[2]
        b[3] -= sk_s[0] * t0 + sk_s[1] * t1 + sk_s[2] * t2
        b[4] -= sk_s[3] * t0 + sk_s[4] * t1 + sk_s[5] * t2
        b[5] -= sk_s[6] * t0 + sk_s[7] * t1 + sk_s[8] * t2
        for r in range(3):
            for c in range(12):
                a[r, c] = 0.0
            a[r, r] = 1.0
            b[r] = 0.0
    elif model == MODEL_6DOF:
        for r in range(12):
            k0, k1, k2 = a[r, 6], a[r, 7], a[r, 8]
            for c in range(3):
                a[r, 3 + c] += k0 * t_ws[c] + k1 * t_ws[3 + c] + k2 * t_ws[6 + c]
            for c in range(3):
                a[r, 6 + c] = a[r, 9 + c]
                a[r, 9 + c] = 0.0
        for c in range(3):
            a[3 + c, 9 + c] = -1.0
            for r in range(3):
                a[9 + r, 9 + c] = t_ws[3 * r + c]

    solve_inplace(a, b, 12)

    dy[0], dy[1], dy[2] = vel
    dy[3], dy[4], dy[5] = b[0], b[1], b[2]
    dws = (b[3], b[4], b[5])
    if model == MODEL_6DOF:
        dww = mv(t_ws, dws)
        fc = (b[6], b[7], b[8])
    else:
        dww = (b[6], b[7], b[8])
        fc = (b[9], b[10], b[11])
    quat_rate(y, I_QW, ww, gain, dy)
    quat_rate(y, I_QS, ws, gain, dy)
    dy[I_WW], dy[I_WW + 1], dy[I_WW + 2] = dww
    dy[I_WS], dy[I_WS + 1], dy[I_WS + 2] = dws
    return fc


@njit(**_JIT)
def point_mass_stage(t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, dy):
    """3-DOF: (m + m_a) dV/dt = m g + drag - (dm_a/dt) v_r; returns F_c (NED) [N]."""
    g = par[P_G]
    ms, mw = par[P_MS], par[P_MW]
    vel = (y[3], y[4], y[5])
    h = -y[2]
    rho_air, drho_dh = density(h, par)
    vr = sub(vel, wind_at(h, wind_h, wind_ne, turb, par))
    sp2 = dot(vr, vr)
    rd, ra, ra_dot = opening_at(t, par, opening)
    m_a = rho_air * par[P_MA_AX] * ra
    m_a_dot = par[P_MA_AX] * (drho_dh * (-vel[2]) * ra + rho_air * ra_dot)
    f = (0.0, 0.0, (ms + mw) * g)
    f_pay = (0.0, 0.0, 0.0)
    if sp2 > 0.0:
        speed = math.sqrt(sp2)
        qdyn = 0.5 * rho_air * sp2
        ct, _, _ = coefficients(0.0, qdyn, par, aero, aero_q)
        f = sub(f, scale(qdyn * par[P_S0] * rd * ct / speed, vr))
        f_pay = scale(-0.5 * rho_air * par[P_CDA_AX] * speed, vr)
    f = add(add(f, f_pay), scale(-m_a_dot, vr))
    acc = scale(1.0 / (ms + mw + m_a), f)
    for i in range(N_STATE):
        dy[i] = 0.0
    dy[0], dy[1], dy[2] = vel
    dy[3], dy[4], dy[5] = acc
    return add(sub((0.0, 0.0, mw * g), scale(mw, acc)), f_pay)


@njit(**_JIT)
def free_fall_stage(t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, dy):
    """Payload with the packed canopy before line stretch: translation + torque-free
    payload rotation; the canopy states are frozen. Returns F_c = 0."""
    g = par[P_G]
    m = par[P_MS] + par[P_MW]
    vel = (y[3], y[4], y[5])
    qw = quat_unit(y, I_QW)
    rw = quat_to_matrix(qw)
    ww = (y[I_WW], y[I_WW + 1], y[I_WW + 2])
    f = (0.0, 0.0, m * g)
    if par[P_CDA_AX] > 0.0 or par[P_CDA_CR] > 0.0:
        h = -y[2]
        rho_air, _ = density(h, par)
        uw = mtv(rw, sub(vel, wind_at(h, wind_h, wind_ne, turb, par)))
        f = add(f, mv(rw, payload_drag(rho_air, uw, par)))
    for i in range(N_STATE):
        dy[i] = 0.0
    dy[0], dy[1], dy[2] = vel
    dy[3], dy[4], dy[5] = scale(1.0 / m, f)
    iw = (par[P_IW_T], par[P_IW_T], par[P_IW_A])
    gyro = cross(ww, diagmul(iw, ww))
    dy[I_WW], dy[I_WW + 1], dy[I_WW + 2] = (-gyro[0] / iw[0], -gyro[1] / iw[1],
                                            -gyro[2] / iw[2])
    quat_rate(y, I_QW, ww, par[P_QGAIN], dy)
    return (0.0, 0.0, 0.0)


@njit(**_JIT)
def deriv(stage, kind, t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, dy, a, b):
    """Derivative of any stage and model kind into dy; returns the joint force (NED) [N]."""
    if stage == STAGE_FREE_FALL:
        return free_fall_stage(t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, dy)
    if kind == KIND_3DOF:
        return point_mass_stage(t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, dy)
    return canopy_stage(t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, dy, a, b)


@njit(**_JIT)
def lowest_point_height(y, par):
    """Height above ground of the payload's lowest point (cylinder rim or face) [m]."""
    qw = quat_unit(y, I_QW)
    rw = quat_to_matrix(qw)
    nz = rw[8]                       # down component of the payload axis z_w
    zcg = y[2] + par[P_LW] * nz
    side = 1.0 - nz * nz
    if side < 0.0:
        side = 0.0
    return -(zcg + 0.5 * par[P_HW] * abs(nz) + par[P_RW] * math.sqrt(side))


@njit(**_JIT)
def start_canopy(t, y, par, kind, wind_h, wind_ne, turb):
    """Line stretch: canopy along the hinge's air-relative velocity, rates zero; sets the
    line-stretch time and fill time in par. Returns the air speed at line stretch [m/s]."""
    h = -y[2]
    w = wind_at(h, wind_h, wind_ne, turb, par)
    vr = (y[3] - w[0], y[4] - w[1], y[5] - w[2])
    speed = math.sqrt(dot(vr, vr))
    z = (0.0, 0.0, 1.0) if speed < 1e-6 else scale(1.0 / speed, vr)
    q = quat_from_z_axis(z)
    for i in range(4):
        y[I_QS + i] = q[i]
    for i in range(3):
        y[I_WS + i] = 0.0
    if kind == KIND_9DOF and int(par[P_MODEL]) == MODEL_6DOF:
        for i in range(4):
            y[I_QW + i] = q[i]
        for i in range(3):
            y[I_WW + i] = 0.0
    par[P_T_LS] = t
    par[P_T_FILL] = par[P_FILL_N] * par[P_D0] / max(speed, 0.1)
    return speed


@njit(**_JIT)
def rk4_step(stage, kind, t, y, h, par, aero, aero_q, opening, wind_h, wind_ne, turb,
             out, k1, k2, k3, k4, tmp, a, b):
    """One classical RK4 step from (t, y) of size h into ``out``; returns F_c at t."""
    fc = deriv(stage, kind, t, y, par, aero, aero_q, opening, wind_h, wind_ne, turb, k1, a, b)
    for i in range(N_STATE):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    deriv(stage, kind, t + 0.5 * h, tmp, par, aero, aero_q, opening, wind_h, wind_ne, turb,
          k2, a, b)
    for i in range(N_STATE):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    deriv(stage, kind, t + 0.5 * h, tmp, par, aero, aero_q, opening, wind_h, wind_ne, turb,
          k3, a, b)
    for i in range(N_STATE):
        tmp[i] = y[i] + h * k3[i]
    deriv(stage, kind, t + h, tmp, par, aero, aero_q, opening, wind_h, wind_ne, turb,
          k4, a, b)
    for i in range(N_STATE):
        out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return fc


@njit(**_JIT)
def static_line_gap(t, y, anchor, length):
    dx = y[0] - (anchor[0] + anchor[3] * t)
    dyy = y[1] - (anchor[1] + anchor[4] * t)
    dz = y[2] - (anchor[2] + anchor[5] * t)
    return math.sqrt(dx * dx + dyy * dyy + dz * dz) - length


@njit(**_JIT)
def event_value(which, t, y, par, anchor, length):
    if which == 0:
        return lowest_point_height(y, par)
    return -static_line_gap(t, y, anchor, length)


@njit(**_JIT)
def locate(which, stage, kind, t, y, h, g0, g1, par, aero, aero_q, opening, wind_h, wind_ne,
           turb, anchor, length, out, k1, k2, k3, k4, tmp, a, b):
    """Fraction theta of the step where the event value crosses zero (Illinois method on
    partial RK4 steps); leaves the state at the crossing in ``out``."""
    lo, hi = 0.0, 1.0
    glo, ghi = g0, g1
    side = 0
    theta = 1.0
    for _ in range(60):
        theta = (lo * ghi - hi * glo) / (ghi - glo)
        rk4_step(stage, kind, t, y, theta * h, par, aero, aero_q, opening, wind_h, wind_ne,
                 turb, out, k1, k2, k3, k4, tmp, a, b)
        gm = event_value(which, t + theta * h, out, par, anchor, length)
        if abs(gm) < 1e-9 or (hi - lo) * h < 1e-10:
            break
        if (gm > 0.0) == (glo > 0.0):
            lo, glo = theta, gm
            if side == -1:
                ghi *= 0.5
            side = -1
        else:
            hi, ghi = theta, gm
            if side == 1:
                glo *= 0.5
            side = 1
    return theta


@njit(**_JIT)
def integrate_one(kind, y0, par, aero, aero_q, opening, wind_h, wind_ne, turb, trigger_kind,
                  trigger_value, anchor, dt, t_max, out):
    """Fixed-step RK4 of one sample (y0 and par are modified) to ground impact; fills out."""
    y = y0
    ynew = np.empty(N_STATE)
    k1 = np.empty(N_STATE)
    k2 = np.empty(N_STATE)
    k3 = np.empty(N_STATE)
    k4 = np.empty(N_STATE)
    tmp = np.empty(N_STATE)
    a = np.empty((12, 12))
    b = np.empty(12)
    for i in range(N_OUT):
        out[i] = np.nan
    t = 0.0
    status = STATUS_TIMEOUT
    stretched = False
    # --- free fall to line stretch
    while t < t_max:
        h = dt
        if trigger_kind == TRIGGER_DELAY:
            if t >= trigger_value - 1e-12:
                stretched = True
                break
            h = min(dt, trigger_value - t)
        rk4_step(STAGE_FREE_FALL, kind, t, y, h, par, aero, aero_q, opening, wind_h,
                 wind_ne, turb, ynew, k1, k2, k3, k4, tmp, a, b)
        g0 = lowest_point_height(y, par)
        g1 = lowest_point_height(ynew, par)
        if g1 <= 0.0:
            th = locate(0, STAGE_FREE_FALL, kind, t, y, h, g0, g1, par, aero, aero_q,
                        opening, wind_h, wind_ne, turb, anchor, trigger_value, ynew,
                        k1, k2, k3, k4, tmp, a, b)
            t += th * h
            for i in range(N_STATE):
                y[i] = ynew[i]
            status = STATUS_NO_CANOPY
            break
        if trigger_kind == TRIGGER_STATIC_LINE:
            s0 = -static_line_gap(t, y, anchor, trigger_value)
            s1 = -static_line_gap(t + h, ynew, anchor, trigger_value)
            if s1 <= 0.0:
                th = locate(1, STAGE_FREE_FALL, kind, t, y, h, s0, s1, par, aero, aero_q,
                            opening, wind_h, wind_ne, turb, anchor, trigger_value, ynew,
                            k1, k2, k3, k4, tmp, a, b)
                t += th * h
                for i in range(N_STATE):
                    y[i] = ynew[i]
                stretched = True
                break
        t += h
        for i in range(N_STATE):
            y[i] = ynew[i]
    fmax = 0.0
    if stretched:
        v_ls = start_canopy(t, y, par, kind, wind_h, wind_ne, turb)
        out[OUT_T_LS] = t
        out[OUT_V_LS] = v_ls
        t_full = t + par[P_TAU_MAX] * par[P_T_FILL]
        out[OUT_T_FULL] = t_full
        while t < t_max:
            h = dt
            if t < t_full and t + h > t_full:
                h = t_full - t
            fc = rk4_step(STAGE_CANOPY, kind, t, y, h, par, aero, aero_q, opening, wind_h,
                          wind_ne, turb, ynew, k1, k2, k3, k4, tmp, a, b)
            fm = math.sqrt(dot(fc, fc))
            if fm > fmax:
                fmax = fm
            if not np.isfinite(ynew[0] + ynew[1] + ynew[2] + ynew[3] + ynew[4] + ynew[5]):
                status = STATUS_NONFINITE
                break
            g0 = lowest_point_height(y, par)
            g1 = lowest_point_height(ynew, par)
            if g1 <= 0.0:
                th = locate(0, STAGE_CANOPY, kind, t, y, h, g0, g1, par, aero, aero_q,
                            opening, wind_h, wind_ne, turb, anchor, trigger_value, ynew,
                            k1, k2, k3, k4, tmp, a, b)
                t += th * h
                for i in range(N_STATE):
                    y[i] = ynew[i]
                status = STATUS_OK
                break
            t += h
            for i in range(N_STATE):
                y[i] = ynew[i]
    out[OUT_T] = t
    for i in range(3):
        out[OUT_POS + i] = y[i]
        out[OUT_VEL + i] = y[3 + i]
    out[OUT_F_MAX] = fmax
    out[OUT_STATUS] = status


@njit(cache=True, nogil=True, parallel=True)
def integrate_batch(kind, y0, pars, aero, aero_q, opening, wind_h, wind_ne, turbs,
                    trigger_kind, trigger_value, anchors, dt, t_max, out):
    """Fixed-step RK4 of every sample (rows of y0/pars/turbs/anchors), in parallel."""
    n = y0.shape[0]
    shared = turbs.shape[0] == 1
    for s in prange(n):
        turb = turbs[0] if shared else turbs[s]
        integrate_one(kind, y0[s].copy(), pars[s].copy(), aero, aero_q, opening, wind_h,
                      wind_ne, turb, trigger_kind, trigger_value, anchors[s], dt, t_max,
                      out[s])
