"""Polynomial and piecewise interpolation (over ``kw_lagrange_*``, ``kw_neville_*``,
``kw_aitken_evaluate``, ``kw_hermite_*``, ``kw_catmull_rom`` and ``kw_cubic_spline``).

Points are ``(n, dim)`` arrays (a 1-D array is ``dim == 1``), ``dim`` in 1..4. Curve results
are :class:`~knotwork.NurbsCurve` objects passing through the points at their parameters.
"""

from __future__ import annotations

from ctypes import byref, c_size_t

import numpy as np

from . import _ffi
from ._curve import NurbsCurve, _count, _float_array, _real
from ._ffi import as_double_ptr, check, lib
from ._handle import Handle
from ._subdivision import _polygon

__all__ = [
    "Lagrange",
    "lagrange",
    "neville",
    "aitken",
    "Neville",
    "hermite_basis",
    "hermite",
    "catmull_rom",
    "cubic_spline",
]

_PARAMS = {"uniform": 0, "chord": 1, "chord_length": 1, "chordal": 1, "centripetal": 2}
_ENDS = {"natural": 0, "clamped": 1, "not_a_knot": 2, "not-a-knot": 2, "periodic": 3}


def _buf(a: np.ndarray) -> np.ndarray:
    """A non-empty buffer for ``a`` (ctypes cannot point into an empty array)."""
    return a if a.size else np.zeros(1)


def _vector(value, what: str) -> np.ndarray:
    v = _float_array(value, what)
    if v.ndim != 1:
        raise ValueError(f"{what} must be a 1-D array, got shape {v.shape}")
    return v


def _params_points(params, points):
    t = _vector(params, "params")
    p, n, dim = _polygon(points)
    if t.shape[0] != n:
        raise ValueError(f"{t.shape[0]} params given for {n} points")
    return t, p, n, dim


class Lagrange:
    """The polynomial curve of degree ``n - 1`` through ``n`` points at ``n`` distinct
    parameters, evaluated in barycentric form (Berrut & Trefethen 2004; ``kw_lagrange_*``).

    Built by :func:`lagrange`, which validates the input at once. Each call recomputes the
    O(n²) barycentric weights in C, then O(n) per parameter: pass many parameters at once.
    """

    def __init__(self, params, points):
        self._t, self._p, self._n, self._dim = _params_points(params, points)
        # Validate now (repeated or non-finite parameters, bad points) rather than on first use.
        self.evaluate(0.0)

    @property
    def params(self) -> np.ndarray:
        """The interpolation parameters (a copy)."""
        return self._t.copy()

    @property
    def points(self) -> np.ndarray:
        """The interpolated points, ``(n, dim)`` (a copy)."""
        return self._p.copy()

    @property
    def dimension(self) -> int:
        """Dimension of the points."""
        return self._dim

    @property
    def degree(self) -> int:
        """Degree of the polynomial, ``n - 1``."""
        return self._n - 1

    def evaluate(self, t) -> np.ndarray:
        """The point(s) at ``t``: shape ``(dim,)`` for a scalar, ``t.shape + (dim,)`` for an
        array (``kw_lagrange_evaluate``). Any finite ``t`` (outside the parameter range this
        extrapolates); NaN or infinity raises :class:`~knotwork.NonFiniteError`."""
        scalar = np.ndim(t) == 0
        ts = np.array([_real(t, "t")]) if scalar else _float_array(t, "t")
        flat = ts.reshape(-1)
        out = np.empty((flat.shape[0], self._dim))
        check(
            lib.kw_lagrange_evaluate(
                as_double_ptr(_buf(self._t)),
                as_double_ptr(_buf(self._p)),
                self._n,
                self._dim,
                as_double_ptr(_buf(flat)),
                flat.shape[0],
                as_double_ptr(_buf(out)),
                out.size,
            )
        )
        return out[0] if scalar else out.reshape(ts.shape + (self._dim,))

    __call__ = evaluate

    def basis(self, t) -> np.ndarray:
        """The basis values ``L_0(t) … L_{n-1}(t)`` (``kw_lagrange_basis``): shape ``(n,)`` for
        a scalar, ``t.shape + (n,)`` for an array; a partition of unity, exactly the unit
        vector ``e_j`` at ``t = params[j]``."""
        scalar = np.ndim(t) == 0
        ts = np.array([_real(t, "t")]) if scalar else _float_array(t, "t")
        flat = ts.reshape(-1)
        out = np.empty((flat.shape[0], self._n))
        check(
            lib.kw_lagrange_basis(
                as_double_ptr(_buf(self._t)),
                self._n,
                as_double_ptr(_buf(flat)),
                flat.shape[0],
                as_double_ptr(_buf(out)),
                out.size,
            )
        )
        return out[0] if scalar else out.reshape(ts.shape + (self._n,))

    def to_bezier(self) -> NurbsCurve:
        """The same polynomial as a Bezier curve of degree ``n - 1`` on
        ``[min params, max params]`` (``kw_lagrange_to_bezier``). Exact in exact arithmetic;
        accuracy falls with the degree (divided differences), so meant for low degrees. Raises
        :class:`~knotwork.TooFewControlPointsError` for one point and
        :class:`~knotwork.InvalidDegreeError` above 26 points."""
        return NurbsCurve._create(
            lib.kw_lagrange_to_bezier, as_double_ptr(_buf(self._t)), as_double_ptr(_buf(self._p)), self._n, self._dim
        )

    def __repr__(self) -> str:
        return f"Lagrange(degree={self.degree}, dimension={self._dim})"


