"""``export(vehicle, ..., out=...)``: write the real-time model of a vehicle as an FMI 2.0 or 3.0
co-simulation FMU (pythonfmu; 3.0 through the native shim, :mod:`.fmi3`).

The FMU embeds, under ``resources/``, the vehicle file (with its tyre files and a surrogate strut's
weights file beside it under fixed names, so the FMU depends on no path of the exporting
machine), the road (a road file is copied;
a standard maneuver's road and a generated road are named and rebuilt at instantiation) and the
config (:mod:`.contents`).  It is built in a temporary folder and written to ``out`` atomically.

Where a C compiler is found on 64-bit Linux, the FMU's Linux binary is a C shim compiled here in
front of pythonfmu's binary (:mod:`.native`).  The shim answers each call the slave refuses with
the refusal's FMI status (fmi2Error, or fmi2Discard for a step the model cannot take), which
pythonfmu's binary alone cannot: it answers a Python call with fmi2OK whatever the slave decided
(a refused ``doStep`` with fmi2Discard) and a Python exception with fmi2Fatal.  A *native* FMU's
shim also takes the communication steps without Python; with ``native=False`` the shim forwards
every call to the Python slave.  Only where no shim can be built is the FMU plain (pythonfmu's
binary alone: refusals logged, answered fmi2OK), with a ``RuntimeWarning`` saying so.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from ..errors import InvalidValueError
from .contents import (
    CONFIG_FORMAT,
    CONFIG_NAME,
    DATA_DIR,
    MODEL_NAME,
    SCRIPT_NAME,
    SCRIPT_TEXT,
    TIRES_DIR,
    VEHICLE_NAME,
    input_specs,
    strut_file_name,
)

#: the road of an FMU exported without one: the moose test's flat lane-change corridor
DEFAULT_MANEUVER_ROAD = "moose"


def export(
    vehicle=None,
    *,
    maneuver_road: str | None = None,
    road: str | None = None,
    road_length: float | None = None,
    step: float | None = None,
    method: str | None = None,
    outputs=None,
    native: bool | None = None,
    fmi_version: int = 2,
    out,
) -> Path:
    """Write the FMU of ``vehicle`` (a Vehicle, a vehicle file, a bundled name or None: the bundled
    tractor) to ``out`` (a ``.fmu`` path); returns it.

    The road: ``maneuver_road`` (a standard maneuver's road, corridor, start and initial speed;
    default :data:`DEFAULT_MANEUVER_ROAD`) or ``road`` (a road spec or a ``.crg``/``.rdf`` file,
    driven from the origin along +x over ``road_length`` m, from rest).  ``step`` [s] and
    ``method``: the model's fixed step and integrator (defaults: the real-time defaults); a host's
    communication step must be a whole number of model steps.  ``outputs``: channel names (default:
    the whole standard set of the vehicle, less ``driver.speed_target``).  ``native``: the
    communication steps taken by the native shim without Python (:mod:`.native`; True: or raise
    :class:`~.native.NativeBuildError`; False: every call through the Python slave; None, the
    default: native where a C compiler is found on 64-bit Linux and the shim builds).  Whatever
    ``native``, the shim is the FMU's Linux binary where it builds, so that a refused call is
    answered fmi2Error / fmi2Discard; where it does not (no compiler, not 64-bit Linux, a failed
    compile) the FMU is plain pythonfmu, whose refusals are logged and answered fmi2OK, and a
    ``RuntimeWarning`` says so.
    ``fmi_version``: 2 (default) or 3 (an FMI 3.0 co-simulation FMU, :mod:`.fmi3`: native only,
    64-bit Linux only).

    Raises :class:`~offhighway.errors.InvalidValueError` for an unknown channel, method or road,
    and the vehicle's and the road's own errors; nothing is written then."""
    from ..realtime.integrators import DEFAULT_METHOD, DEFAULT_STEP, INTEGRATORS
    from .native import compiler, platform_folder
    from ..vehicle import load_vehicle

    veh = vehicle if hasattr(vehicle, "raw") else load_vehicle(vehicle)
    step = DEFAULT_STEP if step is None else float(step)
    method = DEFAULT_METHOD if method is None else method
    if method not in INTEGRATORS:
        raise InvalidValueError("<argument>", "method", method, f"one of {', '.join(INTEGRATORS)}")
    if fmi_version not in (2, 3) or isinstance(fmi_version, bool):
        raise InvalidValueError("<argument>", "fmi_version", fmi_version, "2 or 3")
    if fmi_version == 3:
        if native is False:
            raise InvalidValueError(
                "<argument>", "native", native, "an FMI 3.0 FMU is native (its shim is the FMI 3.0 layer)"
            )
        native = True
    auto = native is None
    # the shim in front of pythonfmu's binary: native steps, or (native False) the statuses only
    shim = platform_folder() is not None and compiler() is not None
    if auto:
        native = shim
    out = Path(out)
    if out.suffix.lower() != ".fmu":
        raise InvalidValueError("<argument>", "out", str(out), "an FMU file name ending in .fmu")
    with tempfile.TemporaryDirectory(prefix="offhighway-fmu-") as tmp:
        data = Path(tmp) / DATA_DIR
        config = _config(veh, data, maneuver_road, road, road_length, step, method, outputs)
        config["native_steps"] = bool(native)  # the slave attaches its run to the shim only then
        _check_embedded(veh, data)
        (data / CONFIG_NAME).write_text(json.dumps(config, indent=1), encoding="utf-8")
        script = Path(tmp) / SCRIPT_NAME
        script.write_text(SCRIPT_TEXT, encoding="utf-8")
        built = _build(script, data, Path(tmp) / "build" / f"{MODEL_NAME}.fmu")
        if native or shim:
            from .native import NativeBuildError

            try:
                built = _add_native_shim(built, Path(tmp) / "native", fmi_version, step)
            except NativeBuildError as exc:
                if native and not auto:
                    raise
                _warn_plain(f"the shim did not build: {exc}")
        else:
            _warn_plain("no C compiler on 64-bit Linux to build the shim")
        from ..fileio import atomic_write_bytes

        return atomic_write_bytes(out, built.read_bytes())


def _warn_plain(why: str) -> None:
    """The ``RuntimeWarning`` of a plain pythonfmu FMU (no shim in front of its binary)."""
    import warnings

    warnings.warn(
        f"offhighway fmu export: writing a plain pythonfmu FMU ({why}): its refused calls are logged "
        f"but answered fmi2OK (a refused doStep fmi2Discard)",
        RuntimeWarning,
        stacklevel=3,
    )


def _config(veh, data: Path, maneuver_road, road, road_length, step, method, outputs) -> dict:
    """The FMU's config, with the vehicle (and a road file) copied into ``data``."""
    from ..channels import has_strut, standard_channels
    from ..realtime.run import MAX_HOST_ROAD
    from .parameters import catalogue, run_parameters
    from .road import DEFAULT_LENGTH, SPEC_DURATION, host_maneuver

    if maneuver_road is not None and road is not None:
        raise InvalidValueError("<argument>", "road", road, "give a maneuver road or a road, not both")
    units = {n: u for n, u in standard_channels(strut=has_strut(veh)).items() if n != "driver.speed_target"}
    names = list(units) if outputs is None else [str(n).strip() for n in outputs if str(n).strip()]
    unknown = [n for n in names if n not in units]
    if unknown or not names:
        raise InvalidValueError(
            "<argument>", "outputs", unknown or names, f"channels of this vehicle: {', '.join(units)}"
        )
    if len(set(names)) != len(names):
        raise InvalidValueError("<argument>", "outputs", names, "each channel once")
    data.mkdir(parents=True)
    _embed_vehicle(veh, data)
    if road is not None:
        from ..road.spec import parse_spec, with_path

        kind, args = parse_spec(road)
        length = DEFAULT_LENGTH if road_length is None else float(road_length)
        road_cfg = {"kind": "spec", "spec": road, "length": length}
        if kind == "file":
            src = Path(args["path"])
            name = "road" + src.suffix.lower()
            (data / name).write_bytes(src.read_bytes())
            road_cfg.update(spec=with_path(road, name), file=True)  # its slope options kept
        duration = SPEC_DURATION
    else:
        from ..maneuvers.standard import time_history_names as maneuver_names

        name = DEFAULT_MANEUVER_ROAD if maneuver_road is None else str(maneuver_road).strip().lower()
        if name not in maneuver_names():
            raise InvalidValueError(
                "<argument>", "maneuver_road", maneuver_road, f"a standard maneuver: {', '.join(maneuver_names())}"
            )
        road_cfg = {"kind": "maneuver", "name": name}
        duration = None
    local = dict(road_cfg, spec=str(data / road_cfg["spec"])) if road_cfg.get("file") else road_cfg
    man = host_maneuver(veh, local)  # the road reads and the maneuver builds here, not in the host
    return {
        "format": CONFIG_FORMAT,
        "vehicle": VEHICLE_NAME,
        "vehicle_name": veh.name,
        "road": road_cfg,
        "step": step,
        "method": method,
        "duration": float(man.duration if duration is None else duration),
        "outputs": names,
        "units": {n: units[n] for n in names},
        "inputs": [s.to_dict() for s in input_specs(veh, MAX_HOST_ROAD)],
        "parameters": [p.to_dict() for p in catalogue(veh) + run_parameters(man.initial_speed)],
    }


