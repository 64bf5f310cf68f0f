#include <cstdio>

#include "commands.hpp"
#include "labecop/labecop.h"

namespace cli {

int print_version() {
  std::printf("labecop-cli %s (library %s, ABI %d)\n%s\n", LBC_VERSION_STRING, lbc_version_string(),
              lbc_abi_version(), lbc_build_info());
  if (lbc_version_number() != LBC_VERSION_NUMBER || lbc_abi_version() != LBC_ABI_VERSION)
    std::fprintf(stderr, "labecop-cli: warning: built against labecop.h %s but running with %s\n",
                 LBC_VERSION_STRING, lbc_version_string());
  return 0;
}

}  // namespace cli
