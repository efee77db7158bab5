"""Curve operations (knot insertion, refinement and removal, degree elevation, split, segment,
clamp, reverse, reparameterize, Bezier decomposition) and the exact conics, through the public
API: each result describes what it should (checked by evaluation against the input), has the
structure it should (degree, knots, multiplicities, control-point counts), and every error
reaches Python as its own exception class with the C message."""

from __future__ import annotations

import ctypes
import gc
import math
from ctypes import byref, c_size_t

import numpy as np
import pytest

import knotwork
from knotwork import _ffi
from conftest import circle_args

N_SAMPLES = 200
REL = 1e-12


# --- test curves -----------------------------------------------------------------------------


def _cubic3d():
    """Polynomial, clamped, non-uniform, with a double interior knot (C1 there), in 3-D."""
    pts = np.random.default_rng(7).uniform(-2, 2, size=(8, 3))
    return knotwork.NurbsCurve(3, [0, 0, 0, 0, 0.2, 0.5, 0.5, 0.9, 1, 1, 1, 1], pts)


def _circle2d():
    """Rational, clamped: the exact unit circle (degree 2, double knots)."""
    return knotwork.NurbsCurve(*circle_args())


def _unclamped_rational():
    """Rational, unclamped (uniform knots), in 2-D, on the domain [0.5, 3]."""
    rng = np.random.default_rng(11)
    return knotwork.NurbsCurve(
        3, np.arange(12.0) / 2 - 1, rng.uniform(-3, 3, size=(8, 2)), weights=rng.uniform(0.4, 2.5, 8)
    )


def _unclamped_quadratic_4d():
    """Polynomial, unclamped, non-uniform, in 4-D, on the domain [1, 6]."""
    pts = np.random.default_rng(3).normal(size=(7, 4)) * 10
    return knotwork.NurbsCurve(2, [-1, 0, 1, 2, 2.5, 4, 5.5, 6, 9, 10], pts)


def _rational_line_1d():
    """Rational, clamped, degree 4 in 1-D (a single Bezier span)."""
    return knotwork.NurbsCurve(4, [0, 0, 0, 0, 0, 2, 2, 2, 2, 2], [0.0, 1.0, -3.0, 2.0, 5.0], weights=[1, 3, 0.5, 2, 1])


CURVES = {
    "cubic3d": _cubic3d,
    "circle2d": _circle2d,
    "unclamped_rational": _unclamped_rational,
    "unclamped_quadratic_4d": _unclamped_quadratic_4d,
    "rational_1d": _rational_line_1d,
}


@pytest.fixture(params=sorted(CURVES))
def curve(request):
    return CURVES[request.param]()


# --- helpers ---------------------------------------------------------------------------------


def samples(a, b, n=N_SAMPLES):
    ts = np.linspace(a, b, n)
    ts[0], ts[-1] = a, b  # exactly the ends
    return ts


def scale_of(c):
    """A length scale for relative comparisons: the largest point of the curve."""
    a, b = c.domain
    return max(1.0, float(np.max(np.linalg.norm(c.evaluate(samples(a, b)), axis=-1))))


def assert_same_curve(new, old, ts=None, rel=REL, t_map=lambda t: t):
    """``new(t_map(t)) == old(t)`` for the sample parameters ``ts`` (default: 200 over the
    domain of ``old``), within ``rel`` times the size of the curve."""
    if ts is None:
        ts = samples(*old.domain)
    got = new.evaluate(t_map(ts))
    want = old.evaluate(ts)
    err = float(np.max(np.linalg.norm(got - want, axis=-1)))
    assert err <= rel * scale_of(old), f"deviation {err:.3e}"


def multiplicity(knots, u):
    return int(np.sum(np.asarray(knots) == u))


def breakpoints(c):
    """The distinct knot values inside the domain, ends included."""
    a, b = c.domain
    k = np.unique(c.knots)
    return k[(k >= a) & (k <= b)]


def is_clamped(c):
    k, p = c.knots, c.degree
    return bool(np.all(k[: p + 1] == k[0]) and np.all(k[-(p + 1) :] == k[-1]))


def interior(c):
    """The knots strictly inside the domain (with repetition)."""
    a, b = c.domain
    k = c.knots
    return k[(k > a) & (k < b)]


def an_interior_parameter(c, frac=0.37):
    a, b = c.domain
    return a + frac * (b - a)


# --- insert_knot -----------------------------------------------------------------------------


@pytest.mark.parametrize("times", [1, 2])
@pytest.mark.parametrize("frac", [0.37, 0.5, 0.0, 1.0])
def test_insert_knot(curve, times, frac):
    t = an_interior_parameter(curve, frac)
    have = multiplicity(curve.knots, t)
    if frac in (0.0, 1.0) and is_clamped(curve):
        pytest.skip("already full multiplicity at a clamped end")
    if have + times > curve.degree:
        pytest.skip("multiplicity would exceed the degree")
    new = curve.insert_knot(t, times)
    assert type(new) is knotwork.NurbsCurve and new is not curve
    assert new.degree == curve.degree and new.dimension == curve.dimension
    assert new.is_rational == curve.is_rational
    assert new.control_point_count == curve.control_point_count + times
    assert multiplicity(new.knots, t) == have + times
    np.testing.assert_array_equal(new.knots, np.sort(np.concatenate([curve.knots, [t] * times])))
    assert new.domain == curve.domain
    assert_same_curve(new, curve)


def test_insert_knot_defaults_and_zero(curve):
    t = an_interior_parameter(curve)
    assert curve.insert_knot(t).control_point_count == curve.control_point_count + 1
    same = curve.insert_knot(t, 0)
    np.testing.assert_array_equal(same.knots, curve.knots)
    np.testing.assert_array_equal(same.points, curve.points)


