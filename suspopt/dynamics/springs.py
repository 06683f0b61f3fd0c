"""Springs and vertical rates of one corner (seed 001, Eqs. 7-10; docs/conventions.md, motion ratio and wheel rate).

Every function takes floats or CasADi symbols alike, so the same expression serves the
NLP and the numeric evaluation. Rates are in N/mm, masses in kg, lengths in mm.
"""

from __future__ import annotations

import math

G = 9.80665                     # m/s^2, standard gravity (ISO 80000-3)


def spring_force_N(corner_mass_kg, motion_ratio):
    """Static spring force carrying ``corner_mass_kg`` of sprung weight through the
    spring's motion ratio (dL_spring/dz, virtual work): W / MR, N. Seed 001's preload PL."""
    return corner_mass_kg * G / motion_ratio


def wheel_rate(spring_rate_N_per_mm, motion_ratio, spring_force_N=0.0,
               mr_gradient_per_mm=0.0, bushing_rate_N_per_mm=0.0):
    """Wheel rate k_w = (k_s + k_bush)·MR² + F_s·dMR/dz, N/mm (seed 001 Eq. 10 solved
    for K_wheel). The F·dMR/dz term is the spring force's own stiffening as the lever
    changes with travel: d(F·MR)/dz with F = F_s - k_s·MR·z."""
    return (spring_rate_N_per_mm + bushing_rate_N_per_mm) * motion_ratio ** 2 \
        + spring_force_N * mr_gradient_per_mm


def spring_rate_for_wheel_rate(wheel_rate_N_per_mm, motion_ratio, spring_force_N=0.0,
                               mr_gradient_per_mm=0.0, bushing_rate_N_per_mm=0.0):
    """Seed 001 Eq. 10: K_spring = (K_wheel - dMR/dz·PL)/MR² - K_bush, N/mm."""
    return (wheel_rate_N_per_mm - mr_gradient_per_mm * spring_force_N) / motion_ratio ** 2 \
        - bushing_rate_N_per_mm


def series_rate(rate_a, rate_b):
    """Two springs in series (seed 001 Eq. 8: the ride rate from wheel and tyre rates)."""
    return rate_a * rate_b / (rate_a + rate_b)


def wheel_rate_for_ride_rate(ride_rate_N_per_mm, tyre_rate_N_per_mm):
    """The wheel rate that gives ``ride_rate`` in series with the tyre, N/mm."""
    return ride_rate_N_per_mm * tyre_rate_N_per_mm / (tyre_rate_N_per_mm - ride_rate_N_per_mm)


def natural_frequency_hz(rate_N_per_mm, mass_kg):
    """sqrt(k/m)/2π for a rate in N/mm and a mass in kg, Hz."""
    return (1000.0 * rate_N_per_mm / mass_kg) ** 0.5 / (2 * math.pi)


def rate_for_frequency(frequency_hz, mass_kg):
    """The rate (N/mm) that gives ``frequency_hz`` with ``mass_kg``: m·(2πf)²."""
    return mass_kg * (2 * math.pi * frequency_hz) ** 2 / 1000.0


def static_deflection_mm(mass_kg, rate_N_per_mm):
    """Deflection of a rate under a weight, mm (seed 001 Eq. 7 with Δm)."""
    return mass_kg * G / rate_N_per_mm


def damping_ratio(damping_N_s_per_m, rate_N_per_mm, mass_kg):
    """c / (2·sqrt(k·m)), with the rate in N/mm."""
    return damping_N_s_per_m / (2 * (1000.0 * rate_N_per_mm * mass_kg) ** 0.5)