def _embed_vehicle(veh, data: Path) -> None:
    """The vehicle's data as a vehicle file in ``data``, its tyre files and a surrogate strut's
    weights file copied beside it under fixed names (the file's ``[tires]`` and the strut's
    ``weights`` rewritten to them: the vehicle's own paths are resolved against the exporting
    machine's folders, which the host does not have)."""
    import copy

    import tomli_w

    raw = copy.deepcopy(veh.raw)
    (data / TIRES_DIR).mkdir()
    tires = dict(raw.get("tires", {}))
    for axle, path in veh.tire_files.items():
        rel = f"{TIRES_DIR}/{axle}.tir"
        (data / rel).write_bytes(Path(path).read_bytes())
        tires[axle] = rel
    raw["tires"] = tires
    strut = veh.front_suspension.strut
    for key, path in (strut.files() if strut is not None else {}).items():  # e.g. a surrogate's weights
        name = strut_file_name(key, path)
        (data / name).write_bytes(Path(path).read_bytes())
        raw["front_suspension"]["strut"][key] = name
    (data / VEHICLE_NAME).write_text(
        f"# {veh.name}: embedded by offhighway fmu export from {veh.source}\n" + tomli_w.dumps(raw), encoding="utf-8"
    )


def _check_embedded(veh, data: Path) -> None:
    """The embedded vehicle reads back as the same vehicle (a failure here, not in the host)."""
    from ..vehicle import load_vehicle

    embedded = load_vehicle(data / VEHICLE_NAME)
    if embedded.total_mass != veh.total_mass:  # pragma: no cover -- the embedding lost data
        raise InvalidValueError(
            str(data / VEHICLE_NAME), "masses", embedded.total_mass, f"the embedded vehicle differs from {veh.source}"
        )