def test_insert_knot_up_to_the_degree_interpolates(curve):
    """Inserting an interior knot `degree` times puts a control point on the curve."""
    t = an_interior_parameter(curve, 0.61)
    new = curve.insert_knot(t, curve.degree - multiplicity(curve.knots, t))
    i = int(np.searchsorted(new.knots, t, side="left")) - 1
    np.testing.assert_allclose(new.points[i], curve.evaluate(t), rtol=0, atol=1e-13 * scale_of(curve))
    assert_same_curve(new, curve)


def test_insert_knot_accepts_numpy_scalars(curve):
    t = np.float32(an_interior_parameter(curve))
    new = curve.insert_knot(np.array(t), np.int64(1))
    assert multiplicity(new.knots, float(t)) >= 1


# --- refine ----------------------------------------------------------------------------------


def test_refine(curve):
    a, b = curve.domain
    new_knots = np.sort(np.concatenate([a + (b - a) * np.array([0.1, 0.33, 0.33, 0.77]), [a, b]]))
    if is_clamped(curve):
        new_knots = new_knots[(new_knots > a) & (new_knots < b)]
    new = curve.refine(new_knots)
    assert new.degree == curve.degree
    assert new.control_point_count == curve.control_point_count + len(new_knots)
    np.testing.assert_array_equal(new.knots, np.sort(np.concatenate([curve.knots, new_knots])))
    assert new.domain == curve.domain
    assert_same_curve(new, curve)


def test_refine_matches_repeated_insertion(curve):
    a, b = curve.domain
    xs = a + (b - a) * np.array([0.15, 0.4, 0.4, 0.8])
    one_by_one = curve
    for x in xs:
        one_by_one = one_by_one.insert_knot(x)
    at_once = curve.refine(list(xs))
    np.testing.assert_array_equal(at_once.knots, one_by_one.knots)
    np.testing.assert_allclose(at_once.points, one_by_one.points, rtol=0, atol=1e-12 * scale_of(curve))


def test_refine_empty_is_a_copy(curve):
    for empty in ([], np.zeros(0), ()):
        same = curve.refine(empty)
        np.testing.assert_array_equal(same.knots, curve.knots)
        np.testing.assert_array_equal(same.points, curve.points)


def test_refine_dense(curve):
    a, b = curve.domain
    xs = a + (b - a) * (np.arange(501) + 0.377) / 501  # none on an existing knot
    new = curve.refine(xs)
    assert new.control_point_count == curve.control_point_count + 501
    assert_same_curve(new, curve, ts=samples(a, b, 1000))


# --- remove_knot -----------------------------------------------------------------------------


@pytest.mark.parametrize("times", [1, 2])
def test_remove_knot_undoes_insert_knot(curve, times):
    t = an_interior_parameter(curve, 0.43)
    if multiplicity(curve.knots, t) + times > curve.degree:
        pytest.skip("cannot insert that often")
    inserted = curve.insert_knot(t, times)
    result = inserted.remove_knot(t, times)
    assert isinstance(result, knotwork.KnotRemoval) and isinstance(result, tuple)
    back, removed, error = result  # tuple unpacking
    assert (back, removed, error) == (result.curve, result.removed, result.error)
    assert removed == times
    np.testing.assert_array_equal(back.knots, curve.knots)
    assert back.control_point_count == curve.control_point_count
    np.testing.assert_allclose(back.points, curve.points, rtol=0, atol=1e-11 * scale_of(curve))
    if curve.is_rational:
        np.testing.assert_allclose(back.weights, curve.weights, rtol=1e-11)
    assert 0.0 <= error <= 1e-9
    assert_same_curve(back, curve)


def test_remove_knot_refuses_a_needed_knot():
    """A knot the curve needs is not removed at a tiny tolerance: removed == 0, an equal copy."""
    c = _cubic3d()
    result = c.remove_knot(0.2, 1, 1e-12)
    assert result.removed == 0 and result.error == 0.0
    np.testing.assert_array_equal(result.curve.knots, c.knots)
    np.testing.assert_array_equal(result.curve.points, c.points)
    # With a tolerance as big as the curve, it goes; the deviation is reported.
    loose = c.remove_knot(0.2, 1, 100.0)
    assert loose.removed == 1 and loose.curve.control_point_count == 7
    assert 1e-6 < loose.error <= 100.0
    assert multiplicity(loose.curve.knots, 0.2) == 0


def test_remove_knot_stops_at_the_first_failure():
    """0.5 has multiplicity 2 in the cubic (C1); one more copy is removable, the original two
    are not at 1e-9."""
    c = _cubic3d()
    triple = c.insert_knot(0.5)
    result = triple.remove_knot(0.5, 3, tol=1e-9)
    assert result.removed == 1
    np.testing.assert_array_equal(result.curve.knots, c.knots)
    assert_same_curve(result.curve, c)


def test_remove_knot_of_the_rational_circle():
    c = _circle2d()
    # Every double knot of the circle is needed (C1 joints of quarter arcs).
    for u in (0.25, 0.5, 0.75):
        assert c.remove_knot(u, 1, 1e-9).removed == 0
    refined = c.refine([0.1, 0.6, 0.6])
    back = refined.remove_knot(0.6, 2).curve.remove_knot(0.1).curve
    np.testing.assert_array_equal(back.knots, c.knots)
    assert_same_curve(back, c)


def test_remove_knot_zero_times(curve):
    t = interior(curve)
    if not len(t):
        pytest.skip("no interior knot")
    result = curve.remove_knot(t[0], 0)
    assert result.removed == 0 and result.error == 0.0
    np.testing.assert_array_equal(result.curve.knots, curve.knots)


# --- elevate_degree --------------------------------------------------------------------------


