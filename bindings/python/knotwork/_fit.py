"""Curve fitting (over ``kw_interpolate``)."""

from __future__ import annotations

from ctypes import byref

import numpy as np

from . import _ffi
from ._curve import NurbsCurve, _count
from ._ffi import as_double_ptr, check, lib
from ._subdivision import _polygon

__all__ = ["interpolate"]

_PARAMS = {"uniform": 0, "chord": 1, "chord_length": 1, "centripetal": 2}
_KNOTS = {"average": 0, "uniform": 1}


def interpolate(points, degree=3, param="centripetal", knots="average") -> NurbsCurve:
    """The clamped B-spline of ``degree`` through every point (an ``(n, dim)`` array, in order;
    ``kw_interpolate``, The NURBS Book A9.1), on the domain ``[0, 1]``.

    ``param`` chooses the parameters: ``"uniform"``, ``"chord"`` (chord length) or
    ``"centripetal"``; ``knots`` the interior knots: ``"average"`` (de Boor's averaging) or
    ``"uniform"``. Raises :class:`~knotwork.CoincidentPointsError` for coinciding consecutive
    points with chord or centripetal parameters, :class:`~knotwork.IllConditionedError` when
    uniform knots make the system (nearly) singular, :class:`~knotwork.TooFewControlPointsError`
    for fewer than ``degree + 1`` points, and :class:`ValueError` for an unknown option name.
    """
    if param not in _PARAMS:
        raise ValueError(f"param must be one of {sorted(_PARAMS)}, got {param!r}")
    if knots not in _KNOTS:
        raise ValueError(f"knots must be one of {sorted(_KNOTS)}, got {knots!r}")
    p, n, dim = _polygon(points)
    buf = p if p.size else np.zeros(1)
    out = _ffi.CurvePtr()
    check(lib.kw_interpolate(as_double_ptr(buf), n, dim, _count(degree, "degree"), _PARAMS[param], _KNOTS[knots], byref(out)))
    return NurbsCurve._from_handle(out)
