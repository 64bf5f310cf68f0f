// labecop.h must compile as C++ too (extern "C", no C-only constructs).
#include "labecop/labecop.h"

int main() {
  lbc_model_info info;
  if (lbc_model_info_init(&info, sizeof info) != LBC_OK) return 1;
  return lbc_abi_version() == LBC_ABI_VERSION ? 0 : 1;
}
