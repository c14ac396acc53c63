"""Torso tilt estimation from the IMU: a complementary filter of gyro and accelerometer."""

from __future__ import annotations

import math

from ..frames import FloatArray


def accel_tilt(accel: FloatArray) -> tuple[float, float]:
    """(roll, pitch) in rad of the gravity direction seen by an accelerometer at rest (m/s²,
    sensor frame, +g upward), ZYX convention."""
    ax, ay, az = float(accel[0]), float(accel[1]), float(accel[2])
    return math.atan2(ay, az), math.atan2(-ax, math.hypot(ay, az))


class TiltEstimator:
    """Roll and pitch (rad) of the IMU frame: gyro integrated through the ZYX Euler rates, pulled
    toward the accelerometer's gravity direction with time constant ``tau`` (s)."""

    def __init__(self, dt: float, tau: float) -> None:
        self.dt = dt
        self.k = dt / (tau + dt)
        self.roll = 0.0
        self.pitch = 0.0
        self._started = False

    def reset(self) -> None:
        self._started = False

    def update(self, gyro: FloatArray, accel: FloatArray) -> tuple[float, float]:
        """Fold in one sample: ``gyro`` rad/s and ``accel`` m/s², both in the IMU frame."""
        a_roll, a_pitch = accel_tilt(accel)
        if not self._started:
            self.roll, self.pitch = a_roll, a_pitch
            self._started = True
            return self.roll, self.pitch
        wx, wy, wz = float(gyro[0]), float(gyro[1]), float(gyro[2])
        sr, cr = math.sin(self.roll), math.cos(self.roll)
        tp = math.tan(self.pitch)
        roll = self.roll + self.dt * (wx + (sr * wy + cr * wz) * tp)
        pitch = self.pitch + self.dt * (cr * wy - sr * wz)
        self.roll = roll + self.k * (a_roll - roll)
        self.pitch = pitch + self.k * (a_pitch - pitch)
        return self.roll, self.pitch
