"""Drive and brake torques at the wheels, the same law in both vehicle models.

The driver's drive torque ``T`` [N m] (all wheels together) is split ``front_torque_share`` to
the front axle and the rest to the rear, half to each wheel of an axle (open differentials,
fixed split; a ``"rwd"`` layout sends everything to the rear).  The brake torque ``B`` is split
by ``brake_front_share`` likewise and opposes the wheel's spin *relative to its carrier*,
smoothed as ``-B_i tanh(omega_rel / BRAKE_EPS)`` so that a braked wheel holds at standstill
without a switching law.  Both torques act between the wheel and its carrier (the upright in
front, the chassis at the rear); positive drives the vehicle forward.

The smoothed law gives no torque at zero relative spin, so a braked wheel under a torque (on a
grade: the tyre's longitudinal force times its radius) creeps at the spin where
``B_i tanh(omega_rel / BRAKE_EPS)`` balances it.  A run that must stand still on a slope uses the
static hold law :func:`hold_torque` instead (the driver's ``brake_hold`` option): the brake
supplies whatever torque holds the wheel, up to its capacity.  Both laws agree on a wheel that
spins faster than its capacity's damping range (the brake slips with its full torque), so the
hold law only changes how a wheel stops and stands.
"""

from __future__ import annotations

from typing import Any

import math

import numpy as np

from .._numba import njit

#: brake torque fades to zero over this relative spin rate [rad/s] (smooth sign, holds at rest)
BRAKE_EPS = 0.5


def front_drive_share(drive: Any) -> float:
    """Share of the drive torque on the front axle [-] of a vehicle's ``drive`` section."""
    return float(drive.front_torque_share) if drive.layout == "4wd" else 0.0


def wheel_shares(drive: Any) -> tuple[np.ndarray, np.ndarray]:
    """(drive shares, brake shares) of the wheels fl, fr, rl, rr [-], each summing to 1."""
    fs, bs = front_drive_share(drive), float(drive.brake_front_share)
    return (
        np.array([fs / 2, fs / 2, (1 - fs) / 2, (1 - fs) / 2]),
        np.array([bs / 2, bs / 2, (1 - bs) / 2, (1 - bs) / 2]),
    )


@njit(cache=True)
def spin_torque(
    drive_torque: float, brake_torque: float, drive_share: float, brake_share: float, omega_rel: float, eps: float
) -> float:
    """Torque [N m] about one wheel's spin axis: its share of the drive torque less its share of
    the brake torque, smoothed by the spin ``omega_rel`` [rad/s] relative to the carrier."""
    t = drive_torque * drive_share
    if brake_torque != 0.0:
        t -= brake_torque * brake_share * math.tanh(omega_rel / eps)
    return t


#: the static hold law's damping on the spin relative to the carrier, per unit spin inertia [1/s]:
#: a held wheel's relative spin decays at this rate (RK3 at 10 ms is stable to ~250 1/s)
HOLD_RATE = 50.0


@njit(cache=True)
def hold_torque(
    drive_torque: float,
    brake_torque: float,
    drive_share: float,
    brake_share: float,
    omega_rel: float,
    other: float,
    damping: float,
) -> float:
    """Torque [N m] about one wheel's spin axis with a brake that holds statically (a stick law).

    The brake cancels ``other``, the wheel's other torques about its spin axis (the tyre's moment
    and the drive share), plus a damping ``damping * omega_rel`` [N m s/rad] on the spin relative
    to the carrier, saturated at the wheel's brake capacity ``brake_share * brake_torque``: below
    it the wheel's net torque is ``-damping * omega_rel`` (a standing wheel stays standing, whatever
    the torque on it); above it the brake slips with its full torque against the relative spin,
    as the smoothed law does at speed.  Returns the drive share less the brake torque (add the
    tyre's moment for the net torque, as for :func:`spin_torque`)."""
    t = drive_torque * drive_share
    cap = brake_torque * brake_share
    if cap <= 0.0:
        return t
    want = other + t + damping * omega_rel
    if want > cap:
        want = cap
    elif want < -cap:
        want = -cap
    return t - want
