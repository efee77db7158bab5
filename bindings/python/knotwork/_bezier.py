"""``BezierCurve``: polynomial and rational Bezier curves on ``[0, 1]`` over
``kw_bezier_curve``, and the Bezier / power / cubic Hermite basis conversions."""

from __future__ import annotations

from ctypes import byref, c_bool, c_double, c_size_t
from typing import NamedTuple

import numpy as np

from . import _ffi
from ._curve import NurbsCurve, _count, _float_array, _points, _real, _weights
from ._ffi import as_double_ptr, check, lib
from ._handle import SharedHandle

__all__ = [
    "BezierCurve",
    "DegreeReduction",
    "bezier_to_power",
    "power_to_bezier",
    "hermite_to_bezier",
    "bezier_to_hermite",
    "bezier_power_matrix",
    "power_bezier_matrix",
    "hermite_bezier_matrix",
    "bezier_hermite_matrix",
]


class DegreeReduction(NamedTuple):
    """The result of :meth:`BezierCurve.reduce`; unpacks as ``curve, error``."""

    #: The curve of lower degree (least-squares optimal on ``[0, 1]``).
    curve: "BezierCurve"
    #: The largest distance between the input and :attr:`curve` at the parameters
    #: ``k / 1024``, ``k = 0..1024``, measured by the library.
    error: float


