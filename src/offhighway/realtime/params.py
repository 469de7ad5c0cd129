"""Build the real-time model's parameter array from a Vehicle -- no second, hand-entered parameter set.

Everything comes from the same :class:`~offhighway.vehicle.Vehicle` the
multibody model uses: the lumped masses and inertias from
:func:`offhighway.equilibrium` (eqs 3.7-3.12, Huygens-Steiner), the K&C tables
from :func:`offhighway.kinematics.kc_tables`, the tyres from their ``.tir``
files, the spring and damper laws -- or the hydro-pneumatic strut and its levelling -- from the
vehicle file.

What a design study's runs share is derived once and kept (bounded, least recently used first;
:func:`offhighway.realtime.prep_cache.clear_caches` empties every preparation cache):

* the default K&C tables, by what the loop depends on (:func:`kc_key`: hardpoints, steering,
  travel range, wheelbase, the table resolution and the bench function), so a variant that changes
  only springs, dampers, strut, masses or tyres shares them; a load case's anti-dive curves (CoG
  height, brake share) are derived from them in microseconds, one tables object per load;
* the tables' packed bicubic coefficients, by the solved tables object;
* the inertial unsprung mass of each front corner, by the kinematics and the bodies;
* the road with the tyres' contact layers (:func:`offhighway.wheel.tire_on_road.contact_road_block`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..kinematics.interp import cell_coefficients
from ..caches import BoundedCache
from ..road.grid import RoadGrid, all_zero
from ..suspension.hydropneumatic import levelling_params
from ..vehicle.equilibrium import combine, equilibrium
from ..wheel.torques import BRAKE_EPS, wheel_shares
from ..wheel.tire_on_road import VERTICAL_TABLE, contact_road_block, pack_tire
from .array_pool import PARAMETER_ARRAYS
from .layout import (
    KC_QUANTITIES,
    N_SCALARS,
    P_BRAKE_EPS,
    P_BRAKE_SHARE,
    P_COMBINED,
    P_D0,
    P_DMP_N,
    P_DMP_OFF,
    P_DRIVE_SHARE,
    P_FRONT_AXLE,
    P_G,
    P_IC,
    P_IW,
    P_KC_DR,
    P_KC_DT,
    P_KC_NR,
    P_KC_NT,
    P_KC_OFF,
    P_KC_R0,
    P_KC_T0,
    P_LV_OFF,
    P_MC,
    P_M_US,
    P_M_US_CPL,
    P_M_US_DYN,
    P_REF,
    P_ROAD_NX,
    P_ROAD_LEVEL,
    P_ROAD_NY,
    P_ROAD_OFF,
    P_SEAT,
    P_SPR_N,
    P_SPR_OFF,
    P_STOP_OFF,
    P_STRUT_L0,
    P_STRUT_N,
    P_STRUT_OFF,
    P_STRUT_ON,
    P_TX,
    P_TY_N,
    P_TY_OFF,
    P_US_H,
    P_US_P,
    P_VT_OFF,
)

#: default K&C grid: travel margin beyond the end stops [m] (a stop's buffer is compressed by
#: about 30 mm under 30 kN at the default 1 MN/m) and point counts
KC_MARGIN = 0.03
KC_POINTS = (31, 21)


@dataclass
class RTSetup:
    """The packed parameter array and what was derived to build it."""

    p: np.ndarray
    chassis_mass: float
    chassis_cog: np.ndarray  # chassis frame [m]
    chassis_inertia: np.ndarray
    unsprung_mass: float
    kc: Any
    tires: dict
    info: dict = field(default_factory=dict)


#: the default K&C tables by :func:`kc_key` (content, not identity: a vehicle variant with the same
#: kinematics shares them; each is well under 1 MB)
_KC_CACHE = BoundedCache(16, "K&C tables")
#: the kept tables with a load case's anti-dive curves, by (CoG height, wheelbase, brake share) and
#: the solved tables (identity); they share the solved tables' arrays
_KC_LOADED = BoundedCache(64, "K&C tables per load")
#: the packed bicubic coefficients of recent solved K&C tables (1 MB each), by the tables object
#: that owns the grid tables (identity)
_KC_BLOCKS = BoundedCache(16, "K&C coefficient blocks")
#: the inertial unsprung mass per front corner [kg] by kinematics and bodies
_UNSPRUNG = BoundedCache(32, "inertial unsprung masses")
#: this module's preparation caches by the name :mod:`offhighway.realtime.prep_cache` reports them under
CACHES = {"kc_tables": _KC_CACHE, "kc_loaded": _KC_LOADED, "kc_blocks": _KC_BLOCKS, "unsprung_masses": _UNSPRUNG}


def _kinematic_fingerprint(vehicle) -> bytes:
    """What the K&C tables depend on, as bytes: the hardpoints (both sides), the steering and the
    travel limits -- so that a vehicle whose arrays were changed in place is not served stale
    tables."""
    fs, st = vehicle.front_suspension, vehicle.steering
    stops = fs.end_stops
    parts = [
        fs.type.encode(),
        str(getattr(fs, "damper_mount", "")).encode(),
        np.array([stops.rebound_travel, stops.bump_travel, st.stroke], dtype=float).tobytes(),
        np.asarray(st.axis, dtype=float).tobytes(),
    ]
    for hp in (fs.hardpoints, fs.hardpoints_right):
        for name in sorted(hp):
            parts.append(name.encode() + np.asarray(hp[name], dtype=float).tobytes())
    return b"|".join(parts)


def kc_key(vehicle, travel_points: int, rack_points: int, bench=None) -> tuple:
    """The key of :func:`default_kc`'s solved tables: the kinematic fingerprint (hardpoints,
    steering, travel range), the wheelbase (the Ackermann curves), the resolution (points in travel
    and rack) and the bench function ``bench`` (a replaced :func:`~offhighway.kinematics.kc_tables`
    is not served another's tables).  Not the CoG height or the brake share: the anti-dive curves
    that depend on them are derived from the kept tables (:meth:`KCTables.with_anti_dive
    <offhighway.kinematics.KCTables.with_anti_dive>`), so the load cases of a design share one
    solve."""
    w = np.array([vehicle.geometry["w"]], dtype=float).tobytes()
    return (_kinematic_fingerprint(vehicle), w, int(travel_points), int(rack_points), bench)


def default_kc(vehicle, travel_points: int = KC_POINTS[0], rack_points: int = KC_POINTS[1]):
    """K&C tables over the travel between the end stops (plus a margin beyond them) and the full
    rack stroke: solved once per :func:`kc_key` and shared by every vehicle with that key, with
    the anti-dive curves for this vehicle's CoG height and front brake share (one tables object per
    kept solve and those values, so that its packed coefficients are kept with it; ``meta`` names
    the vehicle the tables were first solved for)."""
    from ..kinematics import kc_tables

    key = kc_key(vehicle, travel_points, rack_points, kc_tables)
    solved = _KC_CACHE.get(key)
    if solved is None:
        fs = vehicle.front_suspension
        stroke = vehicle.steering.stroke
        solved = _KC_CACHE.put(
            key,
            kc_tables(
                vehicle,
                travel=(fs.end_stops.rebound_travel - KC_MARGIN, fs.end_stops.bump_travel + KC_MARGIN, travel_points),
                rack=(-stroke, stroke, rack_points),
            ),
        )
    basis = (float(vehicle.geometry["h_cog"]), float(vehicle.geometry["w"]), float(vehicle.drive.brake_front_share))
    kc = _KC_LOADED.get(basis, solved)
    if kc is None:
        kc = _KC_LOADED.put(basis, solved.with_anti_dive(*basis), solved)
    return kc


def kc_block(kc) -> np.ndarray:
    """The K&C tables ``kc`` packed for the model (read-only): per side, per cell, the bicubic
    Hermite patch of each of :data:`KC_QUANTITIES` as 16 monomial coefficients (cell-major: one
    cell's quantities are contiguous), left side then right.  Kept per tables object."""
    owner = getattr(kc, "geometry_tables", kc)  # tables for another load share the solve's block
    block = _KC_BLOCKS.get((), owner)
    if block is not None:
        return block
    nt, nr = len(kc.travel), len(kc.rack)
    dt_kc, dr_kc = kc.travel[1] - kc.travel[0], kc.rack[1] - kc.rack[0]
    sides = [
        np.stack([cell_coefficients(*kc.flat(side, q), nt, nr, dt_kc, dr_kc) for q in KC_QUANTITIES], axis=2).ravel()
        for side in ("left", "right")
    ]
    block = np.concatenate(sides)
    block.setflags(write=False)
    return _KC_BLOCKS.put((), block, owner)


def _bodies_fingerprint(vehicle, names=None) -> bytes:
    """Each body's (of ``names``, default every body) name, mass [kg], CoG [m] and inertia
    [kg m^2], as bytes."""
    parts = []
    for name in sorted(vehicle.bodies if names is None else names):
        b = vehicle.bodies[name]
        parts.append(
            name.encode()
            + np.concatenate(
                [[float(b.mass)], np.asarray(b.cog, dtype=float).ravel(), np.asarray(b.inertia, dtype=float).ravel()]
            ).tobytes()
        )
    return b"|".join(parts)


def unsprung_inertia(vehicle) -> tuple[dict, dict]:
    """The left and right front corners' linkage inertia seen by the travel
    (:func:`offhighway.kinematics.inertia.inertial_unsprung_mass`: ``mass``, ``coupling``,
    ``moment``, ``momentum``), kept by the kinematics and the bodies (a spring or damper variant shares it; a
    mass variant of the corner's bodies recomputes; a load case's masses on the sprung body do
    not: only the corner's moving bodies enter)."""
    from ..suspension.templates import template_for

    tpl = template_for(vehicle, "left")
    corner = tpl.body_frames(np.zeros((1, tpl.n_unknowns)), np.zeros(1))
    key = (_kinematic_fingerprint(vehicle), _bodies_fingerprint(vehicle, [n for n in corner if n in vehicle.bodies]))
    sides = _UNSPRUNG.get(key)
    if sides is None:
        from ..kinematics.inertia import inertial_unsprung_mass

        sides = []
        for side in ("left", "right"):
            r = inertial_unsprung_mass(vehicle, side)
            moment = np.array(r["moment"], dtype=float)
            moment.setflags(write=False)
            momentum = np.array(r["momentum"], dtype=float)
            momentum.setflags(write=False)
            sides.append({"mass": r["mass"], "coupling": r["coupling"], "moment": moment, "momentum": momentum})
        sides = _UNSPRUNG.put(key, tuple(sides))
    return sides


def inertial_unsprung_masses(vehicle) -> tuple[float, float]:
    """The travel's inertia [kg] of the left and right front corners (:func:`unsprung_inertia`)."""
    return tuple(s["mass"] for s in unsprung_inertia(vehicle))


def chassis_body(vehicle, eq=None):
    """The RT chassis: refined sprung body + rear hubs + rear wheels (spin inertia excluded).

    Returns (mass [kg], CoG [m, chassis frame], inertia about the CoG [kg m^2]).  The mass and the
    inertia are the study's lumping (eqs 3.7-3.12: the links' ``perc_sprung`` shares at the axle
    CoG); the CoG is placed so that the chassis and the two front unsprung particles at the wheel
    centres have the vehicle's own first moment of mass (every body at its CoG, as the multibody
    model carries them): ``m_c c + m_us (A_l + A_r) = m_total cog_total``.  The lumping alone puts
    the links' and uprights' weight up to 0.2 m from where it is (the tie rods' CoGs sit 0.17 m
    behind the axle CoG): on the bundled tractor 2.2 N of front tyre load and 3.5 N of strut force.
    The inertia stays the lumping's about its own CoG (the shift, 0.24 mm on the bundled tractor,
    changes it by ``m_c |shift|^2``, 3e-4 kg m^2)."""
    eq = equilibrium(vehicle) if eq is None else eq
    b = vehicle.bodies
    mirror = np.array([1.0, -1.0, 1.0])
    mir = np.diag(mirror)
    wheel_r = b["wheel_r"].inertia.copy()
    wheel_r[1, 1] = 0.0  # the spin inertia belongs to the spin DOF
    parts = [(eq.sprung_mass, eq.sprung_cog, eq.sprung_inertia)]
    for body, inertia in ((b["wheel_r"], wheel_r), (b["strut_r"], b["strut_r"].inertia)):
        parts.append((body.mass, body.cog, inertia))
        parts.append((body.mass, body.cog * mirror, mir @ inertia @ mir))
    mc, _cog_lumped, Ic = combine(parts)
    centres = np.asarray(vehicle.hardpoints_side("left")["A"], dtype=float) + vehicle.hardpoints_side("right")["A"]
    cog = (eq.total_mass * np.asarray(eq.total_cog, dtype=float) - eq.unsprung_mass_f * centres) / mc
    return mc, cog, Ic


def _force_laws(vehicle):
    """The spring's (length [m], force [N]) and the damper's (velocity [m/s], force [N]) tables (a
    linear law as its two-point table)."""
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
    return spr, dmp


def _assemble(blocks) -> tuple[np.ndarray, dict]:
    """One parameter array: :data:`N_SCALARS` zero scalar slots, then each ``(name, array)`` of
    ``blocks`` flattened as float64, in order; returns it and each block's offset by name.  Allocated
    once (from the pool of parameter arrays) and each block written once (the road block of a rough
    track is ~50 MB)."""
    flat = [(name, np.ascontiguousarray(arr, dtype=float)) for name, arr in blocks]
    offsets: dict[str, Any] = {}
    pos = N_SCALARS
    for name, arr in flat:
        offsets[name] = pos
        pos += arr.size
    p = PARAMETER_ARRAYS.assemble(pos, [(offsets[name], arr) for name, arr in flat])
    p[:N_SCALARS] = 0.0
    return p, offsets


def build(vehicle, road: RoadGrid, kc=None, combined: bool = True, keep_road: bool = True) -> RTSetup:
    """Pack ``vehicle`` (and the sampled ``road``) into the model's parameter array (a new array,
    the caller's own; the large blocks in it are copies of the kept K&C coefficients and road).
    ``keep_road=False``: a one-off road, not kept for later setups (:func:`contact_road_block`)."""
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
    spr, dmp = _force_laws(vehicle)
    nt, nr = len(kc.travel), len(kc.rack)

    # the blocks behind the scalar slots, in this order
    blocks: list[tuple[str, np.ndarray]] = [
        ("kc", kc_block(kc)),
        ("spring", np.concatenate(spr)),
        ("damper", np.concatenate(dmp)),
        ("tyres", np.concatenate(packs)),
    ]
    blocks += [(f"vertical{i}", vt) for i, (_tp, vt, _x) in enumerate(tyre_packs)]
    blocks += [
        ("road", contact_road_block(vehicle, road, eq, keep=keep_road)),
        ("stops", vehicle.front_suspension.end_stops.packed()),
    ]
    strut = getattr(vehicle.front_suspension, "strut", None)
    if strut is not None:
        blocks += [("strut", strut.packed()), ("levelling", levelling_params(strut))]
    p, offsets = _assemble(blocks)
    vt_offsets = [offsets[f"vertical{i}"] for i in range(len(tyre_packs))]

    p[P_G] = g["g"]
    p[P_MC] = mc
    p[P_M_US] = eq.unsprung_mass_f
    # the travel's inertia: the linkage's kinetic energy mapped onto the wheel-centre particle, its
    # coupling with the chassis (the linkage's momentum along the path) and the linkage's angular
    # momentum about the wheel centre, per unit travel rate; and the travel's weight, gravity on the
    # linkage's momentum per unit travel rate (virtual work: the links carry their own weight, not
    # the study's perc_sprung split, on the travel)
    for i, us in enumerate(unsprung_inertia(vehicle)):
        p[P_M_US_DYN + i] = us["mass"]
        p[P_M_US_CPL + i] = us["coupling"]
        p[P_US_H + 3 * i : P_US_H + 3 * i + 3] = us["moment"]
        p[P_US_P + 3 * i : P_US_P + 3 * i + 3] = us["momentum"]
    p[P_IC : P_IC + 9] = Ic.ravel()
    for i, c in enumerate(centres):
        p[P_D0 + 3 * i : P_D0 + 3 * i + 3] = np.asarray(c) - cog
    p[P_IW : P_IW + 4] = [vehicle.bodies["wheel_f"].inertia[1, 1]] * 2 + [vehicle.bodies["wheel_r"].inertia[1, 1]] * 2
    p[P_REF : P_REF + 3] = np.array([-g["w_f"], 0.0, g["h_cog"]]) - cog
    p[P_SEAT : P_SEAT + 3] = np.asarray(g["seat_point"]) - cog
    p[P_FRONT_AXLE : P_FRONT_AXLE + 3] = -cog
    d = vehicle.drive
    p[P_DRIVE_SHARE : P_DRIVE_SHARE + 4], p[P_BRAKE_SHARE : P_BRAKE_SHARE + 4] = wheel_shares(d)
    p[P_COMBINED] = 1.0 if combined else 0.0
    p[P_BRAKE_EPS] = BRAKE_EPS
    p[P_KC_NT], p[P_KC_NR] = nt, nr
    p[P_KC_T0], p[P_KC_DT] = kc.travel[0], kc.travel[1] - kc.travel[0]
    p[P_KC_R0], p[P_KC_DR] = kc.rack[0], kc.rack[1] - kc.rack[0]
    p[P_KC_OFF] = offsets["kc"]
    p[P_SPR_N], p[P_SPR_OFF] = len(spr[0]), offsets["spring"]
    p[P_DMP_N], p[P_DMP_OFF] = len(dmp[0]), offsets["damper"]
    p[P_TY_N], p[P_TY_OFF] = ty_n, offsets["tyres"]
    p[P_VT_OFF : P_VT_OFF + 4] = vt_offsets
    for i, (_tp, _vt, extra) in enumerate(tyre_packs):
        p[P_TX + 8 * i : P_TX + 8 * i + 8] = extra
    p[P_ROAD_OFF] = offsets["road"]
    p[P_STOP_OFF] = offsets["stops"]
    p[P_ROAD_NX], p[P_ROAD_NY] = road.z.shape
    for layer in range(2):  # a level layer's tyres skip the interpolation (its result is known)
        p[P_ROAD_LEVEL + layer] = float(all_zero(p, offsets["road"] + 7 + layer * road.z.size, road.z.size))
    # the struts' design length |R2 - R1| per side: the compression is measured from it
    p[P_STRUT_L0], p[P_STRUT_L0 + 1] = (float(np.linalg.norm(hp["R2"] - hp["R1"])) for hp in (hp_l, hp_r))
    if strut is not None:
        p[P_STRUT_ON] = 1.0
        p[P_STRUT_OFF], p[P_STRUT_N] = offsets["strut"], strut.packed().size
        p[P_LV_OFF] = offsets["levelling"]
    setup = RTSetup(
        p=p,
        chassis_mass=mc,
        chassis_cog=cog,
        chassis_inertia=Ic,
        unsprung_mass=eq.unsprung_mass_f,
        kc=kc,
        tires={k: v[0] for k, v in tires.items()},
        info={
            "equilibrium": eq,
            "offsets": offsets,
            "vertical_n": VERTICAL_TABLE.size,
            "grid": road,
            "strut": strut,
            "stops": vehicle.front_suspension.end_stops,
        },
    )
    return setup
