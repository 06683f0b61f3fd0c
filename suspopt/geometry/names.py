"""Hardpoint names: the suspopt set per suspension type, and the Adams/Car-style aliases."""

from . import layouts as _L

# Per type, from the layouts (:mod:`.layouts`, the one place the point lists live).
COMMON = _L.COMMON
REQUIRED = {n: lay.required for n, lay in _L.LAYOUTS.items()}
OPTIONAL = {n: lay.optional for n, lay in _L.LAYOUTS.items()}
# Points rigidly attached to the knuckle (upright), per type: they must lie within a
# plausible upright size of the wheel centre.
KNUCKLE = {n: lay.knuckle for n, lay in _L.LAYOUTS.items()}
UPRIGHT_REACH_MM = 500.0
# Pairs of points that define an axis or a link: they must not coincide.
DISTINCT_PAIRS = {n: lay.distinct for n, lay in _L.LAYOUTS.items()}
COINCIDENT_MM = _L.COINCIDENT_MM
MIN_SPAN_MM = 50.0        # a corner smaller than this was written in metres

# Adams/Car template names (without the hpl_/hpr_ side prefix) -> suspopt names.
# One Adams point may feed two suspopt points (the top mount is the strut pivot and,
# unless a separate upper seat is given, the spring's upper end).
ADAMS = {
    "lca_front": ("lca_front",),
    "lca_rear": ("lca_rear",),
    "lca_outer": ("lca_outer",),
    "uca_front": ("uca_front",),
    "uca_rear": ("uca_rear",),
    "uca_outer": ("uca_outer",),
    "tierod_inner": ("tierod_inner",),
    "tierod_outer": ("tierod_outer",),
    "wheel_center": ("wheel_center",),
    "spindle_align": ("spindle",),
    "top_mount": ("strut_top", "spring_upper"),
    "strut_lwr_mount": ("strut_lower",),
    "spring_lwr_seat": ("spring_lower",),
    "spring_upr_seat": ("spring_upper",),
    "lower_spring_seat": ("spring_lower",),
    "upper_spring_seat": ("spring_upper",),
    "damper_upper": ("damper_upper",),
    "damper_lower": ("damper_lower",),
    "spring_upper": ("spring_upper",),
    "spring_lower": ("spring_lower",),
    "droplink_to_arb": ("arb_link_upper",),
    "droplink_to_lca": ("arb_link_lower",),
}
