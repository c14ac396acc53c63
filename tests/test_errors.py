"""One exception base: every error the library raises on purpose is a KickDesignerError."""

from __future__ import annotations

import ast
import builtins
import importlib
import pickle
import shutil
import typing
from pathlib import Path

import numpy as np
import pytest

from designer import errors
from designer.controllers.stationary import StationaryKickController
from designer.errors import (
    ControllerStateError,
    ExportFormatError,
    KickDesignerError,
    PlatformError,
    TuneError,
)
from designer.kick.io import Kick, kick_from_dict
from designer.motion.trajectory import generate
from designer.robot.platform import Robot, load_robot
from designer.sim.sensors import Sensors
from designer.sim.world import scene_for
from designer.tools.export import export_bytes
from designer.tools.tune import tune

from .conftest import ROOT

DESIGNER = ROOT / "designer"
# CLI commands turn what they raise into an exit status and a message themselves
CLI = DESIGNER / "commands"


ATTRIBUTE_PROTOCOL = frozenset({"__getattr__", "_no_attributes"})
"""Functions that refuse an attribute with ``AttributeError`` because their caller's protocol
says so: a module's ``__getattr__`` (Python's) and the Lua sandbox's attribute filter
(:mod:`designer.tools.upenn_lua`, lupa's ``attribute_filter``)."""


def _raised_names(path: Path) -> list[tuple[int, str]]:
    """(line, class name) of every ``raise Name(...)`` in a module, but the ``AttributeError``
    of the functions of :data:`ATTRIBUTE_PROTOCOL` (the protocol that calls them asks for it)."""
    tree = ast.parse(path.read_text())
    protocol = {
        id(node)
        for f in tree.body
        if isinstance(f, ast.FunctionDef) and f.name in ATTRIBUTE_PROTOCOL
        for node in ast.walk(f)
    }
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call):
            func = node.exc.func
            if isinstance(func, ast.Name):
                if id(node) in protocol and func.id == "AttributeError":
                    continue
                out.append((node.lineno, func.id))
    return out


def test_every_error_raised_on_purpose_derives_from_kick_designer_error() -> None:
    wrong = []
    for path in sorted(DESIGNER.rglob("*.py")):
        if CLI in path.parents:
            continue
        module_name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        module = importlib.import_module(module_name.removesuffix(".__init__"))
        for line, name in _raised_names(path):
            cls = getattr(module, name, None) or getattr(builtins, name, None)
            if callable(cls) and not isinstance(cls, type):  # a factory: its return type
                cls = typing.get_type_hints(cls).get("return")
            if not (isinstance(cls, type) and issubclass(cls, KickDesignerError)):
                wrong.append(f"{path.relative_to(ROOT)}:{line}: raise {name}")
    assert wrong == []


def test_every_error_class_has_its_message() -> None:
    classes = [
        c for c in vars(errors).values() if isinstance(c, type) and issubclass(c, KickDesignerError)
    ]
    assert len(classes) >= 10
    err = ExportFormatError("xml", ("csv", "json", "npz"))
    assert err.message == str(err) == "format 'xml': choose one of csv, json, npz"


def test_errors_survive_pickling_whatever_their_init() -> None:
    """A pool's worker sends its error back pickled: class, message and attributes kept,
    though the constructors' signatures differ (``__init__`` is not called again)."""
    cases = [
        ExportFormatError("xml", ("csv", "json", "npz")),
        errors.OptionError("timestep", "timestep 5 s: too long"),
        errors.KickFileError([errors.Problem("elements[0].duration", "-1: must be > 0")], "k.json"),
        errors.UnknownRobotError("r2d2", ["darwin_op"]),
        KickDesignerError("plain"),
    ]
    for err in cases:
        back = pickle.loads(pickle.dumps(err))
        assert type(back) is type(err)
        assert str(back) == str(err) and back.message == err.message
        assert back.__dict__ == err.__dict__


def test_an_unknown_export_format_is_a_typed_error(darwin: Robot, front_right: Kick) -> None:
    traj = generate(front_right, darwin)
    with pytest.raises(ExportFormatError) as info:
        export_bytes(front_right, traj, "xml")  # type: ignore[arg-type]
    assert isinstance(info.value, KickDesignerError) and isinstance(info.value, ValueError)
    assert info.value.message == "format 'xml': choose one of csv, json, npz, ros2"


def test_a_controller_without_a_plan_is_a_typed_error(darwin: Robot) -> None:
    controller = StationaryKickController(darwin)
    sensors = Sensors(0.0, darwin.q_stance, np.zeros(3), np.array([0, 0, 9.81]), np.eye(4)[0])
    with pytest.raises(ControllerStateError, match=r"^reset\(\) the controller with a plan first$"):
        controller.step(sensors)


def test_a_kick_without_a_strike_cannot_be_tuned(darwin: Robot, front_right: Kick) -> None:
    doc = front_right.model_dump()
    for element in doc["elements"]:
        element["profile"] = "smooth"
    kick = kick_from_dict(doc)
    with pytest.raises(TuneError, match="no element with profile 'swing' or 'joint_swing'"):
        tune(kick, darwin, iterations=1, popsize=1, trials=0)


def test_a_model_without_the_imu_sensors_is_a_platform_error(tmp_path: Path) -> None:
    root = tmp_path / "robots"
    shutil.copytree(ROOT / "robots" / "darwin_op", root / "darwin_op")
    model = root / "darwin_op" / "model.xml"
    model.write_text(model.read_text().replace('name="imu_gyro"', 'name="gyro"'))
    robot = load_robot("darwin_op", root)
    with pytest.raises(PlatformError, match="the scene needs a sensor named 'imu_gyro'"):
        scene_for(robot)
