"""Drive and brake torques at the wheels, the same law in both vehicle models.

The driver's drive torque ``T`` [N m] (all wheels together) is split ``front_torque_share`` to
the front axle and the rest to the rear, half to each wheel of an axle (open differentials,
fixed split; a ``"rwd"`` layout sends everything to the rear).  The brake torque ``B`` is split
by ``brake_front_share`` likewise and opposes the wheel's spin *relative to its carrier*,
smoothed as ``-B_i tanh(omega_rel / BRAKE_EPS)`` so that a braked wheel holds at standstill
without a switching law.  Both torques act between the wheel and its carrier (the upright in
front, the chassis at the rear); positive drives the vehicle forward.
"""
from __future__ import annotations

import math

import numpy as np

from .._numba import njit

#: brake torque fades to zero over this relative spin rate [rad/s] (smooth sign, holds at rest)
BRAKE_EPS = 0.5


def front_drive_share(drive) -> float:
    """Share of the drive torque on the front axle [-] of a vehicle's ``drive`` section."""
    return float(drive.front_torque_share) if drive.layout == "4wd" else 0.0


def wheel_shares(drive) -> tuple[np.ndarray, np.ndarray]:
    """(drive shares, brake shares) of the wheels fl, fr, rl, rr [-], each summing to 1."""
    fs, bs = front_drive_share(drive), float(drive.brake_front_share)
    return (np.array([fs / 2, fs / 2, (1 - fs) / 2, (1 - fs) / 2]),
            np.array([bs / 2, bs / 2, (1 - bs) / 2, (1 - bs) / 2]))


@njit(cache=True)
def spin_torque(drive_torque, brake_torque, drive_share, brake_share, omega_rel, eps):
    """Torque [N m] about one wheel's spin axis: its share of the drive torque less its share of
    the brake torque, smoothed by the spin ``omega_rel`` [rad/s] relative to the carrier."""
    t = drive_torque * drive_share
    if brake_torque != 0.0:
        t -= brake_torque * brake_share * math.tanh(omega_rel / eps)
    return t
