"""Named slots of the float arrays the compiled touchdown kernel reads and writes.

The kernel (``simulate``) takes its parameters in flat float arrays, not NamedTuples, because
numba unboxes an array argument in a fraction of the time it takes to unbox a tuple field by
field (``simulate._step``). These module-level ints are compile-time constants to numba, so a
named slot costs nothing over a literal index. Layouts, each slot with unit and meaning (SI):

* ``G_*``: the run parameters ``_Run.g_par`` (set once per run, except ``G_THRUST``);
* ``TP_*``: the terrain parameters of ``Terrain.kernel_data`` (plane, grid, obstacle block);
* ``O_*``: the per-step outputs ``_Run.out`` (step scalars), then per leg a block of
  ``OUT_PER_LEG`` slots from ``OUT_LEG`` with the offsets ``LO_*``;
* ``T_*``: the running extremes and rest detection ``_Run.track`` (``simulate._track``);
* ``WM_*``, ``WV_*``, ``W3_*``, ``CT_*``, ``FR_*``: the rows of the step's scratch arrays
  (``simulate.Workspace``): matrices, generalised vectors, 3-vectors, the unilateral contact
  table (``unilateral_contact.solve_unilateral_into``) and the per-pad friction data.
"""

from __future__ import annotations

# --- run parameters g_par ------------------------------------------------------------------
G_DT = 0          # s: time step
G_GRAVITY = 1     # m s-2: gravitational acceleration (world -z)
G_M_PLATFORM = 2  # kg: platform mass (with the secondary-strut tubes, plant.py)
G_COM_PLATFORM = 3  # m: platform COM in the platform frame P, 3 slots
G_PAD_RADIUS = 6  # m: footpad radius (its rim meets the obstacle face)
G_PAD_SOLE = 7    # m: footpad thickness, pad joint to sole
G_K_N = 8         # N m-1: rigid-contact normal stiffness (TouchdownConfig.contact_stiffness)
G_C_N = 9         # N s m-1: its damping, critical on the lower strut + pad times contact_damping_ratio
G_K_T = 10        # N m-1: stick stiffness of the pad friction (friction_stiffness)
G_C_T = 11        # N s m-1: its damping, as G_C_N
G_MU = 12         # 1: pad friction coefficient (rigid or soil, or the caller's override)
G_ON_SOIL = 13    # 1 on granular soil (bendix_soil), 0 on rigid ground
G_MU_PS = 14      # 1: friction coefficient of the telescoping primary strut (eq. 3.8), 0 if off
G_V_REG = 15      # m s-1: regularisation speed of the strut friction (eq. 3.8)
G_K_STOP = 16     # N m-1: end stop of the deployed strut, ten times the honeycomb's elastic stiffness
G_M_TOTAL = 17    # kg: lander mass
G_ALPHA_ACC = 18  # 1: dt over the acceleration filter's time constant (first-order low-pass)
G_V_REG_WALL = 19  # m s-1: regularisation speed of the Coulomb friction on the obstacle face
G_C_PS = 20       # N s m-1: structural damping of the loaded honeycomb stack (strut_damping_ratio)
G_THETA = 21      # 1: theta of the linearly implicit step (1 Euler, 0.5 trapezoidal)
G_THRUST = 22     # N: main-engine thrust of this step (eq. 3.9), set per step by simulate._advance
G_REST_SPEED = 23  # m s-1: platform and pad speed below which the lander may be at rest
G_REST_RATE = 24  # rad s-1: platform rate below which the lander may be at rest
G_REST_HOLD = 25  # steps: how long both must hold
G_I_PLATFORM = 26  # kg m2: platform inertia about its COM in P, row-major 3 x 3, 9 slots
G_SIZE = 35

# --- terrain parameters tp (Terrain.kernel_data) -------------------------------------------
TP_GX = 0         # 1: dz/dx of the tilted plane
TP_GY = 1         # 1: dz/dy of the tilted plane
TP_X0 = 2         # m: x of grid node [0, 0]
TP_Y0 = 3         # m: y of grid node [0, 0]
TP_PIXEL = 4      # m: grid spacing
TP_NX = 5         # nodes along x (columns)
TP_NY = 6         # nodes along y (rows)
TP_HAS_GRID = 7   # 1 if a feature or DTM grid is added to the plane, else 0
TP_HAS_WALL = 8   # 1 if the obstacle block of the drop tests is present, else 0
TP_WALL_NORMAL = 9  # 1: unit normal of the block's face, pointing uphill towards the lander, 3 slots
TP_WALL_POINT = 12  # m: a point of the face on the ramp, 3 slots
TP_WALL_HEIGHT = 15  # m: face height perpendicular to the ramp
TP_BLOCK_RISE = 16  # m: vertical rise of the block's top over the ramp (height / cos S)
TP_PAD_RADIUS = 17  # m: pad radius (the top carries a pad whose rim overlaps it)
TP_RAMP_NORMAL = 18  # 1: unit normal of the tilted plane, pointing up, 3 slots
TP_BLOCK_DEPTH = 21  # m: extent of the block along the ramp downhill of its face
TP_PAD_SOLE = 22  # m: pad joint height above its sole (the top test locates the pad by its joint)
TP_SIZE = 23

