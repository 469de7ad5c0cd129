"""The hydro-pneumatic strut: one lumped force element, compiled, for any model that moves it.

Per strut (one side), SI units, compression ``x`` [m] positive in bump from the design position
(``x = L_design - L`` of the strut length), compression rate ``v`` [m/s]:

* **cylinder**: piston diameter ``d_p`` (area ``A_p``) and, for a double-acting strut, rod
  diameter ``d_r`` (annulus area ``A_a = pi (d_p^2 - d_r^2) / 4``).  The push-apart force is
  ``F = p_cyl A_p - p_ann A_a + F_friction(v)``;
* **gas accumulators** (piston side; annulus side when double-acting): nitrogen precharged to
  ``p_0`` at ``T_0`` in the accumulator volume ``V_0``, ideal gas (``p V = m R T`` with
  ``m R = p_0 V_0 / T_0``; no real-gas correction: below ~200 bar nitrogen's compressibility
  factor is within ~5 % of 1).  The gas temperature is a **state** relaxing to the wall
  temperature with the thermal time constant ``tau`` (Pourmovahed and Otis' model):
  ``dT/dt = (T_w - T) / tau - (gamma - 1) T (dV/dt) / V`` -- isothermal well below
  ``1 / (2 pi tau)``, adiabatic (``p V^gamma``) well above;
* **oil incompressible**: the gas volumes follow the strut kinematically,
  ``V_gp = V_gp,design - A_p x - V_oil`` and ``V_ga = V_ga,design + A_a x`` (``V_oil`` [m^3]
  the oil the levelling has added since the design state, a **state**).  The oil column's own
  stiffness ``beta A_p^2 / V_oil,cyl`` (effective bulk modulus with the hoses) is an order of
  magnitude above the gas spring's: its mode lies above ~40 Hz, beyond a 10 ms real-time step,
  so it enters only :func:`static_report` (the series stiffness), not the dynamics;
* **damping**: between each cylinder chamber and its accumulator an orifice block: a fixed
  orifice with different bump and rebound areas (blended smoothly through zero flow) and a
  check valve per direction opening (C1 ramp) above its cracking pressure.  Each orifice obeys
  the smooth laminar-turbulent law ``Q = C_d A sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4)``:
  ``Q = C_d A sqrt(2 |dp| / rho)`` when turbulent, linear in ``dp`` below the transition
  pressure ``dp_t``.  The flow is fixed by the kinematics (``Q_p = A_p v + Q_level``,
  ``Q_a = -A_a v``); the pressure drop is the law's inverse (Newton, monotonic);
* **seal friction**, Stribeck-type and smooth:
  ``F_f = (F_c + (F_s - F_c) exp(-(v/v_s)^2)) tanh(v / v_eps) + c_v v``;
* **end stops**: beyond the bump (rebound) stroke an elastic stop of ``end_stop_rate`` [N/m]
  pushes back (a rubber buffer; linear, so the real-time step still resolves it);
* **levelling**: a digital ride-height controller (sampled with the driver, see
  :func:`levelling_step`) fills oil at ``Q_pump`` or drains at ``Q_drain`` when the
  compression error leaves the dead band for longer than a delay, and stops inside the
  (smaller) hysteresis band.

States per strut: ``(T_gp, T_ga, V_oil)`` (:data:`STATE_NAMES`).

The strut lives in sibling modules, named together here (the public path): its tables
(:mod:`.hydro_tables`: states, parameters with units and ranges, packed slots, outputs), the value
(:mod:`.hydro_strut`: :class:`HydroStrut`, :class:`OrificeBlock`), the compiled law
(:mod:`.hydro_kernel`), the vehicle file's table (:mod:`.hydro_parse`, which registers the law) and
the static report (:mod:`.hydro_report`).
"""

from __future__ import annotations

# the public path of every name of the strut's modules
from .hydro_tables import (
    I_A_A,
    I_A_AB,
    I_A_AR,
    I_A_CVB_A,
    I_A_CVB_P,
    I_A_CVR_A,
    I_A_CVR_P,
    I_A_P,
    I_CD,
    I_CV_W,
    I_C_V,
    I_DIR_DP,
    I_DOUBLE,
    I_DPT,
    I_F_C,
    I_F_S,
    I_GAMMA,
    I_K_STOP,
    I_MR_A,
    I_MR_P,
    I_P_AB,
    I_P_AR,
    I_P_CVB_A,
    I_P_CVB_P,
    I_P_CVR_A,
    I_P_CVR_P,
    I_RHO,
    I_TAU,
    I_T_WALL,
    I_VG_A,
    I_VG_P,
    I_V_EPS,
    I_V_ST,
    I_X_BUMP,
    I_X_REB,
    LEVEL_DRAIN,
    LEVEL_FILL,
    LEVEL_OFF,
    N_OUT,
    N_PARAMS,
    N_STATES,
    ORIFICE_RANGES,
    OUTPUTS,
    PARAMETER_DOCS,
    PARAMETER_RANGES,
    S,
    STATE_NAMES,
    STATE_UNITS,
)
from .hydro_strut import HydroStrut, OrificeBlock, levelling_params
from .hydro_kernel import (
    end_stop_force,
    friction_force,
    levelling_step,
    orifice_flow,
    orifice_flow_slope,
    orifice_pressure_drop,
    strut_eval,
    strut_step,
)
from .hydro_report import corner_rate, ride_frequency, static_report
from .hydro_parse import ORIFICE_UNITS, STRUT_TYPE, strut_from_dict

__all__ = [
    "STRUT_TYPE",
    "HydroStrut",
    "I_A_A",
    "I_A_AB",
    "I_A_AR",
    "I_A_CVB_A",
    "I_A_CVB_P",
    "I_A_CVR_A",
    "I_A_CVR_P",
    "I_A_P",
    "I_CD",
    "I_CV_W",
    "I_C_V",
    "I_DIR_DP",
    "I_DOUBLE",
    "I_DPT",
    "I_F_C",
    "I_F_S",
    "I_GAMMA",
    "I_K_STOP",
    "I_MR_A",
    "I_MR_P",
    "I_P_AB",
    "I_P_AR",
    "I_P_CVB_A",
    "I_P_CVB_P",
    "I_P_CVR_A",
    "I_P_CVR_P",
    "I_RHO",
    "I_TAU",
    "I_T_WALL",
    "I_VG_A",
    "I_VG_P",
    "I_V_EPS",
    "I_V_ST",
    "I_X_BUMP",
    "I_X_REB",
    "LEVEL_DRAIN",
    "LEVEL_FILL",
    "LEVEL_OFF",
    "N_OUT",
    "N_PARAMS",
    "N_STATES",
    "ORIFICE_RANGES",
    "ORIFICE_UNITS",
    "OUTPUTS",
    "OrificeBlock",
    "PARAMETER_DOCS",
    "PARAMETER_RANGES",
    "S",
    "STATE_NAMES",
    "STATE_UNITS",
    "corner_rate",
    "end_stop_force",
    "friction_force",
    "levelling_params",
    "levelling_step",
    "orifice_flow",
    "orifice_flow_slope",
    "orifice_pressure_drop",
    "ride_frequency",
    "static_report",
    "strut_eval",
    "strut_from_dict",
    "strut_step",
]
