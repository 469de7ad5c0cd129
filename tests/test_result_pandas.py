"""Result and pandas: the CSV a plain ``pd.read_csv`` reads, its metadata sidecar, the older
``#``-line layout, ``to_pandas``/``from_pandas`` and ``plot``."""

import json

import numpy as np
import pandas as pd
import pytest

from offhighway.errors import FileFormatError, InvalidValueError, UnitError
from offhighway.result import Result, meta_path

META = {
    "model": "rt",
    "step": 1e-3,
    "vehicle": {"name": "hydro", "digests": [1, 2]},
    "ended": None,
    "bad": float("nan"),
}


def make():
    t = np.linspace(0.0, 1.0, 11)
    return Result(
        t,
        {"chassis.roll": np.sin(t) * 1e-3, "tire_fl.fz": 1e4 + t / 3},
        {"chassis.roll": "rad", "tire_fl.fz": "N"},
        json.loads(json.dumps(META)),
    )


def _same_meta(a, b):
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)  # NaN == NaN as text


def test_plain_read_csv_reads_a_result_and_the_values_are_exact(tmp_path):
    r = make()
    p = r.to_csv(tmp_path / "run.csv")
    assert sorted(x.name for x in tmp_path.iterdir()) == ["run.csv", "run.csv.meta.json"]
    df = pd.read_csv(p)  # no options at all
    assert list(df.columns) == ["t [s]", "chassis.roll [rad]", "tire_fl.fz [N]"]
    assert np.array_equal(df["t [s]"].to_numpy(), r.t)
    assert np.array_equal(df["chassis.roll [rad]"].to_numpy(), r["chassis.roll"])  # %.17g: bit for bit
    back = Result.read(p)
    _same_meta(back.meta, r.meta)
    assert back.units == r.units and np.array_equal(back["tire_fl.fz"], r["tire_fl.fz"])


def test_sidecar_names_the_csv_by_its_digest(tmp_path):
    import hashlib

    p = make().to_csv(tmp_path / "run.csv")
    side = json.loads(meta_path(p).read_text())
    assert side["csv"] == "run.csv" and side["csv_sha256"] == hashlib.sha256(p.read_bytes()).hexdigest()
    _same_meta(side["meta"], META)


def test_a_csv_changed_after_writing_refuses_its_stale_sidecar(tmp_path):
    p = make().to_csv(tmp_path / "run.csv")
    p.write_text(p.read_text().replace("\n1,", "\n1.0,", 1))  # edited in another tool
    with pytest.raises(FileFormatError) as err:
        Result.read(p)
    msg = str(err.value)
    assert "run.csv.meta.json" in msg and "csv_sha256" in msg and "\n" not in msg
    meta_path(p).unlink()  # the data alone reads, without meta
    assert Result.read(p).meta == {}


def test_bad_sidecars_are_refused_in_one_line(tmp_path):
    p = make().to_csv(tmp_path / "run.csv")
    side = meta_path(p)
    for text, field in (
        ("{not json", "JSON"),
        ('{"format": "something else"}', "format"),
        (json.dumps({"format": "offhighway result metadata", "version": 99}), "version"),
    ):
        side.write_text(text)
        with pytest.raises(FileFormatError) as err:
            Result.read(p)
        assert str(side) in str(err.value) and field in str(err.value) and "\n" not in str(err.value)


def test_older_files_with_comment_lines_still_read(tmp_path):
    # the layout written before the sidecar: '# key: JSON' lines above the header
    old = tmp_path / "old.csv"
    old.write_text('# model: "rt"\n# step: 0.001\n# vehicle: {"name": "hydro"}\nt [s],x [m]\n0,1\n0.5,2\n')
    r = Result.read(old)
    assert r.meta == {"model": "rt", "step": 0.001, "vehicle": {"name": "hydro"}}
    assert np.array_equal(r.t, [0.0, 0.5]) and np.array_equal(r["x"], [1.0, 2.0]) and r.units["x"] == "m"


def test_rewriting_replaces_both_files(tmp_path):
    r = make()
    p = r.to_csv(tmp_path / "run.csv")
    r.meta["model"] = "mb"
    r.channels["tire_fl.fz"] = r.channels["tire_fl.fz"] + 1.0
    r.to_csv(p)
    back = Result.read(p)
    assert back.meta["model"] == "mb" and np.array_equal(back["tire_fl.fz"], r["tire_fl.fz"])
    assert not [x for x in tmp_path.iterdir() if x.name.endswith(".tmp")]


