"""Polynomial and piecewise interpolation: Lagrange, Neville/Aitken, Hermite, Catmull-Rom and
cubic splines through the Python API, checked against mathematics and independent formulas
computed here with numpy, plus bad input."""

import numpy as np
import pytest

import knotwork

PTS = np.array([[0, 0], [1, 2], [1.2, 2.1], [4, 0], [6, 3], [5, 5]], dtype=float)


def cubic(t):
    t = np.asarray(t, dtype=float)
    return np.stack([1 - 2 * t + 0.5 * t**3, 3 * t**2 - t**3], axis=-1)


def dcubic(t):
    t = np.asarray(t, dtype=float)
    return np.stack([-2 + 1.5 * t**2, 6 * t - 3 * t**2], axis=-1)


# --- Lagrange, Neville, Aitken ---------------------------------------------------------------


def test_lagrange_reproduces_cubic_and_matches_product_formula():
    params = np.array([0.0, 0.4, 1.1, 1.5, 2.0])
    L = knotwork.lagrange(params, cubic(params))
    assert L.degree == 4 and L.dimension == 2
    s = np.linspace(-0.5, 2.5, 31)
    assert np.max(np.abs(L.evaluate(s) - cubic(s))) <= 1e-12
    assert L(0.7).shape == (2,)
    b = L.basis(s)
    assert b.shape == (31, 5)
    assert np.max(np.abs(b.sum(axis=1) - 1)) <= 1e-13
    for j in range(5):
        others = np.delete(params, j)
        e = np.prod((s[:, None] - others) / (params[j] - others), axis=1)
        assert np.max(np.abs(b[:, j] - e)) <= 1e-13
    assert np.array_equal(L.basis(params[2]), np.eye(5)[2])


def test_lagrange_bezier_form():
    params = np.array([2.0, 0.0, 1.0, 0.5])
    L = knotwork.lagrange(params, cubic(params))
    bz = L.to_bezier()
    assert bz.degree == 3 and bz.domain == (0.0, 2.0)
    s = np.linspace(0, 2, 41)
    assert np.max(np.abs(bz.evaluate(s) - cubic(s))) <= 1e-13


def test_neville_aitken_agree_with_lagrange_and_push_is_incremental():
    params = np.cos(np.arange(8) * 1.3) * 3
    pts = np.stack([np.sin(params), np.exp(0.5 * params)], axis=-1)
    t = 0.37
    ref = knotwork.lagrange(params, pts).evaluate(t)
    assert np.max(np.abs(knotwork.neville(params, pts, t) - ref)) <= 1e-10
    assert np.max(np.abs(knotwork.aitken(params, pts, t) - ref)) <= 1e-10
    nv = knotwork.Neville(t, 2)
    assert nv.value is None and len(nv) == 0
    for k in range(8):
        v = nv.push(params[k], pts[k])
        assert np.array_equal(v, knotwork.neville(params[: k + 1], pts[: k + 1], t))
    assert len(nv) == 8 and np.array_equal(nv.value, v)
    # Exact on polynomials of degree < n.
    x = np.array([0.0, 0.5, 1.5, 2.0, 3.0])
    f = lambda s: 2 - s + 0.25 * s**3 - 0.125 * s**4  # noqa: E731
    assert abs(knotwork.neville(x, f(x), 2.5)[0] - f(2.5)) <= 1e-12
    assert abs(knotwork.aitken(x, f(x), 2.5)[0] - f(2.5)) <= 1e-12


def test_bad_polynomial_input():
    with pytest.raises(knotwork.RepeatedParameterError, match="parameter 2 repeats the value 0.0"):
        knotwork.lagrange([0, 1, 0], [1, 2, 3])
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.lagrange([], np.zeros((0, 2)))
    with pytest.raises(ValueError, match="2 params given for 3 points"):
        knotwork.lagrange([0, 1], [1, 2, 3])
    L = knotwork.lagrange([0, 1], [1, 2])
    with pytest.raises(knotwork.NonFiniteError, match="parameter at index 1"):
        L.evaluate([0.5, np.nan])
    with pytest.raises(knotwork.NonFiniteError):
        L.basis(np.inf)
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.lagrange([0], [1]).to_bezier()
    with pytest.raises(knotwork.InvalidDegreeError, match="26"):
        knotwork.lagrange(np.arange(27.0), np.arange(27.0)).to_bezier()
    with pytest.raises(knotwork.RepeatedParameterError, match="parameter 1"):
        knotwork.neville([1, 1], [0, 0], 0.5)
    with pytest.raises(knotwork.RepeatedParameterError):
        knotwork.aitken([1, 2, 1], [0, 0, 0], 0.5)
    with pytest.raises(knotwork.InvalidDimensionError):
        knotwork.Neville(0.5, 5)
    with pytest.raises(knotwork.NonFiniteError):
        knotwork.Neville(np.nan, 1)
    nv = knotwork.Neville(0.5, 1)
    nv.push(0, 1)
    with pytest.raises(knotwork.RepeatedParameterError, match="parameter 1 repeats"):
        nv.push(0, 2)
    with pytest.raises(ValueError, match="shape"):
        nv.push(1, [1, 2])
    with pytest.raises(knotwork.NonFiniteError):
        nv.push(1, np.nan)
    assert len(nv) == 1 and np.array_equal(nv.value, [1.0])