def _add_native_shim(fmu: Path, work: Path, fmi_version: int, step: float) -> Path:
    """``fmu`` rewritten with the native shim as its 64-bit Linux binary and pythonfmu's beside it
    (:mod:`.native`); FMI 3.0: with the FMI 3.0 model description (:mod:`.fmi3`), in the FMI 3.0
    platform folder, without the Windows binary.  Returns the new file (in ``work``)."""
    import zipfile

    from . import fmi3
    from .native import IMPL_SUFFIX, build_shim, platform_folder

    folder = platform_folder()
    work.mkdir()
    binary = f"binaries/{folder}/{MODEL_NAME}.so"
    dest = work / fmu.name
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(dest, "w", zipfile.ZIP_DEFLATED) as zout:
        names = src.namelist()
        if binary not in names:  # pragma: no cover -- pythonfmu ships linux64
            raise InvalidValueError(str(fmu), "binaries", binary, "pythonfmu's Linux binary in the FMU")
        xml2 = src.read("modelDescription.xml")
        time_vr = fmi3.time_value_reference(xml2) if fmi_version == 3 else None
        shim = build_shim(MODEL_NAME, work / "shim.so", time_vr)
        target = folder if fmi_version == 2 else fmi3.PLATFORM
        for name in names:
            data = src.read(name)
            if name == binary:
                zout.writestr(f"binaries/{target}/{MODEL_NAME}{IMPL_SUFFIX}.so", data)
                zout.writestr(f"binaries/{target}/{MODEL_NAME}.so", shim.read_bytes())
            elif fmi_version == 3 and name.startswith("binaries/"):
                continue  # the FMI 2.0 binaries of other platforms
            elif fmi_version == 3 and name == "modelDescription.xml":
                zout.writestr(name, fmi3.model_description(xml2, step))
            else:
                zout.writestr(src.getinfo(name), data)
    return dest


def _build(script: Path, data: Path, dest: Path) -> Path:
    """pythonfmu's build of ``script`` with the folder ``data`` into ``dest``."""
    import sys

    from pythonfmu import FmuBuilder

    dest.parent.mkdir(parents=True)
    try:
        return Path(FmuBuilder.build_FMU(script, dest=dest, project_files=[data], needsExecutionTool="true"))
    finally:
        # pythonfmu imports the script as a module from its folder: forget both (the folder goes)
        sys.modules.pop(script.stem, None)
        while str(script.parent) in sys.path:
            sys.path.remove(str(script.parent))
