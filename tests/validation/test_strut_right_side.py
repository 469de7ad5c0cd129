"""Both models with the hydro-pneumatic struts on a bump under the RIGHT wheels: the right strut's
channels (which the left-side validation never looks at) agree between the real-time and the
multibody model within the validation's gate, and far closer than the other side's channels
do, so a right strut fed the left's motion, states or flow in either model shows."""

import pytest

import offhighway as oh
from offhighway.maneuvers.standard import standard
from offhighway.validation.compare import align, nrmse_pct

#: the validation's default pass gate, NRMSE [%] (docs/validation.md)
GATE = 5.0


@pytest.mark.slow
def test_right_side_strut_channels_agree_between_the_models_on_a_right_side_bump():
    hydro = oh.load_vehicle("hydro")
    man = standard("bump", hydro, side="right", duration=2.5, x_bump=2.0)
    rt = oh.simulate(hydro, man, model="rt")
    mb = oh.simulate(hydro, man, model="mb")
    names = ("strut_{}.force", "strut_{}.pressure", "strut_{}.gas_temperature", "susp_{}.travel", "tire_{}.fz")
    channels = [n.format(s) for n in names for s in ("fl", "fr")]
    _t, al = align(rt, mb, channels)
    for name in names:
        right = nrmse_pct(*al[name.format("fr")])
        crossed = nrmse_pct(al[name.format("fl")][0], al[name.format("fr")][1])  # RT left vs MB right
        assert right < GATE, (name, right)
        # the strut's own channels agree to well inside the gate; the sides differ by far more
        if name.startswith("strut"):
            assert right < GATE / 5, (name, right)
        assert crossed > 5 * right, (name, right, crossed)
