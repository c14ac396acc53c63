"""A walk-kick file's step sequence (:class:`~designer.kick.walk_spec.WalkKickSpec`, format
``kick-designer.kick/2``) as the walk controller's :class:`~designer.walk.kick_steps.WalkKick`, and
back: the same numbers in the same units (metres, seconds). The file's alignment tolerances
are not part of the step sequence (:mod:`designer.walk.align` reads them from the file)."""

from __future__ import annotations

from ..kick.walk_spec import CloseStep, KickStep, SupportStep, Swing, WalkKickSpec, ZmpShift
from .kick_steps import WalkKick


def front_walk_kick(spec: WalkKickSpec) -> WalkKick:
    """The controller's step sequence (:class:`~designer.walk.kick_steps.WalkKick`, front or side)
    for the file's ``spec`` (same numbers, same units)."""
    k = spec.kick_step
    return WalkKick(
        support_period=spec.support_step.period,
        support_ahead=spec.support_step.ahead,
        kick_period=k.period,
        kick_height=k.swing.height,
        support_mod=(k.zmp_shift.x, k.zmp_shift.y),
        strike_ahead=k.swing.strike_ahead,
        land_ahead=k.swing.land_ahead,
        after_ahead=spec.close_step.ahead,
        strike_phase=k.swing.strike_phase,
        kind=spec.kind,
        support_out=spec.support_step.out,
        strike_out=k.swing.strike_out,
        land_out=k.swing.land_out,
    )


walk_kick_of = front_walk_kick
"""The controller's steps for a file's ``walk`` (front or side; :func:`front_walk_kick`)."""


def spec_of(kick: WalkKick) -> WalkKickSpec:
    """The file description of the controller's ``kick`` (inverse of :func:`front_walk_kick`)."""
    height = kick.kick_height if kick.kick_height is not None else 0.0
    return WalkKickSpec(
        kind=kick.kind,
        support_step=SupportStep(
            period=kick.support_period, ahead=kick.support_ahead, out=kick.support_out
        ),
        kick_step=KickStep(
            period=kick.kick_period,
            zmp_shift=ZmpShift(x=kick.support_mod[0], y=kick.support_mod[1]),
            swing=Swing(
                height=height,
                strike_ahead=kick.strike_ahead,
                strike_out=kick.strike_out,
                land_ahead=kick.land_ahead,
                land_out=kick.land_out,
                strike_phase=kick.strike_phase,
            ),
        ),
        close_step=CloseStep(ahead=kick.after_ahead),
    )
