# Bad input must be refused with a message naming the file, key and value, and a non-zero exit.
# Each case: a scenario (or a --set) and a regular expression the error message must match.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
function(regolith_bad_input name regex)
  add_test(NAME cli.${name} COMMAND bash ${EXPECT} $<TARGET_FILE:regolith> "${regex}" ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
endfunction()
