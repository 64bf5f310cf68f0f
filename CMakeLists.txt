cmake_minimum_required(VERSION 3.24)
project(labecop VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Online POMDP planning for continuous observations (LABECOP and baselines)")

# The ABI number sets the SONAME; bump it only when labecop.h breaks compatibility.
set(LABECOP_ABI_VERSION 1)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LABECOP_BUILD_TESTS "Build the GoogleTest suite and benchmarks" ON)
option(LABECOP_WITH_LUA "Build Lua 5.4 script models" ON)
# LABECOP_SANITIZE and LABECOP_FUZZ (docs/testing.md).
include(cmake/sanitizers.cmake)

set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(fcl REQUIRED)
# Plumbing: JSON, command-line parsing and text formatting from well-kept libraries.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
if(LABECOP_WITH_LUA)
  pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
endif()

# Warnings for our own targets only (no global flags).
add_library(labecop_warnings INTERFACE)
target_compile_options(labecop_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)
# Every own target takes the warnings, so it takes the sanitizers with them.
target_link_libraries(labecop_warnings INTERFACE labecop_sanitizers)

add_subdirectory(core)
add_subdirectory(scenarios)
if(LABECOP_WITH_LUA)
  add_subdirectory(lua)
endif()
add_subdirectory(capi)
labecop_sanitize_consumers_of(labecop)
add_subdirectory(bindings)

if(LABECOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
