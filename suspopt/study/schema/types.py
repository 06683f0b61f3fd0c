"""Shared pieces of the study-file tables: pairs, triples, names and limits."""

from __future__ import annotations

import re
from typing import Annotated

from pydantic import Field

MAX_ALTERNATIVES = 1000         # [[choose]]: the product of the values' counts
MAX_TRAVEL_MM = 500.0            # the widest wheel travel a target may ask for, ±mm

IMPLICIT_STATE = "design"         # the load state of a study that declares none

#: a load state's name (quantities name it after an @)
STATE_NAME = re.compile(r"[A-Za-z0-9_\-]{1,100}")

Pair = Annotated[list[float], Field(min_length=2, max_length=2)]
Triple = Annotated[list[float], Field(min_length=3, max_length=3)]

#: a vehicle's plausible speed (the stop's, the comfort quantities', a bump's)
SPEED = (1.0, 500.0, "a vehicle speed (km/h)")
