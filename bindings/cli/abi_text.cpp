#include "abi_text.hpp"

#include <fmt/format.h>

#include <string_view>

namespace cli {

void print_last_error() {
  const lbc_error* e = lbc_last_error();
  const std::string_view message = e->message;
  if (e->code == LBC_ECONFIG || message.find(": error: ") != std::string_view::npos) {
    fmt::print(stderr, "{}\n", message);
    return;
  }
  std::string where;
  if (e->file) {
    where = e->line > 0 ? fmt::format("{}:{}:{}: ", e->file, e->line, e->column)
                        : fmt::format("{}: ", e->file);
  }
  fmt::print(stderr, "labecop-cli: {}{}\n", where, message);
}

}  // namespace cli
