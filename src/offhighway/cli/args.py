"""Argument types of the ``offhighway`` command: every value is checked while the line is parsed.

Each factory returns a callable for ``argparse``'s ``type=``: it converts the text and raises
:class:`argparse.ArgumentTypeError` with what would be valid, so a bad argument ends the command
with one line (``offhighway <command>: error: argument --duration: ...``) and exit status 2 before
any work is done.  Output paths are checked the same way: an output that cannot be written (a
read-only place, an existing folder where a file is wanted, an unknown file format) is refused
before a run that could take minutes.

The bounds are documented in ``docs/cli.md``; the library functions behind the commands check
their own inputs too (with :class:`~offhighway.errors.InvalidValueError`), these bounds are the
command line's, chosen so that a typo cannot ask for hours of work or gigabytes of memory.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from ..checks import finite_number
from ..errors import InvalidValueError
from ..fileio import why_not_writable

#: longest simulated time a command accepts [s] (an hour of driving)
MAX_DURATION_S = 3600.0
#: fixed step bounds of the command line [s]
MIN_STEP_S, MAX_STEP_S = 1e-6, 0.1
#: largest number of points of one axis of a K&C grid
MAX_GRID_POINTS = 1001
#: largest |wheel travel| / |rack travel| of a K&C grid [m]
MAX_KC_TRAVEL_M = 1.0


def _fail(text: str, reason: str) -> argparse.ArgumentTypeError:
    return argparse.ArgumentTypeError(f"{text!r}: {reason}")


def real(
    low: float | None = None,
    high: float | None = None,
    *,
    unit: str = "",
    low_open: bool = False,
    high_open: bool = False,
):
    """A finite float within ``[low, high]`` (``low_open``/``high_open`` exclude the bound;
    :func:`offhighway.checks.finite_number`)."""

    def parse(text: str) -> float:
        try:
            return finite_number(
                "<argument>", "value", text, low, high, unit=unit, low_open=low_open, high_open=high_open
            )
        except InvalidValueError as exc:
            raise _fail(text, exc.reason) from None

    parse.__name__ = "number"
    return parse


_number = real()


def integer(low: int, high: int):
    """An integer within ``[low, high]``."""

    def parse(text: str) -> int:
        try:
            value = int(str(text).strip())
        except ValueError:
            raise _fail(text, "not an integer") from None
        if not low <= value <= high:
            raise _fail(text, f"must be an integer from {low} to {high}")
        return value

    parse.__name__ = "integer"
    return parse


def duration(text: str) -> float:
    """A simulated time [s]: > 0 and at most :data:`MAX_DURATION_S`."""
    return real(0.0, MAX_DURATION_S, unit="s", low_open=True)(text)


def step(text: str) -> float:
    """A fixed step [s] within [:data:`MIN_STEP_S`, :data:`MAX_STEP_S`]."""
    return real(MIN_STEP_S, MAX_STEP_S, unit="s")(text)


def real_list(low: float, high: float, *, unit: str = "", low_open: bool = False, max_items: int = 100):
    """Comma-separated finite floats within the bounds, at least one, at most ``max_items``."""
    one = real(low, high, unit=unit, low_open=low_open)

    def parse(text: str) -> list[float]:
        items = [s.strip() for s in str(text).split(",") if s.strip()]
        if not items:
            raise _fail(text, "give at least one number")
        if len(items) > max_items:
            raise _fail(text, f"at most {max_items} values")
        return [one(s) for s in items]

    parse.__name__ = "list"
    return parse


def grid(text: str) -> tuple[float, float, int]:
    """A K&C grid ``MIN:MAX:N`` [m]: finite MIN < MAX within +-:data:`MAX_KC_TRAVEL_M`,
    2 <= N <= :data:`MAX_GRID_POINTS`."""
    parts = str(text).split(":")
    if len(parts) != 3:
        raise _fail(text, "expected MIN:MAX:N in metres, e.g. -0.05:0.05:41")
    try:
        lo, hi = _number(parts[0]), _number(parts[1])
        n = integer(2, MAX_GRID_POINTS)(parts[2])
    except argparse.ArgumentTypeError as exc:
        raise _fail(text, f"{exc} (MIN:MAX:N, N from 2 to {MAX_GRID_POINTS})") from None
    if not lo < hi:
        raise _fail(text, "MIN must be below MAX")
    if max(abs(lo), abs(hi)) > MAX_KC_TRAVEL_M:
        raise _fail(text, f"travel beyond +-{MAX_KC_TRAVEL_M:g} m")
    return (lo, hi, n)


def names(known, *, allow_all: bool = True):
    """Comma-separated names out of ``known`` (a callable returning them, or a sequence);
    ``all`` too when ``allow_all``.  Returns the list, in the order given."""

    def parse(text: str) -> list[str]:
        choices = list(known() if callable(known) else known)
        out = []
        for item in (s.strip() for s in str(text).split(",")):
            if not item:
                continue
            if item.lower() not in choices and not (allow_all and item.lower() == "all"):
                valid = (["all"] if allow_all else []) + choices
                raise _fail(item, f"unknown; one of {', '.join(valid)}")
            out.append(item.lower())
        if not out:
            raise _fail(text, "give at least one name")
        return out

    parse.__name__ = "name"
    return parse


# ----------------------------------------------------------------------------- outputs
def _guarded(parse, verb: str = "written"):
    """``parse`` with the OS's own refusals (name too long, a NUL byte, ...) as argument errors
    (``cannot be <verb> (reason)``)."""

    def checked(text: str):
        try:
            return parse(text)
        except (OSError, ValueError) as exc:
            if isinstance(exc, argparse.ArgumentTypeError):
                raise
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            raise _fail(text, f"cannot be {verb} ({reason})") from None

    checked.__name__ = parse.__name__
    return checked


def output_file(formats: tuple[str, ...] | None = None, *, default_format: str | None = None):
    """An output file path that can be written, with a suffix out of ``formats`` (lower-case,
    without the dot; None: any).  ``default_format``: the format a name without a suffix gets."""

    def parse(text: str) -> Path:
        if not str(text).strip():
            raise _fail(text, "empty path")
        path = Path(text)
        if path.is_dir():
            raise _fail(text, "is an existing folder; give a file name")
        if formats is not None:
            suffix = path.suffix[1:].lower() or (default_format or "")
            if suffix not in formats:
                raise _fail(
                    text,
                    f"unknown format {path.suffix or '(no suffix)'!r}; one of {', '.join('.' + f for f in formats)}",
                )
        why = why_not_writable(path.parent if str(path.parent) else Path("."))
        if why:
            raise _fail(text, f"cannot be written: {why}")
        if len(path.name.encode()) > os.pathconf(path.parent if path.parent.exists() else ".", "PC_NAME_MAX"):
            raise _fail(text, "cannot be written (file name too long)")
        return path

    parse.__name__ = "output file"
    return _guarded(parse)


def _output_dir(text: str) -> Path:
    if not str(text).strip():
        raise _fail(text, "empty path")
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise _fail(text, "exists and is not a folder")
    why = why_not_writable(path)
    if why:
        raise _fail(text, f"cannot be written: {why}")
    return path


_output_dir.__name__ = "output folder"
#: an output folder: an existing folder files can be written in, or one that can be created
output_dir = _guarded(_output_dir)


def json_target(text: str) -> str:
    """``--json [OUT]``: ``-`` (standard output) or a writable ``.json`` file."""
    if text == "-":
        return text
    return str(output_file(("json",))(text))


#: figure formats matplotlib writes with nothing but its own dependencies (pgf needs LaTeX)
FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


def figure_file(text: str) -> Path:
    """A figure output (format from the suffix, one of :data:`FIGURE_FORMATS`)."""
    return output_file(FIGURE_FORMATS)(text)


def input_file(what: str, formats: tuple[str, ...] | None = None):
    """An input file that exists and is a regular file (its content is the reader's to check),
    with a suffix out of ``formats`` (lower-case, without the dot; None: any)."""

    def parse(text: str) -> Path:
        path = Path(text)
        if not str(text).strip():
            raise _fail(text, "empty path")
        if formats is not None and path.suffix[1:].lower() not in formats:
            raise _fail(
                text,
                f"unknown format {path.suffix or '(no suffix)'!r} for a {what}; "
                f"one of {', '.join('.' + f for f in formats)}",
            )
        if not path.exists():
            raise _fail(text, f"no such {what}")
        if not path.is_file():
            raise _fail(text, f"not a {what} (a folder or a special file)")
        return path

    parse.__name__ = what
    return _guarded(parse, "read")


#: the vehicle every verb runs when --vehicle is not given: load_vehicle(None), the bundled "default"
DEFAULT_VEHICLE = None


def vehicle_option(parser, what: str = "vehicle") -> None:
    """The ``--vehicle F`` option, the same on every verb: a vehicle file or a bundled name, by
    default the bundled default tractor (:data:`DEFAULT_VEHICLE`)."""
    from ..vehicle.loader import BUNDLED

    parser.add_argument(
        "--vehicle",
        metavar="F",
        type=vehicle,
        default=DEFAULT_VEHICLE,
        help=f"{what}: a vehicle TOML file or a bundled name ({', '.join(BUNDLED)}; default: the "
        "bundled default tractor)",
    )


def vehicle(text: str) -> str:
    """``--vehicle``: a bundled vehicle's name or a vehicle file that exists."""
    from ..vehicle.loader import BUNDLED

    if text in BUNDLED:
        return text
    return str(input_file(f"vehicle file (or a bundled name: {', '.join(BUNDLED)})")(text))


def road_spec(text: str) -> str:
    """``--road``: a road spec of valid syntax (:func:`offhighway.road.spec.parse_spec`); a file spec
    names an existing regular file (its content is the reader's to check)."""
    from ..road.spec import parse_spec

    try:
        kind, args = parse_spec(text)
    except InvalidValueError as exc:
        raise _fail(text, exc.reason) from None
    if kind == "file":
        input_file("road file")(str(args["path"]))
    return text


def key_value(text: str) -> tuple[str, object]:
    """``--set KEY=VALUE``: a dotted vehicle-file key (``front_suspension.spring.rate``) and its
    value: a finite number (``2.6e5``), or else the text as given (a value with its unit,
    ``'250 N/mm'``, or a name); the vehicle's own validation checks it."""
    key, value = _split_key_value(
        text,
        r"[A-Za-z0-9_-]+(\.[A-Za-z0-9_-]+)*",
        "front_suspension.spring.rate=2.6e5",
        "a dotted vehicle-file key such as front_suspension.spring.rate",
    )
    return key, _number_or_text(text, value)


def _split_key_value(text: str, key_pattern: str, example: str, key_is: str) -> tuple[str, str]:
    """``KEY=VALUE`` of the argument ``text`` as ``(key, value)``, both stripped: the ``=`` and
    both sides are required (else the refusal shows ``example``), and the key must match
    ``key_pattern`` whole (else the refusal says the key is ``key_is``)."""
    import re

    key, sep, value = str(text).partition("=")
    key, value = key.strip(), value.strip()
    if not sep or not key or not value:
        raise _fail(text, f"expected KEY=VALUE, e.g. {example}")
    if not re.fullmatch(key_pattern, key):
        raise _fail(text, f"the key is {key_is}")
    return key, value


def _number_or_text(text: str, value: str) -> object:
    """``value`` of the ``KEY=VALUE`` argument ``text`` as a number where it reads as one (an
    integer stays one; a non-finite one is refused), else the text itself."""
    import math
    import re

    try:
        number = float(value)
    except ValueError:
        return value
    if not math.isfinite(number):
        raise _fail(text, "the value must be a finite number")
    return int(number) if re.fullmatch(r"[-+]?\d+", value) else number


def option_value(text: str) -> tuple[str, object]:
    """``--set KEY=VALUE`` of a maneuver option (``speed=5``, ``side=right``): a name and its value,
    a number where it reads as one (an integer stays one), ``true``/``false``, else the text; the
    maneuver checks the value."""
    key, value = _split_key_value(
        text, r"[A-Za-z_][A-Za-z0-9_]*", "speed=5", "an option name such as speed or duration"
    )
    if value.lower() in ("true", "false"):
        return key, value.lower() == "true"
    return key, _number_or_text(text, value)


#: largest |coordinate| of an added mass [m] (the vehicle file's bound on every coordinate)
MAX_MASS_COORDINATE_M = 50.0


def added_mass(text: str) -> dict:
    """``--add-mass NAME,m,x,y,z[,Ixx,Iyy,Izz]``: a mass [kg] > 0 at ``(x, y, z)`` [m, chassis
    frame, within +-:data:`MAX_MASS_COORDINATE_M`; y must be 0], its principal moments about its
    own CoG [kg m^2, >= 0] optional."""
    parts = [s.strip() for s in str(text).split(",")]
    if len(parts) not in (5, 8) or not parts[0]:
        raise _fail(text, "expected NAME,m,x,y,z or NAME,m,x,y,z,Ixx,Iyy,Izz (kg, m, kg m^2)")
    mass = real(0.0, 1.0e6, unit="kg", low_open=True)(parts[1])
    pos = [real(-MAX_MASS_COORDINATE_M, MAX_MASS_COORDINATE_M, unit="m")(p) for p in parts[2:5]]
    if pos[1] != 0.0:
        raise _fail(text, "y must be 0: the models take the sprung CoG on the centre plane")
    entry = {"name": parts[0], "mass": mass, "position": pos}
    if len(parts) == 8:
        entry["inertia"] = [real(0.0, 1.0e8, unit="kg m^2")(p) for p in parts[5:8]]
    return entry