@pytest.mark.parametrize("times", [1, 2, 5])
def test_elevate_degree(curve, times):
    new = curve.elevate_degree(times)
    p = curve.degree
    assert new.degree == p + times
    assert new.is_rational == curve.is_rational and new.dimension == curve.dimension
    assert new.domain == curve.domain
    assert is_clamped(new)  # unclamped input is clamped first
    segments = len(breakpoints(curve)) - 1
    clamped = curve.clamp()
    assert new.control_point_count == clamped.control_point_count + times * segments
    # Every interior knot keeps its continuity: its multiplicity grows by `times`.
    for u in np.unique(interior(curve)):
        assert multiplicity(new.knots, u) == multiplicity(curve.knots, u) + times
    assert_same_curve(new, curve)


def test_elevate_degree_to_the_maximum():
    c = _cubic3d()
    top = c.elevate_degree(22)
    assert top.degree == 25
    assert_same_curve(top, c, rel=1e-10)
    q = knotwork.NurbsCurve(1, [0, 0, 1, 1], [[0.0, 0.0], [2.0, 1.0]])
    assert_same_curve(q.elevate_degree(24), q)


def test_elevate_degree_defaults_and_zero(curve):
    assert curve.elevate_degree().degree == curve.degree + 1
    same = curve.elevate_degree(0)
    np.testing.assert_array_equal(same.knots, curve.knots)
    np.testing.assert_array_equal(same.points, curve.points)


# --- clamp -----------------------------------------------------------------------------------


def test_clamp(curve):
    new = curve.clamp()
    p = curve.degree
    a, b = curve.domain
    assert is_clamped(new) and new.domain == (a, b)
    assert new.knots[0] == a and new.knots[-1] == b
    assert multiplicity(new.knots, a) == p + 1 and multiplicity(new.knots, b) == p + 1
    np.testing.assert_array_equal(interior(new), interior(curve))
    assert new.control_point_count == len(new.knots) - p - 1
    # A clamped curve starts and ends at its end control points.
    np.testing.assert_allclose(new.points[0], curve.evaluate(a), rtol=0, atol=1e-13 * scale_of(curve))
    np.testing.assert_allclose(new.points[-1], curve.evaluate(b), rtol=0, atol=1e-13 * scale_of(curve))
    assert_same_curve(new, curve)
    if is_clamped(curve):
        np.testing.assert_array_equal(new.knots, curve.knots)
        np.testing.assert_array_equal(new.points, curve.points)


# --- split / segment -------------------------------------------------------------------------


@pytest.mark.parametrize("frac", [0.31, 0.5, 0.77])
def test_split(curve, frac):
    a, b = curve.domain
    t = an_interior_parameter(curve, frac)
    left, right = curve.split(t)
    p = curve.degree
    assert left.domain == (a, t) and right.domain == (t, b)
    assert left.degree == right.degree == p
    assert left.is_rational == right.is_rational == curve.is_rational
    # Clamped at t: both interpolate C(t) with their last / first control point.
    assert multiplicity(left.knots, t) == p + 1 and left.knots[-1] == t
    assert multiplicity(right.knots, t) == p + 1 and right.knots[0] == t
    scale = scale_of(curve)
    np.testing.assert_allclose(left.points[-1], curve.evaluate(t), rtol=0, atol=1e-13 * scale)
    np.testing.assert_array_equal(left.points[-1], right.points[0])
    # At a and b they keep the original knots.
    np.testing.assert_array_equal(left.knots[: p + 1], curve.knots[: p + 1])
    np.testing.assert_array_equal(right.knots[-(p + 1) :], curve.knots[-(p + 1) :])
    # The pieces are the original over their sub-domains.
    assert_same_curve(left, curve, ts=samples(a, t))
    assert_same_curve(right, curve, ts=samples(t, b))
    # Together they have the control points of the curve with t inserted to full multiplicity.
    have = multiplicity(curve.knots, t)
    assert left.control_point_count + right.control_point_count == curve.control_point_count + (p - have) + 1


def test_split_at_an_existing_knot():
    c = _cubic3d()
    left, right = c.split(0.5)  # multiplicity 2 there already
    assert left.domain == (0.0, 0.5) and right.domain == (0.5, 1.0)
    assert_same_curve(left, c, ts=samples(0, 0.5))
    assert_same_curve(right, c, ts=samples(0.5, 1))


@pytest.mark.parametrize("fracs", [(0.2, 0.7), (0.0, 0.45), (0.55, 1.0), (0.0, 1.0), (0.3, 0.3000001)])
def test_segment(curve, fracs):
    a, b = curve.domain
    t0, t1 = (an_interior_parameter(curve, f) for f in fracs)
    t0 = a if fracs[0] == 0.0 else t0
    t1 = b if fracs[1] == 1.0 else t1
    seg = curve.segment(t0, t1)
    assert seg.domain == (t0, t1)
    assert seg.degree == curve.degree and seg.is_rational == curve.is_rational
    assert_same_curve(seg, curve, ts=samples(t0, t1))
    p = curve.degree
    # Clamped at every end that lies inside the original's domain.
    if t0 > a:
        assert multiplicity(seg.knots, t0) == p + 1 and seg.knots[0] == t0
    if t1 < b:
        assert multiplicity(seg.knots, t1) == p + 1 and seg.knots[-1] == t1


def test_segment_of_the_whole_domain_is_the_clamped_curve(curve):
    seg = curve.segment(*curve.domain)
    clamped = curve.clamp()
    np.testing.assert_array_equal(seg.knots, clamped.knots)
    np.testing.assert_allclose(seg.points, clamped.points, rtol=0, atol=1e-13 * scale_of(curve))


# --- to_bezier -------------------------------------------------------------------------------


