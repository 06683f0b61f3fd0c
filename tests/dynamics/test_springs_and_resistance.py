"""Tests added for the survivors of a mutation run (mutmut 3 over brake_balance,
brake_sizing, braking_distance, tyre_longitudinal and springs with their fast tests):
each a hand formula for a case no other test reached."""

import pytest

from suspopt.dynamics import springs


@pytest.mark.parametrize("kw", [{}, {"spring_force_N": 2000.0},
                                {"mr_gradient_per_mm": 1e-3}])
def test_seed001_eq10_terms_left_out(kw):
    """Seed 001 Eq. 10, k_w = (k_s + k_bush)·MR² + F·dMR/dz: what is not given is zero
    (no bushing; the preload term needs both the force and the gradient), so 30 N/mm at
    MR 0.6 is 10.8 N/mm at the wheel and back."""
    assert springs.wheel_rate(30.0, 0.6, **kw) == pytest.approx(30.0 * 0.36)
    assert springs.spring_rate_for_wheel_rate(10.8, 0.6, **kw) == pytest.approx(30.0)
    # and with every term (Table 18 rear: 22.79 N/mm, the digest's recomputation)
    assert springs.spring_rate_for_wheel_rate(18.57, 0.639, 2122.0, 6.5e-4, 19.31) == \
        pytest.approx((18.57 - 6.5e-4 * 2122.0) / 0.639 ** 2 - 19.31)


def test_ride_rate_inverse_and_damping_ratio():
    """Seed 001 Table 18: the wheel rate 18.57 N/mm in series with a 200 N/mm tyre is the
    ride rate 16.99, and back; a damping ratio c/(2·sqrt(k·m)) by hand (Table 21's
    820 N s/m on 13.46 N/mm and 157 kg: 0.282)."""
    assert springs.wheel_rate_for_ride_rate(springs.series_rate(18.57, 200.0), 200.0) == \
        pytest.approx(18.57)
    assert springs.wheel_rate_for_ride_rate(16.99, 200.0) == pytest.approx(
        16.99 * 200.0 / (200.0 - 16.99))
    assert springs.damping_ratio(820.0, 13.46, 157.0) == pytest.approx(
        820.0 / (2 * (13460.0 * 157.0) ** 0.5))
    assert springs.damping_ratio(820.0, 13.46, 157.0) == pytest.approx(0.2820, abs=1e-4)


def test_resistance_deceleration_by_hand():
    """½·ρ·CxS·V²/m + f·g·cos α + g·sin α at 25 m/s, 1000 kg, 0.7 m², ρ 1.2, f 0.01, 5 %
    (and only the drag term by default)."""
    import math

    from suspopt.dynamics import braking_distance as bd

    g, al = 9.80665, math.atan(0.05)
    assert float(bd.resistance_decel(25.0, 1000.0, 0.7, 1.2, 0.01, al)) == pytest.approx(
        0.5 * 1.2 * 0.7 * 625.0 / 1000.0 + 0.01 * g * math.cos(al) + g * math.sin(al))
    assert float(bd.resistance_decel(25.0, 1000.0)) == 0.0
    assert float(bd.resistance_decel(25.0, 1000.0, 0.7)) == pytest.approx(0.2625)
