"""Exact conics as rational quadratic NURBS: ``circle``, ``arc`` and ``ellipse_arc``
(``kw_nurbs_curve_circle`` / ``kw_nurbs_curve_ellipse_arc``).

Conventions: every result is a 3-D, rational, clamped curve of degree 2 on the domain
``[0, 1]``; angles are in radians; points and directions are 3-vectors (any array-like of
three real numbers). The curves are exact: every point lies on the circle or ellipse up to
rounding (the parameterization is rational, not proportional to the angle).
"""

from __future__ import annotations

from ctypes import byref

from . import _ffi
from ._curve import NurbsCurve, _float_array, _real
from ._ffi import check, lib

__all__ = ["circle", "arc", "ellipse_arc", "conic_arc"]


def _vec3(value, what: str) -> _ffi.kw_vec3:
    """A 3-vector as a ``kw_vec3`` (NaN and infinities pass through, for the C layer to
    report)."""
    a = _float_array(value, what)
    if a.shape != (3,):
        raise ValueError(f"{what} must be a 3-vector, got shape {a.shape}")
    return _ffi.kw_vec3(float(a[0]), float(a[1]), float(a[2]))


def _adopt(out) -> NurbsCurve:
    return NurbsCurve._from_handle(out)


def circle(center, normal, radius) -> NurbsCurve:
    """The full circle of ``radius`` around ``center`` in the plane through ``center`` with
    normal ``normal`` (``kw_nurbs_curve_circle``): 9 control points, four quarter arcs,
    domain ``[0, 1]``.

    It starts (and ends) at ``center + radius * x``, where ``x`` is the unit vector along
    ``cross(normal, e)`` for the coordinate axis ``e`` least aligned with the normal, and runs
    counter-clockwise seen from the tip of the normal. ``normal`` need not be a unit vector.

    Raises :class:`~knotwork.InvalidArgumentError` (a :class:`ValueError`) for a radius that
    is not positive and finite, a zero or non-finite normal, or a non-finite centre.
    """
    out = _ffi.CurvePtr()
    check(lib.kw_nurbs_curve_circle(_vec3(center, "center"), _vec3(normal, "normal"), _real(radius, "radius"), byref(out)))
    return _adopt(out)


def ellipse_arc(center, x_axis, y_axis, rx, ry, start, end) -> NurbsCurve:
    """The elliptical arc ``center + rx cos(θ) x̂ + ry sin(θ) ŷ`` for ``θ`` from ``start`` to
    ``end`` radians (``0 < end - start <= 2π``), as an exact rational quadratic on ``[0, 1]``
    (``kw_nurbs_curve_ellipse_arc``): ``C(0)`` is the point at ``start``, ``C(1)`` the point
    at ``end``, and the sweep is cut into ``ceil(sweep / 90°)`` equal pieces.

    ``x̂`` and ``ŷ`` are ``x_axis`` and ``y_axis`` normalized (any non-zero lengths), but not
    orthogonalized: they must be perpendicular (``|cos| <= 1e-12`` between them). ``rx`` and
    ``ry`` are the semi-axes along them.

    Raises :class:`~knotwork.InvalidArgumentError` (a :class:`ValueError`) for radii that are
    not positive and finite, a sweep outside ``(0, 2π]``, a zero or non-perpendicular axis, or
    non-finite input.
    """
    out = _ffi.CurvePtr()
    check(
        lib.kw_nurbs_curve_ellipse_arc(
            _vec3(center, "center"),
            _vec3(x_axis, "x_axis"),
            _vec3(y_axis, "y_axis"),
            _real(rx, "rx"),
            _real(ry, "ry"),
            _real(start, "start"),
            _real(end, "end"),
            byref(out),
        )
    )
    return _adopt(out)


def arc(center, x_axis, y_axis, radius, start, end) -> NurbsCurve:
    """The circular arc ``center + radius (cos(θ) x̂ + sin(θ) ŷ)`` for ``θ`` from ``start`` to
    ``end`` radians (``0 < end - start <= 2π``), exact, on the domain ``[0, 1]``: the
    :func:`ellipse_arc` with ``rx == ry == radius``. ``x_axis`` and ``y_axis`` are normalized
    and must be perpendicular; the arc runs counter-clockwise seen from the tip of
    ``cross(x_axis, y_axis)``.

    Raises :class:`~knotwork.InvalidArgumentError` as :func:`ellipse_arc` does.
    """
    return ellipse_arc(center, x_axis, y_axis, radius, radius, start, end)


def conic_arc(p0, t0, p2, t2, p) -> NurbsCurve:
    """The conic arc from ``p0`` to ``p2`` with end tangent directions ``t0`` and ``t2`` that
    passes through ``p`` (``kw_nurbs_curve_conic_arc``): a 3-D rational quadratic on
    ``[0, 1]`` whose middle control point is where the tangent lines meet. Its middle weight is
    below 1 for an ellipse, 1 for a parabola and above 1 for a hyperbola.

    Raises :class:`~knotwork.InvalidArgumentError` for parallel or skew tangent lines, or a
    point ``p`` off their plane or outside the control triangle.
    """
    out = _ffi.CurvePtr()
    check(
        lib.kw_nurbs_curve_conic_arc(
            _vec3(p0, "p0"), _vec3(t0, "t0"), _vec3(p2, "p2"), _vec3(t2, "t2"), _vec3(p, "p"), byref(out)
        )
    )
    return _adopt(out)
