# Conformance of knotwork's subdivision with OpenSubdiv 3.5 (Debian: libosd-dev), as
# shared/conformance/README.md specifies. Included from ../CMakeLists.txt.
#
# OpenSubdiv is found by path: Debian's OpenSubdivConfig.cmake is broken, so no find_package.
# Shapes: the public corpus in ${KNOTWORK_CONFORMANCE_DIR}/shapes/*.obj (tests osd_<kind>_<shape>)
# and the repository's own tests/shapes/*.obj (tests osd_<kind>_own_<shape>), globbed at configure
# time. One test per shape and check kind: refine, limit, and fvar for shapes with `vt` records.

find_path(KW_OSD_INCLUDE_DIR NAMES opensubdiv/far/topologyRefiner.h)
find_library(KW_OSD_CPU_LIBRARY NAMES osdCPU)
if(NOT KW_OSD_INCLUDE_DIR OR NOT KW_OSD_CPU_LIBRARY)
  message(WARNING "OpenSubdiv not found (opensubdiv/far/topologyRefiner.h: ${KW_OSD_INCLUDE_DIR}, "
                  "osdCPU: ${KW_OSD_CPU_LIBRARY}): OpenSubdiv conformance tests are NOT built "
                  "(install libosd-dev)")
  return()
endif()
message(STATUS "OpenSubdiv: ${KW_OSD_INCLUDE_DIR}, ${KW_OSD_CPU_LIBRARY}")

# The repository lives beside shared/: cpp-tests/osd -> cpp-tests -> repo -> its parent.
if(DEFINED ENV{KNOTWORK_CONFORMANCE_DIR})
  set(_kw_osd_default_corpus "$ENV{KNOTWORK_CONFORMANCE_DIR}")
else()
  get_filename_component(_kw_osd_default_corpus "${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/conformance" ABSOLUTE)
endif()
set(KNOTWORK_CONFORMANCE_DIR "${_kw_osd_default_corpus}" CACHE PATH
    "OpenSubdiv conformance corpus (the folder holding shapes/*.obj)")

# Does the installed knotwork have the subdivision C ABI yet? Re-checked at every configure (the
# result must not stick in the cache when a newer knotwork is installed).
include(CheckCXXSourceCompiles)
unset(KW_OSD_HAVE_KNOTWORK_SUBDIV CACHE)
unset(KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR CACHE)
set(CMAKE_REQUIRED_LIBRARIES knotwork::knotwork)
set(CMAKE_REQUIRED_QUIET ON)
check_cxx_source_compiles([[
#include <knotwork.h>
int main() {
  kw_subdiv_options o;
  kw_subdiv_topology_desc d;
  kw_subdiv_level_info i;
  (void)d;
  (void)i;
  void (*f)(kw_subdiv_refiner*) = &kw_subdiv_refiner_free;
  (void)f;
  (void)&kw_subdiv_refiner_new;
  (void)&kw_subdiv_refiner_levels;
  (void)&kw_subdiv_refiner_level_info;
  (void)&kw_subdiv_refiner_level_faces;
  (void)&kw_subdiv_refiner_level_holes;
  (void)&kw_subdiv_refiner_interpolate;
  (void)&kw_subdiv_refiner_limit;
  return kw_subdiv_options_default(&o) == KW_STATUS_OK ? 0 : 1;
}]] KW_OSD_HAVE_KNOTWORK_SUBDIV)
check_cxx_source_compiles([[
#include <knotwork.h>
int main() {
  kw_subdiv_fvar_channel c;
  (void)c;
  (void)&kw_subdiv_refiner_fvar_value_count;
  (void)&kw_subdiv_refiner_fvar_indices;
  (void)&kw_subdiv_refiner_interpolate_fvar;
  (void)&kw_subdiv_refiner_limit_fvar;
  return 0;
}]] KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR)
unset(KW_OSD_HAVE_KNOTWORK_SURFACE CACHE)
check_cxx_source_compiles([[
#include <knotwork.h>
int main() {
  (void)&kw_subdiv_surface_new;
  (void)&kw_subdiv_surface_evaluate;
  (void)&kw_subdiv_surface_has_limit;
  (void)&kw_subdiv_surface_parameterization;
  return KW_SUBDIV_LIMIT_COMPATIBLE + KW_SUBDIV_PARAM_QUAD_SUBFACES + KW_STATUS_UNSUPPORTED > 0 ? 0 : 1;
}]] KW_OSD_HAVE_KNOTWORK_SURFACE)
unset(CMAKE_REQUIRED_LIBRARIES)
unset(CMAKE_REQUIRED_QUIET)
if(KW_OSD_HAVE_KNOTWORK_SUBDIV)
  message(STATUS "OpenSubdiv conformance: knotwork subdivision C ABI found, comparing knotwork with OpenSubdiv")
