# The engine: models, beliefs, solvers, simulator, experiments, configuration.
# Every .cpp under src/ (one folder per concern: config/, experiment/, solvers/, ...).
file(GLOB_RECURSE LABECOP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# git_describe() is generated on every build (see cmake/git_describe.cmake).
set(LABECOP_GIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/git_describe.cpp)
add_custom_target(labecop_git_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${LABECOP_GIT_SOURCE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_describe.cmake
  BYPRODUCTS ${LABECOP_GIT_SOURCE}
  VERBATIM)
add_library(labecop_core STATIC ${LABECOP_CORE_SOURCES} ${LABECOP_GIT_SOURCE})
add_dependencies(labecop_core labecop_git_describe)
target_compile_features(labecop_core PUBLIC cxx_std_20)
target_include_directories(labecop_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(labecop_core
  PUBLIC Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus labecop_warnings)
target_compile_definitions(labecop_core PRIVATE
  LABECOP_VERSION_STRING="${PROJECT_VERSION}"
  LABECOP_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  LABECOP_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# LABECOP's kernels (docs/labecop.md §Kernels) are built for AVX2 and SSE2 and picked at run
# time; without FMA contraction both paths give bit-identical results.
set_source_files_properties(src/solvers/labecop_kernels.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
option(LABECOP_NATIVE "Build the library for this machine's CPU (-march=native); the binary is
  then not portable and results may differ by rounding from a default build" OFF)
if(LABECOP_NATIVE)
  target_compile_options(labecop_core PRIVATE -march=native)
endif()