class BezierCurve(SharedHandle):
    """An immutable polynomial or rational Bezier curve on ``[0, 1]`` (``kw_bezier_curve``).

    ``BezierCurve(points, weights=None)``:

    * ``points``: array-like of shape ``(n, dim)``, ``n`` in 1..=26 (the degree is ``n - 1``),
      ``dim`` in 1..=4; a 1-D array is ``n`` points of dimension 1.
    * ``weights``: ``None`` for a polynomial curve, or ``n`` positive weights.

    Invalid input raises the matching :class:`~knotwork.KnotworkError` subclass with the
    library's message.
    """

    __slots__ = ("_dim", "_degree")

    _PTR = _ffi.BezierPtr
    _FREE = "kw_bezier_curve_free"
    _CLONE = "kw_bezier_curve_clone"

    def __init__(self, points, weights=None):
        p = _points(points, "points")
        n, dim = p.shape
        w, w_ptr, w_len = _weights(weights)
        out = _ffi.BezierPtr()
        check(lib.kw_bezier_curve_new(dim, as_double_ptr(p), n, w_ptr, w_len, byref(out)))
        self._adopt(out)

    def _describe(self, handle) -> None:
        size = c_size_t()
        check(lib.kw_bezier_curve_dimension(handle, byref(size)))
        self._dim = size.value
        check(lib.kw_bezier_curve_degree(handle, byref(size)))
        self._degree = size.value

    def __reduce__(self):
        return (type(self), (self.control_points, self.weights))

    def __repr__(self) -> str:
        kind = "rational" if self.is_rational else "polynomial"
        return f"<knotwork.BezierCurve {kind}, degree {self._degree}, dimension {self._dim}>"

    # --- properties ------------------------------------------------------------------------

    @property
    def degree(self) -> int:
        """The degree (number of control points minus one)."""
        return self._degree

    @property
    def dimension(self) -> int:
        """The dimension of the control points (1..=4)."""
        return self._dim

    @property
    def is_rational(self) -> bool:
        """Whether the curve was created with weights."""
        flag = c_bool()
        check(lib.kw_bezier_curve_is_rational(self._handle, byref(flag)))
        return bool(flag.value)

    @property
    def control_points(self) -> np.ndarray:
        """The Euclidean control points (read-only array of shape ``(degree + 1, dim)``)."""
        return self._cached(
            "points",
            lambda: self._two_call(lib.kw_bezier_curve_control_points).reshape(self._degree + 1, self._dim),
        )

    points = control_points

    @property
    def weights(self) -> np.ndarray | None:
        """The weights (read-only 1-D array), or ``None`` for a polynomial curve."""
        if not self.is_rational:
            return None
        return self._cached("weights", lambda: self._two_call(lib.kw_bezier_curve_weights))

    # --- evaluation ------------------------------------------------------------------------

    def evaluate(self, t) -> np.ndarray:
        """The point(s) at ``t`` in ``[0, 1]`` (de Casteljau). A scalar gives shape
        ``(dimension,)``, an array ``t.shape + (dimension,)``. A parameter outside ``[0, 1]``
        or NaN raises :class:`~knotwork.ParameterOutOfDomainError`."""
        if np.ndim(t) == 0:
            out = np.empty(self._dim, dtype=np.float64)
            check(lib.kw_bezier_curve_evaluate(self._handle, _real(t, "t"), as_double_ptr(out), out.shape[0]))
            return out
        ts = _float_array(t, "parameters")
        flat = ts.reshape(-1)
        out = np.empty((flat.shape[0], self._dim), dtype=np.float64)
        check(
            lib.kw_bezier_curve_evaluate_many(
                self._handle, as_double_ptr(flat), flat.shape[0], as_double_ptr(out), out.size
            )
        )
        return out.reshape(ts.shape + (self._dim,))

    __call__ = evaluate

    def derivatives(self, t, order) -> np.ndarray:
        """The point and its derivatives up to ``order`` (at most 64) at ``t``: shape
        ``(order + 1, dimension)``, row ``k`` the ``k``-th derivative."""
        order = _count(order, "order")
        out = np.empty((order + 1, self._dim), dtype=np.float64)
        check(lib.kw_bezier_curve_derivatives(self._handle, _real(t, "t"), order, as_double_ptr(out), out.size))
        return out

    def blossom(self, ts) -> np.ndarray:
        """The blossom (polar form) ``b(t_1, ..., t_n)`` at ``degree`` finite arguments (any
        real values; rational curves: the homogeneous blossom divided by its weight)."""
        a = _float_array(ts, "blossom arguments")
        if a.ndim != 1:
            raise ValueError(f"blossom arguments must be a 1-D array, got shape {a.shape}")
        buf = a if a.shape[0] else np.zeros(1)
        out = np.empty(self._dim, dtype=np.float64)
        check(lib.kw_bezier_curve_blossom(self._handle, as_double_ptr(buf), a.shape[0], as_double_ptr(out), out.size))
        return out

    # --- operations ------------------------------------------------------------------------

    def split(self, t) -> tuple["BezierCurve", "BezierCurve"]:
        """The pieces over ``[0, t]`` and ``[t, 1]``, each reparameterized to ``[0, 1]``
        (de Casteljau subdivision); ``0 < t < 1`` strictly, else
        :class:`~knotwork.ParameterOutOfDomainError`."""
        return self._derive_pair(lib.kw_bezier_curve_split, _real(t, "t"))

    def segment(self, a, b) -> "BezierCurve":
        """The piece over ``[a, b]`` (``0 <= a < b <= 1``) reparameterized to ``[0, 1]``."""
        return self._derive(lib.kw_bezier_curve_segment, _real(a, "a"), _real(b, "b"))

    def elevate(self, times=1) -> "BezierCurve":
        """The same curve with its degree raised by ``times`` (at most degree 25,
        :class:`~knotwork.InvalidDegreeError` above)."""
        return self._derive(lib.kw_bezier_curve_elevate, _count(times, "times"))

    def reduce(self, times=1) -> DegreeReduction:
        """The least-squares optimal curve of degree ``degree - times`` (at least 1, else
        :class:`~knotwork.InvalidDegreeError`) and the largest distance to it measured at
        1025 uniform parameters. The end points are not kept: a reduction by one moves the
        curve by exactly that distance at ``t = 0`` and ``t = 1``."""
        out = _ffi.BezierPtr()
        err = c_double()
        check(lib.kw_bezier_curve_reduce(self._handle, _count(times, "times"), byref(out), byref(err)))
        return DegreeReduction(type(self)._from_handle(out), err.value)

    def to_nurbs(self) -> NurbsCurve:
        """The curve as a clamped :class:`~knotwork.NurbsCurve` with knots
        ``[0]*(n+1) + [1]*(n+1)`` (degree 0: :class:`~knotwork.InvalidDegreeError`)."""
        return NurbsCurve._create(lib.kw_bezier_curve_to_nurbs, self._handle)

    @classmethod
    def from_nurbs(cls, curve: NurbsCurve) -> "BezierCurve":
        """The Bezier form of a single-span :class:`~knotwork.NurbsCurve` (``degree + 1``
        control points), its domain mapped onto ``[0, 1]``; more spans raise
        :class:`~knotwork.CountMismatchError`."""
        if not isinstance(curve, NurbsCurve):
            raise TypeError(f"expected a NurbsCurve, got {type(curve).__name__}")
        return cls._create(lib.kw_nurbs_curve_to_bezier_curve, curve._handle)

    def to_power(self) -> np.ndarray:
        """The power coefficients ``a_0, ..., a_n`` (``C(t) = sum a_j t^j``), shape
        ``(degree + 1, dimension)``. A rational curve has none: :class:`ValueError`."""
        if self.is_rational:
            raise ValueError("a rational curve has no power form")
        return bezier_to_power(self.control_points)

    @classmethod
    def from_power(cls, coeffs) -> "BezierCurve":
        """The polynomial curve ``sum a_j t^j`` on ``[0, 1]`` from coefficients of shape
        ``(n, dim)`` (``a_0`` first)."""
        return cls(power_to_bezier(coeffs))


