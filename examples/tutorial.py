# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Ballast a tractor and compare it, end to end
#
# The task: the `hydro` tractor (hydro-pneumatic front struts) against the same tractor with
# 800 kg of front weights and a 3 MPa strut precharge, on the ISO 5008 rough track (ride) and the
# ISO 3888-2 moose test (roll), in the real-time model (RT) and the multibody reference (MB).
#
# Run it as a script (`python examples/tutorial.py`) or open it as a notebook with jupytext.
# `OFFHIGHWAY_TUTORIAL_QUICK=1` shortens the maneuvers to a few seconds (the test suite runs it
# so); `OFFHIGHWAY_TUTORIAL_OUT` sets the output folder (default `out/tutorial`).
#
# The same task as one command (docs/compare.md):
#
# ```sh
# offhighway compare --vehicle hydro \
#     --variant "ballasted=hydro+front_suspension.strut.precharge_pressure=3e6+mass=front weights,800,0.9,0,0.75,150,40,150" \
#     --maneuver iso5008-rough --maneuver moose --model both --out out/compare
# ```

# %%
import os
from pathlib import Path

import offhighway as oh

QUICK = os.environ.get("OFFHIGHWAY_TUTORIAL_QUICK", "") not in ("", "0")
OUT = Path(os.environ.get("OFFHIGHWAY_TUTORIAL_OUT", "out/tutorial"))
OUT.mkdir(parents=True, exist_ok=True)

# %% [markdown]
# ## 1. The variant
#
# A variant is a value: dotted vehicle-file keys changed and masses added to the sprung body
# (by the parallel-axis theorem).  Position in the chassis frame [m]: 0.9 m ahead of the front
# axle, 0.75 m up; the inertia about the weights' own CoG [kg m^2].

# %%
hydro = oh.load_vehicle("hydro")
ballasted = hydro.with_changes(
    {"front_suspension.strut.precharge_pressure": 3.0e6},                 # Pa
    masses=[{"name": "front weights", "mass": 800.0, "position": [0.9, 0.0, 0.75],
             "inertia": [150.0, 40.0, 150.0]}])
ballasted.save(OUT / "ballasted.toml")            # the same as `offhighway vehicle derive ... --out`
eq0, eq1 = oh.equilibrium(hydro), oh.equilibrium(ballasted)
print(f"mass {eq0.total_mass:.0f} kg -> {eq1.total_mass:.0f} kg; front tyre load "
      f"{eq0.refined['Fz_tire_f']:.0f} N -> {eq1.refined['Fz_tire_f']:.0f} N")

# %% [markdown]
# ## 2. Compare: 2 vehicles x 2 maneuvers x 2 models
#
# `oh.compare` runs every combination (a progress bar on stderr), computes each maneuver's KPIs
# from the study metric library and, with `out=`, writes `kpis.csv`, `kpis.json`, `runs.mf4` and
# `report.html`.  The quick run starts the rough track at once (`x_track=0.5` m) and stops the
# moose after its first lane change.

# %%
if QUICK:
    maneuvers = ["iso5008-rough:x_track=0.5:duration=2", "moose:duration=7.5"]
else:
    maneuvers = ["iso5008-rough", "moose"]
comp = oh.compare({"hydro": hydro, "ballasted": ballasted}, maneuvers, models="both", out=OUT / "compare")
print(comp.format_table())

# %% [markdown]
# Single values by vehicle, maneuver label, model and KPI (units: `oh.compare.KPIS[name].unit`;
# the table's files keep SI, angles in deg):

# %%
rough, moose = list(comp.kpis)                    # the maneuver labels, in the order given
for model in comp.models:
    p0 = comp.value("hydro", rough, model, "strut.peak_pressure")
    p1 = comp.value("ballasted", rough, model, "strut.peak_pressure")
    r0 = comp.value("hydro", moose, model, "roll.peak")
    r1 = comp.value("ballasted", moose, model, "roll.peak")
    print(f"{model}: peak strut pressure {p0 / 1e5:.1f} -> {p1 / 1e5:.1f} bar; "
          f"moose peak roll {r0:.2f} -> {r1:.2f} deg")

# %% [markdown]
# ## 3. Plots
#
# Every run of a maneuver overlaid (colour: vehicle; solid RT, dashed MB), and the KPIs of the
# ballasted tractor against the baseline in %.  Both are matplotlib figures.

# %%
fig = comp.overlay_figure(moose, ["chassis.roll", "chassis.ay", "tire_fl.fz", "tire_rl.fz", "strut_fl.pressure",
                                  "susp_fl.travel"])
fig.savefig(OUT / "moose_overlay.png", dpi=90)
comp.kpi_figure(rough).savefig(OUT / "rough_kpis.png", dpi=90)
print("report:", (OUT / "compare" / "report.html").resolve())

# %% [markdown]
# ## 4. The runs in one MDF4 file
#
# `runs.mf4` holds a channel group per run; any MDF4 tool reads it.  `offhighway.mdf.read_mdf`
# gives one group back as a `Result`; the embedded JSON says which run each group is.

# %%
from offhighway.mdf import read_mdf  # noqa: E402

mf4 = OUT / "compare" / "runs.mf4"
first = read_mdf(mf4, group=0)
for entry in first.meta["runs"]:
    print(f"group {entry['group']}: {entry['vehicle']} | {entry['maneuver']} | {entry['model']}")
mb_moose = read_mdf(mf4, group=next(e["group"] for e in first.meta["runs"]
                                    if e["vehicle"] == "ballasted" and e["maneuver"] == moose and e["model"] == "mb"))
print(f"ballasted MB moose: {len(mb_moose.t)} samples, max |roll| "
      f"{abs(mb_moose['chassis.roll']).max():.4f} {mb_moose.units['chassis.roll']}")
