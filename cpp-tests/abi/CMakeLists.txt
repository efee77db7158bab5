# C/C++ tests of the knotwork C ABI (ARCHITECTURE.md §3-4), one executable per concern, all
# built with ${KW_WARNINGS}:
#   abi_header_*        the header alone as C11 and C++17; included twice in one and in two TUs
#   abi_version         KW_ABI_VERSION / kw_abi_version, version string, kw_status_str
#   abi_errors_<rule>   one test per bad-input rule (test_errors.c, rules read from its table)
#   abi_lifecycle       happy path: create, clone, evaluate, every accessor, free
#   abi_ops_lifecycle   happy path of every curve operation, the curve list and the conics:
#                       every handle created and freed, results checked against the input
#   abi_bezier_lifecycle happy path of every kw_bezier_curve function and basis conversion
#   abi_subdiv_lifecycle happy path of kw_subdiv_refiner: every level, interpolation, limit
#   abi_threads         one curve read from several threads; thread-local messages; batch path
#   abi_exact_math      circle / arc exactness, polynomial reproduction via the blossom
#   abi_static_link     the happy path linked against knotwork::knotwork_static
#   abi_consumer_*      the examples/c consumers configured, built and run against the prefix
# Runtime checks: every test of the version/errors/lifecycle/ops-lifecycle/threads/exact-math
# executables runs also as <name>_asan (ASan+UBSan build of the same sources) and
# <name>_valgrind (memcheck on the plain build).

# The installed prefix (find_package sets knotwork_DIR to <prefix>/lib/cmake/knotwork).
get_filename_component(KW_PREFIX "${knotwork_DIR}/../../.." ABSOLUTE)
set(KW_EXAMPLES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../examples/c")
get_filename_component(KW_EXAMPLES_DIR "${KW_EXAMPLES_DIR}" ABSOLUTE)

set(KW_SANITIZE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
set(KW_ASAN_ENV
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:exitcode=1:strict_string_checks=1:detect_stack_use_after_return=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
    "RUST_BACKTRACE=0")

include(CheckCSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=address,undefined")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=address,undefined")
check_c_source_compiles("int main(void) { return 0; }" KW_HAVE_SANITIZERS)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT KW_HAVE_SANITIZERS)
  message(WARNING "the C compiler cannot build with -fsanitize=address,undefined: *_asan tests NOT registered")
endif()

find_program(VALGRIND valgrind)
if(NOT VALGRIND)
  message(WARNING "valgrind not found: *_valgrind tests NOT registered")
endif()

# kw_plain_executable(NAME src...): NAME linked against the shared library, with the warnings.
function(kw_plain_executable name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${KW_WARNINGS})
  target_link_libraries(${name} PRIVATE knotwork::knotwork m)
endfunction()

# kw_abi_executable(NAME src...): the plain executable NAME and, if possible, NAME_asan.
function(kw_abi_executable name)
  kw_plain_executable(${name} ${ARGN})
  if(KW_HAVE_SANITIZERS)
    add_executable(${name}_asan ${ARGN})
    target_compile_options(${name}_asan PRIVATE ${KW_WARNINGS} ${KW_SANITIZE})
    target_link_options(${name}_asan PRIVATE ${KW_SANITIZE})
    target_link_libraries(${name}_asan PRIVATE knotwork::knotwork m)
  endif()
endfunction()

# kw_abi_test(TEST EXE [args...]): TEST on the plain build, TEST_asan, TEST_valgrind.
function(kw_abi_test test exe)
  add_test(NAME ${test} COMMAND ${exe} ${ARGN})
  set_tests_properties(${test} PROPERTIES LABELS "abi" TIMEOUT 60)
  if(KW_HAVE_SANITIZERS)
    add_test(NAME ${test}_asan COMMAND ${exe}_asan ${ARGN})
    set_tests_properties(${test}_asan PROPERTIES LABELS "abi;asan" TIMEOUT 60
                         ENVIRONMENT "${KW_ASAN_ENV}")
  endif()
  if(VALGRIND)
    add_test(NAME ${test}_valgrind
             COMMAND ${VALGRIND} --quiet --error-exitcode=1 --leak-check=full
                     --errors-for-leak-kinds=definite --show-leak-kinds=definite
                     $<TARGET_FILE:${exe}> ${ARGN})
    set_tests_properties(${test}_valgrind PROPERTIES LABELS "abi;valgrind" TIMEOUT 120
                         ENVIRONMENT "RUST_BACKTRACE=0")
  endif()
endfunction()

# --- 1. header ------------------------------------------------------------------------------
# Compile tests: a build failure fails the whole build; the run checks they link and work.
kw_plain_executable(abi_header_c11 header_c11.c)
kw_plain_executable(abi_header_cxx17 header_cxx17.cpp)
kw_plain_executable(abi_header_twice header_twice_a.c header_twice_b.cpp)
kw_plain_executable(abi_header_twice_c header_twice_a.c header_twice_c.c)
# Stricter than KW_WARNINGS, as some users build: the header must stay clean there too.
target_compile_options(abi_header_c11 PRIVATE -Wstrict-prototypes -Wmissing-prototypes
                       -Wredundant-decls -Wundef -Wshadow -Wc++-compat)
target_compile_options(abi_header_cxx17 PRIVATE -Wold-style-cast -Wzero-as-null-pointer-constant
                       -Wredundant-decls -Wundef -Wshadow -Wuseless-cast)
foreach(t abi_header_c11 abi_header_cxx17 abi_header_twice abi_header_twice_c)
  add_test(NAME ${t} COMMAND ${t})
  set_tests_properties(${t} PROPERTIES LABELS "abi;header" TIMEOUT 30)
endforeach()

kw_abi_executable(abi_version test_version.c)
kw_abi_test(abi_version abi_version)

# --- 2. one test per bad-input rule -------------------------------------------------------------
# The rules are the RULE(name) lines of the table in test_errors.c.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             "${CMAKE_CURRENT_SOURCE_DIR}/test_errors.c")
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/test_errors.c" _rule_lines
     REGEX "^    RULE\\([a-z0-9_]+\\),$")
