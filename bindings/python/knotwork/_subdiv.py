"""Subdivision surfaces (over ``kw_subdiv_refiner``): a polygon mesh with creases, corners,
holes and face-varying channels, refined uniformly with Catmull–Clark, Loop or bilinear
subdivision in the manner of OpenSubdiv's ``Far::TopologyRefiner``::

    cube = knotwork.SubdivisionMesh([4] * 6, faces, points)       # points: (8, 3)
    refined = cube.refine(2)
    refined.points, refined.face_counts, refined.face_indices    # the last level
    refined.level(1).points                                       # any level
    refined.limit_points(), refined.limit_tangents()              # at the last level

A face-varying channel (``fvar=(value_indices, values)``: one value index per face corner
and the values, e.g. UVs) is refined with the mesh under ``fvar_interpolation`` (OpenSubdiv's
``FVarLinearInterpolation``): each level has ``fvar_values`` and per-corner ``fvar_indices``,
and :meth:`RefinedMesh.limit_fvar` gives their limits.
"""

from __future__ import annotations

import ctypes
import operator
from ctypes import POINTER, byref, c_bool, c_size_t, c_uint8, c_uint32

import numpy as np

from . import _ffi
from ._curve import _count, _float_array
from ._errors import CountMismatchError
from ._ffi import as_double_ptr, check, lib
from ._handle import Handle, _read_only

__all__ = ["SubdivisionMesh", "RefinedMesh", "RefinedLevel", "StencilTable"]

# Option strings -> the C constants (KW_SUBDIV_SCHEME_*, KW_VTX_BOUNDARY_*, KW_FVAR_LINEAR_*,
# KW_CREASING_*, KW_TRI_SUB_*); the tests compare these with the header.
SCHEMES = {"catmark": 0, "loop": 1, "bilinear": 2}
BOUNDARY = {"none": 0, "edge-only": 1, "edge-and-corner": 2}
FVAR_INTERPOLATION = {
    "none": 0,
    "corners-only": 1,
    "corners-plus1": 2,
    "corners-plus2": 3,
    "boundaries": 4,
    "all": 5,
}
CREASE_METHODS = {"uniform": 0, "chaikin": 1}
TRIANGLE_SUBDIVISION = {"catmark": 0, "smooth": 1}

_U32_LIMIT = 1 << 32


def _option(table: dict, value, what: str) -> int:
    if isinstance(value, str) and value in table:
        return table[value]
    valid = ", ".join(repr(k) for k in table)
    raise ValueError(f"{what} must be one of {valid}, got {value!r}")


def _indices(value, what: str) -> np.ndarray:
    """A 1-D array of non-negative integers below 2**32, as C-contiguous uint32 (a negative or
    too large index is not representable in the C ABI)."""
    a = np.asarray(value)
    if a.size == 0:
        return np.zeros(0, dtype=np.uint32)
    if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.integer):
        raise TypeError(f"{what} must hold integers, got dtype {a.dtype}")
    a = a.reshape(-1) if a.ndim != 1 else a
    if a.min() < 0:
        raise ValueError(f"{what} must be non-negative, got {a.min()}")
    if int(a.max()) >= _U32_LIMIT:
        raise OverflowError(f"{what} {a.max()} does not fit in 32 bits")
    return np.array(a, dtype=np.uint32)  # a copy: the caller's array is never frozen


def _index32(value, what: str) -> int:
    """A non-negative integer below 2^32 (ctypes would wrap a negative or larger one)."""
    n = _count(value, what)
    if n >= _U32_LIMIT:
        raise OverflowError(f"{what} {n} does not fit in 32 bits")
    return n


def _u32_ptr(a: np.ndarray):
    return a.ctypes.data_as(POINTER(c_uint32))


def _mismatch(what: str, found: int, expected: int) -> CountMismatchError:
    """The error the C ABI would give if it could see both counts (its wording)."""
    return CountMismatchError(f"{found} {what} given, {expected} required")


