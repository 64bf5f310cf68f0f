# Native scenarios: one folder each, registered in register.cpp.
file(GLOB LABECOP_SCENARIO_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(labecop_scenarios STATIC ${LABECOP_SCENARIO_SOURCES})
target_include_directories(labecop_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(labecop_scenarios
  PUBLIC labecop_core
  PRIVATE Eigen3::Eigen PkgConfig::ODE fcl labecop_warnings)

# The experiment files ship under share/labecop/scenarios (labecop-cli run them).
include(GNUInstallDirs)
file(GLOB LABECOP_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.toml)
install(FILES ${LABECOP_SCENARIO_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/labecop/scenarios)
file(GLOB LABECOP_SWEEP_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/*.toml)
install(FILES ${LABECOP_SWEEP_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/labecop/scenarios/sweeps)