def test_to_bezier(curve):
    pieces = curve.to_bezier()
    br = breakpoints(curve)
    assert isinstance(pieces, list) and len(pieces) == len(br) - 1
    p = curve.degree
    for piece, lo, hi in zip(pieces, br[:-1], br[1:]):
        assert type(piece) is knotwork.NurbsCurve
        assert piece.degree == p and piece.control_point_count == p + 1
        assert piece.dimension == curve.dimension and piece.is_rational == curve.is_rational
        np.testing.assert_array_equal(piece.knots, [lo] * (p + 1) + [hi] * (p + 1))
        assert piece.domain == (lo, hi)
        assert_same_curve(piece, curve, ts=samples(lo, hi))
    # Consecutive pieces meet.
    for left, right in zip(pieces, pieces[1:]):
        np.testing.assert_allclose(left.points[-1], right.points[0], rtol=0, atol=1e-12 * scale_of(curve))


def test_to_bezier_pieces_own_their_handles():
    c = _circle2d()
    ts = samples(0.25, 0.5)
    expected = c.evaluate(ts)
    pieces = c.to_bezier()
    finalizers = [piece._finalizer for piece in pieces]
    assert len({int(ctypes.cast(piece._handle, ctypes.c_void_p).value) for piece in pieces}) == 4
    del c
    gc.collect()
    np.testing.assert_allclose(pieces[1].evaluate(ts), expected, rtol=0, atol=1e-15)
    del pieces
    gc.collect()
    assert not any(f.alive for f in finalizers)


def test_to_bezier_frees_the_list_once_even_on_failure(monkeypatch):
    c = _cubic3d()
    freed = []
    real_free = _ffi.lib.kw_nurbs_curve_list_free
    real_get = _ffi.lib.kw_nurbs_curve_list_get

    def counting_free(lst):
        freed.append(ctypes.cast(lst, ctypes.c_void_p).value)
        real_free(lst)

    monkeypatch.setattr(_ffi.lib, "kw_nurbs_curve_list_free", counting_free)
    assert len(c.to_bezier()) == 4  # breakpoints 0, 0.2, 0.5, 0.9, 1
    assert len(freed) == 1 and freed[0]

    calls = []

    def failing_get(lst, index, out):
        calls.append(index)
        return real_get(lst, index + 100, out)  # out of range: INDEX_OUT_OF_RANGE

    monkeypatch.setattr(_ffi.lib, "kw_nurbs_curve_list_get", failing_get)
    with pytest.raises(knotwork.IndexOutOfRangeError, match="index 100 out of range \\(length 4\\)"):
        c.to_bezier()
    assert calls == [0] and len(freed) == 2


# --- reverse / reparameterize ----------------------------------------------------------------


def test_reverse(curve):
    a, b = curve.domain
    rev = curve.reverse()
    assert rev.domain == (a, b)
    assert rev.degree == curve.degree and rev.control_point_count == curve.control_point_count
    np.testing.assert_array_equal(rev.points, curve.points[::-1])
    if curve.is_rational:
        np.testing.assert_array_equal(rev.weights, curve.weights[::-1])
    np.testing.assert_allclose(rev.knots, (a + b - curve.knots)[::-1], rtol=0, atol=1e-15 * max(abs(a), abs(b), 1))
    assert_same_curve(rev, curve, t_map=lambda t: np.clip(a + b - t, a, b))  # (a + b - t rounds)
    np.testing.assert_allclose(rev.evaluate(a), curve.evaluate(b), rtol=0, atol=1e-13 * scale_of(curve))
    twice = rev.reverse()
    assert twice.domain == (a, b)
    assert_same_curve(twice, curve)


@pytest.mark.parametrize("start,end", [(0.0, 1.0), (-3.0, 7.5), (1e6, 1e6 + 1e-3), (2.0, 2.5)])
def test_reparameterize(curve, start, end):
    a, b = curve.domain
    new = curve.reparameterize(start, end)
    assert new.domain == (start, end)
    np.testing.assert_array_equal(new.points, curve.points)
    if curve.is_rational:
        np.testing.assert_array_equal(new.weights, curve.weights)
    assert new.degree == curve.degree
    assert np.all(np.diff(new.knots) >= 0)

    def to_new(t):
        u = start + (t - a) * (end - start) / (b - a)
        u[0], u[-1] = start, end
        return np.clip(u, start, end)

    # Near 1e6 a double resolves the 1e-3 wide domain only to ~1e-7 of its width: the
    # parameters themselves are that far off, not the curve.
    rel = 1e-12 if end - start > 1e-2 else 1e-5
    assert_same_curve(new, curve, t_map=to_new, rel=rel)


# --- the exact conics ------------------------------------------------------------------------


def frame(normal):
    """The library's documented start direction of a circle: along normal × e for the axis e
    least aligned with the normal."""
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    e = np.eye(3)[int(np.argmin(np.abs(n)))]
    x = np.cross(n, e)
    x /= np.linalg.norm(x)
    return n, x, np.cross(n, x)


