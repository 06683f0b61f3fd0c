"""Coordinate frames of hardpoint files.

Internally everything is ISO 8855 (x forward, y left, z up). Adams/Car, MotionView and
Lotus files use x rearward, y right, z up: the same axes with x and y reversed, so the
conversion is its own inverse.
"""

import numpy as np

FRAMES = ("iso8855", "adams")

_SIGNS = {"iso8855": np.array([1.0, 1.0, 1.0]), "adams": np.array([-1.0, -1.0, 1.0])}


def to_iso(xyz, frame: str) -> np.ndarray:
    """Convert point(s) given in ``frame`` to ISO 8855 (mm)."""
    return np.asarray(xyz, dtype=float) * _SIGNS[frame]


def from_iso(xyz, frame: str) -> np.ndarray:
    """Convert ISO 8855 point(s) to ``frame`` (mm)."""
    return np.asarray(xyz, dtype=float) * _SIGNS[frame]
