"""Analysis of binary stationary subdivision masks (over ``kw_subdivision_mask_*``)."""

from __future__ import annotations

from ctypes import byref, c_size_t
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ._curve import _float_array
from ._errors import Status
from ._ffi import as_double_ptr, check, kw_mask_analysis, lib

__all__ = ["MaskAnalysis", "analyze_mask"]


@dataclass(frozen=True)
class MaskAnalysis:
    """The result of :func:`analyze_mask`.

    ``eigenvalues`` (complex, by decreasing modulus) are those of the local subdivision matrix
    of the invariant neighbourhood; ``neighbourhood`` gives the parameters of its points
    relative to the centre (a vertex for ``primal`` schemes, an edge midpoint for dual ones
    like Chaikin), in units of the level's spacing. ``smoothness`` is the highest ``k`` with
    ``C^k`` verified by Dyn's difference schemes (``None``: convergence not verified);
    ``necessary_smoothness`` the highest ``k`` allowed by the eigenvalues. ``limit_mask`` and
    ``tangent_mask`` (``None`` when they do not exist) give the limit position and the
    derivative with respect to the parameter at the centre as weights over ``neighbourhood``.
    """

    eigenvalues: np.ndarray
    neighbourhood: np.ndarray
    smoothness: Optional[int]
    necessary_smoothness: Optional[int]
    converges: bool
    affine_invariant: bool
    primal: bool
    limit_mask: Optional[np.ndarray]
    tangent_mask: Optional[np.ndarray]


def _array(fn, buf, n) -> np.ndarray:
    """Two calls of a ``kw_subdivision_mask_*`` array function: size, then data."""
    needed = c_size_t(0)
    status = fn(as_double_ptr(buf), n, None, 0, byref(needed))
    if status not in (Status.OK, Status.BUFFER_TOO_SMALL):
        check(status)
    out = np.empty(max(needed.value, 1))
    check(fn(as_double_ptr(buf), n, as_double_ptr(out), out.shape[0], byref(needed)))
    return out[: needed.value]


def analyze_mask(mask) -> MaskAnalysis:
    """Analyzes the binary stationary scheme with ``mask`` (the convention of
    :func:`subdivide`: ``Q_i = sum_j mask[i - 2j] P_j``; ``kw_subdivision_mask_analyze``).

    A mask that is not affine invariant or diverges is analyzed too and gets
    ``converges == False``. Raises :class:`~knotwork.InvalidArgumentError` for an empty or
    all-zero mask, non-finite coefficients or more than 64 of them, and :class:`ValueError`
    for a mask that is not 1-D."""
    m = _float_array(mask, "mask")
    if m.ndim != 1:
        raise ValueError(f"mask must be a 1-D array, got shape {m.shape}")
    buf = m if m.size else np.zeros(1)
    n = m.shape[0]
    info = kw_mask_analysis()
    check(lib.kw_subdivision_mask_analyze(as_double_ptr(buf), n, byref(info)))
    ev = _array(lib.kw_subdivision_mask_eigenvalues, buf, n)
    limit = _array(lib.kw_subdivision_mask_limit_mask, buf, n) if info.has_limit_mask else None
    tangent = _array(lib.kw_subdivision_mask_tangent_mask, buf, n) if info.has_tangent_mask else None
    return MaskAnalysis(
        eigenvalues=ev[0::2] + 1j * ev[1::2],
        neighbourhood=_array(lib.kw_subdivision_mask_neighbourhood, buf, n),
        smoothness=info.smoothness if info.smoothness >= 0 else None,
        necessary_smoothness=info.necessary_smoothness if info.necessary_smoothness >= 0 else None,
        converges=bool(info.converges),
        affine_invariant=bool(info.affine_invariant),
        primal=bool(info.primal),
        limit_mask=limit,
        tangent_mask=tangent,
    )