# --- Hermite ---------------------------------------------------------------------------------


def test_hermite_basis_and_spline():
    s = 0.3
    b = knotwork.hermite_basis(s)
    assert np.allclose(b, [2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2], atol=1e-15, rtol=0)
    assert np.array_equal(knotwork.hermite_basis(0.0, 1), [0, 1, 0, 0])
    assert np.array_equal(knotwork.hermite_basis(0.5, 4), np.zeros(4))
    params = np.array([-1.0, -0.2, 0.5, 2.0])
    c = knotwork.hermite(cubic(params), dcubic(params), params)
    assert c.degree == 3 and c.domain == (-1.0, 2.0) and c.control_point_count == 8
    s = np.linspace(-1, 2, 61)
    assert np.max(np.abs(c.evaluate(s) - cubic(s))) <= 1e-13
    for t in params:
        d = c.derivatives(t, 1)
        assert np.max(np.abs(d[1] - dcubic(t))) <= 1e-12
    u = knotwork.hermite([0, 1, 4], [0, 2, 4])
    assert u.domain == (0.0, 2.0) and abs(u.evaluate(1.5)[0] - 2.25) <= 1e-14


def test_bad_hermite_input():
    with pytest.raises(knotwork.RepeatedParameterError, match="parameter 2"):
        knotwork.hermite([0, 1, 2], [1, 1, 1], [0, 1, 1])
    with pytest.raises(knotwork.KnotsDecreasingError, match="index 2"):
        knotwork.hermite([0, 1, 2], [1, 1, 1], [0, 2, 1])
    with pytest.raises(knotwork.CountMismatchError):
        knotwork.hermite([0, 1, 2], [1, 1, 1], [0, 1])
    with pytest.raises(ValueError, match="tangents must have the shape"):
        knotwork.hermite([0, 1, 2], [1, 1])
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.hermite([0], [1])
    with pytest.raises(knotwork.NonFiniteError):
        knotwork.hermite([0, 1], [0, np.inf])
    with pytest.raises(knotwork.NonFiniteError):
        knotwork.hermite_basis(np.nan)


# --- Catmull-Rom -----------------------------------------------------------------------------


def _params(points, alpha, closed):
    p = np.vstack([points, points[:1]]) if closed else points
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1) ** alpha
    return np.concatenate([[0], np.cumsum(steps)]) / steps.sum()


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("param,alpha", [("uniform", 0.0), ("centripetal", 0.5), ("chordal", 1.0)])
def test_catmull_rom_passes_through_points(param, alpha, closed):
    c = knotwork.catmull_rom(PTS, param=param, closed=closed)
    t = _params(PTS, alpha, closed)
    expect = np.vstack([PTS, PTS[:1]]) if closed else PTS
    assert np.max(np.abs(c.evaluate(t) - expect)) <= 1e-13
    if closed:
        a, b = c.derivatives(0.0, 1), c.derivatives(1.0, 1)
        assert np.max(np.abs(a - b)) <= 1e-12


def test_catmull_rom_uniform_matrix_form():
    s = 0.5
    M = np.array([[0, 1, 0, 0], [-s, 0, s, 0], [2 * s, s - 3, 3 - 2 * s, -s], [-s, 2 - s, s - 2, s]])
    c = knotwork.catmull_rom(PTS, tension=s, param="uniform")
    n = len(PTS)
    u = np.linspace(0, 1, 11)
    U = np.stack([u**0, u, u**2, u**3], axis=-1)
    for i in range(1, n - 2):
        e = U @ M @ PTS[i - 1 : i + 3]
        assert np.max(np.abs(c.evaluate((i + u) / (n - 1)) - e)) <= 1e-13


