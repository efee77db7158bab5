"""``NurbsCurve``: B-spline and NURBS curves over ``kw_nurbs_curve``."""

from __future__ import annotations

import ctypes
import operator
from ctypes import byref, c_bool, c_double, c_size_t
from typing import NamedTuple

import numpy as np

from . import _ffi
from ._ffi import as_double_ptr, check, lib
from ._handle import SharedHandle, _read_only

__all__ = ["NurbsCurve", "KnotRemoval"]


def _float_array(value, what: str) -> np.ndarray:
    """``value`` as a C-contiguous float64 array (non-finite values pass through unchanged:
    the C layer reports them)."""
    if np.iscomplexobj(value):
        raise TypeError(f"{what} must be real, got a complex array")
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise type(e)(f"{what} must be convertible to a float64 array: {e}") from e
    # np.ascontiguousarray would turn a 0-d array into a 1-d one; keep the rank for the checks.
    return a if a.ndim == 0 else np.ascontiguousarray(a, dtype=np.float64)


def _count(value, what: str) -> int:
    """A non-negative integer that fits a ``size_t`` (the C ABI cannot see a negative one)."""
    try:
        n = operator.index(value)
    except TypeError:
        raise TypeError(f"{what} must be an integer, got {type(value).__name__}") from None
    if n < 0:
        raise ValueError(f"{what} must be non-negative, got {n}")
    if n >= 1 << (8 * ctypes.sizeof(c_size_t)):
        raise OverflowError(f"{what} {n} does not fit in size_t")
    return n


def _real(value, what: str) -> float:
    """A real scalar (Python or numpy number, 0-d array) as a float; NaN and infinities pass
    through unchanged, for the C layer to report."""
    if isinstance(value, (str, bytes)) or np.ndim(value) != 0:
        raise TypeError(f"{what} must be a real number, got {type(value).__name__}")
    if np.iscomplexobj(value):
        raise TypeError(f"{what} must be real, got a complex number")
    try:
        return float(value)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{what} must be a real number: {e}") from None


def _points(value, what: str) -> np.ndarray:
    """An ``(n, dim)`` float64 array (a 1-D array is ``n`` points of dimension 1)."""
    p = _float_array(value, what)
    if p.ndim == 1:
        p = p.reshape(-1, 1)
    elif p.ndim != 2:
        raise ValueError(f"{what} must have shape (n, dim) (or (n,) for dim 1), got shape {p.shape}")
    return p


def _weights(weights):
    """``(array, pointer, count)`` for optional weights: ``(None, None, 0)`` when absent."""
    if weights is None:
        return None, None, 0
    w = _float_array(weights, "weights")
    if w.ndim != 1:
        raise ValueError(f"weights must be a 1-D array, got shape {w.shape}")
    return w, as_double_ptr(w), w.shape[0]


class KnotRemoval(NamedTuple):
    """The result of :meth:`NurbsCurve.remove_knot`; unpacks as ``curve, removed, error``."""

    #: The curve with the knot removed ``removed`` times (an equal copy when ``removed == 0``).
    curve: "NurbsCurve"
    #: How many removals succeeded (``0 <= removed <= times``).
    removed: int
    #: The largest distance between the input and :attr:`curve`, measured by the library at 32
    #: parameters per span of the input and at every knot (0.0 when nothing was removed).
    error: float


