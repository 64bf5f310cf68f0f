# The installed tree used from other projects: cmake --install into a
# temporary prefix, then a find_package consumer, a pkg-config consumer and
# the installed CLI (install_test.py). About 5 s on one core.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME install_consumers
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py
                   ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   ${CMAKE_C_COMPILER} ${CMAKE_GENERATOR})
  set_tests_properties(install_consumers PROPERTIES LABELS "unit;install" TIMEOUT 300)
endif()
