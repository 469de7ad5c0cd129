"""What the FMU embeds and reads at instantiation: a surrogate strut's weights, the tyre scaling
parameters (and not LFZO), the config's format; a read of the outputs between setting inputs and
stepping changes nothing."""

from __future__ import annotations

import copy
import json
import zipfile

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import FileFormatError

from .conftest import FmuInstance


# ---------------------------------------------------------------------- surrogate strut
@pytest.fixture(scope="module")
def surrogate_vehicle_file(tmp_path_factory):
    """The bundled hydro tractor with its front struts as the bundled surrogate (docs/surrogate.md),
    written to a temporary folder with the weights beside it under a relative name."""
    import tomli_w

    from pathlib import Path

    hydro = oh.load_vehicle("hydro")
    raw = copy.deepcopy(hydro.raw)
    folder = tmp_path_factory.mktemp("surrogate_vehicle")
    weights = Path(oh.__file__).parent / "data" / "hydro_strut_surrogate.npz"
    (folder / "strut.npz").write_bytes(weights.read_bytes())
    raw["front_suspension"]["strut"].update(type="surrogate", weights="strut.npz")
    raw["tires"] = {axle: str(Path(p).resolve()) for axle, p in hydro.tire_files.items()}
    path = folder / "surrogate.toml"
    path.write_text(tomli_w.dumps(raw), encoding="utf-8")
    return path


def test_surrogate_strut_weights_are_embedded(surrogate_vehicle_file, tmp_path):
    """The weights are copied into the FMU and the embedded vehicle names the copy: the FMU
    validates, instantiates with the exporting machine's weights file gone, and steps."""
    from fmpy.validation import validate_fmu

    from offhighway.fmu import export
    from offhighway.fmu.contents import DATA_DIR, STRUT_WEIGHTS_NAME

    veh = oh.load_vehicle(surrogate_vehicle_file)
    assert type(veh.front_suspension.strut).__name__ == "SurrogateStrut"
    out = export(
        veh,
        road="flat",
        road_length=40.0,
        outputs=["chassis.z", "strut_fl.force", "tire_fl.fz"],
        out=tmp_path / "surrogate.fmu",
    )
    assert validate_fmu(str(out)) == []
    with zipfile.ZipFile(out) as z:
        names = z.namelist()
        vehicle_text = z.read(f"resources/{DATA_DIR}/vehicle.toml").decode()
    assert f"resources/{DATA_DIR}/{STRUT_WEIGHTS_NAME}" in names
    assert f'weights = "{STRUT_WEIGHTS_NAME}"' in vehicle_text
    (surrogate_vehicle_file.parent / "strut.npz").unlink()  # the FMU must not need it
    fmu = FmuInstance(out)
    try:
        z0, f0 = fmu.get(["chassis.z", "strut_fl.force"])
        for k in range(5):
            fmu.fmu.doStep(k * 0.01, 0.01)
        z, f, fz = fmu.get(["chassis.z", "strut_fl.force", "tire_fl.fz"])
    finally:
        fmu.close()
    assert all(np.isfinite([z0, f0, z, f, fz]))
    assert f > 0.0 and fz > 0.0  # the strut carries the corner's load: the network runs
    assert abs(z - z0) < 0.01  # standing on a flat road: it stays where it started


# ---------------------------------------------------------------------- tyre scalings
def test_lfzo_parameter_moves_the_nominal_load_the_packed_tyre_derives(tractor):
    """LFZO is an FMU parameter, applied to the vehicle's tyre before it is packed: the packed
    nominal load FZ0 of the front wheels is FNOMIN x LFZO (the rear's unchanged)."""
    from offhighway.fmu.parameters import catalogue
    from offhighway.realtime import prepare
    from offhighway.realtime.layout import P_TY_N, P_TY_OFF
    from offhighway.tire.coefficients import INDEX

    names = {p.name for p in catalogue(tractor)}
    assert {"tire.front.LFZO", "tire.rear.LFZO", "tire.front.LMUY"} <= names
    man = oh.maneuvers.standard("bump", tractor, x_bump=1.0, duration=0.1)
    base = prepare(tractor, man).p
    p = prepare(tractor.with_changes({"tire.front.LFZO": 1.1}), man).p
    ty_n, ty_off = int(p[P_TY_N]), int(p[P_TY_OFF])

    def fz0(arr, w):
        return arr[ty_off + w * ty_n + INDEX["FZ0"]]

    fnomin = tractor.tire("front").fnomin
    assert fz0(p, 0) == fz0(p, 1) == pytest.approx(1.1 * fnomin, rel=1e-12)
    assert fz0(p, 2) == fz0(base, 2) and fz0(base, 0) == pytest.approx(fnomin * tractor.tire("front").params["LFZO"])


