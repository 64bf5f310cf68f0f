# Run at build time (not configure time), so that result files name the commit
# that produced them: writes OUT with git_describe() returning
# `git describe --always --dirty --tags` of SOURCE_DIR. The file is rewritten
# only when its text changes, so an unchanged tree does not relink.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT describe)
  set(describe "unknown")
endif()
set(text "// Generated at build time by core/cmake/git_describe.cmake.
#include \"labecop/version.hpp\"

namespace labecop {
const char* git_describe() { return \"${describe}\"; }
}  // namespace labecop
")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
