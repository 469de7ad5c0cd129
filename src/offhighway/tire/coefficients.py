"""Magic Formula 5.2 (PAC2002) and 6.1/6.2 coefficient table: names, groups, defaults, meaning.

:data:`COEFFICIENTS` holds every coefficient either version reads; :data:`MF6_ONLY` names those
only MF 6.x evaluates (a 5.2 file's value for them is read, checked, and not used), and
:data:`MF6_DEFAULTS` the few whose MF 6.x default is not 0 or 1 (``PKY4`` 2 and ``QSY7`` 1: with
them a 6.x file without those terms has the MF 5.2 load dependence of Kya and My).

Defaults for coefficients a file does not give follow MF-Tyre's convention:

* scaling factors (``L*``) default to 1;
* Magic Formula coefficients (``P*``, ``Q*``, ``R*``, ``S*``) default to 0, so a
  missing group switches its effect off (missing ``RBX1``/``RCX1``: no
  combined-slip reduction of Fx; missing ``PTX*``: no longitudinal relaxation
  length -- see :meth:`offhighway.tire.Tire.relaxation_lengths` for the floor);
* model settings: ``LONGVL`` 16.7 m/s, ``VXLOW`` 1 m/s, ``USE_MODE`` 4,
  ``TYRESIDE`` ``'LEFT'``;
* effective rolling radius: ``BREFF`` 8.4, ``DREFF`` 0.27, ``FREFF`` 0.07
  (typical radial-tyre values as found in MF-Tyre example files);
* enveloping contact (MF-Swift names): ``ELLIPS_SHIFT`` 0.8, ``ELLIPS_LENGTH``
  1.0, ``ELLIPS_HEIGHT`` 1.0, ``ELLIPS_ORDER`` 1.8, ``ELLIPS_MAX_STEP``
  0.025 m; ``Q_A1``/``Q_A2`` absent: the contact half length is the geometric
  chord ``sqrt(2 R0 rho - rho^2)``.

``FNOMIN`` and ``UNLOADED_RADIUS`` are required; ``VERTICAL_STIFFNESS`` is
required unless a ``[DEFLECTION_LOAD_CURVE]`` is given.

:data:`VALIDITY_ROWS` (by name: :data:`VALIDITY`) holds the plausibility limits of the values
a file may give, :data:`VALIDITY_RULES` the rules between them (``docs/tire.md``, "Validity of
file values").
"""

from __future__ import annotations

#: (group, name, default, meaning); groups follow the .tir sections
COEFFICIENTS: list[tuple[str, str, float, str]] = []


def _add(group: str, default: float, spec: str) -> None:
    for item in spec.strip().splitlines():
        name, _, doc = item.strip().partition(" ")
        COEFFICIENTS.append((group, name, default, doc.strip()))


