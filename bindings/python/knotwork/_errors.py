"""Exceptions of the knotwork Python package.

Every failing C call raises a :class:`KnotworkError` subclass chosen by its ``kw_status`` code
(one class per status of ``include/knotwork.h``). The exception's ``str()`` is the C message
from ``kw_last_error_message`` exactly as the library wrote it; ``status`` holds the code (a
:class:`Status` member) and ``status_name`` its C name from ``kw_status_str``.

Errors that the C ABI cannot see (an array of the wrong rank, a negative count that ``size_t``
cannot hold) are raised in Python as plain :class:`ValueError` / :class:`TypeError`. Problems
finding or loading the shared library raise :class:`LibraryLoadError`, an :class:`ImportError`.

This module does not touch the shared library, so it imports even when the library is missing.
"""

from __future__ import annotations

import enum

__all__ = [
    "Status",
    "KnotworkError",
    "NullPointerError",
    "BufferTooSmallError",
    "SizeOverflowError",
    "AllocationFailedError",
    "InvalidArgumentError",
    "CountMismatchError",
    "NonFiniteError",
    "ParameterOutOfDomainError",
    "ResultNotFiniteError",
    "IndexOutOfRangeError",
    "InvalidDimensionError",
    "InvalidDegreeError",
    "KnotCountMismatchError",
    "TooFewControlPointsError",
    "KnotsDecreasingError",
    "KnotMultiplicityError",
    "InvalidWeightError",
    "EmptyDomainError",
    "InvalidToleranceError",
    "KnotNotFoundError",
    "MultiplicityExceededError",
    "RepeatedParameterError",
    "CoincidentPointsError",
    "TooManyLevelsError",
    "NotConvergedError",
    "IllConditionedError",
    "FaceVertexOutOfRangeError",
    "FaceTooSmallError",
    "RepeatedFaceVertexError",
    "CreaseNotAnEdgeError",
    "InvalidSharpnessError",
    "HoleOutOfRangeError",
    "NonTriangleFaceError",
    "FVarIndexOutOfRangeError",
    "ParseError",
    "IoError",
    "UnsupportedError",
    "NoLimitSurfaceError",
    "PanicError",
    "LibraryLoadError",
    "LibraryNotFoundError",
    "AbiMismatchError",
    "error_class_for",
]


class Status(enum.IntEnum):
    """Mirror of the C ``kw_status`` enum (``KW_STATUS_<NAME>`` is ``Status.<NAME>``).

    Codes are numbered in blocks and never reused: 0 success; 1xx arguments, buffers and
    sizes; 2xx curve definitions; 3xx curve operations; 4xx meshes and subdivision; 9xx
    internal errors.
    """

    OK = 0
    NULL_POINTER = 100
    BUFFER_TOO_SMALL = 101
    SIZE_OVERFLOW = 102
    ALLOCATION_FAILED = 103
    INVALID_ARGUMENT = 104
    COUNT_MISMATCH = 105
    NON_FINITE = 106
    PARAMETER_OUT_OF_DOMAIN = 107
    RESULT_NOT_FINITE = 108
    INDEX_OUT_OF_RANGE = 109
    UNSUPPORTED = 110
    INVALID_DIMENSION = 200
    INVALID_DEGREE = 201
    KNOT_COUNT_MISMATCH = 202
    TOO_FEW_CONTROL_POINTS = 203
    KNOTS_DECREASING = 204
    KNOT_MULTIPLICITY = 205
    INVALID_WEIGHT = 206
    EMPTY_DOMAIN = 207
    INVALID_TOLERANCE = 300
    KNOT_NOT_FOUND = 301
    MULTIPLICITY_EXCEEDED = 302
    REPEATED_PARAMETER = 303
    COINCIDENT_POINTS = 304
    TOO_MANY_LEVELS = 305
    NOT_CONVERGED = 306
    ILL_CONDITIONED = 307
    FACE_VERTEX_OUT_OF_RANGE = 400
    FACE_TOO_SMALL = 401
    REPEATED_FACE_VERTEX = 402
    CREASE_NOT_AN_EDGE = 403
    INVALID_SHARPNESS = 404
    HOLE_OUT_OF_RANGE = 405
    NON_TRIANGLE_FACE = 406
    FVAR_INDEX_OUT_OF_RANGE = 407
    PARSE_ERROR = 408
    IO_ERROR = 409
    NO_LIMIT_SURFACE = 410
    PANIC = 900

    @property
    def c_name(self) -> str:
        """The C enumerator name, e.g. ``"KW_STATUS_NULL_POINTER"``."""
        return "KW_STATUS_" + self.name


