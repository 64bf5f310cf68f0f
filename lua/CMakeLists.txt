# Lua script models (issue 5): LuaModel, its sandboxed engine, the model-table schema, the calls
# into the script and the script loader (every src/*.cpp).
file(GLOB LABECOP_LUA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(labecop_lua STATIC ${LABECOP_LUA_SOURCES})
target_include_directories(labecop_lua PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(labecop_lua PUBLIC labecop_core PRIVATE PkgConfig::LUA labecop_warnings)

# The examples ship under share/labecop/lua/examples, each .toml next to the
# script it names (script paths are relative to the .toml).
include(GNUInstallDirs)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/labecop/lua/examples)