def _creases(creases):
    """``((k, 2) uint32 pairs, (k,) float64 sharpness)`` from a list of ``(v0, v1, s)`` or a
    pair of arrays."""
    if creases is None:
        return np.zeros((0, 2), dtype=np.uint32), np.zeros(0)
    if isinstance(creases, (tuple, list)) and len(creases) == 2:
        first = np.asarray(creases[0])
        if first.ndim == 2:
            if first.shape[1] != 2:
                raise ValueError(f"crease vertices must have shape (k, 2), got {first.shape}")
            pairs = _indices(first, "crease vertices").reshape(-1, 2)
            sharp = _float_array(creases[1], "crease sharpness").reshape(-1)
            if sharp.shape[0] != pairs.shape[0]:
                raise _mismatch("crease sharpness values", sharp.shape[0], pairs.shape[0])
            return pairs, np.array(sharp)
    rows = list(creases)
    for i, row in enumerate(rows):
        if len(row) != 3:
            raise ValueError(f"crease {i} must be (v0, v1, sharpness), got {row!r}")
    pairs = _indices([[r[0], r[1]] for r in rows], "crease vertices").reshape(-1, 2)
    sharp = _float_array([r[2] for r in rows], "crease sharpness").reshape(-1)
    return pairs, np.array(sharp)


def _corners(corners):
    if corners is None:
        return np.zeros(0, dtype=np.uint32), np.zeros(0)
    rows = list(corners)
    for i, row in enumerate(rows):
        if len(row) != 2:
            raise ValueError(f"corner {i} must be (vertex, sharpness), got {row!r}")
    vertices = _indices([r[0] for r in rows], "corner vertices")
    sharp = _float_array([r[1] for r in rows], "corner sharpness").reshape(-1)
    return vertices, np.array(sharp)


def _values(value, what: str) -> np.ndarray:
    """An ``(n, width)`` float64 array (a 1-D array is width 1)."""
    a = _float_array(value, what)
    if a.ndim == 1:
        a = a.reshape(-1, 1)
    elif a.ndim != 2:
        raise ValueError(f"{what} must have shape (n, width), got shape {a.shape}")
    return np.array(a, order="C")  # a copy: the caller's array is never frozen


def _dbuf(n: int) -> np.ndarray:
    """An output buffer of ``n`` doubles (never zero-sized: the C ABI wants a real pointer)."""
    return np.empty(max(n, 1))


