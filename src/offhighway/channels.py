"""The standard output channels every vehicle model returns, with their units.

Both the multibody and the real-time model fill the same names, so comparing
two results is a join on channel names.  Conventions:

* inertial frame ISO 8855 (x forward at the start, y left, z up), metres;
* ``chassis.*``: the chassis **reference point** is the vehicle file's
  sprung-mass CoG ``(-w_f, 0, h_cog)`` of the chassis frame, a material point
  of the chassis (the same point in both models whatever their lumping);
  roll, pitch, yaw are ISO 8855 Cardan angles (z-y-x) of the chassis frame;
  velocities, accelerations and rates are components in **chassis axes**;
  accelerations are kinematic (gravity not included);
* ``seat.*``: acceleration of the driver's seat point (``geometry.seat_point``)
  in chassis axes, the input of ISO 2631 comfort metrics;
* ``wheel_XX.center.*``: wheel-centre position in the inertial frame;
  ``wheel_XX.omega``: spin rate relative to the wheel carrier, forward rolling +;
* ``susp_fX.travel``: vertical (chassis z) displacement of the wheel centre
  relative to the chassis from the design position, bump +;
  ``susp_fX.damper_length`` / ``damper_velocity``: R1-R2 length and its rate;
  ``susp_fX.stop_force``: the bump (< 0) or rebound (> 0) stop's force on the wheel along its
  travel, 0 off the stops;
* ``steer_fX.angle``: road-wheel steer angle about chassis z, left turn +;
* ``tire_XX.*``: tyre forces and moments in the TYDEX/ISO W-axis system, slips;
  ``tire_XX.airborne`` 1 while the tyre carries no load, else 0;
* ``axle_f.ltr``, ``axle_r.ltr``: each axle's load transfer ratio ``(Fz_left - Fz_right) /
  (Fz_left + Fz_right)``, +1 with the right wheel lifted (:mod:`offhighway.wheel.loads`);
* ``strut_fX.*`` (a vehicle with hydro-pneumatic front struts only): ``force`` the strut's
  push-apart force (compression +), ``pressure`` the piston-side cylinder pressure,
  ``gas_temperature`` the piston-side accumulator's gas temperature, ``oil_volume`` the oil the
  levelling has added since the design state (drained: negative);
* ``driver.*``: the driver's commands.

``XX`` is ``fl``, ``fr``, ``rl``, ``rr``.
"""

from __future__ import annotations

from typing import Any

CORNERS = ("fl", "fr", "rl", "rr")
FRONT = ("fl", "fr")
#: the axles, front and rear, as the ``axle_X.*`` channels name them
AXLES = ("f", "r")


#: the hydro-pneumatic strut's channels per front side, with their units
STRUT_CHANNELS = (("force", "N"), ("pressure", "Pa"), ("gas_temperature", "K"), ("oil_volume", "m^3"))


def standard_channels(strut: bool = False) -> dict[str, str]:
    """Ordered mapping channel name -> unit of the standard channel set (with ``strut``: of a
    vehicle with hydro-pneumatic front struts, which adds the ``strut_fX.*`` channels)."""
    ch: dict[str, str] = {}
    for c in ("x", "y", "z"):
        ch[f"chassis.{c}"] = "m"
    for a in ("roll", "pitch", "yaw"):
        ch[f"chassis.{a}"] = "rad"
    for c in ("vx", "vy", "vz"):
        ch[f"chassis.{c}"] = "m/s"
    for a in ("roll_rate", "pitch_rate", "yaw_rate"):
        ch[f"chassis.{a}"] = "rad/s"
    for c in ("ax", "ay", "az"):
        ch[f"chassis.{c}"] = "m/s^2"
    ch["chassis.speed"] = "m/s"
    for c in ("ax", "ay", "az"):
        ch[f"seat.{c}"] = "m/s^2"
    for w in CORNERS:
        for c in ("x", "y", "z"):
            ch[f"wheel_{w}.center.{c}"] = "m"
        ch[f"wheel_{w}.omega"] = "rad/s"
    for w in FRONT:
        ch[f"susp_{w}.travel"] = "m"
        ch[f"susp_{w}.damper_length"] = "m"
        ch[f"susp_{w}.damper_velocity"] = "m/s"
        ch[f"steer_{w}.angle"] = "rad"
        ch[f"susp_{w}.stop_force"] = "N"
    for w in CORNERS:
        for c in ("fx", "fy", "fz"):
            ch[f"tire_{w}.{c}"] = "N"
        for c in ("mx", "my", "mz"):
            ch[f"tire_{w}.{c}"] = "N*m"
        ch[f"tire_{w}.kappa"] = "-"
        ch[f"tire_{w}.alpha"] = "rad"
        ch[f"tire_{w}.gamma"] = "rad"
    for w in CORNERS:
        ch[f"tire_{w}.airborne"] = "-"
    for axle in AXLES:
        ch[f"axle_{axle}.ltr"] = "-"
    if strut:
        for w in FRONT:
            for name, unit in STRUT_CHANNELS:
                ch[f"strut_{w}.{name}"] = unit
    ch["driver.rack"] = "m"
    ch["driver.drive_torque"] = "N*m"
    ch["driver.brake_torque"] = "N*m"
    ch["driver.speed_target"] = "m/s"
    return ch


#: the channels the validation compares on every maneuver
VALIDATION_CHANNELS = (
    "wheel_fl.center.x",
    "wheel_fl.center.y",
    "wheel_fl.center.z",
    "chassis.roll",
    "chassis.pitch",
    "chassis.yaw",
    "chassis.az",
    "chassis.ay",
    "chassis.yaw_rate",
    "susp_fl.travel",
    "susp_fr.travel",
    "tire_fl.fz",
    "tire_fr.fz",
    "tire_rl.fz",
    "tire_rr.fz",
)
#: the channels the validation compares as well on a vehicle with hydro-pneumatic struts
STRUT_VALIDATION_CHANNELS = (
    "strut_fl.force",
    "strut_fr.force",
    "strut_fl.pressure",
    "strut_fr.pressure",
    "strut_fl.gas_temperature",
    "strut_fl.oil_volume",
)


def has_strut(vehicle: Any) -> bool:
    """Whether ``vehicle`` has hydro-pneumatic front struts (and so the ``strut_fX.*`` channels)."""
    return getattr(vehicle.front_suspension, "strut", None) is not None