def _convert(fn, value, what: str) -> np.ndarray:
    p = _points(value, what)
    out = np.empty_like(p)
    check(fn(as_double_ptr(p), p.shape[0], p.shape[1], as_double_ptr(out), out.size))
    return out


def bezier_to_power(points) -> np.ndarray:
    """Power coefficients (``a_0`` first) of the Bezier control points ``points``
    (shape ``(n, dim)``) on ``[0, 1]``."""
    return _convert(lib.kw_bezier_to_power, points, "points")


def power_to_bezier(coeffs) -> np.ndarray:
    """Bezier control points of the polynomial with power coefficients ``coeffs``."""
    return _convert(lib.kw_power_to_bezier, coeffs, "coefficients")


def hermite_to_bezier(data) -> np.ndarray:
    """Cubic Bezier points from the Hermite data ``[C(0), C(1), C'(0), C'(1)]``."""
    return _convert(lib.kw_hermite_to_bezier, data, "Hermite data")


def bezier_to_hermite(points) -> np.ndarray:
    """The Hermite data ``[C(0), C(1), C'(0), C'(1)]`` of a cubic Bezier curve."""
    return _convert(lib.kw_bezier_to_hermite, points, "points")


def _matrix_size(degree: int) -> int:
    """The side of the matrix for ``degree``; for degrees far beyond the library's limit a
    1x1 buffer, so the library reports the invalid degree instead of numpy allocating."""
    return degree + 1 if degree < 64 else 1


def _matrix(fn, size: int, *args) -> np.ndarray:
    out = np.empty((size, size), dtype=np.float64)
    check(fn(*args, as_double_ptr(out), out.size))
    return out


def bezier_power_matrix(degree) -> np.ndarray:
    """The Bernstein -> power matrix ``M``, ``M[i, j] = C(n,j) C(j,i) (-1)^(j-i)``:
    ``B_i(t) = sum_j M[i, j] t^j``, so ``power = M.T @ points``."""
    degree = _count(degree, "degree")
    return _matrix(lib.kw_bezier_power_matrix, _matrix_size(degree), degree)


def power_bezier_matrix(degree) -> np.ndarray:
    """The inverse of :func:`bezier_power_matrix`: ``t^i = sum_j N[i, j] B_j(t)``."""
    degree = _count(degree, "degree")
    return _matrix(lib.kw_power_bezier_matrix, _matrix_size(degree), degree)


def hermite_bezier_matrix() -> np.ndarray:
    """The 4x4 cubic Hermite -> Bezier matrix (row ``k``: the Hermite function of datum ``k``
    of ``[C(0), C(1), C'(0), C'(1)]`` in the cubic Bernstein basis)."""
    return _matrix(lib.kw_hermite_bezier_matrix, 4)


def bezier_hermite_matrix() -> np.ndarray:
    """The inverse of :func:`hermite_bezier_matrix`."""
    return _matrix(lib.kw_bezier_hermite_matrix, 4)