class SubdivisionMesh:
    """A polygon mesh to subdivide: ``face_counts[f]`` vertices per face, listed face after
    face in ``face_indices`` (counter-clockwise, or clockwise with ``left_handed=True``), and
    ``points``, an ``(n, width)`` array of vertex data (any width; positions for the limit
    surface). Vertices that no face uses are kept.

    Tags: ``creases`` as a list of ``(v0, v1, sharpness)`` or a pair ``((k, 2) ints, (k,)
    floats)`` (sharpness >= 0, 10 and above infinitely sharp); ``corners`` a list of
    ``(vertex, sharpness)``; ``holes`` a list of face indices. ``fvar`` is a face-varying
    channel ``(value_indices, values)`` with one index into ``values`` per face corner, refined
    under ``fvar_interpolation`` (:attr:`RefinedMesh.fvar_values`, :attr:`RefinedMesh.fvar_indices`,
    :meth:`RefinedMesh.limit_fvar`).

    Options (OpenSubdiv's ``Sdc::Options``): ``scheme`` ``"catmark"``, ``"loop"`` (triangles
    only) or ``"bilinear"``; ``boundary`` ``"none"``, ``"edge-only"``, ``"edge-and-corner"``;
    ``fvar_interpolation`` ``"none"``, ``"corners-only"``, ``"corners-plus1"``,
    ``"corners-plus2"``, ``"boundaries"``, ``"all"``; ``crease_method`` ``"uniform"`` or
    ``"chaikin"``; ``triangle_subdivision`` ``"catmark"`` or ``"smooth"``.

    A face that visits a vertex again away from itself (``[a, b, a, c]``) is refused
    (:class:`~knotwork.RepeatedFaceVertexError`) unless ``allow_repeated_vertices=True``,
    which refines it as OpenSubdiv does (its doubled edges become non-manifold); a vertex
    repeated next to itself (a degenerate edge) is always accepted.

    The topology and the points are validated here: bad input raises the
    :class:`~knotwork.KnotworkError` subclass of the C status (e.g.
    :class:`~knotwork.FaceVertexOutOfRangeError`, :class:`~knotwork.CreaseNotAnEdgeError`,
    :class:`~knotwork.NonFiniteError`; a corner vertex out of range is an
    :class:`~knotwork.IndexOutOfRangeError`); counts the C ABI cannot see (``face_indices``
    against ``sum(face_counts)``, face-varying indices against the face corners) raise
    :class:`~knotwork.CountMismatchError`; an unknown option string a :class:`ValueError`.
    """

    def __init__(
        self,
        face_counts,
        face_indices,
        points,
        scheme="catmark",
        creases=None,
        corners=None,
        holes=None,
        fvar=None,
        boundary="edge-only",
        fvar_interpolation="all",
        crease_method="uniform",
        triangle_subdivision="catmark",
        left_handed=False,
        allow_repeated_vertices=False,
    ):
        self._options = _ffi.kw_subdiv_options(
            ctypes.sizeof(_ffi.kw_subdiv_options),
            _option(SCHEMES, scheme, "scheme"),
            _option(BOUNDARY, boundary, "boundary"),
            _option(FVAR_INTERPOLATION, fvar_interpolation, "fvar_interpolation"),
            _option(CREASE_METHODS, crease_method, "crease_method"),
            _option(TRIANGLE_SUBDIVISION, triangle_subdivision, "triangle_subdivision"),
        )
        self._option_names = (scheme, boundary, fvar_interpolation, crease_method, triangle_subdivision)
        self._face_counts = _read_only(_indices(face_counts, "face_counts"))
        self._face_indices = _read_only(_indices(face_indices, "face_indices"))
        total = int(self._face_counts.sum(dtype=np.uint64))
        if self._face_indices.shape[0] != total:
            raise _mismatch("face vertex indices", self._face_indices.shape[0], total)
        self._points = _read_only(_values(points, "points"))
        self._creases = tuple(_read_only(a) for a in _creases(creases))
        self._corners = tuple(_read_only(a) for a in _corners(corners))
        self._holes = _read_only(_indices([] if holes is None else holes, "holes"))
        self._fvar = None
        if fvar is not None:
            if not isinstance(fvar, (tuple, list)) or len(fvar) != 2:
                raise ValueError("fvar must be a (value_indices, values) pair")
            idx = _indices(fvar[0], "fvar value indices")
            if idx.shape[0] != total:
                raise _mismatch("face-varying value indices", idx.shape[0], total)
            self._fvar = (_read_only(idx), _read_only(_values(fvar[1], "fvar values")))
        self._left_handed = bool(left_handed)
        self._allow_repeated_vertices = bool(allow_repeated_vertices)
        self._surfaces = {}
        # Validate now: the topology (a refiner of no levels) and the points.
        RefinedMesh._new(self, 0)

    def _descriptor(self):
        """The C descriptor, with the objects that keep its arrays alive."""
        pairs, sharp = self._creases
        cv, cs = self._corners
        keep = [pairs, sharp, cv, cs]
        d = _ffi.kw_subdiv_topology_desc()
        check(lib.kw_subdiv_topology_desc_default(byref(d)))
        d.vertex_count = self._points.shape[0]
        d.face_count = self._face_counts.shape[0]
        d.face_counts = _u32_ptr(self._face_counts)
        d.face_vertices = _u32_ptr(self._face_indices)
        d.crease_count = pairs.shape[0]
        d.crease_vertices = _u32_ptr(pairs)
        d.crease_sharpness = as_double_ptr(sharp)
        d.corner_count = cv.shape[0]
        d.corner_vertices = _u32_ptr(cv)
        d.corner_sharpness = as_double_ptr(cs)
        d.hole_count = self._holes.shape[0]
        d.holes = _u32_ptr(self._holes)
        if self._fvar is not None:
            channel = _ffi.kw_subdiv_fvar_channel(self._fvar[1].shape[0], _u32_ptr(self._fvar[0]))
            keep.append(channel)
            d.fvar_channel_count = 1
            d.fvar_channels = POINTER(_ffi.kw_subdiv_fvar_channel)(channel)
        d.left_handed = int(self._left_handed)
        d.allow_repeated_vertices = int(self._allow_repeated_vertices)
        return d, keep

    def evaluate_limit(self, faces, u, v, derivatives=0, mode="compatible"):
        """The limit surface at ``(faces[i], u[i], v[i])`` of base faces: an
        ``(n, width)`` array of positions, or with ``derivatives=1`` the tuple
        ``(p, du, dv)``, with ``derivatives=2`` ``(p, du, dv, duu, duv, dvv)``.

        ``mode="compatible"`` (default) gives the numbers of OpenSubdiv's ``Bfr::Surface``
        with default options (Gregory end caps near irregular features); ``mode="exact"``
        the true limit surface (at an extraordinary vertex hit exactly its derivatives are
        NaN). Triangles (Loop) are the unit triangle ``u + v <= 1``. Corner ``j`` of a quad is ``(0,0), (1,0), (1,1), (0,1)`` for
        ``j = 0..3`` in its winding; an n-gon has n quad sub-faces on a grid of ``udim``
        columns (:meth:`parameterization`), sub-face ``k`` covering
        ``[k % udim, k % udim + 1/2] x [k // udim, k // udim + 1/2]``. Faces without a limit
        surface (holes) raise :class:`~knotwork.NoLimitSurfaceError`."""
        if derivatives not in (0, 1, 2):
            raise ValueError("derivatives must be 0, 1 or 2")
        f = _indices(np.atleast_1d(faces), "faces")
        uu = np.ascontiguousarray(np.atleast_1d(np.asarray(u, dtype=float)))
        vv = np.ascontiguousarray(np.atleast_1d(np.asarray(v, dtype=float)))
        if not (f.shape == uu.shape == vv.shape) or f.ndim != 1:
            raise ValueError("faces, u and v must be 1-D and of one length")
        surface = self._surface_for(mode)
        width = self._points.shape[1]
        parts = (1, 3, 6)[derivatives]
        n = f.shape[0]
        out = _dbuf(n * width * parts)
        check(
            lib.kw_subdiv_surface_evaluate(
                surface._handle,
                n,
                _u32_ptr(f if n else np.zeros(1, dtype=np.uint32)),
                as_double_ptr(uu if n else np.zeros(1)),
                as_double_ptr(vv if n else np.zeros(1)),
                derivatives,
                as_double_ptr(out),
                out.shape[0],
            )
        )
        values = out[: n * width * parts].reshape(n, parts, width)
        if derivatives == 0:
            return values[:, 0, :]
        return tuple(values[:, k, :] for k in range(parts))

    def _surface_for(self, mode) -> "_Surface":
        modes = {"compatible": 0, "exact": 1}
        if mode not in modes:
            raise ValueError(f"mode must be one of {sorted(modes)}, not {mode!r}")
        if mode not in self._surfaces:
            self._surfaces[mode] = _Surface._new(self, modes[mode])
        return self._surfaces[mode]

    def limit_mode_deviation(self, samples=4) -> np.ndarray:
        """How far the OpenSubdiv-compatible limit surface is from the exact one: per base
        face the largest distance between the two modes' positions over a grid of
        ``samples + 1`` parameters per side (per sub-face of an n-gon); NaN for faces
        without a limit surface."""
        desc, keep = self._descriptor()
        pts = self.points
        n = len(self._face_counts)
        out = _dbuf(max(n, 1))
        check(
            lib.kw_subdiv_limit_mode_deviation(
                byref(desc),
                byref(self._options),
                pts.shape[1],
                as_double_ptr(pts if pts.size else np.zeros(1)),
                pts.size,
                _count(samples, "samples"),
                as_double_ptr(out),
                out.shape[0],
            )
        )
        del keep
        return out[:n].copy()

    def has_limit(self, face) -> bool:
        """Whether base face ``face`` has a limit surface (it is not a hole, nor at a smooth
        boundary under ``boundary="none"``)."""
        out = c_bool()
        face = _index32(face, "face")
        check(lib.kw_subdiv_surface_has_limit(self._surface_for("compatible")._handle, face, byref(out)))
        return bool(out.value)

    def parameterization(self, face):
        """The ``(u, v)`` layout of base face ``face``: ``("quad", 0)``, ``("triangle", 0)`` or
        ``("quad_subfaces", udim)`` for an n-gon."""
        kind, udim = c_uint32(), c_uint32()
        face = _index32(face, "face")
        check(
            lib.kw_subdiv_surface_parameterization(
                self._surface_for("compatible")._handle, face, byref(kind), byref(udim)
            )
        )
        return (("quad", "triangle", "quad_subfaces")[kind.value], int(udim.value))

    def refine(self, levels) -> "RefinedMesh":
        """The mesh refined uniformly ``levels`` times (at most 10, else
        :class:`~knotwork.TooManyLevelsError`; a refined mesh too large to index raises
        :class:`~knotwork.SizeOverflowError` before anything is refined)."""
        return RefinedMesh._new(self, _count(levels, "levels"))

    @property
    def face_counts(self) -> np.ndarray:
        """The face sizes (read-only)."""
        return self._face_counts

    @property
    def face_indices(self) -> np.ndarray:
        """The faces' vertices, face after face (read-only)."""
        return self._face_indices

    @property
    def points(self) -> np.ndarray:
        """The vertex data, ``(n, width)`` (read-only)."""
        return self._points

    @property
    def vertex_count(self) -> int:
        """Number of vertices."""
        return self._points.shape[0]

    @property
    def scheme(self) -> str:
        """``"catmark"``, ``"loop"`` or ``"bilinear"``."""
        return self._option_names[0]

    @property
    def fvar(self):
        """The face-varying channel ``(value_indices, values)`` as given (read-only arrays), or
        ``None``. Not refined yet."""
        return self._fvar

    def __repr__(self) -> str:
        return (
            f"SubdivisionMesh(vertices={self.vertex_count}, faces={self._face_counts.shape[0]}, "
            f"width={self._points.shape[1]}, scheme={self.scheme!r})"
        )


