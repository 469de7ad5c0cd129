"""Index layout of the real-time model's state vector and parameter array.

State vector ``x`` (28 entries, SI):

====== ===================================================================
0-2    chassis CoG position X, Y, Z in the inertial frame [m]
3-5    chassis roll, pitch, yaw (ISO 8855 Cardan z-y-x) [rad]
6-8    chassis CoG velocity u, v, w in chassis axes [m/s]
9-11   chassis angular velocity p, q, r in chassis axes [rad/s]
12-13  front-left / front-right wheel travel s (chassis z, bump +) [m]
14-15  their rates [m/s]
16-19  wheel spin rates fl, fr, rl, rr, absolute, about the spin axes (forward rolling +) [rad/s]
20-23  tyre longitudinal carcass deflections u fl..rr [m] (transient slip kappa' = u / sigma_kappa)
24-27  tyre lateral carcass deflections v fl..rr [m] (transient slip alpha' = v / sigma_alpha)
28-33  only with hydro-pneumatic front struts: per strut fl, fr the piston-side and
       annulus-side gas temperatures [K] and the oil volume the levelling has added [m^3]
====== ===================================================================

A vehicle without struts has the first 28 states (:data:`N_STATES`), one with struts all 34
(:data:`N_STATES_STRUT`); :func:`n_states` reads which from a packed parameter array.

The parameter array ``p`` starts with fixed scalar slots (below), then holds
variable-length blocks (K&C tables, spring/damper tables, tyre packs,
vertical tyre curves, the road grid) whose offsets are stored in ``p`` itself.
Inputs that change during a run (rack, drive and brake torque, post
displacements) live in slots the stepping loop writes.  The host-input mode's slots
(``U_HOST`` ... ``U_NEXT_HOLD``) come last, so that the slots before them keep their places.
"""

from __future__ import annotations

N_STATES = 28
X_POS, X_ANG, X_VEL, X_OMG, X_S, X_SD, X_W, X_KAP, X_ALP = 0, 3, 6, 9, 12, 14, 16, 20, 24
#: the struts' states: 3 per front side (hydropneumatic.STATE_NAMES order)
X_STRUT = 28
N_STRUT_STATES = 6
N_STATES_STRUT = N_STATES + N_STRUT_STATES

#: human-readable names of the states, for the stability analyser
STATE_NAMES = (
    [
        "chassis X",
        "chassis Y",
        "chassis Z (heave)",
        "chassis roll",
        "chassis pitch",
        "chassis yaw",
        "chassis u (longitudinal velocity)",
        "chassis v (lateral velocity)",
        "chassis w (heave velocity)",
        "chassis roll rate",
        "chassis pitch rate",
        "chassis yaw rate",
        "front-left wheel travel",
        "front-right wheel travel",
        "front-left wheel travel rate",
        "front-right wheel travel rate",
    ]
    + [f"{w} wheel spin" for w in ("front-left", "front-right", "rear-left", "rear-right")]
    + [f"{w} tyre longitudinal relaxation" for w in ("front-left", "front-right", "rear-left", "rear-right")]
    + [f"{w} tyre lateral relaxation" for w in ("front-left", "front-right", "rear-left", "rear-right")]
    + [
        f"{w} strut {what}"
        for w in ("front-left", "front-right")
        for what in ("gas temperature (piston side)", "gas temperature (annulus side)", "oil volume")
    ]
)

