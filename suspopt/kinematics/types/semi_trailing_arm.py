"""Semi-trailing arm: a trailing arm whose pivot axis is swept in plan view (and may
slope in rear view), so bump turns the wheel about an inclined axis: some camber gain
and toe change. Same points and model as :mod:`.trailing_arm`."""

from __future__ import annotations

from ...geometry.layouts import SEMI_TRAILING_ARM
from .trailing_arm import TrailingArm


class SemiTrailingArm(TrailingArm):
    layout = SEMI_TRAILING_ARM
    branch_names = ("semi-trailing arm",)
