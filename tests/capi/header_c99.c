/* labecop.h must compile as strict C99 (and is built with -Werror here). */
#include "labecop/labecop.h"

int main(void) {
  lbc_budget budget;
  if (lbc_budget_init(&budget, sizeof budget) != LBC_OK) return 1;
  return lbc_abi_version() == LBC_ABI_VERSION && lbc_version_number() == LBC_VERSION_NUMBER ? 0 : 1;
}