# ---- scalar slots ------------------------------------------------------------
_names = [
    "G",
    "MC",
    "M_US",  # chassis mass, one front unsprung mass
    "IC",
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,  # 3x3 chassis inertia (row major)
    "D0",
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,  # 4 wheel centres rel. CoG (body)
    "IW",
    None,
    None,
    None,  # spin inertias
    "REF",
    None,
    None,  # chassis reference point rel. CoG
    "SEAT",
    None,
    None,  # seat point rel. CoG
    "FRONT_AXLE",
    None,
    None,  # front-axle ground point rel. CoG
    "DRIVE_SHARE",
    None,
    None,
    None,  # drive torque share fl..rr
    "BRAKE_SHARE",
    None,
    None,
    None,  # brake torque share fl..rr
    "COMBINED",
    "BRAKE_EPS",
    "U_RACK",
    "U_DRIVE",
    "U_BRAKE",
    "U_POST",
    None,
    None,
    None,  # inputs (posts fl, fr, rl, rr)
    "U_POSTV",
    None,
    None,
    None,  # post velocities [m/s]
    "U_RACK_PREV",
    "U_RACK_CMD",
    "U_RACK_T0",  # first-order hold of the rack
    "U_RACK_RATE",  # its rate [m/s]
    "KC_NT",
    "KC_NR",
    "KC_T0",
    "KC_DT",
    "KC_R0",
    "KC_DR",
    "KC_OFF",
    "SPR_N",
    "SPR_OFF",
    "DMP_N",
    "DMP_OFF",
    "TY_N",
    "TY_OFF",
    "VT_OFF",
    None,
    None,
    None,  # load-deflection table offsets fl..rr
    "TX",
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,
    None,  # tyre extras, 8 per wheel
    "ROAD_OFF",
    "ROAD_NX",
    "ROAD_NY",
    "ROAD_LEVEL",
    None,  # per contact layer (front, rear): 1 where every height is zero (the level road's path)
    "STRUT_ON",
    "STRUT_OFF",
    "STRUT_N",
    "STRUT_L0",
    None,  # struts: flag, packed block, design lengths
    "LV_OFF",
    "LV_MEM",
    None,
    None,
    None,
    "Q_LEVEL",
    None,  # levelling: params, (mode, timer) fl, fr, flows
    "U_LOAD",
    "LOAD_PT",
    None,
    None,  # external chassis load [N] and its point
    "STOP_OFF",
    "KC_EXTRAP",  # end stops' packed block; extrapolate K&C
    "M_US_DYN",
    None,  # front unsprung inertia fl, fr [kg]
    "M_US_CPL",
    None,  # its coupling with the chassis fl, fr [kg]
    "US_H",
    None,
    None,
    None,
    None,
    None,  # linkage angular momentum per travel fl, fr [kg m]
    # host-input mode (inputs from a host, e.g. an FMU's, instead of the driver and the schedule):
    # the flag, the hold period [s] of the rack's and the road's first-order hold, the road heights
    # under fl..rr held from (PREV) and towards (CMD), and the inputs waiting for the next step
    "U_HOST",
    "U_HOLD",
    "U_ROAD_PREV",
    None,
    None,
    None,
    "U_ROAD_CMD",
    None,
    None,
    None,
    "U_PENDING",
    "U_NEXT_RACK",
    "U_NEXT_DRIVE",
    "U_NEXT_BRAKE",
    "U_NEXT_ROAD",
    None,
    None,
    None,
    "U_NEXT_HOLD",
    # the brakes' static hold law: its damping rate [1/s] per unit spin inertia (0: the smoothed law)
    "BRAKE_HOLD",
    # the linkage's momentum per unit travel rate fl, fr [kg] (chassis axes): the travel's weight
    "US_P",
    None,
    None,
    None,
    None,
    None,
]
SLOTS: dict[str, int] = {}
for _i, _n in enumerate(_names):
    if _n is not None:
        SLOTS[_n] = _i
N_SCALARS = len(_names)

