# The C ABI (capi/include/labecop/labecop.h) from C: normal use and misuse, header
# compatibility, exports.
add_executable(labecop_c_abi_test abi_test.c)
set_target_properties(labecop_c_abi_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(labecop_c_abi_test PRIVATE labecop::labecop m)
target_compile_options(labecop_c_abi_test PRIVATE -Wall -Wextra -pedantic)
add_test(NAME c_abi COMMAND labecop_c_abi_test)
set_tests_properties(c_abi PROPERTIES TIMEOUT 120)

# Host models (C callbacks): identity with the native LightDark1D under every
# solver, experiments at 1 and 2 threads, failing callbacks.
add_library(labecop_light_dark_callbacks STATIC light_dark_callbacks.c)
set_target_properties(labecop_light_dark_callbacks PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_include_directories(labecop_light_dark_callbacks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(labecop_light_dark_callbacks PUBLIC labecop::labecop m)
target_compile_options(labecop_light_dark_callbacks PRIVATE -Wall -Wextra -pedantic)
add_executable(labecop_callback_model_test callback_model_test.c)
set_target_properties(labecop_callback_model_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_link_libraries(labecop_callback_model_test PRIVATE labecop_light_dark_callbacks)
target_compile_options(labecop_callback_model_test PRIVATE -Wall -Wextra -pedantic)
add_test(NAME c_callback_model COMMAND labecop_callback_model_test
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(c_callback_model PROPERTIES TIMEOUT 120)

# The host model example of docs/c-api.md runs, and the docs show it verbatim.
add_executable(labecop_host_model_example host_model_example.c)
set_target_properties(labecop_host_model_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_link_libraries(labecop_host_model_example PRIVATE labecop::labecop m)
target_compile_options(labecop_host_model_example PRIVATE -Wall -Wextra -pedantic -Werror)
add_test(NAME c_host_model_example COMMAND labecop_host_model_example)
set_tests_properties(c_host_model_example PROPERTIES
  PASS_REGULAR_EXPRESSION "total reward -?[0-9]+" TIMEOUT 60)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME c_host_model_example_in_docs
           COMMAND ${Python3_EXECUTABLE} -c
                   "import sys; sys.exit(open(sys.argv[1]).read() not in open(sys.argv[2]).read())"
                   ${CMAKE_CURRENT_SOURCE_DIR}/host_model_example.c ${CMAKE_SOURCE_DIR}/docs/c-api.md)
endif()

# The header as strict C99 and as C++, warnings as errors.
add_executable(labecop_header_c99 header_c99.c)
set_target_properties(labecop_header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(labecop_header_c99 PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(labecop_header_c99 PRIVATE labecop::labecop)
add_test(NAME c_header_c99 COMMAND labecop_header_c99)

add_executable(labecop_header_cxx header_cxx.cpp)
set_target_properties(labecop_header_cxx PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(labecop_header_cxx PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(labecop_header_cxx PRIVATE labecop::labecop)
add_test(NAME c_header_cxx COMMAND labecop_header_cxx)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME c_exports_only_lbc
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.py
                   $<TARGET_FILE:labecop>)
endif()

# The shipped C example plans a whole LightDark1D episode.
if(TARGET labecop_example_plan)
  add_test(NAME c_example_plan_light_dark COMMAND labecop_example_plan 50 3)
  set_tests_properties(c_example_plan_light_dark PROPERTIES
    PASS_REGULAR_EXPRESSION "discounted return -?[0-9]+\\.[0-9]+" TIMEOUT 120)
endif()

# Lua models through the C ABI (script path and text, identity with the native
# LightDark1D, bad and runaway scripts).
if(LABECOP_WITH_LUA)
  add_executable(labecop_lua_abi_test lua_abi_test.c)
  set_target_properties(labecop_lua_abi_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF)
  target_link_libraries(labecop_lua_abi_test PRIVATE labecop::labecop m)
  target_compile_options(labecop_lua_abi_test PRIVATE -Wall -Wextra -pedantic)
  target_compile_definitions(labecop_lua_abi_test PRIVATE LABECOP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME c_lua_abi COMMAND labecop_lua_abi_test)
  set_tests_properties(c_lua_abi PROPERTIES TIMEOUT 120)
endif()

get_property(capi_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${capi_tests} APPEND PROPERTY LABELS unit capi)
