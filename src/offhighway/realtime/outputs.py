"""The real-time model's output row: one column per standard channel of a vehicle with struts, in
the order of :func:`offhighway.channels.standard_channels` (``strut=True``), less
``driver.speed_target`` (added from the schedule when a Result is made); a vehicle without
struts leaves their columns out of its Result.  After the channels come four diagnostic columns
that are not channels: per tyre fl, fr, rl, rr the bitmask of its Magic Formula inputs outside the
file's validity ranges (:mod:`offhighway.tire.limits`), counted into ``meta["tire_limits"]``.
:func:`offhighway.realtime.model.evaluate` fills a row; the block starts below are the columns
where each group of channels begins."""

from __future__ import annotations

from ..channels import CORNERS, standard_channels

#: the row's channel columns, in order
CHANNEL_COLUMNS: tuple[str, ...] = tuple(
    name for name in standard_channels(strut=True) if name != "driver.speed_target"
)
#: the diagnostic columns after them (not channels): each tyre's limited-input bitmask
LIMIT_COLUMNS: tuple[str, ...] = tuple(f"tire_{w}.limited" for w in CORNERS)
#: every column of the row, in order
COLUMNS: tuple[str, ...] = CHANNEL_COLUMNS + LIMIT_COLUMNS
#: channel name -> column
COLUMN: dict[str, int] = {name: i for i, name in enumerate(COLUMNS)}
#: length of an output row
N_OUT = len(COLUMNS)

#: first column of each block the model fills in a loop: wheel centres and spins (4 per wheel),
#: front suspensions (travel, damper length, damper velocity, steer, stop force: 5 per side), tyres (9 per
#: wheel: fx, fy, fz, mx, my, mz, kappa, alpha, gamma), the driver's commands (3)
O_WHEELS = COLUMN["wheel_fl.center.x"]
O_SUSPENSIONS = COLUMN["susp_fl.travel"]
O_TYRES = COLUMN["tire_fl.fx"]
#: the wheel-load indicators' block: airborne fl..rr, then the front and rear axles' LTR
O_LOADS = COLUMN["tire_fl.airborne"]
O_DRIVER = COLUMN["driver.rack"]
#: the struts' block (4 per side: force, pressure, gas temperature, oil volume)
O_STRUTS = COLUMN["strut_fl.force"]
#: the vertical tyre force's column of each wheel fl, fr, rl, rr
TYRE_FZ = tuple(COLUMN[f"tire_{w}.fz"] for w in CORNERS)
#: the first limited-input column (fl; then fr, rl, rr)
O_LIMITS = COLUMN[LIMIT_COLUMNS[0]]

# the loops in the model rely on these strides
assert COLUMN["wheel_fr.center.x"] - O_WHEELS == 4 and COLUMN["susp_fr.travel"] - O_SUSPENSIONS == 5
assert COLUMN["strut_fr.force"] - O_STRUTS == 4
assert COLUMN["tire_rr.airborne"] - O_LOADS == 3 and COLUMN["axle_r.ltr"] - O_LOADS == 5
assert COLUMN["tire_fr.fx"] - O_TYRES == 9 and COLUMN["driver.brake_torque"] == O_DRIVER + 2 == O_LIMITS - 1
assert O_LIMITS + 4 == N_OUT