class StencilTable(Handle):
    """Refined (or limit) points as weighted sums of the base control vertices
    (``kw_subdiv_stencil_table``, like ``Far::StencilTable``): row ``i`` has the base vertex
    indices ``indices[offsets[i]:offsets[i+1]]`` and their ``weights``. :meth:`apply` moves
    new control points through the table without refining again."""

    _FREE = "kw_subdiv_stencil_table_free"
    _KIND = "stencil table"

    @classmethod
    def _adopted(cls, handle) -> "StencilTable":
        self = cls.__new__(cls)
        self._adopt(handle)
        cv, n, entries = c_size_t(), c_size_t(), c_size_t()
        check(lib.kw_subdiv_stencil_table_sizes(self._handle, byref(cv), byref(n), byref(entries)))
        self.control_vertex_count, self.stencil_count = cv.value, n.value
        offsets = np.empty(n.value + 1, dtype=np.uint32)
        indices = np.empty(max(entries.value, 1), dtype=np.uint32)
        weights = np.empty(max(entries.value, 1))
        check(
            lib.kw_subdiv_stencil_table_arrays(
                self._handle,
                _u32_ptr(offsets),
                offsets.shape[0],
                _u32_ptr(indices),
                indices.shape[0],
                as_double_ptr(weights),
                weights.shape[0],
            )
        )
        self.offsets = _read_only(offsets.astype(np.intp))
        self.indices = _read_only(indices[: entries.value].astype(np.intp))
        self.weights = _read_only(weights[: entries.value])
        return self

    def apply(self, points) -> np.ndarray:
        """The table applied to base control data ``points`` (``(control_vertex_count, width)``)."""
        pts = _values(points, "points")
        out = _dbuf(self.stencil_count * pts.shape[1])
        check(
            lib.kw_subdiv_stencil_table_apply(
                self._handle, pts.shape[1], as_double_ptr(pts if pts.size else np.zeros(1)), pts.size, as_double_ptr(out), out.shape[0]
            )
        )
        return out[: self.stencil_count * pts.shape[1]].reshape(self.stencil_count, pts.shape[1])

    def __repr__(self) -> str:
        return f"StencilTable({self.stencil_count} stencils over {self.control_vertex_count} vertices, {self.weights.shape[0]} weights)"


