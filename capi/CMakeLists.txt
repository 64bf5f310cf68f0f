# liblabecop.so: the stable C ABI. Only lbc_ symbols are exported.
file(GLOB LABECOP_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(labecop SHARED ${LABECOP_CAPI_SOURCES})
add_library(labecop::labecop ALIAS labecop)
target_include_directories(labecop PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_definitions(labecop PRIVATE LBC_BUILDING_LIBRARY)
target_link_libraries(labecop PRIVATE labecop_core labecop_scenarios labecop_warnings
                      tomlplusplus::tomlplusplus)
if(LABECOP_WITH_LUA)
  target_link_libraries(labecop PRIVATE labecop_lua)
  target_compile_definitions(labecop PRIVATE LABECOP_WITH_LUA=1)
endif()
# Static archives come with their symbols visible; keep them out of the ABI.
target_link_options(labecop PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined"
                    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/labecop.map")
set_property(TARGET labecop APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/labecop.map)
target_compile_definitions(labecop PRIVATE LABECOP_PROJECT_VERSION="${PROJECT_VERSION}")
set_target_properties(labecop PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${LABECOP_ABI_VERSION}
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS labecop EXPORT labecopTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# find_package(labecop): the config file, its version file and the targets,
# all relative to their own location so the installed tree can move.
set(LABECOP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/labecop)
install(EXPORT labecopTargets NAMESPACE labecop:: DESTINATION ${LABECOP_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/labecopConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/labecopConfig.cmake
                              INSTALL_DESTINATION ${LABECOP_INSTALL_CMAKEDIR})
# SameMajorVersion: within ABI 1 (liblabecop.so.1) the C ABI only grows, so a
# newer 0.y satisfies a request for 0.1; AnyNewerVersion would also accept a
# 1.0, which may break it; SameMinorVersion would refuse a compatible 0.2.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/labecopConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/labecopConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/labecopConfigVersion.cmake
        DESTINATION ${LABECOP_INSTALL_CMAKEDIR})

# pkg-config: the prefix is found from the .pc file's own directory.
set(LABECOP_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(LABECOP_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")  # a fixed layout cannot move
else()
  file(RELATIVE_PATH pc_to_prefix /prefix/${LABECOP_PKGCONFIG_DIR} /prefix)
  string(REGEX REPLACE "/$" "" pc_to_prefix "${pc_to_prefix}")
  set(LABECOP_PC_PREFIX "\${pcfiledir}/${pc_to_prefix}")
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/labecop.pc.in ${CMAKE_CURRENT_BINARY_DIR}/labecop.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/labecop.pc DESTINATION ${LABECOP_PKGCONFIG_DIR})
