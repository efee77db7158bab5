"""knotwork: B-spline and NURBS curves from the knotwork geometric-modeling kernel.

A thin ctypes binding of the knotwork C ABI (``knotwork.h``; no compile step), with numpy
arrays in and out::

    import numpy as np, knotwork
    s = np.sqrt(0.5)
    circle = knotwork.NurbsCurve(
        2,
        [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1],
        [[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]],
        weights=[1, s, 1, s, 1, s, 1, s, 1],
    )
    circle.evaluate(0.125)                    # array([0.7071..., 0.7071...])
    circle.evaluate(np.linspace(0, 1, 5))     # shape (5, 2)
    circle.derivatives(0.1, 2)                # shape (3, 2): point, C', C''

Operations return new curves (curves are immutable): ``insert_knot``, ``refine``,
``remove_knot`` (a :class:`KnotRemoval` ``(curve, removed, error)``), ``elevate_degree``,
``split``, ``segment``, ``clamp``, ``reverse``, ``reparameterize`` and ``to_bezier`` (a list).
:func:`circle`, :func:`arc` and :func:`ellipse_arc` build exact conics (3-D, domain [0, 1],
angles in radians)::

    left, right = circle.split(0.5)
    bumped = circle.elevate_degree()          # degree 3, the same curve
    quarter = knotwork.arc([0, 0, 0], [1, 0, 0], [0, 1, 0], 2.0, 0.0, np.pi / 2)

:class:`BezierCurve` is a single polynomial or rational Bezier piece on [0, 1] (degree 0..25)
with ``split``, ``segment``, ``blossom``, ``elevate``, ``reduce`` (a :class:`DegreeReduction`
``(curve, error)``), ``to_nurbs`` / ``from_nurbs`` and ``to_power`` / ``from_power``; the
basis matrices are :func:`bezier_power_matrix`, :func:`power_bezier_matrix`,
:func:`hermite_bezier_matrix` and :func:`bezier_hermite_matrix`::

    q = knotwork.BezierCurve([[1, 0], [1, 1], [0, 1]], weights=[1, np.sqrt(0.5), 1])
    q.evaluate(0.5)                           # on the unit circle
    lower, error = q.elevate(2).reduce(2)     # error at rounding level

Errors raise :class:`KnotworkError` subclasses, one per C status (e.g.
:class:`KnotsDecreasingError`, :class:`ParameterOutOfDomainError`), whose ``str()`` is the C
library's message and whose ``status`` / ``status_name`` give the code.

Finding the shared library
--------------------------
The package loads ``libknotwork`` at import time from the first of these places that has it:

1. ``$KNOTWORK_LIBRARY``: the path of the shared library. When set (non-empty), it is the
   only candidate: if it does not exist or fails to load, the import fails with
   :class:`LibraryLoadError` (no fallback).
2. A ``libknotwork.so*`` bundled in the package directory (copy one in before
   ``pip install`` and the wheel ships it).
3. The library path recorded when the package was installed from the repository with
   ``pip install bindings/python`` while a built library was present (``_libpath.py``).
4. The repository's own build output, relative to this package
   (``bindings/python/knotwork/../../../``): ``$CARGO_TARGET_DIR/release`` and ``/debug`` if
   ``CARGO_TARGET_DIR`` is set, then ``target/release``, then ``target/debug``.
5. The system loader: ``ctypes.util.find_library("knotwork")``, then ``libknotwork.so.0``
   (``LD_LIBRARY_PATH``, the ldconfig cache; e.g. after ``scripts/install.sh /usr/local``).

The first candidate that exists is the library: if it cannot be loaded, or its
``kw_abi_version()`` differs from the ABI revision this package was written for
(:data:`ABI_VERSION`), the import fails with :class:`LibraryLoadError` /
:class:`AbiMismatchError` (both :class:`ImportError`) rather than trying the next one.
:func:`library_path` tells which file was loaded.
"""

from __future__ import annotations

