"""A study without a storage lives in ``<name>.db`` in the working directory, in Python as on the
command line: never beside its study file (inside the package or a repository), never inside the
installed package, never outside the working directory by its name."""

from pathlib import Path

import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.study.spec import spec_from_dict

from .conftest import small_study_text

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = Path(oh.__file__).resolve().parent


def _url_path(url: str) -> Path:
    assert url.startswith("sqlite:///")
    return Path(url[len("sqlite:///") :])


def test_the_api_default_is_the_working_directory_not_beside_the_file(tmp_path, monkeypatch):
    files, work = tmp_path / "files", tmp_path / "work"
    files.mkdir()
    work.mkdir()
    path = files / "small.toml"
    path.write_text(small_study_text(name="my-study"))
    monkeypatch.chdir(work)
    st = oh.study.load(path)
    assert _url_path(st.storage) == work.resolve() / "my-study.db"
    assert list(files.iterdir()) == [path] and list(work.iterdir()) == []  # named, not yet made


def test_the_bundled_example_loaded_from_elsewhere_writes_nothing_into_the_repository(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    st = oh.study.load(ROOT / "examples" / "front_axle_comfort.toml")
    where = _url_path(st.storage)
    assert where.parent == tmp_path.resolve()
    assert not where.is_relative_to(ROOT) and not where.is_relative_to(PACKAGE)


def test_a_storage_given_or_in_the_file_is_kept(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "s.toml"
    path.write_text(small_study_text(name="s"))
    assert oh.study.load(path, "sqlite:////elsewhere/x.db").storage == "sqlite:////elsewhere/x.db"
    path.write_text(small_study_text(name="s").replace("[study]\n", '[study]\nstorage = "sqlite:////f/y.db"\n'))
    assert oh.study.load(path).storage == "sqlite:////f/y.db"


def test_inside_the_package_folder_it_is_refused(monkeypatch):
    monkeypatch.chdir(PACKAGE / "study")
    spec = spec_from_dict(
        {
            "study": {"name": "s", "trials": 2},
            "variables": [{"path": "front_suspension.damper.coefficient", "low": 3000.0, "high": 14000.0}],
            "scenarios": [{"name": "bump", "maneuver": "bump"}],
            "objectives": [{"metric": "seat.a_w_z"}],
        },
        source="<memory>",
    )
    with pytest.raises(InvalidValueError, match="inside the package"):
        spec.default_storage()


def test_a_name_that_leaves_the_working_directory_is_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    spec = spec_from_dict(
        {
            "study": {"name": "sub/s", "trials": 2},
            "variables": [{"path": "front_suspension.damper.coefficient", "low": 3000.0, "high": 14000.0}],
            "scenarios": [{"name": "bump", "maneuver": "bump"}],
            "objectives": [{"metric": "seat.a_w_z"}],
        },
        source=str(tmp_path / "s.toml"),
    )
    with pytest.raises(InvalidValueError, match="outside the working directory"):
        spec.default_storage()
