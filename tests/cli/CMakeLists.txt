# Bad input must be refused with a message naming the file, key and value, and a non-zero exit.
# Each case: a scenario (or a --set) and a regular expression the error message must match.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
function(regolith_bad_input name regex)
  add_test(NAME cli.${name} COMMAND bash ${EXPECT} $<TARGET_FILE:regolith> "${regex}" ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
endfunction()

set(B ${CMAKE_CURRENT_SOURCE_DIR}/bad)
regolith_bad_input(malformed_toml "malformed\\.toml: malformed TOML: line 1" validate ${B}/malformed.toml)
regolith_bad_input(unknown_key "unknown_key\\.toml: key 'simulation\\.durration' = 2: unknown key" validate ${B}/unknown_key.toml)
regolith_bad_input(negative_radius "negative_radius\\.toml: key 'grains\\.list\\.0\\.radius' = -0\\.001: must be > 0" validate ${B}/negative_radius.toml)
regolith_bad_input(restitution_out_of_range "restitution\\.toml: key 'materials\\.glass\\.restitution_normal' = 1\\.5: must lie in \\(0, 1\\]" validate ${B}/restitution.toml)
regolith_bad_input(time_step_too_large "dt_too_large\\.toml: key 'timestep\\.dt' = 1e-05: .*only [0-9.]+ steps" validate ${B}/dt_too_large.toml)
regolith_bad_input(initial_overlap "overlap\\.toml: key 'grains': grains 0 and 1 overlap" run ${B}/overlap.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_overlap)
regolith_bad_input(set_unknown_key "base\\.toml: key 'contact\\.rollin' = 'sds': unknown key" validate ${CMAKE_CURRENT_SOURCE_DIR}/base.toml --set contact.rollin=sds)
regolith_bad_input(unknown_model "key 'contact\\.rolling' = 'springy': unknown rolling model \\(known: none, sds, kinetic\\)" validate ${CMAKE_CURRENT_SOURCE_DIR}/base.toml --set contact.rolling=springy)
regolith_bad_input(missing_file "scenario: File does not exist" validate ${B}/no_such_file.toml)
regolith_bad_input(unstable_run "unstable at t = .*maximum overlap .*last good checkpoint is kept" run ${B}/unstable.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_unstable)
set_tests_properties(cli.unstable_run PROPERTIES ENVIRONMENT "EXPECT_FILE=${CMAKE_CURRENT_BINARY_DIR}/out_unstable/unstable_checkpoint.h5")

add_test(NAME cli.bundled_scenarios_validate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_scenarios.sh $<TARGET_FILE:regolith>
                 ${CMAKE_SOURCE_DIR}/scenarios)
set_tests_properties(cli.bundled_scenarios_validate PROPERTIES LABELS "cli")
