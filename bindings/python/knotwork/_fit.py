"""Curve fitting and arc-length reparameterization (over ``kw_interpolate``,
``kw_interpolate_tangents``, ``kw_approximate``, ``kw_approximate_tolerance``,
``kw_nurbs_curve_arc_length_params``, ``kw_nurbs_curve_arc_length_reparameterize``)."""

from __future__ import annotations

from ctypes import byref, c_double

import numpy as np

from . import _ffi
from ._curve import NurbsCurve, _count, _float_array, _real
from ._ffi import as_double_ptr, check, lib
from ._subdivision import _polygon

__all__ = ["interpolate", "approximate", "arc_length_params", "reparameterize_by_arc_length"]

_PARAMS = {"uniform": 0, "chord": 1, "chord_length": 1, "centripetal": 2, "universal": 3}
_KNOTS = {"average": 0, "uniform": 1}


def _param(param) -> int:
    if param not in _PARAMS:
        raise ValueError(f"param must be one of {sorted(_PARAMS)}, got {param!r}")
    return _PARAMS[param]


def _tangent(value, dim: int, what: str) -> np.ndarray:
    d = np.ascontiguousarray(_float_array(value, what).reshape(-1))
    if d.shape[0] != dim:
        raise ValueError(f"{what} must have {dim} coordinates, got {d.shape[0]}")
    return d


def interpolate(points, degree=3, param="centripetal", knots="average", start_tangent=None, end_tangent=None) -> NurbsCurve:
    """The clamped B-spline of ``degree`` through every point (an ``(n, dim)`` array, in order;
    ``kw_interpolate``, The NURBS Book A9.1), on the domain ``[0, 1]``.

    ``param`` chooses the parameters: ``"uniform"``, ``"chord"`` (chord length),
    ``"centripetal"`` or ``"universal"`` (Lim: where the basis functions on uniform knots peak;
    the knots are then those uniform ones and ``knots`` is ignored); ``knots`` the interior
    knots: ``"average"`` (de Boor's averaging) or ``"uniform"``.

    With ``start_tangent`` and ``end_tangent`` (both or neither; ``dim`` coordinates each) the
    curve also has those first derivatives at its ends (``kw_interpolate_tangents``, The NURBS
    Book eqs. 9.11–9.12, two more control points, averaged knots eq. 9.22, degree at least 2).
    They are derivatives with respect to the ``[0, 1]`` parameter, not unit vectors: scale a
    direction by about the curve's length.

    Raises :class:`~knotwork.CoincidentPointsError` for coinciding consecutive
    points with chord or centripetal parameters, :class:`~knotwork.IllConditionedError` when
    uniform knots make the system (nearly) singular, :class:`~knotwork.TooFewControlPointsError`
    for fewer than ``degree + 1`` points, and :class:`ValueError` for an unknown option name or
    a tangent of the wrong size.
    """
    code = _param(param)
    if knots not in _KNOTS:
        raise ValueError(f"knots must be one of {sorted(_KNOTS)}, got {knots!r}")
    if (start_tangent is None) != (end_tangent is None):
        raise ValueError("give both start_tangent and end_tangent, or neither")
    p, n, dim = _polygon(points)
    buf = p if p.size else np.zeros(1)
    out = _ffi.CurvePtr()
    if start_tangent is not None:
        d0 = _tangent(start_tangent, dim, "start_tangent")
        d1 = _tangent(end_tangent, dim, "end_tangent")
        check(
            lib.kw_interpolate_tangents(
                as_double_ptr(buf), n, dim, _count(degree, "degree"), code, as_double_ptr(d0), as_double_ptr(d1), byref(out)
            )
        )
        return NurbsCurve._from_handle(out)
    check(lib.kw_interpolate(as_double_ptr(buf), n, dim, _count(degree, "degree"), code, _KNOTS[knots], byref(out)))
    return NurbsCurve._from_handle(out)


def approximate(points, degree=3, n_ctrl=None, tol=None, param="centripetal") -> tuple[NurbsCurve, float]:
    """The least-squares B-spline of ``degree`` to ``points`` (an ``(n, dim)`` array, in order)
    on ``[0, 1]``, the first and last points interpolated, as ``(curve, max_error)`` where
    ``max_error`` is the largest distance from a point to the curve at its parameter.

    Give exactly one of ``n_ctrl`` (the control-point count, ``degree + 1`` to ``n``;
    ``kw_approximate``) or ``tol`` (the largest allowed error: a count meeting it whose
    predecessor does not; ``kw_approximate_tolerance``). ``param`` as for :func:`interpolate`.
    Raises :class:`~knotwork.NotConvergedError` when not even interpolation meets ``tol``,
    :class:`~knotwork.TooFewControlPointsError` for ``n_ctrl < degree + 1``,
    :class:`~knotwork.InvalidArgumentError` for ``n_ctrl > n``, and :class:`ValueError` when
    neither or both of ``n_ctrl`` and ``tol`` are given.
    """
    code = _param(param)
    if (n_ctrl is None) == (tol is None):
        raise ValueError("give exactly one of n_ctrl and tol")
    p, n, dim = _polygon(points)
    buf = p if p.size else np.zeros(1)
    out = _ffi.CurvePtr()
    err = c_double()
    if n_ctrl is not None:
        status = lib.kw_approximate(as_double_ptr(buf), n, dim, _count(degree, "degree"), _count(n_ctrl, "n_ctrl"), code, byref(out), byref(err))
    else:
        status = lib.kw_approximate_tolerance(as_double_ptr(buf), n, dim, _count(degree, "degree"), _real(tol, "tol"), code, byref(out), byref(err))
    check(status)
    return NurbsCurve._from_handle(out), err.value


def arc_length_params(curve: NurbsCurve, s, tol=1e-10) -> np.ndarray:
    """The parameters of ``curve`` at the arc lengths ``s`` (a scalar or array, each in
    ``[0, length]`` from the domain start), each to ``tol`` in length; the length table is
    built once per call (``kw_nurbs_curve_arc_length_params``)."""
    a = _float_array(s, "s")
    flat = np.ascontiguousarray(a.reshape(-1))
    out = np.empty(max(flat.shape[0], 1))
    buf = flat if flat.size else np.zeros(1)
    check(lib.kw_nurbs_curve_arc_length_params(curve._handle, as_double_ptr(buf), flat.shape[0], _real(tol, "tol"), as_double_ptr(out)))
    res = out[: flat.shape[0]].reshape(a.shape)
    return float(res) if res.ndim == 0 else res


def reparameterize_by_arc_length(curve: NurbsCurve, tol=1e-6) -> tuple[NurbsCurve, float]:
    """A cubic B-spline on ``[0, L]`` (``L`` the length) approximating ``curve`` parameterized
    by arc length (so its speed is close to 1), as ``(approximation, error)`` with ``error <=
    tol`` the largest distance found over a dense check
    (``kw_nurbs_curve_arc_length_reparameterize``)."""
    out = _ffi.CurvePtr()
    err = c_double()
    check(lib.kw_nurbs_curve_arc_length_reparameterize(curve._handle, _real(tol, "tol"), byref(out), byref(err)))
    return NurbsCurve._from_handle(out), err.value
