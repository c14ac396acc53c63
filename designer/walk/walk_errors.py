"""Errors of the walk (all :class:`designer.errors.KickDesignerError`, and ``ValueError``)."""

from __future__ import annotations

from ..errors import KickDesignerError


class WalkError(KickDesignerError, ValueError):
    """Walk input outside its rules: step timing, sample times."""


class WalkCommandError(WalkError):
    """A velocity command that is not three finite numbers."""
