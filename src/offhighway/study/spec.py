"""The study file: what a suspension design study varies, on which load cases and maneuvers,
and what it optimises.  Read with :func:`load_spec`; every error names the file, the field
and the value (:class:`~offhighway.errors.InputError`).

A study file is TOML (reference: ``docs/studies.md``)::

    [study]                 name, vehicle (bundled name or path), sampler, trials, seed ...
    [[variables]]           path (dotted vehicle-file key, ``.x/.y/.z`` for a vector component,
                            ``tire.front.NAME`` for a Magic Formula coefficient), low/high/log or choices
    [[load_cases]]          name, weight, [[load_cases.masses]] (mass, position, inertia)
    [[scenarios]]           name, maneuver (a standard maneuver), options, weight
    [[objectives]]          name, metric, direction, aggregate, load_cases, scenarios, t_start
    [[constraints]]         name, metric, aggregate, upper and/or lower, load_cases, scenarios

Values are in the base vehicle file's units (SI for the bundled files).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ..errors import FileFormatError, InputError, InvalidValueError, MissingFieldError, UnknownFieldError
from ..maneuvers.standard import is_static_test
from .metrics import Metric, parse_metric

#: samplers a study may name (``doe``: space-filling Sobol points for every trial)
SAMPLERS = ("nsga2", "tpe", "gp", "doe", "random")
#: space-filling designs for the start-up trials
STARTUP_DESIGNS = ("sobol", "lhs")
#: how a metric is combined over the selected load cases x scenarios
AGGREGATES = ("max", "min", "mean", "weighted")
DIRECTIONS = ("minimize", "maximize")
_COMPONENTS = {"x": 0, "y": 1, "z": 2}
#: most finished trials a study may ask for (the CLI's ``--trials`` bound): each trial is a few
#: rows in the storage and a design the driver keeps in memory
MAX_TRIALS = 10**6
#: most start-up designs: each is enqueued in the storage (several writes) before the first trial
MAX_STARTUP_TRIALS = 10**4
#: most NSGA-II population and designs per worker task
MAX_POPULATION = 10**4
MAX_BATCH = 1000
#: largest seed: NumPy's legacy seeding takes [0, 2^32 - 1] and the ``doe`` sampler seeds with seed + 1
MAX_SEED = 2**32 - 2
#: largest |low|, |high| of a variable: high - low and the samplers' arithmetic on them (scaling,
#: logarithms, Gaussian kernels) stay finite, and no vehicle-file value in any unit comes near it
MAX_ABS_BOUND = 1e12
#: largest study file read [bytes]
MAX_FILE_BYTES = 1 << 20


@dataclass(frozen=True)
class Variable:
    """One design variable: a vehicle-file value the study varies.

    ``path``: dotted key of the vehicle file (``front_suspension.damper.coefficient``); a vector
    component as ``front_suspension.hardpoints.R1.z``; a tyre coefficient as ``tire.front.LKY``.
    ``name``: the parameter's name in the study (default: the path).  Bounds are absolute
    (``low``, ``high``) or relative (``delta``: the base vehicle's value +- delta)."""

    name: str
    path: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    choices: tuple | None = None
    #: bounds relative to the base vehicle's value: ``low``/``high`` are ``base -+ delta`` (set
    #: when the spec is read, from the base vehicle)
    delta: float | None = None
    #: the base vehicle's value the relative bounds are about (with ``delta``)
    base: float | None = None

    @property
    def component(self) -> int | None:
        """Index of the vector component the path ends in (``.x/.y/.z``), else None."""
        return _COMPONENTS.get(self.path.rsplit(".", 1)[-1])

    @property
    def key(self) -> str:
        """The vehicle-file key the value goes to (the path without a component suffix)."""
        return self.path.rsplit(".", 1)[0] if self.component is not None else self.path


@dataclass(frozen=True)
class PointMass:
    """A mass added to the sprung body (ballast, implement): ``mass`` [kg] at ``position``
    [m, chassis frame] with ``inertia`` [Ixx, Iyy, Izz] about its own CoG [kg m^2]."""

    name: str
    mass: float
    position: tuple[float, float, float]
    inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class LoadCase:
    """A way the tractor is loaded: the base vehicle plus point masses on the sprung body."""

    name: str
    weight: float = 1.0
    masses: tuple[PointMass, ...] = ()


@dataclass(frozen=True)
class Scenario:
    """A maneuver every design runs, per load case: a standard maneuver with its options."""

    name: str
    maneuver: str
    options: dict = field(default_factory=dict)
    weight: float = 1.0


@dataclass(frozen=True)
class Criterion:
    """An objective or a constraint: ``metric`` aggregated over the selected load cases and
    scenarios.  A constraint has ``upper`` and/or ``lower`` (feasible within them)."""

    name: str
    metric: Metric
    aggregate: str = "max"
    load_cases: tuple[str, ...] = ()
    scenarios: tuple[str, ...] = ()
    direction: str = "minimize"
    upper: float | None = None
    lower: float | None = None


@dataclass(frozen=True)
class StudySpec:
    """A whole study, validated (see the module docstring)."""

    name: str
    source: str
    vehicle: str
    variables: tuple[Variable, ...]
    load_cases: tuple[LoadCase, ...]
    scenarios: tuple[Scenario, ...]
    objectives: tuple[Criterion, ...]
    constraints: tuple[Criterion, ...] = ()
    sampler: str = "nsga2"
    startup_trials: int = 0
    startup: str = "sobol"
    population: int = 24
    trials: int = 100
    seed: int = 0
    storage: str | None = None
    batch: int = 0
    method: str | None = None
    step: float | None = None
    raw: dict = field(default_factory=dict, compare=False, repr=False)

    def pairs(self, criterion: Criterion) -> list[tuple[LoadCase, Scenario]]:
        """The (load case, scenario) pairs a criterion is evaluated on."""
        lcs = [lc for lc in self.load_cases if not criterion.load_cases or lc.name in criterion.load_cases]
        scs = [sc for sc in self.scenarios if not criterion.scenarios or sc.name in criterion.scenarios]
        return [(lc, sc) for lc in lcs for sc in scs]

    @property
    def criteria(self) -> tuple[Criterion, ...]:
        return tuple(self.objectives) + tuple(self.constraints)

    def runs(self) -> dict[tuple[str, str], list[Metric]]:
        """(load case, scenario) -> the metrics needed there (each run only once per design)."""
        need: dict[tuple[str, str], dict[str, Metric]] = {}
        for crit in self.criteria:
            for lc, sc in self.pairs(crit):
                need.setdefault((lc.name, sc.name), {})[metric_label(crit.metric)] = crit.metric
        return {k: list(v.values()) for k, v in need.items()}

    def fingerprint(self) -> str:
        """Hash of what defines the study's trials (variables, load cases, scenarios, objectives,
        constraints, the base vehicle file's and its tyre files' content, the solver): a resumed
        study must have the same.  Computed once per spec object (the files are read once)."""
        kept = self.__dict__.get("_fingerprint")
        if kept is not None:
            return kept
        keep = {k: self.raw.get(k) for k in ("variables", "load_cases", "scenarios", "objectives", "constraints")}
        keep["vehicle"] = self.vehicle
        keep["files"] = _vehicle_digests(self.resolved_vehicle())
        keep["solver"] = [self.method, self.step]
        digest = hashlib.sha256(json.dumps(keep, sort_keys=True, default=str).encode()).hexdigest()[:16]
        object.__setattr__(self, "_fingerprint", digest)  # kept beside the frozen fields
        return digest

    def directions(self) -> list[str]:
        return [o.direction for o in self.objectives]

    def resolved_vehicle(self) -> str:
        """The base vehicle as ``load_vehicle`` accepts it (a bundled name or an absolute path)."""
        from ..vehicle.loader import BUNDLED

        if self.vehicle in BUNDLED and not (Path(self.source).parent / self.vehicle).exists():
            return self.vehicle
        p = Path(self.vehicle)
        return str(p if p.is_absolute() else (Path(self.source).parent / p).resolve())

    def default_storage(self) -> str:
        """The file's ``storage``, else ``sqlite:///<name>.db`` in the working directory (the
        command line's rule: a study writes only where its caller says or where it runs, never
        beside a study file inside the package or a repository).  Refused inside the installed
        package's own folder, and for a name that would leave the working directory."""
        if self.storage:
            return self.storage
        from ..errors import InvalidValueError

        cwd = Path.cwd().resolve()
        path = (cwd / (self.name + ".db")).resolve()
        if path.parent != cwd:
            raise InvalidValueError(
                self.source,
                "study.name",
                self.name,
                "names a file outside the working directory: give the study a storage",
            )
        package = Path(__file__).resolve().parents[1]
        if path.is_relative_to(package):
            raise InvalidValueError(
                "<argument>",
                "storage",
                None,
                f"the default storage would be inside the package ({package}): run from "
                "another folder or give a storage",
            )
        return f"sqlite:///{path}"


def _vehicle_digests(vehicle: str) -> list[str]:
    """Digests of the base vehicle file's bytes and of its tyre files' (a bundled name resolved
    to its file); ``"unreadable"`` for a file that cannot be read (loading it then says why)."""
    from ..vehicle.loader import BUNDLED, bundled_vehicle_path

    path = bundled_vehicle_path(vehicle) if vehicle in BUNDLED and not Path(vehicle).exists() else Path(vehicle)
    from ..fileio import parse_toml, read_input_bytes
    from ..tire.tir import MAX_FILE_BYTES as MAX_TIR_BYTES
    from ..vehicle.schema import MAX_FILE_BYTES as MAX_VEHICLE_BYTES

    out = []
    try:  # bounded like the loader: a FIFO or a device is never opened, a huge file never read
        data = read_input_bytes(path, "vehicle file", MAX_VEHICLE_BYTES)
    except InputError:
        return ["unreadable"]
    out.append(hashlib.sha256(data).hexdigest()[:16])
    try:
        tires = parse_toml(data.decode("utf-8-sig"), str(path)).get("tires", {})
    except ValueError:  # not UTF-8, not TOML, nested too deeply: loading it then says why
        tires = {}
    for t in tires.values() if isinstance(tires, dict) else ():
        if not isinstance(t, str):
            continue
        try:
            out.append(
                hashlib.sha256(read_input_bytes(path.parent / t, "tyre property file", MAX_TIR_BYTES)).hexdigest()[:16]
            )
        except (InputError, ValueError):
            out.append("unreadable")
    return out


def metric_label(metric: Metric) -> str:
    """A metric's name with its time window (two objectives on one metric with different windows
    are different numbers)."""
    t0 = getattr(metric, "t_start", 0.0) or 0.0
    return metric.name if t0 == 0.0 else f"{metric.name}@{t0:g}s"


#: every field of a study file: table -> [(key, type, default, meaning)]; the reader accepts
#: exactly these keys and docs/studies.md's reference is generated from them
FIELDS: dict[str, list[tuple[str, str, str, str]]] = {
    "study": [
        (
            "name",
            "string",
            "the file's stem",
            "the study's name in its storage (one storage may hold many studies); "
            "every name of a study file: at most 200 characters, no control "
            "characters",
        ),
        ("description", "string", "", "free text"),
        (
            "vehicle",
            "string",
            '"default"',
            "the base vehicle: a bundled name (`default`, `hydro`, `mcpherson`) or "
            "a vehicle file, relative to the study file",
        ),
        (
            "sampler",
            "string",
            '"nsga2"',
            "`nsga2`, `tpe` (multivariate), `gp`, `random`, or `doe` (scrambled Sobol points for every trial)",
        ),
        ("startup_trials", "integer", "0", "space-filling designs enqueued once before the sampler's own (0 .. 10^4)"),
        ("startup", "string", '"sobol"', "the start-up design: `sobol` (scrambled) or `lhs` (Latin hypercube)"),
        ("population", "integer", "24", "NSGA-II population size (2 .. 10^4)"),
        (
            "trials",
            "integer",
            "100",
            "finished trials to reach, 1 .. 10^6 (`--trials` overrides); the same command resumes",
        ),
        ("seed", "integer", "0", "seed of the start-up design and the sampler, 0 .. 2^32 - 2"),
        (
            "storage",
            "string",
            "`sqlite:///<name>.db` in the working directory",
            "Optuna storage URL "
            "(`postgresql://user:pw@host/db` for many drivers); "
            "shown with its password masked, not stored "
            "with the study",
        ),
        ("batch", "integer", "0 (automatic, 1-8)", "designs per worker task (at most 1000)"),
        ("method", "string", "the RT default (`rk3`)", "integration method of the real-time model"),
        ("step", "number [s]", "the RT default (0.01)", "fixed step of the real-time model"),
    ],
    "variables": [
        (
            "path",
            "string",
            "required",
            "dotted vehicle-file key (`front_suspension.damper.coefficient`); a vector "
            "component as `front_suspension.hardpoints.R1.z`; a Magic Formula coefficient "
            "as `tire.front.LKY`",
        ),
        ("name", "string", "the path", "the parameter's name in the study, the report and trials.csv"),
        (
            "low",
            "number",
            "required unless choices or delta",
            "lower bound, in the vehicle file's units (magnitude at most 1e12)",
        ),
        ("high", "number", "required unless choices or delta", "upper bound (> low; magnitude at most 1e12)"),
        (
            "delta",
            "number",
            "",
            "bounds relative to the base vehicle's value instead of low/high: "
            "`delta = 0.02` on `front_suspension.hardpoints.R1.z` samples R1.z within "
            "+-0.02 m of the base vehicle's (> 0)",
        ),
        ("log", "boolean", "false", "sample on a log scale (low > 0)"),
        ("choices", "array", "", "a categorical variable: the values it may take (instead of low/high)"),
    ],
    "load_cases": [
        ("name", "string", "required", "the load case's name"),
        ("weight", "number", "1", "weight in `weighted` aggregates"),
        (
            "masses",
            "array of tables",
            "none",
            "point masses added to the sprung body: `name`, `mass` [kg], `position` "
            "[x, 0, z] m in the chassis frame, `inertia` [Ixx, Iyy, Izz] kg m^2 about "
            "their own CoG",
        ),
    ],
    "load_cases.masses": [
        ("name", "string", '"mass N"', "what it is (front weights, a mounted plough ...)"),
        ("mass", "number [kg]", "required", "> 0"),
        (
            "position",
            "[x, y, z] m",
            "required",
            "CoG in the chassis frame (x forward from the front axle, z up from the ground); y must be 0",
        ),
        ("inertia", "[Ixx, Iyy, Izz] kg m^2", "[0, 0, 0]", "about its own CoG, chassis axes"),
    ],
    "scenarios": [
        ("name", "string", "the maneuver", "the scenario's name"),
        ("maneuver", "string", "required", "a standard maneuver (`offhighway maneuver list`)"),
        ("options", "table", "{}", "the maneuver's options (`speed` m/s, `duration` s, `height` ...)"),
        ("weight", "number", "1", "weight in `weighted` aggregates"),
    ],
    "objectives": [
        ("name", "string", "the metric", "the objective's name"),
        ("metric", "string", "required", "a metric of the library below, or `channel:<channel>:<reducer>`"),
        ("direction", "string", '"minimize"', "`minimize` or `maximize`"),
        (
            "aggregate",
            "string",
            '"max"',
            "over the selected load cases x scenarios: `max`, `min`, `mean`, "
            "`weighted` (load-case weight x scenario weight)",
        ),
        ("load_cases", "array of names", "all", "the load cases it is evaluated on"),
        ("scenarios", "array of names", "all", "the scenarios it is evaluated on"),
        ("t_start", "number [s]", "0", "ignore the samples before it (a run-in)"),
    ],
    "constraints": [
        ("name", "string", "the metric", "the constraint's name"),
        ("metric", "string", "required", "as for objectives"),
        ("upper", "number", "", "feasible when the aggregate is <= upper"),
        ("lower", "number", "", "feasible when the aggregate is >= lower (give upper, lower or both)"),
        ("aggregate", "string", '"max"', "as for objectives"),
        ("load_cases", "array of names", "all", "as for objectives"),
        ("scenarios", "array of names", "all", "as for objectives"),
        ("t_start", "number [s]", "0", "as for objectives"),
    ],
}


def _keys(table: str) -> tuple[str, ...]:
    return tuple(k for k, *_ in FIELDS[table])


def reference_markdown() -> str:
    """The study-file reference: every table's fields, then the metric library."""
    from .metrics import library_markdown

    out = []
    for table, rows in FIELDS.items():
        head = f"[[{table}]]" if table != "study" else "[study]"
        out += [f"### `{head}`", "", "| key | type | default | meaning |", "|---|---|---|---|"]
        out += [f"| `{k}` | {t} | {d} | {m} |" for k, t, d, m in rows]
        out.append("")
    out += ["### Metrics", "", library_markdown().rstrip(), ""]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# reading


class _Fields:
    """Typed access to one TOML table, naming ``source`` and the dotted field in every error."""

    def __init__(self, source: str, prefix: str, table: Any, allowed: tuple[str, ...]):
        if not isinstance(table, dict):
            raise InvalidValueError(source, prefix, table, "expected a table")
        self.source, self.prefix, self.table = source, prefix, table
        for key in table:
            if key not in allowed:
                raise UnknownFieldError(source, self.f(key), table[key], f"known fields: {', '.join(allowed)}")

    def f(self, key: str) -> str:
        return f"{self.prefix}.{key}" if self.prefix else key

    def get(self, key, default=..., kind=None):
        if key not in self.table:
            if default is ...:
                raise MissingFieldError(self.source, self.f(key), None, "required")
            return default
        value = self.table[key]
        if kind is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise InvalidValueError(self.source, self.f(key), value, "expected a finite number")
            return float(value)
        if kind is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise InvalidValueError(self.source, self.f(key), value, "expected an integer")
            return value
        if kind is str:
            if not isinstance(value, str) or not value.strip():
                raise InvalidValueError(self.source, self.f(key), value, "expected a non-empty string")
            return value.strip()
        if kind == "name":
            return check_name(self.source, self.f(key), value)
        if kind is bool and not isinstance(value, bool):
            raise InvalidValueError(self.source, self.f(key), value, "expected true or false")
        return value

    def names(self, key) -> tuple[str, ...]:
        value = self.get(key, [])
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise InvalidValueError(self.source, self.f(key), value, "expected a list of names")
        return tuple(value)

    def vector(self, key, default=...):
        value = self.get(key, default)
        if value is default and default is not ...:
            return tuple(default)
        if (
            not isinstance(value, list)
            or len(value) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
        ):
            raise InvalidValueError(self.source, self.f(key), value, "expected three finite numbers")
        return tuple(float(v) for v in value)


#: longest name (study, variable, load case, mass, scenario, objective, constraint)
MAX_NAME_CHARS = 200


def check_name(source, fld: str, value) -> str:
    """A name as the study keeps it (stripped), or an :class:`InvalidValueError`: a non-empty
    string of at most :data:`MAX_NAME_CHARS` characters without control characters (a line
    break would start a new line in ``best.toml``'s comments, the CSV, the progress bar)."""
    import unicodedata

    if not isinstance(value, str) or not value.strip():
        raise InvalidValueError(source, fld, value, "expected a non-empty string")
    bad = next((c for c in value if unicodedata.category(c) in ("Cc", "Cf", "Zl", "Zp")), None)
    if bad is not None:
        raise InvalidValueError(source, fld, value, f"a name may not hold control characters (U+{ord(bad):04X})")
    if len(value) > MAX_NAME_CHARS:
        raise InvalidValueError(source, fld, f"{value[:40]}...", f"at most {MAX_NAME_CHARS} characters")
    return value.strip()


def _table_list(source, raw, key) -> list:
    value = raw.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise InvalidValueError(source, key, value, f"expected an array of tables ([[{key}]])")
    return value


def _unique(source, field_name, names):
    seen = set()
    for i, n in enumerate(names):
        if n in seen:
            raise InvalidValueError(source, f"{field_name}[{i}].name", n, "names must be unique")
        seen.add(n)


def _variable(source, i, table) -> Variable:
    t = _Fields(source, f"variables[{i}]", table, _keys("variables"))
    path = t.get("path", kind="name")
    name = t.get("name", path, kind="name")
    if "choices" in table:
        choices = t.get("choices")
        if (
            not isinstance(choices, list)
            or len(choices) < 2
            or not all(isinstance(c, (int, float, str)) and not isinstance(c, bool) for c in choices)
        ):
            raise InvalidValueError(
                source, t.f("choices"), choices, "expected a list of two or more numbers or strings"
            )
        if "low" in table or "high" in table:
            raise InvalidValueError(source, t.f("choices"), choices, "give either choices or low/high, not both")
        return Variable(name=name, path=path, choices=tuple(choices))
    if "delta" in table:
        delta = t.get("delta", kind=float)
        if "low" in table or "high" in table:
            raise InvalidValueError(source, t.f("delta"), delta, "give either delta or low/high, not both")
        if not 0.0 < delta <= MAX_ABS_BOUND:
            raise InvalidValueError(source, t.f("delta"), delta, f"must be > 0 and at most {MAX_ABS_BOUND:g}")
        return Variable(name=name, path=path, delta=delta, log=t.get("log", False, kind=bool))
    low, high = t.get("low", kind=float), t.get("high", kind=float)
    for key, v in (("low", low), ("high", high)):
        if abs(v) > MAX_ABS_BOUND:
            raise InvalidValueError(
                source,
                t.f(key),
                v,
                f"must be within +-{MAX_ABS_BOUND:g} (high - low and the samplers' arithmetic must stay finite)",
            )
    log = t.get("log", False, kind=bool)
    if not low < high:
        raise InvalidValueError(source, t.f("high"), high, f"must be greater than low = {low:g}")
    if log and low <= 0.0:
        raise InvalidValueError(source, t.f("low"), low, "a log-scale variable needs low > 0")
    return Variable(name=name, path=path, low=low, high=high, log=log)


def _relative_bounds(source, vehicle: str, variables: list) -> list:
    """The variables with ``delta`` given their bounds about the base vehicle's value (the base
    vehicle is loaded for it: its errors are the vehicle file's)."""
    from dataclasses import replace
    from ..vehicle import load_vehicle
    from .design import base_value

    probe = StudySpec(name="", source=source, vehicle=vehicle, variables=(), load_cases=(), scenarios=(), objectives=())
    veh = load_vehicle(probe.resolved_vehicle())
    out = []
    for i, v in enumerate(variables):
        if v.delta is None:
            out.append(v)
            continue
        base = base_value(veh, v, source)
        if isinstance(base, bool) or not isinstance(base, (int, float)) or not math.isfinite(base):
            raise InvalidValueError(
                source,
                f"variables[{i}].delta",
                v.delta,
                f"relative bounds need a number on the base vehicle; {v.path} is {base!r}",
            )
        low, high = float(base) - v.delta, float(base) + v.delta
        if v.log and low <= 0.0:
            raise InvalidValueError(
                source,
                f"variables[{i}].delta",
                v.delta,
                f"a log-scale variable needs low > 0: {v.path} = {base:g} - {v.delta:g}",
            )
        if max(abs(low), abs(high)) > MAX_ABS_BOUND:
            raise InvalidValueError(source, f"variables[{i}].delta", v.delta, f"the bounds exceed +-{MAX_ABS_BOUND:g}")
        out.append(replace(v, low=low, high=high, base=float(base)))
    return out


def _load_case(source, i, table) -> LoadCase:
    t = _Fields(source, f"load_cases[{i}]", table, _keys("load_cases"))
    weight = t.get("weight", 1.0, kind=float)
    if weight <= 0.0:
        raise InvalidValueError(source, t.f("weight"), weight, "must be > 0")
    masses = []
    for j, m in enumerate(_table_list(source, table, "masses")):
        mt = _Fields(source, f"{t.prefix}.masses[{j}]", m, _keys("load_cases.masses"))
        mass = mt.get("mass", kind=float)
        if mass <= 0.0:
            raise InvalidValueError(source, mt.f("mass"), mass, "must be > 0 kg")
        pos = mt.vector("position")
        if abs(pos[1]) > 1e-9:
            raise InvalidValueError(
                source,
                mt.f("position"),
                list(pos),
                "y must be 0: the vehicle file's sprung CoG lies on the centre plane",
            )
        inertia = mt.vector("inertia", (0.0, 0.0, 0.0))
        if min(inertia) < 0.0:
            raise InvalidValueError(source, mt.f("inertia"), list(inertia), "moments of inertia must be >= 0")
        masses.append(
            PointMass(name=mt.get("name", f"mass {j + 1}", kind="name"), mass=mass, position=pos, inertia=inertia)
        )
    return LoadCase(name=t.get("name", kind="name"), weight=weight, masses=tuple(masses))


def _scenario(source, i, table) -> Scenario:
    t = _Fields(source, f"scenarios[{i}]", table, _keys("scenarios"))
    maneuver = t.get("maneuver", kind=str)
    options = t.get("options", {})
    if not isinstance(options, dict):
        raise InvalidValueError(source, t.f("options"), options, "expected a table of maneuver options")
    weight = t.get("weight", 1.0, kind=float)
    if weight <= 0.0:
        raise InvalidValueError(source, t.f("weight"), weight, "must be > 0")
    return Scenario(name=t.get("name", maneuver, kind="name"), maneuver=maneuver, options=dict(options), weight=weight)


def _criterion(source, kind, i, table, lc_names, sc_names) -> Criterion:
    t = _Fields(source, f"{kind}[{i}]", table, _keys(kind))
    metric_text = t.get("metric", kind=str)
    t_start = t.get("t_start", 0.0, kind=float)
    if t_start < 0.0:
        raise InvalidValueError(source, t.f("t_start"), t_start, "must be >= 0 s")
    metric = parse_metric(metric_text, source=source, field=t.f("metric"), t_start=t_start)
    aggregate = t.get("aggregate", "max", kind=str)
    if aggregate not in AGGREGATES:
        raise InvalidValueError(source, t.f("aggregate"), aggregate, f"one of {', '.join(AGGREGATES)}")
    lcs, scs = t.names("load_cases"), t.names("scenarios")
    for n in lcs:
        if n not in lc_names:
            raise InvalidValueError(source, t.f("load_cases"), n, f"no such load case; known: {', '.join(lc_names)}")
    for n in scs:
        if n not in sc_names:
            raise InvalidValueError(source, t.f("scenarios"), n, f"no such scenario; known: {', '.join(sc_names)}")
    common = dict(
        name=t.get("name", metric_text, kind="name"), metric=metric, aggregate=aggregate, load_cases=lcs, scenarios=scs
    )
    if kind == "objectives":
        direction = t.get("direction", "minimize", kind=str)
        if direction not in DIRECTIONS:
            raise InvalidValueError(source, t.f("direction"), direction, "minimize or maximize")
        return Criterion(direction=direction, **common)
    upper, lower = t.get("upper", None, kind=float), t.get("lower", None, kind=float)
    if upper is None and lower is None:
        raise MissingFieldError(source, t.f("upper"), None, "a constraint needs upper and/or lower")
    if upper is not None and lower is not None and not lower < upper:
        raise InvalidValueError(source, t.f("upper"), upper, f"must be greater than lower = {lower:g}")
    return Criterion(upper=upper, lower=lower, **common)


def _check_metric_kinds(source, objectives, constraints, scenarios) -> None:
    """A tilt-table metric only on tilt-table scenarios, a time-history metric only on the others
    (a criterion names its scenarios, or takes them all)."""
    for kind, crits in (("objectives", objectives), ("constraints", constraints)):
        for i, c in enumerate(crits):
            scs = [sc for sc in scenarios if not c.scenarios or sc.name in c.scenarios]
            wrong = [sc.name for sc in scs if is_static_test(sc.maneuver) != c.metric.static]
            if wrong:
                what = (
                    "a tilt-table metric needs scenarios whose maneuver is 'tilt-table'"
                    if c.metric.static
                    else "a time-history metric cannot score a tilt-table scenario"
                )
                raise InvalidValueError(
                    source,
                    f"{kind}[{i}].scenarios",
                    c.scenarios or "all",
                    f"{what}; name the scenarios (not {', '.join(wrong)})",
                )


def spec_from_dict(raw: dict, source: str = "<memory>") -> StudySpec:
    """Validate a parsed study file (see :func:`load_spec`)."""
    top = _Fields(source, "", raw, ("study", "variables", "load_cases", "scenarios", "objectives", "constraints"))
    del top
    st = _Fields(source, "study", raw.get("study", {}), _keys("study"))
    sampler = st.get("sampler", "nsga2", kind=str)
    if sampler not in SAMPLERS:
        raise InvalidValueError(source, "study.sampler", sampler, f"one of {', '.join(SAMPLERS)}")
    startup = st.get("startup", "sobol", kind=str)
    if startup not in STARTUP_DESIGNS:
        raise InvalidValueError(source, "study.startup", startup, f"one of {', '.join(STARTUP_DESIGNS)}")
    ints = {}
    for key, default, lo, hi, why in (
        ("startup_trials", 0, 0, MAX_STARTUP_TRIALS, "each is enqueued in the storage before the first trial"),
        ("population", 24, 2, MAX_POPULATION, "a generation is evaluated before the next is drawn"),
        ("trials", 100, 1, MAX_TRIALS, "the driver keeps every trial's design"),
        ("seed", 0, 0, MAX_SEED, "NumPy seeds are 32-bit, and the doe sampler takes seed + 1"),
        ("batch", 0, 0, MAX_BATCH, "designs per worker task"),
    ):
        v = st.get(key, default, kind=int)
        if not lo <= v <= hi:
            raise InvalidValueError(source, f"study.{key}", v, f"must be an integer in {lo} .. {hi} ({why})")
        ints[key] = v
    step = st.get("step", None, kind=float)
    if step is not None and step <= 0.0:
        raise InvalidValueError(source, "study.step", step, "must be > 0 s")
    method = st.get("method", None, kind=str)
    if method is not None:
        from ..realtime.integrators import INTEGRATORS

        if method not in INTEGRATORS:
            raise InvalidValueError(source, "study.method", method, f"one of {', '.join(INTEGRATORS)}")

    variables = [_variable(source, i, v) for i, v in enumerate(_table_list(source, raw, "variables"))]
    if not variables:
        raise MissingFieldError(source, "variables", None, "a study needs at least one [[variables]] entry")
    if any(v.delta is not None for v in variables):
        variables = _relative_bounds(source, st.get("vehicle", "default", kind=str), variables)
    _unique(source, "variables", [v.name for v in variables])
    load_cases = [_load_case(source, i, v) for i, v in enumerate(_table_list(source, raw, "load_cases"))]
    if not load_cases:
        load_cases = [LoadCase(name="as built")]
    _unique(source, "load_cases", [lc.name for lc in load_cases])
    scenarios = [_scenario(source, i, v) for i, v in enumerate(_table_list(source, raw, "scenarios"))]
    if not scenarios:
        raise MissingFieldError(source, "scenarios", None, "a study needs at least one [[scenarios]] entry")
    _unique(source, "scenarios", [s.name for s in scenarios])
    lc_names, sc_names = [lc.name for lc in load_cases], [s.name for s in scenarios]
    objectives = [
        _criterion(source, "objectives", i, v, lc_names, sc_names)
        for i, v in enumerate(_table_list(source, raw, "objectives"))
    ]
    if not objectives:
        raise MissingFieldError(source, "objectives", None, "a study needs at least one [[objectives]] entry")
    constraints = [
        _criterion(source, "constraints", i, v, lc_names, sc_names)
        for i, v in enumerate(_table_list(source, raw, "constraints"))
    ]
    _unique(source, "objectives", [o.name for o in objectives])
    _unique(source, "constraints", [c.name for c in constraints])
    _check_metric_kinds(source, objectives, constraints, scenarios)
    clash = {o.name for o in objectives} & {c.name for c in constraints}
    if clash:
        i = [c.name for c in constraints].index(sorted(clash)[0])
        raise InvalidValueError(
            source, f"constraints[{i}].name", constraints[i].name, "an objective has this name; names must be unique"
        )
    return StudySpec(
        name=st.get("name", Path(source).stem if source != "<memory>" else "study", kind="name"),
        source=source,
        vehicle=st.get("vehicle", "default", kind=str),
        variables=tuple(variables),
        load_cases=tuple(load_cases),
        scenarios=tuple(scenarios),
        objectives=tuple(objectives),
        constraints=tuple(constraints),
        sampler=sampler,
        startup=startup,
        storage=st.get("storage", None, kind=str),
        method=method,
        step=step,
        raw=json.loads(json.dumps(raw, default=str)),
        **ints,
    )


def load_spec(path: str | Path) -> StudySpec:
    """Read and validate a study file (TOML); the base vehicle and the maneuvers are checked
    by :func:`offhighway.study.checks.check_spec` when the study is opened."""
    import tomllib

    from ..fileio import parse_toml, read_input_bytes

    p = Path(path)
    if not p.exists():
        raise MissingFieldError(str(p), "<file>", None, "no such study file")
    data = read_input_bytes(p, "study file", MAX_FILE_BYTES)  # a regular file, size-capped
    try:
        raw = parse_toml(data.decode("utf-8-sig"), str(p), "<toml>")
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise FileFormatError(str(p), "<toml>", None, str(exc).splitlines()[0] if str(exc) else "not TOML") from None
    return spec_from_dict(raw, source=str(p.resolve()))


def spec_summary(spec: StudySpec) -> dict:
    """JSON-ready description of a spec (for the report and the storage)."""
    return {
        "name": spec.name,
        "vehicle": spec.vehicle,
        "sampler": spec.sampler,
        "variables": [asdict(v) for v in spec.variables],
        "load_cases": [asdict(lc) for lc in spec.load_cases],
        "scenarios": [asdict(s) for s in spec.scenarios],
    }
