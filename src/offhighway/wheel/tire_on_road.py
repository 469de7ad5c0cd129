"""One tyre on the road, from the wheel's state: the single implementation both vehicle models call.

:func:`tire_on_grid` takes the wheel centre's position and velocity, its
spin axis and spin rate (inertial frame), the tyre's transient slip states,
and a road sampled on a :class:`~offhighway.road.grid.RoadGrid`
(the same sampled road for both models), and returns the tyre's force and
moment on the wheel centre, the slip-state derivatives and the W-axis
channel values -- as a flat tuple of floats (no allocation: it sits in the
real-time model's inner loop).

Chain (each step is the tyre package's, :mod:`offhighway.road.grid`'s or
:mod:`offhighway.wheel.geometry`'s physics): road height and normal under the wheel centre
(single-point contact on the tyre's contact layer of the grid, bicubic; plus a post
displacement for the comfort bench) -> W-axis frame and inclination -> radial deflection of the disc ->
vertical force from the tyre's load-deflection curve plus damping (lift-off:
zero) -> effective rolling radius (MF 5.2 BREFF/DREFF/FREFF) -> slip velocities
-> transient-state derivatives (the states are the contact patch's carcass deflections
``u``, ``v`` [m]; the transient slips are ``u / sigma_kappa``, ``v / sigma_alpha`` with the MF 5.2
relaxation lengths, so a load swing that changes sigma changes the slip but cannot pump the state;
an unloaded tyre's deflections decay to zero at :data:`AIRBORNE_RATE`) -> MF 5.2 forces from the
transient slips, limited to the tyre file's validity ranges when its pack says so (the bitmask of
the inputs outside them is returned as ``limited``, :mod:`offhighway.tire.limits`) -> wrench
about the wheel centre.

Packing (:func:`pack_tire`): ``tp`` the tyre's MF parameter array
(:meth:`offhighway.tire.Tire.pack`), ``vt`` the load-deflection table
(deflection grid then force), ``extra`` = (vertical damping, R0, rho_Fz0,
BREFF, DREFF, FREFF, tau_x, tau_y).

Carcass damping (an addition to MF 5.2, off unless the tyre file asks for it): the Magic
Formula is fed ``kappa' + tau_x dkappa'/dt`` and ``alpha' + tau_y dalpha'/dt`` -- a damper
in parallel with the relaxation spring of the contact patch, so that the lightly damped
slip/spin oscillation of a heavily loaded tyre at walking speed (e.g. a rigid rear axle on
the ISO 5008 rough track) does not grow into a limit cycle.  The steady state is unchanged
(the derivatives vanish).  The time constants [s] are read from the ``.tir`` file's vendor
section ``[OFFHIGHWAY]`` keys ``CARCASS_DAMPING_TX`` / ``CARCASS_DAMPING_TY`` (default 0:
plain MF 5.2); commercial codes add comparable low-speed damping to their relaxation models.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .._atan import atan_poly
from .._numba import njit
from ..caches import BoundedCache
from ..road.grid import RoadGrid, contact_layers, grid_height_normal_at, layer_spec, level_grid_at
from ..tire.kernel import deflection_rhs_rates, mf_eval_flags
from .geometry import radial_contact_s, w_axis_frame_s, wrench_on_center_s

if TYPE_CHECKING:  # pragma: no cover
    from ..tire.model import Tire
    from ..vehicle.equilibrium import Equilibrium
    from ..vehicle.model import Vehicle

from .._typing import FloatArray

#: what :func:`tire_on_grid` returns: the values of :data:`RESULT_NAMES`, in order (``ok`` 1.0/0.0,
#: ``limited`` a bitmask)
TireResult = tuple[float, ...]

#: deflection grid of the tabulated load-deflection curve [m]
VERTICAL_TABLE = np.linspace(0.0, 0.30, 121)
#: decay rate [1/s] of an unloaded tyre's transient slips (time constant 5 ms)
AIRBORNE_RATE = 200.0
#: names of the returned values, in order
RESULT_NAMES = (
    "f_x",
    "f_y",
    "f_z",
    "m_x",
    "m_y",
    "m_z",  # wrench on the wheel centre, inertial
    "dkappa",
    "dalpha",
    "rate_kappa",
    "rate_alpha",  # deflection-state derivatives [m/s], decay rates
    "fx",
    "fy",
    "fz",
    "mx",
    "my",
    "mz",  # W-axis tyre forces and moments
    "gamma",
    "r_eff",
    "ok",
    "kappa",
    "alpha",  # ..., the transient slips from the deflections
    "limited",
)  # bitmask of the MF inputs outside the ranges
#: positions in the returned tuple, by name (the wrench starts at R_F_X, the W-axis forces and
#: moments at R_WFX, six values each)
R_F_X, R_DKAPPA, R_DALPHA, R_RATE_KAPPA, R_RATE_ALPHA = 0, 6, 7, 8, 9
R_WFX, R_WFZ, R_GAMMA, R_R_EFF, R_OK, R_KAPPA, R_ALPHA, R_LIMITED = 10, 12, 16, 17, 18, 19, 20, 21
assert RESULT_NAMES[R_WFX] == "fx" and RESULT_NAMES[R_WFZ] == "fz" and RESULT_NAMES[R_OK] == "ok"
assert RESULT_NAMES[R_LIMITED] == "limited" and len(RESULT_NAMES) == R_LIMITED + 1


def pack_tire(tire: Tire, side: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(tp, vt, extra) float64 arrays for :func:`tire_on_grid` of ``tire`` mounted on ``side``."""
    tp = tire.pack(side)
    fz = np.asarray(tire.vertical_force(VERTICAL_TABLE, 0.0), dtype=float)
    vt = np.concatenate([VERTICAL_TABLE, fz])
    c = tire.params
    rho0 = c["FNOMIN"] * c["LFZO"] / tire.vertical_stiffness
    tir = getattr(tire, "tir", None)
    vendor = tir.sections.get("OFFHIGHWAY", {}) if tir is not None else {}
    tau_x = float(vendor.get("CARCASS_DAMPING_TX", 0.0))
    tau_y = float(vendor.get("CARCASS_DAMPING_TY", 0.0))
    extra = np.array(
        [tire.vertical_damping, tire.unloaded_radius, rho0, c["BREFF"], c["DREFF"], c["FREFF"], tau_x, tau_y]
    )
    return tp, vt, extra


