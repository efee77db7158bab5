"""Curve-shortening flow of closed polylines (over ``kw_curve_shortening_flow``)."""

from __future__ import annotations

import numpy as np

from ._curve import _count, _float_array, _real
from ._ffi import as_double_ptr, check, lib

__all__ = ["curve_shortening_flow"]


def curve_shortening_flow(points, time, steps=None, resample=False) -> np.ndarray:
    """Evolves the closed polyline ``points`` (an ``(n, dim)`` array, ``dim`` = 2 … 4,
    ``n >= 3``; the closing edge is implied) by the curve-shortening flow ``x_t = κN`` for
    ``time`` and returns the ``(n, dim)`` result.

    The discrete curvature vector is ``2 (u_i - u_{i-1}) / (h_{i-1} + h_i)``; explicit Euler
    steps are clamped to ``¼ min h_{i-1} h_i`` (half the stability bound). ``steps`` splits
    ``time`` into that many equal intervals (each still clamped; ``None`` lets the bound
    choose). With ``resample`` the vertices are redistributed at equal arc length whenever
    the longest edge exceeds twice the shortest; otherwise row ``i`` is input point ``i``
    evolved. A circle of radius ``r0`` shrinks as ``sqrt(r0² - 2t)``; any simple closed
    planar curve loses area at the rate ``2π`` and collapses at ``time = area / 2π``.

    Raises :class:`~knotwork.TooFewControlPointsError` (fewer than 3 points),
    :class:`~knotwork.NonFiniteError`, :class:`~knotwork.InvalidArgumentError` (bad ``time``,
    dimension 1), :class:`~knotwork.InvalidDimensionError`,
    :class:`~knotwork.CoincidentPointsError` (consecutive points equal, or the curve collapsed),
    :class:`~knotwork.TooManyLevelsError` (more than 2^20 steps).
    """
    p = _float_array(points, "points")
    if p.ndim != 2:
        raise ValueError(f"points must be an (n, dim) array, got shape {p.shape}")
    p = np.ascontiguousarray(p)
    n, dim = p.shape
    nsteps = 0 if steps is None else _count(steps, "steps")
    buf = p if p.size else np.zeros(1)
    out = np.empty((n, dim)) if p.size else np.zeros(1)
    check(
        lib.kw_curve_shortening_flow(
            as_double_ptr(buf), n, dim, _real(time, "time"), nsteps, bool(resample),
            as_double_ptr(out), out.size,
        )
    )
    return out.reshape(n, dim)
