"""One test per C status reachable from Python: the exception class, that it is a
KnotworkError (and a ValueError where documented), its status code and name, and that its
message is exactly the C library's (read back through independent raw ctypes calls)."""

from __future__ import annotations

import math
import pickle
from ctypes import byref, c_size_t

import numpy as np
import pytest

import knotwork
from knotwork import _ffi
from conftest import circle_args

LINE_KNOTS = [0, 0, 1, 1]
LINE_PTS = [[0.0, 0.0], [1.0, 2.0]]
CUBIC_KNOTS = [0, 0, 0, 0, 0.5, 1, 1, 1, 1]
CUBIC_PTS = [[0, 0], [1, 2], [2, -1], [3, 1], [4, 0]]


def expect(exc_info, cls, status, value_error=True):
    e = exc_info.value
    assert type(e) is cls
    assert isinstance(e, knotwork.KnotworkError)
    assert isinstance(e, ValueError) is value_error
    assert e.status == status and isinstance(e.status, knotwork.Status)
    assert e.status_name == status.c_name == _ffi.status_name(int(status))
    assert str(e) == e.message and e.message
    assert e.args == (e.message,)
    return e


def construction_error(raw, cls, status, degree, knots, points, weights=None):
    """Builds a curve that must fail; checks the exception against the raw C call."""
    c_status, c_message = raw.new(degree, knots, points, weights)
    assert c_status == int(status)
    with pytest.raises(cls) as info:
        knotwork.NurbsCurve(degree, knots, points, weights)
    e = expect(info, cls, status)
    assert e.message == c_message
    return e.message


# --- 2xx: curve definitions -----------------------------------------------------------------


@pytest.mark.parametrize("degree", [0, 26, 1000])
def test_invalid_degree(raw, degree):
    msg = construction_error(
        raw, knotwork.InvalidDegreeError, knotwork.Status.INVALID_DEGREE, degree, LINE_KNOTS, LINE_PTS
    )
    assert msg == f"degree {degree} outside the supported range 1..=25"


def test_invalid_dimension_five(raw):
    pts = np.zeros((4, 5))
    msg = construction_error(
        raw, knotwork.InvalidDimensionError, knotwork.Status.INVALID_DIMENSION, 3, [0, 0, 0, 0, 1, 1, 1, 1], pts
    )
    assert msg == "dimension 5 outside the supported range 1..=4"


def test_invalid_dimension_zero(raw):
    construction_error(
        raw, knotwork.InvalidDimensionError, knotwork.Status.INVALID_DIMENSION, 1, LINE_KNOTS, np.zeros((2, 0))
    )


def test_knot_count_mismatch(raw):
    msg = construction_error(
        raw,
        knotwork.KnotCountMismatchError,
        knotwork.Status.KNOT_COUNT_MISMATCH,
        3,
        [0, 0, 0, 0, 0.5, 1, 1, 1],
        CUBIC_PTS,
    )
    assert "knot count 8" in msg and "= 9" in msg


def test_too_few_control_points(raw):
    msg = construction_error(
        raw,
        knotwork.TooFewControlPointsError,
        knotwork.Status.TOO_FEW_CONTROL_POINTS,
        3,
        [0, 0, 0, 0, 1, 1, 1],
        [[0, 0], [1, 1], [2, 0]],
    )
    assert msg == "3 control points given, at least degree + 1 = 4 needed"


def test_too_few_control_points_empty(raw):
    construction_error(
        raw, knotwork.TooFewControlPointsError, knotwork.Status.TOO_FEW_CONTROL_POINTS, 1, [], np.zeros((0, 2))
    )


def test_knots_decreasing_names_the_index(raw):
    knots = [0, 0, 0, 0, 0.6, 0.4, 1, 1, 1, 1]
    pts = np.arange(12.0).reshape(6, 2)
    msg = construction_error(raw, knotwork.KnotsDecreasingError, knotwork.Status.KNOTS_DECREASING, 3, knots, pts)
    assert "at index 5" in msg
    assert msg == "knot vector not non-decreasing at index 5 (0.4 < 0.6)"


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_knot(raw, bad):
    knots = [0, 0, 0, 0, bad, 1, 1, 1, 1]
    msg = construction_error(raw, knotwork.NonFiniteError, knotwork.Status.NON_FINITE, 3, knots, CUBIC_PTS)
    assert msg.startswith("knot at index 4 is not finite")


def test_non_finite_point(raw):
    pts = np.array(CUBIC_PTS, dtype=float)
    pts[2, 1] = np.nan
    msg = construction_error(raw, knotwork.NonFiniteError, knotwork.Status.NON_FINITE, 3, CUBIC_KNOTS, pts)
    assert msg == "control point coordinate at index 5 is not finite (NaN)"