set(KW_ERROR_RULES "")
foreach(line IN LISTS _rule_lines)
  string(REGEX REPLACE "^    RULE\\(([a-z0-9_]+)\\),$" "\\1" rule "${line}")
  list(APPEND KW_ERROR_RULES ${rule})
endforeach()
list(LENGTH KW_ERROR_RULES _n_rules)
if(_n_rules LESS 30)
  message(FATAL_ERROR "found only ${_n_rules} RULE(...) lines in test_errors.c")
endif()

kw_abi_executable(abi_errors test_errors.c)
foreach(rule IN LISTS KW_ERROR_RULES)
  kw_abi_test(abi_errors_${rule} abi_errors ${rule})
endforeach()
# The registered list equals the compiled table (catches a stale configure or a rule missed by
# the regex), and an unknown rule name fails.
string(REPLACE ";" "," _rules_csv "${KW_ERROR_RULES}")
add_test(NAME abi_errors_rule_table
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:abi_errors> "-DRULES=${_rules_csv}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_rule_table.cmake")
add_test(NAME abi_errors_unknown_rule COMMAND abi_errors no_such_rule)
set_tests_properties(abi_errors_unknown_rule PROPERTIES WILL_FAIL TRUE)
set_tests_properties(abi_errors_rule_table abi_errors_unknown_rule PROPERTIES LABELS "abi")

kw_abi_executable(abi_lifecycle test_lifecycle.c)
kw_abi_test(abi_lifecycle abi_lifecycle)

kw_abi_executable(abi_ops_lifecycle test_ops_lifecycle.c)
kw_abi_test(abi_ops_lifecycle abi_ops_lifecycle)

kw_abi_executable(abi_bezier_lifecycle test_bezier_lifecycle.c)
kw_abi_test(abi_bezier_lifecycle abi_bezier_lifecycle)

kw_abi_executable(abi_subdiv_lifecycle test_subdiv_lifecycle.c)
kw_abi_test(abi_subdiv_lifecycle abi_subdiv_lifecycle)