@pytest.mark.parametrize("normal", [(0, 0, 1), (1, 2, 3), (0, -1, 1e-3), (-5, 0, 0), (0, 2, 0)])
@pytest.mark.parametrize("center,radius", [((1.0, -2.0, 0.5), 2.5), ((0, 0, 0), 1.0), ((1e3, 0, -7), 1e-2)])
def test_circle_is_exact(normal, center, radius):
    c = knotwork.circle(center, normal, radius)
    assert (c.degree, c.dimension, c.control_point_count, c.is_rational) == (2, 3, 9, True)
    assert c.domain == (0.0, 1.0) and is_clamped(c)
    center = np.asarray(center, float)
    pts = c.evaluate(samples(0, 1, 1000))
    r = np.linalg.norm(pts - center, axis=1)
    assert np.max(np.abs(r - radius)) <= 1e-14 * radius + 4e-16 * np.linalg.norm(center)
    n, x, y = frame(normal)
    assert np.max(np.abs((pts - center) @ n)) <= 1e-14 * radius + 4e-16 * np.linalg.norm(center)
    # Starts and ends at center + radius x̂; counter-clockwise seen from the normal's tip.
    scale = radius + np.linalg.norm(center)
    np.testing.assert_allclose(c.evaluate(0.0), center + radius * x, rtol=0, atol=1e-15 * scale)
    np.testing.assert_allclose(c.evaluate(1.0), center + radius * x, rtol=0, atol=1e-15 * scale)
    np.testing.assert_allclose(c.evaluate(0.25), center + radius * y, rtol=0, atol=1e-15 * scale)
    d = c.derivatives(0.1, 1)
    assert np.dot(np.cross(d[0] - center, d[1]), n) > 0
    # The angle grows monotonically over the whole turn.
    ang = np.unwrap(np.arctan2((pts - center) @ y, (pts - center) @ x))
    assert np.all(np.diff(ang) > 0) and abs(ang[-1] - ang[0] - 2 * np.pi) <= 1e-12


@pytest.mark.parametrize(
    "start,end",
    [(0.0, 0.3), (0.5, 0.5 + np.pi / 2), (-1.0, 2.0), (1.0, 1.0 + 1.5 * np.pi), (0.0, 2 * np.pi), (-np.pi, np.pi - 1e-9)],
)
def test_arc_is_exact(start, end):
    center = np.array([0.5, -1.0, 2.0])
    xa, ya = np.array([3.0, 3.0, 0.0]), np.array([-1.0, 1.0, 1.0])  # perpendicular, not unit
    radius = 1.75
    c = knotwork.arc(center, xa, ya, radius, start, end)
    assert (c.degree, c.dimension, c.is_rational, c.domain) == (2, 3, True, (0.0, 1.0))
    narcs = max(1, math.ceil((end - start) / (np.pi / 2) - 1e-12))
    assert c.control_point_count == 2 * narcs + 1
    x, y = xa / np.linalg.norm(xa), ya / np.linalg.norm(ya)
    n = np.cross(x, y)
    pts = c.evaluate(samples(0, 1, 1000))
    r = np.linalg.norm(pts - center, axis=1)
    assert np.max(np.abs(r - radius)) <= 1e-14 * radius
    assert np.max(np.abs((pts - center) @ n)) <= 1e-14 * radius
    at = lambda th: center + radius * (np.cos(th) * x + np.sin(th) * y)  # noqa: E731
    np.testing.assert_allclose(c.evaluate(0.0), at(start), rtol=0, atol=1e-14)
    np.testing.assert_allclose(c.evaluate(1.0), at(end), rtol=0, atol=1e-14)
    ang = np.unwrap(np.arctan2((pts - center) @ y, (pts - center) @ x))
    assert np.all(np.diff(ang) > 0)
    assert abs((ang[-1] - ang[0]) - (end - start)) <= 1e-12


def test_ellipse_arc_is_exact():
    center = np.array([1.0, 2.0, -3.0])
    xa, ya = np.array([0.0, 0.0, 2.0]), np.array([0.0, -5.0, 0.0])
    x, y = xa / 2, ya / 5
    for rx, ry, start, end in [(3.0, 0.5, 0.0, 2 * np.pi), (0.2, 4.0, -0.3, 2.1), (1.0, 1e-3, 1.0, 1.2)]:
        c = knotwork.ellipse_arc(center, xa, ya, rx, ry, start, end)
        assert c.domain == (0.0, 1.0) and c.degree == 2 and c.is_rational
        pts = c.evaluate(samples(0, 1, 1000)) - center
        u, v = pts @ x, pts @ y
        # (Relative to the thinner semi-axis: rounding of the points is relative to |center|.)
        assert np.max(np.abs((u / rx) ** 2 + (v / ry) ** 2 - 1)) <= 1e-14 * max(1.0, np.linalg.norm(center) / min(rx, ry))
        assert np.max(np.abs(pts @ np.cross(x, y))) <= 1e-14 * max(rx, ry)
        for s, th in ((0.0, start), (1.0, end)):
            want = center + rx * np.cos(th) * x + ry * np.sin(th) * y
            np.testing.assert_allclose(c.evaluate(s), want, rtol=0, atol=1e-14 * np.linalg.norm(center))


def test_arc_is_a_circular_ellipse_arc():
    args = ([0, 0, 0], [1, 0, 0], [0, 1, 0])
    a = knotwork.arc(*args, 2.0, 0.1, 2.0)
    e = knotwork.ellipse_arc(*args, 2.0, 2.0, 0.1, 2.0)
    np.testing.assert_array_equal(a.knots, e.knots)
    np.testing.assert_array_equal(a.points, e.points)
    np.testing.assert_array_equal(a.weights, e.weights)


def test_conics_work_with_the_operations():
    c = knotwork.circle([0, 0, 0], [0, 0, 1], 3.0)
    for piece in c.to_bezier():
        pts = piece.evaluate(samples(*piece.domain))
        assert np.max(np.abs(np.linalg.norm(pts, axis=1) - 3.0)) <= 1e-14 * 3
    elevated = c.elevate_degree(2)
    assert_same_curve(elevated, c)
    left, right = c.split(0.3)
    assert_same_curve(left, c, ts=samples(0, 0.3))
    assert_same_curve(right, c, ts=samples(0.3, 1))


# --- errors ----------------------------------------------------------------------------------


def expect(info, cls, status, *bases):
    e = info.value
    assert type(e) is cls and isinstance(e, knotwork.KnotworkError)
    for base in bases:
        assert isinstance(e, base)
    assert e.status == status and e.status_name == status.c_name
    assert str(e) == e.message and e.message
    return e.message


