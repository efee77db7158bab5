# cmake -DEXE=test_errors -DRULES=a,b,c -P check_rule_table.cmake
# Fails unless `EXE --list` prints exactly the rules registered at configure time.
execute_process(COMMAND "${EXE}" --list RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --list failed (${rc})")
endif()
string(STRIP "${out}" out)
string(REPLACE "\n" "," listed "${out}")
if(NOT listed STREQUAL RULES)
  message(FATAL_ERROR "rule table and registered tests differ (re-run cmake?)\n"
                      "  compiled:   ${listed}\n  registered: ${RULES}")
endif()
message(STATUS "rule table matches the registered tests")