# --- per-step outputs out: step scalars ----------------------------------------------------
O_DSTAB = 0       # m: stability distance at the start of the step (eq. 3.10)
O_DGC = 1         # m: ground clearance at the start of the step (eq. 3.11)
O_ACC = 2         # m s-2: magnitude of the filtered platform acceleration
O_ACC_VEC = 3     # m s-2: filtered platform acceleration, world, 3 slots (gravity excluded)
O_PAD_SPEED = 6   # m s-1: fastest pad joint at the start of the step
O_N_ACTIVE = 7    # pads with a positive ground force after the step
O_COM = 8         # m: system COM, world, 3 slots
O_TILT = 11       # rad: angle of the thrust axis from the vertical
O_N_SOLVES = 12   # linear solves of the step (cost diagnostics)
O_STROKE_MAX = 13  # m: largest primary stroke over the legs
O_EXT_MAX = 14    # m: largest secondary-strut extension
O_SHORT_MAX = 15  # m: largest secondary-strut shortening
O_SPEED = 16      # m s-1: platform speed after the step
O_RATE = 17       # rad s-1: platform rate after the step
OUT_LEG = 18      # first slot of the per-leg blocks
OUT_PER_LEG = 12
# --- per-step outputs out: offsets in a leg's block ----------------------------------------
LO_STROKE = 0     # m: primary stroke s_p (+ compression)
LO_F_PS = 1       # N: honeycomb force (+ compression)
LO_EXT = 2        # m: secondary-strut length change (+ tension), struts a, b: 2 slots
LO_F_SEC = 4      # N: secondary-strut force (+ tension), struts a, b: 2 slots
LO_F_N = 6        # N: pad normal force on the terrain
LO_F_WALL = 7     # N: pad force on the obstacle face
LO_PAD = 8        # m: pad joint position, world, 3 slots
LO_CONTACT = 11   # 1 if the pad carries a ground force, else 0

# --- running extremes track (simulate._track) ----------------------------------------------
T_STEP = 0        # steps taken
T_CONTACT = 1     # s: time of the first pad contact (NaN before)
T_DSTAB = 2       # m: minimum stability distance since first contact (eq. 6.12)
T_DGC = 3         # m: minimum ground clearance since first contact (eq. 6.13)
T_ACC = 4         # m s-2: peak filtered acceleration since first contact
T_SP = 5          # m: maximum primary stroke (eq. 6.14)
T_ST = 6          # m: maximum secondary-strut extension (eq. 6.15)
T_SC = 7          # m: maximum secondary-strut shortening (eq. 6.16)
T_TILT = 8        # rad: maximum tilt
T_REST_COUNT = 9  # steps the rest condition has held
T_REST = 10       # s: time from first contact to rest (NaN until at rest)
TRACK_SIZE = 11

# --- step workspace (simulate.Workspace): scratch the step's parts write, allocated once per run ---
# numba puts every temporary array on the heap (about 50-100 ns each), so the parts of simulate._step
# write into these preallocated rows instead. Units generalised (m or rad, kg or kg m2 by coordinate).
# The matrices mats (WM_SIZE, nv, nv):
WM_K = 0          # N m-1: tangent stiffness K of the force laws
WM_D = 1          # N s m-1: their damping D
WM_A = 2          # kg: step matrix M / theta + dt D + theta dt^2 K (+ the sticking pad friction)
WM_ACTIVE = 3     # kg: WM_A with the active contacts added, Cholesky-factored in place
WM_SIZE = 4
# --- the vectors vecs (WV_SIZE, nv) ---------------------------------------------------------
WV_TAU = 0        # N: generalised forces tau_n at (q_n, v_n)
WV_RHS_BASE = 1   # N s: right-hand side M v_n / theta + dt (D v_n + tau_n) (+ pad friction)
WV_W = 2          # N s, then m s-1: right-hand side with the active contacts, then the solution w
WV_V_NEW = 3      # m s-1: v_n+1
WV_ROW_A = 4      # 1: scratch Jacobian rows
WV_ROW_B = 5
WV_SIZE = 6
# --- the 3-vectors v3 (W3_SIZE, 3), world frame -------------------------------------------
W3_Z_UP = 0       # 1: world +z
W3_COM = 1        # kg m, then m: mass-weighted sum of the body COMs, then the system COM
W3_COM_P = 2      # m: platform COM
W3_COM_U = 3      # m: upper-tube COM of the current leg
W3_COM_L = 4      # m: lower-tube COM of the current leg
W3_KNEE = 5       # m: secondary-strut junction on the primary strut
W3_ATT = 6        # m: secondary-strut attachment on the platform
W3_E = 7          # 1: unit axis of the secondary strut, attachment to junction
W3_F_SEC = 8      # N: force of the secondary struts on the primary strut
W3_NRM = 9        # 1: terrain normal under the pad
W3_T1 = 10        # 1: tangents of a contact normal (kinematics.tangent_basis_into)
W3_T2 = 11
W3_SIZE = 12
# --- the contact table contacts (CT_SIZE, 2 n): pad i on the ground is column 2 i, on the obstacle
# face 2 i + 1 (unilateral_contact.solve_unilateral_into); flags are 1.0 / 0.0 -------------
CT_GAP = 0        # m: gap (< 0 penetrating)
CT_K = 1          # N m-1: stiffness
CT_C = 2          # N s m-1: damping
CT_F0 = 3         # N: soil force of the law at the step's start
CT_KIND = 4       # 0 rigid, 1 soil
CT_USED = 5       # 1 if the contact exists this step
CT_ON = 6         # 1 while active in the active-set iteration
CT_RELEASED = 7   # 1 once released in this solve (stays released)
CT_F = 8          # N: contact force after the solve (compression +)
CT_SIZE = 9
# --- the per-pad friction data fr (n, FR_SIZE); the tangent Jacobian rows are fr_rows[2 i], [2 i + 1]
FR_T1 = 0         # 1: tangents t1, t2 of the ground normal, 3 slots each
FR_T2 = 3
FR_U = 6          # m: stick-spring elongation along t1, t2 (pad - anchor), 2 slots
FR_SIZE = 8