def lagrange(params, points) -> Lagrange:
    """The Lagrange interpolant through ``points`` (``(n, dim)``) at the distinct ``params``
    (``n`` values, any order): a :class:`Lagrange` with ``.evaluate(t)``, ``.basis(t)`` and
    ``.to_bezier()``. Raises :class:`~knotwork.RepeatedParameterError` for equal parameters
    (naming the later index), :class:`~knotwork.NonFiniteError`,
    :class:`~knotwork.TooFewControlPointsError` for no points, and :class:`ValueError` when
    the counts differ."""
    return Lagrange(params, points)


def _tableau(fn, params, points, t) -> np.ndarray:
    tt, p, n, dim = _params_points(params, points)
    out = np.empty(dim)
    check(fn(as_double_ptr(_buf(tt)), as_double_ptr(_buf(p)), n, dim, _real(t, "t"), as_double_ptr(out), dim))
    return out


def neville(params, points, t) -> np.ndarray:
    """The value at ``t`` (shape ``(dim,)``) of the polynomial through ``points`` at the
    distinct ``params``, by Neville's scheme (``kw_neville_evaluate``). Errors as for
    :func:`lagrange`."""
    return _tableau(lib.kw_neville_evaluate, params, points, t)


def aitken(params, points, t) -> np.ndarray:
    """The same value as :func:`neville`, by Aitken's scheme (``kw_aitken_evaluate``)."""
    return _tableau(lib.kw_aitken_evaluate, params, points, t)


class Neville(Handle):
    """Neville's tableau at a fixed ``t`` for points of ``dim`` coordinates (``kw_neville``):
    :meth:`push` appends a point in O(n · dim) and returns the value at ``t`` of the
    interpolant through all points so far. Not safe to push from several threads at once."""

    _FREE = "kw_neville_free"
    _KIND = "Neville tableau"

    def __init__(self, t, dim):
        handle = _ffi.NevillePtr()
        check(lib.kw_neville_new(_real(t, "t"), _count(dim, "dim"), byref(handle)))
        self._adopt(handle)
        self._t = float(t)
        self._dim = int(dim)
        self._value = None

    @property
    def t(self) -> float:
        """The evaluation parameter."""
        return self._t

    @property
    def dimension(self) -> int:
        """Dimension of the points."""
        return self._dim

    @property
    def value(self):
        """The current value (a copy, shape ``(dim,)``), or ``None`` before the first push."""
        return None if self._value is None else self._value.copy()

    def __len__(self) -> int:
        n = c_size_t()
        check(lib.kw_neville_len(self._handle, byref(n)))
        return n.value

    def push(self, param, point) -> np.ndarray:
        """Appends ``point`` (``dim`` coordinates; a scalar for ``dim == 1``) at ``param`` and
        returns the new value at ``t``. On error nothing changes; a repeated parameter raises
        :class:`~knotwork.RepeatedParameterError`."""
        p = np.atleast_1d(_float_array(point, "point"))
        if p.shape != (self._dim,):
            raise ValueError(f"point must have shape ({self._dim},), got {p.shape}")
        out = np.empty(self._dim)
        check(lib.kw_neville_push(self._handle, _real(param, "param"), as_double_ptr(p), as_double_ptr(out), self._dim))
        self._value = out
        return out.copy()

    def __repr__(self) -> str:
        return f"Neville(t={self._t!r}, dim={self._dim}, points={len(self)})"


def hermite_basis(s, derivative=0) -> np.ndarray:
    """``[H0, H1, H2, H3]`` or their ``derivative``-th derivative at ``s``
    (``kw_hermite_basis``): ``H0 = 2s³ - 3s² + 1`` (weight of P0), ``H1 = s³ - 2s² + s`` (of
    h·M0), ``H2 = -2s³ + 3s²`` (of P1), ``H3 = s³ - s²`` (of h·M1); zero above the third."""
    out = np.empty(4)
    check(lib.kw_hermite_basis(_real(s, "s"), _count(derivative, "derivative"), as_double_ptr(out), 4))
    return out