@pytest.mark.parametrize("t", [-0.1, 1.5, math.nan, math.inf])
def test_insert_knot_out_of_domain(t):
    c = _cubic3d()
    with pytest.raises(knotwork.ParameterOutOfDomainError) as info:
        c.insert_knot(t)
    msg = expect(info, knotwork.ParameterOutOfDomainError, knotwork.Status.PARAMETER_OUT_OF_DOMAIN, ValueError)
    assert "domain [0.0, 1.0]" in msg


def test_insert_knot_multiplicity_too_high():
    c = _cubic3d()
    with pytest.raises(knotwork.KnotMultiplicityError) as info:
        c.insert_knot(0.5, 2)  # 0.5 has multiplicity 2 in a cubic: 4 > 3
    msg = expect(info, knotwork.KnotMultiplicityError, knotwork.Status.KNOT_MULTIPLICITY, ValueError)
    assert msg == "knot 0.5 starting at index 5 has multiplicity 4, at most 3 allowed there"
    with pytest.raises(knotwork.KnotMultiplicityError, match="multiplicity 4, at most 3"):
        c.insert_knot(0.3, 4)
    with pytest.raises(knotwork.KnotMultiplicityError, match="multiplicity 5, at most 4"):
        c.insert_knot(0.0, 1)  # the clamped end already has degree + 1 copies


def test_refine_decreasing_names_the_index():
    c = _cubic3d()
    with pytest.raises(knotwork.KnotsDecreasingError) as info:
        c.refine([0.1, 0.4, 0.3, 0.8])
    msg = expect(info, knotwork.KnotsDecreasingError, knotwork.Status.KNOTS_DECREASING, ValueError)
    assert "at index 2" in msg and "0.3 < 0.4" in msg


def test_refine_errors():
    c = _cubic3d()
    with pytest.raises(knotwork.ParameterOutOfDomainError, match="parameter 1.5 outside"):
        c.refine([0.2, 1.5])
    with pytest.raises(knotwork.ParameterOutOfDomainError, match="NaN"):
        c.refine([math.nan])
    with pytest.raises(knotwork.KnotMultiplicityError):
        c.refine([0.5, 0.5])
    with pytest.raises(ValueError, match="1-D") as info:
        c.refine([[0.1, 0.2]])
    assert not isinstance(info.value, knotwork.KnotworkError)


@pytest.mark.parametrize(
    "tol,shown", [(0.0, "0.0"), (-0.0, "-0.0"), (-1e-9, "-1e-9"), (math.nan, "NaN"), (math.inf, "inf"), (-math.inf, "-inf")]
)
def test_remove_knot_invalid_tolerance(tol, shown):
    c = _cubic3d()
    with pytest.raises(knotwork.InvalidToleranceError) as info:
        c.remove_knot(0.5, 1, tol)
    msg = expect(info, knotwork.InvalidToleranceError, knotwork.Status.INVALID_TOLERANCE, ValueError)
    assert msg == f"tolerance {shown} is not positive and finite"


@pytest.mark.parametrize("u", [0.3, 0.0, 1.0, -1.0, math.nan])
def test_remove_knot_not_a_knot(u):
    """Only interior knots can be removed: not a value between knots, nor a domain end."""
    c = _cubic3d()
    with pytest.raises(knotwork.KnotNotFoundError) as info:
        c.remove_knot(u)
    msg = expect(info, knotwork.KnotNotFoundError, knotwork.Status.KNOT_NOT_FOUND, ValueError, LookupError)
    assert msg.endswith("is not an interior knot of the curve")


def test_remove_knot_too_many_times():
    c = _cubic3d()
    with pytest.raises(knotwork.MultiplicityExceededError) as info:
        c.remove_knot(0.5, 3)
    msg = expect(info, knotwork.MultiplicityExceededError, knotwork.Status.MULTIPLICITY_EXCEEDED, ValueError)
    assert msg == "knot 0.5 has multiplicity 2, cannot remove it 3 times"


def test_remove_knot_error_order():
    """The tolerance is checked first, then the knot, then the count."""
    c = _cubic3d()
    with pytest.raises(knotwork.InvalidToleranceError):
        c.remove_knot(0.3, 5, 0.0)
    with pytest.raises(knotwork.KnotNotFoundError):
        c.remove_knot(0.3, 5, 1e-9)


@pytest.mark.parametrize("which", ["start", "end", "below", "above", "nan"])
def test_split_at_the_domain_ends(curve, which):
    a, b = curve.domain
    t = {"start": a, "end": b, "below": a - 1, "above": b + 1, "nan": math.nan}[which]
    with pytest.raises(knotwork.ParameterOutOfDomainError) as info:
        curve.split(t)
    expect(info, knotwork.ParameterOutOfDomainError, knotwork.Status.PARAMETER_OUT_OF_DOMAIN, ValueError)


def test_segment_errors():
    c = _cubic3d()
    with pytest.raises(knotwork.InvalidArgumentError, match=r"segment \[0.6, 0.4\] is empty or reversed"):
        c.segment(0.6, 0.4)
    with pytest.raises(knotwork.InvalidArgumentError, match="empty"):
        c.segment(0.5, 0.5)
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        c.segment(-0.5, 0.5)
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        c.segment(0.5, math.nan)


@pytest.mark.parametrize("times", [23, 100, 2**32])
def test_elevate_beyond_degree_25(times):
    c = _cubic3d()
    with pytest.raises(knotwork.InvalidDegreeError) as info:
        c.elevate_degree(times)
    msg = expect(info, knotwork.InvalidDegreeError, knotwork.Status.INVALID_DEGREE, ValueError)
    assert msg == f"degree {3 + times} outside the supported range 1..=25"


