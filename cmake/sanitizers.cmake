# Sanitizers and libFuzzer instrumentation for the project's own targets only (no global
# flags): everything lands on the interface target labecop_sanitizers, which labecop_warnings
# carries, so each target that takes the project's warnings is instrumented and third-party
# libraries are left as they are. docs/testing.md says how to run the sanitizer and fuzz builds.
#
#   LABECOP_SANITIZE  a -fsanitize list: "address,undefined", "thread", ...; empty = none.
#   LABECOP_FUZZ      coverage instrumentation for the libFuzzer targets of tests/fuzz (clang),
#                     with address,undefined when LABECOP_SANITIZE is empty.

set(LABECOP_SANITIZE "" CACHE STRING
    "Sanitizers for labecop's own targets (-fsanitize list: address,undefined or thread); empty = none")
option(LABECOP_FUZZ "Build the libFuzzer targets in tests/fuzz (clang); instruments the library" OFF)

add_library(labecop_sanitizers INTERFACE)

set(labecop_sanitize_list "${LABECOP_SANITIZE}")
if(LABECOP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LABECOP_FUZZ needs clang for C and C++ (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(labecop_sanitize_list STREQUAL "")
    set(labecop_sanitize_list "address,undefined")
  endif()
endif()

# tests/CMakeLists.txt leaves out what an instrumented build would only spend time on.
set(LABECOP_INSTRUMENTED OFF)
if(NOT labecop_sanitize_list STREQUAL "")
  set(LABECOP_INSTRUMENTED ON)
  string(REPLACE "," ";" labecop_sanitize_names "${labecop_sanitize_list}")
  if("thread" IN_LIST labecop_sanitize_names AND
     ("address" IN_LIST labecop_sanitize_names OR "leak" IN_LIST labecop_sanitize_names))
    message(FATAL_ERROR "LABECOP_SANITIZE: thread cannot be combined with address or leak "
                        "(got '${labecop_sanitize_list}'); build them in separate directories")
  endif()
  set(labecop_sanitize_flags -fsanitize=${labecop_sanitize_list})
  if("undefined" IN_LIST labecop_sanitize_names)
    # GCC leaves the float-to-integer overflow check out of "undefined", clang has it; ask
    # for it so both compilers catch the same findings.
    list(APPEND labecop_sanitize_flags -fsanitize=float-cast-overflow)
    # A finding stops the program with a nonzero code, so it fails its test.
    list(APPEND labecop_sanitize_flags -fno-sanitize-recover=undefined,float-cast-overflow)
  endif()
  target_compile_options(labecop_sanitizers INTERFACE ${labecop_sanitize_flags}
                         -fno-omit-frame-pointer)
  target_link_options(labecop_sanitizers INTERFACE ${labecop_sanitize_flags})
  if(CMAKE_C_COMPILER_ID MATCHES "Clang" AND "undefined" IN_LIST labecop_sanitize_names)
    # clang links UBSan's C++ half (the vptr checks compiled into liblabecop.so) only
    # into C++ programs; the C tests and examples that link the library need it too,
    # and the C++ runtime it uses.
    target_link_options(labecop_sanitizers INTERFACE
                        $<$<LINK_LANGUAGE:C>:-fsanitize-link-c++-runtime>)
    target_link_libraries(labecop_sanitizers INTERFACE $<$<LINK_LANGUAGE:C>:stdc++>)
  endif()
  message(STATUS "labecop: sanitizers ${labecop_sanitize_list}")
endif()

if(LABECOP_FUZZ)
  # Coverage counters in the library itself: a fuzz target over an uninstrumented library
  # mutates blindly. Each fuzz target links -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
  target_compile_options(labecop_sanitizers INTERFACE -fsanitize=fuzzer-no-link)
  target_link_options(labecop_sanitizers INTERFACE -fsanitize=fuzzer-no-link)
endif()

# The shared C ABI library takes labecop_warnings privately, yet whoever links it (the C tests,
# the examples, the CLI) needs the sanitizer runtime too: clang puts it in executables only,
# and GCC's must come first in the executable's library list.
# clang leaves that run-time (and libFuzzer's coverage hooks) to the executable, so a shared
# library's references to it are undefined by design: lift its --no-undefined for those builds.
function(labecop_sanitize_consumers_of target)
  target_link_libraries(${target} INTERFACE $<BUILD_INTERFACE:labecop_sanitizers>)
  if(NOT labecop_sanitize_list STREQUAL "" AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_link_options(${target} PRIVATE "LINKER:-z,undefs")
  endif()
endfunction()