def hermite(points, tangents, params=None) -> NurbsCurve:
    """The C1 piecewise cubic through ``points`` with derivatives ``tangents`` (same shape;
    with respect to the parameter) at ``params`` (strictly increasing; default ``0 … n-1``;
    ``kw_hermite_spline``): a cubic B-spline with double interior knots. Raises
    :class:`~knotwork.RepeatedParameterError` / :class:`~knotwork.KnotsDecreasingError` for
    equal / decreasing parameters, :class:`~knotwork.TooFewControlPointsError` below 2 points,
    :class:`ValueError` for mismatched shapes."""
    p, n, dim = _polygon(points)
    m, nm, dm = _polygon(tangents)
    if (nm, dm) != (n, dim):
        raise ValueError(f"tangents must have the shape of points ({n}, {dim}), got ({nm}, {dm})")
    if params is None:
        t_ptr, t_len = None, 0
    else:
        t = _vector(params, "params")
        t_ptr, t_len = as_double_ptr(_buf(t)), t.shape[0]
    return NurbsCurve._create(
        lib.kw_hermite_spline, as_double_ptr(_buf(p)), as_double_ptr(_buf(m)), n, dim, t_ptr, t_len
    )


def catmull_rom(points, tension=0.5, param="centripetal", closed=False) -> NurbsCurve:
    """The Catmull–Rom spline through ``points`` (``kw_catmull_rom``) on ``[0, 1]``, a C1
    cubic B-spline. ``param`` is ``"uniform"``, ``"centripetal"`` or ``"chordal"``
    (``"chord"``): parameter steps ``|ΔP|^α`` with α = 0, 1/2, 1. Tangents are ``2 · tension``
    times the Barry–Goldman derivative (``tension (P_{i+1} - P_{i-1})`` per segment for uniform
    parameters; 0.5 is the classical spline). Open ends use ``2 · tension · (P_1 - P_0) /
    (t_1 - t_0)``; closed curves return to the first point with the same tangent. Raises
    :class:`~knotwork.CoincidentPointsError` for consecutive equal points (centripetal and
    chordal), :class:`~knotwork.InvalidArgumentError` for a negative or non-finite tension,
    :class:`~knotwork.TooFewControlPointsError` below 2 points (3 closed), :class:`ValueError`
    for an unknown ``param``."""
    if param not in _PARAMS:
        raise ValueError(f"param must be one of {sorted(_PARAMS)}, got {param!r}")
    p, n, dim = _polygon(points)
    return NurbsCurve._create(
        lib.kw_catmull_rom, as_double_ptr(_buf(p)), n, dim, _real(tension, "tension"), _PARAMS[param], bool(closed)
    )


def cubic_spline(x, y, end="natural", start_tangent=None, end_tangent=None) -> NurbsCurve:
    """The C2 cubic spline through ``y`` (``n`` values, or ``(n, dim)`` points) at the
    strictly increasing abscissae ``x`` (``kw_cubic_spline``): a cubic B-spline on
    ``[x_0, x_{n-1}]`` with simple interior knots at the ``x_i``.

    ``end`` is ``"natural"`` (zero second derivative at the ends), ``"clamped"`` (first
    derivatives ``start_tangent`` and ``end_tangent``, required then and only then),
    ``"not_a_knot"`` (third derivative continuous at ``x_1`` and ``x_{n-2}``; 4 points or more)
    or ``"periodic"`` (first and second derivatives equal at the ends; needs ``y_0 == y_{n-1}``
    and 4 points or more). Raises :class:`~knotwork.RepeatedParameterError` /
    :class:`~knotwork.KnotsDecreasingError` for equal / decreasing ``x``,
    :class:`~knotwork.InvalidArgumentError` for periodic data whose ends differ,
    :class:`~knotwork.TooFewControlPointsError`, :class:`ValueError` for an unknown ``end``,
    tangents given or missing against it, or mismatched shapes."""
    if end not in _ENDS:
        raise ValueError(f"end must be one of {sorted(_ENDS)}, got {end!r}")
    xs = _vector(x, "x")
    p, n, dim = _polygon(y)
    if xs.shape[0] != n:
        raise ValueError(f"{xs.shape[0]} abscissae given for {n} values")
    clamped = _ENDS[end] == 1
    if clamped != (start_tangent is not None and end_tangent is not None) or (
        not clamped and (start_tangent is not None or end_tangent is not None)
    ):
        raise ValueError('start_tangent and end_tangent are required for end="clamped" and only then')
    tangents = []
    for what, v in (("start_tangent", start_tangent), ("end_tangent", end_tangent)):
        if v is None:
            tangents.append(None)
            continue
        a = np.atleast_1d(_float_array(v, what))
        if a.shape != (dim,):
            raise ValueError(f"{what} must have shape ({dim},), got {a.shape}")
        tangents.append(a)
    ptrs = [None if a is None else as_double_ptr(a) for a in tangents]
    return NurbsCurve._create(
        lib.kw_cubic_spline, as_double_ptr(_buf(xs)), as_double_ptr(_buf(p)), n, dim, _ENDS[end], ptrs[0], ptrs[1]
    )
