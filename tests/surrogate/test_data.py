"""The rig's training segments: the rates they reach, and a hold-out that spares every kind."""

import math
import re

import numpy as np

from offhighway.surrogate.data import RANDOM, RIG_STEP, SWEEPS, rig_segments


def test_each_sweep_reaches_its_rate_cap_or_its_amplitude_at_the_top_frequency(hydro):
    """A sweep's peak rate is the smaller of its cap and 2 pi 15 Hz times its amplitude (the
    amplitude cut back as cap / (2 pi f) above the frequency where the cap binds)."""
    strut = hydro.front_suspension.strut
    segs = rig_segments(strut, seed=0, scale=0.2)
    sweeps = [s for s in segs if s[0].startswith("rig:sweep") and s[0].endswith("load 1")]
    assert len(sweeps) == len(SWEEPS)
    for (name, x, v, _q, _st), (amp, cap) in zip(sweeps, SWEEPS):
        expected = min(cap, 2 * math.pi * 15.0 * amp)
        assert abs(np.abs(v).max() / expected - 1) < 0.03, (name, np.abs(v).max(), expected)
        assert np.abs(x).max() <= amp + 1e-12
        assert np.allclose(v, np.gradient(x, RIG_STEP))
    # the fastest sweep reaches what a bump or a rough track gives the strut
    assert max(cap for _a, cap in SWEEPS) >= 1.0


def test_the_fast_random_segments_reach_about_one_metre_per_second(hydro):
    segs = rig_segments(hydro.front_suspension.strut, seed=0, scale=1.0)
    rms, f_lo, f_hi = RANDOM[-1]
    tag = f"rig:random {rms * 1e3:g} mm rms, {f_lo:g}-{f_hi:g} Hz"
    fast = [np.abs(v).max() for name, _x, v, _q, _st in segs if name.startswith(tag)]
    assert len(fast) == 5 and min(fast) > 0.7 and max(fast) > 0.9, fast


def test_every_kind_of_rig_segment_is_trained_on_and_held_out_somewhere(rig_data):
    """Every fourth segment is held out; with seven kinds per load the held-out kind rotates."""
    kinds = {}
    for k, name in enumerate(rig_data.sources):
        kind = re.sub(r", load [0-9.]+$", "", name)
        rows = rig_data.segment == k
        kinds.setdefault(kind, set()).add(int(rig_data.split[rows][0]))
    per_load = [k for k in kinds if not k.startswith("rig:load step")]
    assert len(per_load) == len(SWEEPS) + len(RANDOM)
    for kind in per_load:
        assert kinds[kind] == {0, 1}, (kind, kinds[kind])