P_G = SLOTS["G"]
P_MC = SLOTS["MC"]
P_M_US = SLOTS["M_US"]
P_IC = SLOTS["IC"]
P_D0 = SLOTS["D0"]
P_IW = SLOTS["IW"]
P_REF = SLOTS["REF"]
P_SEAT = SLOTS["SEAT"]
P_FRONT_AXLE = SLOTS["FRONT_AXLE"]
P_DRIVE_SHARE = SLOTS["DRIVE_SHARE"]
P_BRAKE_SHARE = SLOTS["BRAKE_SHARE"]
P_COMBINED = SLOTS["COMBINED"]
P_BRAKE_EPS = SLOTS["BRAKE_EPS"]
P_U_RACK = SLOTS["U_RACK"]
P_U_DRIVE = SLOTS["U_DRIVE"]
P_U_BRAKE = SLOTS["U_BRAKE"]
P_U_POST = SLOTS["U_POST"]
P_U_POSTV = SLOTS["U_POSTV"]
P_U_RACK_PREV = SLOTS["U_RACK_PREV"]
P_U_RACK_CMD = SLOTS["U_RACK_CMD"]
P_U_RACK_T0 = SLOTS["U_RACK_T0"]
P_U_RACK_RATE = SLOTS["U_RACK_RATE"]
P_KC_NT = SLOTS["KC_NT"]
P_KC_NR = SLOTS["KC_NR"]
P_KC_T0 = SLOTS["KC_T0"]
P_KC_DT = SLOTS["KC_DT"]
P_KC_R0 = SLOTS["KC_R0"]
P_KC_DR = SLOTS["KC_DR"]
P_KC_OFF = SLOTS["KC_OFF"]
P_SPR_N = SLOTS["SPR_N"]
P_SPR_OFF = SLOTS["SPR_OFF"]
P_DMP_N = SLOTS["DMP_N"]
P_DMP_OFF = SLOTS["DMP_OFF"]
P_TY_N = SLOTS["TY_N"]
P_TY_OFF = SLOTS["TY_OFF"]
P_VT_OFF = SLOTS["VT_OFF"]
P_TX = SLOTS["TX"]
P_ROAD_OFF = SLOTS["ROAD_OFF"]
P_ROAD_NX = SLOTS["ROAD_NX"]
P_ROAD_NY = SLOTS["ROAD_NY"]
P_ROAD_LEVEL = SLOTS["ROAD_LEVEL"]
P_STRUT_ON = SLOTS["STRUT_ON"]
P_STRUT_OFF = SLOTS["STRUT_OFF"]
P_STRUT_N = SLOTS["STRUT_N"]
P_STRUT_L0 = SLOTS["STRUT_L0"]
P_LV_OFF = SLOTS["LV_OFF"]
P_LV_MEM = SLOTS["LV_MEM"]
P_Q_LEVEL = SLOTS["Q_LEVEL"]
P_U_LOAD = SLOTS["U_LOAD"]
P_LOAD_PT = SLOTS["LOAD_PT"]
P_STOP_OFF = SLOTS["STOP_OFF"]
P_KC_EXTRAP = SLOTS["KC_EXTRAP"]
P_M_US_DYN = SLOTS["M_US_DYN"]
P_M_US_CPL = SLOTS["M_US_CPL"]
P_US_H = SLOTS["US_H"]
P_US_P = SLOTS["US_P"]
P_U_HOST = SLOTS["U_HOST"]
P_U_HOLD = SLOTS["U_HOLD"]
P_U_ROAD_PREV = SLOTS["U_ROAD_PREV"]
P_U_ROAD_CMD = SLOTS["U_ROAD_CMD"]
P_U_PENDING = SLOTS["U_PENDING"]
P_U_NEXT_RACK = SLOTS["U_NEXT_RACK"]
P_U_NEXT_DRIVE = SLOTS["U_NEXT_DRIVE"]
P_U_NEXT_BRAKE = SLOTS["U_NEXT_BRAKE"]
P_U_NEXT_ROAD = SLOTS["U_NEXT_ROAD"]
P_U_NEXT_HOLD = SLOTS["U_NEXT_HOLD"]
P_BRAKE_HOLD = SLOTS["BRAKE_HOLD"]
#: the host's inputs in the order a host writes them (:func:`offhighway.realtime.stepper.put_host_inputs`):
#: rack [m], drive torque [N m], brake torque [N m], road heights fl, fr, rl, rr [m], hold period [s]
N_HOST_INPUTS = 8


def n_states(p) -> int:
    """How many states the model packed in ``p`` has (34 with struts, else 28)."""
    return N_STATES_STRUT if p[P_STRUT_ON] != 0.0 else N_STATES


#: K&C quantities the model reads, in block order (per cell: 16 monomial coefficients each)
KC_QUANTITIES = ("toe", "camber", "wc_dx", "wc_dy", "damper_length", "damper_rate", "caster")
Q_TOE, Q_CAMBER, Q_WCDX, Q_WCDY, Q_DLEN, Q_DRATE, Q_CASTER = range(7)
N_KC_Q = len(KC_QUANTITIES)
