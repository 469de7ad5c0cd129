"""Build the real-time model's parameter array from a Vehicle -- no second, hand-entered parameter set.

Everything comes from the same :class:`~offhighway.vehicle.Vehicle` the
multibody model uses: the lumped masses and inertias from
:func:`offhighway.equilibrium` (eqs 3.7-3.12, Huygens-Steiner), the K&C tables
from :func:`offhighway.kinematics.kc_tables`, the tyres from their ``.tir``
files, the spring and damper laws -- or the hydro-pneumatic strut and its levelling -- from the
vehicle file.
"""
from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..kinematics.interp import cell_coefficients
from ..road.grid import RoadGrid
from ..suspension.hydropneumatic import levelling_params
from ..vehicle.equilibrium import combine, equilibrium
from ..wheel.torques import BRAKE_EPS, wheel_shares
from ..wheel.tire_on_road import VERTICAL_TABLE, pack_tire, vehicle_contact_layers
from .layout import (KC_QUANTITIES, N_SCALARS, P_BRAKE_EPS, P_BRAKE_SHARE, P_COMBINED, P_D0, P_DMP_N, P_DMP_OFF,
                     P_DRIVE_SHARE, P_FRONT_AXLE, P_G, P_IC, P_IW, P_KC_DR, P_KC_DT, P_KC_NR, P_KC_NT, P_KC_OFF,
                     P_KC_R0, P_KC_T0, P_LV_OFF, P_MC, P_M_US, P_M_US_DYN, P_REF, P_ROAD_NX, P_ROAD_NY, P_ROAD_OFF,
                     P_SEAT, P_SPR_N, P_SPR_OFF, P_STOP_OFF, P_STRUT_L0, P_STRUT_N, P_STRUT_OFF, P_STRUT_ON, P_TX,
                     P_TY_N, P_TY_OFF, P_VT_OFF)

#: default K&C grid: travel margin beyond the end stops [m] (a stop's buffer is compressed by
#: about 30 mm under 30 kN at the default 1 MN/m) and point counts
KC_MARGIN = 0.03
KC_POINTS = (31, 21)


@dataclass
class RTSetup:
    """The packed parameter array and what was derived to build it."""

    p: np.ndarray
    chassis_mass: float
    chassis_cog: np.ndarray          # chassis frame [m]
    chassis_inertia: np.ndarray
    unsprung_mass: float
    kc: Any
    tires: dict
    info: dict = field(default_factory=dict)


#: the default K&C tables of recent vehicles, by identity (a vehicle is immutable once loaded;
#: the tables are its most expensive derivation, shared by every run prepared for it)
_KC_CACHE: dict[tuple, tuple] = {}
_KC_KEPT = 8


def _kinematic_fingerprint(vehicle) -> bytes:
    """What the K&C tables depend on, as bytes: the hardpoints (both sides), the steering and the
    travel limits -- so that a vehicle whose arrays were changed in place is not served stale
    tables."""
    fs, st = vehicle.front_suspension, vehicle.steering
    stops = fs.end_stops
    parts = [fs.type.encode(), str(getattr(fs, "damper_mount", "")).encode(),
             np.array([stops.rebound_travel, stops.bump_travel, st.stroke], dtype=float).tobytes(),
             np.asarray(st.axis, dtype=float).tobytes()]
    for hp in (fs.hardpoints, fs.hardpoints_right):
        for name in sorted(hp):
            parts.append(name.encode() + np.asarray(hp[name], dtype=float).tobytes())
    return b"|".join(parts)


def default_kc(vehicle, travel_points: int = KC_POINTS[0], rack_points: int = KC_POINTS[1]):
    """K&C tables over the travel between the end stops (plus a margin beyond them) and the full
    rack stroke (computed once per vehicle object and kinematic state)."""
    key = (id(vehicle), travel_points, rack_points, _kinematic_fingerprint(vehicle))
    hit = _KC_CACHE.get(key)
    if hit is not None and hit[0]() is vehicle:
        return hit[1]
    from ..kinematics import kc_tables
    fs = vehicle.front_suspension
    stroke = vehicle.steering.stroke
    kc = kc_tables(vehicle, travel=(fs.end_stops.rebound_travel - KC_MARGIN, fs.end_stops.bump_travel + KC_MARGIN,
                                    travel_points),
                   rack=(-stroke, stroke, rack_points))
    _KC_CACHE[key] = (weakref.ref(vehicle), kc)
    while len(_KC_CACHE) > _KC_KEPT:
        _KC_CACHE.pop(next(iter(_KC_CACHE)))
    return kc