def test_to_pandas_indexes_by_time_with_units_and_meta():
    r = make()
    df = r.to_pandas()
    assert df.index.name == "t" and np.array_equal(df.index.to_numpy(), r.t)
    assert list(df.columns) == ["chassis.roll", "tire_fl.fz"]
    assert df.attrs["units"] == {"t": "s", "chassis.roll": "rad", "tire_fl.fz": "N"}
    _same_meta(df.attrs["meta"], r.meta)
    df.attrs["meta"]["vehicle"]["name"] = "changed"  # a copy: the result keeps its own
    assert r.meta["vehicle"]["name"] == "hydro"
    # pandas on it as on any frame: the peak roll and where it is
    assert df["chassis.roll"].idxmax() == r.t[np.argmax(r["chassis.roll"])]
    df.iloc[0, 0] = 99.0
    assert r["chassis.roll"][0] == 0.0


def test_from_pandas_round_trips_the_frame_and_a_plain_read_csv(tmp_path):
    r = make()
    back = Result.from_pandas(r.to_pandas())
    assert (
        back.units == r.units
        and np.array_equal(back.t, r.t)
        and np.array_equal(back["chassis.roll"], r["chassis.roll"])
    )
    _same_meta(back.meta, r.meta)
    p = r.to_csv(tmp_path / "run.csv")
    plain = Result.from_pandas(pd.read_csv(p, index_col=0))  # units from the 'name [unit]' headers
    assert plain.units == r.units and np.array_equal(plain["tire_fl.fz"], r["tire_fl.fz"])
    ms = pd.DataFrame({"x [m]": [1.0, 2.0]}, index=pd.Index([0.0, 500.0], name="t [ms]"))
    assert np.array_equal(Result.from_pandas(ms).t, [0.0, 0.5])  # the time base in seconds
    with pytest.raises(InvalidValueError, match="needs a unit"):
        Result.from_pandas(pd.DataFrame({"x": [1.0]}, index=pd.Index([0.0], name="t")))
    with pytest.raises(InvalidValueError, match="time"):
        Result.from_pandas(pd.DataFrame({"x [m]": [1.0]}, index=pd.Index([0.0], name="t [m]")))


def test_plot_puts_one_unit_per_axis_and_converts_on_request():
    r = make()
    fig = r.plot(["chassis.roll", "tire_fl.fz"], units={"rad": "deg"})
    assert [ax.get_ylabel() for ax in fig.axes] == ["chassis.roll [deg]", "tire_fl.fz [N]"]
    assert fig.axes[-1].get_xlabel() == "t [s]"
    y = fig.axes[0].get_lines()[0].get_ydata()
    assert np.allclose(y, np.degrees(r["chassis.roll"]), rtol=1e-12)  # 1 rad = 180/pi deg
    # a second result into the same figure: overlaid on the same axes
    other = make()
    other.channels["tire_fl.fz"] = other.channels["tire_fl.fz"] * 2
    assert other.plot(["chassis.roll", "tire_fl.fz"], units={"rad": "deg"}, fig=fig, label="b") is fig
    assert len(fig.axes[1].get_lines()) == 2 and fig.axes[1].get_legend() is not None
    # a channel's own entry wins over its unit's
    one = r.plot(["chassis.roll"], units={"rad": "rad", "chassis.roll": "deg"})
    assert one.axes[0].get_ylabel() == "chassis.roll [deg]"
    same = Result(r.t, {"a": r.t, "b": 2 * r.t}, {"a": "m", "b": "m"}).plot(["a", "b"], units={"m": "mm"})
    assert len(same.axes) == 1 and same.axes[0].get_ylabel() == "[mm]"
    assert np.allclose(same.axes[0].get_lines()[1].get_ydata(), 2000 * r.t)
    with pytest.raises(UnitError, match="chassis.roll"):
        r.plot("chassis.roll", units={"rad": "mm"})
    with pytest.raises(KeyError, match="no channel"):
        r.plot(["chassis.rol"])
    with pytest.raises(InvalidValueError):
        r.plot([])
    with pytest.raises(InvalidValueError, match="axes"):
        r.plot(["chassis.roll"], fig=fig)
