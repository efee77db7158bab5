"""Low-level ctypes binding of the knotwork C ABI (``include/knotwork.h``).

``lib`` is the loaded :class:`ctypes.CDLL` with ``argtypes``/``restype`` declared for every
function of the header; :func:`check` turns a ``kw_status`` into the matching exception. The
public API (:mod:`knotwork`) is built on these; use them directly only for what the public API
does not expose.

Library discovery (the first candidate that exists is used; see :func:`candidates`):

1. ``KNOTWORK_LIBRARY`` -- a path to the shared library (relative paths are taken from the
   current directory). If set and non-empty, it is the only candidate: a failure to load it
   is an error, never a fallback.
2. A ``libknotwork.so*`` bundled inside the package directory.
3. The path recorded at install time (``_libpath.py``, written by ``setup.py`` when the package
   was built from the repository with a built library in place).
4. The repository's own build output, relative to the package
   (``bindings/python/knotwork/../../../``): ``$CARGO_TARGET_DIR/{release,debug}`` if that
   variable is set, then ``target/release``, then ``target/debug``.
5. The system loader: ``ctypes.util.find_library("knotwork")``, then ``libknotwork.so.0``
   (the SONAME; honours ``LD_LIBRARY_PATH`` and the ldconfig cache).

Once loaded, ``kw_abi_version()`` must equal :data:`ABI_VERSION`, else
:class:`~knotwork.AbiMismatchError` is raised.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import glob
import os
import re
import sys
from ctypes import POINTER, c_bool, c_char, c_char_p, c_double, c_int, c_int32, c_size_t, c_uint8, c_uint32

from ._errors import AbiMismatchError, LibraryLoadError, LibraryNotFoundError, error_class_for

#: ABI revision this package was written for (``KW_ABI_VERSION`` in ``knotwork.h``).
ABI_VERSION = 1
#: Major version of the library this package binds (``KW_VERSION_MAJOR``; the SONAME suffix).
VERSION_MAJOR = 0

ENV_LIBRARY = "KNOTWORK_LIBRARY"

_PKG_DIR = os.path.dirname(os.path.abspath(__file__))

if sys.platform == "darwin":
    _LIB_FILE = "libknotwork.dylib"
    _BUNDLED_GLOBS = ("libknotwork.dylib", "libknotwork.*.dylib")
elif sys.platform == "win32":
    _LIB_FILE = "knotwork.dll"
    _BUNDLED_GLOBS = ("knotwork.dll",)
else:
    _LIB_FILE = "libknotwork.so"
    _BUNDLED_GLOBS = ("libknotwork.so", "libknotwork.so.*")
_SONAME = f"libknotwork.so.{VERSION_MAJOR}"


# --- opaque handle types --------------------------------------------------------------------


class kw_nurbs_curve(ctypes.Structure):
    """Opaque ``struct kw_nurbs_curve``; only pointers to it are used."""

    _fields_: list = []


class kw_bezier_curve(ctypes.Structure):
    """Opaque ``struct kw_bezier_curve``; only pointers to it are used."""

    _fields_: list = []


class kw_nurbs_curve_list(ctypes.Structure):
    """Opaque ``struct kw_nurbs_curve_list`` (e.g. the Bezier segments of a curve); only
    pointers to it are used. Read with ``kw_nurbs_curve_list_len`` / ``_get``, release with
    ``kw_nurbs_curve_list_free``."""

    _fields_: list = []


class kw_vec3(ctypes.Structure):
    """``struct kw_vec3``: a 3D vector passed by value (three doubles)."""

    _fields_ = [("x", c_double), ("y", c_double), ("z", c_double)]

    def __repr__(self) -> str:
        return f"kw_vec3({self.x!r}, {self.y!r}, {self.z!r})"


class kw_neville(ctypes.Structure):
    """Opaque ``struct kw_neville`` (an incremental Neville tableau); only pointers to it are
    used. Create with ``kw_neville_new``, release with ``kw_neville_free``."""

    _fields_: list = []


class kw_mask_analysis(ctypes.Structure):
    """``struct kw_mask_analysis``: the scalar results of ``kw_subdivision_mask_analyze``."""

    _fields_ = [
        ("neighbourhood_size", c_size_t),
        ("smoothness", c_int32),
        ("necessary_smoothness", c_int32),
        ("converges", c_bool),
        ("affine_invariant", c_bool),
        ("primal", c_bool),
        ("has_limit_mask", c_bool),
        ("has_tangent_mask", c_bool),
    ]


class kw_subdiv_surface(ctypes.Structure):
    """Opaque ``struct kw_subdiv_surface`` (a mesh's exact limit surface); only pointers to it
    are used."""

    _fields_: list = []


class kw_subdiv_refiner(ctypes.Structure):
    """Opaque ``struct kw_subdiv_refiner`` (a mesh refined uniformly to a fixed number of
    levels); only pointers to it are used. Create with ``kw_subdiv_refiner_new``, release with
    ``kw_subdiv_refiner_free``."""

    _fields_: list = []


class kw_subdiv_options(ctypes.Structure):
    """``struct kw_subdiv_options``: scheme and options (``KW_SUBDIV_SCHEME_*``,
    ``KW_VTX_BOUNDARY_*``, ``KW_FVAR_LINEAR_*``, ``KW_CREASING_*``, ``KW_TRI_SUB_*``)."""

    _fields_ = [
        ("struct_size", c_size_t),
        ("scheme", c_uint32),
        ("vtx_boundary", c_uint32),
        ("fvar_linear", c_uint32),
        ("creasing", c_uint32),
        ("triangle_subdivision", c_uint32),
    ]


class kw_subdiv_fvar_channel(ctypes.Structure):
    """``struct kw_subdiv_fvar_channel``: one value index per face corner."""

    _fields_ = [("value_count", c_size_t), ("value_indices", POINTER(c_uint32))]


class kw_subdiv_topology_desc(ctypes.Structure):
    """``struct kw_subdiv_topology_desc``: faces, creases, corners, holes and face-varying
    channels of a mesh (arrays whose count is 0 may be NULL)."""

    _fields_ = [
        ("struct_size", c_size_t),
        ("vertex_count", c_size_t),
        ("face_count", c_size_t),
        ("face_counts", POINTER(c_uint32)),
        ("face_vertices", POINTER(c_uint32)),
        ("crease_count", c_size_t),
        ("crease_vertices", POINTER(c_uint32)),
        ("crease_sharpness", POINTER(c_double)),
        ("corner_count", c_size_t),
        ("corner_vertices", POINTER(c_uint32)),
        ("corner_sharpness", POINTER(c_double)),
        ("hole_count", c_size_t),
        ("holes", POINTER(c_uint32)),
        ("fvar_channel_count", c_size_t),
        ("fvar_channels", POINTER(kw_subdiv_fvar_channel)),
        ("left_handed", c_uint8),
        ("allow_repeated_vertices", c_uint8),
    ]


class kw_subdiv_level_info(ctypes.Structure):
    """``struct kw_subdiv_level_info``: the counts of one refinement level (faces with holes)."""

    _fields_ = [
        ("vertex_count", c_size_t),
        ("face_count", c_size_t),
        ("face_vertex_count", c_size_t),
        ("edge_count", c_size_t),
        ("hole_count", c_size_t),
    ]


class kw_subdiv_mesh(ctypes.Structure):
    """Opaque ``struct kw_subdiv_mesh`` (the result of ``kw_subdiv_scheme_refine``); only
    pointers to it are used. Release with ``kw_subdiv_mesh_free``."""

    _fields_: list = []


class kw_subdiv_mesh_counts(ctypes.Structure):
    """``struct kw_subdiv_mesh_counts``: the counts of a ``kw_subdiv_mesh``."""

    _fields_ = [
        ("vertex_count", c_size_t),
        ("face_count", c_size_t),
        ("face_vertex_count", c_size_t),
        ("width", c_size_t),
    ]


CurvePtr = POINTER(kw_nurbs_curve)
NevillePtr = POINTER(kw_neville)
CurveListPtr = POINTER(kw_nurbs_curve_list)
BezierPtr = POINTER(kw_bezier_curve)
DoublePtr = POINTER(c_double)
SizePtr = POINTER(c_size_t)
U32Ptr = POINTER(c_uint32)
RefinerPtr = POINTER(kw_subdiv_refiner)
SurfacePtr = POINTER(kw_subdiv_surface)
MeshPtr = POINTER(kw_subdiv_mesh)
kw_status = c_int  # a C enum is int-sized

#: Every function of knotwork.h: name -> (restype, argtypes). Kept in header order; the tests
#: compare this table with the header.
SIGNATURES: dict[str, tuple[object, list]] = {
    "kw_bezier_curve_new": (
        kw_status,
        [c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t, POINTER(BezierPtr)],
    ),
    "kw_bezier_curve_free": (None, [BezierPtr]),
    "kw_bezier_curve_clone": (kw_status, [BezierPtr, POINTER(BezierPtr)]),
    "kw_bezier_curve_degree": (kw_status, [BezierPtr, SizePtr]),
    "kw_bezier_curve_dimension": (kw_status, [BezierPtr, SizePtr]),
    "kw_bezier_curve_is_rational": (kw_status, [BezierPtr, POINTER(c_bool)]),
    "kw_bezier_curve_control_points": (kw_status, [BezierPtr, DoublePtr, c_size_t, SizePtr]),
    "kw_bezier_curve_weights": (kw_status, [BezierPtr, DoublePtr, c_size_t, SizePtr]),
    "kw_bezier_curve_evaluate": (kw_status, [BezierPtr, c_double, DoublePtr, c_size_t]),
    "kw_bezier_curve_evaluate_many": (kw_status, [BezierPtr, DoublePtr, c_size_t, DoublePtr, c_size_t]),
    "kw_bezier_curve_derivatives": (kw_status, [BezierPtr, c_double, c_size_t, DoublePtr, c_size_t]),
    "kw_bezier_curve_blossom": (kw_status, [BezierPtr, DoublePtr, c_size_t, DoublePtr, c_size_t]),
    "kw_bezier_curve_split": (kw_status, [BezierPtr, c_double, POINTER(BezierPtr), POINTER(BezierPtr)]),
    "kw_bezier_curve_segment": (kw_status, [BezierPtr, c_double, c_double, POINTER(BezierPtr)]),
    "kw_bezier_curve_elevate": (kw_status, [BezierPtr, c_size_t, POINTER(BezierPtr)]),
    "kw_bezier_curve_reduce": (kw_status, [BezierPtr, c_size_t, POINTER(BezierPtr), DoublePtr]),
    "kw_bezier_curve_to_nurbs": (kw_status, [BezierPtr, POINTER(CurvePtr)]),
    "kw_nurbs_curve_to_bezier_curve": (kw_status, [CurvePtr, POINTER(BezierPtr)]),
    "kw_bezier_to_power": (kw_status, [DoublePtr, c_size_t, c_size_t, DoublePtr, c_size_t]),
    "kw_power_to_bezier": (kw_status, [DoublePtr, c_size_t, c_size_t, DoublePtr, c_size_t]),
    "kw_hermite_to_bezier": (kw_status, [DoublePtr, c_size_t, c_size_t, DoublePtr, c_size_t]),
    "kw_bezier_to_hermite": (kw_status, [DoublePtr, c_size_t, c_size_t, DoublePtr, c_size_t]),
    "kw_bezier_power_matrix": (kw_status, [c_size_t, DoublePtr, c_size_t]),
    "kw_power_bezier_matrix": (kw_status, [c_size_t, DoublePtr, c_size_t]),
    "kw_hermite_bezier_matrix": (kw_status, [DoublePtr, c_size_t]),
    "kw_bezier_hermite_matrix": (kw_status, [DoublePtr, c_size_t]),
    "kw_nurbs_curve_new": (
        kw_status,
        [c_size_t, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t, POINTER(CurvePtr)],
    ),
    "kw_nurbs_curve_free": (None, [CurvePtr]),
    "kw_nurbs_curve_clone": (kw_status, [CurvePtr, POINTER(CurvePtr)]),
    "kw_nurbs_curve_evaluate": (kw_status, [CurvePtr, c_double, DoublePtr, c_size_t]),
    "kw_nurbs_curve_evaluate_many": (kw_status, [CurvePtr, DoublePtr, c_size_t, DoublePtr, c_size_t]),
    "kw_nurbs_curve_derivatives": (kw_status, [CurvePtr, c_double, c_size_t, DoublePtr, c_size_t]),
    "kw_nurbs_curve_degree": (kw_status, [CurvePtr, SizePtr]),
    "kw_nurbs_curve_dimension": (kw_status, [CurvePtr, SizePtr]),
    "kw_nurbs_curve_control_point_count": (kw_status, [CurvePtr, SizePtr]),
    "kw_nurbs_curve_is_rational": (kw_status, [CurvePtr, POINTER(c_bool)]),
    "kw_nurbs_curve_domain": (kw_status, [CurvePtr, DoublePtr, DoublePtr]),
    "kw_nurbs_curve_knots": (kw_status, [CurvePtr, DoublePtr, c_size_t, SizePtr]),
    "kw_nurbs_curve_control_points": (kw_status, [CurvePtr, DoublePtr, c_size_t, SizePtr]),
    "kw_nurbs_curve_weights": (kw_status, [CurvePtr, DoublePtr, c_size_t, SizePtr]),
    "kw_nurbs_curve_insert_knot": (kw_status, [CurvePtr, c_double, c_size_t, POINTER(CurvePtr)]),
    "kw_nurbs_curve_refine": (kw_status, [CurvePtr, DoublePtr, c_size_t, POINTER(CurvePtr)]),
    "kw_nurbs_curve_refine_oslo": (kw_status, [CurvePtr, DoublePtr, c_size_t, POINTER(CurvePtr)]),
    "kw_nurbs_curve_remove_knot": (
        kw_status,
        [CurvePtr, c_double, c_size_t, c_double, POINTER(CurvePtr), SizePtr, DoublePtr],
    ),
    "kw_nurbs_curve_elevate_degree": (kw_status, [CurvePtr, c_size_t, POINTER(CurvePtr)]),
    "kw_nurbs_curve_split": (kw_status, [CurvePtr, c_double, POINTER(CurvePtr), POINTER(CurvePtr)]),
    "kw_nurbs_curve_segment": (kw_status, [CurvePtr, c_double, c_double, POINTER(CurvePtr)]),
    "kw_nurbs_curve_clamp": (kw_status, [CurvePtr, POINTER(CurvePtr)]),
    "kw_nurbs_curve_unclamp": (kw_status, [CurvePtr, POINTER(CurvePtr)]),
    "kw_nurbs_curve_reverse": (kw_status, [CurvePtr, POINTER(CurvePtr)]),
    "kw_nurbs_curve_reparameterize": (kw_status, [CurvePtr, c_double, c_double, POINTER(CurvePtr)]),
    "kw_nurbs_curve_to_bezier": (kw_status, [CurvePtr, POINTER(CurveListPtr)]),
    "kw_nurbs_curve_list_len": (kw_status, [CurveListPtr, SizePtr]),
    "kw_nurbs_curve_list_get": (kw_status, [CurveListPtr, c_size_t, POINTER(CurvePtr)]),
    "kw_nurbs_curve_list_free": (None, [CurveListPtr]),
    "kw_nurbs_curve_circle": (kw_status, [kw_vec3, kw_vec3, c_double, POINTER(CurvePtr)]),
    "kw_nurbs_curve_ellipse_arc": (
        kw_status,
        [kw_vec3, kw_vec3, kw_vec3, c_double, c_double, c_double, c_double, POINTER(CurvePtr)],
    ),
    "kw_nurbs_curve_conic_arc": (
        kw_status,
        [kw_vec3, kw_vec3, kw_vec3, kw_vec3, kw_vec3, POINTER(CurvePtr)],
    ),
    "kw_subdiv_options_default": (kw_status, [POINTER(kw_subdiv_options)]),
    "kw_subdiv_refiner_new": (
        kw_status,
        [POINTER(kw_subdiv_topology_desc), POINTER(kw_subdiv_options), c_size_t, POINTER(RefinerPtr)],
    ),
    "kw_subdiv_refiner_free": (None, [RefinerPtr]),
    "kw_subdiv_surface_new": (
        kw_status,
        [
            POINTER(kw_subdiv_topology_desc),
            POINTER(kw_subdiv_options),
            c_uint32,
            c_size_t,
            DoublePtr,
            c_size_t,
            POINTER(SurfacePtr),
        ],
    ),
    "kw_subdiv_surface_free": (None, [SurfacePtr]),
    "kw_subdiv_limit_mode_deviation": (
        kw_status,
        [
            POINTER(kw_subdiv_topology_desc),
            POINTER(kw_subdiv_options),
            c_size_t,
            DoublePtr,
            c_size_t,
            c_size_t,
            DoublePtr,
            c_size_t,
        ],
    ),
    "kw_subdiv_surface_has_limit": (kw_status, [SurfacePtr, c_uint32, POINTER(c_bool)]),
    "kw_subdiv_surface_parameterization": (kw_status, [SurfacePtr, c_uint32, POINTER(c_uint32), POINTER(c_uint32)]),
    "kw_subdiv_surface_evaluate": (
        kw_status,
        [SurfacePtr, c_size_t, U32Ptr, DoublePtr, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_subdiv_refiner_levels": (kw_status, [RefinerPtr, SizePtr]),
    "kw_subdiv_refiner_level_info": (kw_status, [RefinerPtr, c_size_t, POINTER(kw_subdiv_level_info)]),
    "kw_subdiv_refiner_level_faces": (kw_status, [RefinerPtr, c_size_t, U32Ptr, c_size_t, U32Ptr, c_size_t]),
    "kw_subdiv_refiner_level_holes": (kw_status, [RefinerPtr, c_size_t, POINTER(c_uint8), c_size_t]),
    "kw_subdiv_refiner_interpolate": (
        kw_status,
        [RefinerPtr, c_size_t, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_subdiv_refiner_limit": (
        kw_status,
        [RefinerPtr, c_size_t, DoublePtr, c_size_t, DoublePtr, DoublePtr, DoublePtr, c_size_t],
    ),
    "kw_subdiv_topology_desc_default": (kw_status, [POINTER(kw_subdiv_topology_desc)]),
    "kw_subdiv_refiner_fvar_value_count": (kw_status, [RefinerPtr, c_size_t, c_size_t, SizePtr]),
    "kw_subdiv_refiner_fvar_indices": (kw_status, [RefinerPtr, c_size_t, c_size_t, U32Ptr, c_size_t]),
    "kw_subdiv_refiner_interpolate_fvar": (
        kw_status,
        [RefinerPtr, c_size_t, c_size_t, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_subdiv_refiner_limit_fvar": (
        kw_status,
        [RefinerPtr, c_size_t, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_subdiv_refiner_interpolate_varying": (
        kw_status,
        [RefinerPtr, c_size_t, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_subdiv_refiner_interpolate_face_uniform": (
        kw_status,
        [RefinerPtr, c_size_t, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_subdiv_scheme_refine": (
        kw_status,
        [POINTER(kw_subdiv_topology_desc), c_uint32, c_size_t, c_size_t, DoublePtr, c_size_t, POINTER(MeshPtr)],
    ),
    "kw_subdiv_mesh_free": (None, [MeshPtr]),
    "kw_subdiv_mesh_info": (kw_status, [MeshPtr, POINTER(kw_subdiv_mesh_counts)]),
    "kw_subdiv_mesh_faces": (kw_status, [MeshPtr, U32Ptr, c_size_t, U32Ptr, c_size_t]),
    "kw_subdiv_mesh_points": (kw_status, [MeshPtr, DoublePtr, c_size_t]),
    "kw_subdivide_chaikin": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_bool, DoublePtr, c_size_t, SizePtr],
    ),
    "kw_subdivide_lane_riesenfeld": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_size_t, c_bool, DoublePtr, c_size_t, SizePtr],
    ),
    "kw_subdivide_four_point": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_double, c_bool, DoublePtr, c_size_t, SizePtr],
    ),
    "kw_subdivide_mask": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, DoublePtr, c_size_t, c_size_t, c_bool, DoublePtr, c_size_t, SizePtr],
    ),
    "kw_lane_riesenfeld_limit": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_bool, POINTER(CurvePtr)],
    ),
    "kw_subdivision_mask_analyze": (kw_status, [DoublePtr, c_size_t, POINTER(kw_mask_analysis)]),
    "kw_subdivision_mask_eigenvalues": (kw_status, [DoublePtr, c_size_t, DoublePtr, c_size_t, SizePtr]),
    "kw_subdivision_mask_neighbourhood": (kw_status, [DoublePtr, c_size_t, DoublePtr, c_size_t, SizePtr]),
    "kw_subdivision_mask_limit_mask": (kw_status, [DoublePtr, c_size_t, DoublePtr, c_size_t, SizePtr]),
    "kw_subdivision_mask_tangent_mask": (kw_status, [DoublePtr, c_size_t, DoublePtr, c_size_t, SizePtr]),
    "kw_nurbs_curve_refine_midpoints": (kw_status, [CurvePtr, c_size_t, POINTER(CurvePtr)]),
    "kw_interpolate": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_uint32, c_uint32, POINTER(CurvePtr)],
    ),
    "kw_curve_shortening_flow": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_double, c_size_t, c_bool, DoublePtr, c_size_t],
    ),
    "kw_nurbs_curve_frenet_frame_nd": (
        kw_status,
        [CurvePtr, c_double, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_interpolate_tangents": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_uint32, DoublePtr, DoublePtr, POINTER(CurvePtr)],
    ),
    "kw_approximate": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_size_t, c_uint32, POINTER(CurvePtr), DoublePtr],
    ),
    "kw_approximate_tolerance": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_size_t, c_double, c_uint32, POINTER(CurvePtr), DoublePtr],
    ),
    "kw_nurbs_curve_arc_length_params": (kw_status, [CurvePtr, DoublePtr, c_size_t, c_double, DoublePtr]),
    "kw_nurbs_curve_arc_length_reparameterize": (kw_status, [CurvePtr, c_double, POINTER(CurvePtr), DoublePtr]),
    "kw_nurbs_curve_arc_length": (kw_status, [CurvePtr, c_double, c_double, c_double, DoublePtr]),
    "kw_nurbs_curve_param_at_length": (kw_status, [CurvePtr, c_double, c_double, DoublePtr]),
    "kw_nurbs_curve_curvature": (kw_status, [CurvePtr, c_double, DoublePtr]),
    "kw_nurbs_curve_curvature_many": (kw_status, [CurvePtr, DoublePtr, c_size_t, DoublePtr, c_size_t]),
    "kw_nurbs_curve_torsion": (kw_status, [CurvePtr, c_double, DoublePtr]),
    "kw_nurbs_curve_frame": (
        kw_status,
        [CurvePtr, c_double, POINTER(kw_vec3), POINTER(kw_vec3), POINTER(kw_vec3)],
    ),
    "kw_nurbs_curve_osculating_circle": (kw_status, [CurvePtr, c_double, POINTER(kw_vec3), DoublePtr]),
    "kw_lagrange_basis": (kw_status, [DoublePtr, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t]),
    "kw_lagrange_evaluate": (
        kw_status,
        [DoublePtr, DoublePtr, c_size_t, c_size_t, DoublePtr, c_size_t, DoublePtr, c_size_t],
    ),
    "kw_lagrange_to_bezier": (kw_status, [DoublePtr, DoublePtr, c_size_t, c_size_t, POINTER(CurvePtr)]),
    "kw_neville_evaluate": (
        kw_status,
        [DoublePtr, DoublePtr, c_size_t, c_size_t, c_double, DoublePtr, c_size_t],
    ),
    "kw_aitken_evaluate": (
        kw_status,
        [DoublePtr, DoublePtr, c_size_t, c_size_t, c_double, DoublePtr, c_size_t],
    ),
    "kw_neville_new": (kw_status, [c_double, c_size_t, POINTER(NevillePtr)]),
    "kw_neville_push": (kw_status, [NevillePtr, c_double, DoublePtr, DoublePtr, c_size_t]),
    "kw_neville_len": (kw_status, [NevillePtr, SizePtr]),
    "kw_neville_free": (None, [NevillePtr]),
    "kw_hermite_basis": (kw_status, [c_double, c_size_t, DoublePtr, c_size_t]),
    "kw_hermite_spline": (
        kw_status,
        [DoublePtr, DoublePtr, c_size_t, c_size_t, DoublePtr, c_size_t, POINTER(CurvePtr)],
    ),
    "kw_catmull_rom": (
        kw_status,
        [DoublePtr, c_size_t, c_size_t, c_double, c_uint32, c_bool, POINTER(CurvePtr)],
    ),
    "kw_cubic_spline": (
        kw_status,
        [DoublePtr, DoublePtr, c_size_t, c_size_t, c_uint32, DoublePtr, DoublePtr, POINTER(CurvePtr)],
    ),
    "kw_status_str": (c_char_p, [c_int32]),
    "kw_last_error_message": (kw_status, [POINTER(c_char), c_size_t, SizePtr]),
    "kw_version_string": (c_char_p, []),
    "kw_abi_version": (c_uint32, []),
}


# --- subdivision stencil tables (src/ffi/subdiv_stencil.rs) -----------------------------------
# The refiner handle type belongs to the subdivision declarations; it is defined here only when
# they are not present, so both sections can coexist.
if "kw_subdiv_refiner" not in globals():

    class kw_subdiv_refiner(ctypes.Structure):
        """Opaque ``struct kw_subdiv_refiner``; only pointers to it are used."""

        _fields_: list = []


class kw_subdiv_stencil_table(ctypes.Structure):
    """Opaque ``struct kw_subdiv_stencil_table``; only pointers to it are used. Create with
    ``kw_subdiv_stencil_table_new`` or ``kw_subdiv_limit_stencil_table_new``, release with
    ``kw_subdiv_stencil_table_free``."""

    _fields_: list = []


_STENCIL_ROWS_OUT = [
    POINTER(c_uint32),
    c_size_t,
    POINTER(c_uint32),
    c_size_t,
    POINTER(c_double),
    c_size_t,
    POINTER(c_size_t),
    POINTER(c_size_t),
]
SIGNATURES.update(
    {
        "kw_subdiv_refiner_stencils": (
            kw_status,
            [POINTER(kw_subdiv_refiner), c_size_t] + _STENCIL_ROWS_OUT,
        ),
        "kw_subdiv_refiner_limit_stencils": (
            kw_status,
            [POINTER(kw_subdiv_refiner), c_uint32] + _STENCIL_ROWS_OUT,
        ),
        "kw_subdiv_stencil_table_new": (
            kw_status,
            [POINTER(kw_subdiv_refiner), c_size_t, POINTER(POINTER(kw_subdiv_stencil_table))],
        ),
        "kw_subdiv_limit_stencil_table_new": (
            kw_status,
            [POINTER(kw_subdiv_refiner), c_uint32, POINTER(POINTER(kw_subdiv_stencil_table))],
        ),
        "kw_subdiv_stencil_table_free": (None, [POINTER(kw_subdiv_stencil_table)]),
        "kw_subdiv_stencil_table_sizes": (
            kw_status,
            [POINTER(kw_subdiv_stencil_table), POINTER(c_size_t), POINTER(c_size_t), POINTER(c_size_t)],
        ),
        "kw_subdiv_stencil_table_arrays": (
            kw_status,
            [POINTER(kw_subdiv_stencil_table)] + _STENCIL_ROWS_OUT[:6],
        ),
        "kw_subdiv_stencil_table_apply": (
            kw_status,
            [
                POINTER(kw_subdiv_stencil_table),
                c_size_t,
                POINTER(c_double),
                c_size_t,
                POINTER(c_double),
                c_size_t,
            ],
        ),
        "kw_subdiv_stencils_apply": (
            kw_status,
            [
                c_size_t,
                c_size_t,
                POINTER(c_uint32),
                POINTER(c_uint32),
                POINTER(c_double),
                c_size_t,
                c_size_t,
                POINTER(c_double),
                c_size_t,
                POINTER(c_double),
                c_size_t,
            ],
        ),
    }
)


# --- discovery --------------------------------------------------------------------------------


def _repo_root(pkg_dir: str) -> str | None:
    """The knotwork repository holding this package (``pkg_dir/../../..``), if it is one."""
    root = os.path.normpath(os.path.join(pkg_dir, os.pardir, os.pardir, os.pardir))
    try:
        with open(os.path.join(root, "Cargo.toml"), encoding="utf-8") as f:
            manifest = f.read()
    except OSError:
        return None
    if re.search(r'^\s*name\s*=\s*"knotwork"', manifest, re.MULTILINE) is None:
        return None
    return root


def _recorded_path(pkg_dir: str) -> str | None:
    """The library path recorded in ``_libpath.py`` at install time, if any."""
    try:
        with open(os.path.join(pkg_dir, "_libpath.py"), encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return None
    m = re.search(r'^LIBRARY_PATH\s*=\s*(["\'])(.+?)\1\s*$', text, re.MULTILINE)
    return m.group(2) if m else None


def _iter_candidates(pkg_dir: str, env):
    explicit = env.get(ENV_LIBRARY)
    if explicit:
        yield ("env", os.path.abspath(explicit))
        return
    bundled: list[str] = []
    for pattern in _BUNDLED_GLOBS:
        for path in sorted(glob.glob(os.path.join(glob.escape(pkg_dir), pattern))):
            if path not in bundled:
                bundled.append(path)
    for path in bundled:
        yield ("bundled", path)
    recorded = _recorded_path(pkg_dir)
    if recorded:
        yield ("recorded", os.path.abspath(recorded))
    root = _repo_root(pkg_dir)
    target_dir = env.get("CARGO_TARGET_DIR")
    if target_dir and (os.path.isabs(target_dir) or root is not None):
        base = os.path.join(root or "", target_dir)
        for profile in ("release", "debug"):
            yield ("cargo-target-dir", os.path.abspath(os.path.join(base, profile, _LIB_FILE)))
    if root is not None:
        for profile in ("release", "debug"):
            yield ("repository", os.path.join(root, "target", profile, _LIB_FILE))
    # Last, and only when reached: find_library may run ldconfig or a compiler.
    found = ctypes.util.find_library("knotwork")
    if found:
        yield ("system", found)
    if sys.platform.startswith("linux") and found != _SONAME:
        yield ("system", _SONAME)


def candidates(pkg_dir: str = _PKG_DIR, environ=None) -> list[tuple[str, str]]:
    """The places searched for the library, in order, as ``(origin, path_or_name)`` pairs.

    ``origin`` is one of ``"env"``, ``"bundled"``, ``"recorded"``, ``"cargo-target-dir"``,
    ``"repository"`` and ``"system"``. File candidates are absolute paths and are used only
    if the file exists; ``"system"`` candidates are names handed to the dynamic loader.
    """
    return list(_iter_candidates(pkg_dir, os.environ if environ is None else environ))


# --- loading ----------------------------------------------------------------------------------


class _DlInfo(ctypes.Structure):
    _fields_ = [
        ("dli_fname", c_char_p),
        ("dli_fbase", ctypes.c_void_p),
        ("dli_sname", c_char_p),
        ("dli_saddr", ctypes.c_void_p),
    ]


def _loaded_file(lib: ctypes.CDLL, fallback: str) -> str:
    """The file the dynamic loader mapped for ``lib`` (via ``dladdr``), else ``fallback``."""
    if sys.platform == "win32":
        return fallback
    try:
        libc = ctypes.CDLL(None)
        dladdr = libc.dladdr
    except (OSError, AttributeError):
        try:
            dladdr = ctypes.CDLL(ctypes.util.find_library("dl")).dladdr
        except (OSError, AttributeError, TypeError):
            return fallback
    dladdr.argtypes = [ctypes.c_void_p, POINTER(_DlInfo)]
    dladdr.restype = c_int
    info = _DlInfo()
    addr = ctypes.cast(lib.kw_abi_version, ctypes.c_void_p)
    if dladdr(addr, ctypes.byref(info)) == 0 or not info.dli_fname:
        return fallback
    name = os.fsdecode(info.dli_fname)
    return os.path.abspath(name) if os.path.exists(name) else fallback


def open_library(path: str, expected_abi: int = ABI_VERSION) -> ctypes.CDLL:
    """Loads the library at ``path`` (a file path or a loader name), checks its ABI revision
    and declares every function. Raises :class:`~knotwork.LibraryLoadError` (OSError from the
    loader, missing symbols) or :class:`~knotwork.AbiMismatchError`."""
    try:
        lib = ctypes.CDLL(path)
    except OSError as e:
        raise LibraryLoadError(f"cannot load the knotwork library {path!r}: {e}") from e
    try:
        abi = lib.kw_abi_version
    except AttributeError as e:
        raise LibraryLoadError(f"{path!r} is not a knotwork library (no kw_abi_version symbol)") from e
    abi.argtypes = []
    abi.restype = c_uint32
    found = abi()
    if found != expected_abi:
        raise AbiMismatchError(
            f"the knotwork library {path!r} has ABI revision {found}, but this Python package "
            f"was written for ABI revision {expected_abi}; install a matching library or point "
            f"{ENV_LIBRARY} at one"
        )
    for name, (restype, argtypes) in SIGNATURES.items():
        try:
            fn = getattr(lib, name)
        except AttributeError as e:
            raise LibraryLoadError(f"the knotwork library {path!r} lacks the function {name}") from e
        fn.restype = restype
        fn.argtypes = argtypes
    return lib


def _load() -> tuple[ctypes.CDLL, str, str]:
    tried: list[str] = []
    for origin, path in _iter_candidates(_PKG_DIR, os.environ):
        if origin == "env":
            if not os.path.exists(path):
                raise LibraryNotFoundError(
                    f"{ENV_LIBRARY} is set to {os.environ.get(ENV_LIBRARY)!r}, but {path!r} does not exist"
                )
            try:
                lib = open_library(path)
            except LibraryLoadError as e:
                raise type(e)(f"{ENV_LIBRARY}={os.environ.get(ENV_LIBRARY)!r}: {e}") from e
            return lib, path, origin
        if origin == "system":
            try:
                lib = open_library(path)
            except LibraryLoadError as e:
                if not isinstance(e.__cause__, OSError) or isinstance(e, AbiMismatchError):
                    raise
                tried.append(f"system loader: {path} ({e.__cause__})")
                continue
            return lib, _loaded_file(lib, path), origin
        if not os.path.isfile(path):
            tried.append(f"{origin}: {path}")
            continue
        # The first existing file is the library: any problem with it is reported, not skipped.
        return open_library(path), path, origin
    raise LibraryNotFoundError(
        "the knotwork shared library was not found. Build it (cargo build --release in the "
        f"repository), copy {_LIB_FILE} into the package directory {_PKG_DIR!r}, install it "
        f"where the dynamic loader finds it, or set {ENV_LIBRARY} to its path. Searched:\n  "
        + "\n  ".join(tried)
    )


lib, LIBRARY_PATH, LIBRARY_ORIGIN = _load()


# --- calls ------------------------------------------------------------------------------------


def last_error_message() -> str:
    """The thread's last C error message (``kw_last_error_message``, two-call pattern)."""
    needed = c_size_t(0)
    lib.kw_last_error_message(None, 0, ctypes.byref(needed))
    for _ in range(4):
        size = max(needed.value, 1)
        buf = ctypes.create_string_buffer(size)
        status = lib.kw_last_error_message(buf, size, ctypes.byref(needed))
        if status == 0:
            return buf.value.decode("utf-8", errors="replace")
        if status != 101:  # anything but BUFFER_TOO_SMALL: no message to be had
            break
    return ""


def status_name(code: int) -> str:
    """The C name of a status code (``kw_status_str``)."""
    return lib.kw_status_str(int(code)).decode("ascii", errors="replace")


def error_for(code: int) -> Exception:
    """The exception for a failed call's status, carrying the thread's C message. Must be
    called right after the failing call, on the same thread."""
    message = last_error_message()
    return error_class_for(code)(message, int(code), status_name(code))


def check(code: int) -> None:
    """Raises the matching :class:`~knotwork.KnotworkError` subclass unless ``code`` is 0."""
    if code != 0:
        raise error_for(code)


def as_double_ptr(array):
    """A ``double *`` to the data of a C-contiguous float64 numpy array."""
    return array.ctypes.data_as(DoublePtr)
