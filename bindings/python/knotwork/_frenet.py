"""The generalized Frenet frame of curves in 2 to 4 dimensions (over
``kw_nurbs_curve_frenet_frame_nd``)."""

from __future__ import annotations

import numpy as np

from ._curve import NurbsCurve, _real
from ._ffi import as_double_ptr, check, lib

__all__ = ["frenet_frame"]


def frenet_frame(curve: NurbsCurve, t):
    """``(frame, curvatures)`` of ``curve`` (dimension ``n`` = 2, 3 or 4) at ``t``.

    ``frame`` is an ``(n, n)`` array whose rows ``e_1 … e_n`` are the Gram–Schmidt
    orthonormalization of the derivatives ``C', …, C^(n)``, the last row chosen so that
    ``det(frame) == +1``; ``curvatures`` holds the ``n - 1`` generalized curvatures
    ``χ_i = <e_i', e_{i+1}> / |C'|`` (the signed curvature in 2-D; curvature and torsion in
    3-D, as :meth:`NurbsCurve.curvature` and :meth:`NurbsCurve.torsion`). Where the
    derivatives are dependent the frame is completed by fixed coordinate axes and the
    curvatures past the rank are 0; at zero speed the tangent follows the first non-vanishing
    derivative and every curvature is 0.

    Raises :class:`~knotwork.InvalidArgumentError` for a 1-D curve or a curve constant near
    ``t``, :class:`~knotwork.ParameterOutOfDomainError` for ``t`` outside the domain.
    """
    if not isinstance(curve, NurbsCurve):
        raise TypeError(f"curve must be a NurbsCurve, got {type(curve).__name__}")
    n = curve.dimension
    frame = np.empty((n, n))
    curvatures = np.empty(max(n - 1, 1))
    check(
        lib.kw_nurbs_curve_frenet_frame_nd(
            curve._handle,
            _real(t, "t"),
            as_double_ptr(frame),
            frame.size,
            as_double_ptr(curvatures),
            n - 1 if n > 1 else 0,
        )
    )
    return frame, curvatures[: n - 1]
