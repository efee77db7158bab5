"""The NurbsCurve API: construction, properties, evaluation shapes and types, copies."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import knotwork
from conftest import circle_args

CUBIC_KNOTS = [0, 0, 0, 0, 0.5, 1, 1, 1, 1]
CUBIC_PTS = [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0]]


def test_polynomial_properties():
    c = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS)
    assert c.degree == 3 and isinstance(c.degree, int)
    assert c.dimension == 2 and isinstance(c.dimension, int)
    assert c.control_point_count == 5
    assert c.is_rational is False
    assert c.weights is None
    assert c.domain == (0.0, 1.0) and all(type(x) is float for x in c.domain)
    np.testing.assert_array_equal(c.knots, CUBIC_KNOTS)
    assert c.knots.shape == (9,) and c.knots.dtype == np.float64
    np.testing.assert_array_equal(c.points, CUBIC_PTS)
    assert c.points.shape == (5, 2) and c.points.dtype == np.float64


def test_rational_properties():
    degree, knots, pts, w = circle_args()
    c = knotwork.NurbsCurve(degree, knots, pts, w)
    assert c.is_rational is True
    np.testing.assert_array_equal(c.weights, w)
    assert c.weights.shape == (9,)
    np.testing.assert_array_equal(c.knots, knots)
    # Stored homogeneously (w P / w): equal up to rounding.
    np.testing.assert_allclose(c.points, pts, rtol=0, atol=1e-15)


def test_rational_with_unit_weights_is_still_rational():
    c = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS, np.ones(5))
    assert c.is_rational and np.array_equal(c.weights, np.ones(5))
    p = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS)
    ts = np.linspace(0, 1, 33)
    np.testing.assert_allclose(c.evaluate(ts), p.evaluate(ts), rtol=0, atol=1e-15)


def test_properties_are_read_only():
    c = knotwork.NurbsCurve(*circle_args())
    for name in ("knots", "points", "weights", "degree", "dimension", "domain", "is_rational"):
        with pytest.raises(AttributeError):
            setattr(c, name, None)
    for arr in (c.knots, c.points, c.weights):
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0] = 5.0
    assert c.knots[0] == 0.0


def test_inputs_are_copied():
    knots = np.array(CUBIC_KNOTS, dtype=float)
    pts = np.array(CUBIC_PTS, dtype=float)
    c = knotwork.NurbsCurve(3, knots, pts)
    before = c.evaluate(0.3)
    knots[:] = 0
    pts[:] = 99
    np.testing.assert_array_equal(c.evaluate(0.3), before)
    np.testing.assert_array_equal(c.points, CUBIC_PTS)


@pytest.mark.parametrize("dim", [1, 2, 3, 4])
def test_dimensions(dim):
    rng = np.random.default_rng(dim)
    pts = rng.normal(size=(6, dim))
    c = knotwork.NurbsCurve(2, [0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1], pts)
    assert c.dimension == dim and c.points.shape == (6, dim)
    assert c.evaluate(0.4).shape == (dim,)
    assert c.evaluate(np.linspace(0, 1, 7)).shape == (7, dim)
    assert c.derivatives(0.4, 3).shape == (4, dim)
    # The clamped ends interpolate the end control points.
    np.testing.assert_allclose(c.evaluate(0.0), pts[0], atol=1e-15)
    np.testing.assert_allclose(c.evaluate(1.0), pts[-1], atol=1e-15)


def test_one_dimensional_points_mean_dimension_one():
    c = knotwork.NurbsCurve(1, [0, 0, 1, 2, 2], [3.0, 5.0, 4.0])
    assert c.dimension == 1 and c.points.shape == (3, 1)
    np.testing.assert_allclose(c.evaluate(0.5), [4.0])
    np.testing.assert_allclose(c.evaluate(1.5), [4.5])
    assert c.evaluate([0.5, 1.5]).shape == (2, 1)


def test_accepts_lists_ints_and_non_contiguous_arrays():
    big = np.zeros((5, 4), dtype=np.int32)
    big[:, ::2] = np.array(CUBIC_PTS, dtype=np.int32)
    view = big[:, ::2]  # non-contiguous int view
    assert not view.flags.c_contiguous
    c1 = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS)
    c2 = knotwork.NurbsCurve(np.int64(3), np.array(CUBIC_KNOTS, dtype=np.float32), view)
    np.testing.assert_array_equal(c1.evaluate(np.linspace(0, 1, 11)), c2.evaluate(np.linspace(0, 1, 11)))
    params = np.linspace(0, 1, 22)[::2]
    assert not params.flags.c_contiguous
    np.testing.assert_array_equal(c1.evaluate(params), c1.evaluate(params.copy()))


def test_unclamped_domain():
    knots = [0, 1, 2, 3, 4, 5, 6, 7]  # degree 3, 4 points: domain [u3, u4] = [3, 4]
    c = knotwork.NurbsCurve(3, knots, np.eye(4))
    assert c.domain == (3.0, 4.0)
    # Uniform cubic B-spline basis at the span start: 1/6, 4/6, 1/6, 0.
    np.testing.assert_allclose(c.evaluate(3.0), [1 / 6, 4 / 6, 1 / 6, 0], atol=1e-15)
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        c.evaluate(2.5)


def test_evaluate_scalar_types():
    c = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS)
    ref = c.evaluate(0.25)
    assert ref.shape == (2,) and ref.dtype == np.float64
    for t in (0.25, np.float64(0.25), np.float32(0.25), np.array(0.25), np.array([0.25])[0]):
        out = c.evaluate(t)
        assert out.shape == (2,)
        np.testing.assert_array_equal(out, ref)
    assert c.evaluate(1).shape == (2,) and c.evaluate(np.int64(0)).shape == (2,)
    np.testing.assert_array_equal(c(0.25), ref)  # __call__


def test_evaluate_array_shapes():
    c = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS)
    ts = np.linspace(0, 1, 12)
    out = c.evaluate(ts)
    assert out.shape == (12, 2)
    np.testing.assert_array_equal(out, np.array([c.evaluate(t) for t in ts]))
    assert c.evaluate(list(ts)).shape == (12, 2)
    assert c.evaluate(ts.reshape(3, 4)).shape == (3, 4, 2)
    np.testing.assert_array_equal(c.evaluate(ts.reshape(3, 4)).reshape(12, 2), out)
    empty = c.evaluate(np.empty(0))
    assert empty.shape == (0, 2)
    assert c.evaluate([0.5]).shape == (1, 2)


def test_derivatives_shapes_and_row_zero():
    c = knotwork.NurbsCurve(*circle_args())
    for order in (0, 1, 2, 5):
        d = c.derivatives(0.3, order)
        assert d.shape == (order + 1, 2) and d.dtype == np.float64
    ts = np.linspace(0, 1, 5)
    batch = c.derivatives(ts, 2)
    assert batch.shape == (5, 3, 2)
    for i, t in enumerate(ts):
        np.testing.assert_array_equal(batch[i], c.derivatives(t, 2))
    assert c.derivatives(ts.reshape(5, 1), 1).shape == (5, 1, 2, 2)


@pytest.mark.parametrize("args", ["circle", "cubic"])
def test_evaluate_matches_derivatives_row_zero(args, request):
    c = request.getfixturevalue(args)
    a, b = c.domain
    ts = np.concatenate([np.linspace(a, b, 257), c.knots[(c.knots >= a) & (c.knots <= b)]])
    pts = c.evaluate(ts)
    for t, p in zip(ts, pts):
        d0 = c.derivatives(t, 3)[0]
        np.testing.assert_allclose(d0, p, rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(c.evaluate(t), p, rtol=1e-15, atol=1e-15)


def test_polynomial_derivatives_vanish_above_degree(cubic):
    d = cubic.derivatives(0.37, 6)
    assert np.all(d[4:] == 0.0)
    assert np.any(d[3] != 0.0)


def test_one_sided_derivatives_at_knots():
    # Piecewise linear: slope 1 on [0, 1], slope 3 on [1, 2].
    c = knotwork.NurbsCurve(1, [0, 0, 1, 2, 2], [0.0, 1.0, 4.0])
    assert c.derivatives(1.0, 1)[1, 0] == pytest.approx(3.0)  # right-hand at an interior knot
    assert c.derivatives(2.0, 1)[1, 0] == pytest.approx(3.0)  # left-hand at the domain end
    assert c.derivatives(0.0, 1)[1, 0] == pytest.approx(1.0)
    assert c.derivatives(0.5, 1)[1, 0] == pytest.approx(1.0)


def test_repr():
    c = knotwork.NurbsCurve(*circle_args())
    r = repr(c)
    assert r.startswith("NurbsCurve(") and "degree=2" in r and "dimension=2" in r
    assert "control_points=9" in r and "NURBS" in r and "domain=(0.0, 1.0)" in r
    p = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS)
    assert "B-spline" in repr(p) and "degree=3" in repr(p)


def test_copy_is_a_new_handle_to_the_same_curve():
    c = knotwork.NurbsCurve(*circle_args())
    d = c.copy()
    assert d is not c and type(d) is knotwork.NurbsCurve
    assert _addr(d) != _addr(c)
    ts = np.linspace(0, 1, 101)
    np.testing.assert_array_equal(d.evaluate(ts), c.evaluate(ts))
    np.testing.assert_array_equal(d.knots, c.knots)
    np.testing.assert_array_equal(d.weights, c.weights)
    assert (d.degree, d.dimension, d.domain, d.is_rational) == (c.degree, c.dimension, c.domain, c.is_rational)
    for other in (copy.copy(c), copy.deepcopy(c)):
        assert _addr(other) != _addr(c)
        np.testing.assert_array_equal(other.evaluate(ts), c.evaluate(ts))


def _addr(curve) -> int:
    import ctypes

    return ctypes.cast(curve._handle, ctypes.c_void_p).value


@pytest.mark.parametrize("rational", [False, True])
def test_pickle_round_trip(rational):
    args = circle_args() if rational else (3, CUBIC_KNOTS, CUBIC_PTS, None)
    c = knotwork.NurbsCurve(*args)
    d = pickle.loads(pickle.dumps(c))
    assert d.is_rational == rational
    ts = np.linspace(0, 1, 65)
    np.testing.assert_allclose(d.evaluate(ts), c.evaluate(ts), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(d.knots, c.knots)


def test_module_level_version():
    assert knotwork.version() == knotwork.__version__
    parts = knotwork.__version__.split(".")
    assert len(parts) == 3 and all(p.isdigit() for p in parts)
    assert knotwork.abi_version() == knotwork.ABI_VERSION == 1
