# Cross-checks of knotwork against Open CASCADE (Debian: libocct-foundation-dev,
# libocct-modeling-data-dev). Included from ../CMakeLists.txt when find_package(OpenCASCADE) succeeds.
#
# The OCCT libraries are linked by path rather than through the imported targets: Debian's
# OpenCASCADEFoundationClassesTargets.cmake gives TKernel the interface libraries
# /usr/lib/x86_64-linux-gnu/libtbb.so and libtbbmalloc.so, which only exist with libtbb-dev
# installed (libTKernel.so itself needs only the runtime libtbb.so.12, resolved by the loader).
# The OCCT headers are SYSTEM includes, so their warnings (e.g. std::iterator deprecation) do
# not trip -Werror.

set(KW_OCCT_COMPONENTS TKernel TKMath TKG2d TKG3d TKGeomBase)
set(KW_OCCT_LIBRARY_PATHS)
foreach(lib IN LISTS KW_OCCT_COMPONENTS)
  find_library(KW_OCCT_${lib}_LIBRARY NAMES ${lib} HINTS "${OpenCASCADE_LIBRARY_DIR}")
  if(NOT KW_OCCT_${lib}_LIBRARY)
    message(FATAL_ERROR "Open CASCADE library ${lib} not found (OpenCASCADE_LIBRARY_DIR=${OpenCASCADE_LIBRARY_DIR})")
  endif()
  list(APPEND KW_OCCT_LIBRARY_PATHS "${KW_OCCT_${lib}_LIBRARY}")
endforeach()
find_package(Threads REQUIRED)

add_library(kw_occt INTERFACE)
target_include_directories(kw_occt SYSTEM INTERFACE "${OpenCASCADE_INCLUDE_DIR}")
target_link_libraries(kw_occt INTERFACE ${KW_OCCT_LIBRARY_PATHS} Threads::Threads)

# Evaluation and derivatives of random B-spline / NURBS curves against Geom(2d)_BSplineCurve.
add_executable(test_occt_nurbs test_occt_nurbs.cpp)
target_compile_options(test_occt_nurbs PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_nurbs PRIVATE knotwork::knotwork kw_occt)
add_test(NAME occt_nurbs_eval COMMAND test_occt_nurbs)
set_tests_properties(occt_nurbs_eval PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)

# Benchmark (not a test): build it and run it by hand, e.g.
#   /path/to/build/occt/bench_occt_nurbs            (see the header of bench_occt_nurbs.cpp)
# Always -O2 whatever the build type, so the numbers are comparable with Debian's -O2 OCCT.
add_executable(bench_occt_nurbs bench_occt_nurbs.cpp)
target_compile_options(bench_occt_nurbs PRIVATE ${KW_WARNINGS} -O2)
target_link_libraries(bench_occt_nurbs PRIVATE knotwork::knotwork kw_occt)

# Curve operations (knot insertion, refinement, removal, degree elevation, segment/split) on random
# curves against Geom(2d)_BSplineCurve, and circles/arcs against GC_Make* + GeomConvert.
# Helpers shared with bench_occt_ops in occt_common.hpp.
add_executable(test_occt_ops test_occt_ops.cpp)
target_compile_options(test_occt_ops PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_ops PRIVATE knotwork::knotwork kw_occt)
add_test(NAME occt_curve_ops COMMAND test_occt_ops)
set_tests_properties(occt_curve_ops PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)

# Benchmark of knot insertion/refinement and degree elevation against OCCT (not a test; run by
# hand, see the header of bench_occt_ops.cpp). -O2 like bench_occt_nurbs.
add_executable(bench_occt_ops bench_occt_ops.cpp)
target_compile_options(bench_occt_ops PRIVATE ${KW_WARNINGS} -O2)
target_link_libraries(bench_occt_ops PRIVATE knotwork::knotwork kw_occt)

