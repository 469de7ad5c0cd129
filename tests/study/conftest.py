"""Small study files for the study tests: a few seconds of the ISO 5008 rough track and a bump,
two damping/spring variables, two load cases."""

import textwrap

import pytest

SMALL = """
[study]
name = "{name}"
vehicle = "default"
sampler = "{sampler}"
population = 4
trials = {trials}
startup_trials = {startup}
seed = 7
batch = {batch}

[[variables]]
path = "front_suspension.damper.coefficient"
low = 3000.0
high = 14000.0
log = true

[[variables]]
path = "front_suspension.spring.rate"
low = 100000.0
high = 160000.0

[[load_cases]]
name = "as built"

[[load_cases]]
name = "rear implement"
[[load_cases.masses]]
name = "mounted implement"
mass = 600.0
position = [-3.6, 0.0, 0.9]
inertia = [300.0, 150.0, 300.0]

[[scenarios]]
name = "rough"
maneuver = "iso5008-rough"
options = {{ duration = 3.0 }}

[[objectives]]
name = "comfort"
metric = "seat.a_w_z"
aggregate = "max"

[[objectives]]
name = "front tyre load"
metric = "tyre_load.dlc_front"
aggregate = "weighted"

[[constraints]]
name = "wheel lift"
metric = "tyre_load.min_ratio_front"
aggregate = "min"
lower = 0.3
"""


def small_study_text(name="small", sampler="nsga2", trials=6, startup=4, batch=2) -> str:
    return textwrap.dedent(SMALL.format(name=name, sampler=sampler, trials=trials, startup=startup, batch=batch))


@pytest.fixture
def small_study(tmp_path):
    def make(**kw):
        path = tmp_path / f"{kw.get('name', 'small')}.toml"
        path.write_text(small_study_text(**kw))
        return path

    return make