else()
  message(WARNING "OpenSubdiv conformance: the installed knotwork.h has no subdivision C ABI "
                  "(kw_subdiv_refiner_new): the per-shape tests compare OpenSubdiv with relabelled copies of "
                  "itself and report SKIPPED")
endif()
if(KW_OSD_HAVE_KNOTWORK_SUBDIV AND NOT KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR)
  message(WARNING "OpenSubdiv conformance: the installed knotwork.h has no face-varying subdivision C ABI "
                  "(kw_subdiv_refiner_interpolate_fvar ...): the osd_fvar_* tests compare OpenSubdiv with "
                  "relabelled copies of itself and report SKIPPED")
endif()

# OpenSubdiv reference (its headers are SYSTEM includes so their warnings do not trip -Werror).
add_library(kw_osd_reference STATIC osd_reference.cpp)
target_include_directories(kw_osd_reference SYSTEM PUBLIC "${KW_OSD_INCLUDE_DIR}")
target_compile_options(kw_osd_reference PRIVATE ${KW_WARNINGS})
target_link_libraries(kw_osd_reference PUBLIC "${KW_OSD_CPU_LIBRARY}")

# osd_alloc_pad.cpp: padded operator new against an out-of-bounds write in OpenSubdiv's Limit()
# (see the file).
add_executable(osd_conformance osd_conformance.cpp osd_alloc_pad.cpp)
target_compile_options(osd_conformance PRIVATE ${KW_WARNINGS})
target_link_libraries(osd_conformance PRIVATE kw_osd_reference knotwork::knotwork)
if(KW_OSD_HAVE_KNOTWORK_SUBDIV)
  target_compile_definitions(osd_conformance PRIVATE KW_OSD_HAVE_KNOTWORK_SUBDIV=1)
endif()
if(KW_OSD_HAVE_KNOTWORK_SUBDIV AND KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR)
  target_compile_definitions(osd_conformance PRIVATE KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR=1)
endif()

# The parser and the order-independent matcher on built-in shapes: a relabelled copy must pass,
# damaged results (moved vertex, flipped face, ...) must fail.
add_executable(osd_matcher_selftest osd_matcher_selftest.cpp osd_alloc_pad.cpp)
target_compile_options(osd_matcher_selftest PRIVATE ${KW_WARNINGS})
target_link_libraries(osd_matcher_selftest PRIVATE kw_osd_reference)
add_test(NAME osd_matcher_selftest COMMAND osd_matcher_selftest)
set_tests_properties(osd_matcher_selftest PROPERTIES LABELS "osd;conformance" TIMEOUT 60)

# Limit evaluation against Bfr::Surface (osd_bfr.cpp): osd_bfr_<shape>, osd_bfr_own_<shape>.
add_executable(osd_bfr osd_bfr.cpp osd_alloc_pad.cpp)
target_compile_options(osd_bfr PRIVATE ${KW_WARNINGS})
target_link_libraries(osd_bfr PRIVATE kw_osd_reference knotwork::knotwork)
if(KW_OSD_HAVE_KNOTWORK_SUBDIV AND KW_OSD_HAVE_KNOTWORK_SURFACE)
  target_compile_definitions(osd_bfr PRIVATE KW_OSD_HAVE_KNOTWORK_SURFACE=1)
else()
  message(WARNING "OpenSubdiv conformance: the installed knotwork.h has no limit-surface C ABI "
                  "(kw_subdiv_surface_new ...): the osd_bfr_* tests report SKIPPED")
endif()
function(kw_osd_add_bfr_test shape_file prefix label)
  get_filename_component(stem "${shape_file}" NAME_WE)
  set(name "osd_bfr_${prefix}${stem}")
  add_test(NAME ${name} COMMAND osd_bfr shape "${shape_file}")
  set_tests_properties(${name} PROPERTIES LABELS "osd;conformance;bfr;${label}" TIMEOUT 300 SKIP_RETURN_CODE 77)