@pytest.mark.parametrize("start,end", [(1.0, 1.0), (2.0, 1.0), (0.0, math.inf), (math.nan, 1.0), (-math.inf, 0.0)])
def test_reparameterize_errors(start, end):
    c = _cubic3d()
    with pytest.raises(knotwork.InvalidArgumentError, match="not a finite, non-empty interval"):
        c.reparameterize(start, end)


@pytest.mark.parametrize("radius", [0.0, -1.0, math.nan, math.inf])
def test_circle_bad_radius(radius):
    with pytest.raises(knotwork.InvalidArgumentError) as info:
        knotwork.circle([0, 0, 0], [0, 0, 1], radius)
    msg = expect(info, knotwork.InvalidArgumentError, knotwork.Status.INVALID_ARGUMENT, ValueError)
    assert "must be positive and finite" in msg


@pytest.mark.parametrize("normal", [(0, 0, 0), (math.nan, 0, 1), (0, math.inf, 0)])
def test_circle_bad_normal(normal):
    with pytest.raises(knotwork.InvalidArgumentError, match="normal"):
        knotwork.circle([0, 0, 0], normal, 1.0)


def test_circle_bad_center():
    with pytest.raises(knotwork.InvalidArgumentError, match="center"):
        knotwork.circle([0, math.nan, 0], [0, 0, 1], 1.0)


def test_arc_non_perpendicular_axes():
    with pytest.raises(knotwork.InvalidArgumentError) as info:
        knotwork.arc([0, 0, 0], [1, 0, 0], [1, 1, 0], 1.0, 0.0, 1.0)
    msg = expect(info, knotwork.InvalidArgumentError, knotwork.Status.INVALID_ARGUMENT, ValueError)
    assert "not perpendicular" in msg
    with pytest.raises(knotwork.InvalidArgumentError, match="not perpendicular"):
        knotwork.ellipse_arc([0, 0, 0], [1, 0, 0], [1e-9, 1, 0], 1.0, 2.0, 0.0, 1.0)


@pytest.mark.parametrize(
    "args,match",
    [
        (([1, 0, 0], [0, 0, 0], 1.0, 1.0, 0.0, 1.0), "zero length"),
        (([1, 0, 0], [0, 1, 0], 1.0, 1.0, 1.0, 1.0), "sweep"),
        (([1, 0, 0], [0, 1, 0], 1.0, 1.0, 2.0, 1.0), "sweep"),
        (([1, 0, 0], [0, 1, 0], 1.0, 1.0, 0.0, 7.0), "sweep"),
        (([1, 0, 0], [0, 1, 0], 1.0, 1.0, 0.0, math.nan), "sweep"),
        (([1, 0, 0], [0, 1, 0], 0.0, 1.0, 0.0, 1.0), "rx"),
        (([1, 0, 0], [0, 1, 0], 1.0, -2.0, 0.0, 1.0), "ry"),
        (([1, 0, math.inf], [0, 1, 0], 1.0, 1.0, 0.0, 1.0), "x axis"),
    ],
)
def test_ellipse_arc_errors(args, match):
    with pytest.raises(knotwork.InvalidArgumentError, match=match):
        knotwork.ellipse_arc([0, 0, 0], *args)


def test_python_side_argument_errors():
    c = _cubic3d()
    plain_value_errors = [
        lambda: c.insert_knot(0.5, -1),
        lambda: c.elevate_degree(-2),
        lambda: c.remove_knot(0.5, -1),
        lambda: knotwork.circle([0, 0], [0, 0, 1], 1.0),
        lambda: knotwork.circle([0, 0, 0], [[0, 0, 1]], 1.0),
        lambda: knotwork.arc([0, 0, 0, 0], [1, 0, 0], [0, 1, 0], 1.0, 0.0, 1.0),
    ]
    for make in plain_value_errors:
        with pytest.raises(ValueError) as info:
            make()
        assert not isinstance(info.value, knotwork.KnotworkError)
    type_errors = [
        lambda: c.insert_knot(0.5, 1.0),
        lambda: c.insert_knot("0.5"),
        lambda: c.insert_knot([0.5]),
        lambda: c.split(0.5 + 1j),
        lambda: c.remove_knot(0.5, 1, "tiny"),
        lambda: c.segment(None, 0.5),
        lambda: knotwork.circle([0, 0, 1j], [0, 0, 1], 1.0),
    ]
    for make in type_errors:
        with pytest.raises(TypeError):
            make()
    with pytest.raises(OverflowError):
        c.insert_knot(0.5, 2**64)


def test_index_out_of_range_through_the_list_api():
    """The public API never asks for a list index it has not checked; the low-level list API
    reports one as IndexOutOfRangeError (also an IndexError)."""
    c = _cubic3d()
    lst = _ffi.CurveListPtr()
    _ffi.check(_ffi.lib.kw_nurbs_curve_to_bezier(c._handle, byref(lst)))
    try:
        n = c_size_t()
        _ffi.check(_ffi.lib.kw_nurbs_curve_list_len(lst, byref(n)))
        assert n.value == 4  # breakpoints 0, 0.2, 0.5, 0.9, 1
        out = _ffi.CurvePtr()
        for index in (4, 5, 2**64 - 1):
            with pytest.raises(knotwork.IndexOutOfRangeError) as info:
                _ffi.check(_ffi.lib.kw_nurbs_curve_list_get(lst, index, byref(out)))
            msg = expect(info, knotwork.IndexOutOfRangeError, knotwork.Status.INDEX_OUT_OF_RANGE, IndexError, LookupError)
            assert not isinstance(info.value, ValueError)
            assert msg == f"index {index} out of range (length 4)"
            assert not out  # *out untouched on failure
        _ffi.check(_ffi.lib.kw_nurbs_curve_list_get(lst, 3, byref(out)))
        last = knotwork.NurbsCurve._from_handle(out)
    finally:
        _ffi.lib.kw_nurbs_curve_list_free(lst)
    # The curve from the list outlives the list.
    assert last.domain == (0.9, 1.0)
    assert_same_curve(last, c, ts=samples(0.9, 1.0))
    with pytest.raises(knotwork.NullPointerError, match="`list` is NULL"):
        _ffi.check(_ffi.lib.kw_nurbs_curve_list_len(None, byref(n)))
    _ffi.lib.kw_nurbs_curve_list_free(None)  # a no-op