_add(
    "SCALING_COEFFICIENTS",
    1.0,
    """
LFZO nominal (rated) load
LCX Fx shape factor
LMUX Fx peak friction coefficient
LEX Fx curvature factor
LKX Fx slip stiffness
LHX Fx horizontal shift
LVX Fx vertical shift
LGAX camber for Fx
LCY Fy shape factor
LMUY Fy peak friction coefficient
LEY Fy curvature factor
LKY Fy cornering stiffness
LHY Fy horizontal shift
LVY Fy vertical shift
LGAY camber for Fy
LTR peak of pneumatic trail
LRES offset of residual torque
LGAZ camber for Mz
LXAL alpha influence on Fx
LYKA kappa influence on Fy
LVYKA kappa induced Fy
LS moment arm of Fx
LSGKP relaxation length of Fx
LSGAL relaxation length of Fy
LGYR gyroscopic torque
LMX overturning couple
LVMX Mx vertical shift
LMY rolling resistance torque
""",
)
_add(
    "LONGITUDINAL_COEFFICIENTS",
    0.0,
    """
PCX1 shape factor Cfx
PDX1 longitudinal friction Mux at Fznom
PDX2 variation of friction Mux with load
PDX3 variation of friction Mux with camber squared
PEX1 longitudinal curvature Efx at Fznom
PEX2 variation of curvature Efx with load
PEX3 variation of curvature Efx with load squared
PEX4 factor in curvature Efx while driving
PKX1 longitudinal slip stiffness Kfx/Fz at Fznom
PKX2 variation of slip stiffness Kfx/Fz with load
PKX3 exponent in slip stiffness Kfx/Fz with load
PHX1 horizontal shift Shx at Fznom
PHX2 variation of shift Shx with load
PVX1 vertical shift Svx/Fz at Fznom
PVX2 variation of shift Svx/Fz with load
RBX1 slope factor for combined slip Fx reduction
RBX2 variation of slope Fx reduction with kappa
RCX1 shape factor for combined slip Fx reduction
REX1 curvature factor of combined Fx
REX2 curvature factor of combined Fx with load
RHX1 shift factor for combined slip Fx reduction
PTX1 relaxation length SigKap0/Fz at Fznom
PTX2 variation of SigKap0/Fz with load
PTX3 variation of SigKap0/Fz with exponent of load
""",
)
_add(
    "OVERTURNING_COEFFICIENTS",
    0.0,
    """
QSX1 lateral force induced overturning moment
QSX2 camber induced overturning couple
QSX3 Fy induced overturning couple
""",
)
_add(
    "LATERAL_COEFFICIENTS",
    0.0,
    """
PCY1 shape factor Cfy
PDY1 lateral friction Muy
PDY2 variation of friction Muy with load
PDY3 variation of friction Muy with squared camber
PEY1 lateral curvature Efy at Fznom
PEY2 variation of curvature Efy with load
PEY3 zero order camber dependency of curvature Efy
PEY4 variation of curvature Efy with camber
PKY1 maximum value of stiffness Kfy/Fznom
PKY2 load at which Kfy reaches maximum value
PKY3 variation of Kfy/Fznom with camber
PHY1 horizontal shift Shy at Fznom
PHY2 variation of shift Shy with load
PHY3 variation of shift Shy with camber
PVY1 vertical shift Svy/Fz at Fznom
PVY2 variation of shift Svy/Fz with load
PVY3 variation of shift Svy/Fz with camber
PVY4 variation of shift Svy/Fz with camber and load
RBY1 slope factor for combined Fy reduction
RBY2 variation of slope Fy reduction with alpha
RBY3 shift term for alpha in slope Fy reduction
RCY1 shape factor for combined Fy reduction
REY1 curvature factor of combined Fy
REY2 curvature factor of combined Fy with load
RHY1 shift factor for combined Fy reduction
RHY2 shift factor for combined Fy reduction with load
RVY1 kappa induced side force Svyk/Muy*Fz at Fznom
RVY2 variation of Svyk/Muy*Fz with load
RVY3 variation of Svyk/Muy*Fz with camber
RVY4 variation of Svyk/Muy*Fz with alpha
RVY5 variation of Svyk/Muy*Fz with kappa
RVY6 variation of Svyk/Muy*Fz with atan(kappa)
PTY1 peak value of relaxation length SigAlp0/R0
PTY2 value of Fz/Fznom where SigAlp0 is extreme
""",
)
_add(
    "ROLLING_COEFFICIENTS",
    0.0,
    """
QSY1 rolling resistance torque coefficient
QSY2 rolling resistance torque depending on Fx
QSY3 rolling resistance torque depending on speed
QSY4 rolling resistance torque depending on speed^4
""",
)
_add(
    "ALIGNING_COEFFICIENTS",
    0.0,
    """
QBZ1 trail slope factor for trail Bpt at Fznom
QBZ2 variation of slope Bpt with load
QBZ3 variation of slope Bpt with load squared
QBZ4 variation of slope Bpt with camber
QBZ5 variation of slope Bpt with absolute camber
QBZ9 slope factor Br of residual torque Mzr
QBZ10 slope factor Br of residual torque Mzr (times By Cy)
QCZ1 shape factor Cpt for pneumatic trail
QDZ1 peak trail Dpt = Dpt*(Fz/Fznom*R0)
QDZ2 variation of peak Dpt with load
QDZ3 variation of peak Dpt with camber
QDZ4 variation of peak Dpt with camber squared
QDZ6 peak residual torque Dmr = Dmr/(Fz*R0)
QDZ7 variation of peak factor Dmr with load
QDZ8 variation of peak factor Dmr with camber
QDZ9 variation of peak factor Dmr with camber and load
QEZ1 trail curvature Ept at Fznom
QEZ2 variation of curvature Ept with load
QEZ3 variation of curvature Ept with load squared
QEZ4 variation of curvature Ept with sign of Alpha-t
QEZ5 variation of Ept with camber and sign Alpha-t
QHZ1 trail horizontal shift Sht at Fznom
QHZ2 variation of shift Sht with load
QHZ3 variation of shift Sht with camber
QHZ4 variation of shift Sht with camber and load
SSZ1 nominal value of s/R0: effect of Fx on Mz
SSZ2 variation of distance s/R0 with Fy/Fznom
SSZ3 variation of distance s/R0 with camber
SSZ4 variation of distance s/R0 with load and camber
QTZ1 gyration torque constant
""",
)

