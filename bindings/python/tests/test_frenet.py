"""The generalized Frenet frame: agreement with the 3-D frame, curvature and torsion, the
signed curvature of a planar circle, an exact rational 4-D helix with curvatures derived by
hand, orientation, and bad input."""

from math import comb

import numpy as np
import pytest

import knotwork

S = np.sqrt(0.5)
CIRCLE_KNOTS = [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1]
CIRCLE_POINTS = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]])
CIRCLE_WEIGHTS = [1, S, 1, S, 1, S, 1, S, 1]


def space_curve():
    return knotwork.NurbsCurve(
        3,
        [0, 0, 0, 0, 0.4, 1, 1, 1, 1],
        [[0, 0, 0], [1, 2, 0], [2, -1, 1], [3, 0.5, 2], [4, 1, -1]],
        weights=[1, 0.5, 2, 0.75, 1],
    )


def check_frame(frame):
    n = frame.shape[0]
    assert np.max(np.abs(frame @ frame.T - np.eye(n))) <= 1e-14
    assert abs(np.linalg.det(frame) - 1.0) <= 1e-14


def test_three_d_matches_frame_curvature_torsion():
    c = space_curve()
    for t in np.linspace(0.02, 0.98, 25):
        frame, chi = knotwork.frenet_frame(c, t)
        assert frame.shape == (3, 3) and chi.shape == (2,)
        check_frame(frame)
        assert np.max(np.abs(frame - c.frame(t))) <= 1e-13
        assert abs(chi[0] - c.curvature(t)) <= 1e-12 * chi[0]
        assert abs(chi[1] - c.torsion(t)) <= 1e-11 * max(abs(chi[1]), chi[0])
        m_frame, m_chi = c.frenet_frame_nd(t)
        assert np.array_equal(m_frame, frame) and np.array_equal(m_chi, chi)


@pytest.mark.parametrize("r", [0.5, 3.0])
def test_two_d_signed_curvature_of_circles(r):
    ccw = knotwork.NurbsCurve(2, CIRCLE_KNOTS, r * CIRCLE_POINTS, weights=CIRCLE_WEIGHTS)
    cw = knotwork.NurbsCurve(2, CIRCLE_KNOTS, r * CIRCLE_POINTS * [1, -1], weights=CIRCLE_WEIGHTS)
    for t in np.linspace(0, 1, 13):
        f, chi = ccw.frenet_frame_nd(t)
        check_frame(f)
        assert abs(chi[0] - 1 / r) <= 1e-13
        # The normal (e_1 turned by +90 degrees) points to the centre on a counter-clockwise circle.
        p = ccw.evaluate(t)
        assert np.allclose(f[1], -p / r, atol=1e-13, rtol=0)
        g, chi2 = cw.frenet_frame_nd(t)
        assert abs(chi2[0] + 1 / r) <= 1e-13
        check_frame(g)


def helix4(a, b):
    """(a cos t, a sin t, b cos 2t, b sin 2t) exactly, t = 2 atan(u), u in [0, 1]: with
    w = (1 + u^2)^2, w c = (a(1 - u^4), 2a(u + u^3), b(1 - 6u^2 + u^4), 4b(u - u^3))."""
    power = np.array(
        [
            [a, 0, 0, 0, -a],
            [0, 2 * a, 0, 2 * a, 0],
            [b, 0, -6 * b, 0, b],
            [0, 4 * b, 0, -4 * b, 0],
            [1, 0, 2, 0, 1],
        ],
        dtype=float,
    )
    to_bernstein = np.array([[comb(i, j) / comb(4, j) if j <= i else 0 for j in range(5)] for i in range(5)])
    h = power @ to_bernstein.T  # rows: coordinates, columns: Bernstein coefficients
    w = h[4]
    return knotwork.NurbsCurve(4, [0] * 5 + [1] * 5, (h[:4] / w).T, weights=w)


def test_four_d_helix_curvatures():
    # Derived by hand (see tests/frenet.rs): with v = sqrt(a^2 + b^2 w^2), m = sqrt(a^2 + b^2 w^4),
    # chi = (m / v^2, (w^2 - 1) a b w / (v^2 m), w / m) for omega w = 2.
    a, b, om = 1.5, 0.7, 2.0
    v, m = np.hypot(a, b * om), np.hypot(a, b * om**2)
    want = [m / v**2, (om**2 - 1) * a * b * om / (v**2 * m), om / m]
    c = helix4(a, b)
    for u in np.linspace(0, 1, 11):
        t = 2 * np.arctan(u)
        assert np.allclose(c.evaluate(u), [a * np.cos(t), a * np.sin(t), b * np.cos(om * t), b * np.sin(om * t)],
                           atol=1e-14, rtol=0)
        f, chi = knotwork.frenet_frame(c, u)
        check_frame(f)
        assert np.max(np.abs(chi - want) / want) <= 1e-12
    # Rotating the curve rotates the frame (a rotation keeps det +1 and the curvatures).
    q, _ = np.linalg.qr(np.random.default_rng(1).normal(size=(4, 4)))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    cp = c.points @ q.T + [1, -2, 3, 0.5]
    rot = knotwork.NurbsCurve(4, c.knots, cp, weights=c.weights)
    for u in [0.1, 0.6]:
        f, chi = knotwork.frenet_frame(c, u)
        g, chi2 = knotwork.frenet_frame(rot, u)
        assert np.max(np.abs(g - f @ q.T)) <= 1e-12
        assert np.max(np.abs(chi2 - chi)) <= 1e-12


def test_bad_frenet_input():
    line1 = knotwork.NurbsCurve(1, [0, 0, 1, 1], [[0.0], [1.0]])
    with pytest.raises(knotwork.InvalidArgumentError, match=">= 2"):
        knotwork.frenet_frame(line1, 0.5)
    point = knotwork.NurbsCurve(1, [0, 0, 1, 1], [[1.0, 2.0], [1.0, 2.0]])
    with pytest.raises(knotwork.InvalidArgumentError, match="no tangent"):
        point.frenet_frame_nd(0.5)
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        space_curve().frenet_frame_nd(1.5)
    with pytest.raises(knotwork.ParameterOutOfDomainError, match="NaN"):
        space_curve().frenet_frame_nd(float("nan"))
    with pytest.raises(TypeError):
        knotwork.frenet_frame("not a curve", 0.5)
    with pytest.raises(TypeError):
        space_curve().frenet_frame_nd("0.5")
    # A straight line: rank 1, curvatures 0, a complete orthonormal frame.
    line = knotwork.NurbsCurve(1, [0, 0, 1, 1], [[0, 0, 0, 0], [1, 2, 3, 4]])
    f, chi = line.frenet_frame_nd(0.5)
    check_frame(f)
    assert np.array_equal(chi, [0, 0, 0])
    assert np.allclose(f[0], np.array([1, 2, 3, 4]) / np.sqrt(30), atol=1e-15, rtol=0)