from ._errors import (
    AbiMismatchError,
    AllocationFailedError,
    BufferTooSmallError,
    CountMismatchError,
    EmptyDomainError,
    IndexOutOfRangeError,
    InvalidArgumentError,
    InvalidDegreeError,
    InvalidDimensionError,
    InvalidToleranceError,
    InvalidWeightError,
    KnotCountMismatchError,
    KnotMultiplicityError,
    KnotNotFoundError,
    KnotsDecreasingError,
    KnotworkError,
    LibraryLoadError,
    LibraryNotFoundError,
    CoincidentPointsError,
    IllConditionedError,
    FaceVertexOutOfRangeError,
    FaceTooSmallError,
    RepeatedFaceVertexError,
    CreaseNotAnEdgeError,
    InvalidSharpnessError,
    HoleOutOfRangeError,
    NonTriangleFaceError,
    FVarIndexOutOfRangeError,
    ParseError,
    IoError,
    UnsupportedError,
    NoLimitSurfaceError,
    MultiplicityExceededError,
    NotConvergedError,
    RepeatedParameterError,
    TooManyLevelsError,
    NonFiniteError,
    NullPointerError,
    PanicError,
    ParameterOutOfDomainError,
    ResultNotFiniteError,
    SizeOverflowError,
    Status,
    TooFewControlPointsError,
    error_class_for,
)
from . import _errors, _ffi
from ._ffi import ABI_VERSION
from ._curve import KnotRemoval, NurbsCurve
from ._bezier import (
    BezierCurve,
    DegreeReduction,
    bezier_hermite_matrix,
    bezier_power_matrix,
    bezier_to_hermite,
    bezier_to_power,
    hermite_bezier_matrix,
    hermite_to_bezier,
    power_bezier_matrix,
    power_to_bezier,
)
from ._conic import arc, circle, conic_arc, ellipse_arc
from ._interp import (
    Lagrange,
    Neville,
    aitken,
    catmull_rom,
    cubic_spline,
    hermite,
    hermite_basis,
    lagrange,
    neville,
)
from ._flow import curve_shortening_flow
from ._frenet import frenet_frame
from ._fit import approximate, arc_length_params, interpolate, reparameterize_by_arc_length
from ._subdivision import chaikin, four_point, lane_riesenfeld, lane_riesenfeld_limit, subdivide
from ._subdivision_analysis import MaskAnalysis, analyze_mask
from ._subdiv import RefinedLevel, RefinedMesh, StencilTable, SubdivisionMesh
from ._subdiv_schemes import subdivide_scheme


def version() -> str:
    """The version of the loaded C library (``kw_version_string``), ``"MAJOR.MINOR.PATCH"``."""
    return (_ffi.lib.kw_version_string() or b"").decode("ascii")


def abi_version() -> int:
    """The ABI revision of the loaded library (``kw_abi_version``); equals :data:`ABI_VERSION`."""
    return int(_ffi.lib.kw_abi_version())


def library_path() -> str:
    """The absolute path of the loaded shared library (for the system loader, the file it
    mapped, where that can be determined)."""
    return _ffi.LIBRARY_PATH


def library_origin() -> str:
    """Which discovery step found the library: ``"env"``, ``"bundled"``, ``"recorded"``,
    ``"cargo-target-dir"``, ``"repository"`` or ``"system"``."""
    return _ffi.LIBRARY_ORIGIN


#: The version of the loaded C library.
__version__ = version()

__all__ = [
    "ABI_VERSION",
    "NurbsCurve",
    "KnotRemoval",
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
    "circle",
    "interpolate",
    "Lagrange",
    "lagrange",
    "neville",
    "Neville",
    "aitken",
    "hermite_basis",
    "hermite",
    "catmull_rom",
    "cubic_spline",
    "curve_shortening_flow",
    "frenet_frame",
    "approximate",
    "arc_length_params",
    "reparameterize_by_arc_length",
    "chaikin",
    "four_point",
    "lane_riesenfeld",
    "lane_riesenfeld_limit",
    "subdivide",
    "subdivide_scheme",
    "analyze_mask",
    "MaskAnalysis",
    "SubdivisionMesh",
    "RefinedMesh",
    "RefinedLevel",
    "StencilTable",
    "conic_arc",
    "arc",
    "ellipse_arc",
    "version",
    "abi_version",
    "library_path",
    "library_origin",
] + _errors.__all__