#: recent packed roads (grid header then both contact layers, read-only) by the grid's identity and
#: what each axle's layer is computed from; the ISO 5008 rough corridor's is 47 MB
_ROAD_BLOCKS = BoundedCache(4, "contact road blocks")
#: this module's preparation caches by the name :mod:`offhighway.realtime.prep_cache` reports them under
CACHES = {"road_blocks": _ROAD_BLOCKS}


def contact_road_block(
    vehicle: Vehicle, grid: RoadGrid, eq: Equilibrium | None = None, keep: bool = True
) -> np.ndarray:
    """The grid's header (:attr:`~offhighway.road.grid.RoadGrid.header`, 7 values) followed by the
    contact layers of :func:`vehicle_contact_layers` (``2 * nx * ny`` heights [m]), as one
    read-only float64 array shared by every caller -- the road part of the real-time model's
    parameter array.  Each layer is stored x-fastest (node ``(i, j)`` at ``i + j nx``, the
    transpose of the grid's C order): a tyre driving along x then reads the same few cache lines
    step after step, and the next ones in sequence, where the C order puts every new row of its
    4 x 4 patch in lines of its own (the ISO 5008 rough corridor's layers are 47 MB, far beyond
    the caches).

    Kept for recent grids (by identity: a grid is immutable once sampled) and, per axle, what its
    layer is computed from (:func:`~offhighway.road.grid.layer_spec`: the contact model, and for an
    enveloping tyre its radius, cams and the contact length at the static load).  A change of the
    masses changes the static loads and so the enveloping layers' contact length: recomputed; a
    spring or damper change does not.  ``keep=False``: a one-off road (a tilt table's platform at
    one angle) is neither looked up nor kept, so it does not push the maneuvers' roads out."""
    if eq is None:
        from ..vehicle.equilibrium import equilibrium

        eq = equilibrium(vehicle)
    loads = eq.refined
    front, rear = vehicle.tire("front"), vehicle.tire("rear")
    fz_f, fz_r = loads["Fz_tire_f"], loads["Fz_tire_r_refined"]
    key = (layer_spec(front, fz_f), layer_spec(rear, fz_r))
    block: np.ndarray | None = _ROAD_BLOCKS.get(key, grid) if keep else None
    if block is None:
        layers = contact_layers(grid, front, rear, fz_f, fz_r, keep=keep)
        block = np.concatenate([grid.header, layers.transpose(0, 2, 1).ravel()])
        block.setflags(write=False)
        if keep:
            _ROAD_BLOCKS.put(key, block, grid)
    return block


