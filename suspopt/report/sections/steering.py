"""The steering section: Ackermann, turning circle and steering ratio over rack travel
of a steered axle, baseline and optimised, and their values at full lock (the rack
sweep of ``report_data.json``: :class:`~suspopt.kinematics.axle.Axle`'s two wheels)."""

from __future__ import annotations

from functools import partial

from .. import figures_steering as F
from ..document import Figure, Section, Table
from ..style import fmt, signed

#: the full-lock table's rows: key, label, unit
ROWS = (("inner_deg", "inner road-wheel angle", "deg"),
        ("outer_deg", "outer road-wheel angle", "deg"),
        ("ackermann_pct", "Ackermann (ideal outer angle for the actual inner)", "%"),
        ("ackermann_ideal_inner_pct", "Ackermann (ideal inner angle for the actual "
         "outer)", "%"),
        ("turning_circle_m", "turning-circle diameter (outer front wheel)", "m"),
        ("ratio_inner", "steering ratio, inner wheel", "-"),
        ("ratio_outer", "steering ratio, outer wheel", "-"))


def steering(data) -> Section | None:
    racks = {a: x.sweeps["rack"] for a, x in data.axles.items() if "rack" in x.sweeps}
    if not racks:
        return None
    s = Section("steering", "Steering")
    s.blocks.append(
        "Over rack travel at the design ride height, both wheels of the axle (the right "
        "corner is the left's mirror image). Ackermann: with d_i the inner and d_o the "
        "outer road-wheel angle, pure Ackermann is cot d_o − cot d_i = t/L (t the track, "
        "L the wheelbase); 100 % is pure Ackermann, 0 % parallel steer (docs/"
        "conventions.md; the road-wheel angles include the static toe). Turning circle: 2 L / sin d_o, the outer front wheel's path. "
        "Steering ratio: d(steering-wheel angle)/d(road-wheel angle), from the rack "
        "travel per steering-wheel turn.")
    for axle, rack in racks.items():
        lock = F.full_lock(rack)
        if lock is not None and {"baseline", "optimised"} <= set(lock):
            b, o = lock["baseline"], lock["optimised"]
            rows = [[label, fmt(b[k]), fmt(o[k]),
                     signed(None if b[k] is None or o[k] is None else o[k] - b[k]), unit]
                    for k, label, unit in ROWS if (b[k], o[k]) != (None, None)]
            s.blocks.append(Table(
                f"{axle} axle at full lock, a left turn at {fmt(o['rack_mm'])} mm of rack "
                "travel (the end of the drawn sweep: the corner file gives no rack stop): "
                "baseline, optimised, change", ["quantity", "baseline", "optimised",
                                                "change", "unit"], rows,
                [False, True, True, True, False]))
        ratio = any("steering_ratio" in c for c in rack.values())
        s.blocks.append(Figure(
            f"steering_{axle}", f"{axle} axle over rack travel: Ackermann percentage, "
            "turning-circle diameter" + (" and the left wheel's steering ratio (the right "
                                         "wheel's is its mirror image)" if ratio else
                                         "; no steering ratio: the study gives no rack "
                                         "travel per steering-wheel turn (c_factor_mm_per_"
                                         "rev)") + "; baseline grey dashed, optimised blue. Ackermann's axis spans its "
            f"values beyond {100 * F.ACKERMANN_FROM:g} % of the rack travel: toward the "
            "straight-ahead it is a ratio of small angle differences that static toe "
            "dominates.",
            partial(F.steering, rack)))
    return s
