"""The suspension-type registry: one module per type.

Each type is a :class:`~.base.SuspensionType` holding its point layout (the data half,
:mod:`suspopt.geometry.layouts`: required and optional points, knuckle and body points,
spring carriers) and adding the kinematics: the closure constraints, the steering
axis, what carries the spring and damper, the assembly-branch indicators and their
names, the front-view pole of the geometric roll centre, and why metrics the type
cannot have are undefined. A hardpoint set's type name is turned into its type once,
where its model is built (:meth:`~suspopt.kinematics.model.Options.of`); the model,
solver, metrics and reasons then ask the type object.
"""

from __future__ import annotations

from ...geometry.layouts import LAYOUTS
from .base import SuspensionType
from .double_wishbone import DoubleWishbone
from .five_link import FiveLink
from .macpherson import MacPherson
from .semi_trailing_arm import SemiTrailingArm
from .trailing_arm import TrailingArm
from .twist_beam import TwistBeam

TYPES: dict[str, SuspensionType] = {t.name: t for t in (
    DoubleWishbone(), MacPherson(), FiveLink(), SemiTrailingArm(), TrailingArm(), TwistBeam())}
if list(TYPES) != list(LAYOUTS):      # a layout without kinematics, or the reverse
    raise ImportError(f"suspension types {list(TYPES)} do not match the layouts "
                      f"{list(LAYOUTS)}")


def suspension_type(name: str) -> SuspensionType:
    """The registered type called ``name`` (``KeyError`` naming it otherwise)."""
    try:
        return TYPES[name]
    except KeyError:
        raise KeyError(f"no suspension type {name!r} (known: {', '.join(TYPES)})") from None


__all__ = ["TYPES", "SuspensionType", "suspension_type"]