# ---------------------------------------------------------------- MF 6.1 / 6.2 only
_N_BEFORE_MF6 = len(COEFFICIENTS)
_add(
    "SCALING_COEFFICIENTS",
    1.0,
    """
LKYC camber force stiffness
LKZC camber torque stiffness
""",
)
_add(
    "LONGITUDINAL_COEFFICIENTS",
    0.0,
    """
PPX1 linear influence of inflation pressure on longitudinal slip stiffness
PPX2 quadratic influence of inflation pressure on longitudinal slip stiffness
PPX3 linear influence of inflation pressure on peak longitudinal friction
PPX4 quadratic influence of inflation pressure on peak longitudinal friction
RBX3 influence of camber on stiffness for Fx combined
""",
)
_add(
    "OVERTURNING_COEFFICIENTS",
    0.0,
    """
QSX4 mixed load lateral force and camber on Mx
QSX5 load effect on Mx with lateral force and camber
QSX6 B-factor of load with Mx
QSX7 camber with load on Mx
QSX8 lateral force with load on Mx
QSX9 B-factor of lateral force with load on Mx
QSX10 vertical force with camber on Mx
QSX11 B-factor of vertical force with camber on Mx
QSX12 camber squared induced overturning moment
QSX13 lateral force induced overturning moment
QSX14 lateral force induced overturning moment with camber
PPMX1 influence of inflation pressure on overturning moment
""",
)
_add(
    "LATERAL_COEFFICIENTS",
    0.0,
    """
PEY5 variation of curvature Efy with camber squared
PKY4 curvature of stiffness Kfy
PKY5 peak stiffness variation with camber squared
PKY6 Fy camber stiffness factor
PKY7 vertical load dependency of camber stiffness
PPY1 influence of inflation pressure on cornering stiffness
PPY2 influence of inflation pressure on the load at which Kfy peaks
PPY3 linear influence of inflation pressure on lateral peak friction
PPY4 quadratic influence of inflation pressure on lateral peak friction
PPY5 influence of inflation pressure on camber stiffness
RBY4 influence of camber on stiffness of Fy combined
""",
)
_add(
    "ROLLING_COEFFICIENTS",
    0.0,
    """
QSY5 rolling resistance torque depending on camber squared
QSY6 rolling resistance torque depending on load and camber squared
QSY7 rolling resistance torque coefficient load dependency (exponent)
QSY8 rolling resistance torque coefficient pressure dependency (exponent)
""",
)
_add(
    "ALIGNING_COEFFICIENTS",
    0.0,
    """
QDZ10 variation of peak factor Dmr with camber squared
QDZ11 variation of Dmr with camber squared and load
PPZ1 effect of inflation pressure on length of pneumatic trail
PPZ2 influence of inflation pressure on residual aligning torque
""",
)
_add(
    "VERTICAL",
    0.0,
    """
PFZ1 pressure effect on vertical stiffness
""",
)
_add(
    "STRUCTURAL",
    0.0,
    """
PCFX1 overall longitudinal stiffness: vertical deflection dependency, linear term
PCFX2 overall longitudinal stiffness: vertical deflection dependency, quadratic term
PCFX3 overall longitudinal stiffness: pressure dependency
PCFY1 overall lateral stiffness: vertical deflection dependency, linear term
PCFY2 overall lateral stiffness: vertical deflection dependency, quadratic term
PCFY3 overall lateral stiffness: pressure dependency
""",
)
#: the coefficients only MF 6.x evaluates
MF6_ONLY: frozenset[str] = frozenset(c[1] for c in COEFFICIENTS[_N_BEFORE_MF6:])
#: the MF 5.2 coefficients MF 6.x does not use (its camber terms are LKYC/LKZC and PKY6/PKY7)
MF52_ONLY: frozenset[str] = frozenset(("LGAX", "LGAY", "LGAZ", "PHY3"))
#: MF 6.x defaults that are neither 0 (MF coefficients) nor 1 (scaling factors): a 6.x file
#: without them keeps MF 5.2's sin(2 atan(.)) cornering stiffness and My proportional to Fz
MF6_DEFAULTS: dict[str, float] = {"PKY4": 2.0, "QSY7": 1.0}
#: MF 6.x coefficients that carry the inflation pressure (one of them non-zero needs NOMPRES)
PRESSURE_COEFFICIENTS: tuple[str, ...] = (
    "PPX1",
    "PPX2",
    "PPX3",
    "PPX4",
    "PPY1",
    "PPY2",
    "PPY3",
    "PPY4",
    "PPY5",
    "PPZ1",
    "PPZ2",
    "PPMX1",
    "PFZ1",
    "QSY8",
    "PCFX3",
    "PCFY3",
)
#: MF 6.x operating conditions and structural stiffnesses (SI: Pa, N/m): name -> section
MF6_SETTINGS: dict[str, str] = {
    "INFLPRES": "OPERATING_CONDITIONS",
    "NOMPRES": "OPERATING_CONDITIONS",
    "PRESMIN": "INFLATION_PRESSURE_RANGE",
    "PRESMAX": "INFLATION_PRESSURE_RANGE",
    "LONGITUDINAL_STIFFNESS": "STRUCTURAL",
    "LATERAL_STIFFNESS": "STRUCTURAL",
}

