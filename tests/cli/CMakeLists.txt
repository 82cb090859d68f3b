# Bad input must be refused with exactly the documented exit code (2 bad input, 3 a run that went
# unstable; a crash such as 134 or 139 fails) and a message that names the file, the key and the
# value. Each case: the exit code, a regular expression the message must match, the arguments.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
function(regolith_bad_input name rc regex)
  add_test(NAME cli.${name} COMMAND bash ${EXPECT} $<TARGET_FILE:regolith> "${regex}" ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli" ENVIRONMENT "EXPECT_RC=${rc}")
endfunction()

# Exit code 2 (InputError).
function(regolith_input_error name regex)
  regolith_bad_input(${name} 2 "${regex}" ${ARGN})
endfunction()

set(B ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set(BASE ${CMAKE_CURRENT_SOURCE_DIR}/base.toml)
regolith_input_error(malformed_toml "malformed\\.toml: malformed TOML: line 1" validate ${B}/malformed.toml)
regolith_input_error(unknown_key "unknown_key\\.toml: key 'simulation\\.durration' = 2: unknown key" validate ${B}/unknown_key.toml)
regolith_input_error(negative_radius "negative_radius\\.toml: key 'grains\\.list\\.0\\.radius' = -0\\.001: must be > 0" validate ${B}/negative_radius.toml)
regolith_input_error(restitution_out_of_range "restitution\\.toml: key 'materials\\.glass\\.restitution_normal' = 1\\.5: must lie in \\(0, 1\\]" validate ${B}/restitution.toml)
regolith_input_error(time_step_too_large "dt_too_large\\.toml: key 'timestep\\.dt' = 1e-05: .*only [0-9.]+ steps" validate ${B}/dt_too_large.toml)
regolith_input_error(initial_overlap "overlap\\.toml: key 'grains': grains 0 and 1 overlap" run ${B}/overlap.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_overlap)
regolith_input_error(set_unknown_key "base\\.toml: key 'contact\\.rollin' = 'sds': unknown key" validate ${BASE} --set contact.rollin=sds)
regolith_input_error(unknown_model "base\\.toml: key 'contact\\.rolling' = 'springy': unknown rolling model \\(known: [^)]*sds[^)]*\\)" validate ${BASE} --set contact.rolling=springy)
# refused by the command line itself (CLI11), with exit code 2 as any bad input
regolith_input_error(missing_file "scenario: File does not exist: .*bad/no_such_file\\.toml" validate ${B}/no_such_file.toml)
regolith_input_error(unknown_option "The following argument was not expected: --bogus" validate ${BASE} --bogus)
regolith_input_error(open_mesh_mass "open_mesh_density\\.toml: key 'bodies\\.0\\.density' = 1000.*mass properties need closed meshes, but wall 'plate' .*is open: 44 boundary edges" validate ${B}/open_mesh_density.toml)
regolith_input_error(unknown_body "unknown_body\\.toml: key 'walls\\.1\\.body' = 'nobody': no \\[\\[bodies\\]\\] entry" validate ${B}/unknown_body.toml)
regolith_input_error(missing_mesh "missing_mesh\\.toml: key 'walls\\.1\\.file' = \"geometry/no_such_mesh\\.stl\": no such mesh file" validate ${B}/missing_mesh.toml)
regolith_input_error(degenerate_mesh "degenerate_mesh\\.toml: key 'walls\\.1\\.file' = \"degenerate\\.obj\": .*degenerate\\.obj: triangle 2 .*line 9.* is degenerate" validate ${B}/degenerate_mesh.toml)
regolith_input_error(impossible_inertia "bad_inertia\\.toml: key 'bodies\\.0\\.principal_moments' = .*no rigid body has these moments" validate ${B}/bad_inertia.toml)
regolith_input_error(body_collisions_shape "body_collisions_disk\\.toml: key 'simulation\\.body_collisions' = true: .*wall 'odd' of a body is neither" validate ${B}/body_collisions_disk.toml)
regolith_input_error(grain_inside_mesh "grain_inside_mesh\\.toml: key 'grains': grain 0 lies inside the closed mesh of wall 'box'" run ${B}/grain_inside_mesh.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_inside)

# Exit code 3: the run went unstable. The message gives the time, the overlap and the checkpoint
# kept (the scenario's file is named in the run's first line), and the checkpoint must exist.
regolith_bad_input(unstable_run 3 "scenario 'unstable' \\(.*bad/unstable\\.toml\\).*unstable at t = .*maximum overlap is 10\\.9306% of a grain radius \\(bound 10%; the deepest: grain id 0 .* and grain id 1 .*, centres 0\\.00189069 m apart\\).*last good checkpoint is kept: .*out_unstable/unstable_checkpoint\\.h5" run ${B}/unstable.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_unstable)
set_tests_properties(cli.unstable_run PROPERTIES ENVIRONMENT "EXPECT_RC=3;EXPECT_FILE=${CMAKE_CURRENT_BINARY_DIR}/out_unstable/unstable_checkpoint.h5")

# More bad input, each one key broken with --set (or in a file of bad/): not-a-number and
# infinite numbers, which TOML allows; out-of-range values; unknown names; wrong types and shapes.
# The unknown sub-model cases ask only that the list of known names holds one long-standing
# name, so that registering a sub-model does not break them.
regolith_input_error(nan_in_vector "base\\.toml: key 'simulation\\.gravity' = \\[ +0, +0, +nan \\]: must be an array of finite numbers" validate ${BASE} --set "simulation.gravity=[0,0,nan]")
regolith_input_error(nan_position "base\\.toml: key 'grains\\.list\\.0\\.position' = \\[ +0, +0, +nan \\]: must be an array of finite numbers" validate ${BASE} --set "grains.list.0.position=[0,0,nan]")
regolith_input_error(nan_number "base\\.toml: key 'materials\\.glass\\.friction_static' = nan: must be a finite number" validate ${BASE} --set materials.glass.friction_static=nan)
regolith_input_error(infinite_duration "base\\.toml: key 'simulation\\.duration' = inf: must be a finite number" validate ${BASE} --set simulation.duration=inf)
regolith_input_error(infinite_density "base\\.toml: key 'materials\\.glass\\.density' = inf: must be a finite number" validate ${BASE} --set materials.glass.density=inf)
regolith_input_error(infinite_k_n "base\\.toml: key 'contact\\.k_n' = inf: must be a finite number or \"auto\"" validate ${BASE} --set contact.k_n=inf)
regolith_input_error(negative_dt "base\\.toml: key 'timestep\\.dt' = -0\\.5: must be > 0 \\(s\\) or \"auto\"" validate ${BASE} --set timestep.dt=-0.5)
regolith_input_error(unknown_twisting_model "base\\.toml: key 'contact\\.twisting' = 'springy': unknown twisting model \\(known: [^)]*kinetic[^)]*\\)" validate ${BASE} --set contact.twisting=springy)
regolith_input_error(unknown_tangential_model "base\\.toml: key 'contact\\.tangential' = 'coulomb': unknown tangential model \\(known: [^)]*linear_history[^)]*\\)" validate ${BASE} --set contact.tangential=coulomb)
regolith_input_error(unknown_normal_model "base\\.toml: key 'contact\\.normal' = 'springy': unknown normal model \\(known: [^)]*hooke[^)]*\\)" validate ${BASE} --set contact.normal=springy)
regolith_input_error(steps_per_contact_below_one "base\\.toml: key 'timestep\\.steps_per_contact' = 0\\.5: must be >= 1" validate ${BASE} --set timestep.steps_per_contact=0.5)
regolith_input_error(min_steps_per_contact_below_one "base\\.toml: key 'timestep\\.min_steps_per_contact' = 0: must be >= 1" validate ${BASE} --set timestep.min_steps_per_contact=0)
regolith_input_error(negative_bed_height "base\\.toml: key 'timestep\\.bed_height' = -1: must be >= 0 \\(m\\)" validate ${BASE} --set timestep.bed_height=-1)
regolith_input_error(negative_unload_time "tagsam_quick\\.toml: key 'grains\\.bed\\.settle\\.unload_time' = -1: must be >= 0 \\(s; 0 = automatic\\)" validate ${CMAKE_SOURCE_DIR}/scenarios/tagsam_quick.toml --set grains.bed.settle.unload_time=-1)
regolith_input_error(wall_unknown_material "base\\.toml: key 'walls\\.0\\.material' = \"sand\": unknown material \\(defined: glass\\)" validate ${BASE} --set walls.0.material=sand)
regolith_input_error(wall_unknown_type "base\\.toml: key 'walls\\.0\\.type' = 'sphere': must be one of \"plane\", " validate ${BASE} --set walls.0.type=sphere)
regolith_input_error(duplicate_wall_names "duplicate_walls\\.toml: key 'walls\\.1\\.name' = floor: another wall has this name" validate ${B}/duplicate_walls.toml)
regolith_input_error(mesh_unknown_format "base\\.toml: key 'walls\\.0\\.file' = \"bad/malformed\\.toml\": .*malformed\\.toml: unknown mesh format '\\.toml' \\(expected \\.obj or \\.stl\\)" validate ${BASE} --set "walls=[{name=\"m\", type=\"mesh\", file=\"bad/malformed.toml\", material=\"glass\"}]")
regolith_input_error(unknown_top_level_table "unknown_table\\.toml: key 'contacts' = .*: unknown key" validate ${B}/unknown_table.toml)
regolith_input_error(vector_too_short "base\\.toml: key 'walls\\.0\\.normal' = \\[ 0, 1 \\]: must be an array of 3 numbers" validate ${BASE} --set "walls.0.normal=[0,1]")
regolith_input_error(vector_too_long "base\\.toml: key 'simulation\\.gravity' = \\[ 0, 0, -9\\.8.*, 1 \\]: must be an array of 3 numbers" validate ${BASE} --set "simulation.gravity=[0,0,-9.81,1]")
regolith_input_error(string_for_number "base\\.toml: key 'simulation\\.duration' = 'long': must be a number" validate ${BASE} --set "simulation.duration=\"long\"")
regolith_input_error(float_for_integer "base\\.toml: key 'simulation\\.threads' = 2\\.0: must be an integer" validate ${BASE} --set simulation.threads=2.0)
regolith_input_error(joint_unknown_body "base\\.toml: key 'joints\\.0\\.body_b' = 'head': no \\[\\[bodies\\]\\] entry has this name" validate ${BASE} --set "joints=[{type=\"prismatic\", body_b=\"head\", anchor=[0,0,0]}]")
# [[bodies]] preset = "NAME" (assets/bodies/NAME.toml): an unknown preset names those there, an
# unknown shape the preset's shapes; the preset's walls need a scenario material.
regolith_input_error(unknown_body_preset "base\\.toml: key 'bodies\\.0\\.preset' = \"tagsam_hed\": no such body preset in assets/bodies \\(.*presets: [^)]*osiris_rex, tagsam_head\\) \\(did you mean 'tagsam_head'\\?\\)" validate ${BASE} --set "bodies=[{name=\"head\", preset=\"tagsam_hed\", material=\"glass\"}]")
regolith_input_error(unknown_body_preset_shape "base\\.toml: key 'bodies\\.0\\.shape' = 'meshy': the preset \"tagsam_head\" \\(.*tagsam_head\\.toml\\) has no such shape \\(shapes: mesh, primitives\\)" validate ${BASE} --set "bodies=[{name=\"head\", preset=\"tagsam_head\", shape=\"meshy\", material=\"glass\"}]")
# A lander on a rigid floor (scenarios/mascot_rigid_floor.toml): attitudes, the floor, no grains.
set(FLOOR ${CMAKE_SOURCE_DIR}/scenarios/mascot_rigid_floor.toml)
regolith_input_error(unknown_attitude "mascot_rigid_floor\\.toml: key 'bodies\\.0\\.attitude' = 'sideways': the preset \"mascot\" \\(.*mascot\\.toml\\) has no such attitude \\(attitudes: corner, edge_parallel, edge_perpendicular, flat\\)" validate ${FLOOR} --set bodies.0.attitude=sideways)
regolith_input_error(attitude_and_rotation "mascot_rigid_floor\\.toml: key 'bodies\\.0\\.attitude' = 'edge_perpendicular': give attitude or rotation_axis and rotation_angle, not both" validate ${FLOOR} --set bodies.0.rotation_angle=0.5)
regolith_input_error(floor_only_dt_auto "mascot_rigid_floor\\.toml: key 'timestep\\.dt' = \"auto\": a run without grains derives no time step: give dt in s" validate ${FLOOR} --set timestep.dt=auto)
regolith_input_error(body_contact_moving_plane "mascot_rigid_floor\\.toml: key 'walls\\.0\\.body_contact' = true: a plane that stops bodies must be fixed" validate ${FLOOR} --set "walls.0.motion={type=\"constant_velocity\", velocity=[0.0, 0.0, 0.1]}")
regolith_input_error(body_k_n_without_contact "mascot_rigid_floor\\.toml: key 'walls\\.0\\.body_k_n' = 0: is for a plane with body_contact = true" validate ${FLOOR} --set walls.0.body_contact=false --set walls.0.body_k_n=0)

regolith_input_error(body_preset_without_material "base\\.toml: key 'bodies\\.0\\.material': is required: the \\[materials\\] entry of the preset's walls \\(preset \"tagsam_head\"\\)" validate ${BASE} --set "bodies=[{name=\"head\", preset=\"tagsam_head\"}]")
regolith_input_error(body_preset_unknown_material "base\\.toml: key 'bodies\\.0\\.material' = \"aluminium\": unknown material \\(defined: glass\\)" validate ${BASE} --set "bodies=[{name=\"head\", preset=\"tagsam_head\", material=\"aluminium\"}]")
regolith_input_error(set_without_value "--set contactk_n: expected key=value" validate ${BASE} --set contactk_n)
# [periodic]: bounds in order, only the axes x, y, z, and a box at least twice the interaction
# range (base.toml: 1 mm grains, skin 0.2 mm: 2 x (2 x 0.001 + 0.0002) = 0.0044 m)
regolith_input_error(periodic_bounds_reversed "base\\.toml: key 'periodic\\.x' = \\[ 0\\.01, -0\\.01 \\]: must be \\[lo, hi\\] with lo < hi" validate ${BASE} --set "periodic.x=[0.01,-0.01]")
regolith_input_error(periodic_unknown_axis "base\\.toml: key 'periodic\\.w' = .*unknown key" validate ${BASE} --set "periodic.w=[0,1]")
# [periodic] follow names a dynamic body; fresh_bed needs follow and planes across the periodic axes
set(BOUNCES ${CMAKE_SOURCE_DIR}/scenarios/mascot_bounces.toml)
regolith_input_error(periodic_follow_unknown_body "mascot_bounces\\.toml: key 'periodic\\.follow' = 'lander': no dynamic \\[\\[bodies\\]\\] entry has this name" validate ${BOUNCES} --set "periodic.follow=\"lander\"")
regolith_input_error(periodic_fresh_bed_tilted_floor "mascot_bounces\\.toml: key 'periodic\\.fresh_bed' = true: needs every wall that is no body's to be a fixed plane whose normal lies across the periodic axes .*wall 'floor' is not" validate ${BOUNCES} --set "walls.0.normal=[0.6,0,0.8]")
regolith_input_error(periodic_box_too_small "base\\.toml: key 'periodic\\.y' = \\[-0\\.002, 0\\.002\\]: the box is 0\\.004 m long along y, less than twice the interaction range .* = 0\\.0044 m\\): a grain would meet two images of another" validate ${BASE} --set "periodic.y=[-0.002,0.002]")
regolith_input_error(set_index_out_of_range "base\\.toml: key 'grains\\.list\\.5\\.radius' = 1: index 5 is out of range" validate ${BASE} --set grains.list.5.radius=1)

# The checker itself: a program that prints a matching message and then crashes (exit 134) must
# fail it, and so must a case that does not say which exit code it expects.
add_test(NAME cli.expect_error_fails_on_a_crash
         COMMAND bash ${EXPECT} bash "error: crashed" ${CMAKE_CURRENT_SOURCE_DIR}/crash.sh crashed)
set_tests_properties(cli.expect_error_fails_on_a_crash PROPERTIES LABELS "cli" WILL_FAIL TRUE
                     ENVIRONMENT "EXPECT_RC=2")
add_test(NAME cli.expect_error_needs_the_exit_code
         COMMAND bash ${EXPECT} $<TARGET_FILE:regolith> "File does not exist" validate ${B}/no_such_file.toml)
set_tests_properties(cli.expect_error_needs_the_exit_code PROPERTIES LABELS "cli" WILL_FAIL TRUE)

# --set in its success path: the overridden values reach what `validate` derives. With
# contact.k_n = auto and v_max = 2 m/s, and the glass preset's density overridden to 5000:
# m = 5000 x 4/3 pi (1e-3)^3 = 2.0944e-5 kg, x_max = 0.01 x 1e-3 m, k_n = m (2 / 1e-5)^2
# = 837758 N/m (Eq. 1.13); t_c = pi sqrt((m / 2) / k_n) = pi sqrt(1.25e-11) = 1.11072e-5 s,
# dt = t_c / 30 = 3.7024e-7 s, 0.01 s / dt = 27009 steps.
set(EXPECT_OUTPUT ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.sh)
add_test(NAME cli.set_reaches_the_derived_values
         COMMAND bash ${EXPECT_OUTPUT} $<TARGET_FILE:regolith> validate ${BASE}
                 --set contact.k_n=auto --set timestep.dt=auto --set timestep.v_max=2
                 --set materials.glass.density=5000 --
                 "k_n += 837758 N/m \\(derived\\)" "Eq\\. 1\\.13 \\(kinetic\\) += 837758 N/m, v_max = 2 m/s"
                 "typical grain mass += 2\\.0944e-05 kg" "shortest contact += 1\\.11072e-05 s"
                 "dt += 3\\.7024e-07 s \\(derived\\)" "steps for the run += 27009")
set_tests_properties(cli.set_reaches_the_derived_values PROPERTIES LABELS "cli")

# Grain files (grains.file): each case reads a bad file beside base.toml through --set.
regolith_input_error(grains_missing_file "base\\.toml: key 'grains\\.file' = \"bad/no_such_bed\\.csv\": no such grain file" validate ${BASE} --set grains.file=bad/no_such_bed.csv)
regolith_input_error(grains_unknown_extension "base\\.toml: key 'grains\\.file' = \"bad/grains_bed\\.txt\": .*grains_bed\\.txt: unknown extension \"\\.txt\": grain files are \\.csv .* or \\.data" validate ${BASE} --set grains.file=bad/grains_bed.txt)
regolith_input_error(grains_missing_column "base\\.toml: key 'grains\\.file' = \"bad/grains_missing_column\\.csv\": .*grains_missing_column\\.csv: line 1: the header has no column \"density\" \\(required: x, y, z, radius, density\\)" validate ${BASE} --set grains.file=bad/grains_missing_column.csv)
regolith_input_error(grains_not_a_number "base\\.toml: key 'grains\\.file' = \"bad/grains_not_a_number\\.csv\": .*grains_not_a_number\\.csv: line 3, column 4 \\(radius\\): \"abc\" is not a number" validate ${BASE} --set grains.file=bad/grains_not_a_number.csv)
regolith_input_error(grains_negative_radius "base\\.toml: key 'grains\\.file' = \"bad/grains_negative_radius\\.csv\": .*grains_negative_radius\\.csv: line 2, column 4 \\(radius\\) = -1e-3: must be > 0 \\(m\\)" validate ${BASE} --set grains.file=bad/grains_negative_radius.csv)
regolith_input_error(grains_zero_density "base\\.toml: key 'grains\\.file' = \"bad/grains_zero_density\\.csv\": .*grains_zero_density\\.csv: line 2, column 5 \\(density\\) = 0: must be > 0 \\(kg/m\\^3\\)" validate ${BASE} --set grains.file=bad/grains_zero_density.csv)
regolith_input_error(grains_not_finite "base\\.toml: key 'grains\\.file' = \"bad/grains_nan\\.csv\": .*grains_nan\\.csv: line 2, column 2 \\(y\\) = nan: must be a finite number" validate ${BASE} --set grains.file=bad/grains_nan.csv)
regolith_input_error(grains_count_mismatch "base\\.toml: key 'grains\\.file' = \"bad/grains_count\\.data\": .*grains_count\\.data: line 10: the header says 4 atoms, but the Atoms section has 3 lines" validate ${BASE} --set grains.file=bad/grains_count.data --set grains.file_material=glass)
regolith_input_error(grains_duplicate_id "base\\.toml: key 'grains\\.file' = \"bad/grains_duplicate_id\\.data\": .*grains_duplicate_id\\.data: line 10, column 1 \\(atom-ID\\) = 2: duplicate id \\(first on line 9\\)" validate ${BASE} --set grains.file=bad/grains_duplicate_id.data --set grains.file_material=glass)
regolith_input_error(grains_inverted_box "base\\.toml: key 'grains\\.file' = \"bad/grains_inverted_box\\.data\": .*grains_inverted_box\\.data: line 4: 'xlo xhi' = 0\\.1 0\\.0: the upper bound must exceed the lower" validate ${BASE} --set grains.file=bad/grains_inverted_box.data --set grains.file_material=glass)
regolith_input_error(grains_no_material "base\\.toml: key 'grains\\.file' = 'bad/grains_ok\\.data': give grains\\.file_material = \"NAME\" \\(every grain\\) or grains\\.file_types" validate ${BASE} --set grains.file=bad/grains_ok.data)
regolith_input_error(grains_unknown_material "base\\.toml: key 'grains\\.file_material' = \"sand\": unknown material \\(defined: glass\\)" validate ${BASE} --set grains.file=bad/grains_ok.data --set grains.file_material=sand)
regolith_input_error(grains_overlap "base\\.toml: key 'grains': grains 0 and 1 overlap by 0\\.0005 m" run ${BASE} --set grains.file=bad/grains_overlap.csv --out ${CMAKE_CURRENT_BINARY_DIR}/out_grains_overlap)
regolith_input_error(export_unknown_extension "/out\\.xyz: unknown extension \"\\.xyz\"" export-bed ${BASE} ${CMAKE_CURRENT_BINARY_DIR}/out.xyz)

add_test(NAME cli.grain_files_export_and_bench
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/grain_files.sh $<TARGET_FILE:regolith>
                 ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/bench/cases
                 ${CMAKE_CURRENT_BINARY_DIR}/grain_files)
set_tests_properties(cli.grain_files_export_and_bench PROPERTIES LABELS "cli")

add_test(NAME cli.bench_cases_validate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_scenarios.sh $<TARGET_FILE:regolith>
                 ${CMAKE_SOURCE_DIR}/tests/bench/cases)
set_tests_properties(cli.bench_cases_validate PROPERTIES LABELS "cli")

add_test(NAME cli.bundled_scenarios_validate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_scenarios.sh $<TARGET_FILE:regolith>
                 ${CMAKE_SOURCE_DIR}/scenarios)
set_tests_properties(cli.bundled_scenarios_validate PROPERTIES LABELS "cli")

# Contact sub-models: Hertz-Mindlin needs each material's Young's modulus, and in range.
regolith_input_error(hertz_without_modulus "base\\.toml: key 'materials\\.glass\\.youngs_modulus'.*required \\(Pa, > 0\\) by normal = \"hertz\"" validate ${BASE} --set contact.normal=hertz)
regolith_input_error(poisson_out_of_range "base\\.toml: key 'materials\\.glass\\.poisson_ratio' = 0\\.(7|6999+[0-9]*): must lie in \\(-1, 0\\.5\\]" validate ${BASE} --set materials.glass.poisson_ratio=0.7)
regolith_input_error(negative_cohesion "base\\.toml: key 'materials\\.glass\\.cohesion' = -5: must be >= 0 \\(Pa\\)" validate ${BASE} --set materials.glass.cohesion=-5)
regolith_input_error(group_motion "group_motion\\.toml: key 'walls\\.1\\.motion': the walls of group \"box\" are one surface and must move alike, but wall 'floor' moves otherwise" validate ${B}/group_motion.toml)

# Usage errors of the command line: the word typed, the file or folder given, named.
regolith_input_error(unknown_command "unknown command 'frobnicate' \\(known: run, validate, bench, export-bed" frobnicate ${BASE})
regolith_input_error(command_typo "unknown command 'valdate' .* \\(did you mean 'validate'\\?\\)" valdate ${BASE})
regolith_input_error(scenario_is_a_folder "scenario: File is actually a directory: .*tests/cli/bad" validate ${B})
regolith_input_error(out_is_a_file "--out .*/base\\.toml: exists and is not a folder" run ${BASE} --out ${BASE})
regolith_input_error(out_cannot_be_created "--out /proc/regolith_out: cannot create the folder" run ${BASE} --out /proc/regolith_out)
regolith_input_error(out_not_writable "--out /proc/self: cannot write in the folder" run ${BASE} --out /proc/self)
regolith_input_error(export_into_a_folder "/bad: is a folder; give the grain file to write" export-bed ${BASE} ${B})
regolith_input_error(run_threads_zero "--threads: Value 0 not in range 1 to 1024" run ${BASE} --threads 0 --out ${CMAKE_CURRENT_BINARY_DIR}/out_threads)
regolith_input_error(bench_threads_zero "--threads: Value 0 not in range 1 to 1024" bench --threads 0)
regolith_input_error(export_threads_negative "--threads: Value -2 not in range 1 to 1024" export-bed ${BASE} ${CMAKE_CURRENT_BINARY_DIR}/t.csv --threads -2)
regolith_input_error(threads_key_zero "base\\.toml: key 'simulation\\.threads' = 0: must lie in \\[1, 1024\\]" validate ${BASE} --set simulation.threads=0)
regolith_input_error(threads_key_wraps "base\\.toml: key 'simulation\\.threads' = 4294967297: must lie in \\[1, 1024\\]" validate ${BASE} --set simulation.threads=4294967297)
regolith_input_error(bench_steps_zero "--steps: Value 0 not in range" bench --steps 0)

# Names that label output files, HDF5 paths and CSV columns.
regolith_input_error(name_with_separator "base\\.toml: key 'simulation\\.name' = 'a/b': names output files, HDF5 groups and CSV columns: must be non-empty and hold no '/' or ':'" validate ${BASE} --set simulation.name=a/b)
regolith_input_error(wall_name_with_colon "base\\.toml: key 'walls\\.0\\.name' = 'a:b': names output files" validate ${BASE} --set walls.0.name=a:b)
regolith_input_error(grain_name_dot_dot "base\\.toml: key 'grains\\.list\\.1\\.name' = '\\.\\.': names output files" validate ${BASE} --set grains.list.1.name=..)
regolith_input_error(duplicate_joint_names "base\\.toml: key 'joints\\.1\\.name' = j: another joint has this name" validate ${BASE} --set "bodies=[{name=\"a\", mass=1.0, centre_of_mass=[0,0,1], principal_moments=[1,1,1]}]" --set "walls=[{name=\"floor\", type=\"plane\", point=[0,0,0], normal=[0,0,1], material=\"glass\"}, {type=\"disk\", center=[0,0,1], radius=0.1, material=\"glass\", body=\"a\"}]" --set "joints=[{name=\"j\", type=\"fixed\", body_b=\"a\", anchor=[0,0,1]}, {name=\"j\", type=\"fixed\", body_b=\"a\", anchor=[0,0,1]}]")
regolith_input_error(duplicate_probes "base\\.toml: key 'probes\\.1\\.grain' = 'ball': another probe has this name already" validate ${BASE} --set grains.list.0.name=ball --set "probes=[{type=\"penetration\", grain=\"ball\", surface_z=0.0}, {type=\"penetration\", grain=\"ball\", surface_z=0.0}]")

# Counts that would need more memory than any machine has: refused before anything is allocated.
regolith_input_error(bed_count_beyond_memory "base\\.toml: key 'grains\\.bed\\.count' = 3000000000: the state of 3000000000 grains needs at least 1\\.17e\\+03 GB \\(390 B a grain\\), more than this machine's [0-9.e+]+ GB of memory" validate ${BASE} --set grains.bed.count=3000000000 --set grains.bed.material=glass)
regolith_input_error(bed_count_beyond_32_bits "base\\.toml: key 'grains\\.bed\\.count' = 1000000000000: at most 4294967295 grains \\(32-bit grain indices\\)" validate ${BASE} --set grains.bed.count=1000000000000 --set grains.bed.material=glass)
regolith_input_error(bench_grains_absurd "--grains 1000000000000: at most 4294967295 grains" bench --grains 1000000000000 --bed-cache ${CMAKE_CURRENT_BINARY_DIR}/bench_absurd)

# A key, model, material or preset not found, named as typed, with the nearest known one.
regolith_input_error(typo_key "base\\.toml: key 'simulation\\.durtion' = 1: unknown key \\(did you mean 'duration'\\?\\)" validate ${BASE} --set simulation.durtion=1)
regolith_input_error(typo_of_a_present_key "base\\.toml: key 'grains\\.list\\.0\\.raduis' = 1: unknown key \\(did you mean 'radius'\\?\\)" validate ${BASE} --set grains.list.0.raduis=1)
regolith_input_error(typo_of_a_required_key "base\\.toml: key 'walls\\.0\\.motion\\.frequncy' = 5: unknown key \\(did you mean 'frequency'\\?\\)" validate ${BASE} --set "walls.0.motion={type=\"oscillation\", amplitude=0.01, frequncy=5}")
regolith_input_error(typo_table "typo_table\\.toml: key 'simulaton' = .*unknown key \\(did you mean 'simulation'\\?\\)" validate ${B}/typo_table.toml)
regolith_input_error(typo_material "base\\.toml: key 'walls\\.0\\.material' = \"glas\": unknown material \\(defined: glass\\) \\(did you mean 'glass'\\?\\)" validate ${BASE} --set walls.0.material=glas)
regolith_input_error(typo_model "base\\.toml: key 'contact\\.rolling' = 'sd': unknown rolling model \\(known: .*\\) \\(did you mean 'sds'\\?\\)" validate ${BASE} --set contact.rolling=sd)
regolith_input_error(typo_preset "base\\.toml: key 'materials\\.glass\\.preset' = glas_beads: no such preset .*\\(did you mean 'glass_beads'\\?\\)" validate ${BASE} --set materials.glass.preset=glas_beads)
regolith_input_error(no_suggestion_far_from_any_key "base\\.toml: key 'simulation\\.zzz' = 1: unknown key *$" validate ${BASE} --set simulation.zzz=1)

# NaN and infinity in more kinds of number: a motion's, "auto" keys, arrays of two, mesh files.
regolith_input_error(nan_amplitude "base\\.toml: key 'walls\\.0\\.motion\\.amplitude' = nan: must be a finite number" validate ${BASE} --set "walls.0.motion={type=\"oscillation\", amplitude=nan, frequency=5}")
regolith_input_error(nan_dt "base\\.toml: key 'timestep\\.dt' = nan: must be a finite number or \"auto\"" validate ${BASE} --set timestep.dt=nan)
regolith_input_error(infinite_half_size "base\\.toml: key 'walls\\.0\\.half_size' = \\[ +0\\.5, +-inf \\]: must be an array of finite numbers" validate ${BASE} --set walls.0.type=rectangle --set walls.0.center=[0,0,0] --set "walls.0.half_size=[0.5,-inf]")
regolith_input_error(nan_mesh_vertex "base\\.toml: key 'walls\\.0\\.file' = \"bad/nan_vertex\\.obj\": .*nan_vertex\\.obj: line 3: a vertex needs three finite coordinates: 'v 0 nan 0'" validate ${BASE} --set "walls=[{name=\"m\", type=\"mesh\", file=\"bad/nan_vertex.obj\", material=\"glass\"}]")
# found by the mesh fuzzer: the most negative 64-bit face index (its negation overflowed)
regolith_input_error(obj_index_most_negative "index_int64_min\\.obj: line 4: face index -9223372036854775808 reaches before the first vertex \\(3 defined so far\\)" validate ${BASE} --set "walls=[{name=\"m\", type=\"mesh\", file=\"bad/index_int64_min.obj\", material=\"glass\"}]")

# A run that goes unstable before its first checkpoint names none (a file of that name may be an
# older run's): the instability at ~3 ms comes before the checkpoint due at 10 ms.
regolith_bad_input(unstable_before_a_checkpoint 3 "unstable at t = .*No checkpoint was written before the instability \\(the first was due at t = 0\\.01 s" run ${B}/unstable.toml --set output.checkpoint_interval=0.01 --out ${CMAKE_CURRENT_BINARY_DIR}/out_unstable_early)
set_tests_properties(cli.unstable_before_a_checkpoint PROPERTIES ENVIRONMENT
  "EXPECT_RC=3;EXPECT_NO_FILE=${CMAKE_CURRENT_BINARY_DIR}/out_unstable_early/unstable_checkpoint.h5;EXPECT_ABSENT=last good checkpoint")

# A warning, not an error, when something starts faster than the speed k_n was chosen for
# (Eq. 1.13 solved for v: x_max sqrt(k_n / m)). With k_n derived for v_max = 2 m/s, a grain at
# 4 m/s is warned about and one at exactly 2 m/s is not; with k_n = 1e4 N/m given, the glass grain
# of m = 2500 x 4/3 pi (1e-3)^3 = 1.0472e-5 kg holds x_max = 1e-5 m up to
# 1e-5 sqrt(1e4 / 1.0472e-5) = 0.309 m/s, and 3 m/s needs k_n = 1e4 (3 / 0.309)^2 = 9.4e5 N/m.
regolith_bad_input(speed_above_v_max 0 "warning: .*base\\.toml: key 'grains\\.list\\.0\\.velocity': grain 'ball' starts at 4 m/s, faster than the 2 m/s for which k_n = .* \\(derived\\) .*raise timestep\\.v_max to 4 m/s" validate ${BASE} --set contact.k_n=auto --set timestep.dt=auto --set timestep.v_max=2 --set grains.list.0.name=ball --set "grains.list.0.velocity=[0,0,-4]")
regolith_bad_input(speed_at_v_max 0 ".*" validate ${BASE} --set contact.k_n=auto --set timestep.dt=auto --set timestep.v_max=2 --set "grains.list.0.velocity=[0,0,-2]")
set_tests_properties(cli.speed_at_v_max PROPERTIES ENVIRONMENT "EXPECT_RC=0;EXPECT_ABSENT=warning")
regolith_bad_input(speed_above_given_k_n 0 "warning: .*key 'grains\\.list\\.1\\.velocity': grain 1 of \\[\\[grains\\.list\\]\\] starts at 3 m/s, faster than the 0\\.309 m/s for which k_n = 1e\\+04 N/m \\(given\\) .*raise contact\\.k_n to 9\\.42[0-9]e\\+05 N/m" validate ${BASE} --set "grains.list.1.velocity=[3,0,0]")
regolith_bad_input(body_speed_above_v_max 0 "warning: .*impact_rigid\\.toml: key 'bodies\\.0\\.velocity': body 'impactor' starts at 5 m/s, faster than the 2\\.5 m/s" validate ${CMAKE_SOURCE_DIR}/scenarios/impact_rigid.toml --set "bodies.0.velocity=[0,0,-5]")
# finite coordinates whose extent is not: 1e308 - (-1e308) overflows
regolith_input_error(mesh_extent_overflows "overflowing_extent\\.obj: the mesh's extent overflows a double \\(\\(-1e\\+308, 0, 0\\) to \\(1e\\+308, 1, 0\\) m at scale 1\\)" validate ${BASE} --set "walls=[{name=\"m\", type=\"mesh\", file=\"bad/overflowing_extent.obj\", material=\"glass\"}]")
# found by the scenario fuzzer: a preset name longer than a file name may be (255 bytes) made
# the file-system check throw instead of answering "not there"
string(REPEAT "a" 300 LONG_NAME)
regolith_input_error(preset_name_too_long "base\\.toml: key 'materials\\.glass\\.preset' = a{300}: no such preset" validate ${BASE} --set materials.glass.preset=${LONG_NAME})
regolith_input_error(mesh_name_too_long "base\\.toml: key 'walls\\.0\\.file' = \"a{300}\\.obj\": no such mesh file" validate ${BASE} --set "walls=[{name=\"m\", type=\"mesh\", file=\"${LONG_NAME}.obj\", material=\"glass\"}]")

# [[sensors]]: a synthetic IMU's body, rate, densities and preset.
set(IMU ${B}/imu.toml)
regolith_input_error(imu_unknown_body "imu\\.toml: key 'sensors\\.0\\.body' = .nobody.: no dynamic \\[\\[bodies\\]\\] entry has this name" validate ${IMU} --set sensors.0.body=nobody)
regolith_input_error(imu_zero_rate "imu\\.toml: key 'sensors\\.0\\.rate' = 0(\\.0)?: must be > 0 \\(Hz\\)" validate ${IMU} --set sensors.0.rate=0)
regolith_input_error(imu_negative_rate "imu\\.toml: key 'sensors\\.0\\.rate' = -10(\\.0)?: must be > 0 \\(Hz\\)" validate ${IMU} --set sensors.0.rate=-10.0)
regolith_input_error(imu_rate_above_step "imu\\.toml: key 'sensors\\.0\\.rate' = 1e\\+06: sensor 'imu' samples faster than the step: the rate must be <= 1/dt = 500000 Hz" validate ${IMU} --set sensors.0.rate=1e6)
regolith_input_error(imu_rate_above_step_run "imu\\.toml: key 'sensors\\.0\\.rate' = 1e\\+06: sensor 'imu' samples faster" run ${IMU} --out ${CMAKE_CURRENT_BINARY_DIR}/out_imu_rate --set sensors.0.rate=1e6)
regolith_input_error(imu_negative_density "imu\\.toml: key 'sensors\\.0\\.accelerometer\\.noise_density' = -1(\\.0)?: must be >= 0 \\(m/s\\^2/sqrt\\(Hz\\)\\)" validate ${IMU} --set sensors.0.accelerometer.noise_density=-1.0)
regolith_input_error(imu_negative_gyro_axis "imu\\.toml: key 'sensors\\.0\\.gyro\\.noise_density' = \\[.*-1.*\\]: must be >= 0 \\(rad/s/sqrt\\(Hz\\)\\)" validate ${IMU} --set "sensors.0.gyro.noise_density=[1e-5, -1e-5, 1e-5]")
regolith_input_error(imu_unknown_preset "imu\\.toml: key 'sensors\\.0\\.preset' = \"hg0\": no such preset in assets/imu" validate ${IMU} --set sensors.0.preset=hg0)
regolith_input_error(imu_unknown_key "imu\\.toml: key 'sensors\\.0\\.gyro\\.bias_instabilty' = 0.5: unknown key" validate ${IMU} --set sensors.0.gyro.bias_instabilty=0.5)

# An IMU trace across a restart from a checkpoint taken within a sample: the same as without one.
add_test(NAME cli.imu_restart_continues_trace
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/imu_restart.sh $<TARGET_FILE:regolith> ${IMU}
                 ${CMAKE_CURRENT_BINARY_DIR}/out_imu_restart)
set_tests_properties(cli.imu_restart_continues_trace PROPERTIES LABELS "cli")

# Runs that survive interruption (README, "Interrupting and resuming"): SIGINT and SIGTERM stop
# a run at the end of a step with a checkpoint and closed files; a run killed with -9 leaves a
# run file a SWMR reader opens and its last periodic checkpoint, from which a restart continues
# the same files; a restart under another scenario is refused. python3-h5py reads the files.
foreach(sig INT TERM)
  if(sig STREQUAL "INT")
    set(rc 130)
  else()
    set(rc 143)
  endif()
  add_test(NAME cli.interrupt_sig${sig}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:regolith>
                   ${CMAKE_CURRENT_SOURCE_DIR}/long_run.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/out_interrupt_${sig} ${sig} ${rc})
  set_tests_properties(cli.interrupt_sig${sig} PROPERTIES LABELS "cli" TIMEOUT 120)
endforeach()
# SIGINT while the bed settles: the settling is saved beside grains.bed.save and resumed
add_test(NAME cli.interrupt_while_settling_then_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_settling.sh $<TARGET_FILE:regolith>
                 ${CMAKE_CURRENT_SOURCE_DIR}/intruder_bed.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/out_interrupt_settling)
set_tests_properties(cli.interrupt_while_settling_then_resume PROPERTIES LABELS "cli" TIMEOUT 180)
add_test(NAME cli.kill_9_then_resume_in_the_same_file
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_and_resume.sh $<TARGET_FILE:regolith>
                 ${CMAKE_CURRENT_SOURCE_DIR}/long_run.toml ${CMAKE_CURRENT_BINARY_DIR}/out_kill_9)
set_tests_properties(cli.kill_9_then_resume_in_the_same_file PROPERTIES LABELS "cli" TIMEOUT 180)
add_test(NAME cli.restart_under_another_scenario
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_scenario.sh $<TARGET_FILE:regolith>
                 ${CMAKE_CURRENT_SOURCE_DIR}/long_run.toml ${CMAKE_CURRENT_BINARY_DIR}/out_restart_scenario)
set_tests_properties(cli.restart_under_another_scenario PROPERTIES LABELS "cli" TIMEOUT 120)

# The hysteretic arm spring ([joints.force] law = "hysteretic") and [[thrusters]], on a valid
# scenario with both (spring.toml), one key broken at a time.
set(SPRING ${CMAKE_CURRENT_SOURCE_DIR}/spring.toml)
regolith_input_error(spring_negative_stroke "spring\\.toml: key 'joints\\.0\\.force\\.stroke' = -0\\.5: must be > 0 \\(m\\)" validate ${SPRING} --set joints.0.force.stroke=-0.5)
regolith_input_error(spring_negative_threshold "spring\\.toml: key 'joints\\.0\\.force\\.threshold' = -1: must be >= 0 \\(N\\)" validate ${SPRING} --set joints.0.force.threshold=-1)
regolith_input_error(spring_unknown_law "spring\\.toml: key 'joints\\.0\\.force\\.law' = .bouncy.: unknown force law \\(known: \"linear\", \"hysteretic\"\\)" validate ${SPRING} --set joints.0.force.law=bouncy)
regolith_input_error(spring_unknown_preset "spring\\.toml: key 'joints\\.0\\.force\\.preset' = .?no_such_spring.?: no such preset in assets/springs" validate ${SPRING} --set joints.0.force.preset=no_such_spring)
regolith_input_error(spring_extending_above_compressing "spring\\.toml: key 'joints\\.0\\.force\\.extend_f0' = 70: must not exceed compress_f0" validate ${SPRING} --set joints.0.force.extend_f0=70)
regolith_input_error(spring_with_limits "spring\\.toml: key 'joints\\.0\\.lower' = -0\\.25: a hysteretic spring's stops are 0 and -stroke" validate ${SPRING} --set joints.0.lower=-0.25)
regolith_input_error(spring_nan_slope "spring\\.toml: key 'joints\\.0\\.force\\.compress_slope' = nan: must be a finite number" validate ${SPRING} --set joints.0.force.compress_slope=nan)
regolith_input_error(spring_linear_key_in_hysteretic "spring\\.toml: key 'joints\\.0\\.force\\.preload' = 67: unknown key" validate ${SPRING} --set joints.0.force.preload=67)
regolith_input_error(thruster_unknown_body "spring\\.toml: key 'thrusters\\.0\\.body' = .lander.: no dynamic \\[\\[bodies\\]\\] entry has this name" validate ${SPRING} --set thrusters.0.body=lander)
regolith_input_error(thruster_unknown_trigger "spring\\.toml: key 'thrusters\\.0\\.trigger' = .landing.: must be \"time\" .* or \"first_contact\"" validate ${SPRING} --set thrusters.0.trigger=landing)
regolith_input_error(thruster_negative_start "spring\\.toml: key 'thrusters\\.0\\.start' = -1: must be >= 0 \\(s\\)" validate ${SPRING} --set thrusters.0.start=-1)
regolith_input_error(thruster_zero_duration "spring\\.toml: key 'thrusters\\.0\\.duration' = 0: must be > 0 \\(s\\)" validate ${SPRING} --set thrusters.0.duration=0)
regolith_input_error(thruster_duration_and_stop "spring\\.toml: key 'thrusters\\.0\\.stop' = 5: give duration or stop, not both" validate ${SPRING} --set thrusters.0.stop=5)
regolith_input_error(thruster_short_force "spring\\.toml: key 'thrusters\\.0\\.force' = \\[ 0, 1 \\]: must be an array of 3 numbers" validate ${SPRING} --set "thrusters.0.force=[0,1]")
regolith_input_error(thruster_unknown_trigger_body "spring\\.toml: key 'thrusters\\.0\\.trigger_body' = .tail.: no dynamic \\[\\[bodies\\]\\] entry has this name" validate ${SPRING} --set thrusters.0.trigger_body=tail)
regolith_input_error(thruster_unknown_key "spring\\.toml: key 'thrusters\\.0\\.thrust' = 5: unknown key" validate ${SPRING} --set thrusters.0.thrust=5)
# The touchdown probe ([[probes]] type = "touchdown") on a valid scenario with one
# (touchdown.toml), one key broken at a time.
set(TOUCHDOWN ${CMAKE_CURRENT_SOURCE_DIR}/touchdown.toml)
set(TD_PROBE "type=\"touchdown\", head=\"head\", spacecraft=\"spacecraft\", joint=\"arm\", speed_time=0.1")
regolith_input_error(touchdown_unknown_head "touchdown\\.toml: key 'probes\\.1\\.head' = .lander.: no dynamic \\[\\[bodies\\]\\] entry has this name" validate ${TOUCHDOWN} --set probes.1.head=lander)
regolith_input_error(touchdown_head_is_spacecraft "touchdown\\.toml: key 'probes\\.1\\.spacecraft' = .head.: must be another body than the head" validate ${TOUCHDOWN} --set probes.1.spacecraft=head)
regolith_input_error(touchdown_unknown_joint "touchdown\\.toml: key 'probes\\.1\\.joint' = .boom.: no \\[\\[joints\\]\\] entry has this name" validate ${TOUCHDOWN} --set probes.1.joint=boom)
regolith_input_error(touchdown_joint_not_hysteretic "touchdown\\.toml: key 'probes\\.1\\.joint' = .arm.: must be a prismatic joint with a hysteretic spring" validate ${TOUCHDOWN} --set "joints.0.force={law=\"linear\", preload=10.0}")
regolith_input_error(touchdown_negative_speed_time "touchdown\\.toml: key 'probes\\.1\\.speed_time' = -1: must be >= 0 \\(s\\)" validate ${TOUCHDOWN} --set probes.1.speed_time=-1)
regolith_input_error(touchdown_nan_speed_time "touchdown\\.toml: key 'probes\\.1\\.speed_time' = nan: must be a finite number" validate ${TOUCHDOWN} --set probes.1.speed_time=nan)
regolith_input_error(touchdown_unknown_key "touchdown\\.toml: key 'probes\\.1\\.speed' = 1: unknown key" validate ${TOUCHDOWN} --set probes.1.speed=1)
regolith_input_error(touchdown_bad_name "touchdown\\.toml: key 'probes\\.1\\.name' = .a/b.: names output files" validate ${TOUCHDOWN} --set probes.1.name=a/b)
regolith_input_error(touchdown_unknown_type "touchdown\\.toml: key 'probes\\.1\\.type' = .landing.: unknown probe \\(known: penetration, touchdown, bounce\\)" validate ${TOUCHDOWN} --set probes.1.type=landing)
regolith_input_error(touchdown_missing_joint "touchdown\\.toml: key 'probes\\.0\\.joint': is required" validate ${TOUCHDOWN} --set "probes=[{type=\"touchdown\", head=\"head\", spacecraft=\"spacecraft\", speed_time=0.1}]")
regolith_input_error(touchdown_no_bed_under_head "spring\\.toml: key 'probes' = .?head.?: no bed grain lies under the probe's grain or body" run ${CMAKE_CURRENT_SOURCE_DIR}/spring.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_touchdown_no_bed --set "probes=[{${TD_PROBE}}]")
regolith_input_error(touchdown_duplicate_name "touchdown\\.toml: key 'probes\\.1\\.name' = 'touchdown': another probe has the name 'touchdown'" validate ${TOUCHDOWN} --set "probes=[{${TD_PROBE}}, {${TD_PROBE}}]")
# touchdown.toml is valid, and validate describes its touchdown probe
add_test(NAME cli.touchdown_validate_describes_probe
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.sh $<TARGET_FILE:regolith>
                 validate ${TOUCHDOWN} --
                 "touchdown probe 'tag': head 'head' under 'spacecraft' on joint 'arm', spacecraft speed sampled at 0\\.1 s")
set_tests_properties(cli.touchdown_validate_describes_probe PROPERTIES LABELS "cli")
# a run stopped at a checkpoint and restarted writes the straight run's /summary, number for number
add_test(NAME cli.touchdown_restart_same_summary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/touchdown_restart.sh $<TARGET_FILE:regolith>
                 ${TOUCHDOWN} ${CMAKE_CURRENT_BINARY_DIR}/out_touchdown_restart)
set_tests_properties(cli.touchdown_restart_same_summary PROPERTIES LABELS "cli")
# spring.toml itself is valid, and validate prints the preset's levels (thesis Eq. 3.11-3.12)
add_test(NAME cli.spring_preset_levels
         COMMAND bash ${EXPECT_OUTPUT} $<TARGET_FILE:regolith> validate ${SPRING} --
                 "joint 'arm': hysteretic spring, locked below 67 N; compressing 67 -> 81 N, extending 47 -> 49 N over a stroke of 0\\.15 m"
                 "thruster 'back_away' on body 'spacecraft': force \\(0, 0, 20\\) N.*after the first contact of 'head' \\+ 1 s for 2 s")
set_tests_properties(cli.spring_preset_levels PROPERTIES LABELS "cli")

# The resolved scenario of a run file runs again as it stands and gives the same run bit for bit.
add_test(NAME cli.resolved_scenario_reruns_bit_for_bit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rerun_resolved.sh $<TARGET_FILE:regolith>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/rerun_resolved)
set_tests_properties(cli.resolved_scenario_reruns_bit_for_bit PROPERTIES LABELS "cli")

# A penetration probe in a run without a bed: its surface_z is required, and used.
regolith_input_error(probe_without_bed_needs_surface "base\\.toml: key 'probes\\.0\\.surface_z': is required in a run without bed grains" validate ${BASE} --set grains.list.0.name=ball --set "probes=[{type=\"penetration\", grain=\"ball\"}]")
add_test(NAME cli.periodic_flight_unwrapped
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/periodic_flight.sh $<TARGET_FILE:regolith>
                 ${BASE} ${CMAKE_CURRENT_BINARY_DIR}/out_periodic_flight)
set_tests_properties(cli.periodic_flight_unwrapped PROPERTIES LABELS "cli")
# a grain the bed settles around is checked before the bed is placed, as listed grains after
regolith_input_error(with_bed_grain_overlaps_floor "intruder_bed\\.toml: key 'grains': grain 0 overlaps wall 'floor' by 0\\.001 m at the start" run ${CMAKE_CURRENT_SOURCE_DIR}/intruder_bed.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_with_bed_overlap --set "grains.list.0.position=[0.0,0.0,0.005]")
add_test(NAME cli.intruder_bed_and_fixed_grains
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/intruder_bed.sh $<TARGET_FILE:regolith>
                 ${CMAKE_CURRENT_SOURCE_DIR}/intruder_bed.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/out_intruder_bed)
set_tests_properties(cli.intruder_bed_and_fixed_grains PROPERTIES LABELS "cli")
add_test(NAME cli.probe_without_bed_uses_surface_z
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/probe_without_bed.sh $<TARGET_FILE:regolith>
                 ${BASE} ${CMAKE_CURRENT_BINARY_DIR}/out_probe_without_bed)
set_tests_properties(cli.probe_without_bed_uses_surface_z PROPERTIES LABELS "cli")

# The calibration suite's uniaxial compression on half its sample: equilibrium of the walls'
# forces, the Voigt upper bound on the measured modulus, 0 < K0 < 1 (tools/compression.py).
add_test(NAME cli.compression_calibration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compression_calibration.sh $<TARGET_FILE:regolith>
                 ${CMAKE_CURRENT_BINARY_DIR}/out_compression_calibration)
set_tests_properties(cli.compression_calibration PROPERTIES LABELS "cli" TIMEOUT 900)

# A bounce probe's table is the same for a run restarted in the middle of a contact phase.
add_test(NAME cli.bounce_restart_same_table
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bounce_restart.sh $<TARGET_FILE:regolith>
                 ${CMAKE_SOURCE_DIR}/scenarios/mascot_rigid_floor.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/out_bounce_restart)
set_tests_properties(cli.bounce_restart_same_table PROPERTIES LABELS "cli")
regolith_input_error(bounce_probe_unknown_body "mascot_rigid_floor\\.toml: key 'probes\\.0\\.body' = 'rover': no dynamic \\[\\[bodies\\]\\] entry has this name" validate ${FLOOR} --set probes.0.body=rover)
regolith_input_error(bounce_probe_quiet_time "mascot_rigid_floor\\.toml: key 'probes\\.0\\.quiet_time' = 0: must be > 0 \\(s\\)" validate ${FLOOR} --set probes.0.quiet_time=0)