def vehicle_contact_layers(vehicle: Vehicle, grid: RoadGrid, eq: Equilibrium | None = None) -> np.ndarray:
    """The road layers ``vehicle``'s front and rear tyres see on ``grid``
    (:func:`~offhighway.road.grid.contact_layers`) at its static tyre loads (eqs 3.3/3.4), shape
    ``(2, nx, ny)`` [m], the caller's own (writable) copy of :func:`contact_road_block`'s;
    ``eq``: the vehicle's :func:`~offhighway.vehicle.equilibrium`, if already computed."""
    block = contact_road_block(vehicle, grid, eq)
    nx, ny = grid.z.shape
    return block[block.size - 2 * grid.z.size :].reshape((2, ny, nx)).transpose(0, 2, 1).copy()


@njit(cache=True)
def table_value(vt: FloatArray, x: float) -> float:
    """Piecewise-linear table ``vt`` = (x grid [n], y [n]) at ``x``, continued linearly beyond both ends.
    The grid must be uniform (as :data:`VERTICAL_TABLE`): the cell is found in O(1)."""
    return table_value_at(vt, 0, vt.shape[0] // 2, x)


@njit(cache=True, inline="always")
def table_value_at(a: FloatArray, o: int, n: int, x: float) -> float:
    """:func:`table_value` of the table stored at ``a[o:o + 2 n]``."""
    dx = (a[o + n - 1] - a[o]) / (n - 1)
    u = (x - a[o]) / dx
    i = int(math.floor(u))
    i = 0 if i < 0 else (n - 2 if i > n - 2 else i)
    f = u - i
    value: float = a[o + n + i] + f * (a[o + n + i + 1] - a[o + n + i])
    return value


@njit(cache=True)
def effective_radius(extra: FloatArray, defl: float) -> float:
    """MF 5.2 effective rolling radius [m] at radial deflection ``defl`` [m]:
    ``Re = R0 - rho_Fz0 (DREFF atan(BREFF rho/rho_Fz0) + FREFF rho/rho_Fz0)``."""
    return effective_radius_at(extra, 0, defl)


@njit(cache=True, inline="always")
def effective_radius_at(a: FloatArray, o: int, defl: float) -> float:
    """:func:`effective_radius` with the tyre's ``extra`` values stored at ``a[o:o + 8]``."""
    rd = defl / a[o + 2]
    radius: float = a[o + 1] - a[o + 2] * (a[o + 4] * atan_poly(a[o + 3] * rd) + a[o + 5] * rd)
    return radius


@njit(cache=True)
def tire_on_grid(
    tp: FloatArray,
    vt: FloatArray,
    extra: FloatArray,
    rhead: FloatArray,
    rz: FloatArray,
    post_dz: float,
    cx: float,
    cy: float,
    cz: float,
    vx: float,
    vy: float,
    vz: float,
    sx: float,
    sy: float,
    sz: float,
    omega: float,
    u_x: float,
    u_y: float,
    mu_road: float,
    combined: int,
) -> TireResult:
    """Tyre wrench and slip dynamics of one wheel; see the module docstring.

    Inputs (inertial frame, SI): wheel centre (cx, cy, cz) [m] and its velocity (vx, vy, vz) [m/s];
    unit spin axis (sx, sy, sz) pointing to the vehicle's left; spin rate ``omega`` [rad/s]
    (forward rolling +); the contact patch's carcass deflections ``u_x``, ``u_y`` [m] (the transient
    states, :func:`offhighway.tire.kernel.deflection_rhs_rates`); ``post_dz`` [m] added to the road
    height; ``mu_road`` friction scaling; ``combined`` 1/0.  ``rz``: the contact layer's heights
    ``(nx, ny)``, C order.  Returns :data:`RESULT_NAMES`.
    """
    return tire_on_grid_at(
        tp,
        vt,
        0,
        vt.shape[0] // 2,
        extra,
        0,
        rhead,
        0,
        rz.ravel(),
        0,
        rz.shape[1],
        1,
        False,
        post_dz,
        cx,
        cy,
        cz,
        vx,
        vy,
        vz,
        sx,
        sy,
        sz,
        omega,
        u_x,
        u_y,
        mu_road,
        combined,
    )


@njit(cache=True, inline="always")
def tire_on_grid_at(
    tp: FloatArray,
    vt: FloatArray,
    o_vt: int,
    n_vt: int,
    extra: FloatArray,
    o_extra: int,
    hd: FloatArray,
    o_head: int,
    z: FloatArray,
    o_z: int,
    z_step_x: int,
    z_step_y: int,
    level: bool,
    post_dz: float,
    cx: float,
    cy: float,
    cz: float,
    vx: float,
    vy: float,
    vz: float,
    sx: float,
    sy: float,
    sz: float,
    omega: float,
    u_x: float,
    u_y: float,
    mu_road: float,
    combined: int,
) -> TireResult:
    """:func:`tire_on_grid` -- the one implementation -- with its tables read in place from flat
    storage, the form the real-time model's right-hand side inlines (no array views, no call):
    the load-deflection table (``n_vt`` deflections, then the forces) at ``vt[o_vt:]``, the
    ``extra`` values at ``extra[o_extra:]``, the grid's header at ``hd[o_head:]`` and its contact
    layer at ``z[o_z:]``, node ``(i, j)`` at ``z[o_z + i z_step_x + j z_step_y]``
    (:func:`~offhighway.road.grid.grid_height_normal_at`); ``level``: the layer's heights are all
    zero, so the interpolation is skipped for its known result
    (:func:`~offhighway.road.grid.level_grid_at`); ``tp`` is the tyre's MF pack."""
    if level:
        h, nx, ny, nz, ok = level_grid_at(hd, o_head, cx, cy)
    else:
        h, nx, ny, nz, ok = grid_height_normal_at(hd, o_head, z, o_z, z_step_x, z_step_y, cx, cy)
    h += post_dz
    xwx, xwy, xwz, ywx, ywy, ywz, gamma = w_axis_frame_s(sx, sy, sz, nx, ny, nz)
    rho, dx_, dy_, dz_ = radial_contact_s(cx, cy, cz, sx, sy, sz, cx, cy, h, nx, ny, nz)
    d_n = dx_ * nx + dy_ * ny + dz_ * nz
    r0 = extra[o_extra + 1]
    defl = r0 - rho
    defl_rate = (vx * nx + vy * ny + vz * nz) / d_n
    fz = 0.0
    if defl > 0.0:
        fz = table_value_at(vt, o_vt, n_vt, defl) + extra[o_extra] * defl_rate
        if fz < 0.0:
            fz = 0.0
    re = effective_radius_at(extra, o_extra, defl if defl > 0.0 else 0.0)
    # slip velocities (W axes); the MF kernel takes the transient slips as its slips
    vcx = vx * xwx + vy * xwy + vz * xwz
    vcy = vx * ywx + vy * ywy + vz * ywz
    vsx = vcx - omega * re
    dk, da, rk, ra, kap_p, alp_p, sk, sa = deflection_rhs_rates(tp, u_x, u_y, vcx, vsx, vcy, fz, gamma)
    if fz <= 0.0:
        # airborne: no contact, no slip -- the carcass deflection relaxes to zero at
        # AIRBORNE_RATE, so a wheel lands undeflected whatever it did in the air
        dk, da, rk, ra = -AIRBORNE_RATE * u_x, -AIRBORNE_RATE * u_y, AIRBORNE_RATE, AIRBORNE_RATE
    # the low-speed damping acts on the slips' rates, d kappa'/dt = (du/dt) / sigma_kappa
    fx, fy, mx, my, mz, lim = mf_eval_flags(
        tp,
        fz,
        kap_p + extra[o_extra + 6] * dk / sk,
        alp_p + extra[o_extra + 7] * da / sa,
        gamma,
        vcx,
        mu_road,
        combined,
    )
    fwx, fwy, fwz, mwx, mwy, mwz = wrench_on_center_s(
        fx, fy, fz, mx, my, mz, xwx, xwy, xwz, ywx, ywy, ywz, nx, ny, nz, rho * dx_, rho * dy_, rho * dz_
    )
    return (
        fwx,
        fwy,
        fwz,
        mwx,
        mwy,
        mwz,
        dk,
        da,
        rk,
        ra,
        fx,
        fy,
        fz,
        mx,
        my,
        mz,
        gamma,
        re,
        1.0 if ok else 0.0,
        kap_p,
        alp_p,
        lim,
    )
