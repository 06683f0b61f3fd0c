"""Hardpoint sets, frames, mirroring and file I/O. Knows nothing of the other layers."""

from .frames import FRAMES, from_iso, to_iso
from .hardpoints import HardpointSet, SpringInfo, SuspensionInfo, VehicleInfo, WheelInfo
from .io import (load_hardpoints, read_points_csv, rename_points, save_hardpoints,
                 write_points_csv)
from .layouts import LAYOUTS, PointLayout
from .names import ADAMS

__all__ = ["FRAMES", "from_iso", "to_iso", "HardpointSet", "SpringInfo", "SuspensionInfo",
           "VehicleInfo", "WheelInfo", "load_hardpoints", "read_points_csv", "rename_points",
           "save_hardpoints", "write_points_csv", "ADAMS", "LAYOUTS", "PointLayout"]
