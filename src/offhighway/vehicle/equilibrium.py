"""Static equilibrium and mass lumping: the reference study's eqs 3.1-3.12, in the reference study's nomenclature.

Names as the reference study uses them.  ``Fz_susp_*`` are **axle** loads (the two suspensions of an
axle together), ``Fz_tire_*`` loads of **one tyre**, all [N]; radii [m].  ``w`` wheelbase,
``w_f`` the sprung-mass CoG's distance behind the front axle, ``x_axle_CoG`` the front axle
housing CoG's distance **behind** the front axle line (the vehicle file's ``x_axle_cog`` is
the chassis-frame x, ahead +: ``x_axle_CoG = -x_axle_cog``).

Simple form (eqs 3.1-3.6) -- the sprung mass alone on the suspensions::

    (3.1)  Fz_susp_f  = (w - w_f) / w * m_sp g                            axle
    (3.2)  Fz_susp_r  = w_f / w * m_sp g                                  axle
    (3.3)  Fz_tire_f  = Fz_susp_f / 2 + (m_wheel_f + m_strut_f) g         one tyre
    (3.4)  Fz_tire_r  = Fz_susp_r / 2 + (m_wheel_r + m_strut_r) g         one tyre
    (3.5)  R_w_load_f = R_w_f - Fz_tire_f / k_z_tire_f
    (3.6)  R_w_load_r = R_w_r - Fz_tire_r / k_z_tire_r

Refined two-particle form (eqs 3.7-3.12).  Each wishbone and steering link is replaced by
two particles: the share ``perc_sprung`` goes to the sprung mass and is lumped, with the
front axle housing, at the axle CoG; the rest rides with the front wheel::

    (3.7)  m_lump     = m_axle + 2 perc_sprung (m_wishbone_up + m_wishbone_low + m_steer_link)
                        [+ m_steer_cyl: ours, see A1]
    (3.8)  m_s        = m_sp + m_lump
    (3.9)  m_us_f     = m_wheel_f + m_strut_f + (1 - perc_sprung)(m_wishbone_up + m_wishbone_low + m_steer_link)
    (3.10) Fz_susp_f  = [m_sp (w - w_f) + m_lump (w - x_axle_CoG)] g / w   axle
    (3.11) Fz_susp_r  = [m_sp w_f + m_lump x_axle_CoG] g / w               axle
    (3.12) Fz_tire_f  = Fz_susp_f / 2 + m_us_f g                           one tyre
           R_w_load_f = R_w_f - Fz_tire_f / k_z_tire_f                     (3.5 on 3.12)

Beyond the reference study (ours), each under its own name::

    (A1) m_steer_cyl  the steering cylinder's rod moves with the axle housing: lumped with
                      it at the axle CoG, m_lump = m_lump_study + m_steer_cyl
    (A2) Fz_susp_f_corner = Fz_susp_f / 2,  Fz_susp_r_corner = Fz_susp_r / 2
                      one corner's suspension load (simple and refined): the load one strut,
                      spring or hub carries
    (A3) Fz_tire_r_refined = Fz_susp_r(3.11) / 2 + (m_wheel_r + m_strut_r) g
                      the rear tyre with the refined lumping (the reference study gives the rear tyre
                      load only in the simple form, 3.4; rear axle rigid, its hubs load the
                      tyres); R_w_load_r (refined) = R_w_r - Fz_tire_r_refined / k_z_tire_r
    (A4) w_f_s = (m_sp w_f + m_lump x_axle_CoG) / m_s
                      the lumped sprung CoG's distance behind the front axle; (3.10)-(3.11)
                      are m_s g (w - w_f_s) / w and m_s g w_f_s / w

The refined form conserves weight exactly: ``2 (Fz_tire_f + Fz_tire_r_refined) = m_total g``
(the simple form omits the axle housing, links and cylinder).

The sprung body's inertia about the combined CoG follows Huygens-Steiner:
``I = sum_i [I_i + m_i (|d_i|^2 E - d_i d_i^T)]`` with ``d_i`` the offset of
body i's CoG from the combined CoG (particles have no own inertia).

A result that is not finite raises :class:`~offhighway.errors.InvalidValueError` naming the
likely field; a vehicle that has no static equilibrium on its wheels -- a tyre load <= 0 (it
tips) or a loaded radius <= 0 (the tyre deflects by more than its radius) -- raises
:class:`~offhighway.errors.NoEquilibriumError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

import math

import numpy as np

from ..errors import InputError, InvalidValueError, NoEquilibriumError
from ..tire.tir import read_tir_cached

if TYPE_CHECKING:  # pragma: no cover
    from ..tire.vertical import VerticalModel
    from .model import Vehicle


def steiner(mass: float, offset: np.ndarray) -> np.ndarray:
    """Huygens-Steiner term ``m (|d|^2 E - d d^T)`` [kg m^2] for a CoG offset ``d`` [m]."""
    d = np.asarray(offset, dtype=float)
    term: np.ndarray = mass * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return term


def combine(parts: list[tuple[float, np.ndarray, np.ndarray]]) -> tuple[float, np.ndarray, np.ndarray]:
    """Combine bodies ``(mass, cog, inertia_about_own_cog)`` into one: (mass, CoG, inertia about CoG)."""
    mass: float = sum(p[0] for p in parts)
    cog = cast(np.ndarray, sum(p[0] * np.asarray(p[1], dtype=float) for p in parts) / mass)
    inertia = cast(
        np.ndarray, sum(np.asarray(p[2], dtype=float) + steiner(p[0], np.asarray(p[1]) - cog) for p in parts)
    )
    return mass, cog, inertia


#: keys renamed by the reference study's nomenclature: old refined key -> its new name (read with a warning)
_RENAMED = {"Fz_tire_r": "Fz_tire_r_refined"}


class Loads(dict[str, float]):
    """A dict of named loads [N] and radii [m].  Reading a key that was renamed to the reference study's
    nomenclature (the refined ``Fz_tire_r`` -> ``Fz_tire_r_refined``, eq A3) still works, with a
    :class:`DeprecationWarning`."""

    def __missing__(self, key: str) -> float:
        new = _RENAMED.get(key)
        if new is not None and new in self:
            import warnings

            warnings.warn(
                f"equilibrium: the refined {key!r} is now {new!r} (eq A3, ours: the reference study gives "
                f"the rear tyre load only in the simple form, eq 3.4)",
                DeprecationWarning,
                stacklevel=2,
            )
            return self[new]
        raise KeyError(key)


@dataclass(frozen=True)
class Equilibrium:
    """Result of :func:`equilibrium`; see the module docstring for the equations and names.

    ``simple``: eqs 3.1-3.6 (+ the per-corner loads A2); ``refined``: eqs 3.10-3.12 (+ A2, A3
    and the loaded radii); ``lumping``: the masses of eqs 3.7-3.9 (+ A1, A4)."""

    inputs: dict[str, float]
    simple: dict[str, float]
    refined: dict[str, float]
    sprung_mass: float  # m_s [kg], refined sprung mass (eq 3.8)
    sprung_cog: np.ndarray  # combined sprung CoG, chassis frame [m]
    sprung_inertia: np.ndarray  # about sprung_cog, chassis axes [kg m^2]
    unsprung_mass_f: float  # m_us_f [kg] per front corner (eq 3.9)
    total_mass: float
    total_cog: np.ndarray
    total_inertia: np.ndarray
    notes: list[str] = field(default_factory=list)
    lumping: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: ``inputs``, ``equilibrium`` (refined + ``_simple``), ``lumping``, CoG and
        inertias, ``equations`` (each key's equation number and what it is)."""
        eq = dict(self.refined)
        eq.update({f"{k}_simple": v for k, v in self.simple.items()})
        return {
            "inputs": dict(self.inputs),
            "equilibrium": eq,
            "lumping": dict(self.lumping),
            "sprung": {
                "mass": self.sprung_mass,
                "cog": self.sprung_cog.tolist(),
                "inertia": self.sprung_inertia.tolist(),
                "w_f_s": self.refined_w_f_s,
            },
            "unsprung_front": {"mass_per_corner": self.unsprung_mass_f},
            "vehicle": {
                "mass": self.total_mass,
                "cog": self.total_cog.tolist(),
                "inertia": self.total_inertia.tolist(),
                "front_load_share": 2 * self.refined["Fz_tire_f"] / (self.total_mass * self.inputs["g"]),
            },
            "equations": dict(EQUATIONS),
            "units": {"mass": "kg", "length": "m", "force": "N", "inertia": "kg*m^2"},
            "notes": list(self.notes),
        }

    @property
    def refined_w_f_s(self) -> float:
        return float(-self.sprung_cog[0])