# kw_interpolate against GeomAPI_Interpolate / Geom2dAPI_Interpolate (same parameters, compared as
# geometry) and against an independent long-double collocation solve. GeomAPI_Interpolate lives
# in TKGeomAlgo, which the other cross-checks do not need.
find_library(KW_OCCT_TKGeomAlgo_LIBRARY NAMES TKGeomAlgo HINTS "${OpenCASCADE_LIBRARY_DIR}")
if(NOT KW_OCCT_TKGeomAlgo_LIBRARY)
  message(FATAL_ERROR "Open CASCADE library TKGeomAlgo not found (OpenCASCADE_LIBRARY_DIR=${OpenCASCADE_LIBRARY_DIR})")
endif()
add_executable(test_occt_interpolate test_occt_interpolate.cpp)
target_compile_options(test_occt_interpolate PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_interpolate PRIVATE knotwork::knotwork kw_occt "${KW_OCCT_TKGeomAlgo_LIBRARY}")
add_test(NAME occt_interpolate COMMAND test_occt_interpolate)
set_tests_properties(occt_interpolate PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)

# kw_approximate against GeomAPI_PointsToBSpline / Geom2dAPI_PointsToBSpline (same parameters and
# pole count) and against an independent long-double least-squares solve (TKGeomAlgo above).
add_executable(test_occt_approximate test_occt_approximate.cpp)
target_compile_options(test_occt_approximate PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_approximate PRIVATE knotwork::knotwork kw_occt "${KW_OCCT_TKGeomAlgo_LIBRARY}")
add_test(NAME occt_approximate COMMAND test_occt_approximate)
set_tests_properties(occt_approximate PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)

# Arc length, parameter at length, curvature and centre of curvature of random 3D curves against
# GCPnts_AbscissaPoint and GeomLProp_CLProps (TKGeomAlgo found above; GeomAdaptor/GCPnts in
# TKG3d/TKGeomBase, GeomLProp in TKGeomBase).
add_executable(test_occt_geometry test_occt_geometry.cpp)
target_compile_options(test_occt_geometry PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_geometry PRIVATE knotwork::knotwork kw_occt "${KW_OCCT_TKGeomAlgo_LIBRARY}")
add_test(NAME occt_geometry COMMAND test_occt_geometry)
set_tests_properties(occt_geometry PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)

# Bezier curves (kw_bezier_curve) against Geom_BezierCurve: D0..DN, Increase, Segment.
add_executable(test_occt_bezier test_occt_bezier.cpp)
target_compile_options(test_occt_bezier PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_bezier PRIVATE knotwork::knotwork kw_occt)
add_test(NAME occt_bezier COMMAND test_occt_bezier)
set_tests_properties(occt_bezier PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)
# kw_cubic_spline (clamped, periodic; not-a-knot as info) against GeomAPI_Interpolate, which
# builds the C2 cubic with knots at the given parameters (TKGeomAlgo found above).
add_executable(test_occt_cubic_spline test_occt_cubic_spline.cpp)
target_compile_options(test_occt_cubic_spline PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_cubic_spline PRIVATE knotwork::knotwork kw_occt "${KW_OCCT_TKGeomAlgo_LIBRARY}")
add_test(NAME occt_cubic_spline COMMAND test_occt_cubic_spline)
set_tests_properties(occt_cubic_spline PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)

# kw_lagrange_evaluate, kw_neville_*, kw_aitken_evaluate and kw_hermite_spline against
# PLib::EvalLagrange and PLib::EvalCubicHermite (TKMath).
add_executable(test_occt_polynomial_interp test_occt_polynomial_interp.cpp)
target_compile_options(test_occt_polynomial_interp PRIVATE ${KW_WARNINGS})
target_link_libraries(test_occt_polynomial_interp PRIVATE knotwork::knotwork kw_occt)
add_test(NAME occt_polynomial_interp COMMAND test_occt_polynomial_interp)
set_tests_properties(occt_polynomial_interp PROPERTIES LABELS "occt;crosscheck" TIMEOUT 120)
# Benchmark of arc length, interpolation and curvature against OCCT (not a test; run by hand, see
# the header of bench_occt_geometry.cpp). -O2 like the other benchmarks.
add_executable(bench_occt_geometry bench_occt_geometry.cpp)
target_compile_options(bench_occt_geometry PRIVATE ${KW_WARNINGS} -O2)
target_link_libraries(bench_occt_geometry PRIVATE knotwork::knotwork kw_occt "${KW_OCCT_TKGeomAlgo_LIBRARY}")
