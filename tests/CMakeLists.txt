find_package(GTest REQUIRED)
include(GoogleTest)

# The folders mirror the source tree; tests/README.md describes them and the labels.
#
# Every test carries exactly one kind label, so the three kinds add up to the whole suite,
# and the label of its folder (core, solvers, scenarios, lua, capi, cli, fuzz):
#   unit         exact or deterministic checks, quick;
#   statistical  verdicts on means, rates or decisions over many seeded runs, episodes or
#                plans (a change of the random draws can move them), up to about a minute each;
#   slow         statistical runs of minutes, the files named *_slow_test.cpp.
# `ctest -LE slow` skips the long runs; CI (scripts/test.sh) runs everything.

# labecop_add_gtests(<folder label>
#                    [STATISTICAL <test name> <gtest filter> ...]
#                    [INCLUDE_DIRS <dir> ...])
# Makes each <name>_test.cpp of the calling folder its own executable, so a slow or
# crashing test file never hides the others, and registers its GoogleTest cases with
# ctest. STATISTICAL names, per executable, the cases labelled statistical (a gtest
# filter: patterns joined by ':', `*` for the whole file); the other cases are unit.
function(labecop_add_gtests folder_label)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "STATISTICAL;INCLUDE_DIRS")
  # A directory's labels reach every test of it, the discovered ones included.
  set_property(DIRECTORY APPEND PROPERTY LABELS ${folder_label})
  list(LENGTH arg_STATISTICAL pair_items)
  math(EXPR odd "${pair_items} % 2")
  if(odd)
    message(FATAL_ERROR "labecop_add_gtests: STATISTICAL takes <test name> <filter> pairs")
  endif()

  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  # A sanitizer or fuzz build runs `ctest -LE slow` at most: the slow files would only cost
  # build time there.
  if(LABECOP_INSTRUMENTED)
    list(FILTER sources EXCLUDE REGEX "_slow_test\\.cpp$")
  endif()
  set(test_names "")
  foreach(source ${sources})
    get_filename_component(test_name ${source} NAME_WE)
    list(APPEND test_names ${test_name})
    add_executable(${test_name} ${source})
    # Eigen for closed-form test oracles (e.g. the 4DOF arm's multibody model).
    target_link_libraries(${test_name} PRIVATE labecop_core labecop_scenarios GTest::gtest_main
                          Eigen3::Eigen labecop_warnings tomlplusplus::tomlplusplus)
    if(LABECOP_WITH_LUA)
      target_link_libraries(${test_name} PRIVATE labecop_lua)
    endif()
    target_include_directories(${test_name} PRIVATE ${LABECOP_TEST_SUPPORT_DIR}
                               ${arg_INCLUDE_DIRS})
    target_compile_definitions(${test_name} PRIVATE
      LABECOP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LABECOP_BINARY_DIR="${CMAKE_BINARY_DIR}")

    set(statistical_filter "")
    list(FIND arg_STATISTICAL ${test_name} at)
    if(at GREATER_EQUAL 0)
      math(EXPR at "${at} + 1")
      list(GET arg_STATISTICAL ${at} statistical_filter)
    endif()

    # Value-parameterised cases are named by their index (SandboxEscape.Y/3): the pretty
    # form prints the parameter's bytes, addresses that vary between builds.
    set(discover ${test_name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
    if(test_name MATCHES "_slow_test$")
      gtest_discover_tests(${discover} PROPERTIES TIMEOUT 1800 LABELS slow)
    elseif(statistical_filter STREQUAL "")
      gtest_discover_tests(${discover} PROPERTIES TIMEOUT 600 LABELS unit)
    else()
      if(NOT statistical_filter STREQUAL "*")
        gtest_discover_tests(${discover} TEST_FILTER "-${statistical_filter}"
                             PROPERTIES TIMEOUT 600 LABELS unit)
      endif()
      gtest_discover_tests(${discover} TEST_FILTER "${statistical_filter}"
                           PROPERTIES TIMEOUT 600 LABELS statistical)
    endif()
  endforeach()

  # A renamed or removed test file must not leave its statistical cases labelled unit.
  set(i 0)
  while(i LESS pair_items)
    list(GET arg_STATISTICAL ${i} named)
    if(NOT named IN_LIST test_names)
      message(FATAL_ERROR "labecop_add_gtests: no ${named}.cpp in ${CMAKE_CURRENT_SOURCE_DIR}")
    endif()
    math(EXPR i "${i} + 2")
  endwhile()
endfunction()

# Helpers shared across folders (tree_solver_testing.hpp, tiger_oracle.hpp); helpers of
# one folder stay next to their users.
set(LABECOP_TEST_SUPPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/support)

# tests/unit/ is gone: a test file added there (e.g. by a branch older than this layout)
# would silently stop running, so name it and where it belongs.
file(GLOB leftover_unit_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
if(leftover_unit_files)
  message(FATAL_ERROR "tests/unit/ no longer exists; move ${leftover_unit_files} with `git mv` "
                      "to the folder that mirrors its source (tests/README.md)")
endif()

add_subdirectory(core)
add_subdirectory(scenarios)
if(LABECOP_WITH_LUA)
  add_subdirectory(lua)
endif()
add_subdirectory(capi)
add_subdirectory(cli)
add_subdirectory(hostile)
add_subdirectory(fuzz)
# Not in sanitizer and fuzz builds: benchmarks and study tools are not tests,
# and an instrumented liblabecop.so needs the sanitizer runtime loaded first,
# which outside consumers and python3 do not have.
if(NOT LABECOP_INSTRUMENTED)
  add_subdirectory(install)
  add_subdirectory(python)
  add_subdirectory(bench)
  add_subdirectory(tools)
endif()