def chassis_body(vehicle, eq=None):
    """The RT chassis: refined sprung body + rear hubs + rear wheels (spin inertia excluded).

    Returns (mass [kg], CoG [m, chassis frame], inertia about the CoG [kg m^2])."""
    eq = equilibrium(vehicle) if eq is None else eq
    b = vehicle.bodies
    mirror = np.array([1.0, -1.0, 1.0])
    mir = np.diag(mirror)
    wheel_r = b["wheel_r"].inertia.copy()
    wheel_r[1, 1] = 0.0            # the spin inertia belongs to the spin DOF
    parts = [(eq.sprung_mass, eq.sprung_cog, eq.sprung_inertia)]
    for body, inertia in ((b["wheel_r"], wheel_r), (b["strut_r"], b["strut_r"].inertia)):
        parts.append((body.mass, body.cog, inertia))
        parts.append((body.mass, body.cog * mirror, mir @ inertia @ mir))
    return combine(parts)


def build(vehicle, road: RoadGrid, kc=None, combined: bool = True) -> RTSetup:
    """Pack ``vehicle`` (and the sampled ``road``) into the model's parameter array."""
    eq = equilibrium(vehicle)
    kc = default_kc(vehicle) if kc is None else kc
    mc, cog, Ic = chassis_body(vehicle, eq)
    hp_l, hp_r = vehicle.hardpoints_side("left"), vehicle.hardpoints_side("right")
    g = vehicle.geometry
    rear_l = np.array([-g["w"], g["track_r"] / 2, vehicle.rear_wheel_center_z])
    rear_r = rear_l * [1.0, -1.0, 1.0]
    centres = [hp_l["A"], hp_r["A"], rear_l, rear_r]

    tire_f, tire_r = vehicle.tire("front"), vehicle.tire("rear")
    tires = {"fl": (tire_f, "left"), "fr": (tire_f, "right"), "rl": (tire_r, "left"), "rr": (tire_r, "right")}
    tyre_packs = [pack_tire(t, side) for t, side in tires.values()]
    packs = [tp for tp, _vt, _x in tyre_packs]
    ty_n = packs[0].size

    spring = vehicle.front_suspension.spring
    if spring.type == "linear":
        ls = spring.design_length + np.array([-0.5, 0.5])
        spr = (ls, np.asarray(spring.force(ls), dtype=float))
    else:
        spr = (spring.table_length, spring.table_force)
    damper = vehicle.front_suspension.damper
    if damper.type == "linear":
        vs = np.array([-1.0, 1.0])
        dmp = (vs, np.asarray(damper.force(vs), dtype=float))
    else:
        dmp = (damper.table_velocity, damper.table_force)

    nt, nr = len(kc.travel), len(kc.rack)
    dt_kc, dr_kc = kc.travel[1] - kc.travel[0], kc.rack[1] - kc.rack[0]
    kc_blocks = []
    for side in ("left", "right"):
        # per cell, the bicubic Hermite patch of each quantity as 16 monomial coefficients
        # (cell-major: one cell's N_KC_Q quantities are contiguous)
        coef = np.stack([cell_coefficients(*kc.flat(side, q), nt, nr, dt_kc, dr_kc) for q in KC_QUANTITIES],
                        axis=2)
        kc_blocks.append(coef.ravel())

    blocks: list[np.ndarray] = []
    offsets: dict[str, Any] = {}
    pos = N_SCALARS

    def add(name, arr):
        nonlocal pos
        arr = np.ascontiguousarray(arr, dtype=float).ravel()
        offsets[name] = pos
        blocks.append(arr)
        pos += arr.size

    add("kc", np.concatenate(kc_blocks))
    add("spring", np.concatenate(spr))
    add("damper", np.concatenate(dmp))
    add("tyres", np.concatenate(packs))
    vt_offsets = []
    for i, (_tp, vt, _x) in enumerate(tyre_packs):
        add(f"vertical{i}", vt)
        vt_offsets.append(offsets[f"vertical{i}"])
    layers = vehicle_contact_layers(vehicle, road, eq)
    add("road", np.concatenate([road.header, layers.ravel()]))
    add("stops", vehicle.front_suspension.end_stops.packed())
    strut = getattr(vehicle.front_suspension, "strut", None)
    if strut is not None:
        add("strut", strut.packed())
        add("levelling", levelling_params(strut))

    p = np.zeros(pos)
    p[N_SCALARS:] = np.concatenate(blocks)
    p[P_G] = g["g"]
    p[P_MC] = mc
    p[P_M_US] = eq.unsprung_mass_f
    # the travel's inertia: the linkage's kinetic energy mapped onto the wheel-centre particle
    # (the static loads keep the study's perc_sprung split)
    from ..kinematics.inertia import inertial_unsprung_mass
    p[P_M_US_DYN], p[P_M_US_DYN + 1] = (inertial_unsprung_mass(vehicle, side)["mass"] for side in ("left", "right"))
    p[P_IC:P_IC + 9] = Ic.ravel()
    for i, c in enumerate(centres):
        p[P_D0 + 3 * i:P_D0 + 3 * i + 3] = np.asarray(c) - cog
    p[P_IW:P_IW + 4] = [vehicle.bodies["wheel_f"].inertia[1, 1]] * 2 + [vehicle.bodies["wheel_r"].inertia[1, 1]] * 2
    p[P_REF:P_REF + 3] = np.array([-g["w_f"], 0.0, g["h_cog"]]) - cog
    p[P_SEAT:P_SEAT + 3] = np.asarray(g["seat_point"]) - cog
    p[P_FRONT_AXLE:P_FRONT_AXLE + 3] = -cog
    d = vehicle.drive
    p[P_DRIVE_SHARE:P_DRIVE_SHARE + 4], p[P_BRAKE_SHARE:P_BRAKE_SHARE + 4] = wheel_shares(d)
    p[P_COMBINED] = 1.0 if combined else 0.0
    p[P_BRAKE_EPS] = BRAKE_EPS
    p[P_KC_NT], p[P_KC_NR] = nt, nr
    p[P_KC_T0], p[P_KC_DT] = kc.travel[0], kc.travel[1] - kc.travel[0]
    p[P_KC_R0], p[P_KC_DR] = kc.rack[0], kc.rack[1] - kc.rack[0]
    p[P_KC_OFF] = offsets["kc"]
    p[P_SPR_N], p[P_SPR_OFF] = len(spr[0]), offsets["spring"]
    p[P_DMP_N], p[P_DMP_OFF] = len(dmp[0]), offsets["damper"]
    p[P_TY_N], p[P_TY_OFF] = ty_n, offsets["tyres"]
    p[P_VT_OFF:P_VT_OFF + 4] = vt_offsets
    for i, (_tp, _vt, extra) in enumerate(tyre_packs):
        p[P_TX + 8 * i:P_TX + 8 * i + 8] = extra
    p[P_ROAD_OFF] = offsets["road"]
    p[P_STOP_OFF] = offsets["stops"]
    p[P_ROAD_NX], p[P_ROAD_NY] = road.z.shape
    # the struts' design length |R2 - R1| per side: the compression is measured from it
    p[P_STRUT_L0], p[P_STRUT_L0 + 1] = (float(np.linalg.norm(hp["R2"] - hp["R1"])) for hp in (hp_l, hp_r))
    if strut is not None:
        p[P_STRUT_ON] = 1.0
        p[P_STRUT_OFF], p[P_STRUT_N] = offsets["strut"], strut.packed().size
        p[P_LV_OFF] = offsets["levelling"]
    setup = RTSetup(p=p, chassis_mass=mc, chassis_cog=cog, chassis_inertia=Ic, unsprung_mass=eq.unsprung_mass_f,
                   kc=kc, tires={k: v[0] for k, v in tires.items()},
                    info={"equilibrium": eq, "offsets": offsets, "vertical_n": VERTICAL_TABLE.size, "grid": road,
                          "strut": strut, "stops": vehicle.front_suspension.end_stops})
    return setup
