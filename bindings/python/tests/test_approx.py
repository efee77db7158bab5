"""Universal parameters, end tangents, least-squares approximation and arc-length
reparameterization through Python: properties checked with numpy, bad input reported."""

import numpy as np
import pytest

import knotwork

RNG = np.random.default_rng(4)
S = np.linspace(0, 1, 40)
DATA = np.stack([np.sin(3 * S) * 2, np.cos(5 * S + 1), S], axis=1) + 0.01 * RNG.standard_normal((40, 3))


def _centripetal(points):
    d = np.sqrt(np.linalg.norm(np.diff(points, axis=0), axis=1))
    return np.concatenate([[0], np.cumsum(d) / d.sum()])


def _universal(n, p):
    """Peaks of the basis functions on uniform clamped knots, by bisection on the sign of
    the derivative of the 1D curve whose only nonzero control point is the i-th."""
    knots = np.concatenate([np.zeros(p + 1), np.arange(1, n - p) / (n - p), np.ones(p + 1)])
    t = [0.0]
    for i in range(1, n - 1):
        e = np.zeros((n, 1))
        e[i] = 1
        b = knotwork.NurbsCurve(p, knots, e)
        lo, hi = knots[i], knots[i + p + 1]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if b.derivatives(mid, 1)[1, 0] > 0:
                lo = mid
            else:
                hi = mid
        t.append(0.5 * (lo + hi))
    return knots, np.array(t + [1.0])


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_universal_interpolant(degree):
    c = knotwork.interpolate(DATA[:12], degree, param="universal")
    knots, t = _universal(12, degree)
    assert np.array_equal(c.knots, knots)
    assert np.max(np.abs(c.evaluate(t) - DATA[:12])) <= 1e-12


@pytest.mark.parametrize("degree", [2, 3, 5])
def test_tangent_interpolant(degree):
    d0, d1 = np.array([1.0, -2.0, 0.5]), np.array([0.0, 3.0, 1.0])
    c = knotwork.interpolate(DATA[:10], degree, start_tangent=d0, end_tangent=d1)
    assert c.control_point_count == 12
    assert np.max(np.abs(c.evaluate(_centripetal(DATA[:10])) - DATA[:10])) <= 1e-12
    assert np.allclose(c.derivatives(0.0, 1)[1], d0, rtol=0, atol=1e-12)
    assert np.allclose(c.derivatives(1.0, 1)[1], d1, rtol=0, atol=1e-12)


def test_approximate_count_and_error():
    t = _centripetal(DATA)
    for n_ctrl in [4, 8, 15, 40]:
        c, err = knotwork.approximate(DATA, 3, n_ctrl=n_ctrl)
        assert c.control_point_count == n_ctrl and c.domain == (0.0, 1.0)
        d = np.linalg.norm(c.evaluate(t) - DATA, axis=1)
        assert abs(err - d.max()) <= 1e-14
        assert np.array_equal(c.evaluate(0.0), DATA[0]) and np.array_equal(c.evaluate(1.0), DATA[-1])
    assert err <= 1e-12


def test_approximate_tolerance():
    for tol in [0.3, 0.05, 0.02]:
        c, err = knotwork.approximate(DATA, 3, tol=tol, param="chord")
        assert err <= tol
        n = c.control_point_count
        if n > 4:
            _, worse = knotwork.approximate(DATA, 3, n_ctrl=n - 1, param="chord")
            assert worse > tol


def test_arc_length_params_on_a_circle():
    c = knotwork.circle([0, 0, 0], [0, 0, 1], 2.0)
    s = np.linspace(0, 4 * np.pi, 13)
    t = c.arc_length_params(s, tol=1e-11)
    assert t.shape == s.shape
    for si, ti in zip(s, t):
        assert abs(c.arc_length(1e-13, 0.0, ti) - si) <= 1e-11 + 1e-13
    assert isinstance(c.arc_length_params(1.0), float)
    pts = c.evaluate(t[:-1])
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert np.ptp(chords) <= 4e-11


def test_reparameterize_circle():
    c = knotwork.circle([1, 2, 0], [0, 0, 1], 1.5)
    b, err = c.reparameterize_by_arc_length(1e-6)
    assert err <= 1e-6 and b.domain[0] == 0.0
    assert abs(b.domain[1] - 3 * np.pi) <= 1e-7
    s = np.linspace(0, b.domain[1], 2001)
    r = np.linalg.norm(b.evaluate(s) - [1, 2, 0], axis=1)
    assert np.max(np.abs(r - 1.5)) <= err + 1e-7
    speed = np.linalg.norm(b.derivatives(s, 1)[:, 1], axis=1)
    assert np.max(np.abs(speed - 1)) <= 1e-3


def test_bad_input():
    with pytest.raises(ValueError, match="exactly one"):
        knotwork.approximate(DATA, 3)
    with pytest.raises(ValueError, match="exactly one"):
        knotwork.approximate(DATA, 3, n_ctrl=5, tol=0.1)
    with pytest.raises(knotwork.InvalidArgumentError, match="41 control points for 40 points"):
        knotwork.approximate(DATA, 3, n_ctrl=41)
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.approximate(DATA, 3, n_ctrl=3)
    with pytest.raises(knotwork.InvalidToleranceError):
        knotwork.approximate(DATA, 3, tol=0.0)
    with pytest.raises(knotwork.NotConvergedError, match="control points miss"):
        knotwork.approximate(DATA, 3, tol=1e-300)
    with pytest.raises(ValueError, match="param must be one of"):
        knotwork.approximate(DATA, 3, n_ctrl=5, param="bogus")
    with pytest.raises(ValueError, match="both start_tangent and end_tangent"):
        knotwork.interpolate(DATA, 3, start_tangent=[1, 0, 0])
    with pytest.raises(ValueError, match="3 coordinates"):
        knotwork.interpolate(DATA, 3, start_tangent=[1, 0], end_tangent=[1, 0, 0])
    with pytest.raises(knotwork.InvalidDegreeError):
        knotwork.interpolate(DATA, 1, start_tangent=[1, 0, 0], end_tangent=[1, 0, 0])
    c = knotwork.circle([0, 0, 0], [0, 0, 1], 1.0)
    with pytest.raises(knotwork.InvalidArgumentError, match="outside"):
        c.arc_length_params([1.0, 7.0])
    with pytest.raises(knotwork.InvalidToleranceError):
        c.arc_length_params([1.0], tol=-1.0)
    with pytest.raises(knotwork.InvalidToleranceError):
        c.reparameterize_by_arc_length(0.0)
