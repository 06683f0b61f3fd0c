"""ISO 8608 roads and ISO 2631-1 weightings against independent references:
standards.md's class table, the closed-form band integral, the ISO 8041 filter
definition evaluated directly here, ISO 2631-1 Table 3 values, seed 000's H_2631."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import quad

from suspopt.dynamics import comfort, road
from suspopt.errors import InputError


def test_iso8608_class_means_and_angular_table():
    """standards.md: G_d(n0) = 16, 64, … 262144 ×1e-6 m³ (geometric means) and, in the Ω
    domain, G_d(Ω0) = 1, 4, … 16384 ×1e-6 m³."""
    n_table = [16, 64, 256, 1024, 4096, 16384, 65536, 262144]
    om_table = [1, 4, 16, 64, 256, 1024, 4096, 16384]
    for cls, gn, go in zip("ABCDEFGH", n_table, om_table):
        assert road.road_class_gd_n0(cls) == pytest.approx(gn * 1e-6, rel=1e-12)
        # the Ω table is rounded: 2π·0.01 = 0.0628 ≈ 1/16
        assert road.gd_omega0_from_gd_n0(road.road_class_gd_n0(cls)) == pytest.approx(
            go * 1e-6, rel=0.006)
    assert road.class_bounds_gd_n0("C") == pytest.approx((128e-6, 512e-6))
    assert road.class_bounds_gd_n0("A")[0] == 0.0 and math.isinf(road.class_bounds_gd_n0("H")[1])
    # seed 001's c_r = 1.024e-5 is class D's G_d(n0)·n0²
    assert road.road_class_gd_n0("D") * 0.1 ** 2 == pytest.approx(1.024e-5)


def test_band_variance_in_all_three_domains():
    """σ² over [n1, n2] = G_d(n0) n0² (1/n1 − 1/n2) (standards.md), reached by
    integrating the spatial PSD in n, the angular PSD in Ω and the temporal PSD in f at
    a speed."""
    gd = road.road_class_gd_n0("C")
    n1, n2 = 0.02, 2.0
    closed = gd * 0.01 * (1 / n1 - 1 / n2)
    assert road.band_variance_closed_form(gd, n1, n2) == pytest.approx(closed, rel=1e-14)
    assert quad(lambda n: road.psd_spatial(n, gd), n1, n2, limit=200)[0] == pytest.approx(
        closed, rel=1e-9)
    g_om = road.gd_omega0_from_gd_n0(gd)
    assert quad(lambda om: road.psd_angular(om, g_om), 2 * math.pi * n1, 2 * math.pi * n2,
                limit=200)[0] == pytest.approx(closed, rel=1e-9)
    V = 22.0
    assert quad(lambda f: road.psd_temporal(f, V, gd), n1 * V, n2 * V,
                limit=200)[0] == pytest.approx(closed, rel=1e-9)


def test_seed001_psd_is_the_temporal_psd_in_hz():
    """Seed 001 Eq. 16: S = c_r V^(n−1) ω^(−n), c_r = 1.024e-5 (class D), n = 2, at
    90 km/h; with ω read in Hz it is G(f) = G_d(f/V)/V, and its integral in Hz over the
    temporal band is the spatial band variance."""
    V = 90 / 3.6
    f = np.array([0.5, 1.4, 6.0, 20.0])
    np.testing.assert_allclose(road.psd_temporal(f, V, road.road_class_gd_n0("D")),
                               1.024e-5 * V / f ** 2, rtol=1e-12)
    var = quad(lambda x: 1.024e-5 * V / x ** 2, 0.05 * V, 2.0 * V)[0]
    assert var == pytest.approx(road.band_variance_closed_form(1024e-6, 0.05, 2.0), rel=1e-9)


def test_random_road_variance_matches_closed_form():
    """A seeded realisation's mean-square height over 20 km against the closed-form band
    integral (its components resolve the spectrum to 1/200 decade, and its low
    frequencies have a few dozen periods in 20 km: 3 %)."""
    gd = road.road_class_gd_n0("B")
    band = (0.05, 2.83)
    rr = road.RandomRoad.iso8608(gd, seed=3, band=band)
    closed = gd * 0.01 * (1 / band[0] - 1 / band[1])
    assert rr.variance() == pytest.approx(closed, rel=0.01)
    x = np.arange(0.0, 20000.0, 0.3771)     # no sample step commensurate with a component
    z = rr(x)
    assert np.mean(z ** 2) == pytest.approx(closed, rel=0.03)
    assert abs(np.mean(z)) < 0.05 * math.sqrt(closed)
    # seeded: the same seed gives the same road, another seed another road
    assert np.array_equal(road.RandomRoad.iso8608(gd, seed=3, band=band)(x[:100]), z[:100])
    assert not np.allclose(road.RandomRoad.iso8608(gd, seed=4, band=band)(x[:100]), z[:100])


def test_speed_bump_shapes():
    """Seed 003's default 1.20 m × 70 mm; areas of the shapes by their closed forms
    (half sine 2hL/π, haversine hL/2, circular segment R²(θ − sin θ)/2)."""
    x = np.linspace(-1.0, 4.0, 200001)
    dx = x[1] - x[0]
    L, h = 1.20, 0.070
    R = (L ** 2 / 4 + h ** 2) / (2 * h)
    theta = 2 * math.asin(L / (2 * R))
    areas = {"half_sine": 2 * h * L / math.pi, "haversine": h * L / 2,
             "circular_arc": R ** 2 * (theta - math.sin(theta)) / 2}
    for shape, area in areas.items():
        b = road.SpeedBump(shape=shape, start_m=1.0)
        z = b(x)
        assert z.max() == pytest.approx(h, rel=1e-6)
        assert x[np.argmax(z)] == pytest.approx(1.0 + L / 2, abs=1e-3)
        assert np.all(z[(x < 1.0) | (x > 2.2)] == 0.0)
        assert np.sum(z) * dx == pytest.approx(area, rel=1e-6)
    # crossing time at 30 km/h (seed 003 digest: 0.144 s)
    assert road.SpeedBump().length_m / (30 / 3.6) == pytest.approx(0.144, abs=1e-3)


def test_bad_road_inputs_are_refused():
    with pytest.raises(InputError, match="road class"):
        road.road_class_gd_n0("Z")
    with pytest.raises(InputError, match="shape"):
        road.SpeedBump(shape="square")
    with pytest.raises(InputError, match="higher"):
        road.SpeedBump(shape="circular_arc", length_m=0.1, height_m=0.07)
    with pytest.raises(InputError, match="band"):
        road.RandomRoad.iso8608(1e-4, seed=1, band=(2.0, 1.0))


# -- ISO 2631-1 weightings -------------------------------------------------------------

def _iso8041_reference(f, f1, f2, f3, f4, q4, f5, q5, f6, q6):
    """|H(i2πf)| straight from the filter definition in standards.md (ISO 8041):
    Butterworth high/low-pass, a-v transition, upward step; None = absent factor."""
    s = 2j * np.pi * np.asarray(f, dtype=float)
    w = lambda x: 2 * np.pi * x
    w1, w2 = w(f1), w(f2)
    H = (s ** 2 / (s ** 2 + w1 * math.sqrt(2) * s + w1 ** 2)
         * w2 ** 2 / (s ** 2 + w2 * math.sqrt(2) * s + w2 ** 2))
    if f4 is not None:
        num = 1 if f3 is None else 1 + s / w(f3)
        H = H * num / (1 + s / (q4 * w(f4)) + s ** 2 / w(f4) ** 2)
    if f5 is not None:
        H = H * ((1 + s / (q5 * w(f5)) + s ** 2 / w(f5) ** 2)
                 / (1 + s / (q6 * w(f6)) + s ** 2 / w(f6) ** 2) * (w(f5) / w(f6)) ** 2)
    return np.abs(H)


REFERENCE_PARAMETERS = {      # standards.md's table, typed in again here
    "Wk": (0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": (0.4, 100, 2, 2, 0.63, None, None, None, None),
    "Wc": (0.4, 100, 8, 8, 0.63, None, None, None, None),
    "We": (0.4, 100, 1, 1, 0.63, None, None, None, None),
    "Wj": (0.4, 100, None, None, None, 3.75, 0.91, 5.32, 0.91),
    "Wf": (0.08, 0.63, None, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80),
}


@pytest.mark.parametrize("name", sorted(REFERENCE_PARAMETERS))
def test_weighting_magnitudes_against_the_filter_definition(name):
    f = np.geomspace(0.02, 400.0, 61)
    ref = _iso8041_reference(f, *REFERENCE_PARAMETERS[name])
    np.testing.assert_allclose(comfort.weighting_gain(f, name), ref, rtol=1e-10)
    # the state-space realisation used in time-domain runs has the same response
    A, B, C, D = comfort.state_space(name)
    h = np.array([(C @ np.linalg.solve(2j * np.pi * fi * np.eye(len(A)) - A, B) + D)[0, 0]
                  for fi in f])
    np.testing.assert_allclose(np.abs(h), ref, rtol=1e-7)


def test_wk_wd_against_iso2631_table_values():
    """ISO 2631-1:1997 Table 3 weighting factors (×1000; quoted from the standard's
    table as reproduced in secondary sources, not in standards.md): Wk 0.482 at 1 Hz,
    0.967 at 4 Hz, 1.036 at 8 Hz, 0.768 at 16 Hz, 0.132 at 80 Hz; Wd 1.011 at 1 Hz,
    0.512 at 4 Hz, 0.125 at 16 Hz."""
    wk = comfort.weighting_gain(np.array([1.0, 4.0, 8.0, 16.0, 80.0]), "Wk")
    np.testing.assert_allclose(wk, [0.482, 0.967, 1.036, 0.768, 0.132], rtol=0.005)
    wd = comfort.weighting_gain(np.array([1.0, 4.0, 16.0]), "Wd")
    np.testing.assert_allclose(wd, [1.011, 0.512, 0.125], rtol=0.005)


def test_h2631_genta_is_seed000_polynomial():
    f = np.array([0.5, 2.0, 5.0, 10.0, 30.0])
    s = 2j * np.pi * f
    ref = np.abs(np.polyval([80.03, 989, 0.02108], s) / np.polyval([1, 78.92, 2412, 5614], s))
    np.testing.assert_allclose(comfort.weighting_gain(f, "H2631_genta"), ref, rtol=1e-12)


def test_time_domain_weighting_of_a_sine():
    """A sine of amplitude A at f has weighted RMS |W(f)|·A/√2 once the filter's
    transient has gone, over a whole number of periods (reference: the filter
    definition)."""
    dt = 5e-4
    t = np.arange(0.0, 12.0, dt)
    for name, f in (("Wk", 5.0), ("Wd", 1.5), ("Wk", 0.5)):
        aw = comfort.weighted_rms(2.0 * np.sin(2 * np.pi * f * t), dt, name, skip_s=6.0)
        ref = _iso8041_reference([f], *REFERENCE_PARAMETERS[name])[0] * 2.0 / math.sqrt(2)
        assert aw == pytest.approx(ref, rel=2e-3)


def test_spectral_weighted_rms_of_a_narrow_band():
    """A PSD concentrated at f0 (a narrow rectangle of power P) weighs to |W(f0)|·√P."""
    f = np.linspace(5.9, 6.1, 401)
    psd = np.full_like(f, 1.0 / 0.2)                  # unit power
    aw = comfort.weighted_rms_spectral(psd, f, "Wk")
    assert aw == pytest.approx(_iso8041_reference([6.0], *REFERENCE_PARAMETERS["Wk"])[0],
                               rel=1e-3)
    assert comfort.weighted_rms_spectral(psd, f, None) == pytest.approx(1.0, rel=1e-12)


def test_weighting_is_differentiable():
    """|W|² as a CasADi expression of the frequency: exact derivative vs differences."""
    fs = ca.SX.sym("f")
    g = ca.Function("g", [fs], [comfort.weighting_gain_squared(fs, "Wk")])
    dg = ca.Function("dg", [fs], [ca.jacobian(comfort.weighting_gain_squared(fs, "Wk"), fs)])
    for f0 in (0.7, 3.0, 9.0):
        fd = (float(g(f0 + 1e-5)) - float(g(f0 - 1e-5))) / 2e-5
        assert float(dg(f0)) == pytest.approx(fd, rel=1e-6)


def test_comfort_scale_and_total_value():
    """ISO 2631-1 Annex C (standards.md) ranges, overlapping; the total value with the
    seated axis factors 1.4, 1.4, 1."""
    assert comfort.comfort_labels(0.2) == ["not uncomfortable"]
    assert comfort.comfort_labels(0.55) == ["a little uncomfortable", "fairly uncomfortable"]
    assert comfort.comfort_labels(0.9) == ["fairly uncomfortable", "uncomfortable"]
    assert comfort.comfort_labels(3.0) == ["extremely uncomfortable"]
    assert comfort.comfort_label(2.2) == "very uncomfortable / extremely uncomfortable"
    assert comfort.vibration_total_value(0.1, 0.2, 0.3) == pytest.approx(
        math.sqrt(0.14 ** 2 + 0.28 ** 2 + 0.3 ** 2))
    with pytest.raises(InputError):
        comfort.comfort_labels(-1.0)
    with pytest.raises(InputError, match="weighting"):
        comfort.weighting_gain(1.0, "Wz")