class KnotworkError(Exception):
    """A knotwork C call failed.

    Attributes:
        status: the ``kw_status`` code (a :class:`Status` member, or a plain ``int`` for a
            code this package does not know).
        status_name: the C name of the code, e.g. ``"KW_STATUS_KNOTS_DECREASING"``.
        message: the C message (also ``str(error)``).
    """

    #: The status this class stands for (``None`` for the base class).
    status_code: Status | None = None

    def __init__(self, message: str, status: int | None = None, status_name: str | None = None):
        super().__init__(message)
        if status is None:
            status = self.status_code if self.status_code is not None else -1
        try:
            status = Status(status)
        except ValueError:
            pass
        self.status = status
        if status_name is None:
            status_name = status.c_name if isinstance(status, Status) else "KW_STATUS_UNKNOWN"
        self.status_name = status_name
        self.message = message

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.message!r}, status={int(self.status)}, status_name={self.status_name!r})"

    def __reduce__(self):
        return (type(self), (self.message, int(self.status), self.status_name))


class NullPointerError(KnotworkError):
    """``KW_STATUS_NULL_POINTER``: a required pointer argument was NULL (only reachable through
    the low-level ``knotwork._ffi.lib``)."""

    status_code = Status.NULL_POINTER


class BufferTooSmallError(KnotworkError):
    """``KW_STATUS_BUFFER_TOO_SMALL``: an output buffer was too small."""

    status_code = Status.BUFFER_TOO_SMALL


class SizeOverflowError(KnotworkError, ValueError):
    """``KW_STATUS_SIZE_OVERFLOW``: a count overflows the addressable size or a resource limit."""

    status_code = Status.SIZE_OVERFLOW


class AllocationFailedError(KnotworkError, MemoryError):
    """``KW_STATUS_ALLOCATION_FAILED``: memory could not be allocated."""

    status_code = Status.ALLOCATION_FAILED


class InvalidArgumentError(KnotworkError, ValueError):
    """``KW_STATUS_INVALID_ARGUMENT``: an argument is invalid (e.g. derivative order above 64)."""

    status_code = Status.INVALID_ARGUMENT


class CountMismatchError(KnotworkError, ValueError):
    """``KW_STATUS_COUNT_MISMATCH``: two counts that must agree do not (e.g. weights vs points)."""

    status_code = Status.COUNT_MISMATCH


class NonFiniteError(KnotworkError, ValueError):
    """``KW_STATUS_NON_FINITE``: NaN or infinity in knots, points or weights."""

    status_code = Status.NON_FINITE


class ParameterOutOfDomainError(KnotworkError, ValueError):
    """``KW_STATUS_PARAMETER_OUT_OF_DOMAIN``: an evaluation parameter outside the domain, or NaN.
    Parameters are never clamped."""

    status_code = Status.PARAMETER_OUT_OF_DOMAIN


class ResultNotFiniteError(KnotworkError, ArithmeticError):
    """``KW_STATUS_RESULT_NOT_FINITE``: a point or derivative overflows double precision (input at
    the limits of the range); nothing was returned."""

    status_code = Status.RESULT_NOT_FINITE


class IndexOutOfRangeError(KnotworkError, IndexError):
    """``KW_STATUS_INDEX_OUT_OF_RANGE``: an index outside the valid range (the message gives
    index and length): a corner vertex of a :class:`~knotwork.SubdivisionMesh` or a level of a
    :class:`~knotwork.RefinedMesh`; otherwise only reachable through the low-level
    ``knotwork._ffi.lib`` (e.g. ``kw_nurbs_curve_list_get``)."""

    status_code = Status.INDEX_OUT_OF_RANGE


class InvalidDimensionError(KnotworkError, ValueError):
    """``KW_STATUS_INVALID_DIMENSION``: control-point dimension outside 1..=4."""

    status_code = Status.INVALID_DIMENSION


class InvalidDegreeError(KnotworkError, ValueError):
    """``KW_STATUS_INVALID_DEGREE``: degree 0 or above 25."""

    status_code = Status.INVALID_DEGREE