#: each reported name: (simple-form equation, refined-form equation, what it is); "A*" = ours
EQUATION_TABLE = {
    "Fz_susp_f": ("3.1", "3.10", "front axle load on the front suspensions (both sides) [N]"),
    "Fz_susp_r": ("3.2", "3.11", "rear axle load of the sprung mass (both sides) [N]"),
    "Fz_tire_f": ("3.3", "3.12", "load of one front tyre [N]"),
    "Fz_tire_r": ("3.4", None, "load of one rear tyre, simple form [N]"),
    "Fz_tire_r_refined": (None, "A3", "load of one rear tyre with the refined lumping (ours) [N]"),
    "R_w_load_f": ("3.5", "3.5 on 3.12", "front tyre loaded radius [m]"),
    "R_w_load_r": ("3.6", "3.6 on A3", "rear tyre loaded radius [m]"),
    "Fz_susp_f_corner": ("A2", "A2", "one front corner's suspension load, Fz_susp_f / 2 (ours) [N]"),
    "Fz_susp_r_corner": ("A2", "A2", "one rear corner's load of the sprung mass, Fz_susp_r / 2 (ours) [N]"),
}
#: the same as JSON-ready text: key (refined; ``_simple`` for the simple form) -> "eq N: what"
EQUATIONS = {}
for _k, (_s, _r, _what) in EQUATION_TABLE.items():
    if _r is not None:
        EQUATIONS[_k] = f"eq {_r}: {_what}"
    if _s is not None:
        EQUATIONS[f"{_k}_simple"] = f"eq {_s}: {_what}"


