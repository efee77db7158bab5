# Cross-checks of knotwork's subdivision against OpenMesh (Debian: libopenmesh-dev). Included
# from ../CMakeLists.txt when find_package(OpenMesh) succeeds. OpenMesh's headers are SYSTEM
# includes so their warnings do not trip -Werror.

add_executable(test_openmesh_subdiv test_openmesh_subdiv.cpp)
# OpenMesh's PropertyT<Vec3d>::push_back value-initializes a VectorT that GCC 12 reports as
# maybe-uninitialized once inlined into this file (SYSTEM does not cover inlined code).
target_compile_options(test_openmesh_subdiv PRIVATE ${KW_WARNINGS} -Wno-maybe-uninitialized)
target_compile_definitions(test_openmesh_subdiv PRIVATE _USE_MATH_DEFINES)
get_target_property(KW_OPENMESH_INCLUDES OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
if(KW_OPENMESH_INCLUDES)
  target_include_directories(test_openmesh_subdiv SYSTEM PRIVATE ${KW_OPENMESH_INCLUDES})
endif()
target_link_libraries(test_openmesh_subdiv PRIVATE knotwork::knotwork OpenMeshCore OpenMeshTools)
foreach(case sqrt3 butterfly loop catmark differences)
  add_test(NAME openmesh_${case} COMMAND test_openmesh_subdiv ${case})
  set_tests_properties(openmesh_${case} PROPERTIES LABELS "openmesh;crosscheck" TIMEOUT 60)
endforeach()

# The same comparisons on every conformance shape OpenMesh can take (openmesh_shape_<shape> for
# the corpus, openmesh_shape_own_<shape> for tests/shapes; tags ignored; skipped when OpenMesh
# cannot take the mesh as it is).
function(kw_om_add_shape_tests prefix)
  foreach(f IN LISTS ARGN)
    get_filename_component(stem "${f}" NAME_WE)
    add_test(NAME openmesh_shape_${prefix}${stem} COMMAND test_openmesh_subdiv shape "${f}")
    set_tests_properties(openmesh_shape_${prefix}${stem} PROPERTIES LABELS "openmesh;crosscheck" TIMEOUT 120
                         SKIP_RETURN_CODE 77)
  endforeach()
endfunction()
file(GLOB _kw_om_corpus CONFIGURE_DEPENDS "${KNOTWORK_CONFORMANCE_DIR}/shapes/*.obj")
file(GLOB _kw_om_own CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/../../tests/shapes/*.obj")
kw_om_add_shape_tests("" ${_kw_om_corpus})
kw_om_add_shape_tests(own_ ${_kw_om_own})
