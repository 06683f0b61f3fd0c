"""Brake balance of a two-axle vehicle in a straight stop (seed 000 "Ideal braking",
seed 001 Eqs. 27-28).

Quasi-static, rigid vehicle: the normal loads follow the deceleration at once (load
transfer m·j·g·h/L), the braking force of an axle is its share of the total, and an axle
locks when its braking force reaches μ times its normal load. Every function takes CasADi
symbols or floats alike, so one expression serves the NLP and the numbers.

Symbols and units (SI in the arguments unless the name says otherwise):

- ``front_fraction`` static share of the weight on the front axle (level road), so the
  CG is ``a = (1 - front_fraction)·L`` behind the front axle and ``b = front_fraction·L``
  ahead of the rear one;
- ``cg_height`` and ``wheelbase`` in m (only their ratio matters);
- ``share`` the share of the total braking *force* on the front axle (β); seed 001 prints
  the front/rear ratio β/(1-β) instead (:func:`bias_ratio`);
- decelerations ``j`` in g (positive when braking), ``mu`` the tyre-road friction;
- ``grade`` the road slope angle in rad, positive uphill (gravity then helps the brakes and
  the front axle carries less).

With the braking force F_b = m·g·(j - sin α) (tyres only; drag belongs to the stop
simulation), the normal loads are F_z1 = m·g·(b·cos α - h·sin α + h·j)/L and
F_z2 = m·g·(a·cos α + h·sin α - h·j)/L (seed 000, V̇ = -j·g). Both axles lock together at
j = μ·cos α + sin α, when the front share is the ideal one, (b + h·μ)/L whatever the grade.
"""

from __future__ import annotations

import casadi as ca

from .springs import G    # one standard gravity for every model


def axle_distances(front_fraction, wheelbase):
    """(a, b): CG to the front axle and to the rear axle, in the wheelbase's unit."""
    return (1 - front_fraction) * wheelbase, front_fraction * wheelbase


def normal_loads(mass, front_fraction, cg_height, wheelbase, decel_g, grade=0.0):
    """Front and rear axle normal loads (N) while braking at ``decel_g`` (g)."""
    a, b = axle_distances(front_fraction, wheelbase)
    w = mass * G / wheelbase
    c, s = ca.cos(grade), ca.sin(grade)
    return (w * (b * c - cg_height * s + cg_height * decel_g),
            w * (a * c + cg_height * s - cg_height * decel_g))


def ideal_decel_g(mu, grade=0.0):
    """Deceleration (g) when every wheel uses the friction μ: μ·cos α + sin α."""
    return mu * ca.cos(grade) + ca.sin(grade)


def ideal_front_share(mu, front_fraction, cg_height, wheelbase):
    """The front share with which both axles lock together on friction μ: (b + h·μ)/L
    (seed 000 "Real vs ideal braking", K_f = (b + h·μ)/(a - h·μ) as a ratio)."""
    return front_fraction + cg_height * mu / wheelbase


def ideal_forces(mass, mu, front_fraction, cg_height, wheelbase, grade=0.0):
    """Ideal braking tyre forces (N), front and rear: F_xi = μ·F_zi at j = μ·cos α +
    sin α (seed 000 "Ideal braking - tire forces")."""
    return tuple(mu * f for f in normal_loads(mass, front_fraction, cg_height, wheelbase,
                                              ideal_decel_g(mu, grade), grade))


def ideal_parabola_residual(fx_front, fx_rear, mass, front_fraction, cg_height, wheelbase,
                            grade=0.0):
    """Seed 000's ideal braking parabola, (F1 + F2)² + m·g·cos²α·(F1·a/h - F2·b/h), in the
    sign convention of braking forces as negative tyre forces (zero on the parabola).
    For braking forces given positive (as here), the residual is evaluated on -F."""
    a, b = axle_distances(front_fraction, wheelbase)
    f1, f2 = -fx_front, -fx_rear
    return (f1 + f2) ** 2 + mass * G * ca.cos(grade) ** 2 * (f1 * a - f2 * b) / cg_height


def bias_ratio(share):
    """Front/rear braking-force ratio β/(1-β) (seed 001 Table 31 prints 1.84)."""
    return share / (1 - share)


def share_from_ratio(ratio):
    """Front share β from the front/rear ratio."""
    return ratio / (1 + ratio)


def front_lock_decel_g(share, mu, front_fraction, cg_height, wheelbase, grade=0.0):
    """Deceleration (g) at which the front axle locks with a fixed share β:
    β·(j - sin α)·L = μ·(b·cos α - h·sin α + h·j). Where β·L <= μ·h the front never
    locks (its load grows faster than its braking force): +inf there."""
    a, b = axle_distances(front_fraction, wheelbase)
    c, s = ca.cos(grade), ca.sin(grade)
    den = share * wheelbase - mu * cg_height
    num = share * wheelbase * s + mu * (b * c - cg_height * s)
    return ca.if_else(den > 0, num / ca.fmax(den, 1e-12), ca.inf)


