"""State and parameter layouts of the descent models: the only place indices are written.

The 9-DOF state (20 numbers, 18 independent) is the hinge (confluence point) position and
velocity in NED, the payload and canopy attitudes as scalar-first unit quaternions (body to
NED) and their body rates in their own body axes. The reduced 6-DOF and 3-DOF models use the
same layout (they slave or ignore the entries they do not integrate), so every model shares one
result type.

The parameter vector ``par`` carries per-sample scalars into the compiled kernels; its indices
are the ``P_*`` constants below (numba reads them as compile-time constants).
"""

from __future__ import annotations

__all__ = ["LABELS", "N_PAR", "N_STATE", "POS", "Q_CAN", "Q_PAY", "VEL", "W_CAN", "W_PAY"]

POS = slice(0, 3)      # hinge position, NED [m]
VEL = slice(3, 6)      # hinge velocity, NED [m/s]
Q_PAY = slice(6, 10)   # payload attitude quaternion (w, x, y, z), body w -> NED
Q_CAN = slice(10, 14)  # canopy attitude quaternion, body s -> NED
W_PAY = slice(14, 17)  # payload body rates, payload axes [rad/s]
W_CAN = slice(17, 20)  # canopy body rates, canopy axes [rad/s]
N_STATE = 20

LABELS = (
    "north_m", "east_m", "down_m",
    "v_north_m_s", "v_east_m_s", "v_down_m_s",
    "q_pay_w", "q_pay_x", "q_pay_y", "q_pay_z",
    "q_can_w", "q_can_x", "q_can_y", "q_can_z",
    "p_pay_rad_s", "q_pay_rad_s", "r_pay_rad_s",
    "p_can_rad_s", "q_can_rad_s", "r_can_rad_s",
)

# Integer offsets used inside the kernels (same numbers as the slices above).
I_POS = 0
I_VEL = 3
I_QW = 6
I_QS = 10
I_WW = 14
I_WS = 17

# --- parameter vector layout -------------------------------------------------------------
P_MS = 0            # canopy + lines mass [kg]
P_IS_T = 1          # canopy transverse inertia about its CG (mesh or Eq. (20)) [kg m2]
P_IS_A = 2          # canopy axial inertia about its CG [kg m2]
P_LS = 3            # canopy CG -> hinge distance along z_s [m]
P_ZC = 4            # canopy CG -> apparent-mass centre along z_s [m]
P_MA_AX = 5         # axial apparent mass / air density at full inflation [m3]
P_MA_LAT = 6        # lateral apparent mass / air density [m3]
P_JA_T = 7          # transverse apparent inertia about the apparent centre / density [m5]
P_JA_A = 8          # axial apparent inertia / density [m5]
P_MW = 9            # payload mass [kg]
P_IW_T = 10         # payload transverse inertia about its CG, seed Eq. (10) [kg m2]
P_IW_A = 11         # payload axial inertia [kg m2]
P_LW = 12           # payload CG -> hinge distance (along -z_w) [m]
P_HW = 13           # payload cylinder height [m]
P_RW = 14           # payload cylinder radius [m]
P_S0 = 15           # canopy reference area S0 [m2]
P_D0 = 16           # canopy reference length D0 [m]
P_CDA_AX = 17       # payload axial drag area C_a pi r^2 (0 = payload aero off) [m2]
P_CDA_CR = 18       # payload cross-flow drag area C_c 2 r h (0 = off) [m2]
P_G = 19            # gravity [m/s2]
P_RHO_G = 20        # air density at the ground [kg/m3]
P_ATM_A = 21        # lapse rate / ground temperature [1/m] (0: uniform density)
P_ATM_E = 22        # density exponent g/(R L) - 1 [-] (0: uniform density)
P_Z0 = 23           # wind log-law roughness length [m]
P_T_LS = 24         # time of line stretch [s] (set at the event)
P_T_FILL = 25       # filling time n D0 / V at line stretch [s] (set at the event)
P_TAU_MAX = 26      # last t/t_fill of the opening table [-]
P_Z_CT = 27         # C_T perturbation in units of the table's 1-sigma [-]
P_Z_CN = 28         # C_N perturbation [-]
P_Z_CM = 29         # C_m perturbation [-]
P_Z_OPEN = 30       # opening drag-area perturbation [-]
P_MUNK = 31         # 1: the static C_m contains the steady Munk couple (subtract it)
P_MODEL = 32        # 0: 9-DOF, 1: 6-DOF (locked hinge), 2: 9-DOF with the hinge held fixed
P_QGAIN = 33        # quaternion norm-restoring gain [1/s]
P_TURB_DH = 34      # altitude step of the turbulence grid [m] (0: no turbulence)
P_FILL_N = 35       # fill constant n [-]
P_ZA = 36           # canopy CG -> aerodynamic reference point (inflated cap centroid) along z_s [m]
N_PAR = 37

MODEL_9DOF = 0
MODEL_6DOF = 1
MODEL_FIXED_HINGE = 2
