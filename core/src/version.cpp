#include "labecop/version.hpp"

#include <unistd.h>

namespace labecop {

const char* version_string() { return LABECOP_VERSION_STRING; }
const char* build_type() { return LABECOP_BUILD_TYPE; }
const char* compiler() { return LABECOP_COMPILER; }

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

}  // namespace labecop
