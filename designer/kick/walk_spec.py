"""The walk-kick in a kick file (format ``kick-designer.kick/2``, type ``walk_kick``).

A walk-kick (paper section IV) is not an element table: it is a step sequence played inside
the walk (:mod:`designer.walk.kick_steps`). ``kind`` says which: ``front`` (the kick foot swings
forward, its toe meets the ball, which leaves along the feet) or ``side`` (the paper's "two
normal steps and one special step": the kick foot swings outward and its outer edge pushes the
ball away to its side, at 90° to the feet). The file holds the three steps and the kick step's
swing, in the frame of the foot standing (x forward; ``out`` offsets are beyond the walk's
feet separation ``2·foot_y``, away from the other foot), metres, degrees and seconds:

- ``support_step``: a step on the kick foot of ``period`` s in which the other foot lands
  ``ahead`` m in front of it (and ``out`` m further away than the walk's separation);
- ``kick_step``: a step on the other foot of ``period`` s, its single-support ZMP moved by
  ``zmp_shift`` (m forward, m outward), in which the kick foot swings: lifted ``swing.height`` m,
  it meets the ball ``swing.strike_ahead`` m ahead of the standing foot and ``strike_out`` m
  beyond the separation at single-support phase ``swing.strike_phase`` (at its peak speed) and
  lands ``swing.land_ahead`` m ahead, ``land_out`` m out;
- ``close_step``: a step of the walk's period in which the standing foot closes up ``ahead`` m
  in front of the landed kick foot;
- ``alignment``: the tolerances (m, m, deg) within which the ball must lie from the nominal kick
  point before the kick starts (:mod:`designer.walk.align`), the authors' 0.02 m, 0.01 m, 10°.

:func:`designer.walk.kick_spec.front_walk_kick` turns it into the controller's
:class:`~designer.walk.kick_steps.WalkKick`: the file's numbers are the controller's (one source of
truth). The ``out`` offsets default to 0
and ``kind`` to ``front``: every earlier format 2 file loads unchanged (a reader before the side
kick refuses ``kind: side`` by name).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, Field

from .model import STRICT as _STRICT

Period = Annotated[float, Field(gt=0.05, le=2.0)]
Ahead = Annotated[float, Field(ge=-0.2, le=0.3)]
Out = Annotated[float, Field(ge=-0.05, le=0.15)]


class ZmpShift(BaseModel):
    """The kick step's single-support ZMP shift in the standing sole's frame, metres."""

    model_config = _STRICT

    x: float = Field(ge=-0.1, le=0.1, description="forward shift, metres")
    y: float = Field(ge=-0.1, le=0.1, description="outward shift (away from the body), metres")


class SupportStep(BaseModel):
    """The step on the kick foot that brings the other foot beside the ball."""

    model_config = _STRICT

    period: Period = Field(description="step period t_STEP, seconds, in (0.05, 2]")
    ahead: Ahead = Field(description="the other foot lands this far ahead of the kick foot, m")
    out: Out = Field(
        default=0.0,
        description="and this far beyond the walk's feet separation (away from it), m",
    )


class Swing(BaseModel):
    """The kick foot's swing in the kick step: its key poses, height and strike."""

    model_config = _STRICT

    height: float = Field(ge=0.0, le=0.15, description="the kick foot's lift, metres")
    strike_ahead: Ahead = Field(
        description="where the foot meets the ball: metres ahead of the standing foot"
    )
    strike_out: Out = Field(
        default=0.0,
        description="where the foot meets the ball: metres beyond the walk's feet separation, "
        "away from the standing foot (a side kick swings outward)",
    )
    land_ahead: Ahead = Field(description="where the kick foot lands: metres ahead of it")
    land_out: Out = Field(
        default=0.0, description="where the kick foot lands: metres beyond the separation"
    )
    strike_phase: float = Field(
        gt=0.0,
        lt=1.0,
        description="single-support phase (0..1) at which the foot meets the ball at its peak "
        "speed (the speed rises as 2u^3 - u^4 to the strike, then brakes to the landing)",
    )


class KickStep(BaseModel):
    """The step on the other foot in which the kick foot strikes."""

    model_config = _STRICT

    period: Period = Field(description="step period t_STEP, seconds, in (0.05, 2]")
    zmp_shift: ZmpShift = Field(description="single-support ZMP shift, metres (supportMod)")
    swing: Swing = Field(description="the kick foot's swing")


class CloseStep(BaseModel):
    """The step after the kick (at the walk's period) in which the standing foot closes up."""

    model_config = _STRICT

    ahead: Ahead = Field(description="the standing foot lands this far ahead of the kick foot, m")


class Alignment(BaseModel):
    """How far the ball may lie from the nominal kick point when the kick starts (the support
    step absorbs the rest); beyond it correcting steps come first."""

    model_config = _STRICT

    x: float = Field(default=0.02, gt=0.0, le=0.1, description="forward tolerance, metres")
    y: float = Field(default=0.01, gt=0.0, le=0.1, description="sideways tolerance, metres")
    yaw: float = Field(default=10.0, gt=0.0, le=45.0, description="angle tolerance, degrees")


class WalkKickSpec(BaseModel):
    """A walk-kick (front or side): the support, kick and close-up steps, and the alignment
    tolerances."""

    model_config = _STRICT

    kind: Literal["front", "side"] = Field(
        default="front",
        description="'front': the toe meets the ball, which leaves along the feet; 'side': the "
        "kick foot swings outward, its outer edge pushes the ball to its side (section IV)",
    )
    support_step: SupportStep
    kick_step: KickStep
    close_step: CloseStep
    alignment: Alignment = Field(default_factory=Alignment)

    def duration(self, walk_period: float) -> float:
        """The sequence's time, s: the support and kick steps' periods and the close-up step's,
        which is the walk's step period ``walk_period`` (s)."""
        return self.support_step.period + self.kick_step.period + walk_period
