"""Time series of a simulated kick, saved as ``.npz`` for playback and plots.

Arrays (one row per control tick, time from the kick command): ``t`` (n,) s; ``qpos`` (n, nq)
MuJoCo generalised positions (robot free joint, joints, ball free joint); ``ctrl`` (n, nj)
controller joint targets, rad, ``joint_names`` order; ``ball`` (n, 3) ball centre, m; ``com``
(n, 3) robot centre of mass, m; ``zmp`` (n, 2) measured centre of pressure, m (NaN when not
measured); ``gyro`` (n, 3) rad/s, ``accel`` (n, 3) m/s², ``imu_quat`` (n, 4) w x y z. Also
``joint_names``, ``qpos_names`` and ``result`` (the JSON of the run's figures: a SimResult,
or a play's PlayResult).
"""

from __future__ import annotations

import io
import json
import math
import os
from dataclasses import dataclass
from typing import Any, Protocol, cast

import mujoco
import numpy as np

from ..frames import FloatArray
from ..kick.io import Kick
from ..robot.platform import Robot
from .sensors import Sensors
from .world import BALL

NO_ZMP = np.full(2, math.nan)
"""A sample's ``zmp`` when it is not measured (read-only)."""
NO_ZMP.flags.writeable = False


class Figures(Protocol):
    """A run's figures (:class:`designer.sim.result.SimResult`, a play's PlayResult)."""

    def to_json(self) -> Any: ...


@dataclass(frozen=True)
class RecordedSteps:
    """A recorded play's steps: ``t`` (k,) the start of each, s on the recording's clock;
    ``names`` (:data:`designer.walk.step.STEP_NAMES`, or ``standing``) and ``supports`` (the
    support foot, or ``double``), one each."""

    t: FloatArray
    names: tuple[str, ...]
    supports: tuple[str, ...]


@dataclass(frozen=True)
class Recording:
    """A finished recording: ``arrays`` by name (see module docstring)."""

    arrays: dict[str, np.ndarray]

    @property
    def t(self) -> FloatArray:
        """(n,) sample times, s from the kick command (a play's: from its first command)."""
        return np.asarray(self.arrays["t"], dtype=float)

    @property
    def qpos(self) -> FloatArray:
        """(n, nq) the simulation's MuJoCo qpos, in :attr:`qpos_names` order."""
        return np.asarray(self.arrays["qpos"], dtype=float)

    @property
    def qpos_names(self) -> list[str]:
        """The names of :attr:`qpos`'s columns (:func:`qpos_names`)."""
        return [str(n) for n in self.arrays["qpos_names"]]

    @property
    def ball(self) -> FloatArray:
        """(n, 3) the ball's centre, m, world frame."""
        return np.asarray(self.arrays["ball"], dtype=float)

    @property
    def com(self) -> FloatArray:
        """(n, 3) the robot's centre of mass, m, world frame."""
        return np.asarray(self.arrays["com"], dtype=float)

    @property
    def zmp(self) -> FloatArray:
        """(n, 2) the measured centre of pressure, m, world frame (NaN while not measured)."""
        return np.asarray(self.arrays["zmp"], dtype=float)

    @property
    def steps(self) -> RecordedSteps | None:
        """A play's steps as the walk played them (:func:`designer.sim.play.step_arrays`), or
        None for a kick simulated alone."""
        if "step_t" not in self.arrays:
            return None
        return RecordedSteps(
            np.asarray(self.arrays["step_t"], dtype=float),
            tuple(str(n) for n in self.arrays["step_name"]),
            tuple(str(n) for n in self.arrays["step_support"]),
        )

    def to_bytes(self) -> bytes:
        buf = io.BytesIO()
        np.savez_compressed(buf, **cast(dict[str, Any], self.arrays))
        return buf.getvalue()

    def save(self, path: str | os.PathLike[str]) -> None:
        with open(path, "wb") as f:
            f.write(self.to_bytes())


def qpos_names(model: mujoco.MjModel) -> list[str]:
    """Names of the qpos entries: free joints as <name>_x/y/z/qw/qx/qy/qz, hinges by name."""
    names = []
    for j in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}"
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            names += [f"{name}_{k}" for k in ("x", "y", "z", "qw", "qx", "qy", "qz")]
        else:
            names.append(name)
    return names


class Recorder:
    """Preallocated per-tick storage for one run."""

    def __init__(self, model: mujoco.MjModel, robot: Robot, capacity: int) -> None:
        self.model = model
        self.robot = robot
        self.n = 0
        nj = len(robot.joint_names)
        self.t = np.zeros(capacity)
        self.qpos = np.zeros((capacity, model.nq))
        self.ctrl = np.zeros((capacity, nj))
        self.com = np.zeros((capacity, 3))
        self.zmp = np.zeros((capacity, 2))
        self.gyro = np.zeros((capacity, 3))
        self.accel = np.zeros((capacity, 3))
        self.quat = np.zeros((capacity, 4))
        ball_joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, BALL)
        self.ball_adr = int(model.jnt_qposadr[ball_joint])
        self.torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")

    def add(
        self, t: float, data: mujoco.MjData, sensors: Sensors, ctrl: FloatArray, zmp: FloatArray
    ) -> None:
        i = self.n
        if i >= len(self.t):
            return
        self.t[i] = t
        self.qpos[i] = data.qpos
        self.ctrl[i] = ctrl
        self.com[i] = data.subtree_com[self.torso]
        self.zmp[i] = zmp
        self.gyro[i] = sensors.gyro
        self.accel[i] = sensors.accel
        self.quat[i] = sensors.quat
        self.n += 1

    def series(self, result: Figures) -> dict[str, np.ndarray]:
        """The samples recorded so far, copied: ``t`` (s), ``qpos``, ``ctrl``, ``ball`` (its
        free joint's position, world frame, m), ``com`` and ``zmp`` (world frame, m), ``gyro``,
        ``accel`` and ``imu_quat`` (the IMU's readings), the model's ``joint_names`` and
        ``qpos_names``, and ``result`` (its JSON text): what every recording holds."""
        n = self.n
        a = self.ball_adr
        return {
            "t": self.t[:n].copy(),
            "qpos": self.qpos[:n].copy(),
            "ctrl": self.ctrl[:n].copy(),
            "ball": self.qpos[:n, a : a + 3].copy(),
            "com": self.com[:n].copy(),
            "zmp": self.zmp[:n].copy(),
            "gyro": self.gyro[:n].copy(),
            "accel": self.accel[:n].copy(),
            "imu_quat": self.quat[:n].copy(),
            "joint_names": np.array(self.robot.joint_names),
            "qpos_names": np.array(qpos_names(self.model)),
            "result": np.array(json.dumps(result.to_json())),
        }

    def finish(self, result: Figures, kick: Kick) -> Recording:
        return Recording(
            arrays=self.series(result)
            | {"kick": np.array(kick.name), "robot": np.array(self.robot.id)}
        )
