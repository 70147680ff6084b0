"""Integer layouts shared by the kernels and the layers above.

The kernels see a model as a float64 parameter vector ``P``, the engine settings as a float64
vector ``S``, and write one row of ``N_REC`` floats per stride.  The names here are the only
place where a position in those vectors is given a meaning.
"""

# ---------------------------------------------------------------- model families
FAMILY_CONSERVATIVE = 0  # eqs. (1)-(2): passive leg, free pivot, Cartesian stance
FAMILY_CLOCK = 1  # eqs. (3)-(4): damped leg swept at a constant rate, polar stance

# ---------------------------------------------------------------- leg-force kinds (compiled apart)
LAW_SPRING = 0  # k(phi) (l0(phi) - r): every rest-length and stiffness law, eq. (6)
LAW_PRBM = 1  # the pseudo-rigid-body C-leg, eqs. (6)-(10), (12)-(20) (rest length: c-leg-toe)
# (2 was a spring leg on the c-leg-toe rest length: LAW_SPRING's kernel serves it)
LAW_ELASTICA = 3  # the elastica C-leg in rolling contact: a table, two compliant directions

# ---------------------------------------------------------------- parameter vector P
P_FAMILY = 0
P_MASS = 1  # M, kg
P_GRAVITY = 2  # g, m/s^2 (magnitude; acceleration is -g along y)
P_DAMPING = 3  # b, N s/m
P_SWEEP_RATE = 4  # phi' = C1, rad/s
P_CENTRIPETAL = 5  # 1: exact r phi'^2 term, 0: eq. (4) as printed
P_DAMPING_MODE = 6  # DAMP_RADIAL or DAMP_VELOCITY
P_TD_ANGLE = 7  # phi0 (theta0), rad
P_REST_LENGTH = 8  # l0 of a constant-length leg, m
P_STIFFNESS = 9  # k (k0 of eq. 11), N/m
P_RADIUS = 10  # r_l, m
P_DECAY = 11  # C2 of eq. (11), dimensionless
P_ROLL_SPEED = 12  # foot slide speed in stance, m/s
P_REST_LAW = 13  # REST_CONSTANT or REST_CLEG
P_STIFF_LAW = 14  # STIFF_CONSTANT or STIFF_COSINE
P_LIFTOFF_RULE = 15  # LIFTOFF_REST_LENGTH or LIFTOFF_ZERO_FORCE
P_SWEEP_LIMIT = 16  # leg angle at which stance is ended, rad
P_AT_LIMIT = 17  # AT_LIMIT_LIFTOFF or AT_LIMIT_FAIL
P_LOW_APEX = 18  # LOW_APEX_FAIL or LOW_APEX_AT_APEX
P_GROUND_CLEARANCE = 19  # body height counted as reaching the ground, m
P_BENDING = 20  # E I of a PRBM C-leg, N m^2
P_DEFLECT = 21  # d: arc length hip -> point of deflection, m
P_TABLE_N = 22  # rows of the PRBM spline stored from P[N_P] on: (k, rho, K_Theta, rho'', K'')
P_EL_GRID = 23  # 9 floats: start, step, count of the elastica table's psi, d_r, d_t axes
# the PRBM law's leg-angle spline (the same slots: a leg has one law), rows after the table
P_PHI_START = 23  # first node, rad
P_PHI_STEP = 24  # node spacing, rad; the last node is phi = 0
P_PHI_N = 25  # nodes; rows (A, B, C, k_t, A', B', C', k_t') follow the curvature table
P_PHI_KNOT = 26  # every so many nodes from the first is a knot of the curvature table's spline
N_PHI_ROW = 8
P_FOOT_MOTION = 32  # FOOT_SLIDE (the study's constant slide speed) or FOOT_ROLL
P_EL_INV = 33  # 4 floats: 1 / step of the elastica table's psi, d_r, d_t axes, the node psi = 0
P_NATURAL_PERIOD = 37  # 2 pi sqrt(M / k) of the leg's nominal stiffness, s: the default step
N_P = 38

DAMP_RADIAL = 0
DAMP_VELOCITY = 1
REST_CONSTANT = 0
REST_CLEG = 1
REST_CLEG_TOE = 2  # rolls towards the toe until phi = 0, then stands on it
STIFF_CONSTANT = 0
STIFF_COSINE = 1
STIFF_PRBM = 2
STIFF_ELASTICA = 3
STIFF_LINEAR = 4  # k0 (1 + s (phi + phi0)): docs/extending.md's worked example
FOOT_SLIDE = 0  # the foot end slides at P_ROLL_SPEED, the chord turns at the sweep rate
FOOT_ROLL = 1  # rigid half circle rolling: the leg turns at the sweep rate, its chord at half
LIFTOFF_REST_LENGTH = 0
LIFTOFF_ZERO_FORCE = 1
AT_LIMIT_LIFTOFF = 0
AT_LIMIT_FAIL = 1
LOW_APEX_FAIL = 0
LOW_APEX_AT_APEX = 1