endfunction()

# A test that only says why a part of the run is missing, reported as skipped.
function(kw_osd_add_skip_test name msg labels)
  message(WARNING "${msg}")
  add_test(NAME ${name} COMMAND osd_conformance skip "${msg}")
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" SKIP_RETURN_CODE 77)
endfunction()

# The command-line tool installed beside the library (PREFIX/bin/knotwork, scripts/install.sh):
# osd_cli_<prefix><shape> runs it on every shape (osd_conformance cli).
get_filename_component(_kw_prefix "${knotwork_DIR}/../../.." ABSOLUTE)
find_program(KW_CLI NAMES knotwork PATHS "${_kw_prefix}/bin" NO_DEFAULT_PATH)
set(_kw_cli_out "${CMAKE_CURRENT_BINARY_DIR}/cli_out")
file(MAKE_DIRECTORY "${_kw_cli_out}")
if(KW_CLI)
  message(STATUS "OpenSubdiv conformance: command-line tool ${KW_CLI}")
else()
  kw_osd_add_skip_test(osd_cli_skipped "knotwork command-line tool not found in ${_kw_prefix}/bin: osd_cli_* not run"
                       "osd;conformance;cli")
endif()

# osd_refine_, osd_limit_, osd_stencils_, osd_lefthanded_, osd_cli_ and (with face-varying
# data) osd_fvar_<prefix><shape>.
function(kw_osd_add_refine_tests shape_file prefix label)
  get_filename_component(stem "${shape_file}" NAME_WE)
  set(kinds refine limit stencils lefthanded)
  file(STRINGS "${shape_file}" _vt REGEX "^vt[ \t]" LIMIT_COUNT 1)
  if(_vt)
    list(APPEND kinds fvar)
  endif()
  foreach(kind IN LISTS kinds)
    set(name "osd_${kind}_${prefix}${stem}")
    add_test(NAME ${name} COMMAND osd_conformance ${kind} "${shape_file}")
    set_tests_properties(${name} PROPERTIES LABELS "osd;conformance;${label}" TIMEOUT 120 SKIP_RETURN_CODE 77)
  endforeach()
  if(KW_CLI)
    set(name "osd_cli_${prefix}${stem}")
    add_test(NAME ${name} COMMAND osd_conformance cli "${shape_file}" "${KW_CLI}" "${_kw_cli_out}")
    set_tests_properties(${name} PROPERTIES LABELS "osd;conformance;cli;${label}" TIMEOUT 300)
  endif()
endfunction()

function(kw_osd_add_shape_tests shape_file prefix label)
  kw_osd_add_refine_tests("${shape_file}" "${prefix}" "${label}")
  kw_osd_add_bfr_test("${shape_file}" "${prefix}" "${label}")
endfunction()

file(GLOB _kw_osd_corpus CONFIGURE_DEPENDS "${KNOTWORK_CONFORMANCE_DIR}/shapes/*.obj")
list(SORT _kw_osd_corpus)
if(_kw_osd_corpus)
  list(LENGTH _kw_osd_corpus _n)
  message(STATUS "OpenSubdiv conformance corpus: ${_n} shapes in ${KNOTWORK_CONFORMANCE_DIR}/shapes")
  foreach(f IN LISTS _kw_osd_corpus)
    kw_osd_add_shape_tests("${f}" "" corpus)
  endforeach()
else()
  kw_osd_add_skip_test(osd_corpus_skipped
                       "OpenSubdiv corpus not found at ${KNOTWORK_CONFORMANCE_DIR}: corpus run skipped, own shapes only"
                       "osd;conformance")
endif()

get_filename_component(_kw_osd_own_dir "${CMAKE_CURRENT_SOURCE_DIR}/../../tests/shapes" ABSOLUTE)
file(GLOB _kw_osd_own CONFIGURE_DEPENDS "${_kw_osd_own_dir}/*.obj")
list(SORT _kw_osd_own)
list(LENGTH _kw_osd_own _n)
message(STATUS "OpenSubdiv conformance: ${_n} own shapes in ${_kw_osd_own_dir}")
foreach(f IN LISTS _kw_osd_own)
  kw_osd_add_shape_tests("${f}" "own_" own)
