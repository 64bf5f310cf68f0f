# The Python package (bindings/python/labecop) under Debian's python3, standard library only:
# each test_*.py is one ctest entry, run as `python3 -m unittest` with LABECOP_LIBRARY naming
# the built liblabecop.so.1 and the package taken from the source tree.
# The package targets the system's python3 (Debian's), not whatever python3 is first on PATH.
if(EXISTS /usr/bin/python3)
  set(default_python /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter)
  set(default_python ${Python3_EXECUTABLE})
endif()
set(LABECOP_TEST_PYTHON "${default_python}" CACHE FILEPATH
    "The python3 that runs tests/python (the package supports Python 3.9 and later)")
if(NOT LABECOP_TEST_PYTHON)
  return()
endif()
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${python_tests})
  get_filename_component(module ${test_file} NAME_WE)
  add_test(NAME python_${module}
           COMMAND ${LABECOP_TEST_PYTHON} -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${module} PROPERTIES TIMEOUT 300 LABELS "unit;python"
    ENVIRONMENT "LABECOP_LIBRARY=$<TARGET_SONAME_FILE:labecop>;PYTHONPATH=${CMAKE_SOURCE_DIR}/bindings/python;LABECOP_SOURCE_DIR=${CMAKE_SOURCE_DIR};LABECOP_EXAMPLE_PLAN=$<TARGET_FILE:labecop_example_plan>;LABECOP_CLI=$<TARGET_FILE:labecop-cli>;LABECOP_WITH_LUA=$<BOOL:${LABECOP_WITH_LUA}>;PYTHONDONTWRITEBYTECODE=1")
endforeach()
