"""Indices into the packed arrays of a whole machine (:mod:`.rhs`).

A machine is packed into four arrays (``docs/design.md#state-layout``):

``p`` (floats)
    A header (``P_*``), then one record per AMB (``A_*``, ``AMB_SIZE``
    slots), per TDB (``T_*``, ``TDB_SIZE``) and per unbalance (``U_*``,
    ``UNB_SIZE``), then each general controller's matrices.
``ip`` (integers)
    A header (``IP_*``), then per AMB ``IA_SIZE`` integers, per TDB
    ``IT_SIZE`` and per unbalance ``IU_SIZE``: where the station's floats
    start in ``p``, its rows in ``matrices`` and its states in ``y``; then
    per general controller ``IC_SIZE`` integers and the indices of the AMBs
    it drives.
``matrices`` (floats, ``n`` columns)
    Rows ``[0, n)`` the inverse mass matrix, ``[n, 2n)`` the damping
    matrix ``C``, ``[2n, 3n)`` the gyroscopic matrix per unit speed
    ``G``, ``[3n, 4n)`` the stiffness ``K``; then two rows per station,
    the map ``B`` from ``q`` to the station's ``(x, y)``.
``scratch`` (floats)
    ``[0, n)`` the generalised forces, ``[n, 2n)`` a work row, then the
    diagnostics of every AMB (``DA_*``) and TDB (``DT_*``), written at
    every evaluation with ``P_DIAGNOSTICS`` set (the output's); the
    integration's own evaluations write only the sensors' readings and
    the controllers' currents, which they read back.

State vector (fixed frame, SI), every block a run of ``(x, y)`` pairs so
that the rotating frame turns each: ``q`` (``n``, the rotor's
coordinates in pairs), ``q'`` (``n``), then per AMB the PID integrals
``(w_x, w_y)`` (if its integral gain is not 0) and the derivative
filters ``(v_x, v_y)`` (if its filter time is not 0), then per general
controller its states ``(z_j,x, z_j,y)`` for each ``j``, then per resilient
TDB its ring ``(x_B, y_B, vx_B, vy_B)``; then the scalars, which no frame
turns: per TDB the energy its friction has dissipated (J), per ball TDB
its race speed (rad/s) and cage angle (rad), the energy audit's integrals
(``AU_*``, J), and for a free
spin the key mark's angle ``phi`` (rad) and the spin speed ``Omega``
(rad/s). After the header and the records, ``p`` may hold the generalised
gravity force ``M T g`` (``n`` floats, at ``ip[IP_GRAVITY]``).
"""

# --- p header ---
P_SPEED = 0
P_SEGMENT_START = 1
P_AMBF_AMP = 2
P_AMBF_COS = 3
P_AMBF_SIN = 4
P_AMBF_START = 5
P_AMBF_TIME = 6
P_WHIRL_RADIUS = 7  # synchronous whirl of one TDB's base (housing)
P_WHIRL_COS = 8
P_WHIRL_SIN = 9
P_WHIRL_START = 10
P_WHIRL_TIME = 11
P_FAIL_TIME = 12  # AMB failure time t_f (inf: none); it acts from the segment starting there
P_FAIL_RATE = 13  # 2 / decay time: the failed magnet's force falls as exp(-rate (t - t_f));
#                   -1: at once
P_DRIVE_TORQUE = 14  # free spin: the drive torque (N m) ...
P_DRIVE_OFF = 15  # ... until this time (inf: always)
P_DRAG = 16  # free spin: viscous drag torque per unit speed c1 (N m s/rad)
P_INV_POLAR = 17  # free spin: 1 / polar inertia
P_RESTART_TIME = 18  # the failed AMBs restart from the segment starting here (inf: never)
P_SOFT_START = 19  # ... their force ramped in over this time (0: at once)
P_SHOCK_START = 20  # a half-sine base acceleration from here ...
P_SHOCK_DURATION = 21  # ... this long (0: none)
P_SHOCK_AX = 22  # its peak (m/s^2), fixed frame
P_SHOCK_AY = 23
P_FAIL_MODE = 24  # what fails: FAIL_* below
P_DIAGNOSTICS = 25  # 1: write every diagnostic into scratch; 0: only those the evaluation
#                     reads itself (the sensors, the controllers' currents): the integration
P_DRAG_CONSTANT = 26  # free spin: constant drag torque c0 (N m), against the spin ...
P_DRAG_SMOOTHING = 27  # ... its sign smoothed over this speed (rad/s)
P_DRAG_QUADRATIC = 28  # free spin: quadratic drag c2 (N m s^2/rad^2), torque c2 Omega |Omega|
N_HEADER = 29