def rear_lock_decel_g(share, mu, front_fraction, cg_height, wheelbase, grade=0.0):
    """Deceleration (g) at which the rear axle locks: (1-β)·(j - sin α)·L =
    μ·(a·cos α + h·sin α - h·j); the denominator (1-β)·L + μ·h is always positive."""
    a, b = axle_distances(front_fraction, wheelbase)
    c, s = ca.cos(grade), ca.sin(grade)
    return ((1 - share) * wheelbase * s + mu * (a * c + cg_height * s)) / \
        ((1 - share) * wheelbase + mu * cg_height)


def front_lock_margin(share, mu, front_fraction, cg_height, wheelbase):
    """β - (b + h·μ)/L: >= 0 exactly when the front axle locks first (or both together)
    on friction μ, on any grade. Affine in β and μ: over a range of μ its minimum is at
    the largest μ (h > 0), so "front first for every μ in [μ_min, μ_max]" is this margin
    at μ_max, exactly and smoothly."""
    return share - ideal_front_share(mu, front_fraction, cg_height, wheelbase)


def max_decel_g(share, mu, front_fraction, cg_height, wheelbase, grade=0.0):
    """Deceleration (g) before the first axle locks: min(front lock, rear lock).

    Which lock comes first is decided by the sign of :func:`front_lock_margin` (the two
    lines cross exactly at the ideal share), so the minimum is written as a branch on it:
    the same value as ``fmin`` with a derivative from the front-lock side at the tie,
    and no infinity reaching the derivatives of the branch not taken."""
    m = front_lock_margin(share, mu, front_fraction, cg_height, wheelbase)
    jf = front_lock_decel_g(share, mu, front_fraction, cg_height, wheelbase, grade)
    jf = ca.if_else(m >= 0, jf, 0.0)                 # finite where it is not selected
    jr = rear_lock_decel_g(share, mu, front_fraction, cg_height, wheelbase, grade)
    return ca.if_else(m >= 0, jf, jr)


def locking_order(share, mu, front_fraction, cg_height, wheelbase):
    """+1 when the front axle locks first, -1 when the rear does, 0 when both together
    (numbers; for symbols use :func:`front_lock_margin`)."""
    m = float(front_lock_margin(share, mu, front_fraction, cg_height, wheelbase))
    return 0 if abs(m) < 1e-12 else (1 if m > 0 else -1)


def braking_efficiency(share, mu, front_fraction, cg_height, wheelbase, grade=0.0):
    """η = j_max / (μ·cos α + sin α): the deceleration reached before a lock over the
    ideal one (seed 000 "Real vs ideal braking", η = V̇/(μ·g) on the level)."""
    return max_decel_g(share, mu, front_fraction, cg_height, wheelbase, grade) / \
        ideal_decel_g(mu, grade)


def capsize_decel_g(front_fraction, cg_height, wheelbase, grade=0.0):
    """Deceleration (g) at which the rear wheels lift off (F_z2 = 0), braking forward:
    (a·cos α + h·sin α)/h. Seed 000's capsizing limit F_x2 = 0 when F_x1 = m·g·a/h.
    A lock comes first unless μ exceeds about a/h."""
    a, _ = axle_distances(front_fraction, wheelbase)
    return (a * ca.cos(grade) + cg_height * ca.sin(grade)) / cg_height


def capsize_forces(mass, front_fraction, cg_height, wheelbase):
    """Seed 000's capsizing limits on the level (N): front braking force m·g·a/h with no
    rear braking (braking forward), rear m·g·b/h with no front braking (in reverse)."""
    a, b = axle_distances(front_fraction, wheelbase)
    return mass * G * a / cg_height, mass * G * b / cg_height


def lock_lines(mu, mass, front_fraction, cg_height, wheelbase, fx_front):
    """The μ lock lines in the (F_x1, F_x2) plane (N, braking forces positive), level:
    front lock F_x1 = μ·(m·g·b + h·(F_x1+F_x2))/L solved for F_x2, and rear lock
    F_x2 = μ·(m·g·a - h·(F_x1+F_x2))/L solved for F_x2, at the given F_x1 (seed 000
    "Ideal braking": F_x1 = μ(m·g·b - h·F_x2)/((1 + μ·h/l)·l) in its sign convention)."""
    a, b = axle_distances(front_fraction, wheelbase)
    w = mass * G
    front = (fx_front * (wheelbase - mu * cg_height) - mu * w * b) / (mu * cg_height)
    rear = mu * (w * a - cg_height * fx_front) / (wheelbase + mu * cg_height)
    return front, rear