def test_bad_catmull_rom_input():
    dup = np.array([[0, 0], [1, 1], [1, 1], [2, 0]], dtype=float)
    with pytest.raises(knotwork.CoincidentPointsError, match="1 and 2 coincide"):
        knotwork.catmull_rom(dup)
    knotwork.catmull_rom(dup, param="uniform")
    back = np.array([[0, 0], [1, 1], [2, 0], [0, 0]], dtype=float)
    with pytest.raises(knotwork.CoincidentPointsError, match="3 and 0 coincide"):
        knotwork.catmull_rom(back, closed=True)
    with pytest.raises(knotwork.InvalidArgumentError, match="tension"):
        knotwork.catmull_rom(PTS, tension=-1)
    with pytest.raises(knotwork.InvalidArgumentError, match="tension"):
        knotwork.catmull_rom(PTS, tension=np.nan)
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.catmull_rom(PTS[:2], closed=True)
    with pytest.raises(ValueError, match="param must be one of"):
        knotwork.catmull_rom(PTS, param="foley")


# --- Cubic splines ---------------------------------------------------------------------------

X = np.array([-1.0, -0.4, 0.1, 0.3, 1.2, 2.0, 2.2])


def _second_derivative_jumps(c, x):
    e = 1e-9
    return max(np.max(np.abs(c.derivatives(xi - e, 2)[2] - c.derivatives(xi + e, 2)[2])) for xi in x[1:-1])


def test_cubic_spline_end_conditions():
    y = np.stack([np.sin(2 * X), X**2 - 1], axis=-1)
    nat = knotwork.cubic_spline(X, y)
    assert nat.control_point_count == len(X) + 2
    assert np.max(np.abs(nat.evaluate(X) - y)) <= 1e-14
    assert np.max(np.abs(nat.derivatives(X[0], 2)[2])) <= 1e-12
    assert np.max(np.abs(nat.derivatives(X[-1], 2)[2])) <= 1e-12
    assert _second_derivative_jumps(nat, X) <= 1e-6
    # Clamped and not-a-knot reproduce any cubic.
    s = np.linspace(X[0], X[-1], 65)
    cl = knotwork.cubic_spline(X, cubic(X), "clamped", dcubic(X[0]), dcubic(X[-1]))
    assert np.max(np.abs(cl.evaluate(s) - cubic(s))) <= 1e-12
    nak = knotwork.cubic_spline(X, cubic(X), "not_a_knot")
    assert np.max(np.abs(nak.evaluate(s) - cubic(s))) <= 1e-12
    # Scalar values (dimension 1).
    sc = knotwork.cubic_spline(X, cubic(X)[:, 0], "not_a_knot")
    assert sc.dimension == 1 and np.max(np.abs(sc.evaluate(s)[:, 0] - cubic(s)[:, 0])) <= 1e-12
    # Periodic: derivatives 1 and 2 match at the ends.
    yp = y.copy()
    yp[-1] = yp[0]
    per = knotwork.cubic_spline(X, yp, "periodic")
    assert np.max(np.abs(per.derivatives(X[0], 2) - per.derivatives(X[-1], 2))) <= 1e-12
    assert _second_derivative_jumps(per, X) <= 1e-6


def test_bad_cubic_spline_input():
    y = np.sin(X)
    x = X.copy()
    x[3] = x[2]
    with pytest.raises(knotwork.RepeatedParameterError, match="parameter 3"):
        knotwork.cubic_spline(x, y)
    x[3] = x[2] - 1
    with pytest.raises(knotwork.KnotsDecreasingError, match="index 3"):
        knotwork.cubic_spline(x, y)
    with pytest.raises(knotwork.InvalidArgumentError, match="periodic"):
        knotwork.cubic_spline(X, y, "periodic")
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.cubic_spline(X[:3], y[:3], "not_a_knot")
    with pytest.raises(ValueError, match="required"):
        knotwork.cubic_spline(X, y, "clamped", start_tangent=1.0)
    with pytest.raises(ValueError, match="required"):
        knotwork.cubic_spline(X, y, "natural", start_tangent=1.0, end_tangent=0.0)
    with pytest.raises(ValueError, match="shape"):
        knotwork.cubic_spline(X, y, "clamped", [1.0, 2.0], [0.0])
    with pytest.raises(ValueError, match="end must be one of"):
        knotwork.cubic_spline(X, y, "free")
    with pytest.raises(ValueError, match="abscissae"):
        knotwork.cubic_spline(X[:-1], y)
    with pytest.raises(knotwork.NonFiniteError):
        knotwork.cubic_spline(X, np.where(X > 1, np.nan, y))
