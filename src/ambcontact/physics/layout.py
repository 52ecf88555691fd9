"""Indices into the packed parameter arrays and the state vector.

The compiled kernels read parameters from two flat arrays: ``p`` (floats)
and ``ip`` (integers). Module-level integers are compile-time constants to
numba, so these names cost nothing at run time.

State vector (fixed frame, SI): rotor ``x, y, vx, vy`` always first; then,
at offsets stored in ``ip``, the TDB ``xB, yB, vxB, vyB`` (absent for a
rigid TDB), the PID integral states ``int x, int y`` and the derivative
filter states (nonlinear AMB only). Every block is a run of ``(x, y)``
pairs at even offsets: the integrator's rotating frame turns *every* pair
of the state by ``Omega t``, so each state must be one coordinate of a
planar pair.

The integrator (:mod:`ambcontact.engine.integrator`) reads none of these:
it evaluates the model ``(p, ip)`` through its evaluator
(:mod:`ambcontact.physics.models`), as it does the whole machine's arrays
(:mod:`.machine_layout`), and gets ``Omega``, the frame and the event
tolerance as arguments
(``docs/design.md#state-layout``, ``#integrator``).
"""

# --- float parameters p[...] ---
P_MASS = 0
P_SPEED = 1
P_UNB_FORCE = 2
P_UNB_COS = 3  # cos(phi_u)
P_UNB_ON = 4
P_WN = 5
P_XI = 6
P_GAP = 7
P_BIAS = 8
P_IMAX = 9
P_KMAG = 10
P_COS_POLE = 11
P_KP = 12
P_KI = 13
P_KD = 14
P_TAU_D = 15
P_TDB_MASS = 16
P_TDB_K = 17
P_TDB_C = 18
P_CLEARANCE = 19
P_ROTOR_RADIUS = 20
P_CONTACT_K = 21
P_CONTACT_C = 22
P_MU = 23
P_SLIP_REG = 24
P_AMBF_AMP = 25
P_AMBF_COS = 26  # cos(phi_AMB), from the key mark
P_AMBF_START = 27
P_AMBF_TIME = 28
P_WHIRL_RADIUS = 29
P_WHIRL_COS = 30  # cos(phi_TDB)
P_WHIRL_START = 31
P_WHIRL_TIME = 32
P_SEGMENT_START = 33  # start time of the current smooth segment (set by the integrator)
P_UNB_SIN = 34  # sin(phi_u)
P_AMBF_SIN = 35  # sin(phi_AMB)
P_WHIRL_SIN = 36  # sin(phi_TDB)
P_INV_MASS = 37  # 1 / m (divisions are the slow part of the kernels)
P_INV_TDB_MASS = 38  # 1 / m_B
N_PARAMS = 39

# --- integer parameters ip[...] ---
IP_AMB_MODEL = 0  # AMB_LINEAR or AMB_NONLINEAR
IP_CONTACT_LAW = 1  # LAW_*
IP_N_STATES = 2
IP_TDB = 3  # offset of the TDB block, -1 for a rigid TDB
IP_PID = 4  # offset of the PID integral block, -1 without
IP_FILTER = 5  # offset of the derivative filter block, -1 without
IP_FRAME = 6  # FRAME_ROTATING or FRAME_FIXED: the coordinates the integrator works in
N_IPARAMS = 7

AMB_LINEAR = 0
AMB_NONLINEAR = 1

# The integrator's coordinates. FRAME_ROTATING integrates every (x, y) pair
# of the state multiplied by e^{-i Omega t}, in which synchronous motion
# (a settled orbit, a steady rub) is constant.
FRAME_FIXED = 0
FRAME_ROTATING = 1

LAW_LINEAR = 0
LAW_HERTZ = 1
LAW_HUNT_CROSSLEY = 2

# --- rotor block of the state ---
X = 0
Y = 1
VX = 2
VY = 3
N_ROTOR = 4

# --- diagnostics columns: the order of physics.rhs.evaluate's return tuple ---
D_PENETRATION = 0
D_NORMAL_FORCE = 1
D_FRICTION_FORCE = 2
D_SLIP = 3
D_CONTACT_FX = 4
D_CONTACT_FY = 5
D_AMB_FX = 6
D_AMB_FY = 7
D_CURRENT_XP = 8
D_CURRENT_XM = 9
D_CURRENT_YP = 10
D_CURRENT_YM = 11
D_TDB_X = 12
D_TDB_Y = 13
D_TDB_VX = 14
D_TDB_VY = 15
D_BASE_X = 16
D_BASE_Y = 17
N_DIAGNOSTICS = 18