def _distance_to_axis(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    axis = (b - a) / np.linalg.norm(b - a)
    r = point - a
    return float(np.linalg.norm(r - (r @ axis) * axis))


def static_equivalent_perc_sprung(vehicle: Vehicle) -> dict[str, float]:
    """The two-particle split of each front link that carries its weight exactly as the link does.

    A wishbone hinged on the chassis about C1-C2 (E1-E2) with its CoG at distance ``d_c`` from
    the hinge axis and its ball joint at ``d_o`` puts the share ``d_c/d_o`` of its weight on the
    ball joint (the wheel side) and the rest on the hinge (the chassis); the tie rod M-N shares
    its weight between its ends by the CoG position along it.  Returns each link's sprung share
    and their mass-weighted mean -- the ``perc_sprung`` at which the reference study's lumping reproduces
    the multibody model's static strut load (double-wishbone only)."""
    if vehicle.front_suspension.type != "double_wishbone":
        raise NotImplementedError("static-equivalent split is derived for the double wishbone")
    hp, b, m = vehicle.hardpoints, vehicle.bodies, vehicle.masses
    up = 1.0 - (
        _distance_to_axis(b["wishbone_up"].cog, hp["C1"], hp["C2"]) / _distance_to_axis(hp["K"], hp["C1"], hp["C2"])
    )
    low = 1.0 - (
        _distance_to_axis(b["wishbone_low"].cog, hp["E1"], hp["E2"]) / _distance_to_axis(hp["D"], hp["E1"], hp["E2"])
    )
    rod = float(np.linalg.norm(b["steer_link"].cog - hp["M"]) / np.linalg.norm(hp["N"] - hp["M"]))
    masses = (m["m_wishbone_up"], m["m_wishbone_low"], m["m_steer_link"])
    mean = (up * masses[0] + low * masses[1] + rod * masses[2]) / sum(masses)
    return {"wishbone_up": up, "wishbone_low": low, "steer_link": rod, "mass_weighted": mean}


def _vertical(vehicle: Vehicle, axle: str) -> VerticalModel:
    """The vertical model of ``axle``'s tyre the models use (its file's stiffness at the tyre's
    inflation pressure, MF 6.x); a tyre the vehicle cannot stand on (a static deflection beyond
    its section, ...) is a :class:`~offhighway.errors.NoEquilibriumError` naming ``tires.<axle>``."""
    try:
        return vehicle.tire(axle).vertical
    except InputError as exc:
        src = getattr(vehicle, "source", "<vehicle>")
        raise NoEquilibriumError(f"{src}: no static equilibrium on the wheels: tires.{axle}: {exc}") from exc


def equilibrium(vehicle: Vehicle) -> Equilibrium:
    """Static loads, loaded radii, lumped sprung mass and its inertia for ``vehicle``."""
    m, geo = vehicle.masses, vehicle.geometry
    g = geo["g"]
    tf, tr = read_tir_cached(vehicle.tire_files["front"]), read_tir_cached(vehicle.tire_files["rear"])
    vf, vr = _vertical(vehicle, "front"), _vertical(vehicle, "rear")
    inputs = {
        k: float(m[k])
        for k in (
            "m_sp",
            "m_wheel_f",
            "m_wheel_r",
            "m_strut_f",
            "m_strut_r",
            "m_axle",
            "m_wishbone_up",
            "m_wishbone_low",
            "m_steer_link",
            "m_steer_cyl",
            "perc_sprung",
        )
    }
    inputs.update({k: float(geo[k]) for k in ("w", "w_f", "g")})
    inputs["x_axle_CoG"] = -float(geo["x_axle_cog"])  # the reference study's: behind the front axle line +
    inputs.update(
        {
            "R_w_f": tf.get_si("UNLOADED_RADIUS", required=True),
            "R_w_r": tr.get_si("UNLOADED_RADIUS", required=True),
            "k_z_tire_f": vf.stiffness,
            "k_z_tire_r": vr.stiffness,
        }
    )
    i = inputs
    w, w_f, p, x_ax = i["w"], i["w_f"], i["perc_sprung"], i["x_axle_CoG"]

    # simple form, eqs 3.1-3.6 (+ A2)
    s = Loads()
    s["Fz_susp_f"] = (w - w_f) / w * i["m_sp"] * g  # 3.1, axle
    s["Fz_susp_r"] = w_f / w * i["m_sp"] * g  # 3.2, axle
    s["Fz_tire_f"] = s["Fz_susp_f"] / 2 + (i["m_wheel_f"] + i["m_strut_f"]) * g  # 3.3, one tyre
    s["Fz_tire_r"] = s["Fz_susp_r"] / 2 + (i["m_wheel_r"] + i["m_strut_r"]) * g  # 3.4, one tyre
    s["R_w_load_f"] = i["R_w_f"] - s["Fz_tire_f"] / i["k_z_tire_f"]  # 3.5
    s["R_w_load_r"] = i["R_w_r"] - s["Fz_tire_r"] / i["k_z_tire_r"]  # 3.6
    s["Fz_susp_f_corner"] = s["Fz_susp_f"] / 2  # A2
    s["Fz_susp_r_corner"] = s["Fz_susp_r"] / 2  # A2

    # refined two-particle form, eqs 3.7-3.12 (+ A1-A4)
    links = i["m_wishbone_up"] + i["m_wishbone_low"] + i["m_steer_link"]
    m_lump_study = i["m_axle"] + 2 * p * links  # 3.7
    m_lump = m_lump_study + i["m_steer_cyl"]  # A1
    m_s = i["m_sp"] + m_lump  # 3.8
    m_us_f = i["m_wheel_f"] + i["m_strut_f"] + (1 - p) * links  # 3.9
    w_f_s = (i["m_sp"] * w_f + m_lump * x_ax) / m_s  # A4
    r = Loads()
    r["Fz_susp_f"] = (i["m_sp"] * (w - w_f) + m_lump * (w - x_ax)) * g / w  # 3.10, axle
    r["Fz_susp_r"] = (i["m_sp"] * w_f + m_lump * x_ax) * g / w  # 3.11, axle
    r["Fz_tire_f"] = r["Fz_susp_f"] / 2 + m_us_f * g  # 3.12, one tyre
    r["Fz_tire_r_refined"] = r["Fz_susp_r"] / 2 + (i["m_wheel_r"] + i["m_strut_r"]) * g  # A3, one tyre
    r["R_w_load_f"] = i["R_w_f"] - r["Fz_tire_f"] / i["k_z_tire_f"]  # 3.5 on 3.12
    r["R_w_load_r"] = i["R_w_r"] - r["Fz_tire_r_refined"] / i["k_z_tire_r"]  # 3.6 on A3
    r["Fz_susp_f_corner"] = r["Fz_susp_f"] / 2  # A2
    r["Fz_susp_r_corner"] = r["Fz_susp_r"] / 2  # A2
    lumping = {
        "m_lump_study": m_lump_study,
        "m_steer_cyl": i["m_steer_cyl"],
        "m_lump": m_lump,
        "m_s": m_s,
        "m_us_f": m_us_f,
        "w_f_s": w_f_s,
    }

    b = vehicle.bodies
    axle_cog = b["axle"].cog
    # sprung body: m_sp at its CoG, axle and steering-cylinder rod with their own inertia,
    # the sprung particles of the links at the axle CoG (eqs 3.7, A1)
    parts = [
        (b["sprung"].mass, b["sprung"].cog, b["sprung"].inertia),
        (b["axle"].mass, axle_cog, b["axle"].inertia),
        (b["steer_cyl"].mass, axle_cog, b["steer_cyl"].inertia),
        (2 * p * links, axle_cog, np.zeros((3, 3))),
    ]
    ms, cog_s, I_s = combine(parts)

    mirror = np.array([1.0, -1.0, 1.0])
    mir_I = np.diag(mirror)
    whole = [
        (b["sprung"].mass, b["sprung"].cog, b["sprung"].inertia),
        (b["axle"].mass, b["axle"].cog, b["axle"].inertia),
        (b["steer_cyl"].mass, b["steer_cyl"].cog, b["steer_cyl"].inertia),
    ]
    for name in ("wheel_f", "wheel_r", "strut_f", "strut_r", "wishbone_up", "wishbone_low", "steer_link"):
        body = b[name]
        whole.append((body.mass, body.cog, body.inertia))
        whole.append((body.mass, body.cog * mirror, mir_I @ body.inertia @ mir_I))
    mt, cog_t, I_t = combine(whole)

    notes = []
    hp = vehicle.hardpoints
    design_radius = float(hp["A"][2] - hp["B"][2])
    if abs(design_radius - r["R_w_load_f"]) > 0.01:
        notes.append(
            f"design front wheel-centre height A_z - B_z = {design_radius:.4f} m differs from the "
            f"refined loaded radius {r['R_w_load_f']:.4f} m by more than 10 mm"
        )
    if abs(vehicle.rear_wheel_center_z - r["R_w_load_r"]) > 0.01:
        notes.append(
            f"design rear wheel-centre height {vehicle.rear_wheel_center_z:.4f} m differs from the "
            f"refined loaded radius {r['R_w_load_r']:.4f} m by more than 10 mm"
        )
    eq = Equilibrium(
        inputs=inputs,
        simple=s,
        refined=r,
        sprung_mass=ms,
        sprung_cog=cog_s,
        sprung_inertia=I_s,
        unsprung_mass_f=m_us_f,
        total_mass=mt,
        total_cog=cog_t,
        total_inertia=I_t,
        notes=notes,
        lumping=lumping,
    )
    _check_result(vehicle, eq)
    return eq


#: the vehicle-file field an input of the equilibrium comes from
_INPUT_FIELD = {
    "R_w_f": "tires.front",
    "R_w_r": "tires.rear",
    "k_z_tire_f": "tires.front",
    "k_z_tire_r": "tires.rear",
    "x_axle_CoG": "geometry.x_axle_cog",
}
#: the field most likely behind a result that is not finite (its inputs being finite)
_RESULT_FIELD = {"R_w_load_f": "tires.front", "R_w_load_r": "tires.rear"}


def _input_field(name: str) -> str:
    if name in _INPUT_FIELD:
        return _INPUT_FIELD[name]
    return f"geometry.{name}" if name in ("w", "w_f", "g") else f"masses.{name}"


def _check_result(vehicle: Vehicle, eq: Equilibrium) -> None:
    """Typed errors for a static solution that is not finite or not physical (see the module
    docstring); the fields named are the vehicle file's."""
    src = getattr(vehicle, "source", "<vehicle>")
    for name, value in eq.inputs.items():
        if not math.isfinite(value):
            raise InvalidValueError(src, _input_field(name), value, f"the static equilibrium needs a finite {name}")
    results = [(f"{k} (simple)", k, v) for k, v in eq.simple.items()]
    results += [(k, k, v) for k, v in eq.refined.items()]
    results += [(k, k, v) for k, v in eq.lumping.items()]
    for label, key, value in results:
        if not math.isfinite(value):
            raise InvalidValueError(
                src,
                _RESULT_FIELD.get(key, "masses"),
                value,
                f"the static equilibrium's {label} is not finite: check the masses, "
                "geometry.w, geometry.w_f, geometry.g and the tyres' radius and stiffness",
            )
    for what, arr in (
        ("sprung CoG", eq.sprung_cog),
        ("sprung inertia", eq.sprung_inertia),
        ("vehicle CoG", eq.total_cog),
        ("vehicle inertia", eq.total_inertia),
    ):
        if not np.all(np.isfinite(arr)):
            raise InvalidValueError(
                src,
                "inertias" if "inertia" in what else "cogs",
                np.asarray(arr).tolist(),
                f"the {what} is not finite: check the bodies' masses, CoGs and inertias",
            )
    r = eq.refined
    for key, axle in (("Fz_tire_f", "front"), ("Fz_tire_r_refined", "rear")):
        if not r[key] > 0:
            raise NoEquilibriumError(
                f"{src}: no static equilibrium on the wheels: the {axle} tyre load {key} = {r[key]:.6g} N "
                f"is not positive, the vehicle tips (the lumped sprung CoG is {eq.lumping['w_f_s']:.4g} m behind "
                f"the front axle, the wheelbase {eq.inputs['w']:.4g} m): check geometry.x_axle_cog, "
                "geometry.w_f and masses.m_axle"
            )
    for key, axle, radius in (("R_w_load_f", "front", "R_w_f"), ("R_w_load_r", "rear", "R_w_r")):
        if not r[key] > 0:
            raise NoEquilibriumError(
                f"{src}: no static equilibrium on the wheels: the {axle} tyre's static deflection exceeds its "
                f"unloaded radius {eq.inputs[radius]:.4g} m (loaded radius {key} = {r[key]:.4g} m): check "
                f"tires.{axle} (VERTICAL_STIFFNESS) and the masses"
            )
