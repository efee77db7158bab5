"""Bezier curves through the public API: properties that follow from the mathematics
(de Casteljau against the Bernstein sum, endpoint interpolation and derivatives, split,
blossom, elevation, reduction, exact circles, basis changes) and bad input reaching Python as
its own exception class with the C message."""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

import knotwork
from knotwork import BezierCurve

RNG = np.random.default_rng(42)
T = np.linspace(0.0, 1.0, 101)


def _bernstein(n, i, t):
    return math.comb(n, i) * t**i * (1 - t) ** (n - i)


def _random(degree, dim=3, rational=False):
    pts = RNG.uniform(-2, 2, size=(degree + 1, dim))
    w = RNG.uniform(0.2, 2.2, size=degree + 1) if rational else None
    return BezierCurve(pts, w)


def test_construction_and_accessors():
    c = _random(4, 2, rational=True)
    assert (c.degree, c.dimension, c.is_rational) == (4, 2, True)
    assert c.control_points.shape == (5, 2) and not c.control_points.flags.writeable
    assert c.weights.shape == (5,)
    p = BezierCurve([1.0, 2.0, 4.0])  # 1-D: three points of dimension 1
    assert (p.degree, p.dimension, p.weights) == (2, 1, None)
    assert BezierCurve([[1.0, 2.0]]).degree == 0
    d = copy.deepcopy(c)
    np.testing.assert_array_equal(d.control_points, c.control_points)
    e = pickle.loads(pickle.dumps(c))
    np.testing.assert_array_equal(e.evaluate(T), c.evaluate(T))
    assert "degree 4" in repr(c)


