"""Bad weights files give typed errors naming the file, the field and the value."""

import io
import json

import numpy as np
import pytest

from offhighway.errors import FileFormatError, InputError, InvalidValueError
from offhighway.suspension.surrogate_weights import load_weights


@pytest.fixture
def good(tiny, tmp_path):
    path = tmp_path / "w.npz"
    tiny[0].save(path)
    return path


def _rewrite(path, change):
    arrays = dict(np.load(path, allow_pickle=False))
    change(arrays)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    path.write_bytes(buf.getvalue())
    return path


def test_a_good_file_reads_back_equal(good, tiny):
    w = load_weights(good)
    assert w.layers == tiny[0].layers and w.formulation == "state-mlp"
    assert np.array_equal(w.weights[1], tiny[0].weights[1])
    assert w.header["seed"] == 3 and "scikit-learn" in w.header["libraries"]
    assert set(w.header["envelope"]) == set(w.inputs)


def _check(exc, path, field, value=None):
    assert isinstance(exc, InputError)
    assert exc.source == str(path) and exc.field == field, (exc.source, exc.field)
    if value is not None:
        assert exc.value == value
    assert str(path) in str(exc) and field in str(exc)


def test_missing_array(good):
    _rewrite(good, lambda a: a.pop("W1"))
    with pytest.raises(FileFormatError) as ei:
        load_weights(good)
    _check(ei.value, good, "W1")


def test_wrong_shape(good):
    _rewrite(good, lambda a: a.__setitem__("b0", np.zeros(5)))
    with pytest.raises(InvalidValueError) as ei:
        load_weights(good)
    _check(ei.value, good, "b0", (5,))


def test_nan_weight(good):
    def nan(a):
        a["W0"] = a["W0"].copy()
        a["W0"][2, 3] = np.nan

    _rewrite(good, nan)
    with pytest.raises(InvalidValueError) as ei:
        load_weights(good)
    _check(ei.value, good, "W0[2, 3]")
    assert np.isnan(ei.value.value)


def test_not_an_npz(tmp_path):
    path = tmp_path / "w.npz"
    path.write_text("not a zip")
    with pytest.raises(FileFormatError) as ei:
        load_weights(path)
    _check(ei.value, path, "file")
    with pytest.raises(FileFormatError):
        load_weights(tmp_path / "missing.npz")


def test_wrong_formulation_name(good):
    def form(a):
        h = json.loads(str(a["header"][()]))
        h["formulation"] = "lstm"
        a["header"] = np.array(json.dumps(h))

    _rewrite(good, form)
    with pytest.raises(InvalidValueError) as ei:
        load_weights(good)
    _check(ei.value, good, "header.formulation", "lstm")


@pytest.mark.parametrize("key, value", [("format", "offhighway-kc"), ("version", 2)])
def test_another_format_or_version_is_refused_by_its_header(good, key, value):
    """The header check shared with the K&C table files (offhighway.fileio.npz_json_header):
    another file's format or a version this reader does not know, named with its value."""

    def other(a):
        h = json.loads(str(a["header"][()]))
        h[key] = value
        a["header"] = np.array(json.dumps(h))

    _rewrite(good, other)
    with pytest.raises(FileFormatError) as ei:
        load_weights(good)
    _check(ei.value, good, f"header.{key}", value)


def test_a_narx_network_is_refused_as_a_vehicle_strut(hydro, rig_data, tmp_path):
    from offhighway.surrogate.checks import with_surrogate
    from offhighway.surrogate.train import train

    w, _ = train(rig_data, "narx", hidden=(4,), epochs=1)
    path = tmp_path / "narx.npz"
    w.save(path)
    with pytest.raises(InvalidValueError) as ei:
        with_surrogate(hydro, path)
    _check(ei.value, path, "header.formulation", "narx")
