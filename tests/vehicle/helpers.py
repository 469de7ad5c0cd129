"""Helpers for vehicle tests: the default file as a dict, and writing variants."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

DATA = Path(__file__).resolve().parents[2] / "src" / "offhighway" / "data"
DEFAULT_FILE = DATA / "default_tractor.toml"


def default_dict() -> dict:
    return copy.deepcopy(tomllib.loads(DEFAULT_FILE.read_text()))


def simple_vehicle_toml(front_tir: Path, rear_tir: Path, extra: str = "", **override) -> str:
    """A second, simple vehicle with round numbers (hand-checkable equilibrium)."""
    v = dict(m_sp=1000.0, perc_sprung=0.5, w=2.0, w_f=1.0, x_axle_cog=0.0)
    v.update(override)
    return f"""
[meta]
name = "round-number test vehicle"

[masses]
m_sp = {v["m_sp"]}
m_wheel_f = 20.0
m_wheel_r = 30.0
m_strut_f = 10.0
m_strut_r = 20.0
m_axle = 100.0
m_wishbone_up = 5.0
m_wishbone_low = 10.0
m_steer_link = 5.0
m_steer_cyl = 10.0
perc_sprung = {v["perc_sprung"]}

[geometry]
w = {v["w"]}
w_f = {v["w_f"]}
h_cog = 0.8
x_axle_cog = {v["x_axle_cog"]}
z_axle_cog = 0.5
track_f = 1.6
track_r = 1.6
overall_width = 1.9
g = 10.0

[inertias]
I_sp = [300.0, 800.0, 900.0]
I_axle = [10.0, 2.0, 10.0]
I_wheel_f = [1.0, 1.5, 1.0]
I_wheel_r = [2.0, 3.0, 2.0]
I_strut_f = [0.5, 0.5, 0.5]
I_strut_r = [1.0, 1.0, 1.0]
I_wishbone_up = [0.1, 0.1, 0.15]
I_wishbone_low = [0.2, 0.2, 0.3]
I_steer_link = [0.05, 0.001, 0.05]
I_steer_cyl = [0.2, 0.001, 0.2]

[front_suspension]
travel_min = -0.06
travel_max = 0.06

[front_suspension.hardpoints]
A  = [ 0.00, 0.80, 0.50]
B  = [ 0.00, 0.80, 0.00]
C1 = [ 0.15, 0.35, 0.70]
C2 = [-0.15, 0.35, 0.70]
D  = [ 0.00, 0.70, 0.30]
E1 = [ 0.20, 0.30, 0.30]
E2 = [-0.20, 0.30, 0.30]
K  = [ 0.00, 0.68, 0.70]
M  = [-0.15, 0.69, 0.45]
N  = [-0.15, 0.32, 0.45]
R1 = [ 0.00, 0.55, 0.30]
R2 = [ 0.00, 0.45, 0.85]
W  = [ 0.00, 0.70, 0.50]

[front_suspension.spring]
rate = 60000.0
force_at_design = 4000.0

[front_suspension.damper]
coefficient = 3000.0

[steering]
stroke = 0.1

[drive]
engine_power = 50000.0
max_wheel_torque = 8000.0
max_brake_torque = 10000.0

[tires]
front = "{front_tir.as_posix()}"
rear = "{rear_tir.as_posix()}"

[rear_axle]
wheel_center_z = 0.5
{extra}
"""