#: non-MF settings with their defaults (SI) -- see the module docstring
SETTINGS: dict[str, float] = {
    "LONGVL": 16.7,
    "VXLOW": 1.0,
    "VERTICAL_DAMPING": 0.0,
    "BREFF": 8.4,
    "DREFF": 0.27,
    "FREFF": 0.07,
    "ELLIPS_SHIFT": 0.8,
    "ELLIPS_LENGTH": 1.0,
    "ELLIPS_HEIGHT": 1.0,
    "ELLIPS_ORDER": 1.8,
    "ELLIPS_MAX_STEP": 0.025,
    "MBELT": 0.0,
}

#: validity ranges: name -> (unit label, section)
RANGES: dict[str, tuple[str, str]] = {
    "KPUMIN": ("-", "LONG_SLIP_RANGE"),
    "KPUMAX": ("-", "LONG_SLIP_RANGE"),
    "ALPMIN": ("rad", "SLIP_ANGLE_RANGE"),
    "ALPMAX": ("rad", "SLIP_ANGLE_RANGE"),
    "CAMMIN": ("rad", "INCLINATION_ANGLE_RANGE"),
    "CAMMAX": ("rad", "INCLINATION_ANGLE_RANGE"),
    "FZMIN": ("N", "VERTICAL_FORCE_RANGE"),
    "FZMAX": ("N", "VERTICAL_FORCE_RANGE"),
}