class _Surface(Handle):
    """Owner of a ``kw_subdiv_surface`` (a mesh's limit surface in one evaluation mode)."""

    _FREE = "kw_subdiv_surface_free"
    _KIND = "subdivision surface"

    @classmethod
    def _new(cls, mesh: "SubdivisionMesh", mode: int) -> "_Surface":
        desc, keep = mesh._descriptor()
        pts = mesh.points
        out = _ffi.SurfacePtr()
        check(
            lib.kw_subdiv_surface_new(
                byref(desc), byref(mesh._options), mode, pts.shape[1], as_double_ptr(pts if pts.size else np.zeros(1)), pts.size, byref(out)
            )
        )
        del keep
        self = cls.__new__(cls)
        self._adopt(out)
        return self


class RefinedLevel:
    """One level of a :class:`RefinedMesh`. As OpenSubdiv's output, ``face_counts`` and
    ``face_indices`` leave the hole faces out; ``all_face_counts`` / ``all_face_indices``
    include them and ``holes`` marks them (one bool per face of those). ``points`` is the
    mesh's vertex data interpolated to this level, ``(vertex_count, width)``. All arrays are
    read-only."""

    __slots__ = (
        "index",
        "vertex_count",
        "edge_count",
        "points",
        "all_face_counts",
        "all_face_indices",
        "holes",
        "face_counts",
        "face_indices",
        "fvar_values",
        "all_fvar_indices",
        "fvar_indices",
    )

    def __init__(self, refined: "RefinedMesh", level: int):
        handle = refined._handle
        info = _ffi.kw_subdiv_level_info()
        check(lib.kw_subdiv_refiner_level_info(handle, level, byref(info)))
        counts = np.empty(max(info.face_count, 1), dtype=np.uint32)
        verts = np.empty(max(info.face_vertex_count, 1), dtype=np.uint32)
        check(
            lib.kw_subdiv_refiner_level_faces(
                handle, level, _u32_ptr(counts), counts.shape[0], _u32_ptr(verts), verts.shape[0]
            )
        )
        holes = np.empty(max(info.face_count, 1), dtype=np.uint8)
        check(lib.kw_subdiv_refiner_level_holes(handle, level, holes.ctypes.data_as(POINTER(c_uint8)), holes.shape[0]))
        counts = counts[: info.face_count].astype(np.intp)
        verts = verts[: info.face_vertex_count].astype(np.intp)
        is_hole = holes[: info.face_count].astype(bool)
        keep = np.repeat(~is_hole, counts)
        self.index = level
        self.vertex_count = int(info.vertex_count)
        self.edge_count = int(info.edge_count)
        self.points = _read_only(refined._interpolate(level, self.vertex_count))
        self.all_face_counts = _read_only(counts)
        self.all_face_indices = _read_only(verts)
        self.holes = _read_only(is_hole)
        self.face_counts = _read_only(counts[~is_hole])
        self.face_indices = _read_only(verts[keep])
        self.fvar_values = self.all_fvar_indices = self.fvar_indices = None
        if refined._mesh.fvar is not None:
            n = c_size_t()
            check(lib.kw_subdiv_refiner_fvar_value_count(handle, 0, level, byref(n)))
            idx = np.empty(max(info.face_vertex_count, 1), dtype=np.uint32)
            check(lib.kw_subdiv_refiner_fvar_indices(handle, 0, level, _u32_ptr(idx), idx.shape[0]))
            idx = idx[: info.face_vertex_count].astype(np.intp)
            self.fvar_values = _read_only(refined._interpolate_fvar(level, n.value))
            self.all_fvar_indices = _read_only(idx)
            self.fvar_indices = _read_only(idx[keep])

    def __repr__(self) -> str:
        return (
            f"RefinedLevel({self.index}, vertices={self.vertex_count}, edges={self.edge_count}, "
            f"faces={self.face_counts.shape[0]}, holes={int(self.holes.sum())})"
        )