class NurbsCurve(SharedHandle):
    """An immutable B-spline or NURBS curve (``kw_nurbs_curve``).

    ``NurbsCurve(degree, knots, points, weights=None)``:

    * ``degree``: 1..=25.
    * ``knots``: 1-D array-like of ``n + degree + 1`` non-decreasing values (clamped or not);
      the domain is ``[knots[degree], knots[n]]``.
    * ``points``: array-like of shape ``(n, dim)``, ``dim`` in 1..=4; a 1-D array is ``n``
      points of dimension 1.
    * ``weights``: ``None`` for a polynomial B-spline, or ``n`` positive weights (a NURBS).

    Inputs are converted with ``np.ascontiguousarray(dtype=float64)`` and validated by the C
    library, never repaired (no sorting, no clamping); an invalid curve raises the matching
    :class:`~knotwork.KnotworkError` subclass with the library's message. Shapes the C ABI
    cannot see (e.g. a 3-D ``points`` array) raise :class:`ValueError` here.

    The curve is immutable and may be evaluated from many threads at once (the C calls run
    without the GIL). ``knots``, ``points`` and ``weights`` return read-only arrays.
    """

    __slots__ = ("_dim", "_degree", "_count")

    _PTR = _ffi.CurvePtr
    _FREE = "kw_nurbs_curve_free"
    _CLONE = "kw_nurbs_curve_clone"

    def __init__(self, degree, knots, points, weights=None):
        degree = _count(degree, "degree")
        k = _float_array(knots, "knots")
        if k.ndim != 1:
            raise ValueError(f"knots must be a 1-D array, got shape {k.shape}")
        p = _points(points, "points")
        n, dim = p.shape
        w, w_ptr, w_len = _weights(weights)
        out = _ffi.CurvePtr()
        check(
            lib.kw_nurbs_curve_new(
                dim, degree, as_double_ptr(k), k.shape[0], as_double_ptr(p), n, w_ptr, w_len, byref(out)
            )
        )
        self._adopt(out)

    # --- handle ownership ----------------------------------------------------------------

    def _describe(self, handle) -> None:
        size = c_size_t()
        check(lib.kw_nurbs_curve_dimension(handle, byref(size)))
        self._dim = size.value
        check(lib.kw_nurbs_curve_degree(handle, byref(size)))
        self._degree = size.value
        check(lib.kw_nurbs_curve_control_point_count(handle, byref(size)))
        self._count = size.value

    def __reduce__(self):
        return (type(self), (self._degree, self.knots, self.points, self.weights))

    # --- read-only properties ------------------------------------------------------------

    @property
    def degree(self) -> int:
        """The polynomial degree."""
        return self._degree

    @property
    def dimension(self) -> int:
        """The dimension of the control points (1..=4)."""
        return self._dim

    @property
    def control_point_count(self) -> int:
        """The number of control points."""
        return self._count

    @property
    def is_rational(self) -> bool:
        """Whether the curve was created with weights (a NURBS)."""
        flag = c_bool()
        check(lib.kw_nurbs_curve_is_rational(self._handle, byref(flag)))
        return bool(flag.value)

    @property
    def domain(self) -> tuple[float, float]:
        """The parametric domain ``(start, end)``."""
        a, b = c_double(), c_double()
        check(lib.kw_nurbs_curve_domain(self._handle, byref(a), byref(b)))
        return (a.value, b.value)

    @property
    def knots(self) -> np.ndarray:
        """The knot vector (read-only 1-D array)."""
        return self._cached("knots", lambda: self._two_call(lib.kw_nurbs_curve_knots))

    @property
    def points(self) -> np.ndarray:
        """The Euclidean control points (read-only array of shape ``(n, dim)``)."""
        return self._cached(
            "points", lambda: self._two_call(lib.kw_nurbs_curve_control_points).reshape(self._count, self._dim)
        )

    @property
    def weights(self) -> np.ndarray | None:
        """The weights (read-only 1-D array), or ``None`` for a polynomial curve."""
        if not self.is_rational:
            return None
        return self._cached("weights", lambda: self._two_call(lib.kw_nurbs_curve_weights))

    # --- evaluation ----------------------------------------------------------------------

    def evaluate(self, t) -> np.ndarray:
        """The point(s) at ``t``.

        A scalar ``t`` (Python or numpy number, or a 0-d array) gives a 1-D array of length
        ``dimension`` (``kw_nurbs_curve_evaluate``); an array of parameters gives an array of
        shape ``t.shape + (dimension,)`` -- ``(n, dimension)`` for ``n`` parameters
        (``kw_nurbs_curve_evaluate_many``, multi-threaded for large batches).

        Parameters must lie in :attr:`domain`; one outside it, or NaN, raises
        :class:`~knotwork.ParameterOutOfDomainError` (nothing is clamped).
        """
        if np.ndim(t) == 0:
            if np.iscomplexobj(t):
                raise TypeError("the parameter must be real")
            out = np.empty(self._dim, dtype=np.float64)
            check(lib.kw_nurbs_curve_evaluate(self._handle, float(t), as_double_ptr(out), out.shape[0]))
            return out
        ts = _float_array(t, "parameters")
        flat = ts.reshape(-1)
        out = np.empty((flat.shape[0], self._dim), dtype=np.float64)
        check(
            lib.kw_nurbs_curve_evaluate_many(
                self._handle, as_double_ptr(flat), flat.shape[0], as_double_ptr(out), out.size
            )
        )
        return out.reshape(ts.shape + (self._dim,))

    __call__ = evaluate

    def derivatives(self, t, order) -> np.ndarray:
        """The point and its derivatives up to ``order`` at ``t``: an array of shape
        ``(order + 1, dimension)`` whose row ``k`` is the ``k``-th derivative (row 0 the point).

        At an interior knot the right-hand derivative is returned, at the domain end the
        left-hand one. ``order`` is at most 64 (:class:`~knotwork.InvalidArgumentError`
        above). An array ``t`` gives shape ``t.shape + (order + 1, dimension)``.
        """
        order = _count(order, "order")
        rows = order + 1
        if np.ndim(t) == 0:
            if np.iscomplexobj(t):
                raise TypeError("the parameter must be real")
            out = np.empty((rows, self._dim), dtype=np.float64)
            check(lib.kw_nurbs_curve_derivatives(self._handle, float(t), order, as_double_ptr(out), out.size))
            return out
        ts = _float_array(t, "parameters")
        flat = ts.reshape(-1)
        out = np.empty((flat.shape[0], rows, self._dim), dtype=np.float64)
        for i, ti in enumerate(flat):
            row = out[i]
            check(lib.kw_nurbs_curve_derivatives(self._handle, float(ti), order, as_double_ptr(row), row.size))
        return out.reshape(ts.shape + (rows, self._dim))

    # --- operations: each returns new curves; the input is never modified ------------------

    def insert_knot(self, t, times=1) -> "NurbsCurve":
        """The same curve with the knot ``t`` inserted ``times`` times (Boehm's algorithm;
        ``kw_nurbs_curve_insert_knot``).

        The result is the same curve, point by point and parametrically, with ``times`` more
        knots and control points (``times == 0`` gives an equal copy). ``t`` may be any
        parameter of the :attr:`domain`, including an existing knot or a domain end.

        Raises :class:`~knotwork.ParameterOutOfDomainError` for ``t`` outside the domain or
        NaN, and :class:`~knotwork.KnotMultiplicityError` if the multiplicity of ``t`` would
        exceed the degree (degree + 1 at the first and last knot value).
        """
        return self._derive(lib.kw_nurbs_curve_insert_knot, _real(t, "t"), _count(times, "times"))

    def refine(self, knots) -> "NurbsCurve":
        """The same curve with every value of ``knots`` inserted at once (knot refinement, The
        NURBS Book A5.4; ``kw_nurbs_curve_refine``): equivalent to inserting them one by one,
        but faster. ``knots`` is a 1-D, non-decreasing array-like of parameters in the
        :attr:`domain`; repeated values are inserted repeatedly. An empty list gives an equal
        copy.

        Raises :class:`~knotwork.KnotsDecreasingError` (the message names the index) when
        ``knots`` decreases somewhere, :class:`~knotwork.ParameterOutOfDomainError` for a value
        outside the domain or NaN, :class:`~knotwork.KnotMultiplicityError` for a resulting
        multiplicity above the limits, and a plain :class:`ValueError` for a non-1-D array.
        """
        k = _float_array(knots, "knots")
        if k.ndim != 1:
            raise ValueError(f"knots must be a 1-D array, got shape {k.shape}")
        # The C ABI wants a non-NULL pointer even for zero values.
        buf = k if k.shape[0] else np.zeros(1)
        return self._derive(lib.kw_nurbs_curve_refine, as_double_ptr(buf), k.shape[0])

    def refine_oslo(self, knots) -> "NurbsCurve":
        """As :meth:`refine`, by the Oslo algorithm (each new control point computed on its own
        as a blossom of the curve; ``kw_nurbs_curve_refine_oslo``). Same result to rounding."""
        k = _float_array(knots, "knots")
        if k.ndim != 1:
            raise ValueError(f"knots must be a 1-D array, got shape {k.shape}")
        buf = k if k.shape[0] else np.zeros(1)
        return self._derive(lib.kw_nurbs_curve_refine_oslo, as_double_ptr(buf), k.shape[0])

    def refine_midpoints(self, levels=1) -> "NurbsCurve":
        """The same curve with the midpoint of every non-empty knot interval of the
        :attr:`domain` inserted, ``levels`` times over, by doubling the control points and
        ``degree`` rounds of knot-weighted averaging (Schaefer & Goldman 2009;
        ``kw_nurbs_curve_refine_midpoints``). Equal to :meth:`refine` with those midpoints.

        Raises :class:`~knotwork.TooManyLevelsError` above 30 levels and
        :class:`~knotwork.SizeOverflowError` when the result would exceed the control-point
        limit."""
        return self._derive(lib.kw_nurbs_curve_refine_midpoints, _count(levels, "levels"))

    def remove_knot(self, t, times=1, tol=1e-9) -> KnotRemoval:
        """Removes the interior knot ``t`` up to ``times`` times while the curve moves by at
        most ``tol`` (Euclidean distance, in the units of the control points; The NURBS Book
        A5.8; ``kw_nurbs_curve_remove_knot``).

        Returns a :class:`KnotRemoval` ``(curve, removed, error)``: the new curve, how many
        removals succeeded (stopping at the first that would move the curve by more than
        ``tol``; possibly 0, then ``curve`` is an equal copy) and the largest deviation the
        library measured (32 samples per span). Removing a knot just inserted with
        :meth:`insert_knot` gives the original knots back::

            curve, removed, error = c.insert_knot(0.3, 2).remove_knot(0.3, 2)

        Raises :class:`~knotwork.InvalidToleranceError` for ``tol`` zero, negative, infinite
        or NaN, :class:`~knotwork.KnotNotFoundError` when ``t`` is not an interior knot (a
        domain end is not one), and :class:`~knotwork.MultiplicityExceededError` when
        ``times`` exceeds the multiplicity of ``t``.
        """
        out = _ffi.CurvePtr()
        removed = c_size_t()
        error = c_double()
        check(
            lib.kw_nurbs_curve_remove_knot(
                self._handle,
                _real(t, "t"),
                _count(times, "times"),
                _real(tol, "tol"),
                byref(out),
                byref(removed),
                byref(error),
            )
        )
        return KnotRemoval(type(self)._from_handle(out), removed.value, error.value)

    def elevate_degree(self, times=1) -> "NurbsCurve":
        """The same curve with its degree raised by ``times`` (The NURBS Book A5.9;
        ``kw_nurbs_curve_elevate_degree``). The curve over its :attr:`domain` is unchanged.

        An unclamped curve is clamped first, so the result is always clamped (end knots of
        multiplicity degree + 1); every interior knot keeps its continuity, its multiplicity
        growing by ``times``. ``times == 0`` gives an equal copy.

        Raises :class:`~knotwork.InvalidDegreeError` if the new degree would exceed 25.
        """
        return self._derive(lib.kw_nurbs_curve_elevate_degree, _count(times, "times"))

    def split(self, t) -> tuple["NurbsCurve", "NurbsCurve"]:
        """The two pieces over ``[a, t]`` and ``[t, b]`` of the :attr:`domain` ``[a, b]``,
        with the original parameterization (``kw_nurbs_curve_split``). Both are clamped at
        ``t`` (they meet at the point ``C(t)``); at ``a`` and ``b`` they keep the original
        knots, so the pieces of an unclamped curve are unclamped there.

        Raises :class:`~knotwork.ParameterOutOfDomainError` unless ``a < t < b`` strictly.
        """
        return self._derive_pair(lib.kw_nurbs_curve_split, _real(t, "t"))

    def segment(self, t0, t1) -> "NurbsCurve":
        """The piece over ``[t0, t1]`` with the original parameterization
        (``kw_nurbs_curve_segment``); ``t0 < t1``, both in the :attr:`domain` (either may be
        a domain end). The piece is clamped at ``t0`` and ``t1`` where they lie strictly inside
        the domain; ``segment(a, b)`` is :meth:`clamp`.

        Raises :class:`~knotwork.ParameterOutOfDomainError` for a parameter outside the domain
        or NaN and :class:`~knotwork.InvalidArgumentError` when ``t0 >= t1``.
        """
        return self._derive(lib.kw_nurbs_curve_segment, _real(t0, "t0"), _real(t1, "t1"))

    def clamp(self) -> "NurbsCurve":
        """The same curve over the same :attr:`domain` with a clamped knot vector (end knots
        of multiplicity degree + 1, so the curve starts and ends at its first and last
        control points; ``kw_nurbs_curve_clamp``). A clamped curve gives an equal copy."""
        return self._derive(lib.kw_nurbs_curve_clamp)

    def unclamp(self) -> "NurbsCurve":
        """The same curve over the same :attr:`domain` with unclamped end knots (The NURBS Book
        A12.1; ``kw_nurbs_curve_unclamp``): the knots beyond each end continue the spacing at
        the other end, and the control points next to the ends are re-solved."""
        return self._derive(lib.kw_nurbs_curve_unclamp)

    def reverse(self) -> "NurbsCurve":
        """The curve traversed backwards over the same :attr:`domain` ``[a, b]``:
        ``reversed(t) == self(a + b - t)`` (reversed knots, control points and weights;
        ``kw_nurbs_curve_reverse``)."""
        return self._derive(lib.kw_nurbs_curve_reverse)

    def reparameterize(self, start, end) -> "NurbsCurve":
        """The same curve with its :attr:`domain` ``[a, b]`` mapped affinely onto
        ``[start, end]``: ``new(start + (t - a) (end - start) / (b - a)) == self(t)``. The
        control points and weights are unchanged; the new domain is exactly ``(start, end)``
        (``kw_nurbs_curve_reparameterize``).

        Raises :class:`~knotwork.InvalidArgumentError` unless ``start < end``, both finite.
        """
        return self._derive(lib.kw_nurbs_curve_reparameterize, _real(start, "start"), _real(end, "end"))

    # --- differential geometry ------------------------------------------------------------

    def _scalar(self, fn, *args) -> float:
        out = c_double()
        check(fn(self._handle, *args, byref(out)))
        return out.value

    def arc_length(self, tol=1e-10, t0=None, t1=None) -> float:
        """Length over ``[t0, t1]`` (default: the whole :attr:`domain`) to the absolute
        tolerance ``tol`` (adaptive Gauss–Kronrod per knot interval;
        ``kw_nurbs_curve_arc_length``)."""
        a, b = self.domain
        t0 = a if t0 is None else _real(t0, "t0")
        t1 = b if t1 is None else _real(t1, "t1")
        return self._scalar(lib.kw_nurbs_curve_arc_length, t0, t1, _real(tol, "tol"))

    def param_at_length(self, s, tol=1e-10) -> float:
        """The parameter where the length from the domain start is ``s``, to ``tol`` in length
        (``kw_nurbs_curve_param_at_length``)."""
        return self._scalar(lib.kw_nurbs_curve_param_at_length, _real(s, "s"), _real(tol, "tol"))

    def arc_length_params(self, s, tol=1e-10):
        """The parameters at the arc lengths ``s`` (see :func:`knotwork.arc_length_params`)."""
        from ._fit import arc_length_params

        return arc_length_params(self, s, tol)

    def reparameterize_by_arc_length(self, tol=1e-6):
        """``(curve, error)``: see :func:`knotwork.reparameterize_by_arc_length`."""
        from ._fit import reparameterize_by_arc_length

        return reparameterize_by_arc_length(self, tol)

    def curvature(self, t):
        """Curvature at ``t`` (curves of dimension 1 to 3; 0 on straight pieces).

        A scalar ``t`` gives a float (``kw_nurbs_curve_curvature``); an array of parameters
        gives an array of the same shape (``kw_nurbs_curve_curvature_many``, multi-threaded
        for large batches, the same values as one call per parameter).
        """
        if np.ndim(t) == 0:
            return self._scalar(lib.kw_nurbs_curve_curvature, _real(t, "t"))
        ts = _float_array(t, "parameters")
        flat = ts.reshape(-1)
        out = np.empty(flat.shape[0], dtype=np.float64)
        check(
            lib.kw_nurbs_curve_curvature_many(
                self._handle, as_double_ptr(flat), flat.shape[0], as_double_ptr(out), out.size
            )
        )
        return out.reshape(ts.shape)

    def torsion(self, t) -> float:
        """Torsion at ``t`` (0 for planar curves and where the curvature vanishes)."""
        return self._scalar(lib.kw_nurbs_curve_torsion, _real(t, "t"))

    def frame(self, t) -> np.ndarray:
        """The Frenet frame at ``t`` as a (3, 3) array of rows ``T, N, B`` (3-D; see
        ``kw_nurbs_curve_frame`` for the conventions where the normal is undefined)."""
        v = [_ffi.kw_vec3() for _ in range(3)]
        check(lib.kw_nurbs_curve_frame(self._handle, _real(t, "t"), *(byref(x) for x in v)))
        return np.array([[x.x, x.y, x.z] for x in v])

    def osculating_circle(self, t):
        """``(center, radius)`` of the osculating circle at ``t`` (``center`` a 3-vector);
        raises :class:`~knotwork.InvalidArgumentError` where the curvature is 0."""
        c = _ffi.kw_vec3()
        r = c_double()
        check(lib.kw_nurbs_curve_osculating_circle(self._handle, _real(t, "t"), byref(c), byref(r)))
        return np.array([c.x, c.y, c.z]), r.value

    def frenet_frame_nd(self, t):
        """``(frame, curvatures)``: the generalized Frenet frame in the curve's own dimension
        (rows ``e_1 … e_n``, determinant +1) and its ``n - 1`` curvatures; see
        :func:`knotwork.frenet_frame`."""
        from ._frenet import frenet_frame

        return frenet_frame(self, t)

    def to_bezier(self) -> list["NurbsCurve"]:
        """The Bezier segments of the curve, one per non-empty knot interval of the
        :attr:`domain`, in order (``kw_nurbs_curve_to_bezier``). Each is a clamped curve of the
        same degree with ``degree + 1`` control points over its interval ``[u_i, u_{i+1}]``,
        with the original parameterization; unclamped curves are decomposed too.

        Each returned curve owns its own handle (the C list is freed before returning).
        """
        lst = _ffi.CurveListPtr()
        check(lib.kw_nurbs_curve_to_bezier(self._handle, byref(lst)))
        if not lst:
            raise RuntimeError("knotwork returned a NULL curve list with status OK (a knotwork bug)")
        cls = type(self)
        try:
            count = c_size_t()
            check(lib.kw_nurbs_curve_list_len(lst, byref(count)))
            pieces = []
            for i in range(count.value):
                out = _ffi.CurvePtr()
                check(lib.kw_nurbs_curve_list_get(lst, i, byref(out)))
                pieces.append(cls._from_handle(out))
        finally:
            lib.kw_nurbs_curve_list_free(lst)
        return pieces

    # --- misc ----------------------------------------------------------------------------

    def __repr__(self) -> str:
        try:
            a, b = self.domain
            kind = "NURBS" if self.is_rational else "B-spline"
        except Exception:  # pragma: no cover - only for a half-built object
            return f"<{type(self).__name__} (uninitialized)>"
        return (
            f"{type(self).__name__}(degree={self._degree}, dimension={self._dim}, "
            f"control_points={self._count}, {kind}, domain=({a!r}, {b!r}))"
        )