class KnotCountMismatchError(KnotworkError, ValueError):
    """``KW_STATUS_KNOT_COUNT_MISMATCH``: knot count differs from control points + degree + 1."""

    status_code = Status.KNOT_COUNT_MISMATCH


class TooFewControlPointsError(KnotworkError, ValueError):
    """``KW_STATUS_TOO_FEW_CONTROL_POINTS``: fewer control points than degree + 1."""

    status_code = Status.TOO_FEW_CONTROL_POINTS


class KnotsDecreasingError(KnotworkError, ValueError):
    """``KW_STATUS_KNOTS_DECREASING``: knots not non-decreasing (the message names the index)."""

    status_code = Status.KNOTS_DECREASING


class KnotMultiplicityError(KnotworkError, ValueError):
    """``KW_STATUS_KNOT_MULTIPLICITY``: interior knot multiplicity above the degree, or end
    multiplicity above degree + 1."""

    status_code = Status.KNOT_MULTIPLICITY


class InvalidWeightError(KnotworkError, ValueError):
    """``KW_STATUS_INVALID_WEIGHT``: a weight is zero or negative."""

    status_code = Status.INVALID_WEIGHT


class EmptyDomainError(KnotworkError, ValueError):
    """``KW_STATUS_EMPTY_DOMAIN``: the parametric domain has zero length."""

    status_code = Status.EMPTY_DOMAIN


class InvalidToleranceError(KnotworkError, ValueError):
    """``KW_STATUS_INVALID_TOLERANCE``: a tolerance is zero, negative, infinite or NaN (e.g. the
    ``tol`` of :meth:`NurbsCurve.remove_knot <knotwork.NurbsCurve.remove_knot>`)."""

    status_code = Status.INVALID_TOLERANCE


class KnotNotFoundError(KnotworkError, ValueError, LookupError):
    """``KW_STATUS_KNOT_NOT_FOUND``: the value is not an interior knot of the curve (knot
    removal). Also a :class:`LookupError`."""

    status_code = Status.KNOT_NOT_FOUND


class MultiplicityExceededError(KnotworkError, ValueError):
    """``KW_STATUS_MULTIPLICITY_EXCEEDED``: a knot is to be removed more times than its
    multiplicity."""

    status_code = Status.MULTIPLICITY_EXCEEDED


class RepeatedParameterError(KnotworkError, ValueError):
    """``KW_STATUS_REPEATED_PARAMETER``: two parameters (or abscissae) that must be
    distinct are equal."""

    status_code = Status.REPEATED_PARAMETER


class CoincidentPointsError(KnotworkError, ValueError):
    """``KW_STATUS_COINCIDENT_POINTS``: two consecutive points coincide where the
    parameterization needs distinct points."""

    status_code = Status.COINCIDENT_POINTS


class TooManyLevelsError(KnotworkError, ValueError):
    """``KW_STATUS_TOO_MANY_LEVELS``: more subdivision or refinement levels than the
    documented limit."""

    status_code = Status.TOO_MANY_LEVELS


class NotConvergedError(KnotworkError, ArithmeticError):
    """``KW_STATUS_NOT_CONVERGED``: an iteration or a tolerance-driven search did
    not reach the requested accuracy. Also an :class:`ArithmeticError`."""

    status_code = Status.NOT_CONVERGED


class IllConditionedError(KnotworkError, ArithmeticError):
    """``KW_STATUS_ILL_CONDITIONED``: a linear system is singular or too
    ill-conditioned for a trustworthy result. Also an :class:`ArithmeticError`."""

    status_code = Status.ILL_CONDITIONED


class FaceVertexOutOfRangeError(KnotworkError, IndexError):
    """``KW_STATUS_FACE_VERTEX_OUT_OF_RANGE``: a face refers to a vertex index outside the mesh. Also a :class:`IndexError`."""

    status_code = Status.FACE_VERTEX_OUT_OF_RANGE


class FaceTooSmallError(KnotworkError, ValueError):
    """``KW_STATUS_FACE_TOO_SMALL``: a face has fewer than three vertices. Also a :class:`ValueError`."""

    status_code = Status.FACE_TOO_SMALL


