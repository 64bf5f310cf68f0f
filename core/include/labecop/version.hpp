// Build provenance, recorded in every result file's meta record.
#pragma once

#include <string>

namespace labecop {

const char* version_string();  // "0.1.0"
const char* git_describe();    // `git describe --always --dirty --tags` at build time
const char* build_type();      // CMAKE_BUILD_TYPE
const char* compiler();        // compiler id and version
std::string host_name();       // this machine, or "unknown"

}  // namespace labecop