#: header of the packed parameter array (derived quantities; ``LIMIT`` 1/0: the validity ranges
#: are applied; then the eight ranges, -inf/+inf where the file gives none; then the MF version
#: ``MFVER`` (0: 5.2, 61, 62), the operating pressure ``PRES`` [Pa] (before limiting), ``NOMPRES``
#: (0: no pressure dependence), the pressure range (+-inf where not given) and the structural
#: stiffnesses of the MF 6.x relaxation lengths (0: not given))
PACK_HEADER = (
    ("FZ0", "R0", "V0", "VXLOW", "USE_FX", "USE_FY", "MIRROR", "LIMIT")
    + tuple(RANGES)
    + ("MFVER", "PRES", "NOMPRES", "PRESMIN", "PRESMAX", "LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS")
)
#: the packed array's names: the header, then the MF coefficients
PACK_NAMES: tuple[str, ...] = PACK_HEADER + tuple(c[1] for c in COEFFICIENTS)
#: name -> index in the packed array
INDEX: dict[str, int] = {n: i for i, n in enumerate(PACK_NAMES)}
N_PARAMS = len(PACK_NAMES)


# ---------------------------------------------------------------------------- validity of file values
#: plausibility limits of the values a ``.tir`` file may give, checked by
#: :func:`offhighway.tire.validity.check_file_values` after conversion to SI; both ends
#: inclusive.  Rows ``(label, names, low, high, unit, why)``; ``docs/tire.md`` ("Validity of
#: file values") shows this table as :func:`validity_table_markdown` renders it.  The limits are
#: generous on purpose: they are to catch a broken or mistyped file (a misplaced exponent, a
#: value in the wrong unit, garbage), not to judge a fit, and they span every pneumatic road and
#: off-highway tyre from a 100 mm caster wheel to the largest mining tyre.  Every value must
#: also be finite (checked by the reader).
_SCALING = tuple(c[1] for c in COEFFICIENTS if c[0] == "SCALING_COEFFICIENTS")
_MF = tuple(c[1] for c in COEFFICIENTS if c[0] != "SCALING_COEFFICIENTS")
_LOAD_EXPONENTS = ("PKX3", "PTX3")
_MY_EXPONENTS = ("QSY7", "QSY8")
VALIDITY_ROWS: list[tuple[str, tuple[str, ...], float, float, str, str]] = [
    ("LONGVL", ("LONGVL",), 0.01, 300.0, "m/s", "reference speed of the fit; divides the speed terms of My"),
    ("VXLOW", ("VXLOW",), 1e-3, 300.0, "m/s", "speed below which the shifts fade out; a divisor"),
    (
        "UNLOADED_RADIUS",
        ("UNLOADED_RADIUS",),
        0.05,
        3.0,
        "m",
        "a 100 mm caster wheel up to beyond the largest mining tyre (about 2 m)",
    ),
    ("WIDTH, RIM_WIDTH", ("WIDTH", "RIM_WIDTH"), 0.0, 3.0, "m", "informative (0: not known)"),
    ("RIM_RADIUS", ("RIM_RADIUS",), 0.0, 3.0, "m", "below UNLOADED_RADIUS; sets the start of bottoming"),
    ("ASPECT_RATIO", ("ASPECT_RATIO",), 0.0, 1.5, "-", "a fraction (0.65 for a 65-series tyre), informative"),
    (
        "FNOMIN",
        ("FNOMIN",),
        10.0,
        2e6,
        "N",
        "from a small caster wheel to a 400 t haul truck's tyre (about 1 MN); divides every dfz",
    ),
    (
        "VERTICAL_STIFFNESS",
        ("VERTICAL_STIFFNESS",),
        1e3,
        1e9,
        "N/m",
        "soft small tyres (1e4) to solid industrial tyres (1e7); divides the rolling radius terms",
    ),
    ("VERTICAL_DAMPING", ("VERTICAL_DAMPING",), 0.0, 1e6, "N s/m", "no negative damping"),
    (
        "BREFF, DREFF, FREFF",
        ("BREFF", "DREFF", "FREFF"),
        -1e3,
        1e3,
        "-",
        "effective rolling radius shape (typical 8.4, 0.27, 0.07)",
    ),
    ("BOTTOM_OFFST", ("BOTTOM_OFFST",), -3.0, 3.0, "m", "offset of the bottoming point from the rim"),
    ("BOTTOM_STIFF", ("BOTTOM_STIFF",), 0.0, 1e10, "N/m", "bottoming (rim on road) stiffness"),
    ("Q_RE0, Q_V1, Q_V2", ("Q_RE0", "Q_V1", "Q_V2"), -1e4, 1e4, "-", "MF-Swift terms, not used by this model"),
    ("FZMIN, FZMAX", ("FZMIN", "FZMAX"), 0.0, 2e7, "N", "load range of the fit (FZMIN <= FZMAX)"),
    (
        "KPUMIN, KPUMAX",
        ("KPUMIN", "KPUMAX"),
        -10.0,
        10.0,
        "-",
        "longitudinal slip range (-1: locked wheel; KPUMIN <= KPUMAX)",
    ),
    ("ALPMIN, ALPMAX", ("ALPMIN", "ALPMAX"), -3.1416, 3.1416, "rad", "slip angle range (ALPMIN <= ALPMAX)"),
    ("CAMMIN, CAMMAX", ("CAMMIN", "CAMMAX"), -1.5708, 1.5708, "rad", "inclination range (CAMMIN <= CAMMAX)"),
    ("MASS (not [UNITS]), MBELT", ("MASS", "MBELT"), 0.0, 1e5, "kg", "tyre and belt mass ([INERTIA])"),
    ("IXX, IYY", ("IXX", "IYY"), 0.0, 1e6, "kg m^2", "tyre inertia ([INERTIA])"),
    ("ELLIPS_SHIFT", ("ELLIPS_SHIFT",), 0.0, 5.0, "-", "tandem cam base over the contact half length"),
    (
        "ELLIPS_LENGTH, ELLIPS_HEIGHT",
        ("ELLIPS_LENGTH", "ELLIPS_HEIGHT"),
        0.01,
        10.0,
        "-",
        "cam semi-axes relative to UNLOADED_RADIUS (MF-Swift: about 1); zero or negative breaks the cams",
    ),
    (
        "ELLIPS_ORDER",
        ("ELLIPS_ORDER",),
        1.0,
        100.0,
        "-",
        "superellipse exponent, a divisor: 1 a diamond, 2 an ellipse (MF-Swift: about 1.8), 100 near a rectangle",
    ),
    ("ELLIPS_MAX_STEP", ("ELLIPS_MAX_STEP",), 1e-4, 1.0, "m", "road sample spacing of MF-Swift (not used here)"),
    ("Q_A1, Q_A2", ("Q_A1", "Q_A2"), 0.0, 10.0, "-", "contact half length over R0 (MF-Swift: about 0.5-1.5)"),
    (
        "CARCASS_DAMPING_TX, _TY",
        ("CARCASS_DAMPING_TX", "CARCASS_DAMPING_TY"),
        0.0,
        1.0,
        "s",
        "[OFFHIGHWAY] carcass damping time constants, read as written",
    ),
    ("LFZO", ("LFZO",), 0.01, 100.0, "-", "scales FNOMIN, the divisor of every dfz"),
    (
        "other scaling factors L*",
        tuple(n for n in _SCALING if n != "LFZO"),
        0.0,
        100.0,
        "-",
        "multipliers around 1 (0 switches an effect off; a negative one reverses physics)",
    ),
    (
        "PKX3, PTX3",
        _LOAD_EXPONENTS,
        -10.0,
        10.0,
        "-",
        "exponents of the load, exp(P dfz): larger ones overflow within the load range",
    ),
    (
        "QSY7",
        ("QSY7",),
        0.0,
        10.0,
        "-",
        "MF 6.x exponent of Fz/FNOMIN in My (fits: about 0.5-1); a negative one makes My grow without "
        "bound as the load vanishes",
    ),
    (
        "QSY8",
        ("QSY8",),
        -10.0,
        10.0,
        "-",
        "MF 6.x exponent of p/NOMPRES in My (fits: about -0.5, rolling resistance rising as the pressure "
        "falls); the pressure is an operating setting >= 1 kPa, not a state that runs to 0",
    ),
    (
        "INFLPRES, NOMPRES",
        ("INFLPRES", "NOMPRES"),
        1e3,
        1e8,
        "Pa",
        "MF 6.x operating and nominal inflation pressure (a bicycle tyre's 10 kPa is 1e4, a mining tyre's "
        "1 MPa 1e6); NOMPRES divides the pressure terms",
    ),
    (
        "PRESMIN, PRESMAX",
        ("PRESMIN", "PRESMAX"),
        0.0,
        1e8,
        "Pa",
        "inflation pressure range of the fit (PRESMIN <= PRESMAX)",
    ),
    (
        "LONGITUDINAL_STIFFNESS, LATERAL_STIFFNESS",
        ("LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS"),
        0.0,
        1e10,
        "N/m",
        "MF 6.x overall carcass stiffnesses; they divide the slip stiffnesses into relaxation lengths",
    ),
    (
        "other MF coefficients P*, Q*, R*, S*",
        tuple(n for n in _MF if n not in _LOAD_EXPONENTS + _MY_EXPONENTS),
        -1e4,
        1e4,
        "-",
        "ten times the largest value of the fits at hand (PEY4 = -760 in a PAC2002 car file)",
    ),
]
#: name -> (low, high, unit): the plausibility limits of :data:`VALIDITY_ROWS` by parameter name
VALIDITY: dict[str, tuple[float, float, str]] = {
    n: (lo, hi, unit) for _label, names, lo, hi, unit, _why in VALIDITY_ROWS for n in names
}
#: rules between values, checked at construction (listed in docs/tire.md with the table)
VALIDITY_RULES: tuple[str, ...] = (
    "every number finite (a value like 1e400 that overflows a double is an error), also after the [UNITS] conversion",
    "USE_MODE an integer, |USE_MODE| % 10 <= 4, |USE_MODE| < 20; FITTYP an integer of 5, 6, 51, 52 "
    "(MF 5.2) or 61, 62 (MF 6.1, 6.2)",
    "RIM_RADIUS < UNLOADED_RADIUS",
    "FZMIN <= FZMAX, KPUMIN <= KPUMAX, ALPMIN <= ALPMAX, CAMMIN <= CAMMAX, PRESMIN <= PRESMAX",
    "MF 6.x: NOMPRES given where a pressure coefficient (PPX*, PPY*, PPZ*, PPMX1, PFZ1, QSY8, PCFX3, "
    "PCFY3) is not zero; pressure coefficients in an MF 5.2 file are an error (set FITTYP 61 or 62)",
    "PKY2 > 0 where PKY1 != 0 and PTY2 > 0 where PTY1 != 0 (the load at which the cornering "
    "stiffness / the relaxation length peaks)",
    "static deflection at FNOMIN below UNLOADED_RADIUS / 2 and below the section height UNLOADED_RADIUS - RIM_RADIUS",
    "[DEFLECTION_LOAD_CURVE], [BOTTOMING_CURVE]: two columns {pen fz}, at least two rows, deflections "
    "from 0 to UNLOADED_RADIUS strictly increasing, loads >= 0 and not decreasing, finite slopes",
    "the Magic Formula finite at FNOMIN (and FZMIN, FZMAX), kappa 0, +-0.1, alpha 0, +-0.1 rad, "
    "gamma 0 (and CAMMIN, CAMMAX), pure and combined slip; relaxation lengths and rolling radius "
    "finite at FNOMIN",
)


def validity_table_markdown() -> str:
    """The plausibility limits and the rules as the Markdown that ``docs/tire.md`` holds."""
    lines = ["| parameter | low | high | unit (SI) | why |", "| --- | --- | --- | --- | --- |"]
    for label, _names, lo, hi, unit, why in VALIDITY_ROWS:
        lines.append(f"| {label} | {lo:g} | {hi:g} | {unit} | {why} |")
    lines.append("")
    lines.extend(f"* {rule}" for rule in VALIDITY_RULES)
    return "\n".join(lines) + "\n"