# --- failure modes (P_FAIL_MODE) ---
FAIL_POWER = 0
FAIL_CONTROLLER = 1  # output zero, bias kept
FAIL_SENSOR = 2  # reads zero (lost)
FAIL_FROZEN = 3  # the controller's output held at its value at t_f (A_HELD_*)
FAIL_STUCK = 4  # the sensor reads its value at t_f (A_HELD_*), its rate zero

# --- p, one AMB record ---
A_KS = 0  # force-displacement factor (N/m)
A_KI = 1  # force-current factor (N/A)
A_KP = 2
A_KINT = 3
A_KD = 4
A_INV_TAU = 5  # 1 / derivative filter time (0: no filter)
A_IMAX = 6  # amplifier current limit (A)
A_KMAG = 7  # nonlinear: magnet constant k_m (N m^2/A^2)
A_BIAS = 8  # nonlinear: bias current i0 (A)
A_GAP = 9  # nonlinear: nominal air gap g0 (m)
A_COS_POLE = 10  # nonlinear: cos(pole angle)
A_FAIL_X = 11  # 1: the x axis fails at the failure time, 0: it does not
A_FAIL_Y = 12
A_HELD_X = 13  # FAIL_FROZEN: the current held (A); FAIL_STUCK: the reading held (m); set at t_f
A_HELD_Y = 14
AMB_SIZE = 15

# --- p, one TDB record ---
T_CLEARANCE = 0
T_INV_RING_MASS = 1  # 0: rigid ring
T_MOUNT_K = 2
T_MOUNT_C = 3
T_CONTACT_K = 4
T_CONTACT_C = 5
T_MU = 6
T_SLIP_REG = 7
T_JOURNAL_RADIUS = 8
T_RACE_RADIUS = 9  # ball: the race's bore, journal radius + clearance
T_INV_RACE_INERTIA = 10  # ball: 1 / polar inertia of the inner race
T_RACE_VISCOUS = 11  # ball: viscous drag torque per unit race speed
T_RACE_COULOMB = 12  # ball: Coulomb drag torque
T_BALL_K = 13  # ball: load-deflection constant of one ball, Q = K delta^1.5 (N/m^1.5)
T_BALLS = 14  # ball: number of balls
T_BALL_GAP = 15  # ball: half the diametral internal clearance
T_CAGE_RATIO = 16  # ball: cage speed over race speed
T_BALL_ALPHA = 17  # ball: Hunt-Crossley damping of each ball, Q = K d^1.5 (1 + alpha d')
T_RACE_DRAG_MODEL = 18  # ball: the race's drag, RACE_DRAG_* below
T_PITCH_DIAMETER = 19  # ball, Palmgren: pitch diameter d_m (m)
T_PALMGREN_F0 = 20  # ball, Palmgren: f_0 of M0
T_PALMGREN_VISCOSITY = 21  # ball, Palmgren: the lubricant's kinematic viscosity (m^2/s)
T_PALMGREN_Z = 22  # ball, Palmgren: z and y of f_1 = z (P_0 / C_0)^y ...
T_PALMGREN_Y = 23
T_STATIC_RATING = 24  # ball, Palmgren: ... C_0, the ball set's basic static rating (N)
TDB_SIZE = 25

# --- a ball TDB's race drag (T_RACE_DRAG_MODEL) ---
RACE_DRAG_CONSTANT = 0  # viscous c omega_r + Coulomb T_c, constants
RACE_DRAG_PALMGREN = 1  # Palmgren's M0 + M1 (physics.drag.palmgren_moment)

# --- p, one unbalance record ---
U_FORCE = 0  # m e Omega^2 (N)
U_COS = 1
U_SIN = 2
U_MASS_ECCENTRICITY = 3  # m e (kg m): a free spin's force is m e Omega^2 at the state's speed
U_ON = 4  # the time it steps in (s), a breakpoint; 0: from the start
UNB_SIZE = 5

# --- ip header ---
IP_N_Q = 0  # rotor coordinates n
IP_N_AMB = 1
IP_N_TDB = 2
IP_N_UNB = 3
IP_N_STATES = 4
IP_AMBF_ROW = 5  # first matrix row of the station of the synchronous AMB force, -1: none
IP_AMB_START = 6  # where the AMB records of ip begin
IP_TDB_START = 7
IP_UNB_START = 8
IP_DIAG = 9  # where the diagnostics begin in scratch
IP_WHIRL_TDB = 10  # index of the TDB whose base whirls, -1: none
IP_SPIN = 11  # state offset of the free spin's (phi, Omega), -1: the speed is P_SPEED
IP_GRAVITY = 12  # where the generalised gravity force (n floats) starts in p, -1: none
IP_AUDIT = 13  # state offset of the energy audit's integrals (AU_*), -1: none
IP_SHOCK = 14  # where the generalised forces of unit x and y accelerations (2n floats) start
#                in p, -1: no shock
IP_N_CTRL = 15  # general linear controllers (machine.controllers)
IP_CTRL_START = 16  # where their records of ip begin
IP_KIND_MINV = 17  # the shape of each rotor matrix (KIND_*): M^-1, C, G, K
IP_KIND_C = 18
IP_KIND_G = 19
IP_KIND_K = 20
N_IHEADER = 21

