# Google Benchmark executables, one per tests/bench/bench_*.cpp (not run by ctest;
# speed is shown by benchmarks, never by timed assertions).
find_package(benchmark REQUIRED)
file(GLOB LABECOP_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(bench_source ${LABECOP_BENCHES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE labecop_core labecop_scenarios benchmark::benchmark
                        labecop_warnings)
  if(LABECOP_WITH_LUA)
    target_link_libraries(${bench_name} PRIVATE labecop_lua)
  endif()
  target_compile_definitions(${bench_name} PRIVATE LABECOP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
# The host-model benchmark plans through the C ABI with the test suite's C model.
target_link_libraries(bench_callback_model PRIVATE labecop_light_dark_callbacks)
# bench_labecop measures the planner against a copy of its previous version.
target_sources(bench_labecop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/legacy/legacy_labecop.cpp)
target_include_directories(bench_labecop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