# Random meshes, valid or not, through every subdivision entry point (no panic, no partial
# write, finite results); fewer under valgrind.
kw_abi_executable(abi_subdiv_fuzz test_subdiv_fuzz.c)
add_test(NAME abi_subdiv_fuzz COMMAND abi_subdiv_fuzz 400)
set_tests_properties(abi_subdiv_fuzz PROPERTIES LABELS "abi" TIMEOUT 120)
if(KW_HAVE_SANITIZERS)
  add_test(NAME abi_subdiv_fuzz_asan COMMAND abi_subdiv_fuzz_asan 150)
  set_tests_properties(abi_subdiv_fuzz_asan PROPERTIES LABELS "abi;asan" TIMEOUT 120
                       ENVIRONMENT "${KW_ASAN_ENV}")
endif()
if(VALGRIND)
  add_test(NAME abi_subdiv_fuzz_valgrind
           COMMAND ${VALGRIND} --quiet --error-exitcode=1 --leak-check=full
                   --errors-for-leak-kinds=definite --show-leak-kinds=definite
                   $<TARGET_FILE:abi_subdiv_fuzz> 40)
  set_tests_properties(abi_subdiv_fuzz_valgrind PROPERTIES LABELS "abi;valgrind" TIMEOUT 300
                       ENVIRONMENT "RUST_BACKTRACE=0")
endif()

find_package(Threads REQUIRED)
kw_abi_executable(abi_threads test_threads.c)
target_link_libraries(abi_threads PRIVATE Threads::Threads)
if(KW_HAVE_SANITIZERS)
  target_link_libraries(abi_threads_asan PRIVATE Threads::Threads)
endif()
kw_abi_test(abi_threads abi_threads)

# --- 4. exact math ---------------------------------------------------------------------------------
kw_abi_executable(abi_exact_math test_exact_math.c)
kw_abi_test(abi_exact_math abi_exact_math)

# --- 5. linking and consuming the installed package ----------------------------------------------
# The happy path against the static library; the check script also verifies that the binary
# does not need libknotwork.so.
add_executable(abi_static_link test_lifecycle.c)
target_compile_options(abi_static_link PRIVATE ${KW_WARNINGS})
target_link_libraries(abi_static_link PRIVATE knotwork::knotwork_static m)
find_program(READELF readelf)
add_test(NAME abi_static_link
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:abi_static_link> "-DREADELF=${READELF}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_static.cmake")

add_test(NAME abi_consumer_cmake
         COMMAND ${CMAKE_COMMAND}
                 "-DSOURCE_DIR=${KW_EXAMPLES_DIR}/cmake_consumer"
                 "-DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_cmake"
                 "-DPREFIX=${KW_PREFIX}"
                 "-DGENERATOR=${CMAKE_GENERATOR}"
                 "-DC_COMPILER=${CMAKE_C_COMPILER}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_cmake_consumer.cmake")

find_program(PKG_CONFIG_EXECUTABLE pkg-config)
if(PKG_CONFIG_EXECUTABLE)
  add_test(NAME abi_consumer_pkgconfig
           COMMAND ${CMAKE_COMMAND}
                   "-DSOURCE=${KW_EXAMPLES_DIR}/pkgconfig_consumer/main.c"
                   "-DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_pkgconfig"
                   "-DPREFIX=${KW_PREFIX}"
                   "-DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE}"
                   "-DC_COMPILER=${CMAKE_C_COMPILER}"
                   "-DVERSION=${knotwork_VERSION}"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_pkgconfig_consumer.cmake")
  set_tests_properties(abi_consumer_pkgconfig PROPERTIES LABELS "abi;consumer" TIMEOUT 120)
else()
  message(WARNING "pkg-config not found: abi_consumer_pkgconfig NOT registered")
endif()
set_tests_properties(abi_static_link PROPERTIES LABELS "abi" TIMEOUT 60)
set_tests_properties(abi_consumer_cmake PROPERTIES LABELS "abi;consumer" TIMEOUT 120)
