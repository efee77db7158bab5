# The C snippet in README.md is compiled and run, so the documentation cannot drift from the API.
set(_readme "${CMAKE_CURRENT_SOURCE_DIR}/../../README.md")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_readme}")
file(READ "${_readme}" _text)
string(REGEX MATCH "```c\n([^`]*)```" _block "${_text}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "README.md has no ```c code block")
endif()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/readme_snippet.c" "${CMAKE_MATCH_1}")
add_executable(readme_snippet "${CMAKE_CURRENT_BINARY_DIR}/readme_snippet.c")
target_compile_options(readme_snippet PRIVATE ${KW_WARNINGS})
target_link_libraries(readme_snippet PRIVATE knotwork::knotwork m)
add_test(NAME readme_c_snippet COMMAND readme_snippet)
# The snippet prints the midpoint of a unit quarter circle; its radius must be 1.
set_tests_properties(readme_c_snippet PROPERTIES
  PASS_REGULAR_EXPRESSION "\\(radius (1|0\\.99999999999999|1\\.0000000000000)[0-9]*\\)")