@pytest.mark.parametrize("name", ["LMUX", "LMUY", "LKX", "LKY"])
@pytest.mark.parametrize("axle", ["front", "rear"])
def test_tyre_scaling_parameter_is_the_tyre_with_that_scaling(tractor, axle, name):
    """Each tyre parameter, applied to the vehicle as the FMU does, gives that axle's wheels
    the packed tyre of a Tire with the scaling set (bit for bit), and its forces change as the
    scaling says: LMUX/LMUY scale the peak Fx/Fy, LKX/LKY the slip stiffness."""
    from offhighway.realtime import prepare
    from offhighway.realtime.layout import P_TY_N, P_TY_OFF
    from offhighway.tire.coefficients import N_PARAMS
    from offhighway.tire.kernel import mf_eval

    man = oh.maneuvers.standard("bump", tractor, x_bump=1.0, duration=0.1)
    base = prepare(tractor, man).p
    p = prepare(tractor.with_changes({f"tire.{axle}.{name}": 0.8}), man).p
    ty_n, ty_off = int(p[P_TY_N]), int(p[P_TY_OFF])
    changed = copy.deepcopy(tractor.tire(axle))
    changed.params[name] = 0.8
    wheels = (0, 1) if axle == "front" else (2, 3)
    for w in range(4):
        block = slice(ty_off + w * ty_n, ty_off + w * ty_n + N_PARAMS)
        if w in wheels:
            assert np.array_equal(p[block], changed.pack("left" if w % 2 == 0 else "right")), w
        else:
            assert np.array_equal(p[block], base[block]), w
    # the forces: pure slip at the nominal load, a small slip (stiffness) and a large one (peak)
    fz = tractor.tire(axle).fnomin
    w = wheels[0]
    old, new = base[ty_off + w * ty_n :][:N_PARAMS], p[ty_off + w * ty_n :][:N_PARAMS]

    def forces(tp, kappa, alpha):
        r = mf_eval(tp, fz, kappa, alpha, 0.0, 5.0, 1.0, True)
        return np.asarray(r[0], dtype=float), np.asarray(r[1], dtype=float)

    slip = {"LMUX": (0.5, 0.0), "LKX": (0.005, 0.0), "LMUY": (0.0, 0.5), "LKY": (0.0, 0.005)}[name]
    i = 0 if name in ("LMUX", "LKX") else 1
    before, after = abs(float(forces(old, *slip)[i])), abs(float(forces(new, *slip)[i]))
    assert after < 0.9 * before, (before, after)


# ---------------------------------------------------------------------- config
def test_bad_config_is_a_file_format_error(tmp_path):
    from offhighway.fmu.contents import CONFIG_NAME, DATA_DIR
    from offhighway.fmu.slave import read_config

    folder = tmp_path / DATA_DIR
    folder.mkdir()
    for text, field in ((json.dumps({"format": 99}), "format"), ("{not json", "line 1"), ("[1]", "<config>")):
        (folder / CONFIG_NAME).write_text(text, encoding="utf-8")
        with pytest.raises(FileFormatError) as info:
            read_config(tmp_path)
        assert info.value.field == field and info.value.source == str(folder / CONFIG_NAME)


# ---------------------------------------------------------------------- feedthrough read
def test_reading_outputs_between_setting_inputs_and_stepping_changes_nothing(moose_fmu):
    """Set inputs, read the outputs (evaluated again with them), step: the same as setting and
    stepping without the read, every output bit for bit, over communication steps of two model
    steps (the read's own hold, one model step, must not reach the step)."""
    read, plain = FmuInstance(moose_fmu), FmuInstance(moose_fmu)
    try:
        names = [v.name for v in read.md.modelVariables if v.causality == "output"]
        for k in range(10):
            inputs = dict(rack=0.004 * k, drive_torque=1500.0 + 100.0 * k, brake_torque=0.0)
            for fmu in (read, plain):
                fmu.set(**inputs)
            read.get(names)
            for fmu in (read, plain):
                fmu.fmu.doStep(k * 0.02, 0.02)
            assert read.get(names) == plain.get(names), k
    finally:
        read.close()
        plain.close()


def test_a_read_leaves_the_runs_waiting_inputs(moose_fmu, tmp_path):
    """In process: the slave's read after set_real leaves the run's input slots as they were."""
    from offhighway.fmu.slave import OffhighwaySlave
    from offhighway.realtime.layout import N_SCALARS

    with zipfile.ZipFile(moose_fmu) as z:
        z.extractall(tmp_path)
    slave = OffhighwaySlave(instance_name="t", resources=str(tmp_path / "resources"))
    slave.setup_experiment(0.0)
    slave.enter_initialization_mode()
    slave.exit_initialization_mode()
    slave.do_step(0.0, 0.02)
    slave.set_real([0, 2], [0.01, 2000.0])
    before = slave._run.p[:N_SCALARS].copy()
    slave.get_real([slave._out0])
    assert np.array_equal(slave._run.p[:N_SCALARS], before)
