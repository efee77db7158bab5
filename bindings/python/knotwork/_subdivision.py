"""Curve subdivision schemes on control polygons (over ``kw_subdivide_*``).

Polygons are ``(n, dim)`` arrays (a 1-D array is ``dim == 1``); results have the same layout.
"""

from __future__ import annotations

from ctypes import byref, c_size_t

import numpy as np

from . import _ffi
from ._errors import Status
from ._curve import NurbsCurve, _count, _float_array, _real
from ._ffi import as_double_ptr, check, lib

__all__ = ["chaikin", "lane_riesenfeld", "four_point", "subdivide", "lane_riesenfeld_limit"]


def _polygon(points):
    p = _float_array(points, "points")
    if p.ndim == 1:
        p = p.reshape(-1, 1)
    if p.ndim != 2:
        raise ValueError(f"points must be an (n, dim) array, got shape {p.shape}")
    return np.ascontiguousarray(p), p.shape[0], p.shape[1]


def _two_call(fn, points, *args):
    """Calls a ``kw_subdivide_*`` function twice: once for the size, once for the data."""
    p, n, dim = _polygon(points)
    buf = p if p.size else np.zeros(1)
    needed = c_size_t(0)
    status = fn(as_double_ptr(buf), n, dim, *args, None, 0, byref(needed))
    if status not in (Status.OK, Status.BUFFER_TOO_SMALL):
        check(status)
    out = np.empty(max(needed.value, 1))
    check(fn(as_double_ptr(buf), n, dim, *args, as_double_ptr(out), out.shape[0], byref(needed)))
    return out[: needed.value].reshape(-1, dim)


def chaikin(points, levels, closed=False) -> np.ndarray:
    """``levels`` steps of Chaikin corner cutting (``kw_subdivide_chaikin``): each edge gives
    the points at 1/4 and 3/4. Open polygons give ``2n - 2`` points per step, closed
    ``2n``. The limit is the uniform quadratic B-spline (:func:`lane_riesenfeld_limit` with
    degree 2)."""
    return _two_call(lib.kw_subdivide_chaikin, points, _count(levels, "levels"), bool(closed))


def lane_riesenfeld(points, degree, levels, closed=False) -> np.ndarray:
    """``levels`` steps of Lane–Riesenfeld refinement of ``degree`` (double every point, then
    average neighbours ``degree`` times; ``kw_subdivide_lane_riesenfeld``). Open polygons give
    ``2n - degree`` points per step, closed ``2n``; the limit is the uniform B-spline of that
    degree."""
    return _two_call(
        lib.kw_subdivide_lane_riesenfeld,
        points,
        _count(degree, "degree"),
        _count(levels, "levels"),
        bool(closed),
    )


def four_point(points, levels, w=1.0 / 16.0, closed=False) -> np.ndarray:
    """``levels`` steps of the interpolating 4-point scheme with tension ``w``
    (``kw_subdivide_four_point``): old points stay, each edge gets
    ``(1/2 + w)(P_i + P_{i+1}) - w (P_{i-1} + P_{i+2})``. Open polygons (``2n - 1`` points per
    step) use linearly extrapolated neighbours at the ends."""
    return _two_call(
        lib.kw_subdivide_four_point, points, _count(levels, "levels"), _real(w, "w"), bool(closed)
    )


def subdivide(points, mask, levels, closed=False) -> np.ndarray:
    """``levels`` steps of the binary scheme with ``mask`` (``kw_subdivide_mask``):
    ``Q_i = sum_k mask[k] P_{(i-k)/2}`` over ``i - k`` even; the even and the odd coefficients
    must each sum to 1. Chaikin is ``[1, 3, 3, 1] / 4``, the cubic B-spline
    ``[1, 4, 6, 4, 1] / 8``, the 4-point scheme ``[-w, 0, 1/2 + w, 1, 1/2 + w, 0, -w]``."""
    m = _float_array(mask, "mask")
    if m.ndim != 1:
        raise ValueError(f"mask must be a 1-D array, got shape {m.shape}")
    mb = m if m.size else np.zeros(1)
    return _two_call(
        lib.kw_subdivide_mask,
        points,
        as_double_ptr(mb),
        m.shape[0],
        _count(levels, "levels"),
        bool(closed),
    )


def lane_riesenfeld_limit(points, degree, closed=False) -> NurbsCurve:
    """The limit curve of :func:`lane_riesenfeld` as a B-spline (``kw_lane_riesenfeld_limit``):
    uniform knots ``0 … n + degree`` (domain ``[degree, n]``) for an open polygon; for a closed
    one the first ``degree`` points are repeated at the end (domain ``[degree, n + degree]``)."""
    p, n, dim = _polygon(points)
    buf = p if p.size else np.zeros(1)
    out = _ffi.CurvePtr()
    check(lib.kw_lane_riesenfeld_limit(as_double_ptr(buf), n, dim, _count(degree, "degree"), bool(closed), byref(out)))
    return NurbsCurve._from_handle(out)
