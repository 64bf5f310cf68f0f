# labecop-cli: uses only the public C header (labecop.h) and liblabecop, with
# CLI11 for the command line, fmt for the tables and nlohmann-json to read the
# JSON the library returns (none of them is labecop code).
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(labecop-cli
  main.cpp
  abi_text.cpp
  cmd_check.cpp
  cmd_list.cpp
  cmd_run.cpp
  cmd_summarize.cpp
  cmd_version.cpp
  display_width.cpp
  json_text.cpp
  options.cpp
  paired_table.cpp
  progress.cpp
  summary.cpp
  summary_table.cpp)
target_link_libraries(labecop-cli PRIVATE labecop::labecop labecop_warnings CLI11::CLI11 fmt::fmt
                                          nlohmann_json::nlohmann_json)
target_compile_features(labecop-cli PRIVATE cxx_std_20)
include(GNUInstallDirs)
# The installed CLI finds liblabecop relative to itself, wherever the prefix is.
file(RELATIVE_PATH cli_to_libdir /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(labecop-cli PROPERTIES INSTALL_RPATH "$ORIGIN/${cli_to_libdir}")
install(TARGETS labecop-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