def test_non_finite_weight(raw):
    w = [1, 1, np.nan, 1, 1]
    msg = construction_error(raw, knotwork.NonFiniteError, knotwork.Status.NON_FINITE, 3, CUBIC_KNOTS, CUBIC_PTS, w)
    assert msg == "weight at index 2 is not finite (NaN)"


def test_interior_knot_multiplicity(raw):
    knots = [0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1]  # degree 2: interior multiplicity 3 > 2
    pts = np.arange(12.0).reshape(6, 2)
    msg = construction_error(raw, knotwork.KnotMultiplicityError, knotwork.Status.KNOT_MULTIPLICITY, 2, knots, pts)
    assert "multiplicity 3, at most 2" in msg and "index 3" in msg


def test_end_knot_multiplicity(raw):
    knots = [0, 0, 0, 0, 1, 1, 1]  # degree 2: end multiplicity 4 > 3
    construction_error(
        raw, knotwork.KnotMultiplicityError, knotwork.Status.KNOT_MULTIPLICITY, 2, knots, np.zeros((4, 2))
    )


@pytest.mark.parametrize("bad", [0.0, -1.0, -0.0])
def test_invalid_weight(raw, bad):
    w = [1, 1, 1, bad, 1]
    msg = construction_error(raw, knotwork.InvalidWeightError, knotwork.Status.INVALID_WEIGHT, 3, CUBIC_KNOTS, CUBIC_PTS, w)
    assert msg.startswith("weight at index 3 is ")
    assert msg.endswith("weights must be > 0")


def test_empty_domain(raw):
    # Degree 2, 3 points: domain [u2, u3] = [2, 2]; the double knot is allowed inside.
    msg = construction_error(
        raw, knotwork.EmptyDomainError, knotwork.Status.EMPTY_DOMAIN, 2, [0, 1, 2, 2, 3, 4], np.zeros((3, 2))
    )
    assert msg == "parametric domain [2.0, 2.0] is empty"


# --- 1xx: counts and parameters -------------------------------------------------------------


@pytest.mark.parametrize("count", [0, 4, 6])
def test_weights_count_mismatch(raw, count):
    w = np.ones(count)
    msg = construction_error(raw, knotwork.CountMismatchError, knotwork.Status.COUNT_MISMATCH, 3, CUBIC_KNOTS, CUBIC_PTS, w)
    assert msg == f"{count} weights given, 5 required"


@pytest.fixture
def curve_and_raw_handle(raw):
    curve = knotwork.NurbsCurve(3, CUBIC_KNOTS, CUBIC_PTS)
    h = raw.handle(3, CUBIC_KNOTS, np.array(CUBIC_PTS, dtype=float))
    yield curve, h
    raw.lib.kw_nurbs_curve_free(h)


BAD_PARAMS = [1.5, -1e-300, math.nan, math.inf, -math.inf, 1 + 2**-52]


@pytest.mark.parametrize("t", BAD_PARAMS)
def test_evaluate_out_of_domain(raw, curve_and_raw_handle, t):
    curve, h = curve_and_raw_handle
    c_status, c_message = raw.evaluate(h, t, 2)
    with pytest.raises(knotwork.ParameterOutOfDomainError) as info:
        curve.evaluate(t)
    e = expect(info, knotwork.ParameterOutOfDomainError, knotwork.Status.PARAMETER_OUT_OF_DOMAIN)
    assert c_status == 107 and e.message == c_message
    if math.isnan(t):
        assert e.message == "parameter is NaN (domain [0.0, 1.0])"
    else:
        assert e.message.endswith("outside the domain [0.0, 1.0]")


@pytest.mark.parametrize("t", BAD_PARAMS)
def test_evaluate_many_out_of_domain(raw, curve_and_raw_handle, t):
    curve, h = curve_and_raw_handle
    ts = np.linspace(0, 1, 50)
    ts[37] = t
    c_status, c_message, _ = raw.evaluate_many(h, ts, 2)
    with pytest.raises(knotwork.ParameterOutOfDomainError) as info:
        curve.evaluate(ts)
    e = expect(info, knotwork.ParameterOutOfDomainError, knotwork.Status.PARAMETER_OUT_OF_DOMAIN)
    assert c_status == 107 and e.message == c_message


def test_evaluate_many_checks_before_writing(raw, curve_and_raw_handle):
    """The C contract: on a bad parameter nothing is written (also on the parallel path)."""
    _, h = curve_and_raw_handle
    for n in (10, 40000):
        ts = np.linspace(0, 1, n)
        ts[-1] = np.nan
        status, message, out = raw.evaluate_many(h, ts, 2, fill=-7.0)
        assert status == 107 and "NaN" in message
        assert np.all(out == -7.0)


