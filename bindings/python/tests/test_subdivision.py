"""Curve subdivision schemes: counts, interpolation, the B-spline limits of Chaikin and
Lane–Riesenfeld, mask equivalences, and bad input."""

import numpy as np
import pytest

import knotwork

POLY = np.array([[0, 0], [1, 2], [3, 2.5], [4, 0], [6, 1], [7, 3]], dtype=float)


@pytest.mark.parametrize("closed", [False, True])
def test_chaikin_counts_and_mask(closed):
    q = knotwork.chaikin(POLY, 2, closed=closed)
    n = len(POLY)
    expected = (2 * (2 * n - 2) - 2) if not closed else 4 * n
    assert q.shape == (expected, 2)
    m = knotwork.subdivide(POLY, [0.25, 0.75, 0.75, 0.25], 2, closed=closed)
    assert np.allclose(q, m, atol=1e-14, rtol=0)


@pytest.mark.parametrize("degree", [1, 2, 3, 4])
@pytest.mark.parametrize("closed", [False, True])
def test_lane_riesenfeld_converges_to_its_b_spline(degree, closed):
    limit = knotwork.lane_riesenfeld_limit(POLY, degree, closed=closed)
    levels = 3
    q = knotwork.lane_riesenfeld(POLY, degree, levels, closed=closed)
    if closed:
        q = np.vstack([q, q[:degree]])
    h = 0.5**levels
    knots = degree * (1 - h) + h * np.arange(len(q) + degree + 1)
    refined = knotwork.NurbsCurve(degree, knots, q)
    assert refined.domain == limit.domain
    ts = np.linspace(*limit.domain, 300)
    assert np.max(np.abs(refined.evaluate(ts) - limit.evaluate(ts))) <= 1e-12


def test_four_point_interpolates_and_reproduces_cubics():
    q = knotwork.four_point(POLY, 1, closed=True)
    assert np.array_equal(q[::2], POLY)
    x = np.arange(8.0)
    f = lambda t: 0.5 * t**3 - 2 * t**2 + t - 3  # noqa: E731
    r = knotwork.four_point(f(x), 1, w=1 / 16)
    assert r.shape == (15, 1)
    # Interior edges (not the two end edges, whose outer neighbours are extrapolated).
    assert np.max(np.abs(r[3:12:2, 0] - f(x[1:6] + 0.5))) <= 1e-12


def test_bad_subdivision_input():
    with pytest.raises(knotwork.InvalidArgumentError, match="sum to 1"):
        knotwork.subdivide(POLY, [0.5, 0.5], 1)
    with pytest.raises(knotwork.TooManyLevelsError, match="31 levels"):
        knotwork.chaikin(POLY, 31)
    with pytest.raises(knotwork.SizeOverflowError):
        knotwork.chaikin(POLY, 25)
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.lane_riesenfeld(POLY[:2], 3, 1)
    with pytest.raises(knotwork.NonFiniteError):
        knotwork.chaikin([[0.0, np.nan], [1.0, 1.0]], 1)
    with pytest.raises(knotwork.InvalidDimensionError):
        knotwork.chaikin(np.zeros((4, 5)), 1)
    with pytest.raises(ValueError):
        knotwork.chaikin(np.zeros((2, 2, 2)), 1)