endforeach()

# Random meshes with random tags (scripts/random_shapes.py, fixed seeds), generated at configure
# time: osd_<kind>_random_<shape>, every kind (refinement, limit, face-varying data, stencils
# and Bfr) on every shape, Chaikin creasing included.
set(KNOTWORK_RANDOM_SHAPES 90 CACHE STRING "Number of random shapes compared with OpenSubdiv")
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND KNOTWORK_RANDOM_SHAPES GREATER 0)
  set(_kw_random_dir "${CMAKE_CURRENT_BINARY_DIR}/random_shapes")
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/../../scripts/random_shapes.py"
            --out "${_kw_random_dir}" --count ${KNOTWORK_RANDOM_SHAPES}
    RESULT_VARIABLE _kw_random_rc OUTPUT_QUIET)
  file(GLOB _kw_random "${_kw_random_dir}/*.obj")
  list(SORT _kw_random)
  foreach(f IN LISTS _kw_random)
    kw_osd_add_refine_tests("${f}" "random_" random)
    kw_osd_add_bfr_test("${f}" "random_" random)
  endforeach()
  list(LENGTH _kw_random _n)
  message(STATUS "OpenSubdiv conformance: ${_n} random shapes in ${_kw_random_dir}")
else()
  message(WARNING "OpenSubdiv conformance: no python3, random shapes not generated")
endif()

# OpenSubdiv 3.5.0's Bfr bug at interior valence-2 corners (osd_bfr.cpp, val2_bug_faces): on a
# built-in mesh and, with the corpus, on catmark_val2_interior.
set(_kw_osd_val2 "")
if(EXISTS "${KNOTWORK_CONFORMANCE_DIR}/shapes/catmark_val2_interior.obj")
  set(_kw_osd_val2 "${KNOTWORK_CONFORMANCE_DIR}/shapes/catmark_val2_interior.obj")
endif()
add_test(NAME osd_bfr_350_val2_bug COMMAND osd_bfr val2bug ${_kw_osd_val2})
set_tests_properties(osd_bfr_350_val2_bug PROPERTIES LABELS "osd;conformance;bfr" TIMEOUT 120 SKIP_RETURN_CODE 77)

# Chaikin creasing: Bfr's sparse refinement leaves OpenSubdiv's uniform-refinement limit on some faces
# (its sparse levels carry the guessed vertex rules below); knotwork's compatible surface is Bfr's,
# its exact surface the uniform limit. On the repository's catmark_creases_chaikin and, with the
# corpus, loop_chaikin1 and the other Chaikin shapes.
set(_kw_osd_chaikin "${_kw_osd_own_dir}/catmark_creases_chaikin.obj")
foreach(_s catmark_chaikin0 catmark_chaikin2 loop_chaikin1)
  if(EXISTS "${KNOTWORK_CONFORMANCE_DIR}/shapes/${_s}.obj")
    list(APPEND _kw_osd_chaikin "${KNOTWORK_CONFORMANCE_DIR}/shapes/${_s}.obj")
  endif()
endforeach()
add_test(NAME osd_bfr_val2_dart_ring COMMAND osd_bfr dartring ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/shapes/catmark_ngons_creased.obj)
set_tests_properties(osd_bfr_val2_dart_ring PROPERTIES LABELS "osd;conformance;bfr" TIMEOUT 120 SKIP_RETURN_CODE 77)
add_test(NAME osd_bfr_chaikin_sparse COMMAND osd_bfr chaikin ${_kw_osd_chaikin})
set_tests_properties(osd_bfr_chaikin_sparse PROPERTIES LABELS "osd;conformance;bfr" TIMEOUT 120 SKIP_RETURN_CODE 77)
# Why the two differ: Vtr::Refinement::reclassifySemisharpVertices guesses the rule of incomplete
# vertices in sparse levels (crease or smooth where uniform refinement has a dart), which Chaikin's
# uneven decay of an edge's two halves makes wrong (knotwork's compatible surface guesses the same).
add_test(NAME osd_bfr_chaikin_incomplete_crease COMMAND osd_bfr chaikinrules ${_kw_osd_chaikin})
set_tests_properties(osd_bfr_chaikin_incomplete_crease PROPERTIES LABELS "osd;conformance;bfr" TIMEOUT 120)