def test_evaluation_is_the_bernstein_sum():
    for n in (0, 1, 3, 7, 15, 25):
        c = _random(n)
        p = c.control_points
        expected = sum(np.outer(_bernstein(n, i, T), p[i]) for i in range(n + 1))
        np.testing.assert_allclose(c.evaluate(T), expected, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(c.evaluate(0.0), p[0])
        np.testing.assert_allclose(c(1.0), p[-1], rtol=0, atol=1e-15)
        # Batch and scalar evaluation agree bit for bit.
        np.testing.assert_array_equal(c.evaluate(T)[37], c.evaluate(T[37]))
    assert c.evaluate(np.zeros((2, 3))).shape == (2, 3, 3)


def test_end_derivatives_and_nurbs_agreement():
    for rational in (False, True):
        c = _random(5, rational=rational)
        n = c.to_nurbs()
        assert list(n.knots) == [0.0] * 6 + [1.0] * 6
        for t in (0.0, 0.3, 1.0):
            np.testing.assert_allclose(c.derivatives(t, 7), n.derivatives(t, 7), rtol=1e-11, atol=1e-11)
        b = BezierCurve.from_nurbs(n)
        np.testing.assert_allclose(b.control_points, c.control_points, rtol=0, atol=1e-15)
    c = _random(6)
    p = c.control_points
    np.testing.assert_allclose(c.derivatives(0.0, 1)[1], 6 * (p[1] - p[0]), atol=1e-13)
    np.testing.assert_allclose(c.derivatives(1.0, 1)[1], 6 * (p[6] - p[5]), atol=1e-13)


def test_split_segment_blossom():
    c = _random(6, rational=True)
    left, right = c.split(0.3)
    np.testing.assert_allclose(left.evaluate(T), c.evaluate(0.3 * T), atol=1e-13)
    np.testing.assert_allclose(right.evaluate(T), c.evaluate(0.3 + 0.7 * T), atol=1e-13)
    s = c.segment(0.2, 0.9)
    np.testing.assert_allclose(s.evaluate(T), c.evaluate(0.2 + 0.7 * T), atol=1e-13)
    p = c.control_points
    for i in range(7):
        np.testing.assert_allclose(c.blossom([0.0] * (6 - i) + [1.0] * i), p[i], atol=1e-13)
    np.testing.assert_allclose(c.blossom([0.4] * 6), c.evaluate(0.4), atol=1e-14)
    args = RNG.uniform(0, 1, 6)
    np.testing.assert_allclose(c.blossom(args[::-1]), c.blossom(args), atol=1e-13)
    assert BezierCurve([[1.0, 2.0]]).blossom([]).tolist() == [1.0, 2.0]


def test_elevate_and_reduce():
    c = _random(5, rational=True)
    e = c.elevate(3)
    assert e.degree == 8
    np.testing.assert_allclose(e.evaluate(T), c.evaluate(T), rtol=0, atol=1e-14)
    r, err = e.reduce(3)
    assert r.degree == 5 and err < 1e-13
    np.testing.assert_allclose(r.control_points, c.control_points, atol=1e-12)
    # A genuine reduction: the reported error is the sampled maximum distance, which for a
    # polynomial reduced by one is attained at both ends (the error is a multiple of the
    # Legendre polynomial, |L_n(0)| = |L_n(1)| = 1 its maximum).
    p = _random(4, 2)
    red = p.reduce()
    ts = np.arange(1025) / 1024
    d = np.linalg.norm(p.evaluate(ts) - red.curve.evaluate(ts), axis=1)
    assert red.error == d.max()
    assert red.error > 1e-3
    assert abs(d[0] - red.error) <= 1e-12 * red.error and abs(d[-1] - red.error) <= 1e-12 * red.error


def test_rational_quarter_circle():
    h = math.sqrt(0.5)
    c = BezierCurve([[1, 0], [1, 1], [0, 1]], [1, h, 1])
    for curve in (c, c.elevate(2), c.split(0.4)[0]):
        r = np.linalg.norm(curve.evaluate(T), axis=1)
        assert np.max(np.abs(r - 1)) <= 4 * np.finfo(float).eps


def test_power_and_hermite_forms():
    for n in (0, 1, 3, 8):
        c = _random(n, 2)
        a = c.to_power()
        horner = np.zeros((T.shape[0], 2))
        for coeff in a[::-1]:
            horner = horner * T[:, None] + coeff
        np.testing.assert_allclose(horner, c.evaluate(T), atol=1e-12)
        np.testing.assert_allclose(BezierCurve.from_power(a).control_points, c.control_points, atol=1e-12)
        m = knotwork.bezier_power_matrix(n)
        np.testing.assert_allclose(m.T @ c.control_points, a, atol=1e-12)
        np.testing.assert_allclose(m @ knotwork.power_bezier_matrix(n), np.eye(n + 1), atol=1e-12)
    np.testing.assert_array_equal(
        knotwork.bezier_power_matrix(3), [[1, -3, 3, -1], [0, 3, -6, 3], [0, 0, 3, -3], [0, 0, 0, 1]]
    )
    np.testing.assert_allclose(knotwork.hermite_bezier_matrix() @ knotwork.bezier_hermite_matrix(), np.eye(4), atol=1e-15)
    c = _random(3, 2)
    hd = knotwork.bezier_to_hermite(c.control_points)
    d0, d1 = c.derivatives(0.0, 1), c.derivatives(1.0, 1)
    np.testing.assert_allclose(hd, [d0[0], d1[0], d0[1], d1[1]], atol=1e-13)
    np.testing.assert_allclose(knotwork.hermite_to_bezier(hd), c.control_points, atol=1e-14)


def test_bad_input():
    with pytest.raises(knotwork.TooFewControlPointsError):
        BezierCurve(np.zeros((0, 2)))
    with pytest.raises(knotwork.InvalidDegreeError, match="26"):
        BezierCurve(np.zeros((27, 2)))
    with pytest.raises(knotwork.InvalidDimensionError, match="5"):
        BezierCurve(np.zeros((3, 5)))
    with pytest.raises(knotwork.InvalidWeightError, match="index 1"):
        BezierCurve([[0.0], [1.0]], [1.0, -1.0])
    with pytest.raises(knotwork.CountMismatchError, match="weights"):
        BezierCurve([[0.0], [1.0]], [1.0])
    with pytest.raises(knotwork.NonFiniteError):
        BezierCurve([[0.0], [math.nan]])
    with pytest.raises(ValueError, match="shape"):
        BezierCurve(np.zeros((2, 2, 2)))
    c = _random(3, rational=True)
    with pytest.raises(knotwork.ParameterOutOfDomainError, match="1.5"):
        c.evaluate(1.5)
    with pytest.raises(knotwork.ParameterOutOfDomainError, match="NaN"):
        c.evaluate([0.5, math.nan])
    with pytest.raises(knotwork.InvalidArgumentError, match="64"):
        c.derivatives(0.5, 65)
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        c.split(0.0)
    with pytest.raises(knotwork.InvalidArgumentError, match="a < b"):
        c.segment(0.5, 0.5)
    with pytest.raises(knotwork.CountMismatchError, match="blossom arguments"):
        c.blossom([0.5, 0.5])
    with pytest.raises(knotwork.InvalidDegreeError, match="26"):
        c.elevate(23)
    with pytest.raises(knotwork.InvalidDegreeError, match="degree 0"):
        c.reduce(3)
    with pytest.raises(ValueError, match="non-negative"):
        c.reduce(-1)
    with pytest.raises(ValueError, match="rational"):
        c.to_power()
    with pytest.raises(knotwork.InvalidDegreeError, match="degree 0"):
        BezierCurve([[1.0, 2.0]]).to_nurbs()
    two_spans = knotwork.NurbsCurve(1, [0, 0, 0.5, 1, 1], [[0.0], [1.0], [0.0]])
    with pytest.raises(knotwork.CountMismatchError, match="single-span"):
        BezierCurve.from_nurbs(two_spans)
    with pytest.raises(TypeError):
        BezierCurve.from_nurbs(c)
    with pytest.raises(knotwork.InvalidDegreeError, match="26"):
        knotwork.bezier_power_matrix(26)
    with pytest.raises(knotwork.InvalidDegreeError):
        knotwork.power_bezier_matrix(10**12)
    with pytest.raises(knotwork.CountMismatchError, match="Hermite"):
        knotwork.hermite_to_bezier(np.zeros((3, 2)))
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.power_to_bezier(np.zeros((0, 2)))
