"""IMU feedback channels of the stationary kick (paper section III: "stabilization is achieved
by modulating the torso position and angle based on inertial sensors").

Each channel follows the paper's authors' ``{alpha, gain, deadband, max}``: the input times
``gain``, less ``deadband`` toward zero, clipped to ``±max``, then low-passed:
``y ← y + alpha·(x − y)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..robot.platform import GainSpec, StabilizerSpec


class Channel:
    """One feedback channel; :meth:`update` returns its output (rad)."""

    def __init__(self, spec: GainSpec) -> None:
        self.alpha = spec.alpha
        self.gain = spec.gain
        self.deadband = spec.deadband
        self.limit = math.radians(spec.max_deg)
        self.value = 0.0

    def reset(self) -> None:
        self.value = 0.0

    def update(self, signal: float) -> float:
        x = self.gain * signal
        mag = min(max(abs(x) - self.deadband, 0.0), self.limit)
        x = math.copysign(mag, x)
        self.value += self.alpha * (x - self.value)
        return self.value


class _Off:
    value = 0.0

    def reset(self) -> None:
        pass

    def update(self, signal: float) -> float:
        return 0.0


def _channel(spec: GainSpec | None) -> Channel | _Off:
    return Channel(spec) if spec is not None else _Off()


@dataclass(frozen=True)
class Correction:
    """What the stabiliser asks for, all in rad.

    Joint offsets of the support leg(s): ``ankle_pitch``, ``knee``, ``ankle_roll``, ``hip_roll``;
    ``body_roll``/``body_pitch``: a rotation of the body about the support ankle (moves the
    torso and tilts it).
    """

    ankle_pitch: float = 0.0
    knee: float = 0.0
    ankle_roll: float = 0.0
    hip_roll: float = 0.0
    swing_hip_roll: float = 0.0
    body_roll: float = 0.0
    body_pitch: float = 0.0


class Stabilizer:
    """Gyro and tilt feedback from a platform's ``[stabilizer]`` table.

    Signs: a forward pitch rate (ω_y > 0) bends the support ankle and knee to push the body
    back; a rightward roll rate (ω_x > 0) rolls the ankle and hip to push it left; a tilt error
    (estimated minus planned) rotates the body the other way.
    """

    def __init__(self, spec: StabilizerSpec) -> None:
        self.ankle = _channel(spec.ankle)
        self.knee = _channel(spec.knee)
        self.ankle_roll = _channel(spec.ankle_roll)
        self.hip_roll = _channel(spec.hip_roll)
        self.swing_hip_roll = _channel(spec.swing_hip_roll)
        self.tilt_pitch = _channel(spec.tilt_pitch)
        self.tilt_roll = _channel(spec.tilt_roll)
        self._all = (
            self.ankle,
            self.knee,
            self.ankle_roll,
            self.hip_roll,
            self.swing_hip_roll,
            self.tilt_pitch,
            self.tilt_roll,
        )

    def reset(self) -> None:
        for c in self._all:
            c.reset()

    def update(
        self,
        gyro_roll: float,
        gyro_pitch: float,
        roll_error: float,
        pitch_error: float,
        swing_outward: float = 0.0,
        omega: float = 0.0,
    ) -> Correction:
        """One control tick: rates in rad/s (IMU frame), tilt errors in rad; ``swing_outward``
        is the sign of the swing leg's hip roll that abducts it (+1 the left leg, −1 the right,
        0 in double support): the swing channel sees the roll rate only while the body rolls
        toward the support foot's outer edge, and then abducts the swing leg."""
        capture = gyro_roll + omega * roll_error
        outward = capture if swing_outward * capture > 0.0 else 0.0
        return Correction(
            ankle_pitch=self.ankle.update(gyro_pitch),
            knee=self.knee.update(gyro_pitch),
            ankle_roll=self.ankle_roll.update(gyro_roll),
            hip_roll=self.hip_roll.update(gyro_roll),
            swing_hip_roll=self.swing_hip_roll.update(outward),
            body_roll=-self.tilt_roll.update(roll_error),
            body_pitch=-self.tilt_pitch.update(pitch_error),
        )
