"""Quasi-static corner loads of a load case: accelerations in g, steady load transfer.

A load case is a steady state of the whole vehicle: longitudinal acceleration ``ax_g``
(+ forward; braking is negative), lateral acceleration ``ay_g`` (+ toward +y, to the
left, ISO 8855: a left-hand turn) and a vertical load factor ``n`` (1 at rest; a bump
is a factor above 1 on every weight). The tyre forces of one corner follow from rigid
steady load transfer, in its minimal form (rigid: no pitch, no anti-features; the
braking quantities' stop model adds those):

* axle static load ``n M g f`` (front, ``f`` the static front share) or ``n M g (1 - f)``;
* longitudinal transfer ``-M g ax h / L`` onto the front axle (off the rear);
* lateral transfer ``lltd M g ay h / t`` from the inner to the outer corner, with the
  axle's share ``lltd`` of the total transfer (the caller's choice; the strut module
  takes the static weight share, i.e. a roll-stiffness split equal to the weight split);
* cornering force ``Fy = ay Fz1`` on every tyre, ``Fz1`` its load at ``n = 1`` (each
  tyre works at the same share of its load, so the side forces sum to ``M g ay``);
* braking force ``ax M g b / 2`` per corner (b the axle's brake share, equal left and
  right), drive force the same with the drive share, each only when its sign applies.

The unsprung mass rides with the wheel: its weight ``n m g`` and its d'Alembert force
``-m a`` act at the wheel centre. All functions take CasADi symbols or floats.
"""

from __future__ import annotations

import casadi as ca

from ..axles import AXLES, AxleName
from ..kinematics.metrics import design_values
from .springs import G
from .vehicle import axle_mass_kg


def axle_loads(ax_g, ay_g, vertical_factor, mass_kg, front_fraction, cg_height_mm,
               wheelbase_mm, track_mm, lltd, front: bool):
    """(Fz_axle, dFz_lateral) in N: the axle's vertical load with the longitudinal
    transfer, and the lateral transfer (the outer corner gains it, the inner loses it)."""
    W = mass_kg * G
    long_transfer = -W * ax_g * cg_height_mm / wheelbase_mm
    static = G * axle_mass_kg(mass_kg, front_fraction, AXLES[0 if front else 1])
    Fz = vertical_factor * static + (long_transfer if front else -long_transfer)
    return Fz, lltd * W * ay_g * cg_height_mm / track_mm


def corner_forces(ax_g, ay_g, vertical_factor, mass_kg, front_fraction, cg_height_mm,
                  wheelbase_mm, track_mm, brake_share, drive_share, unsprung_mass_kg,
                  side_sign, front: bool, brakes_inboard: bool = False):
    """Forces on one corner's wheel (N, ISO 8855 body axes): ``(F_cp, F_wc, Fz)``.

    ``F_cp`` acts at the contact point (tyre vertical and cornering force; the braking
    force with outboard brakes), ``F_wc`` at the wheel centre (drive force; braking
    force with inboard brakes; unsprung weight and inertia); ``Fz`` is the tyre load.
    ``brake_share`` and ``drive_share`` are the front axle's shares (the rear axle takes
    the rest); the lateral transfer is split by the static weight share. Lengths in mm,
    masses in kg, accelerations in g; ``side_sign`` +1 left corner, -1 right."""
    Fz_axle, dlat = axle_loads(ax_g, ay_g, vertical_factor, mass_kg, front_fraction,
                               cg_height_mm, wheelbase_mm, track_mm,
                               front_fraction if front else 1 - front_fraction, front)
    Fz = 0.5 * Fz_axle - side_sign * dlat      # ay > 0 (left turn) unloads the left side
    W = mass_kg * G
    Fz1, _ = axle_loads(ax_g, ay_g, 1.0, mass_kg, front_fraction, cg_height_mm,
                        wheelbase_mm, track_mm, 0.0, front)
    Fy = ay_g * (Fz - 0.5 * (Fz_axle - Fz1))       # the cornering force of the n = 1 load
    b = brake_share if front else 1 - brake_share
    d = drive_share if front else 1 - drive_share
    Fx = 0.5 * W * ax_g * ca.if_else(ax_g < 0, b, d)
    at_cp = ca.if_else(ax_g < 0, 0.0 if brakes_inboard else 1.0, 0.0)
    mg = unsprung_mass_kg * G
    F_cp = ca.vertcat(at_cp * Fx, Fy, Fz)
    F_wc = ca.vertcat((1 - at_cp) * Fx - mg * ax_g, -mg * ay_g, -vertical_factor * mg)
    return F_cp, F_wc, Fz


def model_corner_forces(model, p, case, mirror: bool = False):
    """:func:`corner_forces` of a kinematic model's corner with parameters ``p`` (its
    track, CG height, wheelbase and brake and drive shares) for ``case`` = (ax_g, ay_g,
    vertical_factor, mass_kg, front_fraction, unsprung_mass_kg), the lateral acceleration
    reversed when ``mirror`` (the turn the other way). Symbols or numbers."""
    P, V = model.layout.unpack(p)
    s = model.side_sign
    _, half_track = design_values(P, V["loaded_radius_mm"], s)
    o = model.options
    return corner_forces(
        case[0], -case[1] if mirror else case[1], case[2], case[3], case[4],
        V["cg_height_mm"], V["wheelbase_mm"], 2 * half_track, V["brake_front_fraction"],
        V["drive_front_fraction"], case[5], s, front=o.axle == AxleName.FRONT,
        brakes_inboard=o.brakes == "inboard")