# ---------------------------------------------------------------- settings vector S
S_RTOL = 0
S_ATOL = 1
S_MAX_STEP = 2  # s; 0: the model's natural period over S_STEPS_PER_PERIOD
S_FIXED_STEP = 3  # > 0: fixed step, no error control (order studies)
S_EVENT_TOL = 4  # relative tolerance on event times
S_MAX_STEPS = 5  # integration steps allowed in one stride
S_MAX_STANCE_TIME = 6  # s
S_SAMPLE_DT = 7  # flight sampling interval of dense output, s
S_MAX_EVENT_ITER = 8
S_METHOD = 9  # METHOD_DP5 or METHOD_DOP853 (what the settings resolved; tags pick the code)
# the largest step is S_MAX_STEP where > 0, else P_NATURAL_PERIOD / S_STEPS_PER_PERIOD: the
# settings vector does not depend on the model, so models of one law share a compiled call
S_STEPS_PER_PERIOD = 10
N_S = 11

METHOD_DP5 = 0
METHOD_DOP853 = 1

# ---------------------------------------------------------------- stance state (kernel view)
# conservative: [x - x_foot, y, vx - v_slide, vy, W_spring, W_slide]
# clock-driven: [r, r', W_motor, W_damper, W_spring, W_slide]
# elastica C-leg (clock-driven): [X - O, Y, VX, VY, W_motor, W_damper]
N_STANCE = 6

# ---------------------------------------------------------------- stance guards
G_LIFTOFF = 0  # spring back at rest length (or leg force zero): stance ends normally
G_GROUND = 1  # body reaches the ground
G_SWEEP = 2  # leg angle reaches the sweep limit
N_GUARDS = 3

# ---------------------------------------------------------------- sections and phases
SECTION_APEX = 0
SECTION_TOUCHDOWN = 1
PHASE_FLIGHT = 0
PHASE_STANCE = 1

# ---------------------------------------------------------------- how stance ended
END_REST_LENGTH = 0  # spring back at its rest length
END_ZERO_FORCE = 1  # leg force fell to zero
END_SWEEP_LIMIT = 2  # leg reached the sweep limit while loaded, and was lifted
END_NOT_LOADED = 3  # leg was extending at touchdown: it never carried load

# -------------------------------------------------- outcomes (named in engine/outcomes.py)
OUT_STRIDE_LIMIT = 0
OUT_FELL = 1
OUT_OVER_ROTATED = 2
OUT_NO_LIFTOFF = 3
OUT_BACKWARDS = 4
OUT_NO_FLIGHT = 5
OUT_NO_TOUCHDOWN = 6
OUT_CHATTER = 7
OUT_SOLVER_FAILURE = 8
OUT_OVERLOADED = 9
OUT_NON_FINITE = 10  # a value overflowed to inf or NaN: the run stops before recording it

# ---------------------------------------------------------------- per-stride record
R_T_START = 0  # time the stride starts (apex, or touchdown for a touchdown section)
R_T_TD = 1
R_X_TD = 2
R_Y_TD = 3
R_VX_TD = 4  # before the touchdown reset
R_VY_TD = 5
R_FOOT_X = 6
R_PHI_TD = 7  # leg angle at touchdown (negative: foot ahead)
R_T_LO = 8
R_X_LO = 9
R_Y_LO = 10
R_VX_LO = 11
R_VY_LO = 12
R_PHI_LO = 13
R_R_LO = 14
R_T_APEX = 15
R_X_APEX = 16
R_Y_APEX = 17
R_VX_APEX = 18
R_E_TD_MINUS = 19  # body energy just before touchdown, J
R_E_TD_PLUS = 20  # just after the touchdown reset
R_E_LO = 21
R_E_APEX = 22
R_W_MOTOR = 23  # hip motor work in stance (continuous part), J
R_W_DAMPER = 24  # energy dissipated by the damper, J (>= 0)
R_W_SPRING = 25  # work of the spring force on the body, foot frame, J
R_W_SLIDE = 26  # work of the leg force through the sliding foot, J
R_U_LO = 27  # spring energy left in the leg at liftoff (lost), J
R_MAX_COMPRESSION = 28  # largest l0 - r, m: the cubic through each step's ends, at most
R_END_EVENT = 29  # END_* code
R_STEPS = 30  # accepted integration steps in the stride
R_X_FOOT_LO = 31
R_REJECTED = 32  # rejected integration steps in the stance
R_EVENT_ITER = 33  # iterations of the event locator in the stance
N_REC = 34

# ---------------------------------------------------------------- dense samples
D_T = 0
D_X = 1
D_Y = 2
D_VX = 3
D_VY = 4
D_PHASE = 5
D_FOOT_X = 6
N_DENSE = 7

# ---------------------------------------------------------------- final state
F_T = 0
F_X = 1
F_Y = 2
F_VX = 3
F_VY = 4
F_PHASE = 5
F_STEP = 6  # the stance step size to go on with (a run continued in chunks)
N_FINAL = 7
