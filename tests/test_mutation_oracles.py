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