# --- the shape of a rotor matrix: its products skip what is exactly zero ---
KIND_ZERO = 0  # a rigid rotor's C and K
KIND_DIAGONAL = 1  # a reduced rotor's M^-1 (the identity) and K (modal)
KIND_DENSE = 2

# --- the energy audit's integrals (scalar states from ip[IP_AUDIT]) ---
AU_AMB = 0  # work of the AMB forces on the rotor (J)
AU_DRIVE = 1  # work of the drive: its torque (free spin), or what holds a held speed
AU_UNBALANCE = 2  # work of the unbalance forces
AU_DAMPING = 3  # energy the contacts', mounts' and rotor's own (structural) damping dissipated
AU_DRAG = 4  # energy the spin's drag (c0, c1 Omega, c2 Omega |Omega|) dissipated
AU_CAGE = 5  # work of the cages turning their loaded ball sets (the varying compliance)
AU_SHOCK = 6  # work of a base shock's inertial forces on the rotor and the rings
N_AUDIT = 7

# --- an AMB's model (IA_MODEL) and a contact's law (IT_LAW) ---
AMB_LINEAR = 0
AMB_NONLINEAR = 1
LAW_LINEAR = 0
LAW_HERTZ = 1
LAW_HUNT_CROSSLEY = 2

# --- ip, one AMB record ---
IA_P = 0  # start of its record in p
IA_ACTUATOR_ROW = 1
IA_SENSOR_ROW = 2
IA_INTEGRAL = 3  # state offset of (w_x, w_y), -1: none
IA_FILTER = 4  # state offset of (v_x, v_y), -1: none
IA_MODEL = 5  # AMB_LINEAR or AMB_NONLINEAR
IA_CONTROLLER = 6  # 1: a general controller sets its currents, -1: its own PID
IA_SIZE = 7

# --- ip, one general controller record: z' = A z + B s, i = -(C z + D s) per axis ---
IC_P = 0  # start of A (n x n), B (n x m), C (m x n), D (m x m), row-major, in p
IC_STATE = 1  # state offset of its states, pairs (z_j on x, z_j on y)
IC_N = 2  # states per axis n
IC_M = 3  # inputs and outputs m: the AMBs it drives
IC_AMBS = 4  # where the indices of its m AMBs start in ip
IC_SIZE = 5

# --- ip, one TDB record ---
IT_P = 0
IT_ROW = 1
IT_RING = 2  # state offset of the ring, -1: rigid
IT_LAW = 3  # contact law, LAW_*
IT_HEAT = 4  # state offset of the energy its friction has dissipated (a scalar)
IT_RACE = 5  # ball: state offset of (race speed, cage angle), -1: a bushing
IT_BALLS = 6  # ball: where in p the balls' directions in the cage start (cos, sin of 2 pi j / Z)
IT_SIZE = 7

# --- ip, one unbalance record ---
IU_P = 0
IU_ROW = 1
IU_SIZE = 2

# --- scratch diagnostics, per AMB ---
DA_FX = 0
DA_FY = 1
DA_IX = 2  # control current of the x axis (A), after the limit
DA_IY = 3
DA_I_XP = 4  # coil currents of the + and - magnets of each axis (nonlinear; 0 if linear)
DA_I_XM = 5
DA_I_YP = 6
DA_I_YM = 7
DA_SX = 8  # the sensor's reading (m), after a sensor failure
DA_SY = 9
N_DA = 10

# --- scratch diagnostics, per TDB ---
DT_PENETRATION = 0
DT_NORMAL = 1
DT_FRICTION = 2
DT_SLIP = 3
DT_FX = 4  # contact force on the rotor
DT_FY = 5
DT_X = 6  # rotor at the TDB plane
DT_Y = 7
DT_RING_X = 8
DT_RING_Y = 9
DT_BASE_X = 10  # the TDB's base (housing), moved by a TDB whirl
DT_BASE_Y = 11
DT_POWER = 12  # friction power dissipated at the contact (W)
N_DT = 13
