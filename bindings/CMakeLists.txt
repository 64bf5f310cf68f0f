if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()

# The Python package (bindings/python) installs itself, under this directory
# of the prefix, with its own install rules.
set(LABECOP_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
    "where cmake --install puts the Python package, relative to the prefix")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
