# labecop-cli end to end (python3 standard library only).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET labecop-cli)
  foreach(case check_bad check_effective usage usage_numbers list run_json run_out_resume
               run_solver_select table_non_ascii shipped_files resume_untrusted)
    add_test(NAME cli_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py
                     $<TARGET_FILE:labecop-cli> ${case})
    set_tests_properties(cli_${case} PROPERTIES TIMEOUT 300)
  endforeach()
endif()

# Lua models through the CLI: check calls each function, runs match the
# native LightDark1D, failures name the script line.
if(Python3_Interpreter_FOUND AND TARGET labecop-cli AND LABECOP_WITH_LUA)
  foreach(case lua_check lua_run_same_as_native lua_run_failure
               lua_summarize_moved_script)
    add_test(NAME cli_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_lua_test.py
                     $<TARGET_FILE:labecop-cli> ${CMAKE_SOURCE_DIR} ${case})
    set_tests_properties(cli_${case} PROPERTIES TIMEOUT 300)
  endforeach()
endif()

# Shards (the GNU parallel and Slurm recipes of docs/cluster.md; the Slurm
# script runs with the environment Slurm sets, no Slurm needed), summarize and
# paired comparisons.
if(Python3_Interpreter_FOUND AND TARGET labecop-cli)
  foreach(case parallel_recipe slurm_recipe slurm_refusals share_options summarize_checks
               paired_hand_made summarize_no_runs)
    add_test(NAME cli_shards_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_shards_test.py
                     $<TARGET_FILE:labecop-cli> ${CMAKE_SOURCE_DIR} ${case})
    set_tests_properties(cli_shards_${case} PROPERTIES TIMEOUT 300)
  endforeach()
endif()

get_property(cli_tests DIRECTORY PROPERTY TESTS)
if(cli_tests)
  set_property(TEST ${cli_tests} APPEND PROPERTY LABELS unit cli)
endif()
