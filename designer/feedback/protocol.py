"""What a controller reads and what it is to the simulation loop: :class:`SensorSample` (the
robot's sensors at one control tick) and :class:`Controller` (one step per tick, joint targets
out). Numpy only: a controller runs the same on a robot as in :mod:`designer.sim.loop`."""

from __future__ import annotations

from typing import Protocol

from ..frames import FloatArray


class SensorSample(Protocol):
    """What a controller reads each tick (in simulation :class:`designer.sim.sensors.Sensors`,
    which also has the time, the encoders and the IMU's orientation)."""

    @property
    def gyro(self) -> FloatArray: ...  # rad/s, IMU (torso) frame

    @property
    def accel(self) -> FloatArray: ...  # m/s², IMU frame, +g upward at rest


class Controller(Protocol):
    """Called once every ``1 / control_rate`` s: the joint targets (rad, ``robot.joint_names``
    order) for the coming control period, from that tick's sensors."""

    def step(self, sensors: SensorSample) -> FloatArray: ...