def test_new_statuses_are_exported():
    for name, cls, bases in [
        ("INDEX_OUT_OF_RANGE", knotwork.IndexOutOfRangeError, (IndexError,)),
        ("INVALID_TOLERANCE", knotwork.InvalidToleranceError, (ValueError,)),
        ("KNOT_NOT_FOUND", knotwork.KnotNotFoundError, (ValueError, LookupError)),
        ("MULTIPLICITY_EXCEEDED", knotwork.MultiplicityExceededError, (ValueError,)),
        ("REPEATED_PARAMETER", knotwork.RepeatedParameterError, (ValueError,)),
        ("COINCIDENT_POINTS", knotwork.CoincidentPointsError, (ValueError,)),
        ("TOO_MANY_LEVELS", knotwork.TooManyLevelsError, (ValueError,)),
        ("NOT_CONVERGED", knotwork.NotConvergedError, (ArithmeticError,)),
        ("ILL_CONDITIONED", knotwork.IllConditionedError, (ArithmeticError,)),
    ]:
        status = knotwork.Status[name]
        assert knotwork.error_class_for(status) is cls and cls.status_code is status
        assert _ffi.status_name(int(status)) == "KW_STATUS_" + name
        assert cls.__name__ in knotwork.__all__
        assert all(issubclass(cls, b) for b in bases)
    for name in ("circle", "arc", "ellipse_arc", "KnotRemoval"):
        assert name in knotwork.__all__ and hasattr(knotwork, name)


# --- results are independent curves ----------------------------------------------------------


def test_results_outlive_their_input():
    c = _unclamped_rational()
    ts = samples(*c.domain)
    expected = c.evaluate(ts)
    results = [
        c.insert_knot(1.3),
        c.refine([1.0, 2.0]),
        c.elevate_degree(),
        c.clamp(),
        c.reparameterize(0.5, 3.0),
        c.insert_knot(1.3).remove_knot(1.3).curve,
    ]
    left, right = c.split(1.7)
    fin = c._finalizer
    del c
    gc.collect()
    assert not fin.alive
    for r in results:
        np.testing.assert_allclose(r.evaluate(ts), expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    np.testing.assert_allclose(left.evaluate(1.7), right.evaluate(1.7), rtol=0, atol=1e-13)


def test_operations_do_not_leak():
    import os

    def rss():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")

    knots = np.concatenate([[0, 0, 0, 0], np.linspace(0, 1, 400)[1:-1], [1, 1, 1, 1]])
    c = knotwork.NurbsCurve(3, knots, np.random.default_rng(0).normal(size=(402, 3)), np.full(402, 1.5))

    def churn(n):
        for _ in range(n):
            c.split(0.5)
            c.to_bezier()
            c.remove_knot(knots[100])

    churn(20)
    gc.collect()
    before = rss()
    churn(300)  # each round makes ~1200 curves (~40 MiB per round if leaked)
    gc.collect()
    grown = rss() - before
    assert grown < 64 * 2**20, f"RSS grew by {grown / 2**20:.1f} MiB"


# --- known library bugs (see the report): size_t overflow in the count checks ----------------


def test_elevate_degree_huge_times_is_an_error():
    c = _cubic3d()
    with pytest.raises(knotwork.InvalidDegreeError):
        c.elevate_degree(2**64 - 1)


def test_insert_knot_huge_times_is_an_error():
    c = _cubic3d()
    with pytest.raises(knotwork.KnotMultiplicityError):
        c.insert_knot(0.5, 2**64 - 1)


def test_refine_oslo_equals_refine():
    c = _cubic3d()
    a, b = c.domain
    knots = np.sort(np.random.default_rng(5).uniform(a, b, 25))
    r, o = c.refine(knots), c.refine_oslo(knots)
    assert np.array_equal(r.knots, o.knots)
    assert np.max(np.abs(r.points - o.points)) <= 1e-12 * np.max(np.abs(r.points))
    with pytest.raises(knotwork.KnotsDecreasingError, match="index 1"):
        c.refine_oslo([0.6, 0.5])


def test_unclamp_keeps_the_curve():
    c = _cubic3d()
    u = c.unclamp()
    assert not np.all(u.knots[: u.degree + 1] == u.knots[0])
    ts = np.linspace(*c.domain, 200)
    assert np.max(np.abs(u.evaluate(ts) - c.evaluate(ts))) <= 1e-10 * np.max(np.abs(c.points))
    assert u.domain == c.domain


def test_conic_arc_through_a_point():
    # Parabola y = x^2 from (-1, 1) to (1, 1) through the origin: middle weight 1.
    c = knotwork.conic_arc([-1, 1, 0], [1, -2, 0], [1, 1, 0], [1, 2, 0], [0, 0, 0])
    assert abs(c.weights[1] - 1.0) <= 1e-15
    p = c.evaluate(np.linspace(0, 1, 101))
    assert np.max(np.abs(p[:, 1] - p[:, 0] ** 2)) <= 1e-14
    with pytest.raises(knotwork.InvalidArgumentError, match="parallel"):
        knotwork.conic_arc([0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0], [0.5, 0.2, 0])
