"""Mask analysis and midpoint refinement: known spectra and masks of the B-spline and
4-point schemes, negative verdicts, knot refinement equivalence, and bad input."""

from math import comb

import numpy as np
import pytest

import knotwork

CUBIC = np.array([1, 4, 6, 4, 1]) / 8.0


def four_point(w):
    return [-w, 0, 0.5 + w, 1, 0.5 + w, 0, -w]


def test_cubic_bspline():
    # Uniform cubic B-spline at a knot: (P_-1 + 4 P_0 + P_1) / 6, derivative (P_1 - P_-1) / 2.
    a = knotwork.analyze_mask(CUBIC)
    assert np.allclose(a.eigenvalues, [1, 0.5, 0.25], atol=1e-12, rtol=0)
    assert a.smoothness == 2 and a.necessary_smoothness == 2 and a.converges and a.primal
    assert np.allclose(a.neighbourhood, [-1, 0, 1], atol=0, rtol=0)
    assert np.allclose(a.limit_mask, np.array([1, 4, 1]) / 6, atol=1e-14, rtol=0)
    assert np.allclose(a.tangent_mask, [-0.5, 0, 0.5], atol=1e-13, rtol=0)


def test_chaikin_edge_midpoint():
    a = knotwork.analyze_mask([0.25, 0.75, 0.75, 0.25])
    assert not a.primal and a.smoothness == 1
    assert np.allclose(a.limit_mask, [0.5, 0.5], atol=1e-15, rtol=0)
    assert np.allclose(a.tangent_mask, [-1, 1], atol=1e-13, rtol=0)


@pytest.mark.parametrize("degree", range(1, 8))
def test_lane_riesenfeld_is_c_d_minus_1(degree):
    mask = np.array([comb(degree + 1, k) for k in range(degree + 2)]) / 2.0**degree
    a = knotwork.analyze_mask(mask)
    assert a.smoothness == degree - 1


def test_four_point():
    # Cubic precision: eigenvalues 1, 1/2, 1/4, 1/4 (double, ~sqrt(eps)), 1/8; interpolating.
    a = knotwork.analyze_mask(four_point(1 / 16))
    assert np.allclose(a.eigenvalues[[0, 1, 4]], [1, 0.5, 0.125], atol=1e-12, rtol=0)
    assert np.allclose(a.eigenvalues[2:4], [0.25, 0.25], atol=1e-7, rtol=0)
    assert a.smoothness == 1 and a.necessary_smoothness == 1
    assert np.allclose(a.limit_mask, [0, 0, 1, 0, 0], atol=1e-14, rtol=0)


def test_divergent_and_non_affine():
    a = knotwork.analyze_mask(four_point(1.0))
    assert not a.converges and a.smoothness is None and a.limit_mask is None
    assert abs(a.eigenvalues[0] - 2.0) <= 1e-12
    b = knotwork.analyze_mask([0.5, 1, 0.5, 0.1])
    assert not b.affine_invariant and not b.converges and b.necessary_smoothness is None


def test_bad_masks():
    with pytest.raises(knotwork.InvalidArgumentError, match="length"):
        knotwork.analyze_mask([])
    with pytest.raises(knotwork.InvalidArgumentError, match="zero"):
        knotwork.analyze_mask([0, 0])
    with pytest.raises(knotwork.InvalidArgumentError, match="finite"):
        knotwork.analyze_mask([0.5, np.nan])
    with pytest.raises(knotwork.InvalidArgumentError, match="64"):
        knotwork.analyze_mask(np.full(65, 1 / 32.5))
    with pytest.raises(ValueError, match="1-D"):
        knotwork.analyze_mask([[0.5, 1, 0.5]])


def test_refine_midpoints_equals_refine():
    s = np.sqrt(0.5)
    c = knotwork.NurbsCurve(
        2,
        [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1],
        [[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]],
        weights=[1, s, 1, s, 1, s, 1, s, 1],
    )
    r = c.refine_midpoints(2)

    def mids(k):
        return [0.5 * (a + b) for a, b in zip(k[:-1], k[1:]) if a < b]

    want = c.refine(mids(np.unique(c.knots)))
    want = want.refine(mids(np.unique(want.knots)))
    assert np.array_equal(r.knots, want.knots)
    assert np.allclose(r.points, want.points, atol=1e-14, rtol=0)
    assert np.allclose(r.weights, want.weights, atol=1e-14, rtol=0)
    ts = np.linspace(0, 1, 101)
    assert np.allclose(r.evaluate(ts), c.evaluate(ts), atol=1e-14, rtol=0)
    assert c.refine_midpoints(0).knots.shape == c.knots.shape


def test_refine_midpoints_bad_input():
    c = knotwork.NurbsCurve(1, [0, 0, 1, 1], [[0.0], [1.0]])
    with pytest.raises(knotwork.TooManyLevelsError, match="31"):
        c.refine_midpoints(31)
    with pytest.raises(knotwork.SizeOverflowError):
        c.refine_midpoints(30)
    with pytest.raises(ValueError, match="non-negative"):
        c.refine_midpoints(-1)
