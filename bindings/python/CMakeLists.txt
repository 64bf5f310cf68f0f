# The Python package labecop (ctypes over liblabecop.so.1; docs/python.md).
#
# Build tree: the package is copied to ${CMAKE_CURRENT_BINARY_DIR}/labecop with a _paths.py
# naming the built library, so `PYTHONPATH=build/bindings/python python3` finds both.
# Install: the package goes to ${prefix}/${LABECOP_PYTHON_INSTALL_DIR}/labecop with a
# _paths.py holding the path of ${prefix}/${CMAKE_INSTALL_LIBDIR}/liblabecop.so.1 relative
# to the package, so the installed tree can be moved (or installed with DESTDIR) as a whole.
include(GNUInstallDirs)
set(LABECOP_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where the Python package labecop is installed, relative to the prefix (Debian's path \
for packages that serve every Python 3)")

# labecop/plot/ is the file-only figure tool (python3 -m labecop.plot, docs/results.md).
file(GLOB labecop_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/labecop/*.py)
file(GLOB labecop_plot_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/labecop/plot/*.py)
set(build_package ${CMAKE_CURRENT_BINARY_DIR}/labecop)
set(copied "")
foreach(source ${labecop_python_sources} ${labecop_plot_sources})
  file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR}/labecop ${source})
  if(relative STREQUAL "_paths.py")
    continue()
  endif()
  get_filename_component(subfolder ${relative} DIRECTORY)
  add_custom_command(OUTPUT ${build_package}/${relative}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${build_package}/${subfolder}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source}
                             ${build_package}/${subfolder}/
                     DEPENDS ${source} VERBATIM)
  list(APPEND copied ${build_package}/${relative})
endforeach()
file(GENERATE OUTPUT ${build_package}/_paths.py
     CONTENT "# Written by the build (bindings/python/CMakeLists.txt): the built library.\n\
LIBRARY = \"$<TARGET_SONAME_FILE:labecop>\"\n")
add_custom_target(labecop_python ALL DEPENDS ${copied})

install(FILES ${labecop_python_sources}
        DESTINATION ${LABECOP_PYTHON_INSTALL_DIR}/labecop COMPONENT python)
install(FILES ${labecop_plot_sources}
        DESTINATION ${LABECOP_PYTHON_INSTALL_DIR}/labecop/plot COMPONENT python)
# Computed at install time, from the prefix the install really uses (cmake --install --prefix).
install(CODE "
  set(package_dir \"\${CMAKE_INSTALL_PREFIX}/${LABECOP_PYTHON_INSTALL_DIR}/labecop\")
  set(library \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_SONAME_FILE_NAME:labecop>\")
  if(IS_ABSOLUTE \"${LABECOP_PYTHON_INSTALL_DIR}\")
    set(package_dir \"${LABECOP_PYTHON_INSTALL_DIR}/labecop\")
  endif()
  if(IS_ABSOLUTE \"${CMAKE_INSTALL_LIBDIR}\")
    set(library \"${CMAKE_INSTALL_LIBDIR}/$<TARGET_SONAME_FILE_NAME:labecop>\")
  endif()
  file(RELATIVE_PATH relative \"\${package_dir}\" \"\${library}\")
  message(STATUS \"Writing: \$ENV{DESTDIR}\${package_dir}/_paths.py (library \${relative})\")
  file(WRITE \"\$ENV{DESTDIR}\${package_dir}/_paths.py\"
       \"# Written by the install (bindings/python/CMakeLists.txt): the library, relative to \"
       \"this package.\\nLIBRARY = \\\"\${relative}\\\"\\n\")
" COMPONENT python)
