# Fuzz targets (docs/testing.md). Each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput; with
# LABECOP_FUZZ (clang) it links libFuzzer, otherwise replay_main.cpp. Either way ctest replays
# its committed seeds, corpus/<target>/, so every build (the sanitizer builds included) runs
# them; scripts/fuzz.sh fuzzes for longer.
set(fuzz_targets fuzz_experiment_toml fuzz_capi_calls fuzz_result_file)
if(LABECOP_WITH_LUA)
  list(APPEND fuzz_targets fuzz_lua_model)
endif()

foreach(target ${fuzz_targets})
  add_executable(${target} ${target}.cpp)
  # The result-file reader is not in the C ABI: that target calls labecop_core directly.
  if(target STREQUAL "fuzz_result_file")
    target_link_libraries(${target} PRIVATE labecop_core labecop_warnings)
  else()
    target_link_libraries(${target} PRIVATE labecop::labecop labecop_warnings)
  endif()
  target_compile_features(${target} PRIVATE cxx_std_20)
  # Where `script = "light_dark_1d.lua"` of a fuzzed experiment file is found.
  target_compile_definitions(${target} PRIVATE
    LABECOP_FUZZ_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/lua/examples")
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(LABECOP_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_test(NAME ${target}_corpus COMMAND ${target} -runs=0 ${corpus})
  else()
    target_sources(${target} PRIVATE replay_main.cpp)
    add_test(NAME ${target}_corpus COMMAND ${target} ${corpus})
  endif()
  set_tests_properties(${target}_corpus PROPERTIES TIMEOUT 300 LABELS "unit;fuzz")
endforeach()
