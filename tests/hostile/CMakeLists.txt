# Hostile inputs (tests/hostile/*/cases.tsv): labecop-cli must refuse each
# with its exact exit code and first line of error (python3 standard library).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET labecop-cli)
  add_test(NAME hostile_inputs
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_hostile.py
                   $<TARGET_FILE:labecop-cli> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(hostile_inputs PROPERTIES TIMEOUT 300 LABELS "unit;hostile")
endif()
