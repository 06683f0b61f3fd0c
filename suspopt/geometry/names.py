"""Hardpoint names: the plausibility limits every layout's points are checked against,
and the Adams/Car-style aliases. Each type's own point lists are its
:class:`~.layouts.PointLayout`'s."""

# Points rigid with the knuckle (a layout's ``knuckle``) lie within a plausible upright
# size of the wheel centre.
UPRIGHT_REACH_MM = 500.0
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
