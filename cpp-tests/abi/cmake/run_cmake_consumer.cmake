# Configures, builds and runs examples/c/cmake_consumer against the installed prefix, the way
# its README snippet does:
#   cmake -S SOURCE_DIR -B BINARY_DIR -DCMAKE_PREFIX_PATH=PREFIX && cmake --build BINARY_DIR
file(REMOVE_RECURSE "${BINARY_DIR}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${BINARY_DIR}" -G "${GENERATOR}"
          "-DCMAKE_PREFIX_PATH=${PREFIX}" "-DCMAKE_C_COMPILER=${C_COMPILER}"
          "-DCMAKE_C_FLAGS=-std=c11 -Wall -Wextra -Wpedantic -Werror"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the CMake consumer failed (${rc})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BINARY_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the CMake consumer failed (${rc})")
endif()
# Run without any LD_LIBRARY_PATH: the imported target gives the build tree an rpath.
unset(ENV{LD_LIBRARY_PATH})
execute_process(COMMAND "${BINARY_DIR}/app" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
message(STATUS "app: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the CMake consumer exited with ${rc}")
endif()
if(NOT out MATCHES "C\\(0\\.125\\) = \\(0\\.707107, 0\\.707107\\)")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