class RefinedMesh(Handle):
    """A :class:`SubdivisionMesh` refined uniformly (``kw_subdiv_refiner``; made by
    :meth:`SubdivisionMesh.refine`). Levels ``0..levels`` are available through
    :meth:`level`; ``points``, ``face_counts`` and ``face_indices`` are those of the last
    level, where :meth:`limit_points` and :meth:`limit_tangents` evaluate the limit surface.
    Immutable; its methods may be called from several threads at once."""

    _FREE = "kw_subdiv_refiner_free"
    _KIND = "subdivision refiner"

    @classmethod
    def _new(cls, mesh: SubdivisionMesh, levels: int) -> "RefinedMesh":
        desc, keep = mesh._descriptor()
        out = _ffi.RefinerPtr()
        check(lib.kw_subdiv_refiner_new(byref(desc), byref(mesh._options), levels, byref(out)))
        del keep
        self = cls.__new__(cls)
        try:
            self._adopt(out)
        except BaseException:
            if not hasattr(self, "_finalizer"):
                lib.kw_subdiv_refiner_free(out)
            raise
        self._mesh = mesh
        self._levels = {}
        n = c_size_t()
        check(lib.kw_subdiv_refiner_levels(self._handle, byref(n)))
        self._max_level = n.value
        # The points are checked (finite) by interpolating them to level 0.
        self._interpolate(0, mesh.vertex_count)
        return self

    def _interpolate(self, level: int, vertex_count: int) -> np.ndarray:
        base = self._mesh.points
        width = base.shape[1]
        src = base if base.size else np.zeros(1)
        out = _dbuf(vertex_count * width)
        check(
            lib.kw_subdiv_refiner_interpolate(
                self._handle, level, width, as_double_ptr(src), base.size, as_double_ptr(out), out.shape[0]
            )
        )
        return out[: vertex_count * width].reshape(vertex_count, width)

    def _interpolate_fvar(self, level: int, value_count: int) -> np.ndarray:
        base = self._mesh.fvar[1]
        width = base.shape[1]
        src = base if base.size else np.zeros(1)
        out = _dbuf(value_count * width)
        check(
            lib.kw_subdiv_refiner_interpolate_fvar(
                self._handle, 0, level, width, as_double_ptr(src), base.size, as_double_ptr(out), out.shape[0]
            )
        )
        return out[: value_count * width].reshape(value_count, width)

    @property
    def mesh(self) -> SubdivisionMesh:
        """The mesh that was refined."""
        return self._mesh

    @property
    def levels(self) -> int:
        """The number of refinement steps N (levels 0..N exist)."""
        return self._max_level

    def level(self, level) -> RefinedLevel:
        """Level ``level`` (0 is the base mesh; negative counts from the last, as for
        sequences). Out of range raises :class:`~knotwork.IndexOutOfRangeError`."""
        try:
            given = level = operator.index(level)
        except TypeError:
            raise TypeError(f"level must be an integer, got {type(level).__name__}") from None
        if level < 0:
            level += self._max_level + 1
            if level < 0:
                raise IndexError(f"level {given} out of range ({self._max_level + 1} levels)")
        found = self._levels.get(level)
        if found is None:
            found = self._levels[level] = RefinedLevel(self, level)
        return found

    @property
    def points(self) -> np.ndarray:
        """The vertex data of the last level."""
        return self.level(self._max_level).points

    @property
    def face_counts(self) -> np.ndarray:
        """The face sizes of the last level, holes left out."""
        return self.level(self._max_level).face_counts

    @property
    def face_indices(self) -> np.ndarray:
        """The face vertices of the last level, holes left out."""
        return self.level(self._max_level).face_indices

    def _limit(self, tangents: bool):
        last = self.level(self._max_level)
        values = last.points
        n = values.size
        src = values if n else np.zeros(1)
        pos = _dbuf(n)
        t1 = _dbuf(n) if tangents else None
        t2 = _dbuf(n) if tangents else None
        check(
            lib.kw_subdiv_refiner_limit(
                self._handle,
                values.shape[1],
                as_double_ptr(src),
                n,
                as_double_ptr(pos),
                as_double_ptr(t1) if tangents else None,
                as_double_ptr(t2) if tangents else None,
                pos.shape[0],
            )
        )
        shape = values.shape
        if tangents:
            return pos[:n].reshape(shape), t1[:n].reshape(shape), t2[:n].reshape(shape)
        return pos[:n].reshape(shape)

    def evaluate_limit(self, faces, u, v, derivatives=0, mode="compatible"):
        """The limit surface at ``(faces[i], u[i], v[i])`` of the base mesh's faces (the
        limit surface does not depend on the refinement); see
        :meth:`SubdivisionMesh.evaluate_limit`."""
        return self._mesh.evaluate_limit(faces, u, v, derivatives, mode)

    def stencils(self, level=None, limit=False):
        """The stencil table of ``level`` (default: the last) over the base vertices; with
        ``limit=True`` the three tables ``(positions, tangent1, tangent2)`` of the last level's
        limit (``level`` must then be the last level or None)."""
        last = self._max_level
        level = last if level is None else _count(level, "level")
        if limit:
            if level != last:
                raise ValueError(f"limit stencils exist for the last level ({last}) only")
            tables = []
            for component in range(3):
                out = POINTER(_ffi.kw_subdiv_stencil_table)()
                check(lib.kw_subdiv_limit_stencil_table_new(self._handle, component, byref(out)))
                tables.append(StencilTable._adopted(out))
            return tuple(tables)
        out = POINTER(_ffi.kw_subdiv_stencil_table)()
        check(lib.kw_subdiv_stencil_table_new(self._handle, level, byref(out)))
        return StencilTable._adopted(out)

    @property
    def fvar_values(self):
        """The face-varying values of the last level, ``(value_count, width)`` (None without a
        channel)."""
        return self.level(self._max_level).fvar_values

    @property
    def fvar_indices(self):
        """The face-varying value index of every corner of the last level's faces (holes left
        out, parallel to ``face_indices``; None without a channel)."""
        return self.level(self._max_level).fvar_indices

    def limit_fvar(self) -> np.ndarray:
        """The limits of the last level's face-varying values
        (``Far::PrimvarRefiner::LimitFaceVarying``). Raises ``ValueError`` without a channel."""
        values = self.fvar_values
        if values is None:
            raise ValueError("the mesh has no face-varying channel")
        n = values.size
        src = values if n else np.zeros(1)
        out = _dbuf(n)
        check(
            lib.kw_subdiv_refiner_limit_fvar(
                self._handle, 0, values.shape[1], as_double_ptr(src), n, as_double_ptr(out), out.shape[0]
            )
        )
        return out[:n].reshape(values.shape)

    def limit_points(self) -> np.ndarray:
        """The limit positions of the last level's vertices, ``(n, width)``
        (``Far::PrimvarRefiner::Limit``)."""
        return self._limit(False)

    def limit_tangents(self):
        """The two limit tangents ``(t1, t2)`` at the last level's vertices, each
        ``(n, width)`` (OpenSubdiv's ``dPdu``/``dPdv`` of ``PrimvarRefiner::Limit``; not
        normalized)."""
        _, t1, t2 = self._limit(True)
        return t1, t2

    def __repr__(self) -> str:
        return f"RefinedMesh(levels={self._max_level}, scheme={self._mesh.scheme!r})"