@pytest.mark.parametrize("t", [2.0, math.nan, -math.inf])
def test_derivatives_out_of_domain(raw, curve_and_raw_handle, t):
    curve, h = curve_and_raw_handle
    c_status, c_message = raw.derivatives(h, t, 2, 2)
    with pytest.raises(knotwork.ParameterOutOfDomainError) as info:
        curve.derivatives(t, 2)
    e = expect(info, knotwork.ParameterOutOfDomainError, knotwork.Status.PARAMETER_OUT_OF_DOMAIN)
    assert c_status == 107 and e.message == c_message


def test_derivatives_array_out_of_domain(curve_and_raw_handle):
    curve, _ = curve_and_raw_handle
    with pytest.raises(knotwork.ParameterOutOfDomainError, match=r"parameter 3\.0 outside"):
        curve.derivatives([0.5, 3.0], 1)


def test_derivative_order_too_high(raw, curve_and_raw_handle):
    curve, h = curve_and_raw_handle
    assert curve.derivatives(0.5, 64).shape == (65, 2)
    c_status, c_message = raw.derivatives(h, 0.5, 65, 2)
    with pytest.raises(knotwork.InvalidArgumentError) as info:
        curve.derivatives(0.5, 65)
    e = expect(info, knotwork.InvalidArgumentError, knotwork.Status.INVALID_ARGUMENT)
    assert c_status == 104 and e.message == c_message
    assert e.message == "invalid argument: derivative order 65 above the supported maximum 64"


# --- statuses reachable only through the low-level binding -----------------------------------


def test_null_pointer_low_level(curve_and_raw_handle):
    size = c_size_t()
    with pytest.raises(knotwork.NullPointerError) as info:
        _ffi.check(_ffi.lib.kw_nurbs_curve_degree(None, byref(size)))
    e = expect(info, knotwork.NullPointerError, knotwork.Status.NULL_POINTER, value_error=False)
    assert e.message == "argument `curve` is NULL"
    curve, _ = curve_and_raw_handle
    with pytest.raises(knotwork.NullPointerError, match="`out` is NULL"):
        _ffi.check(_ffi.lib.kw_nurbs_curve_degree(curve._handle, None))
    # weights NULL with a non-zero count
    k = np.array(CUBIC_KNOTS, dtype=float)
    p = np.array(CUBIC_PTS, dtype=float)
    out = _ffi.CurvePtr()
    status = _ffi.lib.kw_nurbs_curve_new(2, 3, _ffi.as_double_ptr(k), 9, _ffi.as_double_ptr(p), 5, None, 5, byref(out))
    with pytest.raises(knotwork.NullPointerError, match="`weights` is NULL"):
        _ffi.check(status)
    assert not out  # *out untouched on failure


def test_buffer_too_small_low_level(curve_and_raw_handle):
    curve, _ = curve_and_raw_handle
    needed = c_size_t()
    buf = np.empty(3)
    status = _ffi.lib.kw_nurbs_curve_knots(curve._handle, _ffi.as_double_ptr(buf), 3, byref(needed))
    assert needed.value == 9
    with pytest.raises(knotwork.BufferTooSmallError) as info:
        _ffi.check(status)
    e = expect(info, knotwork.BufferTooSmallError, knotwork.Status.BUFFER_TOO_SMALL, value_error=False)
    assert e.message == "output buffer too small: 9 elements needed, 3 provided"
    with pytest.raises(knotwork.BufferTooSmallError, match="2 elements needed, 1 provided"):
        _ffi.check(_ffi.lib.kw_nurbs_curve_evaluate(curve._handle, 0.5, _ffi.as_double_ptr(buf), 1))


def test_size_overflow_low_level():
    k = np.zeros(8)
    out = _ffi.CurvePtr()
    # 2**62 points of dimension 4: the coordinate count overflows before anything is read.
    status = _ffi.lib.kw_nurbs_curve_new(4, 3, _ffi.as_double_ptr(k), 8, _ffi.as_double_ptr(k), 2**62, None, 0, byref(out))
    with pytest.raises(knotwork.SizeOverflowError) as info:
        _ffi.check(status)
    expect(info, knotwork.SizeOverflowError, knotwork.Status.SIZE_OVERFLOW)
    assert not out


# --- the exception hierarchy itself ---------------------------------------------------------


def test_every_status_has_its_class():
    seen = set()
    for status in knotwork.Status:
        cls = knotwork.error_class_for(status)
        if status == knotwork.Status.OK:
            assert cls is knotwork.KnotworkError
            continue
        assert cls is not knotwork.KnotworkError and issubclass(cls, knotwork.KnotworkError)
        assert cls.status_code == status
        assert cls.__name__ in knotwork.__all__ and getattr(knotwork, cls.__name__) is cls
        seen.add(cls)
        # A synthetic instance (for the statuses Python cannot provoke: allocation failure,
        # panic) carries what it was given.
        e = _ffi.error_class_for(int(status))("msg", int(status), _ffi.status_name(int(status)))
        assert e.status is status and e.status_name == status.c_name and str(e) == "msg"
    assert len(seen) == len(knotwork.Status) - 1
    assert issubclass(knotwork.AllocationFailedError, MemoryError)
    assert issubclass(knotwork.PanicError, RuntimeError)
    assert not issubclass(knotwork.KnotworkError, ValueError)
    assert knotwork.KnotworkError.__bases__ == (Exception,)


