"""The README's Python example runs as written, and gives what the README and the data docs say."""

import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


@pytest.mark.slow
def test_readme_example_runs_and_gives_the_documented_values():
    """Runs the block, then checks its names against statements made outside the code:

    * total mass 6902 kg and front static tyre load 13 541 N (``src/offhighway/data/default_tractor.md``,
      the mass table and the ``perc_sprung`` row, which also states the multibody static solve's 13 541 N);
      the axle loads balance the weight: 2 (Fz_f + Fz_r) = m g to 0.1 %;
    * the tyre call's signs (README "Conventions": W-axis, kappa positive driving; ``Tire.steady_state``:
      alpha > 0 gives Fy < 0 for PKY1 < 0) and |Fx| <= mu_x Fz, |Fy| <= mu_y Fz (peak factors D);
    * ``rt.units["chassis.roll"]`` is "rad" (README: SI inside, channels with units);
    * the RT model is the faster one by far: the README quotes ~0.02 s against ~10 s of CPU -- asserted > 20x;
    * the moose roll peak of the two models within 5 % (docs/validation.md: every channel within 5 % NRMSE).
    """
    text = README.read_text()
    block = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    assert len(block.strip().splitlines()) <= 12
    ns: dict = {}
    exec(compile(block, "README.md", "exec"), ns)
    eq, tire, rt, mb = ns["eq"], ns["tire"], ns["rt"], ns["mb"]
    assert eq.total_mass == pytest.approx(6902.0, abs=0.5)
    assert eq.refined["Fz_tire_f"] == pytest.approx(13541.0, abs=1.0)
    g = 9.81
    rear = eq.refined["Fz_tire_r_refined"] if "Fz_tire_r_refined" in eq.refined else eq.refined["Fz_tire_r"]
    assert 2 * (eq.refined["Fz_tire_f"] + rear) == pytest.approx(eq.total_mass * g, rel=1e-3)
    Fx, Fy = ns["Fx"], ns["Fy"]
    Dx, Dy = tire.peak_factors(13500.0, 0.0)
    assert 0 < Fx <= abs(Dx) and -abs(Dy) <= Fy < 0
    assert rt.units["chassis.roll"] == "rad"
    assert mb.meta["cpu_s"] / rt.meta["cpu_s"] > 20
    peak_rt, peak_mb = np.abs(rt["chassis.roll"]).max(), np.abs(mb["chassis.roll"]).max()
    assert peak_rt == pytest.approx(peak_mb, rel=0.05)


def test_readme_names_the_two_commands_and_every_cli_command():
    text = README.read_text()
    assert "make demo" in text and "make test" in text
    from offhighway.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.__class__.__name__ == "_SubParsersAction")
    for name in sub.choices:
        assert f"offhighway {name}" in text, name