class RepeatedFaceVertexError(KnotworkError, ValueError):
    """``KW_STATUS_REPEATED_FACE_VERTEX``: a vertex occurs twice in one face. Also a :class:`ValueError`."""

    status_code = Status.REPEATED_FACE_VERTEX


class CreaseNotAnEdgeError(KnotworkError, ValueError):
    """``KW_STATUS_CREASE_NOT_AN_EDGE``: a crease names two vertices that no edge joins. Also a :class:`ValueError`."""

    status_code = Status.CREASE_NOT_AN_EDGE


class InvalidSharpnessError(KnotworkError, ValueError):
    """``KW_STATUS_INVALID_SHARPNESS``: a crease or corner sharpness is negative or NaN. Also a :class:`ValueError`."""

    status_code = Status.INVALID_SHARPNESS


class HoleOutOfRangeError(KnotworkError, IndexError):
    """``KW_STATUS_HOLE_OUT_OF_RANGE``: a hole names a face outside the mesh. Also a :class:`IndexError`."""

    status_code = Status.HOLE_OUT_OF_RANGE


class NonTriangleFaceError(KnotworkError, ValueError):
    """``KW_STATUS_NON_TRIANGLE_FACE``: a triangle-only scheme (Loop, sqrt3, butterfly) was given another polygon. Also a :class:`ValueError`."""

    status_code = Status.NON_TRIANGLE_FACE


class FVarIndexOutOfRangeError(KnotworkError, IndexError):
    """``KW_STATUS_FVAR_INDEX_OUT_OF_RANGE``: a face-varying value index is outside its channel. Also a :class:`IndexError`."""

    status_code = Status.FVAR_INDEX_OUT_OF_RANGE


class ParseError(KnotworkError, ValueError):
    """``KW_STATUS_PARSE_ERROR``: a malformed record in a mesh file; the message gives file:line. Also a :class:`ValueError`."""

    status_code = Status.PARSE_ERROR


class IoError(KnotworkError, OSError):
    """``KW_STATUS_IO_ERROR``: a file could not be read or written. Also a :class:`OSError`."""

    status_code = Status.IO_ERROR


class UnsupportedError(KnotworkError, NotImplementedError):
    """``KW_STATUS_UNSUPPORTED``: not implemented for this input; the message says what is missing. Also a :class:`NotImplementedError`."""

    status_code = Status.UNSUPPORTED


class NoLimitSurfaceError(KnotworkError, ValueError):
    """``KW_STATUS_NO_LIMIT_SURFACE``: the face has no limit surface (a hole, a smooth boundary face under boundary interpolation none, a Loop face next to a non-triangle). Also a :class:`ValueError`."""

    status_code = Status.NO_LIMIT_SURFACE


class PanicError(KnotworkError, RuntimeError):
    """``KW_STATUS_PANIC``: a panic was caught at the C boundary. Always a knotwork bug."""

    status_code = Status.PANIC


_BY_STATUS: dict[int, type[KnotworkError]] = {
    cls.status_code: cls
    for cls in (
        NullPointerError,
        BufferTooSmallError,
        SizeOverflowError,
        AllocationFailedError,
        InvalidArgumentError,
        CountMismatchError,
        NonFiniteError,
        ParameterOutOfDomainError,
        ResultNotFiniteError,
        IndexOutOfRangeError,
        InvalidDimensionError,
        InvalidDegreeError,
        KnotCountMismatchError,
        TooFewControlPointsError,
        KnotsDecreasingError,
        KnotMultiplicityError,
        InvalidWeightError,
        EmptyDomainError,
        InvalidToleranceError,
        KnotNotFoundError,
        MultiplicityExceededError,
        RepeatedParameterError,
        CoincidentPointsError,
        TooManyLevelsError,
        NotConvergedError,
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
        PanicError,
    )
}


def error_class_for(status: int) -> type[KnotworkError]:
    """The exception class raised for a ``kw_status`` code (:class:`KnotworkError` itself for
    a code this package does not know)."""
    return _BY_STATUS.get(int(status), KnotworkError)


class LibraryLoadError(ImportError):
    """The knotwork shared library could not be found or loaded, or is not usable."""


class LibraryNotFoundError(LibraryLoadError):
    """No knotwork shared library was found in any of the searched places."""


class AbiMismatchError(LibraryLoadError):
    """The loaded library reports an ABI revision other than the one this package was written
    for."""
