# Builds and runs examples/c/pkgconfig_consumer with exactly its README command line,
#   cc main.c $(pkg-config --cflags --libs knotwork) -Wl,-rpath,$(pkg-config --variable=libdir knotwork)
# with PKG_CONFIG_PATH=PREFIX/lib/pkgconfig, and without LD_LIBRARY_PATH at run time.
file(REMOVE_RECURSE "${BINARY_DIR}")
file(MAKE_DIRECTORY "${BINARY_DIR}")
set(ENV{PKG_CONFIG_PATH} "${PREFIX}/lib/pkgconfig")
unset(ENV{PKG_CONFIG_LIBDIR})
unset(ENV{LD_LIBRARY_PATH})

execute_process(COMMAND "${PKG_CONFIG}" --modversion knotwork RESULT_VARIABLE rc
                OUTPUT_VARIABLE modversion OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0 OR NOT modversion STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config --modversion knotwork: '${modversion}' (rc ${rc}), "
                      "find_package found ${VERSION}")
endif()
execute_process(COMMAND "${PKG_CONFIG}" --variable=libdir knotwork
                OUTPUT_VARIABLE libdir OUTPUT_STRIP_TRAILING_WHITESPACE)
get_filename_component(libdir "${libdir}" REALPATH)
get_filename_component(want "${PREFIX}/lib" REALPATH)
if(NOT libdir STREQUAL want)
  message(FATAL_ERROR "knotwork.pc libdir is ${libdir}, expected ${want}")
endif()

set(cmd "\"${C_COMPILER}\" -std=c11 -Wall -Wextra -Wpedantic -Werror \"${SOURCE}\" -o app"
        " $(\"${PKG_CONFIG}\" --cflags --libs knotwork)"
        " -Wl,-rpath,$(\"${PKG_CONFIG}\" --variable=libdir knotwork)")
string(CONCAT cmd ${cmd})
message(STATUS "sh -c '${cmd}'")
execute_process(COMMAND sh -c "${cmd}" WORKING_DIRECTORY "${BINARY_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the pkg-config consumer failed (${rc})")
endif()
execute_process(COMMAND "${BINARY_DIR}/app" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
message(STATUS "app: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the pkg-config consumer exited with ${rc}")
endif()
if(NOT out MATCHES "C\\(0\\.125\\) = \\(0\\.707107, 0\\.707107\\)")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
