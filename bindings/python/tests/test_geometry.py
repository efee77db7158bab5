"""Numerical checks against independent references: the exact NURBS circle, polynomial
reproduction through control points computed from the blossom (polar form), central finite
differences, and batch (parallel) evaluation against point-by-point evaluation."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import knotwork
from conftest import circle_args

# --- the exact circle -----------------------------------------------------------------------


@pytest.mark.parametrize("dimension", [2, 3])
def test_circle_is_exact(dimension):
    c = knotwork.NurbsCurve(*circle_args(dimension))
    ts = np.linspace(0.0, 1.0, 1000)
    pts = c.evaluate(ts)
    assert pts.shape == (1000, dimension)
    radius = np.hypot(pts[:, 0], pts[:, 1])
    assert np.max(np.abs(radius - 1.0)) <= 1e-14
    single = np.array([c.evaluate(t) for t in ts])
    assert np.max(np.abs(np.hypot(single[:, 0], single[:, 1]) - 1.0)) <= 1e-14
    if dimension == 3:
        np.testing.assert_allclose(pts[:, 2], 0.5, rtol=0, atol=1e-15)
    # Quarter and eighth points.
    s = math.sqrt(0.5)
    np.testing.assert_allclose(c.evaluate(0.25)[:2], [0, 1], atol=1e-15)
    np.testing.assert_allclose(c.evaluate(0.5)[:2], [-1, 0], atol=1e-15)
    np.testing.assert_allclose(c.evaluate(0.125)[:2], [s, s], atol=1e-15)
    np.testing.assert_allclose(c.evaluate(1.0)[:2], [1, 0], atol=1e-15)


def test_circle_derivatives_respect_the_constraint():
    """|C|^2 = 1 gives C.C' = 0 and C.C'' = -|C'|^2 for the rational derivatives."""
    c = knotwork.NurbsCurve(*circle_args())
    for t in np.linspace(0.0, 1.0, 201):
        d = c.derivatives(t, 2)
        p, d1, d2 = d
        scale = np.dot(d1, d1)
        assert abs(np.dot(p, d1)) <= 1e-13 * math.sqrt(scale)
        assert abs(np.dot(p, d2) + scale) <= 1e-12 * scale


# --- polynomial reproduction via the blossom ------------------------------------------------


def elementary_symmetric(xs, k):
    return sum(math.prod(c) for c in itertools.combinations(xs, k)) if k else 1.0


def blossom_control_points(coeffs, degree, knots):
    """Control points of the polynomial ``sum_k coeffs[k] t^k`` (coeffs: (degree + 1, dim)) on
    ``knots``: P_i = b(u_{i+1}, ..., u_{i+degree}) with the blossom of t^k equal to
    e_k(x_1..x_p) / binom(p, k) (de Boor / Ramshaw polar form)."""
    n = len(knots) - degree - 1
    pts = np.zeros((n, coeffs.shape[1]))
    for i in range(n):
        args = knots[i + 1 : i + degree + 1]
        for k in range(degree + 1):
            pts[i] += coeffs[k] * elementary_symmetric(args, k) / math.comb(degree, k)
    return pts


def poly_derivative(coeffs, t, j):
    """The j-th derivative of sum_k coeffs[k] t^k at t."""
    out = np.zeros(coeffs.shape[1])
    for k in range(j, coeffs.shape[0]):
        out += coeffs[k] * (math.factorial(k) // math.factorial(k - j)) * t ** (k - j)
    return out


POLY_CASES = [
    # (degree, knots): clamped non-uniform with a double interior knot, and unclamped.
    (3, [0, 0, 0, 0, 0.2, 0.5, 0.5, 0.9, 1, 1, 1, 1]),
    (3, [-1.0, -0.5, 0.0, 0.3, 0.5, 0.5, 0.9, 1.2, 1.5, 2.0]),
    (1, [0, 0, 0.3, 0.7, 1, 1]),
    (2, [0, 0, 0, 0.1, 0.6, 0.6, 1, 1, 1]),
    (5, [0, 0, 0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1, 1, 1]),
]


@pytest.mark.parametrize("degree,knots", POLY_CASES)
@pytest.mark.parametrize("dim", [1, 3, 4])
def test_polynomial_reproduction(degree, knots, dim):
    rng = np.random.default_rng(degree * 10 + dim)
    coeffs = rng.uniform(-2, 2, size=(degree + 1, dim))
    pts = blossom_control_points(coeffs, degree, knots)
    c = knotwork.NurbsCurve(degree, knots, pts)
    a, b = c.domain
    ts = np.concatenate([np.linspace(a, b, 301), [k for k in knots if a <= k <= b]])
    expected = np.array([poly_derivative(coeffs, t, 0) for t in ts])
    np.testing.assert_allclose(c.evaluate(ts), expected, rtol=0, atol=2e-14)
    for t in ts[::7]:
        d = c.derivatives(t, degree + 2)
        for j in range(degree + 3):
            ref = poly_derivative(coeffs, t, j)
            scale = max(1.0, float(np.max(np.abs(coeffs)))) * math.factorial(min(j, degree)) * 10**j
            np.testing.assert_allclose(d[j], ref, rtol=0, atol=1e-13 * scale, err_msg=f"order {j} at t={t}")
        assert np.all(d[degree + 1 :] == 0.0)


def test_cubic_blossom_closed_form():
    """The cubic case spelled out: b(x, y, z) = a0 + a1 (x+y+z)/3 + a2 (xy+yz+zx)/3 + a3 xyz."""
    a = np.array([[1.0, -1.0], [0.5, 2.0], [-3.0, 0.25], [2.0, 1.0]])
    knots = [0, 0, 0, 0, 0.4, 0.7, 1, 1, 1, 1]

    def b(x, y, z):
        return a[0] + a[1] * (x + y + z) / 3 + a[2] * (x * y + y * z + z * x) / 3 + a[3] * x * y * z

    pts = np.array([b(*knots[i + 1 : i + 4]) for i in range(6)])
    np.testing.assert_allclose(pts, blossom_control_points(a, 3, knots), atol=1e-15)
    c = knotwork.NurbsCurve(3, knots, pts)
    for t in np.linspace(0, 1, 50):
        np.testing.assert_allclose(c.evaluate(t), b(t, t, t), atol=1e-14)
        d = c.derivatives(t, 3)
        np.testing.assert_allclose(d[1], a[1] + 2 * a[2] * t + 3 * a[3] * t * t, atol=1e-13)
        np.testing.assert_allclose(d[2], 2 * a[2] + 6 * a[3] * t, atol=1e-12)
        np.testing.assert_allclose(d[3], 6 * a[3], atol=1e-11)


# --- derivatives vs central finite differences ----------------------------------------------


def random_rational(seed, degree=3, n=9, dim=3):
    rng = np.random.default_rng(seed)
    interior = np.sort(rng.uniform(0.05, 0.95, n - degree - 1))
    knots = np.concatenate([np.zeros(degree + 1), interior, np.ones(degree + 1)])
    return knotwork.NurbsCurve(degree, knots, rng.uniform(-1, 1, (n, dim)), rng.uniform(0.3, 3.0, n))


@pytest.mark.parametrize("make", [lambda: knotwork.NurbsCurve(*circle_args()), lambda: random_rational(1), lambda: random_rational(2, 4, 11, 2)])
def test_derivatives_match_central_differences(make):
    c = make()
    knots = c.knots
    h = 1e-5
    rng = np.random.default_rng(0)
    ts = rng.uniform(0.01, 0.99, 200)
    ts = [t for t in ts if np.min(np.abs(knots - t)) > 4 * h]
    assert len(ts) > 100
    for t in ts:
        d = c.derivatives(t, 3)
        fd1 = (c.evaluate(t + h) - c.evaluate(t - h)) / (2 * h)
        fd2 = (c.derivatives(t + h, 1)[1] - c.derivatives(t - h, 1)[1]) / (2 * h)
        fd3 = (c.derivatives(t + h, 2)[2] - c.derivatives(t - h, 2)[2]) / (2 * h)
        for k, fd in ((1, fd1), (2, fd2), (3, fd3)):
            scale = max(1.0, float(np.max(np.abs(d[k]))), float(np.max(np.abs(d[min(k + 2, 3)]))))
            np.testing.assert_allclose(d[k], fd, rtol=0, atol=1e-6 * scale, err_msg=f"order {k} at t={t}")


# --- large batches --------------------------------------------------------------------------


def _batch_params(c, n, seed):
    a, b = c.domain
    rng = np.random.default_rng(seed)
    ts = rng.uniform(a, b, n)
    inside = c.knots[(c.knots >= a) & (c.knots <= b)]
    ts[: inside.size] = inside
    ts[-2:] = [a, b]
    return ts


@pytest.mark.parametrize("make", [lambda: knotwork.NurbsCurve(*circle_args(3)), lambda: random_rational(3, 5, 40, 4)])
def test_large_batch_matches_pointwise(make):
    c = make()
    ts = _batch_params(c, 100_000, 11)
    batch = c.evaluate(ts)  # above the 16384 threshold: the parallel path
    assert batch.shape == (100_000, c.dimension)
    pointwise = np.array([c.evaluate(t) for t in ts])
    np.testing.assert_allclose(batch, pointwise, rtol=1e-15, atol=1e-15)
    sorted_ts = np.sort(ts)
    np.testing.assert_allclose(c.evaluate(sorted_ts), pointwise[np.argsort(ts)], rtol=1e-15, atol=1e-15)


@pytest.mark.parametrize("n", [16383, 16384, 16385, 4096 * 5 + 1, 65536 + 7])
def test_batch_sizes_around_the_parallel_threshold(n):
    c = random_rational(4, 3, 20, 2)
    ts = _batch_params(c, n, n)
    batch = c.evaluate(ts)
    assert batch.shape == (n, 2)
    idx = np.unique(np.concatenate([np.arange(0, n, 97), np.arange(n - 50, n)]))
    pointwise = np.array([c.evaluate(ts[i]) for i in idx])
    np.testing.assert_allclose(batch[idx], pointwise, rtol=1e-15, atol=1e-15)


def test_batch_evaluation_from_many_threads():
    """Handles are immutable and the C calls drop the GIL: concurrent batches agree."""
    from concurrent.futures import ThreadPoolExecutor

    c = knotwork.NurbsCurve(*circle_args())
    ts = np.linspace(0, 1, 50_000)
    ref = c.evaluate(ts)
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda _: c.evaluate(ts), range(8)))
    for r in results:
        np.testing.assert_array_equal(r, ref)
