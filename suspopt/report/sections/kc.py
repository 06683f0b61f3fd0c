"""The K&C section's builder (attached to its registration, :mod:`suspopt.documents.
sections`): per bushed corner, the rig's force sweeps and the linear compliance over
travel (the K&C quantities at the design position are in the K&C summary,
:mod:`.design`)."""

from __future__ import annotations

from functools import partial

from ...documents.report_data import KC, KandC
from .. import figures_kc as F
from ..document import Figure, Section


@KC.builder
def kc(results, data, k: KandC) -> Section:
    s = Section("kc", "Kinematics and compliance")
    s.blocks.append(
        "The virtual K&C rig: the body fixed, the rack held, the contact point's height "
        "held, springs, dampers and bars out; the bushings deflect. Left corner, ISO 8855: "
        "lateral force at the contact point toward the vehicle centre, braking force there "
        "rearward, traction force at the wheel centre forward, aligning moment about the "
        "vertical counter-clockwise from above; toe + in, camber + top out. The values are "
        "the verification's: the nonlinear rig on the written corner files, central "
        "differences at ±1 kN (±1 kN m); toe and camber under a load case are the static "
        "angle plus the bushings' deflection under that case's tyre and wheel-centre "
        "forces at the design position (inner and outer wheel of a turn); they are tabled "
        "with the kinematics in the K&C summary at the design position.")
    for axle, a in k.axles.items():
        s.blocks.append(Figure(
            f"kc_{axle}_tests", f"{axle} axle on the rig: toe, camber and wheel-centre "
            "displacement against each test's load, from the unloaded corner (the "
            "nonlinear equilibrium at each load; baseline grey dashed, optimised blue).",
            partial(F.kc_tests, a)))
        s.blocks.append(Figure(
            f"kc_{axle}_travel", f"{axle} axle: the K&C compliances over wheel travel (the "
            "linear compliance the optimiser uses, at each station; the rig holds the "
            "contact point at that station's height).",
            partial(F.kc_travel, a, data.units, axle)))
    return s