def test_unknown_status_maps_to_base_class():
    assert knotwork.error_class_for(12345) is knotwork.KnotworkError
    e = _ffi.error_for(12345)
    assert type(e) is knotwork.KnotworkError
    assert e.status == 12345 and e.status_name == "KW_STATUS_UNKNOWN"


def test_errors_pickle_and_repr(raw):
    with pytest.raises(knotwork.KnotsDecreasingError) as info:
        knotwork.NurbsCurve(1, [0, 1, 0.5, 1], [0, 1])
    e = info.value
    again = pickle.loads(pickle.dumps(e))
    assert type(again) is type(e) and str(again) == str(e) and again.status == e.status
    assert "KW_STATUS_KNOTS_DECREASING" in repr(e) and "index 2" in repr(e)


def test_error_message_is_per_thread():
    """The C message is thread-local: concurrent failures each report their own."""
    import threading

    curve = knotwork.NurbsCurve(*circle_args())
    errors = []

    def worker(k):
        t = 2.0 + k
        for _ in range(300):
            try:
                curve.evaluate(t)
            except knotwork.ParameterOutOfDomainError as e:
                if str(e) != f"parameter {float(t)!r} outside the domain [0.0, 1.0]":
                    errors.append(str(e))
            curve.evaluate(0.3)  # successful calls in between leave the message alone

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(8)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert errors == []


# --- Python-side checks for what the C ABI cannot see ---------------------------------------


def test_python_side_shape_errors_are_plain_value_errors():
    cases = [
        lambda: knotwork.NurbsCurve(1, LINE_KNOTS, np.zeros((2, 2, 1))),
        lambda: knotwork.NurbsCurve(1, LINE_KNOTS, 3.0),
        lambda: knotwork.NurbsCurve(1, [[0, 0], [1, 1]], LINE_PTS),
        lambda: knotwork.NurbsCurve(1, LINE_KNOTS, LINE_PTS, weights=[[1, 1]]),
        lambda: knotwork.NurbsCurve(-1, LINE_KNOTS, LINE_PTS),
        lambda: knotwork.NurbsCurve(1, LINE_KNOTS, LINE_PTS).derivatives(0.5, -1),
    ]
    for make in cases:
        with pytest.raises(ValueError) as info:
            make()
        assert not isinstance(info.value, knotwork.KnotworkError)


def test_python_side_type_errors():
    with pytest.raises(TypeError):
        knotwork.NurbsCurve(1.5, LINE_KNOTS, LINE_PTS)
    with pytest.raises(TypeError):
        knotwork.NurbsCurve(1, LINE_KNOTS, np.array(LINE_PTS) + 1j)
    c = knotwork.NurbsCurve(1, LINE_KNOTS, LINE_PTS)
    with pytest.raises(TypeError):
        c.evaluate(0.5 + 0.1j)
    with pytest.raises(TypeError):
        c.derivatives(0.5, 1.0)
    with pytest.raises(ValueError):
        knotwork.NurbsCurve(1, ["a", "b", "c", "d"], LINE_PTS)


def test_non_finite_reaches_c_through_int_and_list_inputs(raw):
    """Conversion keeps NaN/inf, so the C layer reports them (no Python pre-validation)."""
    with pytest.raises(knotwork.NonFiniteError, match="knot at index 0 is not finite \\(-inf\\)"):
        knotwork.NurbsCurve(1, [float("-inf"), 0, 1, 1], LINE_PTS)
    with pytest.raises(knotwork.NonFiniteError, match="control point coordinate at index 1"):
        knotwork.NurbsCurve(1, LINE_KNOTS, [[0, float("inf")], [1, 1]])


def test_result_not_finite():
    # A line from 0 to 1e300 over [0, 1e-100]: the point is fine, the slope 1e400 is not.
    curve = knotwork.NurbsCurve(1, [0, 0, 1e-100, 1e-100], [0.0, 1e300])
    assert np.isfinite(curve.evaluate(5e-101)).all()
    with pytest.raises(knotwork.ResultNotFiniteError) as info:
        curve.derivatives(5e-101, 1)
    assert isinstance(info.value, knotwork.KnotworkError)
    assert isinstance(info.value, ArithmeticError)
    assert info.value.status == knotwork.Status.RESULT_NOT_FINITE
    assert "overflows double precision" in str(info.value)
